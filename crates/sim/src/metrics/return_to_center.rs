//! Return-to-center metrics after the robot lets go. Definitions in `docs/metrics.md`.

use super::signal::value_at;
use super::MetricsError;
use serde::Serialize;

/// Time after release at which the residual angle is read.
pub const RESIDUAL_AFTER_S: f64 = 3.0;
/// Time after release at which the long residual angle is read (where the wheel has stopped).
pub const RESIDUAL_LONG_AFTER_S: f64 = 20.0;

/// Return-to-center metrics. Angles are signed toward the release side: positive means
/// the wheel is still on the side it was released from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReturnMetrics {
    /// Steering-wheel angle at release.
    pub release_angle_deg: f64,
    /// Angle 3 s after release, toward the release side.
    pub residual_angle_deg_3s: f64,
    /// Angle 20 s after release, toward the release side (`None` if the run ended sooner).
    pub residual_angle_deg_20s: Option<f64>,
    /// Share of the release angle recovered after 3 s: 100 (1 - residual / release).
    pub returnability_pct: f64,
    /// Largest excursion past centre to the other side after release (0 if none).
    pub overshoot_deg: f64,
}

/// Computes the metrics from `time_s` and `angle_rad` (whole run) and the release time.
pub fn return_metrics(
    time_s: &[f64],
    angle_rad: &[f64],
    release_s: f64,
) -> Result<ReturnMetrics, MetricsError> {
    let end = release_s + RESIDUAL_AFTER_S;
    let got = time_s.last().copied().unwrap_or(f64::NAN);
    let (Some(a0), Some(a3)) = (
        value_at(time_s, angle_rad, release_s),
        value_at(time_s, angle_rad, end),
    ) else {
        return Err(MetricsError::TraceTooShort {
            needed_s: end,
            got_s: got,
        });
    };
    if a0.abs() < 1e-6 {
        return Err(MetricsError::NothingToReturn);
    }
    let side = a0.signum();
    let overshoot = time_s
        .iter()
        .zip(angle_rad)
        .filter(|(t, _)| **t >= release_s)
        .fold(0.0f64, |m, (_, a)| m.max(-side * a));
    let residual = side * a3;
    let residual_20s = value_at(time_s, angle_rad, release_s + RESIDUAL_LONG_AFTER_S)
        .map(|a| (side * a).to_degrees());
    Ok(ReturnMetrics {
        release_angle_deg: a0.to_degrees(),
        residual_angle_deg_3s: residual.to_degrees(),
        residual_angle_deg_20s: residual_20s,
        returnability_pct: 100.0 * (1.0 - residual / a0.abs()),
        overshoot_deg: overshoot.to_degrees(),
    })
}
