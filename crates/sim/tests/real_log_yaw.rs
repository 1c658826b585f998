//! The `rav4-2017` preset against a real car: the comma2k19 RAV4 log (MIT License, Copyright (c)
//! 2018 comma.ai; see data/real/README.md). Fed the log's speed and steering angle, the model
//! must predict the measured yaw rate once the two sensor offsets are removed.

use steerfeel_core::SingleTrack;
use steerfeel_sim::validation::{
    fit_understeer_gradient, model_yaw_rate, replay_yaw_rate, ReplayLog,
};
use steerfeel_sim::vehicle::VehicleParams;

fn real_log_path() -> std::path::PathBuf {
    let manifest = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.join("../../data/real/comma2k19-rav4-60s.csv")
}

fn read_log() -> ReplayLog {
    let path = real_log_path();
    let mut rdr = csv::Reader::from_path(&path)
        .unwrap_or_else(|e| panic!("the real log must be at {}: {e}", path.display()));
    let headers = rdr.headers().unwrap().clone();
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let (t, v, a, r) = (
        col("time_s"),
        col("speed_mps"),
        col("steering_wheel_angle_deg"),
        col("yaw_rate_degps"),
    );
    let mut log = ReplayLog::default();
    for rec in rdr.records() {
        let rec = rec.unwrap();
        let f = |i: usize| rec[i].parse::<f64>().unwrap();
        log.time_s.push(f(t));
        log.speed_mps.push(f(v));
        log.steering_wheel_angle_rad.push(f(a).to_radians());
        log.yaw_rate_radps.push(f(r).to_radians());
    }
    log
}

#[test]
fn rav4_preset_predicts_the_real_yaw_rate() {
    let log = read_log();
    let report = replay_yaw_rate(&VehicleParams::rav4_2017(), &log).unwrap();
    eprintln!("{}", serde_json::to_string_pretty(&report).unwrap());
    assert_eq!(report.samples, 3000);
    // The offsets come out where the data's README says they are (angle about 1-1.5 deg).
    assert!(report.angle_offset_deg.abs() < 3.0, "{report:?}");
    // The model explains most of the yaw motion, with a gain near one. The log's yaw rate is
    // quantized in steps of 0.244 deg/s (noise 0.07 deg/s RMS against a 0.25 deg/s RMS signal), which
    // alone caps R^2 near 0.92; road bank and a gentle, low-excitation drive cost the rest.
    assert!(report.r_squared > 0.6, "{report:?}");
    assert!(
        (0.8..1.25).contains(&report.gain_measured_over_model),
        "{report:?}"
    );
    assert!(
        report.error_rms_degps < 0.65 * report.yaw_rate_rms_degps,
        "{report:?}"
    );
}

#[test]
fn a_crude_model_predicts_the_real_yaw_rate_worse() {
    // Guard that the test above can fail: a car with half the steering ratio must do worse.
    let log = read_log();
    let mut wrong = VehicleParams::rav4_2017();
    wrong.steering_ratio *= 0.5;
    let good = replay_yaw_rate(&VehicleParams::rav4_2017(), &log).unwrap();
    let bad = replay_yaw_rate(&wrong, &log).unwrap();
    assert!(bad.gain_measured_over_model < 0.75, "{bad:?}");
    assert!(good.error_rms_degps <= bad.error_rms_degps + 1e-9);
}

/// A synthetic log of a car whose understeer gradient is known: the model's own yaw rate for a
/// weaving drive with speed changes, plus the RAV4 log's sensor faults (a 1.2 deg angle offset,
/// a 0.3 deg/s yaw bias, yaw rate quantized at 0.244 deg/s).
fn synthetic_log(truth: &VehicleParams) -> ReplayLog {
    let mut log = ReplayLog::default();
    for i in 0..3000 {
        let t = i as f64 * 0.02;
        log.time_s.push(t);
        log.speed_mps.push(14.0 + 5.0 * (0.05 * t).sin());
        // Gentle steering, about as in the real log (under 5 deg): two incommensurate tones.
        let sw_deg = 2.5 * (0.31 * t).sin() + 1.5 * (0.83 * t + 0.4).sin();
        log.steering_wheel_angle_rad.push(sw_deg.to_radians());
        log.yaw_rate_radps.push(0.0);
    }
    let clean = model_yaw_rate(truth, &log).unwrap();
    let step = 0.244_f64.to_radians();
    let offset = 1.2_f64.to_radians();
    let mut shifted = log.clone();
    for a in &mut shifted.steering_wheel_angle_rad {
        *a += offset;
    }
    let with_offset = model_yaw_rate(truth, &shifted).unwrap();
    // The log reports the angle without the offset the car actually steers with.
    log.yaw_rate_radps = with_offset
        .iter()
        .map(|r| ((r + 0.3_f64.to_radians()) / step).round() * step)
        .collect();
    assert!(clean.iter().any(|r| r.abs() > 0.005));
    log
}

#[test]
fn the_understeer_fits_recover_a_known_gradient() {
    // The car that made the log understeers twice as much as the preset that fits it, through a
    // softer rear axle: K = m/L (lr/Cf - lf/Cr).
    let preset = VehicleParams::rav4_2017();
    let k_true = 2.0 * preset.understeer_gradient_rad_per_mps2();
    let mut truth = preset.clone();
    let l = truth.cg_to_front_axle_m + truth.cg_to_rear_axle_m;
    truth.rear_cornering_stiffness_n_per_rad = truth.cg_to_front_axle_m
        / (truth.cg_to_rear_axle_m / truth.front_cornering_stiffness_n_per_rad
            - k_true * l / truth.mass_kg);
    assert!((truth.understeer_gradient_rad_per_mps2() - k_true).abs() < 1e-12);
    let fits = fit_understeer_gradient(&preset, &synthetic_log(&truth), 10.0).unwrap();
    eprintln!("{}", serde_json::to_string_pretty(&fits).unwrap());
    assert!(fits.dynamic.contains(k_true), "{fits:?}");
    assert!(
        !fits.dynamic.contains(fits.preset_gradient_rad_per_mps2),
        "{fits:?}"
    );
    assert!(!fits.dynamic.ci95_clipped_by_grid, "{fits:?}");
    // The steady-state fit ignores the yaw lag; on this slow weave it must still bracket the truth,
    // once it has removed its quantization bias.
    assert!(fits.steady_state.contains(k_true), "{fits:?}");
    assert!(
        fits.steady_state_quantization_bias_rad_per_mps2 < 0.0,
        "{fits:?}"
    );
}

#[test]
fn the_rav4_understeer_gradient_from_the_real_log() {
    let fits = fit_understeer_gradient(&VehicleParams::rav4_2017(), &read_log(), 10.0).unwrap();
    eprintln!("{}", serde_json::to_string_pretty(&fits).unwrap());
    // Both intervals are real intervals of a plausible size: the fit is informative.
    for fit in [&fits.steady_state, &fits.dynamic] {
        assert!(
            fit.ci95_low_rad_per_mps2 < fit.gradient_rad_per_mps2,
            "{fit:?}"
        );
        assert!(
            fit.gradient_rad_per_mps2 < fit.ci95_high_rad_per_mps2,
            "{fit:?}"
        );
        assert!(fit.effective_samples < fit.samples as f64, "{fit:?}");
    }
    // What the docs (docs/plant.md, "Understeer gradient from the real log") state.
    assert!(
        fits.dynamic.contains(fits.preset_gradient_rad_per_mps2),
        "{fits:?}"
    );
}
