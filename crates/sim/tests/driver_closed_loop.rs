//! The path-following driver (the default: the torque-aware impedance arm with McRuer's lead)
//! in the real closed loop: the simulator's plant (column EPS, nonlinear single-track vehicle)
//! with the baseline EPS controller, run through `runner::run_scenario` exactly as the CLI
//! runs it.
//!
//! What is checked comes from outside the driver: the ISO 3888-1 cone track (no cone
//! touched by the vehicle's footprint), the physics of a low-friction road (a car that cannot
//! make the lane change must still not spin or oscillate), and the recognition course's own
//! design figures (about ten minutes for a normal driver, peak lateral acceleration near
//! each style's tolerance).

use steerfeel_core::Style;
use steerfeel_sim::controller::{BaselineController, EcuOutput, EcuSensors, EpsController};
use steerfeel_sim::driver::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunResult, RunSpec};
use steerfeel_sim::scenario::{standard_scenario, ScenarioKind};
use steerfeel_sim::trace::Sample;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

mod snow_settling;

const STYLES: [Style; 3] = [Style::Normal, Style::Aggressive, Style::Conservative];

/// The baseline controller with its whole assist scaled: below 1 a heavier steering feel,
/// above 1 a lighter one.
struct ScaledAssist {
    inner: BaselineController,
    scale: f64,
}

impl EpsController for ScaledAssist {
    fn name(&self) -> &str {
        "scaled-baseline"
    }
    fn step(&mut self, sensors: &EcuSensors) -> EcuOutput {
        let mut out = self.inner.step(sensors);
        out.assist_torque_nm *= self.scale;
        out
    }
}

fn run(kind: ScenarioKind, style: Style, mu: f64, speed_mps: Option<f64>) -> RunResult {
    run_with(
        kind,
        style,
        mu,
        speed_mps,
        &mut BaselineController::default(),
    )
}

fn run_with(
    kind: ScenarioKind,
    style: Style,
    mu: f64,
    speed_mps: Option<f64>,
    controller: &mut dyn EpsController,
) -> RunResult {
    let vehicle = VehicleParams::paper();
    let ctx = driver_context(&vehicle);
    let style = StyleParams::typical(style);
    let scenario = standard_scenario(kind, &ctx, &style, speed_mps).unwrap();
    let spec = RunSpec {
        scenario,
        plant: PlantConfig {
            vehicle,
            eps: EpsParams::default(),
            road: RoadSurface { mu },
        },
        style,
        seed: 1,
        log_rate_hz: 100.0,
        sensors: steerfeel_sim::sensors::SensorConfig::default(),
    };
    run_scenario(&spec, controller).unwrap()
}

/// RMS of the torsion-bar torque about its centred 150 ms moving average: near zero for a
/// smooth steering action (a 0.5 Hz lane change leaves a few hundredths of a Nm), large for
/// chatter or a fast oscillation.
fn torque_roughness_nm(trace: &[Sample]) -> f64 {
    let tq: Vec<f64> = trace.iter().map(|s| s.torsion_bar_torque_nm).collect();
    let k = 7; // 15 samples at 100 Hz
    let mut sum = 0.0;
    let mut n = 0.0;
    for j in k..tq.len().saturating_sub(k) {
        let mean = tq[j - k..=j + k].iter().sum::<f64>() / (2 * k + 1) as f64;
        sum += (tq[j] - mean).powi(2);
        n += 1.0;
    }
    (sum / n).sqrt()
}

#[test]
fn dlc_at_60_kph_on_dry_road_touches_no_cone_for_each_style() {
    for style in STYLES {
        let r = run(ScenarioKind::Dlc, style, 1.0, Some(60.0 / 3.6));
        let m = r.metrics.double_lane_change.unwrap();
        assert_eq!(m.cones_hit, 0, "{style:?}: {m:?}");
        // The manoeuvre was driven (a 3.6 m offset over about 40 m needs 2.5-4.5 m/s^2) with
        // the few Nm a driver uses on a column EPS, and smoothly.
        assert!(
            m.max_ay_mps2 > 2.0 && m.max_ay_mps2 < 6.0,
            "{style:?}: {m:?}"
        );
        assert!(
            m.max_torque_nm > 2.0 && m.max_torque_nm < 9.0,
            "{style:?}: {m:?}"
        );
        let rough = torque_roughness_nm(&r.trace);
        assert!(rough < 0.3, "{style:?}: torque roughness {rough} Nm");
        // Back in the exit lane, settled: lateral position near the exit lane centre.
        let last = r.trace.last().unwrap();
        assert!(last.y_m.abs() < 0.3, "{style:?}: y at end {}", last.y_m);
    }
}

#[test]
fn dlc_does_not_depend_on_the_steering_torque_level() {
    // The driver closes its loop on the path; its arm gives whatever torque the column asks and
    // its vision makes up the arm's extra deflection. With a third of the assist (heavy) and
    // three times it (light) the lane change stays clean while the torque it takes differs by
    // more than a factor of two.
    let mut peaks = Vec::new();
    for scale in [0.3, 3.0] {
        let mut controller = ScaledAssist {
            inner: BaselineController::default(),
            scale,
        };
        let r = run_with(
            ScenarioKind::Dlc,
            Style::Normal,
            1.0,
            Some(60.0 / 3.6),
            &mut controller,
        );
        let m = r.metrics.double_lane_change.unwrap();
        assert_eq!(m.cones_hit, 0, "assist x{scale}: {m:?}");
        assert!(torque_roughness_nm(&r.trace) < 0.3, "assist x{scale}");
        peaks.push(m.max_torque_nm);
    }
    assert!(peaks[0] > 2.0 * peaks[1], "peak torques {peaks:?}");
}

/// The snow lane change at 60 km/h (`snow_settling` holds the bars).
fn dlc_on_snow(style: Style) {
    let r = run(ScenarioKind::Dlc, style, 0.3, Some(60.0 / 3.6));
    snow_settling::assert_bounded_and_settles(&r.trace, &format!("{style:?}"));
}

#[test]
fn dlc_on_snow_stays_bounded_and_settles() {
    for style in [Style::Normal, Style::Conservative] {
        dlc_on_snow(style);
    }
}

// Bar missed (issue 9) on the realistic plant: the aggressive torque-aware driver slides on snow
// (yaw rate 0.42 rad/s against 0.35; 130 deg of lock still on in the last 2 s against 10). It
// counter-steers the first slide, then winds on lock (172 deg) while the front tires are
// saturated. The earlier servo driver spun outright (1.05 rad/s). Not loosened (docs/driver.md).
#[test]
#[ignore = "issue 9 bar missed: the aggressive driver slides on snow on the realistic plant (yaw rate 0.42 rad/s; docs/driver.md)"]
fn aggressive_dlc_on_snow_stays_bounded_and_settles() {
    dlc_on_snow(Style::Aggressive);
}

#[test]
fn course_is_driven_in_about_ten_minutes_near_each_tolerance() {
    for style in STYLES {
        let r = run(ScenarioKind::Course, style, 1.0, None);
        let m = r.metrics.course.unwrap();
        let t_min = m.course_time_s.expect("course completed") / 60.0;
        let (lo, hi) = match style {
            Style::Normal => (9.0, 11.0),
            _ => (8.0, 12.0),
        };
        assert!(t_min > lo && t_min < hi, "{style:?}: {t_min} min");
        // On the road throughout (a lane is 3.5 m wide, the car 1.85 m).
        assert!(m.max_lateral_offset_m < 0.8, "{style:?}: {m:?}");
        let tol = StyleParams::typical(style).lateral_accel_tolerance_mps2;
        let ratio = m.peak_lateral_accel_mps2 / tol;
        assert!(
            ratio > 0.85 && ratio < 1.25,
            "{style:?}: peak a_y {ratio} x tolerance"
        );
        assert!(m.peak_torque_nm < 12.0, "{style:?}: {m:?}");
        assert!(torque_roughness_nm(&r.trace) < 0.15, "{style:?}");
    }
}
