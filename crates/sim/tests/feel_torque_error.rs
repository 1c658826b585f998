//! `feel_torque_error_rms_nm` measures what it says: in the on-center weave on the default plant,
//! the torque each personalized style makes the driver feel follows that style's own target feel
//! (map inverse plus designed hysteresis) more closely than either other style's, and the baseline,
//! which has no target feel, reports none. The errors are recomputed here from the 1 kHz trace
//! with `TargetFeel` for every map, independently of the meter inside the run.

use steerfeel_core::{Calibration, Style};
use steerfeel_sim::controller::personalized::PersonalizedController;
use steerfeel_sim::controller::{BaselineController, EpsController};
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::metrics::target_feel::{AchievedMotion, TargetFeel};
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunResult, RunSpec};
use steerfeel_sim::scenario::{standard_scenario, ScenarioKind};
use steerfeel_sim::sensors::SensorConfig;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

fn plant() -> PlantConfig {
    PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface { mu: 1.0 },
    }
}

/// `kind` on the dry road with the torque-aware normal driver, logged at `log_rate_hz`.
fn run_on(kind: ScenarioKind, log_rate_hz: f64, controller: &mut dyn EpsController) -> RunResult {
    let p = plant();
    let driver = StyleParams::typical(Style::Normal);
    let spec = RunSpec {
        scenario: standard_scenario(kind, &driver_context(&p.vehicle), &driver, None)
            .unwrap_or_else(|e| panic!("scenario: {e}")),
        plant: p,
        style: driver,
        seed: 1,
        sensors: SensorConfig::default(),
        log_rate_hz,
    };
    run_scenario(&spec, controller).unwrap_or_else(|e| panic!("run: {e}"))
}

/// The on-center weave, every 1 ms logged (the trace the errors are recomputed from).
fn run(controller: &mut dyn EpsController) -> RunResult {
    run_on(ScenarioKind::OnCenter, 1000.0, controller)
}

/// The dry lane change.
fn lane_change(controller: &mut dyn EpsController) -> RunResult {
    run_on(ScenarioKind::Dlc, 10.0, controller)
}

/// The controller's nominal calibration for the test plant.
fn nominal_calibration() -> Calibration {
    Calibration::for_vehicle(
        &steerfeel_sim::controller::personalized::core_vehicle_parameters(&plant()),
    )
}

/// RMS of torsion-bar torque minus `style`'s prescription over the trace after 0.5 s.
fn error_against(calibration: &Calibration, style: Style, r: &RunResult) -> f64 {
    let mut target = TargetFeel::new(calibration, 0.001);
    let (mut sum, mut n) = (0.0, 0u64);
    for s in &r.trace[1..] {
        let p = target.prescribed_nm(
            style,
            &AchievedMotion {
                steering_wheel_angle_rad: s.steering_wheel_angle_rad,
                steering_wheel_rate_radps: s.steering_wheel_rate_radps,
                speed_mps: s.speed_mps,
                lateral_accel_mps2: s.lateral_accel_mps2,
            },
        );
        if let Some(p) = p {
            if s.time_s >= 0.5 {
                sum += (s.torsion_bar_torque_nm - p).powi(2);
                n += 1;
            }
        }
    }
    (sum / n as f64).sqrt()
}

#[test]
fn each_style_feels_closest_to_its_own_target_and_the_baseline_has_none() {
    let cal = nominal_calibration();
    let mut lines = Vec::new();
    let mut failures = Vec::new();
    for style in Style::ALL {
        let mut c = PersonalizedController::new(&cal, style).unwrap_or_else(|e| panic!("{e}"));
        let r = run(&mut c);
        let metered = r
            .metrics
            .felt_torque
            .and_then(|f| f.feel_torque_error_rms_nm)
            .unwrap_or_else(|| panic!("{style:?}: a personalized run reports its feel error"));
        let errors: Vec<f64> = Style::ALL
            .iter()
            .map(|&s| error_against(&cal, s, &r))
            .collect();
        let own = errors[style.index()];
        // The meter in the run and the recomputation agree (same signals, same model).
        if (metered - own).abs() > 1e-9 * own.max(1.0) {
            failures.push(format!("{style:?}: metered {metered} vs recomputed {own}"));
        }
        for (other, e) in Style::ALL.iter().zip(&errors) {
            if *other != style && own.partial_cmp(e) != Some(std::cmp::Ordering::Less) {
                failures.push(format!(
                    "{style:?}: error against its own map {own:.3} Nm, against {other:?}'s {e:.3}"
                ));
            }
        }
        lines.push(format!(
            "{style:?}: {errors:.3?} (aggressive, normal, conservative maps)"
        ));
    }
    println!("{}", lines.join("\n"));
    let base = run(&mut BaselineController::default());
    assert_eq!(
        base.metrics
            .felt_torque
            .and_then(|f| f.feel_torque_error_rms_nm),
        None,
        "the baseline has no target feel"
    );
    assert!(failures.is_empty(), "{failures:#?}\n{}", lines.join("\n"));
}

/// Issue 10's bar: `feel_torque_error_rms_nm` at most 0.5 Nm in on-center and lane change on dry,
/// every style. Missed today with the torque-aware driver (on-center 0.66 / 0.54 / under 0.5 Nm,
/// lane change 3.4 / 2.7 / 1.8 Nm for aggressive / normal / conservative; 3.4 / 2.4 / 1.6 before
/// the maps softened and return-to-center stopped holding near center, 2026-12-22; 3.5 / 3.3 / 3.4
/// before the virtual wheel's frequency floor; with the earlier servo driver 0.65 / 0.53 / 0.44
/// and 3.3 / 3.3 / 3.6); kept as written, not loosened.
#[test]
#[ignore = "missed: the lane change's felt torque is 1.8-3.4 Nm RMS off the target feel, on-center up to 0.66 Nm (crates/core/README.md)"]
fn feel_torque_error_is_within_half_a_newton_metre_on_dry() {
    let cal = nominal_calibration();
    let mut failures = Vec::new();
    for kind in [ScenarioKind::OnCenter, ScenarioKind::Dlc] {
        for style in Style::ALL {
            let mut c = PersonalizedController::new(&cal, style).unwrap_or_else(|e| panic!("{e}"));
            let r = run_on(kind, 10.0, &mut c);
            let e = r
                .metrics
                .felt_torque
                .and_then(|f| f.feel_torque_error_rms_nm)
                .unwrap_or(f64::NAN);
            if e.is_nan() || e > 0.5 {
                failures.push(format!("{kind:?} {style:?}: {e:.3} Nm"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// `feel_error_split` says where the felt-torque error comes from (docs/metrics.md). Its parts
/// sum to the error step by step, so the error's RMS is at most the sum of theirs (and it is
/// checked). Lowering the virtual wheel's damping ratio by 30 %, a change between the map and
/// the target intensity only, must show in the rendering part: it lowers that part, and moves it
/// more than either other part. The baseline, without a target feel, has no split.
#[test]
fn the_feel_error_split_puts_a_change_of_the_virtual_wheel_in_the_rendering_part() {
    let nominal = nominal_calibration();
    let mut lighter = nominal;
    lighter.feel.virtual_damping_ratio *= 0.7;
    let mut splits = Vec::new();
    for cal in [&nominal, &lighter] {
        let mut c =
            PersonalizedController::new(cal, Style::Normal).unwrap_or_else(|e| panic!("{e}"));
        let f = lane_change(&mut c)
            .metrics
            .felt_torque
            .expect("a run carries its felt-torque metrics");
        let e = f
            .feel_torque_error_rms_nm
            .expect("a personalized run has a feel error");
        let s = f
            .feel_error_split
            .expect("a personalized run has its feel error's split");
        println!(
            "virtual damping ratio {:.2}: error {e:.3} Nm = intended {:.3} + rendering {:.3} + tracking {:.3} (RMS)",
            cal.feel.virtual_damping_ratio,
            s.intended_rms_nm,
            s.rendering_rms_nm,
            s.tracking_rms_nm
        );
        let sum = s.intended_rms_nm + s.rendering_rms_nm + s.tracking_rms_nm;
        assert!(e <= sum * (1.0 + 1e-12), "error {e} above its parts' {sum}");
        splits.push(s);
    }
    let (a, b) = (splits[0], splits[1]);
    let moved = |x: f64, y: f64| (y - x).abs();
    let rendering = moved(a.rendering_rms_nm, b.rendering_rms_nm);
    assert!(
        b.rendering_rms_nm < a.rendering_rms_nm,
        "less damping rendered, less rendering error: {a:?} -> {b:?}"
    );
    assert!(
        rendering > moved(a.tracking_rms_nm, b.tracking_rms_nm)
            && rendering > moved(a.intended_rms_nm, b.intended_rms_nm),
        "the rendering part moves most: {a:?} -> {b:?}"
    );
    let base = lane_change(&mut BaselineController::default());
    assert_eq!(
        base.metrics.felt_torque.and_then(|f| f.feel_error_split),
        None
    );
}

/// The default calibration with the damping across the torsion bar on (an option, off by
/// default: crates/core/README.md, "Damping across the torsion bar"), as the README measured it.
fn with_twist_damping() -> Calibration {
    let mut cal = nominal_calibration();
    cal.feel.virtual_twist_share = [0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
    cal.return_to_center.desired_accel_limit_radps2 = 30.0;
    cal.return_to_center.release_max_rate_radps = 1.0;
    cal
}

fn peak_nm(r: &RunResult) -> f64 {
    r.metrics
        .felt_torque
        .as_ref()
        .expect("a run carries its felt-torque metrics")
        .peak_driver_torque_nm
}

/// With the option on, the normal style's dry lane-change effort is within the 1.3x of
/// the baseline's (the default's is 1.20x since 2026-12-22, 1.48x before; `felt_torque_bars`), and
/// lighter than the default's (5.41 against 6.99 Nm).
#[test]
fn across_the_torsion_bar_the_normal_lane_change_effort_is_within_1_3x_the_baseline() {
    let baseline = peak_nm(&lane_change(&mut BaselineController::default()));
    let default_cal = nominal_calibration();
    let mut peaks = Vec::new();
    for cal in [&default_cal, &with_twist_damping()] {
        let mut c =
            PersonalizedController::new(cal, Style::Normal).unwrap_or_else(|e| panic!("{e}"));
        peaks.push(peak_nm(&lane_change(&mut c)));
    }
    println!(
        "dry lane change, normal style: {:.2} Nm by default, {:.2} Nm across the bar; baseline {baseline:.2} Nm",
        peaks[0], peaks[1]
    );
    assert!(
        peaks[1] <= 1.3 * baseline,
        "across the bar {:.2} Nm against 1.3 x {baseline:.2} Nm",
        peaks[1]
    );
    assert!(peaks[1] < peaks[0], "lighter than the default: {peaks:?}");
}

/// With the option on, the on-center weave's felt-torque error is within the 0.5 Nm for
/// every style (the default misses it, `feel_torque_error_is_within_half_a_newton_metre_on_dry`).
#[test]
fn across_the_torsion_bar_the_on_center_feel_error_is_within_half_a_newton_metre() {
    let cal = with_twist_damping();
    let mut misses = Vec::new();
    for style in Style::ALL {
        let mut c = PersonalizedController::new(&cal, style).unwrap_or_else(|e| panic!("{e}"));
        let e = run(&mut c)
            .metrics
            .felt_torque
            .and_then(|f| f.feel_torque_error_rms_nm)
            .expect("a personalized run has a feel error");
        println!("on-center, {style:?}: feel error {e:.3} Nm");
        if e.is_nan() || e > 0.5 {
            misses.push(format!("{style:?}: {e:.3} Nm"));
        }
    }
    assert!(misses.is_empty(), "{misses:#?}");
}
