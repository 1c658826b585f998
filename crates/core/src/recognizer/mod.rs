//! Online driving-style recognizer (paper §2.3): running max and mean over a steering event and
//! the driver's speed choice around it,
//! optionally normalized against the curve's radius ([`FeatureNormalization`]), min-max scaling,
//! PCA projection, 3-10-3 network, argmax. Allocation-free.
//!
//! One call per sample: [`update`]`(&config, &mut state, &input) -> output`. The configuration
//! ([`RecognizerConfig`]) is built offline from the trained model (`steerfeel-style`), the state
//! ([`RecognizerState`]) holds the current event and the decision so far.
//!
//! Two decision modes ([`RecognizerMode`]):
//! - `Once`, the paper's: the first completed event decides and a Flag locks the style.
//! - `Continuous`, the paper's future work: every event is classified and its log probabilities
//!   accumulate, with forgetting, into a running posterior; another style replaces the current
//!   one when its evidence leads by `switch_margin`.

mod config;
mod decision;
mod event;
mod features;
mod longitudinal;
mod network;
mod normalization;
mod update;

pub use config::{
    ContinuousConfig, NetworkWeights, RecognizerConfig, RecognizerConfigError, RecognizerMode,
    SegmentationConfig, N_COMPONENTS, N_HIDDEN, N_STYLES,
};
pub use decision::DecisionState;
pub use event::{EventAccumulator, EventStep};
pub use features::{
    event_features, FeatureVector, SpeedFeatures, FEATURE_NAMES, N_FEATURES, N_SIGNALS,
    N_SPEED_FEATURES, N_TABLE1_FEATURES, SIGNAL_NAMES,
};
pub use longitudinal::SpeedDerivative;
pub use network::classify;
pub use normalization::{
    curve_radius_m, quadratic, FeatureNormalization, Quadratic, MIN_YAW_RATE_RADPS,
};
pub use update::{
    update, CompletedEvent, RecognizerInput, RecognizerOutput, RecognizerState, RecognizerStatus,
};
