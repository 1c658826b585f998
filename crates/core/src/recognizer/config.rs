//! The recognizer's immutable configuration: segmentation thresholds, scaler, projection, network
//! weights and the decision rule, all in fixed arrays. The dimensions of those arrays
//! ([`N_COMPONENTS`], [`N_HIDDEN`], [`N_STYLES`]) live here with them; `network` evaluates them.

use super::features::N_FEATURES;
use super::normalization::FeatureNormalization;

/// Principal components kept (network inputs).
pub const N_COMPONENTS: usize = 3;
/// Hidden neurons (paper: 10).
pub const N_HIDDEN: usize = 10;
/// Network outputs, one per `Style` in index order.
pub const N_STYLES: usize = 3;

/// How the recognizer decides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RecognizerMode {
    /// The paper's: the first completed event decides, then a Flag locks the style.
    Once,
    /// Every event is classified; confidence and hysteresis decide when the style changes.
    Continuous,
}

/// Steering-event segmentation by |steering-wheel angle|.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentationConfig {
    /// An event starts at the first sample with |angle| above this (rad). Default 10 deg.
    pub on_threshold_rad: f64,
    /// An active event ends at the first sample with |angle| below this (rad); that sample is not
    /// part of the event. Default 9 deg (1 deg of hysteresis keeps sensor noise from chopping one
    /// steering action into many).
    pub off_threshold_rad: f64,
    /// Events whose first-to-last sample span is shorter than this (s) are discarded as blips.
    /// Default 2 s: taking a curve lasts longer (on the recognition course at least 5 s), while
    /// the corrections after a curve and weaves on a straight that cross the threshold last
    /// 0.2-1.5 s.
    pub min_duration_s: f64,
}

impl Default for SegmentationConfig {
    fn default() -> Self {
        SegmentationConfig {
            on_threshold_rad: 10.0_f64.to_radians(),
            off_threshold_rad: 9.0_f64.to_radians(),
            min_duration_s: 2.0,
        }
    }
}

/// The continuous mode's decision rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousConfig {
    /// An event votes for a change only if its top probability is at least this. Default 0.6.
    pub confidence: f64,
    /// Consecutive confident votes for the same new style needed to switch. Default 2: one odd
    /// event never switches, a sustained change is followed after two events.
    pub switch_events: u16,
}

impl Default for ContinuousConfig {
    fn default() -> Self {
        ContinuousConfig {
            confidence: 0.6,
            switch_events: 2,
        }
    }
}

/// Weights of the 3-10-3 network: sigmoid hidden layer, softmax output. Output `k` is the
/// probability of `Style::from_index(k)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NetworkWeights {
    /// Hidden-layer weights, `[hidden][input]`.
    pub hidden_weights: [[f64; N_COMPONENTS]; N_HIDDEN],
    /// Hidden-layer biases.
    pub hidden_bias: [f64; N_HIDDEN],
    /// Output-layer weights, `[output][hidden]`.
    pub output_weights: [[f64; N_HIDDEN]; N_STYLES],
    /// Output-layer biases.
    pub output_bias: [f64; N_STYLES],
}

/// Everything [`super::update`] needs; build it from the trained model and [`validate`](Self::validate) it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecognizerConfig {
    /// Decision mode.
    pub mode: RecognizerMode,
    /// Event segmentation.
    pub segmentation: SegmentationConfig,
    /// Continuous-mode rule (unused in `Once` mode).
    pub continuous: ContinuousConfig,
    /// Curve normalization of the features before scaling ([`FeatureNormalization::IDENTITY`]
    /// for the paper's Table 1 features).
    pub normalization: FeatureNormalization,
    /// Min-max scaler: per-feature minimum of the training data.
    pub feature_min: [f64; N_FEATURES],
    /// Min-max scaler: per-feature 1 / (max - min) of the training data.
    pub feature_inv_range: [f64; N_FEATURES],
    /// Mean subtracted from the scaled features before projection (zeros for the paper's matrix).
    pub projection_mean: [f64; N_FEATURES],
    /// Projection matrix, `[feature][component]`: y = (z - mean) P.
    pub projection: [[f64; N_COMPONENTS]; N_FEATURES],
    /// The network.
    pub network: NetworkWeights,
}

/// Why a [`RecognizerConfig`] was refused; names the field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RecognizerConfigError {
    /// A value is NaN or infinite.
    NonFinite(&'static str),
    /// A value is out of its allowed range.
    OutOfRange(&'static str),
}

impl core::fmt::Display for RecognizerConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            RecognizerConfigError::NonFinite(field) => write!(f, "{field} is not finite"),
            RecognizerConfigError::OutOfRange(field) => write!(f, "{field} is out of range"),
        }
    }
}

fn all_finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

impl RecognizerConfig {
    /// Checks every number; the error names the first bad field.
    pub fn validate(&self) -> Result<(), RecognizerConfigError> {
        use RecognizerConfigError::{NonFinite, OutOfRange};
        let s = &self.segmentation;
        if !s.on_threshold_rad.is_finite() {
            return Err(NonFinite("segmentation.on_threshold_rad"));
        }
        if !s.off_threshold_rad.is_finite() {
            return Err(NonFinite("segmentation.off_threshold_rad"));
        }
        if !s.min_duration_s.is_finite() {
            return Err(NonFinite("segmentation.min_duration_s"));
        }
        if s.on_threshold_rad <= 0.0 {
            return Err(OutOfRange("segmentation.on_threshold_rad"));
        }
        if s.off_threshold_rad < 0.0 || s.off_threshold_rad > s.on_threshold_rad {
            return Err(OutOfRange("segmentation.off_threshold_rad"));
        }
        if s.min_duration_s < 0.0 {
            return Err(OutOfRange("segmentation.min_duration_s"));
        }
        let c = &self.continuous;
        if !c.confidence.is_finite() {
            return Err(NonFinite("continuous.confidence"));
        }
        if !(0.0..=1.0).contains(&c.confidence) {
            return Err(OutOfRange("continuous.confidence"));
        }
        if c.switch_events == 0 {
            return Err(OutOfRange("continuous.switch_events"));
        }
        if !self.normalization.is_valid() {
            return Err(NonFinite("normalization"));
        }
        if !all_finite(&self.feature_min) {
            return Err(NonFinite("feature_min"));
        }
        if !all_finite(&self.feature_inv_range) {
            return Err(NonFinite("feature_inv_range"));
        }
        if self.feature_inv_range.iter().any(|&v| v <= 0.0) {
            return Err(OutOfRange("feature_inv_range"));
        }
        if !all_finite(&self.projection_mean) {
            return Err(NonFinite("projection_mean"));
        }
        if !self.projection.iter().all(|r| all_finite(r)) {
            return Err(NonFinite("projection"));
        }
        let n = &self.network;
        if !n.hidden_weights.iter().all(|r| all_finite(r)) {
            return Err(NonFinite("network.hidden_weights"));
        }
        if !all_finite(&n.hidden_bias) {
            return Err(NonFinite("network.hidden_bias"));
        }
        if !n.output_weights.iter().all(|r| all_finite(r)) {
            return Err(NonFinite("network.output_weights"));
        }
        if !all_finite(&n.output_bias) {
            return Err(NonFinite("network.output_bias"));
        }
        Ok(())
    }
}
