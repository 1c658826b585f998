//! The per-sample entry point: segmentation, classification at event end, decision.

use super::config::RecognizerConfig;
use super::config::N_STYLES;
use super::decision::DecisionState;
use super::event::{EventAccumulator, EventStep};
use super::features::{FeatureVector, N_SIGNALS};
use super::network::classify;
use crate::Style;

/// One sample of the signals the recognizer watches (SI units, ISO 8855 signs; only magnitudes
/// are used).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RecognizerInput {
    /// Sample time (s), increasing.
    pub time_s: f64,
    /// Vehicle speed (m/s).
    pub speed_mps: f64,
    /// Steering-wheel angle (rad).
    pub steering_wheel_angle_rad: f64,
    /// Steering-wheel rate (rad/s).
    pub steering_wheel_rate_radps: f64,
    /// Torsion-bar (driver) torque (Nm).
    pub torsion_bar_torque_nm: f64,
    /// Lateral acceleration (m/s^2).
    pub lateral_accel_mps2: f64,
    /// Yaw rate (rad/s).
    pub yaw_rate_radps: f64,
}

/// Whether the sample was usable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RecognizerStatus {
    /// The sample was used.
    Ok,
    /// A value was NaN or infinite: the sample was skipped, and any open event and any event
    /// waiting for its exit window dropped.
    NonFiniteInput,
}

/// An event whose exit window ended on this sample (up to `exit_window_s` after it closed),
/// classified.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompletedEvent {
    /// Its features (Table 1 and the speed choice, before any normalization).
    pub features: FeatureVector,
    /// Network output for it, by style index.
    pub probabilities: [f64; N_STYLES],
    /// Time of its first sample (s).
    pub start_time_s: f64,
    /// Time of its last sample (s).
    pub end_time_s: f64,
    /// Its sample count.
    pub samples: u32,
}

/// What [`update`] reports for one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecognizerOutput {
    /// The recognized style, `None` until an event has been classified.
    pub style: Option<Style>,
    /// Probabilities behind the decision (see `DecisionState::probabilities`).
    pub probabilities: [f64; N_STYLES],
    /// Events classified so far.
    pub events_used: u32,
    /// Whether a steering event is open after this sample.
    pub event_active: bool,
    /// Whether a closed event is waiting for the end of its exit window after this sample.
    pub event_pending: bool,
    /// The event classified on this sample (its exit window ended), if any.
    pub completed: Option<CompletedEvent>,
    /// Sample status.
    pub status: RecognizerStatus,
}

/// The recognizer's mutable state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RecognizerState {
    /// The open event.
    pub event: EventAccumulator,
    /// The decision so far.
    pub decision: DecisionState,
}

impl RecognizerState {
    /// Fresh state: no event, nothing decided.
    pub const fn new() -> Self {
        RecognizerState {
            event: EventAccumulator::new(),
            decision: DecisionState::new(),
        }
    }
}

fn output(
    state: &RecognizerState,
    completed: Option<CompletedEvent>,
    status: RecognizerStatus,
) -> RecognizerOutput {
    RecognizerOutput {
        style: state.decision.style,
        probabilities: state.decision.probabilities,
        events_used: state.decision.events_used,
        event_active: state.event.is_active(),
        event_pending: state.event.is_pending(),
        completed,
        status,
    }
}

/// One sample. Never panics, never allocates. Once the one-shot Flag is set it only reports.
#[inline]
pub fn update(
    config: &RecognizerConfig,
    state: &mut RecognizerState,
    input: &RecognizerInput,
) -> RecognizerOutput {
    if state.decision.locked {
        return output(state, None, RecognizerStatus::Ok);
    }
    let angle = input.steering_wheel_angle_rad.abs();
    let signals: [f64; N_SIGNALS] = [
        angle * input.speed_mps.abs(),
        input.steering_wheel_rate_radps.abs(),
        input.lateral_accel_mps2.abs(),
        input.yaw_rate_radps.abs(),
        input.torsion_bar_torque_nm.abs(),
    ];
    // One finiteness test for all inputs: a NaN or infinity anywhere poisons the sum.
    let check = input.time_s + angle + input.speed_mps + signals.iter().sum::<f64>();
    if !check.is_finite() {
        state.event.abort();
        return output(state, None, RecognizerStatus::NonFiniteInput);
    }
    let completed = match state.event.step(
        &config.segmentation,
        input.time_s,
        angle,
        input.speed_mps.abs(),
        &signals,
    ) {
        EventStep::Completed {
            features,
            start_time_s,
            end_time_s,
            samples,
        } => {
            let normalized = config.normalization.apply(&features);
            let probabilities = classify(config, &normalized);
            state
                .decision
                .add_event(config.mode, &config.continuous, &probabilities);
            Some(CompletedEvent {
                features,
                probabilities,
                start_time_s,
                end_time_s,
                samples,
            })
        }
        EventStep::Idle | EventStep::Active | EventStep::Discarded => None,
    };
    output(state, completed, RecognizerStatus::Ok)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recognizer::config::{
        ContinuousConfig, NetworkWeights, RecognizerMode, SegmentationConfig,
    };
    use crate::recognizer::N_FEATURES;

    /// A config whose network favours output 0 through its bias only.
    fn config(mode: RecognizerMode) -> RecognizerConfig {
        RecognizerConfig {
            mode,
            segmentation: SegmentationConfig {
                on_threshold_rad: 0.2,
                off_threshold_rad: 0.1,
                min_duration_s: 0.0,
                exit_window_s: 0.0,
                accel_time_constant_s: 0.5,
            },
            continuous: ContinuousConfig::default(),
            normalization: crate::recognizer::FeatureNormalization::IDENTITY,
            feature_min: [0.0; N_FEATURES],
            feature_inv_range: [1.0; N_FEATURES],
            projection_mean: [0.0; N_FEATURES],
            projection: [[0.0; 3]; N_FEATURES],
            network: NetworkWeights {
                hidden_weights: [[0.0; 3]; 10],
                hidden_bias: [0.0; 10],
                output_weights: [[0.0; 10]; 3],
                output_bias: [2.0, 0.0, 0.0],
            },
        }
    }

    fn sample(t: f64, angle: f64) -> RecognizerInput {
        RecognizerInput {
            time_s: t,
            speed_mps: 10.0,
            steering_wheel_angle_rad: angle,
            ..Default::default()
        }
    }

    #[test]
    fn nan_sample_is_skipped_and_drops_the_open_event() {
        let cfg = config(RecognizerMode::Continuous);
        assert_eq!(cfg.validate(), Ok(()));
        let mut st = RecognizerState::new();
        assert!(update(&cfg, &mut st, &sample(0.0, 0.5)).event_active);
        let mut bad = sample(0.01, 0.5);
        bad.yaw_rate_radps = f64::NAN;
        let out = update(&cfg, &mut st, &bad);
        assert_eq!(out.status, RecognizerStatus::NonFiniteInput);
        assert!(!out.event_active);
        // Closing sample and the exit window: nothing was open, so nothing is classified.
        for t in [0.02, 0.03] {
            let out = update(&cfg, &mut st, &sample(t, 0.0));
            assert!(out.completed.is_none() && out.style.is_none());
        }
        // A NaN also drops an event waiting for its exit window.
        update(&cfg, &mut st, &sample(0.04, 0.5));
        update(&cfg, &mut st, &sample(0.05, 0.5));
        assert!(update(&cfg, &mut st, &sample(0.06, 0.0)).event_pending);
        let out = update(&cfg, &mut st, &bad);
        assert_eq!(out.status, RecognizerStatus::NonFiniteInput);
        assert!(!out.event_pending);
        assert!(update(&cfg, &mut st, &sample(0.08, 0.0))
            .completed
            .is_none());
    }

    #[test]
    fn once_mode_decides_on_the_first_event_with_the_network_probabilities() {
        let cfg = config(RecognizerMode::Once);
        let mut st = RecognizerState::new();
        update(&cfg, &mut st, &sample(0.0, 0.5));
        update(&cfg, &mut st, &sample(0.01, 0.5));
        // Closed on the third sample; its (zero) exit window ends on the fourth.
        let out = update(&cfg, &mut st, &sample(0.02, 0.0));
        assert!(out.completed.is_none() && out.event_pending);
        let out = update(&cfg, &mut st, &sample(0.03, 0.0));
        let e = out.completed.expect("event classified");
        // Logits (2, 0, 0): p0 = e^2 / (e^2 + 2).
        let e2 = libm::exp(2.0);
        assert!((e.probabilities[0] - e2 / (e2 + 2.0)).abs() < 1e-12);
        assert_eq!(out.style, Some(Style::Aggressive));
        assert_eq!(e.samples, 2);
        // Mean |angle| x speed over the two samples = 5.
        assert!((e.features[0] - 5.0).abs() < 1e-12);
        assert!(st.decision.locked);
    }

    #[test]
    fn invalid_thresholds_are_named() {
        let mut cfg = config(RecognizerMode::Once);
        cfg.segmentation.off_threshold_rad = 0.3;
        assert_eq!(
            cfg.validate(),
            Err(crate::recognizer::RecognizerConfigError::OutOfRange(
                "segmentation.off_threshold_rad"
            ))
        );
        let mut cfg = config(RecognizerMode::Once);
        cfg.network.output_bias[1] = f64::NAN;
        assert_eq!(
            cfg.validate(),
            Err(crate::recognizer::RecognizerConfigError::NonFinite(
                "network.output_bias"
            ))
        );
    }
}
