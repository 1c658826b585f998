//! Closed-loop tracking of a step and a sinusoid on an independent RK4 simulation of the linear
//! plant (with the motor lag the MPC's model leaves out), and the limits on every step.

mod common;

use common::{run, Plant};
use steerfeel_mpc::{MpcConfig, MpcStatus, MpcTracker, QpPolicy, SteeringModel};

fn tracker(policy: QpPolicy) -> MpcTracker {
    let config = MpcConfig {
        qp_policy: policy,
        ..MpcConfig::default()
    };
    MpcTracker::new(config, SteeringModel::default()).unwrap()
}

fn assert_within_limits(log: &[(f64, f64, f64, steerfeel_mpc::MpcOutput)], mpc: &MpcTracker) {
    let limits = mpc.constraints();
    let mut previous = 0.0;
    for (t, _, _, out) in log {
        assert!(out.assist_torque_nm.abs() <= limits.max_torque_nm, "t={t}");
        assert!(
            (out.assist_torque_nm - previous).abs() <= limits.max_step_nm + 1e-12,
            "t={t}: {} after {previous}",
            out.assist_torque_nm
        );
        previous = out.assist_torque_nm;
    }
}

#[test]
fn step_of_half_a_radian_settles_fast_without_overshoot_against_a_hand_torque() {
    for policy in [QpPolicy::Always, QpPolicy::WhenConstrained] {
        let mut mpc = tracker(policy);
        let mut plant = Plant::new(20.0);
        let target = 0.5;
        let log = run(
            &mut mpc,
            &mut plant,
            800,
            |_| (target, 0.0),
            |_| 2.0,
            |_, _| {},
        );
        assert_within_limits(&log, &mpc);
        assert!(log.iter().all(|(_, _, _, out)| out.status.is_solved()));
        let rise = log
            .iter()
            .find(|(_, _, angle, _)| *angle >= 0.9 * target)
            .unwrap()
            .0;
        let peak = log
            .iter()
            .map(|(_, _, angle, _)| *angle)
            .fold(f64::MIN, f64::max);
        let final_error = (log.last().unwrap().2 - target).abs();
        println!("{policy:?}: rise {rise:.3} s, peak {peak:.4} rad, final error {final_error:.2e}");
        assert!(rise < 0.12, "90 % rise after {rise} s");
        assert!(peak < 1.02 * target, "overshoot to {peak}");
        // The model is exact apart from the motor lag, so the steady error is the QP's tolerance.
        assert!(final_error < 1e-3, "final error {final_error}");
        if policy == QpPolicy::WhenConstrained {
            // The start of the step saturates the rate limit, so clarabel must have run there,
            // and the settled part needs no QP.
            assert_eq!(log[0].3.status, MpcStatus::Solved);
            assert_eq!(log.last().unwrap().3.status, MpcStatus::SolvedUnconstrained);
        }
    }
}

#[test]
fn half_hertz_sinusoid_is_followed_with_small_error_using_the_rate_preview() {
    let mut mpc = tracker(QpPolicy::Always);
    let mut plant = Plant::new(30.0);
    // 0.5 Hz, 0.4 rad: faster and larger than the 0.2 Hz on-center weave. The preview is linear in
    // time, so the error is mostly the target's curvature over the horizon.
    let (amplitude, omega) = (0.4, std::f64::consts::PI);
    let target = |t: f64| {
        (
            amplitude * (omega * t).sin(),
            amplitude * omega * (omega * t).cos(),
        )
    };
    // The driver's torque follows the motion loosely, as a hand resting on the wheel would.
    let hand = |t: f64| 1.5 * (omega * t).sin();
    let log = run(&mut mpc, &mut plant, 3000, target, hand, |_, _| {});
    assert_within_limits(&log, &mpc);
    let settled = &log[1000..];
    let rms = (settled
        .iter()
        .map(|(_, r, y, _)| (r - y).powi(2))
        .sum::<f64>()
        / settled.len() as f64)
        .sqrt();
    println!("sinusoid rms error {rms:.2e} rad of {amplitude} rad");
    assert!(rms < 0.02 * amplitude, "rms error {rms}");
}
