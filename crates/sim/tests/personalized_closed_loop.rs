//! The personalized controller of `steerfeel-core` in closed loop with the simulator's own plant,
//! steering robot and path-following driver, calibrated from the plant's parameters the way
//! `steerfeel simulate --controller personalized` does it. The bars are the physical ones of the
//! feature (tracking, style ordering, credible parking torque, return-to-center, stability on wet and
//! snowy roads); one run per style and scenario, grouped so each test stays short.

use steerfeel_core::Style;
use steerfeel_sim::controller::personalized::PersonalizedController;
use steerfeel_sim::controller::personalized_mpc::PersonalizedMpcController;
use steerfeel_sim::controller::BaselineController;
use steerfeel_sim::controller::{EcuOutput, EcuSensors, EpsController};
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::metrics::RunMetrics;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunResult, RunSpec};
use steerfeel_sim::scenario::{return_to_center, standard_scenario, ScenarioKind};
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

fn spec(kind: ScenarioKind, mu: f64, speed_mps: Option<f64>) -> RunSpec {
    let vehicle = VehicleParams::paper();
    let style = StyleParams::typical(Style::Normal);
    let ctx = driver_context(&vehicle);
    let scenario = match standard_scenario(kind, &ctx, &style, speed_mps) {
        Ok(s) => s,
        Err(e) => panic!("scenario: {e}"),
    };
    RunSpec {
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
    }
}

fn run_with(spec: &RunSpec, controller: &mut dyn EpsController) -> RunResult {
    match run_scenario(spec, controller) {
        Ok(r) => r,
        Err(e) => panic!("run: {e}"),
    }
}

fn run(kind: ScenarioKind, style: Style, mu: f64, speed_mps: Option<f64>) -> RunResult {
    let s = spec(kind, mu, speed_mps);
    let mut c = match PersonalizedController::for_plant(&s.plant, style) {
        Ok(c) => c,
        Err(e) => panic!("calibration: {e}"),
    };
    run_with(&s, &mut c)
}

fn nrmse(m: &RunMetrics) -> f64 {
    m.tracking
        .and_then(|t| t.ay_tracking_nrmse)
        .unwrap_or(f64::INFINITY)
}

/// Over `[t0, t1]`: the largest |steering-wheel angle|, and half its peak-to-peak swing (the
/// amplitude of any oscillation left), rad.
fn tail_motion(r: &RunResult, t0: f64, t1: f64) -> (f64, f64) {
    let mut peak: f64 = 0.0;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in r.trace.iter().filter(|s| s.time_s >= t0 && s.time_s <= t1) {
        let a = s.steering_wheel_angle_rad;
        peak = peak.max(a.abs());
        lo = lo.min(a);
        hi = hi.max(a);
    }
    (peak, 0.5 * (hi - lo))
}

#[test]
fn on_center_robot_tracks_and_orders_the_styles_on_every_road() {
    for mu in [1.0, 0.5, 0.3] {
        let mut gradients = vec![];
        for style in Style::ALL {
            let r = run(ScenarioKind::OnCenter, style, mu, None);
            let oc = r.metrics.on_center.expect("on-center metrics");
            let e = nrmse(&r.metrics);
            assert!(e <= 0.10, "{style:?} mu {mu}: nrmse {e}");
            let g = oc.torque_gradient_0g_nm_per_g.expect("gradient");
            // The achieved relation follows the map: within 25 % of the preset's 0 g gradient on
            // dry and wet roads (on snow the 0.2 g weave is a third of the grip, and the measured
            // gradient drops further; there only the ordering is asserted).
            let preset = match style {
                Style::Aggressive => 27.0,
                Style::Normal => 19.0,
                Style::Conservative => 13.0,
            };
            if mu >= 0.5 {
                assert!(
                    (g / preset - 1.0).abs() < 0.25,
                    "{style:?} mu {mu}: gradient {g} vs map {preset}"
                );
            }
            gradients.push((style, g));
        }
        let g = |s: Style| {
            gradients
                .iter()
                .find(|(x, _)| *x == s)
                .map(|p| p.1)
                .unwrap()
        };
        assert!(
            g(Style::Aggressive) > 1.2 * g(Style::Normal)
                && g(Style::Normal) > 1.2 * g(Style::Conservative),
            "mu {mu}: {gradients:?}"
        );
    }
}

#[test]
fn personalized_differs_from_the_baseline_where_the_styles_say() {
    let s = spec(ScenarioKind::OnCenter, 1.0, None);
    let base = run_with(&s, &mut BaselineController::default());
    let gb = base
        .metrics
        .on_center
        .and_then(|m| m.torque_gradient_0g_nm_per_g)
        .expect("baseline gradient");
    let conservative = run(ScenarioKind::OnCenter, Style::Conservative, 1.0, None);
    let gc = conservative
        .metrics
        .on_center
        .and_then(|m| m.torque_gradient_0g_nm_per_g)
        .expect("gradient");
    // The light preset is clearly lighter than the conventional boost curve.
    assert!(gc < 0.7 * gb, "conservative {gc} vs baseline {gb}");
}

#[test]
fn parking_torque_is_credible_for_every_style() {
    for style in Style::ALL {
        let r = run(ScenarioKind::Static, style, 1.0, None);
        let m = r.metrics.static_steering.expect("static metrics");
        assert!(
            (2.0..=8.0).contains(&m.peak_torque_nm),
            "{style:?}: peak {} Nm",
            m.peak_torque_nm
        );
        assert!(
            m.peak_angle_deg > 350.0,
            "{style:?}: reached {}",
            m.peak_angle_deg
        );
    }
}

#[test]
fn released_at_35_kph_returns_within_10_deg_in_3_s_on_every_road() {
    for mu in [1.0, 0.5, 0.3] {
        for style in Style::ALL {
            let r = run(ScenarioKind::Return, style, mu, None);
            let m = r.metrics.return_to_center.expect("return metrics");
            assert!(
                m.residual_angle_deg_3s.abs() <= 10.0,
                "{style:?} mu {mu}: {}",
                m.residual_angle_deg_3s
            );
            assert!(
                m.overshoot_deg <= 5.0,
                "{style:?} mu {mu}: overshoot {}",
                m.overshoot_deg
            );
            // Hands off after the return: no sustained oscillation in the last second (the run ends
            // 20.5 s after the release).
            let end = r.trace.last().map(|s| s.time_s).unwrap_or(0.0);
            let (peak, swing) = tail_motion(&r, end - 1.0, end);
            assert!(
                swing < 0.25f64.to_radians() && peak < 1f64.to_radians(),
                "{style:?} mu {mu}: {} deg off center, swinging {} deg at the end",
                peak.to_degrees(),
                swing.to_degrees()
            );
        }
    }
}

#[test]
fn hands_off_at_100_kph_settles_without_sustained_oscillation() {
    for mu in [1.0, 0.5, 0.3] {
        for style in Style::ALL {
            let s = RunSpec {
                scenario: match return_to_center::return_to_center(100.0 / 3.6, 20f64.to_radians())
                {
                    Ok(s) => s,
                    Err(e) => panic!("scenario: {e}"),
                },
                ..spec(ScenarioKind::Return, mu, None)
            };
            let mut c = match PersonalizedController::for_plant(&s.plant, style) {
                Ok(c) => c,
                Err(e) => panic!("calibration: {e}"),
            };
            let r = run_with(&s, &mut c);
            let m = r.metrics.return_to_center.expect("return metrics");
            assert!(
                m.overshoot_deg <= 5.0,
                "{style:?} mu {mu}: overshoot {}",
                m.overshoot_deg
            );
            let end = r.trace.last().map(|s| s.time_s).unwrap_or(0.0);
            let (peak, swing) = tail_motion(&r, end - 1.0, end);
            assert!(
                swing < 0.25f64.to_radians() && peak < 2f64.to_radians(),
                "{style:?} mu {mu}: {} deg off center, swinging {} deg at the end",
                peak.to_degrees(),
                swing.to_degrees()
            );
        }
    }
}

#[test]
fn double_lane_change_with_the_path_follower_tracks_on_dry_road() {
    for style in Style::ALL {
        let r = run(ScenarioKind::Dlc, style, 1.0, None);
        let e = nrmse(&r.metrics);
        assert!(e <= 0.10, "{style:?}: nrmse {e}");
        let m = r.metrics.double_lane_change.expect("dlc metrics");
        assert!(m.max_torque_nm < 40.0, "{style:?}: {} Nm", m.max_torque_nm);
    }
}

/// The personalized controller, recording what its vehicle loop does.
struct Recording {
    inner: PersonalizedController,
    max_integral_mps2: f64,
    min_grip: f64,
    max_torque_nm: f64,
    faults: usize,
}

impl EpsController for Recording {
    fn name(&self) -> &str {
        "personalized-recording"
    }

    fn step(&mut self, sensors: &EcuSensors) -> EcuOutput {
        let out = self.inner.step(sensors);
        if let Some(o) = self.inner.last_output() {
            self.max_integral_mps2 = self.max_integral_mps2.max(o.vehicle_i_mps2.abs());
            self.min_grip = self.min_grip.min(o.grip_factor);
            if matches!(o.status, steerfeel_core::Status::Fault(_)) {
                self.faults += 1;
            }
        }
        self.max_torque_nm = self.max_torque_nm.max(sensors.torsion_bar_torque_nm.abs());
        out
    }
}

#[test]
fn snowy_road_beyond_grip_does_not_wind_up_the_vehicle_loop() {
    // Robot weave at 80 km/h, 0.2 Hz, asking for 3.5 m/s^2 on mu 0.3 (about 2.9 m/s^2 of grip):
    // the tire saturates on every peak.
    let base = spec(ScenarioKind::OnCenter, 0.3, None);
    let ctx = driver_context(&base.plant.vehicle);
    let scenario =
        match steerfeel_sim::scenario::on_center::on_center_robot(&ctx, 80.0 / 3.6, 0.2, 3.5) {
            Ok(s) => s,
            Err(e) => panic!("scenario: {e}"),
        };
    let s = RunSpec { scenario, ..base };
    for style in Style::ALL {
        let inner = match PersonalizedController::for_plant(&s.plant, style) {
            Ok(c) => c,
            Err(e) => panic!("calibration: {e}"),
        };
        let mut c = Recording {
            inner,
            max_integral_mps2: 0.0,
            min_grip: 1.0,
            max_torque_nm: 0.0,
            faults: 0,
        };
        let r = run_with(&s, &mut c);
        let peak = r
            .trace
            .iter()
            .fold(0.0f64, |m, x| m.max(x.lateral_accel_mps2.abs()));
        assert!(peak < 3.2, "{style:?}: the road must saturate, peak {peak}");
        assert!(
            c.min_grip < 0.2,
            "{style:?}: grip check never saw saturation (least grip factor {})",
            c.min_grip
        );
        // The integrator stays far from its 2 m/s^2 limit, the driver torque stays plausible, no
        // fault, and the torque shows no fast oscillation (sample-to-sample change at 100 Hz).
        assert!(
            c.max_integral_mps2 < 0.5,
            "{style:?}: I {}",
            c.max_integral_mps2
        );
        assert!(c.max_torque_nm < 15.0, "{style:?}: {} Nm", c.max_torque_nm);
        assert_eq!(c.faults, 0, "{style:?}");
        let jumps = r.trace.windows(2).fold(0.0f64, |m, w| {
            m.max((w[1].torsion_bar_torque_nm - w[0].torsion_bar_torque_nm).abs())
        });
        assert!(jumps < 1.0, "{style:?}: torque jumps {jumps} Nm in 10 ms");
    }
}

#[test]
fn mpc_tracker_gives_the_same_feel_as_the_pid() {
    // The MPC tracks the steering-wheel angle; the core's reference is a column angle. With the
    // twist accounted for, the on-center feel is the PID's within a few per cent.
    let s = spec(ScenarioKind::OnCenter, 1.0, None);
    let mut mpc = match PersonalizedMpcController::for_plant(&s.plant, Style::Normal) {
        Ok(c) => c,
        Err(e) => panic!("mpc: {e}"),
    };
    let m = run_with(&s, &mut mpc).metrics;
    let p = run(ScenarioKind::OnCenter, Style::Normal, 1.0, None).metrics;
    let e = nrmse(&m);
    assert!(e <= 0.10, "nrmse {e}");
    let g = |x: &RunMetrics| {
        x.on_center
            .and_then(|o| o.torque_gradient_0g_nm_per_g)
            .expect("gradient")
    };
    let t = |x: &RunMetrics| {
        x.on_center
            .and_then(|o| o.torque_at_0p1g_nm)
            .expect("torque")
    };
    assert!((g(&m) / g(&p) - 1.0).abs() < 0.1, "{} vs {}", g(&m), g(&p));
    assert!((t(&m) / t(&p) - 1.0).abs() < 0.1, "{} vs {}", t(&m), t(&p));
}

/// Released from 90 deg at 60 km/h on dry (5.4 m/s^2, within grip), the wheel comes back without
/// running away for every style: it overshoots center no more than with the baseline (67 deg
/// measured) and ends within 2 deg of center. A released wheel's loop that is only conditionally
/// stable fails here (the damping-across-the-bar option swung the wheel to +556 deg with 63 Nm:
/// crates/core/README.md, "Damping across the torsion bar"); no other test releases the wheel
/// from a large angle at this speed.
#[test]
fn released_from_90_deg_at_60_kph_the_wheel_returns_no_worse_than_the_baseline() {
    let s = RunSpec {
        scenario: match return_to_center::return_to_center(60.0 / 3.6, 90f64.to_radians()) {
            Ok(s) => s,
            Err(e) => panic!("scenario: {e}"),
        },
        ..spec(ScenarioKind::Return, 1.0, None)
    };
    let overshoot = |r: &RunResult| {
        r.metrics
            .return_to_center
            .as_ref()
            .expect("return metrics")
            .overshoot_deg
    };
    let baseline = overshoot(&run_with(&s, &mut BaselineController::default()));
    let mut misses = Vec::new();
    for style in Style::ALL {
        let mut c = match PersonalizedController::for_plant(&s.plant, style) {
            Ok(c) => c,
            Err(e) => panic!("calibration: {e}"),
        };
        let r = run_with(&s, &mut c);
        let m = r.metrics.return_to_center.expect("return metrics");
        let residual = m
            .residual_angle_deg_20s
            .expect("the return scenario runs 20 s");
        println!(
            "{style:?}: overshoot {:.1} deg (baseline {baseline:.1}), residual after 20 s {residual:.2} deg",
            m.overshoot_deg
        );
        if !(m.overshoot_deg <= baseline && residual.abs() <= 2.0) {
            misses.push(format!(
                "{style:?}: overshoot {:.1} deg (baseline {baseline:.1}), residual {residual:.2} deg",
                m.overshoot_deg
            ));
        }
    }
    assert!(misses.is_empty(), "{misses:#?}");
}
