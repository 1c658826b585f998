//! The realistic sensor figures measured on the real RAV4 log (comma2k19, MIT License, Copyright
//! (c) 2018 comma.ai; data/real/README.md): the signals' quantization steps from the distinct
//! differences of their columns, the lateral-acceleration noise from its high-passed residual, the
//! sample rate from the timestamps. `SensorConfig::realistic` must carry what the log shows.

use std::collections::BTreeMap;
use steerfeel_sim::sensors::SensorConfig;

fn read_log() -> BTreeMap<String, Vec<f64>> {
    let manifest = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = manifest.join("../../data/real/comma2k19-rav4-60s.csv");
    let mut rdr = csv::Reader::from_path(&path)
        .unwrap_or_else(|e| panic!("the real log must be at {}: {e}", path.display()));
    let headers: Vec<String> = rdr.headers().unwrap().iter().map(str::to_string).collect();
    let mut cols: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for rec in rdr.records() {
        let rec = rec.unwrap();
        for (h, cell) in headers.iter().zip(rec.iter()) {
            cols.entry(h.clone())
                .or_default()
                .push(cell.parse().unwrap());
        }
    }
    cols
}

/// The most frequent non-zero step between consecutive samples, rounded to 1e-6: the signal's
/// resolution (the log is resampled linearly onto 50 Hz, so steps between frames that fall on the
/// grid keep the true quantum and the others scatter), and how many times more often it occurs
/// than the runner-up.
fn quantum(x: &[f64]) -> (f64, f64) {
    let mut counts: BTreeMap<i64, usize> = BTreeMap::new();
    for w in x.windows(2) {
        let d = ((w[1] - w[0]).abs() * 1e6).round() as i64;
        if d != 0 {
            *counts.entry(d).or_default() += 1;
        }
    }
    let mut ranked: Vec<(i64, usize)> = counts.into_iter().collect();
    ranked.sort_by_key(|(d, n)| (std::cmp::Reverse(*n), *d));
    let (step, n) = ranked[0];
    let runner_up = ranked.get(1).map_or(1, |r| r.1);
    (step as f64 * 1e-6, n as f64 / runner_up as f64)
}

/// RMS of white noise per sample from the first differences (var(x[i+1] - x[i]) = 2 sigma^2 for
/// white noise on a signal that moves little in one sample).
fn first_difference_noise(x: &[f64]) -> f64 {
    let d: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    let var = d.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / d.len() as f64;
    (var / 2.0).sqrt()
}

#[test]
fn the_realistic_sensors_carry_the_figures_of_the_real_log() {
    let log = read_log();
    let cfg = SensorConfig::realistic();

    let dt: Vec<f64> = log["time_s"].windows(2).map(|w| w[1] - w[0]).collect();
    let rate_hz = dt.len() as f64 / dt.iter().sum::<f64>();
    let (yaw_q, yaw_dominance) = quantum(&log["yaw_rate_degps"]);
    let (angle_q, angle_dominance) = quantum(&log["steering_wheel_angle_deg"]);
    let (rate_q, rate_dominance) = quantum(&log["steering_wheel_rate_degps"]);
    let ay_noise = first_difference_noise(&log["lateral_accel_mps2"]);
    let yaw_noise = first_difference_noise(&log["yaw_rate_degps"]);
    eprintln!(
        "log: {rate_hz:.2} Hz; yaw-rate step {yaw_q:.6} deg/s ({yaw_dominance:.0}x the next step), \
         high-passed residual {yaw_noise:.4} deg/s; angle step {angle_q:.6} deg \
         ({angle_dominance:.0}x); rate step {rate_q:.6} deg/s ({rate_dominance:.0}x); a_y noise \
         {ay_noise:.4} m/s^2 per sample"
    );

    // The log's grid is 50 Hz; the chassis bus of the model is no faster than what it shows.
    assert!((rate_hz - 50.0).abs() < 0.01, "{rate_hz} Hz");
    assert!(1000.0 / f64::from(cfg.lateral_accel.bus_period_ms) <= rate_hz + 0.01);
    // Quantization steps: one step size stands out (far more frequent than any other).
    assert!(yaw_dominance > 5.0 && angle_dominance > 5.0 && rate_dominance > 5.0);
    assert!((yaw_q - 0.244).abs() < 1e-6, "{yaw_q}");
    assert!((cfg.yaw_rate.resolution.to_degrees() - yaw_q).abs() < 1e-6);
    assert!((cfg.angle.angle_resolution_rad.to_degrees() - angle_q).abs() < 1e-6);
    assert!((cfg.angle.rate_resolution_radps.to_degrees() - rate_q).abs() < 1e-6);
    // The yaw rate carries no noise beyond its rounding (step / sqrt 12), so the model adds none.
    assert!(yaw_noise <= 1.05 * yaw_q / 12f64.sqrt(), "{yaw_noise}");
    assert_eq!(cfg.yaw_rate.noise_rms, 0.0);
    // Lateral acceleration: the model's noise is the log's within 5 %.
    assert!((0.10..0.16).contains(&ay_noise), "{ay_noise}");
    assert!(
        (cfg.lateral_accel.noise_rms / ay_noise - 1.0).abs() < 0.05,
        "{ay_noise}"
    );
}
