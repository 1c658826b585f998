//! Property tests of the step's fault handling and of the output limiter: whatever the inputs
//! (NaN, infinities, huge values, sign flips), the assist torque is finite and within the
//! magnitude and rate limits, and a bad input sets the fault status.

use proptest::prelude::*;
use steerfeel_core::limiter::{limit, StepLimits};
use steerfeel_core::{
    step, Calibration, ControllerConfig, ControllerState, Status, StepInput, Style,
};

fn config() -> ControllerConfig {
    match steerfeel_core::ControllerConfig::new(&Calibration::default(), 0.001) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

/// Mostly plausible values, sometimes pathological ones.
fn signal(typical: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -typical..typical,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => prop_oneof![Just(1e300), Just(-1e300), Just(f64::MAX), Just(f64::MIN_POSITIVE), Just(-0.0)],
        1 => -1e6..1e6f64,
    ]
}

fn style() -> impl Strategy<Value = Style> {
    prop_oneof![
        Just(Style::Aggressive),
        Just(Style::Normal),
        Just(Style::Conservative)
    ]
}

fn input() -> impl Strategy<Value = StepInput> {
    (
        signal(12.0),
        signal(10.0),
        signal(10.0),
        signal(30.0),
        signal(60.0),
        signal(20.0),
        signal(3.0),
        style(),
    )
        .prop_map(|(t, a, c, r, v, ay, yaw, style)| StepInput {
            torsion_bar_torque_nm: t,
            steering_wheel_angle_rad: a,
            column_angle_rad: c,
            steering_wheel_rate_radps: r,
            speed_mps: v,
            lateral_accel_mps2: ay,
            yaw_rate_radps: yaw,
            style,
        })
}

fn is_bad(i: &StepInput) -> bool {
    let l = Calibration::default().input_limits;
    let bad = |x: f64, m: f64| !x.is_finite() || x.abs() > m;
    bad(i.torsion_bar_torque_nm, l.max_torque_nm)
        || bad(i.steering_wheel_angle_rad, l.max_angle_rad)
        || bad(i.column_angle_rad, l.max_angle_rad)
        || bad(i.steering_wheel_rate_radps, l.max_rate_radps)
        || bad(i.speed_mps, l.max_speed_mps)
        || bad(i.lateral_accel_mps2, l.max_lateral_accel_mps2)
        || bad(i.yaw_rate_radps, l.max_yaw_rate_radps)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn output_is_finite_and_within_torque_and_rate_limits(inputs in prop::collection::vec(input(), 1..300)) {
        let cfg = config();
        let lim = cfg.calibration().limits;
        let max_step = lim.max_rate_nm_per_s * cfg.dt_s() + 1e-9;
        let mut state = ControllerState::new(&cfg);
        let mut last = 0.0;
        for i in &inputs {
            let out = step(&cfg, &mut state, i);
            prop_assert!(out.assist_torque_nm.is_finite());
            prop_assert!(out.assist_torque_nm.abs() <= lim.max_assist_nm);
            prop_assert!((out.assist_torque_nm - last).abs() <= max_step, "step {} -> {}", last, out.assist_torque_nm);
            if is_bad(i) {
                prop_assert!(matches!(out.status, Status::Fault(_)), "{:?} for {:?}", out.status, i);
                // In a fault the output only ramps toward zero, at the fault ramp rate.
                prop_assert!(out.assist_torque_nm.abs() <= last.abs() + 1e-12);
                prop_assert!((out.assist_torque_nm - last).abs() <= lim.fault_ramp_nm_per_s * cfg.dt_s() + 1e-9);
            } else {
                prop_assert!(!matches!(out.status, Status::Fault(_)), "{:?} for {:?}", out.status, i);
            }
            last = out.assist_torque_nm;
        }
    }

    #[test]
    fn plausible_inputs_never_fault_and_sign_flips_are_handled(seq in prop::collection::vec((-10.0..10.0f64, -8.0..8.0f64, -20.0..20.0f64, 0.0..50.0f64), 1..400)) {
        // Random but in-range, with abrupt sign flips between steps.
        let cfg = config();
        let lim = cfg.calibration().limits;
        let mut state = ControllerState::new(&cfg);
        let mut last = 0.0;
        for (k, (t, a, r, v)) in seq.iter().enumerate() {
            let flip = if k % 2 == 0 { 1.0 } else { -1.0 };
            let i = StepInput { torsion_bar_torque_nm: flip * t, steering_wheel_angle_rad: flip * a, column_angle_rad: flip * a, steering_wheel_rate_radps: -flip * r, speed_mps: *v, lateral_accel_mps2: flip * 3.0, yaw_rate_radps: -flip * 0.2, style: Style::Normal };
            let out = step(&cfg, &mut state, &i);
            prop_assert!(!matches!(out.status, Status::Fault(_)));
            prop_assert!(out.assist_torque_nm.is_finite() && out.assist_torque_nm.abs() <= lim.max_assist_nm);
            prop_assert!((out.assist_torque_nm - last).abs() <= lim.max_rate_nm_per_s * cfg.dt_s() + 1e-9);
            for x in [out.intended_torque_nm, out.target_intensity_mps2, out.target_steering_wheel_angle_rad, out.position_reference_rad, out.nominal_position_rad, out.return_to_center_torque_nm] {
                prop_assert!(x.is_finite());
            }
            last = out.assist_torque_nm;
        }
    }

    #[test]
    fn limiter_respects_limits_for_any_command(cmd in signal(500.0), last in -81.0..81.0f64, max_abs in 0.0..100.0f64, max_step in 0.0..20.0f64) {
        let (out, _) = limit(cmd, last, &StepLimits { max_abs_nm: max_abs, max_step_nm: max_step });
        prop_assert!(out.is_finite());
        prop_assert!(out.abs() <= max_abs + 1e-12);
        // Inside the envelope the rate limit holds; outside it the output is pulled inside.
        if last.abs() <= max_abs {
            prop_assert!((out - last).abs() <= max_step + 1e-12);
        }
    }
}

#[test]
fn fault_mid_corner_ramps_out_and_recovery_ramps_back_without_a_spike() {
    let cfg = config();
    let lim = cfg.calibration().limits;
    let mut state = ControllerState::new(&cfg);
    let good = StepInput {
        torsion_bar_torque_nm: 3.0,
        steering_wheel_angle_rad: 0.6,
        column_angle_rad: 0.6,
        steering_wheel_rate_radps: 0.0,
        speed_mps: 0.5,
        lateral_accel_mps2: 0.0,
        yaw_rate_radps: 0.0,
        style: Style::Normal,
    };
    let mut last = 0.0;
    for _ in 0..500 {
        last = step(&cfg, &mut state, &good).assist_torque_nm;
    }
    assert!(
        last.abs() > 1.0,
        "needs a non-trivial assist to ramp out: {last}"
    );
    let bad = StepInput {
        speed_mps: f64::NAN,
        ..good
    };
    let ramp = lim.fault_ramp_nm_per_s * cfg.dt_s();
    let mut k = 0;
    while last.abs() > 0.0 {
        let out = step(&cfg, &mut state, &bad);
        assert!(matches!(out.status, Status::Fault(_)));
        assert!((out.assist_torque_nm - last).abs() <= ramp + 1e-12);
        last = out.assist_torque_nm;
        k += 1;
        assert!(k < 100_000);
    }
    // Recovery: first Recovering for the recovery time, then control with the authority ramping.
    let mut saw_recovering = false;
    for _ in 0..2000 {
        let out = step(&cfg, &mut state, &good);
        saw_recovering |= out.status == Status::Recovering;
        assert!(
            (out.assist_torque_nm - last).abs() <= ramp + 1e-9,
            "recovery spike {last} -> {}",
            out.assist_torque_nm
        );
        last = out.assist_torque_nm;
    }
    assert!(saw_recovering);
}

/// After a fault clears, the position reference restarts from the signal the position loop feeds
/// back (the column angle), not from the steering-wheel angle: under load the two are a torsion-bar
/// twist apart (here 3 Nm / 143 Nm/rad = 0.021 rad), and restarting from the wheel would step the
/// loop's error by that much.
#[test]
fn recovery_restarts_the_reference_from_the_fed_back_column_angle() {
    let cfg = config();
    let mut state = ControllerState::new(&cfg);
    let twist = 3.0 / 143.0;
    let good = StepInput {
        torsion_bar_torque_nm: 3.0,
        steering_wheel_angle_rad: 0.3 + twist,
        column_angle_rad: 0.3,
        steering_wheel_rate_radps: 0.0,
        speed_mps: 15.0,
        lateral_accel_mps2: 1.0,
        yaw_rate_radps: 1.0 / 15.0,
        style: Style::Normal,
    };
    for _ in 0..200 {
        step(&cfg, &mut state, &good);
    }
    let bad = StepInput {
        torsion_bar_torque_nm: f64::NAN,
        ..good
    };
    step(&cfg, &mut state, &bad);
    let mut first = None;
    for _ in 0..1000 {
        let out = step(&cfg, &mut state, &good);
        if out.status != Status::Recovering && !matches!(out.status, Status::Fault(_)) {
            first = Some(out);
            break;
        }
    }
    let out = first.expect("the controller recovers");
    // The first controlled step's reference has moved from the column angle by at most one step
    // of the reference shaping (its acceleration limit times dt^2, 0.2 mrad), a hundredth of the
    // twist that a restart from the steering-wheel angle would step it by.
    let one_step =
        cfg.calibration().position_loop.reference_accel_limit_radps2 * cfg.dt_s() * cfg.dt_s();
    let moved = (out.position_reference_rad - good.column_angle_rad).abs();
    assert!(
        moved <= one_step * (1.0 + 1e-9) && one_step < 0.02 * twist,
        "reference {} vs column {} (one step {one_step})",
        out.position_reference_rad,
        good.column_angle_rad
    );
    assert_eq!(out.measured_position_rad, good.column_angle_rad);
}
