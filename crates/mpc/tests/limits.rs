//! Property tests: over random targets, states, speeds, previous commands and calibration limits, no
//! move of the MPC's own ever leaves the QP's torque or rate constraints, and a fallback comes back
//! exactly as it was given (the controller's limiter, applied here as steerfeel-core does, bounds
//! what reaches the motor).

use proptest::prelude::*;
use steerfeel_mpc::{MpcConfig, MpcInput, MpcTracker, QpPolicy, SteeringModel};

fn finite_or_nan(range: std::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![9 => range, 1 => Just(f64::NAN)]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn outputs_never_exceed_the_torque_and_rate_limits(
        limit in prop_oneof![Just(81.0), 5.0..81.0f64],
        rate in prop_oneof![Just(5000.0), 200.0..20_000.0f64],
        policy in prop_oneof![
            Just(QpPolicy::Always),
            Just(QpPolicy::WhenConstrained),
            Just(QpPolicy::ClipUnconstrained),
        ],
        speed in 0.0..70.0f64,
        targets in prop::collection::vec((-9.0..9.0f64, -20.0..20.0f64), 12),
        angle in -9.0..9.0f64,
        wheel_rate in -20.0..20.0f64,
        torsion in -15.0..15.0f64,
        previous_fraction in -1.0..1.0f64,
        fallback in finite_or_nan(-200.0..200.0),
    ) {
        let config = MpcConfig {
            assist_limit_nm: limit,
            assist_rate_limit_nm_per_s: rate,
            qp_policy: policy,
            ..MpcConfig::default()
        };
        let mut mpc = MpcTracker::new(config, SteeringModel::default()).unwrap();
        let max_step = rate * config.control_period_s;
        let mut previous = previous_fraction * limit;
        // A short open sequence: the measured state drifts toward the command, the target jumps.
        let mut angle = angle;
        for (target, target_rate) in targets {
            let out = mpc.step(&MpcInput {
                target_angle_rad: target,
                target_rate_radps: target_rate,
                steering_wheel_angle_rad: angle,
                steering_wheel_rate_radps: wheel_rate,
                torsion_bar_torque_nm: torsion,
                held_torsion_bar_torque_nm: None,
                speed_mps: speed,
                previous_assist_torque_nm: previous,
                fallback_assist_torque_nm: fallback,
            });
            if out.status.is_solved() {
                prop_assert!(out.assist_torque_nm.abs() <= limit + 1e-6, "{out:?}");
                prop_assert!((out.assist_torque_nm - previous).abs() <= max_step + 1e-6, "{out:?}");
            } else {
                prop_assert!(
                    out.assist_torque_nm == fallback
                        || (out.assist_torque_nm.is_nan() && fallback.is_nan()),
                    "{out:?}"
                );
            }
            previous = steerfeel_core::limiter::limit(
                out.assist_torque_nm,
                previous,
                &steerfeel_core::limiter::StepLimits { max_abs_nm: limit, max_step_nm: max_step },
            )
            .0;
            angle += 0.01 * out.assist_torque_nm;
        }
    }
}
