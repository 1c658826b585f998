//! Faults: an injected solver failure, a NaN input, an infeasible problem and a blown time budget
//! each return the fallback as it came, with the reason set, and the loop carries on. Limiting the
//! fallback is the controller's job (steerfeel-core's limiter, which the test harness applies).

mod common;

use common::{applied_torque, run, Plant};
use steerfeel_mpc::{
    FallbackReason, MpcConfig, MpcInput, MpcStatus, MpcTracker, QpPolicy, SteeringModel,
};

#[test]
fn injected_solver_failure_falls_back_for_exactly_those_steps_and_the_run_finishes() {
    for policy in [QpPolicy::Always, QpPolicy::WhenConstrained] {
        let config = MpcConfig {
            qp_policy: policy,
            ..MpcConfig::default()
        };
        let mut mpc = MpcTracker::new(config, SteeringModel::default()).unwrap();
        let mut plant = Plant::new(15.0);
        let log = run(
            &mut mpc,
            &mut plant,
            1000,
            |t| (if t < 0.1 { 0.0 } else { 0.3 }, 0.0),
            |_| 1.0,
            |i, mpc| {
                if i == 300 {
                    mpc.inject_solver_faults(20);
                }
            },
        );
        assert_eq!(log.len(), 1000, "the loop ran to the end");
        let mut previous = 0.0;
        for (i, (_, _, _, out)) in log.iter().enumerate() {
            if (300..320).contains(&i) {
                assert_eq!(
                    out.status,
                    MpcStatus::Fallback(FallbackReason::IterationLimit),
                    "step {i}"
                );
                assert!(out.iterations <= 1);
                assert!(out.assist_torque_nm.is_finite());
            } else {
                assert!(out.status.is_solved(), "step {i}: {:?}", out.status);
                assert!(
                    mpc.constraints().admits(out.assist_torque_nm, previous),
                    "step {i}: {out:?} after {previous}"
                );
            }
            previous = applied_torque(&mpc, out.assist_torque_nm, previous);
        }
        let final_error = (log.last().unwrap().2 - 0.3).abs();
        assert!(
            final_error < 1e-3,
            "{policy:?}: tracking recovered, error {final_error}"
        );
    }
}

fn input() -> MpcInput {
    MpcInput {
        target_angle_rad: 0.2,
        steering_wheel_angle_rad: 0.1,
        torsion_bar_torque_nm: 1.0,
        held_torsion_bar_torque_nm: None,
        speed_mps: 20.0,
        previous_assist_torque_nm: 3.0,
        fallback_assist_torque_nm: 3.5,
        ..MpcInput::default()
    }
}

#[test]
fn injected_failure_returns_the_fallback_value() {
    let mut mpc = MpcTracker::new(MpcConfig::default(), SteeringModel::default()).unwrap();
    mpc.inject_solver_faults(1);
    let out = mpc.step(&input());
    assert_eq!(
        out.status,
        MpcStatus::Fallback(FallbackReason::IterationLimit)
    );
    assert_eq!(out.assist_torque_nm, 3.5);
    // A fallback far outside the rate window comes back as it was given; the controller's limiter
    // then moves the output by one rate step.
    let mut far = input();
    far.fallback_assist_torque_nm = 60.0;
    mpc.inject_solver_faults(1);
    let out = mpc.step(&far);
    assert_eq!(out.assist_torque_nm, 60.0);
    assert_eq!(
        applied_torque(&mpc, out.assist_torque_nm, 3.0),
        3.0 + mpc.constraints().max_step_nm
    );
    // The fault is spent: the next step solves.
    assert_eq!(mpc.step(&input()).status, MpcStatus::Solved);
}

#[test]
fn nan_input_falls_back_and_the_next_step_solves() {
    let mut mpc = MpcTracker::new(MpcConfig::default(), SteeringModel::default()).unwrap();
    let mut bad = input();
    bad.torsion_bar_torque_nm = f64::NAN;
    let out = mpc.step(&bad);
    assert_eq!(
        out.status,
        MpcStatus::Fallback(FallbackReason::NonFiniteInput)
    );
    assert_eq!(out.assist_torque_nm, 3.5);
    bad.fallback_assist_torque_nm = f64::NAN;
    let out = mpc.step(&bad);
    assert!(
        out.assist_torque_nm.is_nan(),
        "the fallback comes back as given"
    );
    assert_eq!(
        applied_torque(&mpc, out.assist_torque_nm, 3.0),
        3.0,
        "the controller's limiter holds the previous command on a NaN"
    );
    let out = mpc.step(&input());
    assert_eq!(out.status, MpcStatus::Solved);
    assert!(out.assist_torque_nm.is_finite());
}

#[test]
fn previous_command_outside_a_tighter_calibration_limit_is_infeasible_and_falls_back() {
    let config = MpcConfig {
        assist_limit_nm: 20.0,
        ..MpcConfig::default()
    };
    let mut mpc = MpcTracker::new(config, SteeringModel::default()).unwrap();
    let mut start = input();
    start.previous_assist_torque_nm = 40.0;
    start.fallback_assist_torque_nm = 38.0;
    let out = mpc.step(&start);
    assert_eq!(out.status, MpcStatus::Fallback(FallbackReason::Infeasible));
    assert_eq!(out.assist_torque_nm, 38.0);
    assert_eq!(
        applied_torque(&mpc, out.assist_torque_nm, 40.0),
        20.0,
        "the magnitude limit wins over the rate window"
    );
}

#[test]
fn a_blown_time_budget_falls_back_as_too_slow() {
    let config = MpcConfig {
        solve_time_limit_s: Some(1e-9),
        ..MpcConfig::default()
    };
    let mut mpc = MpcTracker::new(config, SteeringModel::default()).unwrap();
    let out = mpc.step(&input());
    assert_eq!(out.status, MpcStatus::Fallback(FallbackReason::TooSlow));
    assert_eq!(out.assist_torque_nm, 3.5);
}
