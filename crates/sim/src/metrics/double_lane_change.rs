//! Double-lane-change metrics: cones hit by the vehicle's footprint, peak lateral
//! acceleration and peak steering torque. Definitions in `docs/metrics.md`.

use super::{MetricsError, VehicleFootprint};
use crate::scenario::Cone;
use crate::trace::Sample;
use serde::Serialize;

/// Longest footprint travel between two collision checks; trace rows further apart are
/// interpolated (position linearly, heading linearly).
pub const CONE_CHECK_STEP_M: f64 = 0.05;

/// Double-lane-change metrics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DoubleLaneChangeMetrics {
    /// Number of distinct cones the footprint touched at any time.
    pub cones_hit: usize,
    /// Largest |lateral acceleration|.
    pub max_ay_mps2: f64,
    /// Largest |torsion-bar torque|.
    pub max_torque_nm: f64,
}

/// True when the cone lies inside (or on the edge of) the footprint rectangle of a vehicle
/// whose CG is at `(x, y)` with heading `yaw`. Cones are points at their centres.
pub fn footprint_contains(fp: &VehicleFootprint, x: f64, y: f64, yaw: f64, cone: &Cone) -> bool {
    let (s, c) = yaw.sin_cos();
    let (dx, dy) = (cone.x_m - x, cone.y_m - y);
    // Cone in body axes.
    let along = c * dx + s * dy;
    let across = -s * dx + c * dy;
    let front = fp.cg_to_front_bumper_m;
    let rear = fp.length_m - fp.cg_to_front_bumper_m;
    along <= front && along >= -rear && across.abs() <= 0.5 * fp.width_m
}

/// Marks every cone that the footprint touches along the trace; returns one flag per cone.
pub fn cones_touched(samples: &[Sample], cones: &[Cone], fp: &VehicleFootprint) -> Vec<bool> {
    let mut hit = vec![false; cones.len()];
    let reach = fp.length_m.max(fp.width_m);
    let mut check = |x: f64, y: f64, yaw: f64| {
        for (k, cone) in cones.iter().enumerate() {
            if hit[k] || (cone.x_m - x).abs() > reach || (cone.y_m - y).abs() > reach {
                continue;
            }
            if footprint_contains(fp, x, y, yaw, cone) {
                hit[k] = true;
            }
        }
    };
    if let Some(first) = samples.first() {
        check(first.x_m, first.y_m, first.yaw_rad);
    }
    for w in samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let dist = (b.x_m - a.x_m).hypot(b.y_m - a.y_m);
        let n = (dist / CONE_CHECK_STEP_M).ceil().clamp(1.0, 10_000.0) as usize;
        for j in 1..=n {
            let f = j as f64 / n as f64;
            check(
                a.x_m + f * (b.x_m - a.x_m),
                a.y_m + f * (b.y_m - a.y_m),
                a.yaw_rad + f * (b.yaw_rad - a.yaw_rad),
            );
        }
    }
    hit
}

/// Computes the metrics over the samples.
pub fn double_lane_change_metrics(
    samples: &[Sample],
    cones: &[Cone],
    fp: &VehicleFootprint,
) -> Result<DoubleLaneChangeMetrics, MetricsError> {
    fp.validate()?;
    let cones_hit = cones_touched(samples, cones, fp)
        .into_iter()
        .filter(|h| *h)
        .count();
    Ok(DoubleLaneChangeMetrics {
        cones_hit,
        max_ay_mps2: samples
            .iter()
            .fold(0.0f64, |m, s| m.max(s.lateral_accel_mps2.abs())),
        max_torque_nm: samples
            .iter()
            .fold(0.0f64, |m, s| m.max(s.torsion_bar_torque_nm.abs())),
    })
}
