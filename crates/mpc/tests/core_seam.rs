//! The MPC behind steerfeel-core's tracker seam: `step_with_tracker` runs the built-in PID exactly
//! like `step`, and with [`MpcPositionTracker`] the core's limiter, authority ramp and fault handling
//! govern the MPC's command: every output meets the torque and rate limits, a sensor fault ramps the
//! output to zero at the fault ramp whatever the tracker, control resumes with the authority growing
//! back at that ramp, and solver failures fall back to the PID without a torque step.

mod common;

use common::Plant;
use steerfeel_core::position_loop::PidTracker;
use steerfeel_core::{
    step, step_with_tracker, Calibration, ControllerConfig, ControllerState, SingleTrack, Status,
    StepInput, StepOutput, Style, VehicleParameters,
};
use steerfeel_mpc::{
    MpcConfig, MpcPositionTracker, MpcTracker, Prediction, QpPolicy, SteeringModel,
};

const DT_S: f64 = 0.001;
const SPEED_MPS: f64 = 15.0;

fn config() -> ControllerConfig {
    match ControllerConfig::new(&Calibration::default(), DT_S) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

fn mpc_tracker(cal: &Calibration) -> MpcPositionTracker {
    let mpc_config = MpcConfig {
        prediction: Prediction::ColumnHeldTorsionBar,
        qp_policy: QpPolicy::WhenConstrained,
        assist_limit_nm: cal.limits.max_assist_nm,
        assist_rate_limit_nm_per_s: cal.limits.max_rate_nm_per_s,
        control_period_s: DT_S,
        ..MpcConfig::default()
    };
    let model = SteeringModel {
        road_friction_mu: Some(1.0),
        ..SteeringModel::for_vehicle(VehicleParameters::paper())
    };
    let mpc = match MpcTracker::new(mpc_config, model) {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    MpcPositionTracker::new(mpc, PidTracker::new(cal.position_loop, DT_S))
}

/// The sensors of the test plant, with a steady-state lateral acceleration for the wheel angle.
fn sensors(plant: &Plant) -> StepInput {
    let p = VehicleParameters::paper();
    let road_wheel = plant.x[2] / p.steering_ratio;
    StepInput {
        torsion_bar_torque_nm: plant.torsion_bar_torque(),
        steering_wheel_angle_rad: plant.x[0],
        column_angle_rad: plant.x[2],
        steering_wheel_rate_radps: plant.x[1],
        speed_mps: plant.speed_mps,
        lateral_accel_mps2: p.lateral_accel_gain_mps2_per_rad(plant.speed_mps) * road_wheel,
        yaw_rate_radps: p.yaw_rate_gain_per_s(plant.speed_mps) * road_wheel,
        style: Style::Normal,
    }
}

/// A 2 Nm, 0.5 Hz weave by the driver's hand.
fn hand_nm(t: f64) -> f64 {
    2.0 * (std::f64::consts::PI * t).sin()
}

/// Runs `steps` ms closed loop; `corrupt(i, input)` may spoil the sensors of step `i`.
fn run(
    steps: usize,
    mut controller: impl FnMut(&StepInput) -> StepOutput,
    corrupt: impl Fn(usize, &mut StepInput),
) -> Vec<StepOutput> {
    let mut plant = Plant::new(SPEED_MPS);
    let mut log = Vec::with_capacity(steps);
    for i in 0..steps {
        let mut input = sensors(&plant);
        corrupt(i, &mut input);
        let out = controller(&input);
        plant.advance_1ms(out.assist_torque_nm, hand_nm(i as f64 * DT_S));
        log.push(out);
    }
    log
}

#[test]
fn step_with_the_built_in_pid_is_step() {
    let cfg = config();
    let mut a = ControllerState::new(&cfg);
    let by_step = run(3000, |i| step(&cfg, &mut a, i), |_, _| {});
    let mut b = ControllerState::new(&cfg);
    let mut pid = PidTracker::new(cfg.calibration().position_loop, DT_S);
    let by_seam = run(
        3000,
        |i| step_with_tracker(&cfg, &mut b, i, &mut pid),
        |_, _| {},
    );
    assert_eq!(by_step, by_seam);
}

/// Checks the core's limits on every step of `log`; returns the largest |assist|.
fn assert_limited(cfg: &ControllerConfig, log: &[StepOutput]) -> f64 {
    let limits = &cfg.calibration().limits;
    let max_step = limits.max_rate_nm_per_s * DT_S;
    let mut previous = 0.0;
    let mut largest: f64 = 0.0;
    for (i, out) in log.iter().enumerate() {
        let u = out.assist_torque_nm;
        assert!(u.is_finite(), "step {i}");
        assert!(u.abs() <= limits.max_assist_nm, "step {i}: {u}");
        assert!(
            (u - previous).abs() <= max_step + 1e-9,
            "step {i}: {previous} -> {u}"
        );
        previous = u;
        largest = largest.max(u.abs());
    }
    largest
}

#[test]
fn the_cores_limiter_and_faults_govern_the_mpc() {
    let cfg = config();
    let cal = *cfg.calibration();
    let ramp_step = cal.limits.fault_ramp_nm_per_s * DT_S;
    let mut state = ControllerState::new(&cfg);
    let mut mpc = mpc_tracker(&cal);
    // NaN torque sensor for 50 ms at 1.0 s.
    let faulty = |i: usize| (1000..1050).contains(&i);
    let log = run(
        3000,
        |i| step_with_tracker(&cfg, &mut state, i, &mut mpc),
        |i, input| {
            if faulty(i) {
                input.torsion_bar_torque_nm = f64::NAN;
            }
        },
    );
    let largest = assert_limited(&cfg, &log);
    assert!(largest > 1.0, "the MPC steered: {largest} Nm");
    let counts = mpc.counts();
    assert!(counts.solved + counts.unconstrained > 2000, "{counts:?}");
    // The fault ramps the output down at the fault ramp, never by a step.
    assert!(matches!(log[1000].status, Status::Fault(_)));
    for i in 1000..1050 {
        let change = (log[i].assist_torque_nm - log[i - 1].assist_torque_nm).abs();
        assert!(change <= ramp_step + 1e-12, "step {i}: {change}");
        assert!(log[i].assist_torque_nm.abs() <= log[i - 1].assist_torque_nm.abs() + 1e-12);
    }
    // After recovery the MPC's command stays inside the authority envelope growing at the ramp.
    let resumed = (1050..3000)
        .find(|&i| matches!(log[i].status, Status::Ok | Status::Limited))
        .expect("control resumes");
    let envelope0 = log[resumed - 1].assist_torque_nm.abs();
    for (k, out) in log[resumed..].iter().enumerate() {
        let envelope = envelope0 + (k + 1) as f64 * ramp_step;
        assert!(
            out.assist_torque_nm.abs() <= envelope + 1e-9,
            "step {}",
            resumed + k
        );
    }
}

#[test]
fn solver_failures_fall_back_to_the_pid_without_a_torque_step() {
    let cfg = config();
    let cal = *cfg.calibration();
    let mut state = ControllerState::new(&cfg);
    let mut mpc = mpc_tracker(&cal);
    let mut i = 0;
    let log = run(
        2000,
        |input| {
            if i == 800 {
                mpc.mpc_mut().inject_solver_faults(100);
            }
            i += 1;
            step_with_tracker(&cfg, &mut state, input, &mut mpc)
        },
        |_, _| {},
    );
    assert_limited(&cfg, &log);
    assert_eq!(mpc.counts().fallback, 100, "{:?}", mpc.counts());
    // Across the switches the torque moves no more than the wheel's own weave asks for.
    for k in [800, 900] {
        let jump = (log[k].assist_torque_nm - log[k - 1].assist_torque_nm).abs();
        let typical = (log[k - 1].assist_torque_nm - log[k - 2].assist_torque_nm).abs();
        assert!(jump < 0.5, "step {k}: {jump} Nm (typical change {typical})");
    }
}
