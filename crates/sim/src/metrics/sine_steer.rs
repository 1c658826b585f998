//! Sine-steer frequency response: gain and phase of yaw rate and lateral acceleration against
//! the steering-wheel angle at the steering frequency. Definitions in `docs/metrics.md`.

use serde::Serialize;
use std::f64::consts::PI;

/// Frequency-response metrics of a sine steer.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SineSteerMetrics {
    /// Steering frequency.
    pub frequency_hz: f64,
    /// Steering-wheel angle amplitude at the frequency, in degrees.
    pub steering_wheel_amplitude_deg: f64,
    /// Yaw-rate amplitude over steering-wheel-angle amplitude (rad/s per rad).
    pub yaw_rate_gain_per_s: f64,
    /// Phase of the yaw rate against the angle, negative when the yaw rate lags.
    pub yaw_rate_phase_deg: f64,
    /// Lateral-acceleration amplitude over steering-wheel-angle amplitude.
    pub lateral_accel_gain_mps2_per_rad: f64,
    /// Phase of the lateral acceleration against the angle, negative when it lags.
    pub lateral_accel_phase_deg: f64,
}

/// The complex amplitude of `x` at `frequency_hz`: the least-squares fit
/// `x = re sin(w t) + im cos(w t) + c` over the samples, returned as `(re, im)`, so that
/// `x = |X| sin(w t + arg X) + c`. Over whole periods this is the projection on sin and cos.
/// `None` with fewer than three samples or a singular fit (samples at one phase).
pub fn phasor(time_s: &[f64], x: &[f64], frequency_hz: f64) -> Option<(f64, f64)> {
    let w = 2.0 * PI * frequency_hz;
    // Normal equations of the three regressors sin, cos, 1.
    let mut a = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    let mut n = 0usize;
    for (&t, &v) in time_s.iter().zip(x) {
        if !(t.is_finite() && v.is_finite()) {
            continue;
        }
        let (s, c) = (w * t).sin_cos();
        let r = [s, c, 1.0];
        for ((row, bi), ri) in a.iter_mut().zip(b.iter_mut()).zip(r) {
            for (aij, rj) in row.iter_mut().zip(r) {
                *aij += ri * rj;
            }
            *bi += ri * v;
        }
        n += 1;
    }
    if n < 3 {
        return None;
    }
    let sol = solve3(a, b)?;
    Some((sol[0], sol[1]))
}

/// Gaussian elimination with partial pivoting; `None` when singular.
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
    let scale = a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for k in 0..3 {
        let p = (k..3).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if a[p][k].abs() <= 1e-12 * scale {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        let (pivot_row, pivot_b) = (a[k], b[k]);
        for (row, bi) in a.iter_mut().zip(b.iter_mut()).skip(k + 1) {
            let f = row[k] / pivot_row[k];
            for (aij, pj) in row.iter_mut().zip(pivot_row).skip(k) {
                *aij -= f * pj;
            }
            *bi -= f * pivot_b;
        }
    }
    let mut x = [0.0; 3];
    for k in (0..3).rev() {
        let s: f64 = (k + 1..3).map(|j| a[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k][k];
    }
    Some(x)
}

/// Gain and phase (degrees, in (-180, 180]) of phasor `out` against phasor `input`.
pub fn gain_and_phase_deg(out: (f64, f64), input: (f64, f64)) -> (f64, f64) {
    let mag = |p: (f64, f64)| p.0.hypot(p.1);
    let arg = |p: (f64, f64)| p.1.atan2(p.0);
    let mut phase = (arg(out) - arg(input)).to_degrees();
    while phase > 180.0 {
        phase -= 360.0;
    }
    while phase <= -180.0 {
        phase += 360.0;
    }
    (mag(out) / mag(input), phase)
}

/// The metrics from time-aligned samples over whole periods of `frequency_hz`. `None` when a
/// fit fails or the angle has no component at the frequency.
pub fn sine_steer_metrics(
    time_s: &[f64],
    steering_wheel_angle_rad: &[f64],
    yaw_rate_radps: &[f64],
    lateral_accel_mps2: &[f64],
    frequency_hz: f64,
) -> Option<SineSteerMetrics> {
    let angle = phasor(time_s, steering_wheel_angle_rad, frequency_hz)?;
    if angle.0.hypot(angle.1) <= 0.0 {
        return None;
    }
    let (r_gain, r_phase) =
        gain_and_phase_deg(phasor(time_s, yaw_rate_radps, frequency_hz)?, angle);
    let (a_gain, a_phase) =
        gain_and_phase_deg(phasor(time_s, lateral_accel_mps2, frequency_hz)?, angle);
    Some(SineSteerMetrics {
        frequency_hz,
        steering_wheel_amplitude_deg: angle.0.hypot(angle.1).to_degrees(),
        yaw_rate_gain_per_s: r_gain,
        yaw_rate_phase_deg: r_phase,
        lateral_accel_gain_mps2_per_rad: a_gain,
        lateral_accel_phase_deg: a_phase,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_known_gain_and_lag_over_whole_periods() {
        let f = 1.5;
        let w = 2.0 * PI * f;
        let time: Vec<f64> = (0..400).map(|i| 2.0 + i as f64 * 0.01).collect();
        let angle: Vec<f64> = time.iter().map(|t| 0.2 * (w * t).sin() + 0.01).collect();
        let lag = 30.0_f64.to_radians();
        let yaw: Vec<f64> = time.iter().map(|t| 0.5 * (w * t - lag).sin()).collect();
        let ay: Vec<f64> = time
            .iter()
            .map(|t| 2.0 * (w * t + 0.1).sin() - 0.3)
            .collect();
        let m = sine_steer_metrics(&time, &angle, &yaw, &ay, f).unwrap();
        assert!((m.yaw_rate_gain_per_s - 2.5).abs() < 1e-9, "{m:?}");
        assert!((m.yaw_rate_phase_deg + 30.0).abs() < 1e-6, "{m:?}");
        assert!((m.lateral_accel_gain_mps2_per_rad - 10.0).abs() < 1e-9);
        assert!((m.lateral_accel_phase_deg - 0.1_f64.to_degrees()).abs() < 1e-6);
        assert!((m.steering_wheel_amplitude_deg - 0.2_f64.to_degrees()).abs() < 1e-9);
        // A phase past 180 deg wraps.
        let (_, p) = gain_and_phase_deg((-1.0, -0.01), (1.0, 0.0));
        assert!((p + 179.427).abs() < 1e-2, "{p}");
        assert!(sine_steer_metrics(&time, &vec![0.0; 400], &yaw, &ay, f).is_none());
    }
}
