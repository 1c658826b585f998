//! Replays a real log's speed and steering angle through the vehicle model and compares the
//! predicted yaw rate with the measured one, after fitting the two sensor offsets (steering-angle
//! offset and yaw-rate bias) by least squares.

use crate::vehicle::body::body_rates;
use crate::vehicle::{BodyState, RoadSurface, VehicleParams};
use serde::Serialize;

mod understeer;
pub use understeer::{fit_understeer_gradient, UndersteerFit, UndersteerFitError, UndersteerFits};

/// Measured signals of a log, on one time base, in SI units.
#[derive(Debug, Clone, Default)]
pub struct ReplayLog {
    /// Time stamps, strictly increasing.
    pub time_s: Vec<f64>,
    /// Vehicle speed.
    pub speed_mps: Vec<f64>,
    /// Steering-wheel angle (with its sensor offset).
    pub steering_wheel_angle_rad: Vec<f64>,
    /// Measured yaw rate (with its bias).
    pub yaw_rate_radps: Vec<f64>,
}

/// How well the model predicts the log's yaw rate.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ReplayReport {
    /// Vehicle name.
    pub vehicle: String,
    /// Samples compared.
    pub samples: usize,
    /// Fitted steering-angle sensor offset (added to the model's angle).
    pub angle_offset_deg: f64,
    /// Fitted yaw-rate sensor bias.
    pub yaw_rate_bias_degps: f64,
    /// RMS of the measured yaw rate about its mean.
    pub yaw_rate_rms_degps: f64,
    /// RMS of the prediction error after removing the offsets.
    pub error_rms_degps: f64,
    /// Peak absolute error after removing the offsets.
    pub error_max_degps: f64,
    /// Coefficient of determination of the offset-corrected prediction.
    pub r_squared: f64,
    /// Least-squares gain of measured over predicted yaw rate (1 = model gain right).
    pub gain_measured_over_model: f64,
}

/// Errors of a replay.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ReplayError {
    /// Too few samples or mismatched lengths.
    #[error("replay needs at least 10 samples of equal length in every signal")]
    TooShort,
    /// A non-finite value or non-increasing time.
    #[error("replay input sample {index}: {what}")]
    BadSample {
        /// Row index.
        index: usize,
        /// What is wrong.
        what: &'static str,
    },
}

/// Runs the replay: dynamic single-track body, speed imposed from the log, road-wheel angle =
/// steering-wheel angle / ratio, dry road, 1 ms RK4 steps with inputs interpolated linearly.
pub fn replay_yaw_rate(
    vehicle: &VehicleParams,
    log: &ReplayLog,
) -> Result<ReplayReport, ReplayError> {
    replay_with_prediction(vehicle, log).map(|(report, _)| report)
}

/// [`replay_yaw_rate`], also returning the offset-corrected yaw-rate prediction at every sample.
fn replay_with_prediction(
    vehicle: &VehicleParams,
    log: &ReplayLog,
) -> Result<(ReplayReport, Vec<f64>), ReplayError> {
    check_log(log)?;
    let n = log.time_s.len();
    // The model is linear in the angle offset in the linear tire range; simulate the response to
    // the raw angle and to a unit offset, then fit both offsets at once.
    let raw = simulate(vehicle, log, 0.0);
    let unit = 1.0_f64.to_radians();
    let shifted = simulate(vehicle, log, unit);
    let g: Vec<f64> = shifted.iter().zip(&raw).map(|(a, b)| a - b).collect();
    // Fit e = r_meas - r_raw = c * g + b (c in degrees of angle offset, b the yaw bias).
    let e: Vec<f64> = log
        .yaw_rate_radps
        .iter()
        .zip(&raw)
        .map(|(m, p)| m - p)
        .collect();
    let (c, b) = least_squares_2(&g, &e);
    let pred: Vec<f64> = raw.iter().zip(&g).map(|(p, gi)| p + c * gi + b).collect();
    let mean_meas = mean(&log.yaw_rate_radps);
    let mut ss_res = 0.0;
    let mut ss_tot = 0.0;
    let mut err_max: f64 = 0.0;
    for (m, p) in log.yaw_rate_radps.iter().zip(&pred) {
        ss_res += (m - p).powi(2);
        ss_tot += (m - mean_meas).powi(2);
        err_max = err_max.max((m - p).abs());
    }
    // Gain: regress measured on the offset-corrected prediction (both about their means).
    let model_corrected: Vec<f64> = pred.iter().map(|p| p - b).collect();
    let (gain, _) = least_squares_2(&model_corrected, &log.yaw_rate_radps);
    let report = ReplayReport {
        vehicle: vehicle.name.clone(),
        samples: n,
        angle_offset_deg: c,
        yaw_rate_bias_degps: b.to_degrees(),
        yaw_rate_rms_degps: (ss_tot / n as f64).sqrt().to_degrees(),
        error_rms_degps: (ss_res / n as f64).sqrt().to_degrees(),
        error_max_degps: err_max.to_degrees(),
        r_squared: 1.0 - ss_res / ss_tot.max(f64::MIN_POSITIVE),
        gain_measured_over_model: gain,
    };
    Ok((report, pred))
}

/// The model's yaw rate for the log's speed and steering angle, with no sensor offsets: what the
/// replay compares with the measured yaw rate before it fits the offsets.
pub fn model_yaw_rate(vehicle: &VehicleParams, log: &ReplayLog) -> Result<Vec<f64>, ReplayError> {
    check_log(log)?;
    Ok(simulate(vehicle, log, 0.0))
}

fn check_log(log: &ReplayLog) -> Result<(), ReplayError> {
    let n = log.time_s.len();
    if n < 10
        || log.speed_mps.len() != n
        || log.steering_wheel_angle_rad.len() != n
        || log.yaw_rate_radps.len() != n
    {
        return Err(ReplayError::TooShort);
    }
    for i in 0..n {
        let vals = [
            log.time_s[i],
            log.speed_mps[i],
            log.steering_wheel_angle_rad[i],
            log.yaw_rate_radps[i],
        ];
        if vals.iter().any(|v| !v.is_finite()) {
            return Err(ReplayError::BadSample {
                index: i,
                what: "non-finite value",
            });
        }
        if i > 0 && log.time_s[i] <= log.time_s[i - 1] {
            return Err(ReplayError::BadSample {
                index: i,
                what: "time does not increase",
            });
        }
    }
    Ok(())
}

fn simulate(vehicle: &VehicleParams, log: &ReplayLog, angle_offset_rad: f64) -> Vec<f64> {
    const H: f64 = 0.001;
    let road = RoadSurface::DRY;
    let mut s = BodyState {
        vx_mps: log.speed_mps[0],
        ..BodyState::default()
    };
    let delta_at = |i: usize, frac: f64| {
        let a0 = log.steering_wheel_angle_rad[i];
        let a1 = log.steering_wheel_angle_rad[(i + 1).min(log.time_s.len() - 1)];
        (a0 + frac * (a1 - a0) + angle_offset_rad) / vehicle.steering_ratio
    };
    let mut out = Vec::with_capacity(log.time_s.len());
    out.push(s.yaw_rate_radps);
    for i in 0..log.time_s.len() - 1 {
        let span = log.time_s[i + 1] - log.time_s[i];
        let steps = (span / H).ceil().max(1.0) as usize;
        let h = span / steps as f64;
        for k in 0..steps {
            let f0 = k as f64 / steps as f64;
            let fm = (k as f64 + 0.5) / steps as f64;
            let f1 = (k as f64 + 1.0) / steps as f64;
            let v = |f: f64| log.speed_mps[i] + f * (log.speed_mps[i + 1] - log.speed_mps[i]);
            // Speed is imposed: only the lateral, yaw and tire-lag states are integrated, with
            // static tire forces (the replay has no load-transfer states).
            let rate = |st: &BodyState, f: f64| {
                let mut st = *st;
                st.vx_mps = v(f);
                body_rates(vehicle, road, &st, delta_at(i, f), 0.0, None).d
            };
            let k1 = rate(&s, f0);
            let k2 = rate(&lat_add(&s, &k1, h / 2.0), fm);
            let k3 = rate(&lat_add(&s, &k2, h / 2.0), fm);
            let k4 = rate(&lat_add(&s, &k3, h), f1);
            s.vy_mps += h / 6.0 * (k1.vy_mps + 2.0 * k2.vy_mps + 2.0 * k3.vy_mps + k4.vy_mps);
            s.yaw_rate_radps += h / 6.0
                * (k1.yaw_rate_radps
                    + 2.0 * k2.yaw_rate_radps
                    + 2.0 * k3.yaw_rate_radps
                    + k4.yaw_rate_radps);
            s.front_slip_angle_rad += h / 6.0
                * (k1.front_slip_angle_rad
                    + 2.0 * k2.front_slip_angle_rad
                    + 2.0 * k3.front_slip_angle_rad
                    + k4.front_slip_angle_rad);
            s.rear_slip_angle_rad += h / 6.0
                * (k1.rear_slip_angle_rad
                    + 2.0 * k2.rear_slip_angle_rad
                    + 2.0 * k3.rear_slip_angle_rad
                    + k4.rear_slip_angle_rad);
            s.vx_mps = v(f1);
        }
        out.push(s.yaw_rate_radps);
    }
    out
}

fn lat_add(s: &BodyState, d: &BodyState, h: f64) -> BodyState {
    BodyState {
        vy_mps: s.vy_mps + h * d.vy_mps,
        yaw_rate_radps: s.yaw_rate_radps + h * d.yaw_rate_radps,
        front_slip_angle_rad: s.front_slip_angle_rad + h * d.front_slip_angle_rad,
        rear_slip_angle_rad: s.rear_slip_angle_rad + h * d.rear_slip_angle_rad,
        ..*s
    }
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Least squares y = a x + b.
fn least_squares_2(x: &[f64], y: &[f64]) -> (f64, f64) {
    let (mx, my) = (mean(x), mean(y));
    let mut sxy = 0.0;
    let mut sxx = 0.0;
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
    }
    let a = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    (a, my - a * mx)
}
