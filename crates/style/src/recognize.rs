//! Running the online recognizer over a whole log: the `steerfeel recognize --log` entry point.
//!
//! The samples go one by one through `steerfeel_core::recognizer::update`, exactly as on the ECU;
//! this module only collects what it reports.

use std::path::Path;

use serde::Serialize;
use steerfeel_core::recognizer::{
    update, RecognizerInput, RecognizerMode, RecognizerState, N_STYLES,
};
use steerfeel_core::Style;

use crate::column_map::ColumnMap;
use crate::error::StyleError;
use crate::log::read_log;
use crate::model::Model;
use crate::{argmax_style, serialize_style};

/// Probabilities keyed by style name.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StyleProbabilities {
    /// P(aggressive).
    pub aggressive: f64,
    /// P(normal).
    pub normal: f64,
    /// P(conservative).
    pub conservative: f64,
}

impl StyleProbabilities {
    /// From the network's output order.
    pub fn from_array(p: &[f64; N_STYLES]) -> Self {
        StyleProbabilities {
            aggressive: p[0],
            normal: p[1],
            conservative: p[2],
        }
    }

    /// Back to network order.
    pub fn to_array(&self) -> [f64; N_STYLES] {
        [self.aggressive, self.normal, self.conservative]
    }
}

/// One classified steering event.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecognizedEvent {
    /// First sample time (s).
    pub start_time_s: f64,
    /// Last sample time (s).
    pub end_time_s: f64,
    /// Sample count.
    pub samples: u32,
    /// Network output for this event.
    pub probabilities: StyleProbabilities,
    /// Its argmax.
    #[serde(serialize_with = "serialize_style")]
    pub style: Option<Style>,
    /// Style recognized after this event (continuous mode may hold the previous one).
    #[serde(serialize_with = "serialize_style")]
    pub decision: Option<Style>,
}

/// What recognition over one log found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecognitionReport {
    /// `once` or `continuous`.
    pub mode: &'static str,
    /// Final recognized style; `null` when no steering event passed the threshold.
    #[serde(serialize_with = "serialize_style")]
    pub style: Option<Style>,
    /// Probabilities behind the final decision (all zero when `style` is null).
    pub probabilities: StyleProbabilities,
    /// Events the decision used.
    pub events_used: u32,
    /// The classified events, in time order.
    pub events: Vec<RecognizedEvent>,
    /// Samples read.
    pub samples: usize,
    /// Samples skipped as non-finite.
    pub samples_skipped: usize,
    /// Log duration (s).
    pub duration_s: f64,
    /// Event opening threshold (deg), for the message.
    pub on_threshold_deg: f64,
    /// Plain-language note, e.g. that no steering event passed the threshold.
    pub message: Option<String>,
}

/// Runs the recognizer over samples already in SI.
pub fn recognize_samples(
    model: &Model,
    samples: &[RecognizerInput],
    mode: RecognizerMode,
) -> RecognitionReport {
    let config = model.recognizer_config(mode);
    let mut state = RecognizerState::new();
    let mut events = Vec::new();
    let mut skipped = 0;
    let mut last = None;
    for s in samples {
        let out = update(&config, &mut state, s);
        if out.status != steerfeel_core::recognizer::RecognizerStatus::Ok {
            skipped += 1;
        }
        if let Some(e) = out.completed {
            events.push(RecognizedEvent {
                start_time_s: e.start_time_s,
                end_time_s: e.end_time_s,
                samples: e.samples,
                probabilities: StyleProbabilities::from_array(&e.probabilities),
                style: Some(argmax_style(&e.probabilities)),
                decision: out.style,
            });
        }
        last = Some(out);
    }
    let on_deg = config.segmentation.on_threshold_rad.to_degrees();
    let style = last.and_then(|o| o.style);
    let message = style.is_none().then(|| {
        let peak = samples.iter().map(|s| s.steering_wheel_angle_rad.abs()).fold(0.0, f64::max).to_degrees();
        format!(
            "no steering event: |steering-wheel angle| peaked at {peak:.1} deg, below the {on_deg:.1} deg \
             event threshold (or no event lasted {:.2} s, or the log ended within {:.1} s of the \
             last one's end, before its exit window closed); no style recognized",
            config.segmentation.min_duration_s,
            config.segmentation.exit_window_s
        )
    });
    let duration_s = match (samples.first(), samples.last()) {
        (Some(a), Some(b)) => b.time_s - a.time_s,
        _ => 0.0,
    };
    RecognitionReport {
        mode: match mode {
            RecognizerMode::Once => "once",
            RecognizerMode::Continuous => "continuous",
        },
        style,
        probabilities: StyleProbabilities::from_array(
            &last.map_or([0.0; N_STYLES], |o| o.probabilities),
        ),
        events_used: last.map_or(0, |o| o.events_used),
        events,
        samples: samples.len(),
        samples_skipped: skipped,
        duration_s,
        on_threshold_deg: on_deg,
        message,
    }
}

/// Reads a log through `column_map` and recognizes it. With `None`, our own names in SI: the
/// measured `ecu_` columns when the log has them all (a steerfeel simulation log), else the
/// signals as named ([`ColumnMap::for_log`]).
pub fn recognize_log(
    model: &Model,
    log_path: &Path,
    mode: RecognizerMode,
    column_map: Option<&ColumnMap>,
) -> Result<RecognitionReport, StyleError> {
    let own_map;
    let map = match column_map {
        Some(m) => m,
        None => {
            own_map = ColumnMap::for_log(log_path)?;
            &own_map
        }
    };
    let log = read_log(log_path, map)?;
    Ok(recognize_samples(model, &log.samples, mode))
}
