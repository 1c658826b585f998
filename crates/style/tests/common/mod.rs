//! Synthetic data for the tests: event features in three overlapping clusters, and CSV logs of
//! drivers on a course of curves with kinematic vehicle signals. Not the simulator: a stand-in so
//! the pipeline is proven before the real population exists.
#![allow(dead_code)]
#![allow(clippy::needless_range_loop)] // index loops read clearest for small matrices

use std::io::Write;
use std::path::Path;

use steerfeel_core::recognizer::{N_FEATURES, N_TABLE1_FEATURES};
use steerfeel_core::Style;
use steerfeel_style::rng::SplitMix64;
use steerfeel_style::TrainingSample;

/// Class intensity centres: aggressive, normal, conservative.
pub const INTENSITY: [f64; 3] = [1.6, 1.0, 0.62];

/// Per-feature base scales (SI) for intensity 1: Table 1's ten, then the speed choice
/// (approach speed, braking, exit acceleration).
const BASE: [f64; N_FEATURES] = [
    1.2, 2.4, 0.4, 1.1, 2.0, 3.0, 0.15, 0.22, 1.5, 2.6, 25.0, 2.0, 1.5,
];

/// Three overlapping clusters of events: `counts` per style, log-normal spread around the class
/// intensity (sigma 0.12 shared, 0.05 per feature), so neighbouring classes overlap.
pub fn synthetic_features(counts: [usize; 3], seed: u64) -> Vec<TrainingSample> {
    let mut rng = SplitMix64::new(seed);
    // The speed-choice features' spread from a second generator, so the Table 1 features are
    // the very draws they were before those features existed.
    let mut speed_rng = SplitMix64::new(seed ^ 0x5eed_5eed);
    let mut out = Vec::new();
    for style in Style::ALL {
        for _ in 0..counts[style.index()] {
            let lam = INTENSITY[style.index()] * (0.12 * rng.normal()).exp();
            let mut f = [0.0; N_FEATURES];
            for j in 0..N_TABLE1_FEATURES {
                f[j] = BASE[j] * lam * (0.05 * rng.normal()).exp();
            }
            for j in N_TABLE1_FEATURES..N_FEATURES {
                f[j] = BASE[j] * lam * (0.05 * speed_rng.normal()).exp();
            }
            out.push(TrainingSample {
                features: f,
                driver: None,
                truth: Some(style),
            });
        }
    }
    out
}

/// A driver's latent parameters.
#[derive(Debug, Clone, Copy)]
pub struct Driver {
    /// Preferred lateral acceleration in curves (m/s^2).
    pub lateral_accel_mps2: f64,
    /// Curve entry (steering ramp) time (s).
    pub entry_time_s: f64,
}

/// Draws a driver of a style with overlapping spread.
pub fn draw_driver(style: Style, rng: &mut SplitMix64) -> Driver {
    let lam = INTENSITY[style.index()] * (0.10 * rng.normal()).exp();
    Driver {
        lateral_accel_mps2: 2.5 * lam,
        entry_time_s: 1.6 / lam * (0.05 * rng.normal()).exp(),
    }
}

/// Curve radii (m) and bend angles (rad) of the synthetic 11-curve course.
const COURSE: [(f64, f64); 11] = [
    (60.0, std::f64::consts::FRAC_PI_2),
    (55.0, 2.0 * std::f64::consts::FRAC_PI_3),
    (65.0, std::f64::consts::PI),
    (50.0, std::f64::consts::FRAC_PI_2),
    (70.0, 2.0 * std::f64::consts::FRAC_PI_3),
    (58.0, std::f64::consts::FRAC_PI_2),
    (62.0, std::f64::consts::PI),
    (52.0, 2.0 * std::f64::consts::FRAC_PI_3),
    (68.0, std::f64::consts::FRAC_PI_2),
    (56.0, 2.0 * std::f64::consts::FRAC_PI_3),
    (64.0, std::f64::consts::FRAC_PI_2),
];

/// Sensor noise standard deviations (SI): angle, rate, torque, lateral accel, yaw rate.
#[derive(Debug, Clone, Copy, Default)]
pub struct Noise {
    /// rad
    pub angle_rad: f64,
    /// rad/s
    pub rate_radps: f64,
    /// Nm
    pub torque_nm: f64,
    /// m/s^2
    pub accel_mps2: f64,
    /// rad/s
    pub yaw_radps: f64,
}

/// Writes a 100 Hz log of `drivers[k]` driving curve k (the list is cycled over the course; pass
/// one driver for a steady style, or a changing list for a style switch), then 8 s of straight. Kinematic bicycle with
/// steering ratio 16 and wheelbase 2.7 m; extra columns included to test that unknown ones are
/// ignored.
pub fn write_log(path: &Path, drivers: &[Driver], curves: usize, noise: Noise, seed: u64) {
    let mut rng = SplitMix64::new(seed);
    let (ratio, wheelbase, dt) = (16.0, 2.7, 0.01);
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).expect("create log"));
    writeln!(
        w,
        "time_s,speed_mps,steering_wheel_angle_rad,steering_wheel_rate_radps,torsion_bar_torque_nm,\
         assist_torque_nm,lateral_accel_mps2,yaw_rate_radps,road_wheel_angle_rad,x_m,y_m,extra_col"
    )
    .expect("write");
    let mut t = 0.0;
    let mut v = 0.0;
    for k in 0..curves {
        let d = drivers[k % drivers.len()];
        let (radius, bend) = COURSE[k % COURSE.len()];
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        v = (d.lateral_accel_mps2 * radius).sqrt();
        let peak = ratio * wheelbase / radius;
        let hold = (bend * radius / v - d.entry_time_s).max(0.5);
        let straight = 3.0;
        let total = straight + 2.0 * d.entry_time_s + hold;
        let n = (total / dt).round() as usize;
        for i in 0..n {
            let tau = i as f64 * dt - straight;
            let te = d.entry_time_s;
            // (1 - cos) ramps in and out: smooth angle, analytic rate.
            let (shape, dshape) = if tau < 0.0 {
                (0.0, 0.0)
            } else if tau < te {
                let a = std::f64::consts::PI * tau / te;
                (
                    0.5 * (1.0 - a.cos()),
                    0.5 * a.sin() * std::f64::consts::PI / te,
                )
            } else if tau < te + hold {
                (1.0, 0.0)
            } else {
                let a = std::f64::consts::PI * (tau - te - hold) / te;
                (
                    0.5 * (1.0 + a.cos()),
                    -0.5 * a.sin() * std::f64::consts::PI / te,
                )
            };
            let angle = sign * peak * shape;
            let rate = sign * peak * dshape;
            let road = angle / ratio;
            let yaw = v * road / wheelbase;
            let ay = v * yaw;
            let torque = 1.5 * angle + 0.4 * rate + 0.02 * v * angle;
            writeln!(
                w,
                "{t:.4},{v:.6},{:.8},{:.8},{:.6},{:.6},{:.6},{:.8},{road:.8},0,0,x",
                angle + noise.angle_rad * rng.normal(),
                rate + noise.rate_radps * rng.normal(),
                torque + noise.torque_nm * rng.normal(),
                3.0 * torque,
                ay + noise.accel_mps2 * rng.normal(),
                yaw + noise.yaw_radps * rng.normal(),
            )
            .expect("write");
            t += dt;
        }
    }
    // A last straight, so the last curve's exit window (6 s) ends inside the log.
    for _ in 0..(8.0 / dt) as usize {
        writeln!(
            w,
            "{t:.4},{v:.6},{:.8},{:.8},{:.6},0,{:.6},{:.8},0,0,0,x",
            noise.angle_rad * rng.normal(),
            noise.rate_radps * rng.normal(),
            noise.torque_nm * rng.normal(),
            noise.accel_mps2 * rng.normal(),
            noise.yaw_radps * rng.normal(),
        )
        .expect("write");
        t += dt;
    }
    w.flush().expect("flush");
}

/// Writes a population of drivers (1:2:1) with `truth.csv`; returns the styles.
pub fn write_population(dir: &Path, drivers: usize, seed: u64, noise: Noise) -> Vec<Style> {
    let mut rng = SplitMix64::new(seed);
    let mut truth = String::from("driver,style,log,lateral_accel_mps2,entry_time_s\n");
    let mut styles = Vec::new();
    for i in 0..drivers {
        let style = match i % 4 {
            0 => Style::Aggressive,
            3 => Style::Conservative,
            _ => Style::Normal,
        };
        let d = draw_driver(style, &mut rng);
        let name = format!("driver_{i:03}.csv");
        write_log(
            &dir.join(&name),
            &[d],
            11,
            noise,
            seed.wrapping_mul(1000).wrapping_add(i as u64),
        );
        truth.push_str(&format!(
            "d{i:03},{},{name},{:.4},{:.4}\n",
            style.name(),
            d.lateral_accel_mps2,
            d.entry_time_s
        ));
        styles.push(style);
    }
    std::fs::write(dir.join("truth.csv"), truth).expect("truth");
    styles
}
