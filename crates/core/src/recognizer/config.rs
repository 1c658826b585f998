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
    /// A kept event's exit window after its last sample (s), over which its exit acceleration
    /// is read (`features` module docs); the event is classified when the window ends. Default
    /// 6 s: a driver accelerates hardest just out of a curve, where its speed is furthest below
    /// the straight-road speed it wants, and on the recognition course 6 s after the event
    /// covers that at every style's acceleration.
    pub exit_window_s: f64,
    /// Time constant of the speed derivative's two low passes (s; `SpeedDerivative`). Default
    /// 0.5 s: it smooths the bus's speed resolution and noise, and still follows a braking or
    /// acceleration phase of a few seconds.
    pub accel_time_constant_s: f64,
}

impl Default for SegmentationConfig {
    fn default() -> Self {
        SegmentationConfig {
            on_threshold_rad: 10.0_f64.to_radians(),
            off_threshold_rad: 9.0_f64.to_radians(),
            min_duration_s: 2.0,
            exit_window_s: 6.0,
            accel_time_constant_s: 0.5,
        }
    }
}

/// The continuous mode's decision rule: a running posterior with forgetting and a margin
/// (`DecisionState::add_event`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousConfig {
    /// Weight of the evidence so far when a new event arrives, 0..1. Default 0.7: an event's
    /// weight halves after two more events, so the decision rests on about the last
    /// `1 / (1 - 0.7)` = 3.3 events' worth of evidence and still follows a change of style.
    pub forgetting: f64,
    /// Lead in log evidence (natural log) another style needs over the current one to replace
    /// it. Default ln 4: four times as likely. With the forgetting above, one odd event, however
    /// confident, never switches after a run of consistent ones, and two to three confident
    /// events of a new style do.
    pub switch_margin: f64,
    /// Each probability is floored here before its log, so one overconfident event cannot
    /// outweigh all the others. Default 0.02 (a log ratio of at most ln 50 = 3.9 per event).
    pub probability_floor: f64,
}

impl Default for ContinuousConfig {
    fn default() -> Self {
        ContinuousConfig {
            forgetting: 0.7,
            switch_margin: core::f64::consts::LN_2 * 2.0,
            probability_floor: 0.02,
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
        if !s.exit_window_s.is_finite() {
            return Err(NonFinite("segmentation.exit_window_s"));
        }
        if s.exit_window_s < 0.0 {
            return Err(OutOfRange("segmentation.exit_window_s"));
        }
        if !s.accel_time_constant_s.is_finite() {
            return Err(NonFinite("segmentation.accel_time_constant_s"));
        }
        if s.accel_time_constant_s <= 0.0 {
            return Err(OutOfRange("segmentation.accel_time_constant_s"));
        }
        let c = &self.continuous;
        if !c.forgetting.is_finite() {
            return Err(NonFinite("continuous.forgetting"));
        }
        if !(0.0..1.0).contains(&c.forgetting) {
            return Err(OutOfRange("continuous.forgetting"));
        }
        if !c.switch_margin.is_finite() {
            return Err(NonFinite("continuous.switch_margin"));
        }
        if c.switch_margin < 0.0 {
            return Err(OutOfRange("continuous.switch_margin"));
        }
        if !c.probability_floor.is_finite() {
            return Err(NonFinite("continuous.probability_floor"));
        }
        if !(c.probability_floor > 0.0 && c.probability_floor < 1.0) {
            return Err(OutOfRange("continuous.probability_floor"));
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
