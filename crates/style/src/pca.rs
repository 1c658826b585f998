//! Principal component analysis of the scaled features (eigen-decomposition of the sample
//! covariance, n - 1 denominator, as scikit-learn reports `explained_variance_`).
//!
//! Component signs are fixed so that each component's loadings sum to a positive number: the first
//! component then grows with steering intensity, and runs are reproducible.

use nalgebra::{DMatrix, SymmetricEigen};
use serde::Serialize;
use steerfeel_core::recognizer::{FeatureVector, N_COMPONENTS, N_FEATURES, N_TABLE1_FEATURES};

use crate::error::StyleError;

/// A fitted PCA.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pca {
    /// Mean of the input data per feature.
    pub mean: [f64; N_FEATURES],
    /// All ten principal axes, descending variance, each a unit vector over the features.
    pub components: Vec<[f64; N_FEATURES]>,
    /// Variance along each axis (n - 1 denominator), descending.
    pub explained_variance: Vec<f64>,
    /// Share of the total variance per axis.
    pub explained_variance_ratio: Vec<f64>,
}

impl Pca {
    /// Fits to at least two rows.
    pub fn fit(data: &[FeatureVector]) -> Result<Self, StyleError> {
        let n = data.len();
        if n < 2 {
            return Err(StyleError::NotEnoughSamples {
                stage: "PCA".into(),
                needed: 2,
                found: n,
            });
        }
        let mut mean = [0.0; N_FEATURES];
        for row in data {
            for j in 0..N_FEATURES {
                mean[j] += row[j] / n as f64;
            }
        }
        let mut cov = DMatrix::<f64>::zeros(N_FEATURES, N_FEATURES);
        for row in data {
            for a in 0..N_FEATURES {
                for b in 0..N_FEATURES {
                    cov[(a, b)] += (row[a] - mean[a]) * (row[b] - mean[b]);
                }
            }
        }
        cov /= (n - 1) as f64;
        let eig =
            SymmetricEigen::try_new(cov, 1e-14, 10_000).ok_or_else(|| StyleError::Numerical {
                stage: "PCA".into(),
                message: "covariance eigen-decomposition did not converge".into(),
            })?;
        let mut order: Vec<usize> = (0..N_FEATURES).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let total: f64 = eig.eigenvalues.iter().map(|v| v.max(0.0)).sum();
        if total.is_nan() || total <= 0.0 {
            return Err(StyleError::Numerical {
                stage: "PCA".into(),
                message: "the features have no variance".into(),
            });
        }
        let mut components = Vec::with_capacity(N_FEATURES);
        let mut explained_variance = Vec::with_capacity(N_FEATURES);
        for &k in &order {
            let mut axis = [0.0; N_FEATURES];
            for (j, a) in axis.iter_mut().enumerate() {
                *a = eig.eigenvectors[(j, k)];
            }
            if axis.iter().sum::<f64>() < 0.0 {
                axis.iter_mut().for_each(|a| *a = -*a);
            }
            components.push(axis);
            explained_variance.push(eig.eigenvalues[k].max(0.0));
        }
        let explained_variance_ratio = explained_variance.iter().map(|v| v / total).collect();
        Ok(Pca {
            mean,
            components,
            explained_variance,
            explained_variance_ratio,
        })
    }

    /// Share of variance kept by the first three components.
    pub fn retained_variance_ratio(&self) -> f64 {
        self.explained_variance_ratio
            .iter()
            .take(N_COMPONENTS)
            .sum()
    }

    /// Projection matrix `[feature][component]` of the first three components.
    pub fn projection(&self) -> [[f64; N_COMPONENTS]; N_FEATURES] {
        let mut p = [[0.0; N_COMPONENTS]; N_FEATURES];
        for (j, row) in p.iter_mut().enumerate() {
            for (k, v) in row.iter_mut().enumerate() {
                *v = self.components[k][j];
            }
        }
        p
    }
}

/// y = (z - mean) P for one row.
pub fn project(
    z: &FeatureVector,
    mean: &[f64; N_FEATURES],
    p: &[[f64; N_COMPONENTS]; N_FEATURES],
) -> [f64; N_COMPONENTS] {
    let mut y = [0.0; N_COMPONENTS];
    for j in 0..N_FEATURES {
        for k in 0..N_COMPONENTS {
            y[k] += (z[j] - mean[j]) * p[j][k];
        }
    }
    y
}

/// The paper's printed projection matrix (§2.2, Y = Z P) as the pipeline uses it: its ten rows
/// for the Table 1 features, then zero rows for the speed-choice features, which the paper does
/// not have.
pub fn paper_projection() -> [[f64; N_COMPONENTS]; N_FEATURES] {
    let mut p = [[0.0; N_COMPONENTS]; N_FEATURES];
    p[..N_TABLE1_FEATURES].copy_from_slice(&PAPER_PROJECTION);
    p
}

/// The paper's printed 10 x 3 projection matrix (§2.2, Y = Z P), rows in our feature order.
///
/// The paper does not say which feature is Z1..Z10; we assume Table 1's order read as (mean, max)
/// pairs, which is [`steerfeel_core::recognizer::FEATURE_NAMES`]. It is applied to min-max scaled
/// features without centring, as printed.
pub const PAPER_PROJECTION: [[f64; N_COMPONENTS]; N_TABLE1_FEATURES] = [
    [0.3553, 0.3584, 0.3273],
    [0.2748, 0.0173, 0.0702],
    [0.3028, 0.4721, 0.2182],
    [0.0618, 0.0953, 0.4238],
    [0.2458, 0.2089, 0.3483],
    [0.4888, 0.6032, 0.0793],
    [0.1849, 0.4508, 0.0097],
    [0.3445, 0.3259, 0.3353],
    [0.1597, 0.1828, 0.1104],
    [0.3291, 0.5688, 0.3008],
];
