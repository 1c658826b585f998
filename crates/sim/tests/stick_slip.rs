//! Stick-slip friction in the column: the friction element alone on one inertia, and the
//! hands-off return at 35 km/h with the baseline controller, where the wheel must stop where the
//! breakaway torque balances the restoring stiffness at the column (derivation in
//! `docs/plant.md`, "Where a released wheel stops").

use steerfeel_core::Style;
use steerfeel_sim::controller::{interp, BaselineConfig, BaselineController};
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::eps::{EpsParams, FrictionModel, FrictionParams};
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunResult, RunSpec};
use steerfeel_sim::scenario::{standard_scenario, ScenarioKind};
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

const DT_S: f64 = 0.001;

/// One inertia (the column's) under a constant torque and the friction element, RK4 at 1 ms like
/// the plant. Returns (angle, rate, friction) every step.
fn slide(friction: &FrictionParams, applied_nm: f64, steps: usize) -> Vec<(f64, f64, f64)> {
    let j = EpsParams::default().column_inertia_kg_m2;
    let accel = |w: f64| (applied_nm - friction.torque_nm(w, applied_nm, j)) / j;
    let (mut th, mut w) = (0.0, 0.0);
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        let k1 = accel(w);
        let k2 = accel(w + 0.5 * DT_S * k1);
        let k3 = accel(w + 0.5 * DT_S * k2);
        let k4 = accel(w + DT_S * k3);
        th += DT_S * w + DT_S * DT_S / 6.0 * (k1 + k2 + k3);
        let w_next = w + DT_S / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        w = friction.settle_rate_radps(w, w_next);
        out.push((th, w, friction.torque_nm(w, applied_nm, j)));
    }
    out
}

#[test]
fn friction_element_holds_below_breakaway_and_slides_at_the_coulomb_level_above() {
    let f = FrictionParams::stick_slip();
    assert!(f.breakaway_nm > f.coulomb_nm);
    let j = EpsParams::default().column_inertia_kg_m2;
    // Below breakaway, both signs: no motion at all, friction equal to the applied torque.
    for applied in [0.5, -0.9, 0.99 * f.breakaway_nm, -0.99 * f.breakaway_nm] {
        for &(th, w, fr) in &slide(&f, applied, 2000) {
            assert_eq!((th, w), (0.0, 0.0), "applied {applied} Nm moved the column");
            assert_eq!(fr, applied);
        }
    }
    // Above breakaway: it slides, and once out of the stick window the friction is the Coulomb
    // level against the motion, so the column accelerates at (applied - coulomb) / inertia.
    for applied in [1.05 * f.breakaway_nm, -2.0] {
        let run = slide(&f, applied, 1000);
        let (_, w_end, fr_end) = run[run.len() - 1];
        assert_eq!(
            fr_end,
            f.coulomb_nm * applied.signum(),
            "applied {applied} Nm"
        );
        let (_, w_half, _) = run[499];
        let accel = (w_end - w_half) / (500.0 * DT_S);
        let expected = (applied - f.coulomb_nm * applied.signum()) / j;
        assert!(
            (accel / expected - 1.0).abs() < 1e-9,
            "applied {applied} Nm: accel {accel} vs {expected}"
        );
    }
    // The smooth model never holds: it creeps under any torque.
    let smooth = FrictionParams {
        model: FrictionModel::Smooth,
        ..FrictionParams::default()
    };
    let creep = slide(&smooth, 0.5, 2000);
    assert!(creep[creep.len() - 1].1 > 1e-4);
}

#[test]
fn friction_element_brings_a_sliding_column_to_rest_without_chatter() {
    // A column sliding at 0.5 rad/s under 0.6 Nm against it (below breakaway) decelerates at the
    // Coulomb level plus that, sticks once, and stays: the rate never changes sign, and after
    // the stop the friction equals the applied torque with no step to step ringing.
    let f = FrictionParams::stick_slip();
    let j = EpsParams::default().column_inertia_kg_m2;
    let applied = -0.6;
    let accel = |w: f64| (applied - f.torque_nm(w, applied, j)) / j;
    let mut w: f64 = 0.5;
    let mut history = vec![];
    for _ in 0..3000 {
        let k1 = accel(w);
        let k2 = accel(w + 0.5 * DT_S * k1);
        let k3 = accel(w + 0.5 * DT_S * k2);
        let k4 = accel(w + DT_S * k3);
        let w_next = w + DT_S / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        w = f.settle_rate_radps(w, w_next);
        history.push((w, f.torque_nm(w, applied, j)));
    }
    assert!(history.iter().all(|&(w, _)| w >= 0.0), "rate reversed");
    let (w_end, fr_end) = history[history.len() - 1];
    assert!(w_end.abs() < 1e-12, "still moving at {w_end} rad/s");
    assert!((fr_end - applied).abs() < 1e-9, "holding {fr_end} Nm");
    // Stopping time as from Coulomb plus the load: 0.5 rad/s / ((1.0 + 0.6) Nm / J), within a
    // few steps.
    let t_stop = history.iter().position(|&(w, _)| w < f.stick_window_radps);
    let expected_steps = 0.5 / ((f.coulomb_nm - applied) / j) / DT_S;
    let t_stop = t_stop.map(|i| i as f64).unwrap_or(f64::INFINITY);
    assert!(
        (t_stop - expected_steps).abs() < 20.0,
        "stuck after {t_stop} steps, expected about {expected_steps}"
    );
    // No ringing: once stuck, the friction torque changes monotonically toward the load.
    let stuck: Vec<f64> = history
        .iter()
        .skip_while(|&&(w, _)| w >= f.stick_window_radps)
        .map(|&(_, fr)| fr)
        .collect();
    let steps: Vec<f64> = stuck.windows(2).map(|p| p[1] - p[0]).collect();
    assert!(
        steps.iter().all(|d| *d >= -1e-12) || steps.iter().all(|d| *d <= 1e-12),
        "friction rings after sticking"
    );
}

/// The default column with stick-slip friction selected.
fn stick_slip_eps() -> EpsParams {
    EpsParams {
        friction: FrictionParams::stick_slip(),
        ..EpsParams::default()
    }
}

fn baseline_return() -> RunResult {
    let vehicle = VehicleParams::paper();
    let style = StyleParams::typical(Style::Normal);
    let ctx = driver_context(&vehicle);
    let scenario = match standard_scenario(ScenarioKind::Return, &ctx, &style, None) {
        Ok(s) => s,
        Err(e) => panic!("scenario: {e}"),
    };
    let spec = RunSpec {
        scenario,
        plant: PlantConfig {
            vehicle,
            eps: stick_slip_eps(),
            road: RoadSurface { mu: 1.0 },
        },
        style,
        seed: 1,
        log_rate_hz: 100.0,
        sensors: steerfeel_sim::sensors::SensorConfig::default(),
    };
    let mut c = BaselineController::default();
    match run_scenario(&spec, &mut c) {
        Ok(r) => r,
        Err(e) => panic!("run: {e}"),
    }
}

/// Restoring stiffness at the column near centre at `speed_mps`, hands off, in Nm/rad of column
/// angle (derivation in `docs/plant.md`): jacking, aligning torque of the steady turn, and the
/// baseline's active return (the twist relaxes away at speed; boost and damping give nothing to a
/// stopped wheel with an unloaded torsion bar).
fn restoring_stiffness_nm_per_rad(speed_mps: f64) -> f64 {
    use steerfeel_core::SingleTrack;
    let v = VehicleParams::paper();
    let e = EpsParams::default();
    let i2 = v.steering_ratio * v.steering_ratio;
    let jacking = v.front_axle_load_n() * e.jacking_lever_m / i2;
    let front_force_per_rad = v.mass_kg * v.cg_to_rear_axle_m() / v.wheelbase_m()
        * v.lateral_accel_gain_mps2_per_rad(speed_mps);
    let aligning = front_force_per_rad * (e.pneumatic_trail_m + e.mechanical_trail_m) / i2;
    let b = BaselineConfig::default();
    let assist = interp(&b.speeds_kph, &b.return_gain_nm_per_rad, speed_mps * 3.6);
    jacking + aligning + assist
}

#[test]
fn released_at_35_kph_with_the_baseline_the_wheel_stops_where_breakaway_balances_the_return() {
    let r = baseline_return();
    let m = r.metrics.return_to_center.expect("return metrics");
    let r20 = m.residual_angle_deg_20s.expect("20 s residual");
    let r3 = m.residual_angle_deg_3s;
    let speed = steerfeel_sim::scenario::return_to_center::RETURN_SPEED_MPS;
    let k = restoring_stiffness_nm_per_rad(speed);
    let f = stick_slip_eps().friction;
    let expected_deg = (f.breakaway_nm / k).to_degrees();
    let coulomb_deg = (f.coulomb_nm / k).to_degrees();
    eprintln!(
        "baseline return: residual {r3:.3} deg at 3 s, {r20:.3} deg at 20 s; stiffness {k:.3} \
         Nm/rad, breakaway / stiffness {expected_deg:.3} deg, coulomb / stiffness {coulomb_deg:.3} deg"
    );
    // The wheel has stopped: nothing moves over the last 17 s.
    assert!((r20 - r3).abs() <= 0.3, "crept from {r3} to {r20} deg");
    let end = r.trace.last().map(|s| s.time_s).unwrap_or(0.0);
    let tail: Vec<f64> = r
        .trace
        .iter()
        .filter(|s| s.time_s >= end - 10.0)
        .map(|s| s.steering_wheel_angle_rad.to_degrees())
        .collect();
    let lo = tail.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = tail.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!(
        hi - lo < 0.05,
        "still moving over the last 10 s: {lo}..{hi} deg"
    );
    // Where it stopped: breakaway over the restoring stiffness, within 20 %.
    assert!(
        (r20 / expected_deg - 1.0).abs() <= 0.2,
        "stopped at {r20} deg, breakaway / stiffness {expected_deg} deg"
    );
}
