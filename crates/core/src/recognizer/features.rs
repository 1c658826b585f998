//! The event features: Table 1's ten, built from five per-sample signals, and three of the
//! driver's speed choice around the event.
//!
//! Per sample the recognizer takes five magnitudes (absolute values, so left and right turns count
//! alike): |steering-wheel angle| x speed (rad m/s), |steering-wheel rate| (rad/s), |lateral
//! acceleration| (m/s^2), |yaw rate| (rad/s) and |torsion-bar (driver) torque| (Nm). Over one event
//! each gives its arithmetic mean over the event's samples and its maximum: features 0-9, (mean,
//! max) for each signal in the order above, as in the paper's Table 1.
//!
//! Features 10-12 see what a curve event's own samples cannot: how the driver chose its speed
//! around the curve (issue 11). With `a` the filtered derivative of the measured speed
//! ([`super::SpeedDerivative`]) and the previous kept event's closing sample as the start of the
//! approach (the log's first sample for the first event):
//! - `approach_speed_max_mps`: the largest speed from the approach's start to the event's
//!   opening sample, inclusive: the driver's speed on the straight before the curve;
//! - `approach_decel_max_mps2`: the largest `-a` from the approach's start to the event's last
//!   sample: how hard the driver braked into the curve;
//! - `exit_accel_max_mps2`: the largest `a` from the event's opening sample through its exit
//!   window (`SegmentationConfig::exit_window_s` after its last sample, ended early by the next
//!   event's opening sample, which it does not include): how hard the driver accelerated out.

/// Number of per-sample signals.
pub const N_SIGNALS: usize = 5;
/// Number of Table 1 features (the paper's, features 0-9).
pub const N_TABLE1_FEATURES: usize = 2 * N_SIGNALS;
/// Number of speed-choice features (10-12).
pub const N_SPEED_FEATURES: usize = 3;
/// Number of event features.
pub const N_FEATURES: usize = N_TABLE1_FEATURES + N_SPEED_FEATURES;

/// One event's features, in [`FEATURE_NAMES`] order.
pub type FeatureVector = [f64; N_FEATURES];

/// Names of the five per-sample signals, with units.
pub const SIGNAL_NAMES: [&str; N_SIGNALS] = [
    "angle_speed_radmps",
    "steering_rate_radps",
    "lateral_accel_mps2",
    "yaw_rate_radps",
    "torque_nm",
];

/// Names of the features, with units, in vector order.
pub const FEATURE_NAMES: [&str; N_FEATURES] = [
    "mean_angle_speed_radmps",
    "max_angle_speed_radmps",
    "mean_steering_rate_radps",
    "max_steering_rate_radps",
    "mean_lateral_accel_mps2",
    "max_lateral_accel_mps2",
    "mean_yaw_rate_radps",
    "max_yaw_rate_radps",
    "mean_torque_nm",
    "max_torque_nm",
    "approach_speed_max_mps",
    "approach_decel_max_mps2",
    "exit_accel_max_mps2",
];

/// The speed-choice features of one event, in [`FEATURE_NAMES`] order (10-12).
pub type SpeedFeatures = [f64; N_SPEED_FEATURES];

/// Builds the feature vector from per-signal sums, maxima, the sample count and the three
/// speed-choice features. `count` must be at least 1 (the caller only evaluates non-empty
/// events).
pub fn event_features(
    sum: &[f64; N_SIGNALS],
    max: &[f64; N_SIGNALS],
    count: u32,
    speed: &SpeedFeatures,
) -> FeatureVector {
    let inv = 1.0 / f64::from(count.max(1));
    let mut f = [0.0; N_FEATURES];
    for k in 0..N_SIGNALS {
        f[2 * k] = sum[k] * inv;
        f[2 * k + 1] = max[k];
    }
    f[N_TABLE1_FEATURES..].copy_from_slice(speed);
    f
}
