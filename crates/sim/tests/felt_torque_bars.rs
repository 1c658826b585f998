//! Issue 10's no-limit-cycle bars on the default plant, with the PID tracker: for every style, on dry,
//! wet and snow, in the on-center weave at its default speed and at 60 and 130 km/h,
//! `torque_ripple_rms_nm` <= 1.5 x the baseline's in the same conditions + 0.02 Nm, and
//! `assist_rate_max_nm_per_s` <= 1 000 Nm/s; and the same bars in the lane change at its default
//! speed on dry, wet and snow (`crates/core/README.md`, "The grip factor's two stages"); and both
//! again with the MPC tracker. Then the effort bars of the lane change: the styles' peak driver
//! torques ordered, and the normal style's at most 1.3x the baseline's; and the low-grip bar: no
//! more cones than the baseline on wet and snow.

use steerfeel_core::Style;
use steerfeel_sim::compare::Tracker;
use steerfeel_sim::controller::{BaselineController, EpsController};
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::metrics::FeltTorqueMetrics;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunResult, RunSpec};
use steerfeel_sim::scenario::{standard_scenario, ScenarioKind};
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

fn run(
    kind: ScenarioKind,
    mu: f64,
    speed_mps: Option<f64>,
    controller: &mut dyn EpsController,
) -> RunResult {
    let vehicle = VehicleParams::paper();
    let style = StyleParams::typical(Style::Normal);
    let scenario = match standard_scenario(kind, &driver_context(&vehicle), &style, speed_mps) {
        Ok(s) => s,
        Err(e) => panic!("scenario: {e}"),
    };
    let spec = RunSpec {
        scenario,
        plant: PlantConfig {
            vehicle,
            eps: EpsParams::default(),
            road: RoadSurface { mu },
        },
        style,
        seed: 1,
        // The felt-torque metrics see every 1 ms step whatever the log rate.
        log_rate_hz: 10.0,
        sensors: steerfeel_sim::sensors::SensorConfig::default(),
    };
    match run_scenario(&spec, controller) {
        Ok(r) => r,
        Err(e) => panic!("run: {e}"),
    }
}

fn felt(
    kind: ScenarioKind,
    mu: f64,
    speed_mps: Option<f64>,
    controller: &mut dyn EpsController,
) -> FeltTorqueMetrics {
    match run(kind, mu, speed_mps, controller).metrics.felt_torque {
        Some(f) => f,
        None => panic!("a run always carries its felt-torque metrics"),
    }
}

fn personalized(plant: &PlantConfig, style: Style, tracker: Tracker) -> Box<dyn EpsController> {
    match tracker.controller(plant, style) {
        Ok(c) => c,
        Err(e) => panic!("calibration: {e}"),
    }
}

/// Every style against the baseline in the same conditions; the runs that miss a bar.
fn misses(
    kind: ScenarioKind,
    mus: &[f64],
    speeds: &[Option<f64>],
    tracker: Tracker,
) -> Vec<String> {
    let plant = PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface { mu: 1.0 },
    };
    let mut failures = Vec::new();
    for &mu in mus {
        for &speed in speeds {
            let base = felt(kind, mu, speed, &mut BaselineController::default());
            for style in Style::ALL {
                let mut c = personalized(&plant, style, tracker);
                let f = felt(kind, mu, speed, c.as_mut());
                let ripple_bar = 1.5 * base.torque_ripple_rms_nm + 0.02;
                let line = format!(
                    "{tracker:?} {kind:?} mu {mu} speed {speed:?} {style:?}: ripple {:.4} (bar {ripple_bar:.4}), rate {:.0}",
                    f.torque_ripple_rms_nm, f.assist_rate_max_nm_per_s
                );
                eprintln!("{line}");
                if !(f.torque_ripple_rms_nm <= ripple_bar && f.assist_rate_max_nm_per_s <= 1000.0) {
                    failures.push(line);
                }
            }
        }
    }
    failures
}

#[test]
fn on_center_has_no_limit_cycle_for_any_style_road_or_speed() {
    let failures = misses(
        ScenarioKind::OnCenter,
        &[1.0, 0.5, 0.3],
        &[None, Some(60.0 / 3.6), Some(130.0 / 3.6)],
        Tracker::Pid,
    );
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn lane_change_has_no_limit_cycle_on_dry_and_wet_for_any_style() {
    let failures = misses(ScenarioKind::Dlc, &[1.0, 0.5], &[None], Tracker::Pid);
    assert!(failures.is_empty(), "{failures:#?}");
}

// On snow the grip-limit handover carries it (crates/core/README.md, "At the grip limit"): before
// it, with the torque-aware driver, ripple 0.24 / 0.18 / 0.23 Nm and assist rate 6 340 / 2 051 /
// 2 261 Nm/s (aggressive / normal / conservative; bar 0.171 Nm, 1 000 Nm/s).
#[test]
fn lane_change_has_no_limit_cycle_on_snow_for_any_style() {
    let failures = misses(ScenarioKind::Dlc, &[0.3], &[None], Tracker::Pid);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn with_the_mpc_tracker_on_center_has_no_limit_cycle_either() {
    let failures = misses(
        ScenarioKind::OnCenter,
        &[1.0, 0.5, 0.3],
        &[None, Some(60.0 / 3.6), Some(130.0 / 3.6)],
        Tracker::Mpc,
    );
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn with_the_mpc_tracker_the_lane_change_on_dry_and_wet_has_no_limit_cycle_either() {
    let failures = misses(ScenarioKind::Dlc, &[1.0, 0.5], &[None], Tracker::Mpc);
    assert!(failures.is_empty(), "{failures:#?}");
}

// With the grip-limit handover (before it ripple 0.18-0.26 Nm, rate up to 2 438 Nm/s).
#[test]
fn with_the_mpc_tracker_the_lane_change_on_snow_has_no_limit_cycle_either() {
    let failures = misses(ScenarioKind::Dlc, &[0.3], &[None], Tracker::Mpc);
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The lane change at its default speed on road `mu` with the same (normal, torque-aware) driver for
/// every controller: the peak driver torque of each style (in [`Style::ALL`] order) and the
/// baseline's. The driver and the path are the same, so the lateral acceleration is matched.
fn lane_change_peaks(mu: f64, tracker: Tracker) -> ([f64; 3], f64) {
    let plant = PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface { mu: 1.0 },
    };
    let base = felt(
        ScenarioKind::Dlc,
        mu,
        None,
        &mut BaselineController::default(),
    );
    let peaks = Style::ALL.map(|style| {
        let mut c = personalized(&plant, style, tracker);
        felt(ScenarioKind::Dlc, mu, None, c.as_mut()).peak_driver_torque_nm
    });
    eprintln!(
        "{tracker:?} lane change mu {mu}: peak driver torque aggressive {:.2} / normal {:.2} / conservative {:.2} Nm, baseline {:.2} Nm (normal {:.2}x)",
        peaks[Style::Aggressive.index()],
        peaks[Style::Normal.index()],
        peaks[Style::Conservative.index()],
        base.peak_driver_torque_nm,
        peaks[Style::Normal.index()] / base.peak_driver_torque_nm
    );
    (peaks, base.peak_driver_torque_nm)
}

/// Issue 10's effort order: in the lane change on dry, wet and snow, with both trackers, the peak
/// driver torque is ordered aggressive > normal > conservative.
#[test]
fn lane_change_effort_is_ordered_by_style_on_every_road() {
    let mut failures = Vec::new();
    for tracker in Tracker::ALL {
        for mu in [1.0, 0.5, 0.3] {
            let (p, _) = lane_change_peaks(mu, tracker);
            let [a, n, c] =
                [Style::Aggressive, Style::Normal, Style::Conservative].map(|s| p[s.index()]);
            if !(a > n && n > c) {
                failures.push(format!("{tracker:?} mu {mu}: {a:.2} / {n:.2} / {c:.2} Nm"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

// Issue 10, "Effort": the normal style's lane-change peak is at most 1.3x the baseline's on every
// road with both trackers. Met since 2026-12-22 (PID 1.20 / 1.21 / 1.08x, MPC 1.21 / 1.21 /
// 1.07x, dry / wet / snow) by two changes (crates/core/README.md, "Lane-change effort"): the
// normal and conservative maps soften with intensity as the car's own assist does, and
// return-to-center no longer engages on a wheel held within 1 deg of center, so the driver who
// turns in from a held straight no longer pushes against its hold. Before: 1.47 / 1.46 / 1.51x
// (PID) and 1.38 / 1.40 / 1.42x (MPC).
#[test]
fn lane_change_effort_of_the_normal_style_is_near_the_baseline_on_every_road() {
    let mut failures = Vec::new();
    for tracker in Tracker::ALL {
        for mu in [1.0, 0.5, 0.3] {
            let (p, base) = lane_change_peaks(mu, tracker);
            let n = p[Style::Normal.index()];
            if n > 1.3 * base {
                failures.push(format!(
                    "{tracker:?} mu {mu}: normal {n:.2} Nm against 1.3 x {base:.2} Nm"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Cones of the lane change at its default speed on road `mu` (same normal driver): each style's
/// with `tracker` that hit more than the baseline's.
fn cone_misses(mu: f64, tracker: Tracker) -> Vec<String> {
    let plant = PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface { mu: 1.0 },
    };
    let cones = |c: &mut dyn EpsController| match run(ScenarioKind::Dlc, mu, None, c)
        .metrics
        .double_lane_change
    {
        Some(m) => m.cones_hit,
        None => panic!("a lane change carries its metrics"),
    };
    let base = cones(&mut BaselineController::default());
    let mut failures = Vec::new();
    for style in Style::ALL {
        let n = cones(personalized(&plant, style, tracker).as_mut());
        eprintln!("{tracker:?} lane change mu {mu} {style:?}: {n} cones, baseline {base}");
        if n > base {
            failures.push(format!(
                "{tracker:?} mu {mu} {style:?}: {n} cones against {base}"
            ));
        }
    }
    failures
}

/// Issue 10, "Low grip": on mu 0.5 the personalized controller hits no more cones than the
/// baseline with the same driver, every style, both trackers.
#[test]
fn wet_lane_change_hits_no_more_cones_than_the_baseline() {
    let failures: Vec<String> = Tracker::ALL
        .iter()
        .flat_map(|&t| cone_misses(0.5, t))
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Issue 10, "Low grip": on mu 0.3 the same, every style, both trackers. Met since the grip-limit
/// handover engages at a grip factor of 0.15 (6 cones everywhere, the baseline's 6); engaging at
/// 0.05 the styles hit 8 / 7 / 7 with the PID and 8 / 7 / 6 with the MPC, and before the handover
/// 8 / 8 / 8 (crates/core/README.md, "At the grip limit").
#[test]
fn snowy_lane_change_hits_no_more_cones_than_the_baseline() {
    let failures: Vec<String> = Tracker::ALL
        .iter()
        .flat_map(|&t| cone_misses(0.3, t))
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}
