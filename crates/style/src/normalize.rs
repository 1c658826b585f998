//! Fitting the curve normalization (`steerfeel_core::recognizer::FeatureNormalization`) to the
//! training events, and the effect size that judges a feature: the one-way ANOVA eta^2 of the
//! latent style.
//!
//! For each feature `x` and the log curve radius `L = ln R` of each event
//! (`steerfeel_core::recognizer::curve_radius_m`, from the event's own features), least squares fits
//! the population mean `mu(L)` as a quadratic in `L`; the log spread is a second quadratic fitted
//! to `ln e^2` of the residuals `e`, shifted by `E[ln chi^2_1] = -1.2704` so that `sigma` is the
//! residuals' standard deviation for normal residuals. With fewer than three distinct radii the
//! degree drops (two: a line; one: a constant). Straight-line events (no measurable radius) take
//! the largest finite `L`.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use steerfeel_core::recognizer::{
    curve_radius_m, FeatureNormalization, FeatureVector, Quadratic, N_FEATURES,
};
use steerfeel_core::Style;

/// `E[ln z^2]` for a standard normal `z` (minus the Euler-Mascheroni constant minus ln 2).
const MEAN_LOG_CHI2_1: f64 = -1.270_362_845_461_478;

/// Added to the squared residuals before the log, relative to the feature's variance, so an exact
/// fit (a residual of zero) does not give `ln 0`.
const RESIDUAL_FLOOR: f64 = 1e-12;

/// The fitted normalization as stored in the model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NormalizationParams {
    /// Range of `ln R` (R in m) over the training events: `[min, max]`.
    pub log_radius_range: Vec<f64>,
    /// Per feature, the mean's quadratic coefficients `[c0, c1, c2]` in `ln R`.
    pub mean: Vec<Vec<f64>>,
    /// Per feature, the log spread's quadratic coefficients.
    pub log_scale: Vec<Vec<f64>>,
}

impl NormalizationParams {
    /// As the core recognizer's fixed arrays (enabled). Call on validated params.
    pub fn to_core(&self) -> FeatureNormalization {
        let q = |m: &[Vec<f64>]| -> [Quadratic; N_FEATURES] {
            std::array::from_fn(|k| {
                std::array::from_fn(|j| m.get(k).and_then(|r| r.get(j)).copied().unwrap_or(0.0))
            })
        };
        FeatureNormalization {
            enabled: true,
            log_radius_range: [
                self.log_radius_range.first().copied().unwrap_or(0.0),
                self.log_radius_range.get(1).copied().unwrap_or(0.0),
            ],
            mean: q(&self.mean),
            log_scale: q(&self.log_scale),
        }
    }
}

/// `ln R` of each event, with straights (and any non-finite radius) at the largest finite value.
fn log_radii(radii: &[f64]) -> Vec<f64> {
    let finite: Vec<f64> = radii
        .iter()
        .filter(|r| r.is_finite() && **r > 0.0)
        .map(|r| r.ln())
        .collect();
    let top = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let top = if top.is_finite() { top } else { 0.0 };
    radii
        .iter()
        .map(|r| {
            if r.is_finite() && *r > 0.0 {
                r.ln()
            } else {
                top
            }
        })
        .collect()
}

/// Least-squares quadratic (or lower degree where the radii do not support one) of `y` in `l`.
fn fit_quadratic(l: &[f64], y: &[f64]) -> Quadratic {
    let mut distinct: Vec<f64> = l.to_vec();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let degree = distinct.len().saturating_sub(1).min(2);
    let n = l.len().max(1) as f64;
    if degree == 0 {
        return [y.iter().sum::<f64>() / n, 0.0, 0.0];
    }
    // Normal equations in the centred variable for conditioning, then expanded back.
    let l0 = l.iter().sum::<f64>() / n;
    let mut a = Matrix3::<f64>::zeros();
    let mut b = Vector3::<f64>::zeros();
    for (&li, &yi) in l.iter().zip(y) {
        let t = li - l0;
        let basis = [1.0, t, t * t];
        for r in 0..=degree {
            b[r] += basis[r] * yi;
            for c in 0..=degree {
                a[(r, c)] += basis[r] * basis[c];
            }
        }
    }
    for k in degree + 1..3 {
        a[(k, k)] = 1.0; // unused coefficient: pinned to zero
    }
    let x = a.lu().solve(&b).unwrap_or_else(Vector3::zeros);
    // c0 + c1 (L - l0) + c2 (L - l0)^2 in powers of L.
    [
        x[0] - x[1] * l0 + x[2] * l0 * l0,
        x[1] - 2.0 * x[2] * l0,
        x[2],
    ]
}

/// Fits the normalization to the training events' features.
pub fn fit_normalization(features: &[FeatureVector]) -> NormalizationParams {
    let radii: Vec<f64> = features.iter().map(curve_radius_m).collect();
    let l = log_radii(&radii);
    let lo = l.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = l.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 0.0) };
    let mut mean = Vec::with_capacity(N_FEATURES);
    let mut log_scale = Vec::with_capacity(N_FEATURES);
    for k in 0..N_FEATURES {
        let y: Vec<f64> = features.iter().map(|f| f[k]).collect();
        let m = fit_quadratic(&l, &y);
        let residuals: Vec<f64> = l
            .iter()
            .zip(&y)
            .map(|(&li, &yi)| yi - steerfeel_core::recognizer::quadratic(&m, li))
            .collect();
        let n = residuals.len().max(1) as f64;
        let variance = residuals.iter().map(|e| e * e).sum::<f64>() / n;
        let floor = RESIDUAL_FLOOR * variance.max(f64::MIN_POSITIVE);
        let log_sq: Vec<f64> = residuals.iter().map(|e| (e * e + floor).ln()).collect();
        let s = fit_quadratic(&l, &log_sq);
        // ln sigma = (ln e^2 - E[ln chi^2_1]) / 2.
        let half = |c: f64| 0.5 * c;
        log_scale.push(vec![half(s[0] - MEAN_LOG_CHI2_1), half(s[1]), half(s[2])]);
        mean.push(m.to_vec());
    }
    NormalizationParams {
        log_radius_range: vec![lo, hi],
        mean,
        log_scale,
    }
}

/// One-way ANOVA eta^2 of `groups` on `values`: between-group over total sum of squares (0 when
/// the values do not vary). Pairs with a `None` group are left out.
pub fn eta_squared(values: &[f64], groups: &[Option<Style>]) -> f64 {
    let pairs: Vec<(f64, Style)> = values
        .iter()
        .zip(groups)
        .filter_map(|(&v, g)| g.map(|g| (v, g)))
        .collect();
    let n = pairs.len() as f64;
    if pairs.is_empty() {
        return 0.0;
    }
    let grand = pairs.iter().map(|p| p.0).sum::<f64>() / n;
    let total: f64 = pairs.iter().map(|p| (p.0 - grand).powi(2)).sum();
    if total <= 0.0 {
        return 0.0;
    }
    let between: f64 = Style::ALL
        .iter()
        .map(|&s| {
            let g: Vec<f64> = pairs.iter().filter(|p| p.1 == s).map(|p| p.0).collect();
            if g.is_empty() {
                0.0
            } else {
                let m = g.iter().sum::<f64>() / g.len() as f64;
                g.len() as f64 * (m - grand).powi(2)
            }
        })
        .sum();
    between / total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quadratic_in_log_radius_is_recovered_and_normalized_to_unit_spread() {
        // Feature k = (1 + k) + 2 L - 0.1 L^2 plus noise of spread 0.5 at every radius.
        let mut features = Vec::new();
        let mut radii = Vec::new();
        let mut noise = crate::rng::SplitMix64::new(3);
        for i in 0..3000 {
            let r = [40.0, 100.0, 250.0][i % 3];
            let l: f64 = f64::ln(r);
            let mut f: FeatureVector = std::array::from_fn(|k| {
                (1 + k) as f64 + 2.0 * l - 0.1 * l * l + 0.5 * noise.normal()
            });
            // The radius the features carry: mean a_y = R r^2 at a mean yaw rate of 0.2 rad/s.
            f[6] = 0.2;
            f[4] = r * 0.04;
            features.push(f);
            radii.push(r);
        }
        let p = fit_normalization(&features);
        // Three radii determine the quadratic; its values there are the means (the coefficients
        // themselves are ill-conditioned over a narrow range of L, so the values are checked).
        for k in (0..N_FEATURES).filter(|&k| k != 4 && k != 6) {
            let m: Quadratic = [p.mean[k][0], p.mean[k][1], p.mean[k][2]];
            for r in [40.0f64, 100.0, 250.0] {
                let l = r.ln();
                let truth = (1 + k) as f64 + 2.0 * l - 0.1 * l * l;
                let fitted = steerfeel_core::recognizer::quadratic(&m, l);
                assert!(
                    (fitted - truth).abs() < 0.05,
                    "feature {k} at {r} m: {fitted} vs {truth}"
                );
            }
        }
        let core = p.to_core();
        let z: Vec<f64> = features.iter().map(|f| core.apply(f)[5]).collect();
        assert_eq!(radii.len(), features.len());
        let mean = z.iter().sum::<f64>() / z.len() as f64;
        let sd = (z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / z.len() as f64).sqrt();
        assert!(mean.abs() < 0.05, "{mean}");
        assert!((sd - 1.0).abs() < 0.05, "{sd}");
    }

    #[test]
    fn fewer_radii_lower_the_degree_and_a_straight_takes_the_top_radius() {
        // Three events on a 50 m radius (mean a_y 2, mean yaw rate 0.2) and a straight (yaw 0).
        let features: Vec<FeatureVector> = (0..4)
            .map(|i| {
                let mut f = [i as f64; N_FEATURES];
                f[4] = 2.0;
                f[6] = if i < 3 { 0.2 } else { 0.0 };
                f
            })
            .collect();
        let p = fit_normalization(&features);
        assert!((p.log_radius_range[0] - 50f64.ln()).abs() < 1e-12);
        assert_eq!(p.log_radius_range[0], p.log_radius_range[1]);
        assert_eq!(p.mean[0][1], 0.0);
        assert!((p.mean[0][0] - 1.5).abs() < 1e-12);
    }

    #[test]
    fn eta_squared_is_between_over_total() {
        let v = [1.0, 1.0, 3.0, 3.0];
        let g = [
            Some(Style::Normal),
            Some(Style::Normal),
            Some(Style::Aggressive),
            Some(Style::Aggressive),
        ];
        assert!((eta_squared(&v, &g) - 1.0).abs() < 1e-12);
        let g2 = [
            Some(Style::Normal),
            Some(Style::Aggressive),
            Some(Style::Normal),
            Some(Style::Aggressive),
        ];
        assert!(eta_squared(&v, &g2).abs() < 1e-12);
        assert_eq!(eta_squared(&v, &[None; 4]), 0.0);
    }
}
