//! Outlier screening of event features (the paper's "initial screening" that took 330 events to
//! 300).
//!
//! Rule (Tukey's fences, per feature): with Q1 and Q3 the 25 % and 75 % quantiles (linear
//! interpolation between order statistics) and IQR = Q3 - Q1, an event is removed when any of
//! its features lies outside [Q1 - k IQR, Q3 + k IQR]. The default k = 1.5 (Tukey's inner
//! fence) removes about 15 % of the simulated course's events: losses of control and curves
//! with an oscillating exit, whose steering-rate and torque peaks would otherwise stretch the
//! min-max ranges and squeeze every ordinary event into a corner of the scaled space. With
//! k = 3 (far-out fences) only gross errors go, and the clusters follow the curves' radii more
//! than the drivers' styles (README, measured figures). A feature with IQR = 0 is not used for
//! screening.

use serde::Serialize;
use steerfeel_core::recognizer::{FeatureVector, N_FEATURES};

/// Result of screening.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Screening {
    /// Indices of the kept events, ascending.
    pub kept: Vec<usize>,
    /// Indices of the removed events, ascending.
    pub removed: Vec<usize>,
    /// How many events each feature flagged (an event can be flagged by several).
    pub flags_per_feature: [usize; N_FEATURES],
    /// Lower fence per feature.
    pub lower_fence: [f64; N_FEATURES],
    /// Upper fence per feature.
    pub upper_fence: [f64; N_FEATURES],
}

/// Quantile `q` in [0, 1] of sorted data, linear interpolation (NumPy's default).
pub fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let pos = q * (sorted.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = pos.ceil() as usize;
    sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
}

/// Applies the fences with multiplier `k`.
pub fn screen_outliers(features: &[FeatureVector], k: f64) -> Screening {
    let mut lower = [f64::NEG_INFINITY; N_FEATURES];
    let mut upper = [f64::INFINITY; N_FEATURES];
    for j in 0..N_FEATURES {
        let mut col: Vec<f64> = features.iter().map(|f| f[j]).collect();
        col.sort_by(f64::total_cmp);
        let q1 = quantile_sorted(&col, 0.25);
        let q3 = quantile_sorted(&col, 0.75);
        let iqr = q3 - q1;
        if iqr > 0.0 {
            lower[j] = q1 - k * iqr;
            upper[j] = q3 + k * iqr;
        }
    }
    let mut flags = [0usize; N_FEATURES];
    let mut kept = Vec::new();
    let mut removed = Vec::new();
    for (i, f) in features.iter().enumerate() {
        let mut out = false;
        for j in 0..N_FEATURES {
            if f[j] < lower[j] || f[j] > upper[j] {
                flags[j] += 1;
                out = true;
            }
        }
        if out {
            removed.push(i);
        } else {
            kept.push(i);
        }
    }
    Screening {
        kept,
        removed,
        flags_per_feature: flags,
        lower_fence: lower,
        upper_fence: upper,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_numpy_linear() {
        // numpy.quantile([1, 2, 3, 4], [0.25, 0.75]) = [1.75, 3.25]
        let s = [1.0, 2.0, 3.0, 4.0];
        assert!((quantile_sorted(&s, 0.25) - 1.75).abs() < 1e-12);
        assert!((quantile_sorted(&s, 0.75) - 3.25).abs() < 1e-12);
    }

    #[test]
    fn a_gross_value_is_removed_and_the_tail_kept() {
        let mut data: Vec<FeatureVector> = (0..40).map(|i| [f64::from(i); N_FEATURES]).collect();
        // Untouched column: Q1 = 9.75, Q3 = 29.25, IQR = 19.5, upper fence 87.75 with k = 3.
        // A column with one value moved to the top has Q1 = 10.75, Q3 = 30.25: fence 88.75.
        data[5][3] = 88.0; // inside its column's fence
        data[6][7] = 89.0; // outside
        let s = screen_outliers(&data, 3.0);
        assert_eq!(s.removed, vec![6]);
        assert_eq!(s.flags_per_feature[7], 1);
        assert!((s.upper_fence[0] - 87.75).abs() < 1e-12);
    }
}
