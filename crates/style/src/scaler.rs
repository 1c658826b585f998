//! Min-max scaling of the features to [0, 1] over the training events.

use serde::{Deserialize, Serialize};
use steerfeel_core::recognizer::{FeatureVector, N_FEATURES};

/// Per-feature minimum and maximum of the training data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MinMaxScaler {
    /// Minimum per feature.
    pub min: Vec<f64>,
    /// Maximum per feature.
    pub max: Vec<f64>,
}

impl MinMaxScaler {
    /// Fits to the data (at least one row).
    pub fn fit(data: &[FeatureVector]) -> Self {
        let mut min = vec![f64::INFINITY; N_FEATURES];
        let mut max = vec![f64::NEG_INFINITY; N_FEATURES];
        for row in data {
            for j in 0..N_FEATURES {
                min[j] = min[j].min(row[j]);
                max[j] = max[j].max(row[j]);
            }
        }
        MinMaxScaler { min, max }
    }

    /// 1 / (max - min) per feature; a constant feature gets 1 so it maps to 0 instead of NaN.
    pub fn inv_range(&self) -> [f64; N_FEATURES] {
        let mut inv = [1.0; N_FEATURES];
        for (j, v) in inv.iter_mut().enumerate() {
            let r = self.max[j] - self.min[j];
            if r > 0.0 {
                *v = 1.0 / r;
            }
        }
        inv
    }

    /// Scales one row.
    pub fn transform(&self, row: &FeatureVector) -> FeatureVector {
        let inv = self.inv_range();
        let mut z = [0.0; N_FEATURES];
        for j in 0..N_FEATURES {
            z[j] = (row[j] - self.min[j]) * inv[j];
        }
        z
    }
}
