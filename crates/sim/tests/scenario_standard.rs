//! The standard scenarios as data: names, defaults, geometry and the numbers they are built
//! from, checked against formulas computed here from the raw numbers (the steady-state steering
//! angle of `docs/plant-contract.md`, curvature x v^2 = lateral acceleration).

use std::f64::consts::PI;
use steerfeel_core::Style;
use steerfeel_sim::driver::{DriverContext, StyleParams};
use steerfeel_sim::scenario::on_center::{on_center_path, on_center_robot};
use steerfeel_sim::scenario::{
    standard_scenario, DriverSpec, ScenarioError, ScenarioKind, SpeedControl,
};

const G: f64 = 9.80665;

fn ctx() -> DriverContext {
    DriverContext::paper_defaults()
}

#[test]
fn every_kind_builds_a_sane_default() {
    let style = StyleParams::typical(Style::Normal);
    for name in ScenarioKind::NAMES {
        let kind: ScenarioKind = name.parse().unwrap();
        let sc = standard_scenario(kind, &ctx(), &style, None).unwrap();
        assert_eq!(sc.kind, kind);
        assert!(sc.duration_s.is_finite() && sc.duration_s > 5.0, "{name}");
        assert!(
            sc.analysis_start_s < sc.analysis_end_s.min(sc.duration_s),
            "{name}"
        );
        assert!(sc.initial_speed_mps >= 0.0);
        if let DriverSpec::PathFollower { .. } = sc.driver {
            assert!(sc.path.is_some(), "{name}");
        }
    }
    let dlc = standard_scenario(ScenarioKind::Dlc, &ctx(), &style, None).unwrap();
    assert_eq!(
        dlc.speed_control,
        SpeedControl::Cruise {
            speed_mps: 60.0 / 3.6
        }
    );
    assert_eq!(dlc.cones.len(), 28);
    let oc = standard_scenario(ScenarioKind::OnCenter, &ctx(), &style, None).unwrap();
    assert!((oc.nominal_speed_mps() - 100.0 / 3.6).abs() < 1e-12);
    let ret = standard_scenario(ScenarioKind::Return, &ctx(), &style, None).unwrap();
    assert!((ret.nominal_speed_mps() - 35.0 / 3.6).abs() < 1e-12);
    let course = standard_scenario(ScenarioKind::Course, &ctx(), &style, None).unwrap();
    assert_eq!(course.speed_control, SpeedControl::Driver);
}

#[test]
fn on_center_robot_amplitude_is_the_steady_state_gain() {
    let c = ctx();
    let v = 100.0 / 3.6;
    let sc = on_center_robot(&c, v, 0.2, 0.2 * G).unwrap();
    let DriverSpec::Robot { profile, .. } = &sc.driver else {
        panic!("robot expected");
    };
    // (L / v^2 + K) a i_s, computed here from the preset's raw numbers.
    let k = 1800.0 / 2.7 * (1.68 / 68_000.0 - 1.02 / 64_000.0);
    let want = (2.7 / (v * v) + k) * 0.2 * G * 16.0;
    let peak = (0..100_000)
        .map(|i| profile.at(i as f64 * 4e-4).0.abs())
        .fold(0.0, f64::max);
    assert!((peak - want).abs() < 1e-6 * want, "{peak} vs {want}");
    assert!((want.to_degrees() - 16.8).abs() < 0.05);
}

#[test]
fn on_center_path_amplitude_gives_the_peak_lateral_acceleration() {
    let (v, f, a) = (100.0 / 3.6, 0.2, 0.2 * G);
    let sc = on_center_path(v, f, a).unwrap();
    let path = sc.path.as_ref().unwrap();
    let mut peak_y = 0.0f64;
    let mut peak_k = 0.0f64;
    // Over the analysed full-amplitude cycles (the fades add their own curvature).
    let mut s = sc.analysis_start_s * v;
    while s < sc.analysis_end_s * v {
        let p = path.point_at(s);
        peak_y = peak_y.max(p.y_m.abs());
        peak_k = peak_k.max(p.curvature_1pm.abs());
        s += 0.5;
    }
    let amp = a / (2.0 * PI * f).powi(2);
    assert!((peak_y - amp).abs() < 0.01 * amp, "{peak_y} vs {amp}");
    // Curvature x v^2 is the lateral acceleration at constant speed.
    assert!(
        (peak_k * v * v / a - 1.0).abs() < 0.02,
        "{}",
        peak_k * v * v / a
    );
}

#[test]
fn bad_parameters_name_the_field() {
    let style = StyleParams::typical(Style::Normal);
    let e = standard_scenario(ScenarioKind::Dlc, &ctx(), &style, Some(f64::NAN)).unwrap_err();
    assert_eq!(e, ScenarioError::NonFinite("speed_mps"));
    let e = standard_scenario(ScenarioKind::Static, &ctx(), &style, Some(-1.0)).unwrap_err();
    assert!(e.to_string().contains("speed_mps"), "{e}");
    let e = standard_scenario(ScenarioKind::Course, &ctx(), &style, Some(20.0)).unwrap_err();
    assert!(e.to_string().contains("speed_mps"), "{e}");
    let narrow = DriverContext {
        vehicle_width_m: -1.0,
        ..ctx()
    };
    let e = standard_scenario(ScenarioKind::Dlc, &narrow, &style, None).unwrap_err();
    assert!(e.to_string().contains("vehicle_width_m"), "{e}");
    // Above the critical speed of an oversteering car the robot amplitude is undefined.
    let over = DriverContext {
        understeer_gradient_rad_per_mps2: -0.0075,
        ..ctx()
    };
    assert!(on_center_robot(&over, 30.0, 0.2, 2.0).is_err());
}

#[test]
fn unknown_scenario_lists_valid_names() {
    let e = "lane-change".parse::<ScenarioKind>().unwrap_err();
    assert_eq!(
        e.to_string(),
        "unknown scenario `lane-change`; valid scenarios are: static, dlc, on-center, return, \
         course, sine-steer, brake-in-turn"
    );
}

#[test]
fn return_from_lock_holds_near_lock_at_10_kph() {
    let sc = steerfeel_sim::scenario::return_to_center::return_from_lock().unwrap();
    let DriverSpec::Robot {
        profile,
        release_at_s,
    } = &sc.driver
    else {
        panic!("robot expected");
    };
    let release = release_at_s.unwrap();
    assert!((profile.at(release).0.to_degrees() - 500.0).abs() < 1e-9);
    assert!((sc.nominal_speed_mps() - 10.0 / 3.6).abs() < 1e-12);
    assert!(sc.duration_s >= release + 3.0);
}

#[test]
fn sine_steer_analyses_whole_periods_after_the_settling() {
    use steerfeel_sim::scenario::sine_steer::{sine_frequency_hz, sine_steer, SINE_STEER_CYCLES};
    let style = StyleParams::typical(Style::Normal);
    let sc = standard_scenario(ScenarioKind::SineSteer, &ctx(), &style, None).unwrap();
    assert!((sc.nominal_speed_mps() - 60.0 / 3.6).abs() < 1e-12);
    assert_eq!(sine_frequency_hz(&sc), Some(1.0));
    for f in [0.3, 0.5, 1.0, 2.0, 4.0] {
        let sc = sine_steer(20.0, f, 0.1).unwrap();
        let DriverSpec::Robot { profile, .. } = &sc.driver else {
            panic!("robot expected");
        };
        let window_periods = (sc.analysis_end_s - sc.analysis_start_s) * f;
        assert!((window_periods - SINE_STEER_CYCLES as f64).abs() < 1e-9);
        // The window starts at least 1.5 s after the full amplitude is reached (1 s hold, one
        // period of fade-in), at a whole number of periods, and ends a period before the end.
        let from_sine = (sc.analysis_start_s - profile.start_time_s) * f;
        assert!((from_sine - from_sine.round()).abs() < 1e-9, "{f}");
        assert!(sc.analysis_start_s - 1.0 - 1.0 / f >= 1.5 - 1e-9, "{f}");
        assert!(sc.analysis_end_s + 1.0 / f <= profile.end_time_s() + 1e-9);
        assert!(sc.duration_s >= profile.end_time_s());
    }
    assert!(sine_steer(20.0, 10.0, 0.1).is_err());
    assert!(sine_steer(20.0, 1.0, 0.0).is_err());
    assert!(sine_steer(2.0, 1.0, 0.1).is_err());
}
