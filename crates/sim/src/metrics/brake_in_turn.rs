//! Braking in a turn: the combined (friction-circle) acceleration, the steady turn before the
//! brakes and the deceleration achieved. Definitions in `docs/metrics.md`.

use super::GRAVITY_MPS2;
use serde::Serialize;

/// Metrics of a brake-in-turn run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BrakeInTurnMetrics {
    /// Largest sqrt(a_x^2 + a_y^2) of the body over the analysis window (the steady turn's last
    /// second and the braking), in g.
    pub max_combined_accel_g: f64,
    /// Mean lateral acceleration over the steady turn before the brakes come on.
    pub steady_lateral_accel_mps2: f64,
    /// Mean deceleration (minus the longitudinal acceleration) after the brakes come on.
    pub mean_decel_mps2: f64,
}

/// The metrics from the window's time, longitudinal and lateral accelerations, with the brakes
/// coming on at `brake_at_s`. NaN where a part of the window is empty.
pub fn brake_in_turn_metrics(
    time_s: &[f64],
    longitudinal_accel_mps2: &[f64],
    lateral_accel_mps2: &[f64],
    brake_at_s: f64,
) -> BrakeInTurnMetrics {
    let max_combined = longitudinal_accel_mps2
        .iter()
        .zip(lateral_accel_mps2)
        .map(|(ax, ay)| ax.hypot(*ay))
        .fold(f64::NAN, f64::max);
    let mean = |values: &mut dyn Iterator<Item = f64>| {
        let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
        if n == 0 {
            f64::NAN
        } else {
            sum / n as f64
        }
    };
    let steady = mean(
        &mut time_s
            .iter()
            .zip(lateral_accel_mps2)
            .filter(|(t, _)| **t < brake_at_s)
            .map(|(_, a)| *a),
    );
    let decel = mean(
        &mut time_s
            .iter()
            .zip(longitudinal_accel_mps2)
            .filter(|(t, _)| **t >= brake_at_s)
            .map(|(_, a)| -*a),
    );
    BrakeInTurnMetrics {
        max_combined_accel_g: max_combined / GRAVITY_MPS2,
        steady_lateral_accel_mps2: steady,
        mean_decel_mps2: decel,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combined_is_the_largest_vector_sum_and_the_means_split_at_the_onset() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let ax = [0.0, 0.0, -3.0, -5.0];
        let ay = [2.0, 4.0, 4.0, 0.0];
        let m = brake_in_turn_metrics(&t, &ax, &ay, 2.0);
        assert!((m.max_combined_accel_g * GRAVITY_MPS2 - 5.0).abs() < 1e-12);
        assert_eq!(m.steady_lateral_accel_mps2, 3.0);
        assert_eq!(m.mean_decel_mps2, 4.0);
    }
}
