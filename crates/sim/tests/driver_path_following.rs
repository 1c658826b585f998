//! The path-following driver closed around an independent test plant (`driver_support`):
//! it stays on arcs, passes the double lane change, tracks the on-center lane, picks curve
//! speeds from its lateral-acceleration tolerance, and is deterministic.

mod driver_support;

use driver_support::{run, G, IS, LF, LR};
use steerfeel_core::Style;
use steerfeel_sim::driver::{ArmModel, DriverContext, StyleParams};
use steerfeel_sim::metrics::{compute, VehicleFootprint};
use steerfeel_sim::scenario::double_lane_change::double_lane_change;
use steerfeel_sim::scenario::on_center::on_center_path;
use steerfeel_sim::scenario::{
    DriverSpec, Path, PathSegment, Pose, Scenario, ScenarioKind, SpeedControl,
};

fn ctx() -> DriverContext {
    DriverContext::paper_defaults()
}

fn footprint() -> VehicleFootprint {
    VehicleFootprint::from_axles(LF, LR, 0.9, 0.9, 1.85)
}

/// Lateral offset of each sample from `path`, followed along with a windowed projection.
fn offsets(path: &Path, trace: &[steerfeel_sim::trace::Sample]) -> Vec<(f64, f64, f64)> {
    let mut s = path.project(trace[0].x_m, trace[0].y_m).station_m;
    trace
        .iter()
        .map(|smp| {
            let p = path.project_near(smp.x_m, smp.y_m, s, 10.0);
            s = p.station_m;
            (smp.time_s, s, p.lateral_offset_m)
        })
        .collect()
}

fn arc_scenario(radius_m: f64, speed_mps: f64, control: SpeedControl) -> Scenario {
    let path = Path::from_segments(
        0.0,
        0.0,
        0.0,
        &[
            PathSegment::Line { length_m: 50.0 },
            PathSegment::Clothoid {
                length_m: 40.0,
                start_curvature_1pm: 0.0,
                end_curvature_1pm: 1.0 / radius_m,
            },
            PathSegment::Arc {
                length_m: 1.5 * std::f64::consts::PI * radius_m,
                curvature_1pm: 1.0 / radius_m,
            },
            PathSegment::Line { length_m: 300.0 },
        ],
        0.5,
    )
    .unwrap();
    Scenario {
        kind: ScenarioKind::Course,
        name: "arc".into(),
        description: "test arc".into(),
        duration_s: (90.0 + 1.5 * std::f64::consts::PI * radius_m) / speed_mps + 2.0,
        initial_speed_mps: speed_mps,
        speed_control: control,
        initial_steering_wheel_angle_rad: 0.0,
        initial_pose: Pose::default(),
        path: Some(path),
        cones: vec![],
        driver: DriverSpec::PathFollower {
            arm: ArmModel::default(),
        },
        analysis_start_s: 0.0,
        analysis_end_s: f64::INFINITY,
    }
}

#[test]
fn stays_on_a_circular_arc_at_constant_speed() {
    for (radius, speed, style) in [
        (60.0, 13.0, Style::Normal),
        (150.0, 25.0, Style::Aggressive),
        (40.0, 9.0, Style::Conservative),
    ] {
        let sc = arc_scenario(radius, speed, SpeedControl::Cruise { speed_mps: speed });
        let p = StyleParams::typical(style);
        let mut d = sc.build_driver(&ctx(), &p, 1);
        let trace = run(&sc, d.as_mut(), 3.0);
        let path = sc.path.as_ref().unwrap();
        let offs = offsets(path, &trace);
        // In the arc, after 1 s of it.
        let arc_start = 90.0 + speed;
        let arc_end = 90.0 + 1.5 * std::f64::consts::PI * radius;
        let in_arc: Vec<f64> = offs
            .iter()
            .filter(|o| o.1 > arc_start && o.1 < arc_end)
            .map(|o| o.2)
            .collect();
        let worst = in_arc.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let overall = offs.iter().fold(0.0f64, |m, o| m.max(o.2.abs()));
        // Steady-state steering-wheel angle of the linear model vs. the driver's.
        let ay = speed * speed / radius;
        let sw_expected = IS * ((LF + LR) / radius + ctx().understeer_gradient_rad_per_mps2 * ay);
        let mid = trace
            .iter()
            .zip(&offs)
            .filter(|(_, o)| (o.1 - 0.5 * (arc_start + arc_end)).abs() < 5.0)
            .map(|(s, _)| s.steering_wheel_angle_rad)
            .collect::<Vec<_>>();
        let sw_mid = mid.iter().sum::<f64>() / mid.len() as f64;
        eprintln!(
            "R {radius} v {speed} {style:?}: arc max |offset| {worst:.3} m, overall {overall:.3} m, sw {:.1} deg (linear {:.1})",
            sw_mid.to_degrees(),
            sw_expected.to_degrees()
        );
        assert!(worst < 0.35, "R {radius}: {worst}");
        assert!(overall < 0.6, "R {radius}: {overall}");
        assert!((sw_mid / sw_expected - 1.0).abs() < 0.1);
    }
}

#[test]
fn passes_the_double_lane_change_at_60_kph() {
    let sc = double_lane_change(60.0 / 3.6, 1.85).unwrap();
    for style in Style::ALL {
        let p = StyleParams::typical(style);
        let mut d = sc.build_driver(&ctx(), &p, 7);
        let trace = run(&sc, d.as_mut(), 3.0);
        let m = compute(&sc, &trace, &footprint()).unwrap();
        let dlc = m.double_lane_change.unwrap();
        eprintln!(
            "{style:?}: cones {} max ay {:.2} m/s^2 max torque {:.2} Nm",
            dlc.cones_hit, dlc.max_ay_mps2, dlc.max_torque_nm
        );
        // The centre-line S needs about 0.45 g at 60 km/h; a sane driver stays well below the
        // tyre limit and passes the gates with few hits. (The counts are a measurement of this
        // driver model, reported in docs/metrics.md, not a target.)
        assert!(dlc.max_ay_mps2 < 0.8 * G, "{style:?}: {}", dlc.max_ay_mps2);
        assert!(dlc.cones_hit <= 6, "{style:?}: {}", dlc.cones_hit);
        let offs = offsets(sc.path.as_ref().unwrap(), &trace);
        let worst = offs.iter().fold(0.0f64, |m, o| m.max(o.2.abs()));
        assert!(worst < 1.0, "{style:?}: {worst}");
    }
}

#[test]
fn tracks_the_on_center_lane() {
    let sc = on_center_path(100.0 / 3.6, 0.2, 0.2 * G).unwrap();
    let p = StyleParams::typical(Style::Normal);
    let mut d = sc.build_driver(&ctx(), &p, 3);
    let trace = run(&sc, d.as_mut(), 1.5);
    let m = compute(&sc, &trace, &footprint()).unwrap();
    let oc = m.on_center.unwrap();
    eprintln!("{}", m.to_json_pretty());
    // The driver's lateral-position loop has a resonance near 0.3 Hz at 100 km/h, so the 0.2 Hz
    // weave comes out up to ~25 % above the lane's 0.2 g.
    let ratio = oc.peak_lateral_accel_mps2 / (0.2 * G);
    eprintln!("on-center peak ay / 0.2 g = {ratio:.2}");
    assert!((0.9..1.35).contains(&ratio), "{ratio}");
    assert!(oc.torque_gradient_0g_nm_per_g.is_some_and(|g| g > 0.0));
    assert!(oc
        .steering_sensitivity_g_per_100deg
        .is_some_and(|s| s > 0.0));
    let offs = offsets(sc.path.as_ref().unwrap(), &trace);
    let worst = offs.iter().fold(0.0f64, |m, o| m.max(o.2.abs()));
    eprintln!("on-center max |offset| {worst:.3} m");
    assert!(worst < 0.5);
}

#[test]
fn chooses_curve_speed_from_its_tolerance() {
    let radius = 60.0;
    for style in Style::ALL {
        let p = StyleParams::typical(style);
        let sc = arc_scenario(radius, p.straight_speed_mps, SpeedControl::Driver);
        let mut d = sc.build_driver(&ctx(), &p, 11);
        let trace = run(&sc, d.as_mut(), 3.0);
        let offs = offsets(sc.path.as_ref().unwrap(), &trace);
        let arc_mid = 90.0 + 0.75 * std::f64::consts::PI * radius;
        let v_mid: Vec<f64> = trace
            .iter()
            .zip(&offs)
            .filter(|(_, o)| (o.1 - arc_mid).abs() < 10.0)
            .map(|(s, _)| s.speed_mps)
            .collect();
        let v = v_mid.iter().sum::<f64>() / v_mid.len() as f64;
        let expect = (p.lateral_accel_tolerance_mps2 * radius).sqrt();
        eprintln!("{style:?}: arc speed {v:.2} m/s, sqrt(a_tol R) {expect:.2}");
        assert!(
            (v / expect - 1.0).abs() < 0.08,
            "{style:?}: {v} vs {expect}"
        );
    }
}

#[test]
fn same_seed_same_run_other_seed_other_run() {
    let sc = double_lane_change(50.0 / 3.6, 1.85).unwrap();
    let p = StyleParams::typical(Style::Aggressive);
    let a = run(&sc, sc.build_driver(&ctx(), &p, 5).as_mut(), 3.0);
    let b = run(&sc, sc.build_driver(&ctx(), &p, 5).as_mut(), 3.0);
    let c = run(&sc, sc.build_driver(&ctx(), &p, 6).as_mut(), 3.0);
    // Compare without printing whole traces on failure.
    // Compare through Debug text: the NaN columns make `==` false even for equal traces.
    let text = |t: &[steerfeel_sim::trace::Sample]| format!("{t:?}");
    assert!(text(&a) == text(&b), "same seed gave different traces");
    assert!(text(&a) != text(&c), "different seeds gave the same trace");
}
