//! The feel presets' softening (`steerfeel_core::feel_map::CAR_SOFTENING_PER_MPS2`) is the car's:
//! the simulator's conventional assist (the baseline column EPS) builds its torque up against
//! lateral acceleration along `T = T0 + G asinh(s a) / s`, and the fitted `s` at each speed from
//! 40 km/h is the constant's (crates/core/README.md, "Feel presets").
//!
//! The measurement: a quasi-static sine steer by the robot (0.1 Hz, the amplitude scaled down with
//! speed so the peak lateral acceleration stays near 4 m/s^2), on the default plant; the
//! torsion-bar torque averaged over both branches in 0.25 m/s^2 bins of |a_y| (the friction's
//! hysteresis cancels), fitted from 0.5 m/s^2 by least squares: `T0` and `G` linear, `s` on a grid.

use steerfeel_core::feel_map::CAR_SOFTENING_PER_MPS2;
use steerfeel_core::schedule::SCHEDULE_SPEEDS_MPS;
use steerfeel_core::Style;
use steerfeel_sim::controller::BaselineController;
use steerfeel_sim::driver::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{run_scenario, RunSpec};
use steerfeel_sim::scenario::sine_steer::sine_steer;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

const FREQUENCY_HZ: f64 = 0.1;
const BIN_MPS2: f64 = 0.25;
const FIT_FROM_MPS2: f64 = 0.5;

/// (|a_y| bin centre, mean outward torsion-bar torque) of the baseline's quasi-static sine steer.
fn torque_build_up(speed_kph: f64) -> Vec<(f64, f64)> {
    let v = speed_kph / 3.6;
    let amplitude = (4200.0 / speed_kph).min(90.0).to_radians();
    let spec = RunSpec {
        scenario: sine_steer(v, FREQUENCY_HZ, amplitude).expect("scenario"),
        plant: PlantConfig {
            vehicle: VehicleParams::paper(),
            eps: EpsParams::default(),
            road: RoadSurface::DRY,
        },
        style: StyleParams::typical(Style::Normal),
        seed: 1,
        log_rate_hz: 100.0,
        sensors: steerfeel_sim::sensors::SensorConfig::default(),
    };
    let result = run_scenario(&spec, &mut BaselineController::default()).expect("run");
    let sc = &spec.scenario;
    let mut sums = vec![(0.0, 0usize); 40];
    for s in result.trace.iter() {
        if s.time_s < sc.analysis_start_s || s.time_s > sc.analysis_end_s {
            continue;
        }
        let a = s.lateral_accel_mps2.abs();
        let bin = (a / BIN_MPS2).round() as usize;
        if bin < sums.len() {
            sums[bin].0 += s.torsion_bar_torque_nm * s.lateral_accel_mps2.signum();
            sums[bin].1 += 1;
        }
    }
    sums.iter()
        .enumerate()
        .filter(|(_, (_, n))| *n >= 5)
        .map(|(k, (sum, n))| (k as f64 * BIN_MPS2, sum / *n as f64))
        .collect()
}

/// Least squares of `y = c0 + c1 x`; returns (c0, c1, rms residual).
fn line_fit(points: &[(f64, f64)]) -> (f64, f64, f64) {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let c1 = sxy / sxx;
    let c0 = my - c1 * mx;
    let rms = (points
        .iter()
        .map(|(x, y)| (c0 + c1 * x - y).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    (c0, c1, rms)
}

/// The best softening on a 0.001 grid over (0, 2] per m/s^2, with its (T0, G, rms).
fn softening_fit(points: &[(f64, f64)]) -> (f64, f64, f64, f64) {
    let mut best = (0.0, 0.0, 0.0, f64::INFINITY);
    for k in 1..=2000 {
        let s = k as f64 * 1e-3;
        let mapped: Vec<(f64, f64)> = points
            .iter()
            .map(|(a, t)| ((s * a).asinh() / s, *t))
            .collect();
        let (t0, g, rms) = line_fit(&mapped);
        if rms < best.3 {
            best = (s, t0, g, rms);
        }
    }
    best
}

#[test]
fn the_presets_soften_as_the_cars_own_assist_does() {
    let mut missed = Vec::new();
    for (i, v_mps) in SCHEDULE_SPEEDS_MPS.iter().enumerate() {
        let kph = (v_mps * 3.6).round();
        if kph < 40.0 {
            // None at parking and town speeds (the intensity is the angle's equivalent there).
            assert_eq!(CAR_SOFTENING_PER_MPS2[i], 0.0);
            continue;
        }
        let points: Vec<(f64, f64)> = torque_build_up(kph)
            .into_iter()
            .filter(|(a, _)| *a >= FIT_FROM_MPS2)
            .collect();
        assert!(points.len() >= 12, "{kph} km/h: {} bins", points.len());
        let (s, t0, g, rms) = softening_fit(&points);
        let (_, _, linear_rms) = line_fit(&points);
        eprintln!(
            "{kph} km/h: s {s:.3} per m/s^2 (preset {}), G {g:.3} Nm per m/s^2, T0 {t0:.3} Nm, \
             rms {rms:.3} Nm (a line: {linear_rms:.3}), {} bins up to {:.2} m/s^2",
            CAR_SOFTENING_PER_MPS2[i],
            points.len(),
            points.last().map_or(0.0, |p| p.0)
        );
        // The constant is the fit rounded to two decimals; 0.02 also covers the grid.
        if (s - CAR_SOFTENING_PER_MPS2[i]).abs() > 0.02 {
            missed.push(format!(
                "{kph} km/h: fitted {s:.3}, preset {}",
                CAR_SOFTENING_PER_MPS2[i]
            ));
        }
        // The form fits the build-up (within 5 % of the largest torque fitted), and its third
        // parameter is no accident: against a line, the softening is significant at the 1 % level
        // (F test with 1 and n - 3 degrees of freedom; 10.6 is the critical value for 9, the
        // fewest this test accepts, and larger than for more).
        let n = points.len() as f64;
        let largest = points.iter().fold(0.0f64, |m, p| m.max(p.1.abs()));
        let f = (linear_rms.powi(2) - rms.powi(2)) / (rms.powi(2) / (n - 3.0));
        if !(rms < 0.05 * largest && f > 10.6) {
            missed.push(format!(
                "{kph} km/h: rms {rms:.3} Nm of {largest:.2}, a line's {linear_rms:.3}, F {f:.1}"
            ));
        }
    }
    assert!(missed.is_empty(), "{missed:#?}");
}
