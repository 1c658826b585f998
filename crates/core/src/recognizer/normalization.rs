//! Curve normalization of the event features: each feature measured against what the training
//! population does on a curve of the same radius.
//!
//! On a road with curves of different radii the Table 1 features of one event are set mostly by
//! the curve: yaw rate is v / R, the steering angle and its rate follow the curvature. A driver's
//! style moves them far less than the road does, so a clustering of the raw features finds the
//! curves (issue 11). Normalization takes the road out with the event's own measurement of it:
//! the curve radius from the event's own mean lateral acceleration and mean yaw rate,
//! `R = mean|a_y| / mean|r|^2` (steady cornering: `a_y = v r`, `R = v / r`; means rather than the
//! peak, so sensor noise averages out). With `L = ln R`, clamped to the training range, each feature `x`
//! becomes `(x - mu(L)) / sigma(L)`, where `mu` and `ln sigma` are quadratics in `L` fitted
//! offline to the training events (`steerfeel-style`). No course map is needed: the radius comes
//! from the same signals as the features.
//!
//! [`FeatureNormalization::IDENTITY`] leaves the features as they are: the paper's pipeline.

use super::features::{FeatureVector, N_FEATURES};

/// Index of the mean |lateral acceleration| in the feature vector.
const MEAN_LATERAL_ACCEL: usize = 4;
/// Index of the mean |yaw rate| in the feature vector.
const MEAN_YAW_RATE: usize = 6;

/// Coefficients of the quadratic `c[0] + c[1] L + c[2] L^2`.
pub type Quadratic = [f64; 3];

/// Yaw rate below which an event has no measurable curve radius, rad/s (a straight-line event:
/// its radius is taken as the largest of the training range).
pub const MIN_YAW_RATE_RADPS: f64 = 1e-4;

/// Per-feature curve normalization; see the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeatureNormalization {
    /// Off: the features pass unchanged (the paper's Table 1).
    pub enabled: bool,
    /// The training events' range of `ln R` (R in m); `L` is clamped to it.
    pub log_radius_range: [f64; 2],
    /// Population mean of each feature as a quadratic in `L`.
    pub mean: [Quadratic; N_FEATURES],
    /// Natural log of the population spread of each feature as a quadratic in `L`.
    pub log_scale: [Quadratic; N_FEATURES],
}

impl FeatureNormalization {
    /// No normalization.
    pub const IDENTITY: FeatureNormalization = FeatureNormalization {
        enabled: false,
        log_radius_range: [0.0, 0.0],
        mean: [[0.0; 3]; N_FEATURES],
        log_scale: [[0.0; 3]; N_FEATURES],
    };

    /// The normalized features of an event (its curve radius from the features themselves:
    /// [`curve_radius_m`]; a straight, or a radius that is not a positive number, reads as the
    /// range's largest).
    pub fn apply(&self, features: &FeatureVector) -> FeatureVector {
        if !self.enabled {
            return *features;
        }
        let [lo, hi] = self.log_radius_range;
        let radius = curve_radius_m(features);
        let l = if radius > 0.0 && radius.is_finite() {
            libm::log(radius).clamp(lo, hi)
        } else {
            hi
        };
        let mut out = [0.0; N_FEATURES];
        for (k, o) in out.iter_mut().enumerate() {
            let m = quadratic(&self.mean[k], l);
            let s = libm::exp(quadratic(&self.log_scale[k], l));
            *o = (features[k] - m) / s;
        }
        out
    }

    /// All numbers finite and the range ordered (when enabled).
    pub fn is_valid(&self) -> bool {
        let finite = |q: &[Quadratic; N_FEATURES]| q.iter().flatten().all(|v| v.is_finite());
        !self.enabled
            || (self.log_radius_range.iter().all(|v| v.is_finite())
                && self.log_radius_range[0] <= self.log_radius_range[1]
                && finite(&self.mean)
                && finite(&self.log_scale))
    }
}

/// `c[0] + c[1] l + c[2] l^2`.
pub fn quadratic(c: &Quadratic, l: f64) -> f64 {
    c[0] + l * (c[1] + l * c[2])
}

/// The curve radius of an event from its Table 1 features, m: mean |a_y| / (mean |r|)^2;
/// infinite when the mean yaw rate is below [`MIN_YAW_RATE_RADPS`].
pub fn curve_radius_m(features: &FeatureVector) -> f64 {
    let r = libm::fabs(features[MEAN_YAW_RATE]);
    if r < MIN_YAW_RATE_RADPS {
        f64::INFINITY
    } else {
        libm::fabs(features[MEAN_LATERAL_ACCEL]) / (r * r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identity_passes_and_a_fitted_one_centres_and_scales() {
        // An event at 20 m/s on a 100 m radius: mean a_y 4 m/s^2, mean yaw rate 0.2 rad/s.
        let on = |radius: f64, x0: f64| -> FeatureVector {
            let r = 0.2;
            [
                x0,
                2.0,
                3.0,
                4.0,
                radius * r * r,
                6.0,
                r,
                8.0,
                9.0,
                10.0,
                25.0,
                2.0,
                1.5,
            ]
        };
        let f = on(100.0, 1.0);
        assert_eq!(FeatureNormalization::IDENTITY.apply(&f), f);
        let mut n = FeatureNormalization {
            enabled: true,
            log_radius_range: [libm::log(10.0), libm::log(1000.0)],
            mean: [[0.0; 3]; N_FEATURES],
            log_scale: [[0.0; 3]; N_FEATURES],
        };
        // Feature 0: mean 1 + L, spread e^(0.5 L) = sqrt(R).
        n.mean[0] = [1.0, 1.0, 0.0];
        n.log_scale[0] = [0.0, 0.5, 0.0];
        let r: f64 = 100.0;
        let l = r.ln();
        let x = 1.0 + l + 2.0 * r.sqrt();
        let out = n.apply(&on(r, x));
        assert!((out[0] - 2.0).abs() < 1e-9, "{}", out[0]);
        // Clamped: a radius beyond the range reads as the range's end; a straight as its top.
        let far = n.apply(&on(1e6, 1.0))[0];
        assert_eq!(far, n.apply(&on(1000.0, 1.0))[0]);
        let mut straight = on(100.0, 1.0);
        straight[6] = 0.0;
        assert_eq!(n.apply(&straight)[0], far);
        straight[6] = f64::NAN;
        assert_eq!(n.apply(&straight)[0], far);
        assert!(n.is_valid());
        n.mean[3][1] = f64::NAN;
        assert!(!n.is_valid());
    }

    #[test]
    fn radius_is_mean_lateral_acceleration_over_mean_yaw_rate_squared() {
        // 20 m/s on a 100 m radius: r = 0.2 rad/s, a_y = 4 m/s^2.
        let mut f = [0.0; N_FEATURES];
        f[4] = 4.0;
        f[6] = 0.2;
        assert!((curve_radius_m(&f) - 100.0).abs() < 1e-9);
        f[6] = 0.0;
        assert_eq!(curve_radius_m(&f), f64::INFINITY);
    }
}
