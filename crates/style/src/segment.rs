//! Offline steering-event segmentation and Table 1 features over a whole log.
//!
//! The rule is the online recognizer's (`steerfeel_core::recognizer` event module), written here
//! a second time in batch form so the two can be checked against each other:
//! - an event opens at the first sample with |steering-wheel angle| > `on_threshold_rad`
//!   (default 10 deg);
//! - it keeps every following sample with |angle| >= `off_threshold_rad` (default 9 deg, i.e.
//!   1 deg hysteresis);
//! - it closes at the first sample below `off_threshold_rad`, which it does not include;
//! - it is kept only if its last sample is at least `min_duration_s` (default 2 s) after its
//!   first; an event still open at the end of the log is dropped.
//!
//! Features, per event over its samples i = 1..n (arithmetic means over samples, maxima over
//! samples), with delta the steering-wheel angle, v the speed, T the torsion-bar torque:
//! 1. `mean_angle_speed_radmps` = mean |delta_i| * |v_i|   2. `max_angle_speed_radmps` = max of the same
//! 3. `mean_steering_rate_radps` = mean |d delta/dt|       4. `max_steering_rate_radps`
//! 5. `mean_lateral_accel_mps2` = mean |a_y|               6. `max_lateral_accel_mps2`
//! 7. `mean_yaw_rate_radps` = mean |r|                     8. `max_yaw_rate_radps`
//! 9. `mean_torque_nm` = mean |T|                          10. `max_torque_nm`
//!
//! and the speed choice around it, with `a` the filtered speed derivative (`SpeedDerivative`,
//! run over the whole log), `c_prev` the previous kept event's closing sample (the log's first
//! sample for the first event), `o` and `c` this event's opening and closing samples, and `x`
//! the end of its exit window (the first sample after `c` later than the event's last sample
//! plus `exit_window_s`, or the next opening sample, whichever is first; the event is dropped if
//! the log ends first):
//! 11. `approach_speed_max_mps` = max v over [c_prev, o]
//! 12. `approach_decel_max_mps2` = max -a over [c_prev, c)
//! 13. `exit_accel_max_mps2` = max a over [o, x)

use serde::{Deserialize, Serialize};
use steerfeel_core::recognizer::{
    FeatureVector, RecognizerInput, SegmentationConfig, SpeedDerivative, N_FEATURES, N_SIGNALS,
    N_TABLE1_FEATURES,
};

/// One steering event found offline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Time of its first sample (s).
    pub start_time_s: f64,
    /// Time of its last sample (s).
    pub end_time_s: f64,
    /// Number of samples.
    pub samples: usize,
    /// Features in `FEATURE_NAMES` order.
    pub features: FeatureVector,
}

fn magnitudes(s: &RecognizerInput) -> [f64; N_SIGNALS] {
    [
        s.steering_wheel_angle_rad.abs() * s.speed_mps.abs(),
        s.steering_wheel_rate_radps.abs(),
        s.lateral_accel_mps2.abs(),
        s.yaw_rate_radps.abs(),
        s.torsion_bar_torque_nm.abs(),
    ]
}

fn table1_of(samples: &[RecognizerInput], f: &mut FeatureVector) {
    let n = samples.len() as f64;
    for k in 0..N_SIGNALS {
        let values = samples.iter().map(|s| magnitudes(s)[k]);
        f[2 * k] = values.clone().sum::<f64>() / n;
        f[2 * k + 1] = values.fold(0.0, f64::max);
    }
}

fn max_of(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(f64::NEG_INFINITY, f64::max)
}

/// The opening and closing sample indices of every closed event (kept or not), in time order,
/// and the opening index of an event still open when the log ends (it ends the exit window of
/// the event before it, as online).
fn spans(
    samples: &[RecognizerInput],
    seg: &SegmentationConfig,
) -> (Vec<(usize, usize)>, Option<usize>) {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < samples.len() {
        if samples[i].steering_wheel_angle_rad.abs() <= seg.on_threshold_rad {
            i += 1;
            continue;
        }
        let start = i;
        let mut end = i + 1;
        while end < samples.len()
            && samples[end].steering_wheel_angle_rad.abs() >= seg.off_threshold_rad
        {
            end += 1;
        }
        if end == samples.len() {
            return (spans, Some(start)); // still open when the log ends
        }
        spans.push((start, end));
        // The closing sample is below the off threshold, so it cannot open the next event.
        i = end + 1;
    }
    (spans, None)
}

/// All complete events of a log, in time order.
pub fn segment_events(samples: &[RecognizerInput], seg: &SegmentationConfig) -> Vec<Event> {
    let mut derivative = SpeedDerivative::new();
    let accel: Vec<f64> = samples
        .iter()
        .map(|s| derivative.update(s.time_s, s.speed_mps.abs(), seg.accel_time_constant_s))
        .collect();
    let (spans, open_at_end) = spans(samples, seg);
    let mut events = Vec::new();
    let mut approach_start = 0;
    for (j, &(open, close)) in spans.iter().enumerate() {
        let span = samples[close - 1].time_s - samples[open].time_s;
        if span < seg.min_duration_s {
            continue;
        }
        let next_open = spans
            .get(j + 1)
            .map(|&(o, _)| o)
            .or(open_at_end)
            .unwrap_or(samples.len());
        let window_end_s = samples[close - 1].time_s + seg.exit_window_s;
        let Some(exit_end) = (close + 1..next_open.min(samples.len()))
            .find(|&i| samples[i].time_s > window_end_s)
            .or((next_open < samples.len()).then_some(next_open))
        else {
            break; // still in its exit window when the log ends
        };
        let mut features = [0.0; N_FEATURES];
        table1_of(&samples[open..close], &mut features);
        features[N_TABLE1_FEATURES] = max_of(
            samples[approach_start..=open]
                .iter()
                .map(|s| s.speed_mps.abs()),
        );
        features[N_TABLE1_FEATURES + 1] = max_of(accel[approach_start..close].iter().map(|a| -a));
        features[N_TABLE1_FEATURES + 2] = max_of(accel[open..exit_end].iter().copied());
        events.push(Event {
            start_time_s: samples[open].time_s,
            end_time_s: samples[close - 1].time_s,
            samples: close - open,
            features,
        });
        approach_start = close;
    }
    events
}

#[cfg(test)]
mod tests {
    use super::*;
    use steerfeel_core::recognizer::{EventAccumulator, EventStep};

    /// The streaming events of `samples`, with their completion times.
    fn online(samples: &[RecognizerInput], seg: &SegmentationConfig) -> Vec<(f64, FeatureVector)> {
        let mut acc = EventAccumulator::new();
        samples
            .iter()
            .filter_map(|s| {
                match acc.step(
                    seg,
                    s.time_s,
                    s.steering_wheel_angle_rad.abs(),
                    s.speed_mps.abs(),
                    &magnitudes(s),
                ) {
                    EventStep::Completed {
                        start_time_s,
                        features,
                        ..
                    } => Some((start_time_s, features)),
                    _ => None,
                }
            })
            .collect()
    }

    #[test]
    fn batch_and_streaming_agree_on_every_window_rule() {
        // 10 Hz; speed rises and falls so every window sees a different extreme. Events (angle
        // 0.5 rad): from the first sample to 3 s; 10-14 s; 14.5-17 s (opens in the previous
        // window); 17.5-17.7 s (a blip that ends the previous window); 30-34 s, whose window
        // ends by time exactly where the next event opens (40.1 s, the first sample past
        // 34 + 6 = 40 s, rounded to the grid); 40.1-44 s; and 47 s to the end (still open: it
        // ends the previous window at 47 s and is dropped).
        let seg = SegmentationConfig::default();
        let curves = [
            (0.0, 3.0),
            (10.0, 14.0),
            (14.5, 17.0),
            (17.5, 17.7),
            (30.0, 34.0),
            (40.1, 44.0),
            (47.0, 60.0),
        ];
        let samples: Vec<RecognizerInput> = (0..550)
            .map(|i| {
                let t = f64::from(i) * 0.1;
                let on = curves.iter().any(|&(a, b)| t >= a - 1e-9 && t < b - 1e-9);
                RecognizerInput {
                    time_s: t,
                    // The last term: hard acceleration once the last event is open, which
                    // only a window that wrongly ran on past its opening would see.
                    speed_mps: 20.0
                        + 5.0 * (0.3 * t).sin()
                        + 2.0 * (1.1 * t).cos()
                        + 3.0 * (t - 47.5).max(0.0),
                    steering_wheel_angle_rad: if on { 0.5 } else { 0.0 },
                    yaw_rate_radps: if on { 0.1 } else { 0.0 },
                    ..Default::default()
                }
            })
            .collect();
        let batch = segment_events(&samples, &seg);
        let stream = online(&samples, &seg);
        let starts: Vec<f64> = batch.iter().map(|e| e.start_time_s).collect();
        assert_eq!(starts.len(), 5, "{starts:?}");
        assert_eq!(stream.len(), batch.len());
        for (e, (start, f)) in batch.iter().zip(&stream) {
            assert_eq!(e.start_time_s, *start);
            for k in 0..N_FEATURES {
                assert!(
                    (e.features[k] - f[k]).abs() <= 1e-12 * f[k].abs().max(1.0),
                    "event at {start} s, feature {k}: batch {} online {}",
                    e.features[k],
                    f[k]
                );
            }
        }
    }
}
