//! `steerfeel-style`: the offline driving-style recognition pipeline (paper §2, DESIGN §6).
//!
//! Logs ([`log`], through a [`column_map`]) -> steering events and Table 1 features ([`segment`])
//! -> outlier screening ([`screening`]) -> min-max scaling ([`scaler`]) -> PCA to 3D ([`pca`])
//! -> Fuzzy C-Means ([`fcm`]) -> 3-10-3 network on membership degrees ([`bpnn`]) -> the model
//! artifact ([`model`]) that `steerfeel_core::recognizer` runs online. [`recognize`] and
//! [`population`] are the entry points the CLI calls; [`text`] prints their reports.

// Small dense linear algebra reads clearest with explicit indices (w[j][k] * y[k]).
#![allow(clippy::needless_range_loop)]

pub mod bpnn;
pub mod ceiling;
pub mod column_map;
pub mod error;
pub mod fcm;
pub mod log;
pub mod model;
pub mod normalize;
pub mod pca;
pub mod population;
pub mod recognize;
pub mod rng;
pub mod scaler;
pub mod screening;
pub mod segment;
pub mod text;
pub mod train;

use serde::Serialize;
use steerfeel_core::recognizer::N_STYLES;
use steerfeel_core::Style;

pub use column_map::{ColumnMap, ColumnSpec, Signal, Unit};
pub use error::StyleError;
pub use log::{read_log, SignalLog};
pub use model::{FeatureSet, Model, ProjectionSource, MODEL_FORMAT_VERSION};
pub use normalize::{eta_squared, fit_normalization, NormalizationParams};
pub use population::{
    read_truth, score_drivers, score_population, train_from_dir, AccuracyAfterEvents, DriverLog,
    PopulationRow, PopulationScore, TruthRow,
};
pub use recognize::{
    recognize_log, recognize_samples, RecognitionReport, RecognizedEvent, StyleProbabilities,
};
pub use segment::{segment_events, Event};
pub use steerfeel_core::recognizer::RecognizerMode;
pub use train::{train, ClusterUnit, FeatureEffect, TrainOptions, TrainReport, TrainingSample};

/// The style with the largest value (first on ties).
pub fn argmax_style(values: &[f64; N_STYLES]) -> Style {
    let mut best = 0;
    for k in 1..N_STYLES {
        if values[k] > values[best] {
            best = k;
        }
    }
    Style::from_index(best).unwrap_or(Style::Normal)
}

/// A count per style, serialized with style names as keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct StyleCounts {
    /// Aggressive.
    pub aggressive: usize,
    /// Normal.
    pub normal: usize,
    /// Conservative.
    pub conservative: usize,
}

impl StyleCounts {
    /// Adds one to `style`.
    pub fn add(&mut self, style: Style) {
        match style {
            Style::Aggressive => self.aggressive += 1,
            Style::Normal => self.normal += 1,
            Style::Conservative => self.conservative += 1,
        }
    }

    /// The count of `style`.
    pub fn get(&self, style: Style) -> usize {
        match style {
            Style::Aggressive => self.aggressive,
            Style::Normal => self.normal,
            Style::Conservative => self.conservative,
        }
    }
}

/// Serializes an optional style as its name or `null`.
pub(crate) fn serialize_style<S: serde::Serializer>(
    s: &Option<Style>,
    ser: S,
) -> Result<S::Ok, S::Error> {
    match s {
        Some(style) => ser.serialize_str(style.name()),
        None => ser.serialize_none(),
    }
}
