//! Streaming steering-event segmentation with running sums and maxima of the five signals, and
//! the speed-choice features around each event (`features` module docs).
//!
//! Rule: idle until |angle| > `on_threshold_rad`; that sample opens the event. Every following
//! sample with |angle| >= `off_threshold_rad` belongs to it. The first sample with |angle| below
//! `off_threshold_rad` closes it and is not included. A closed event whose first-to-last sample span
//! is shorter than `min_duration_s` is discarded. A kept event then waits for its exit window
//! (`exit_window_s` after its last sample): it completes on the first sample later than that, or
//! on the next event's opening sample, whichever comes first; neither sample is part of the
//! window. An event still open, or still in its exit window, when the data ends is never
//! evaluated.

use super::config::SegmentationConfig;
use super::features::{event_features, FeatureVector, N_SIGNALS, N_TABLE1_FEATURES};

/// Index of the exit acceleration, the one feature still growing while an event waits.
const EXIT_ACCEL: usize = N_TABLE1_FEATURES + 2;
use super::longitudinal::SpeedDerivative;

/// What one sample did to the event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EventStep {
    /// No event open or waiting, none opened or completed.
    Idle,
    /// An event is open (this sample opened it or was added to it), or a closed one is in its
    /// exit window.
    Active,
    /// A kept event's exit window ended on this sample: its features and time span. (This
    /// sample may also have opened the next event.)
    Completed {
        /// The event's features.
        features: FeatureVector,
        /// Time of its first sample (s).
        start_time_s: f64,
        /// Time of its last sample (s).
        end_time_s: f64,
        /// Number of samples in it.
        samples: u32,
    },
    /// The open event closed but was shorter than the minimum duration.
    Discarded,
}

/// A kept event waiting for the end of its exit window: its features, the exit acceleration
/// still a running maximum.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pending {
    features: FeatureVector,
    start_time_s: f64,
    end_time_s: f64,
    samples: u32,
}

impl Pending {
    fn completed(&self) -> EventStep {
        EventStep::Completed {
            features: self.features,
            start_time_s: self.start_time_s,
            end_time_s: self.end_time_s,
            samples: self.samples,
        }
    }
}

/// Running statistics of the current event, the one waiting for its exit window, and the
/// approach since the last kept event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventAccumulator {
    active: bool,
    start_time_s: f64,
    last_time_s: f64,
    count: u32,
    sum: [f64; N_SIGNALS],
    max: [f64; N_SIGNALS],
    /// The open event's approach speed (frozen at its opening sample).
    open_approach_speed_mps: f64,
    /// The open event's largest acceleration so far.
    open_accel_max_mps2: f64,
    pending: Option<Pending>,
    accel: SpeedDerivative,
    /// Largest speed since the last kept event closed (its closing sample included).
    approach_speed_max_mps: f64,
    /// Largest deceleration since the last kept event closed.
    approach_decel_max_mps2: f64,
}

impl Default for EventAccumulator {
    fn default() -> Self {
        Self::new()
    }
}

impl EventAccumulator {
    /// No event open.
    pub const fn new() -> Self {
        EventAccumulator {
            active: false,
            start_time_s: 0.0,
            last_time_s: 0.0,
            count: 0,
            sum: [0.0; N_SIGNALS],
            max: [0.0; N_SIGNALS],
            open_approach_speed_mps: 0.0,
            open_accel_max_mps2: 0.0,
            pending: None,
            accel: SpeedDerivative::new(),
            approach_speed_max_mps: f64::NEG_INFINITY,
            approach_decel_max_mps2: f64::NEG_INFINITY,
        }
    }

    /// Whether an event is open.
    pub const fn is_active(&self) -> bool {
        self.active
    }

    /// Whether a closed event is waiting for the end of its exit window.
    pub const fn is_pending(&self) -> bool {
        self.pending.is_some()
    }

    /// Drops the open event and the one in its exit window, if any (used on a faulty sample).
    /// The approach has already restarted at the dropped event's closing sample, so the next
    /// event's approach starts there, not at the last event classified.
    pub fn abort(&mut self) {
        self.active = false;
        self.pending = None;
    }

    /// Feeds one finite sample: `abs_angle_rad` decides the segmentation, `speed_mps` feeds the
    /// speed-choice features, `signals` are the five magnitudes in [`super::SIGNAL_NAMES`] order.
    #[inline]
    pub fn step(
        &mut self,
        seg: &SegmentationConfig,
        time_s: f64,
        abs_angle_rad: f64,
        speed_mps: f64,
        signals: &[f64; N_SIGNALS],
    ) -> EventStep {
        let accel = self
            .accel
            .update(time_s, speed_mps, seg.accel_time_constant_s);
        let opens = !self.active && abs_angle_rad > seg.on_threshold_rad;
        // The waiting event's exit window: it ends before a sample past the window or one that
        // opens the next event.
        let mut completed = None;
        if let Some(p) = &mut self.pending {
            if opens || time_s > p.end_time_s + seg.exit_window_s {
                completed = Some(p.completed());
                self.pending = None;
            } else {
                p.features[EXIT_ACCEL] = p.features[EXIT_ACCEL].max(accel);
            }
        }
        let step = if self.active {
            if abs_angle_rad < seg.off_threshold_rad {
                self.active = false;
                if self.last_time_s - self.start_time_s < seg.min_duration_s {
                    EventStep::Discarded
                } else {
                    // The closing sample is in the exit window, and starts the next approach.
                    let speed = [
                        self.open_approach_speed_mps,
                        self.approach_decel_max_mps2,
                        self.open_accel_max_mps2.max(accel),
                    ];
                    self.pending = Some(Pending {
                        features: event_features(&self.sum, &self.max, self.count, &speed),
                        start_time_s: self.start_time_s,
                        end_time_s: self.last_time_s,
                        samples: self.count,
                    });
                    self.approach_speed_max_mps = f64::NEG_INFINITY;
                    self.approach_decel_max_mps2 = f64::NEG_INFINITY;
                    EventStep::Active
                }
            } else {
                for ((sum, max), &x) in self.sum.iter_mut().zip(self.max.iter_mut()).zip(signals) {
                    *sum += x;
                    if x > *max {
                        *max = x;
                    }
                }
                self.count = self.count.saturating_add(1);
                self.last_time_s = time_s;
                self.open_accel_max_mps2 = self.open_accel_max_mps2.max(accel);
                EventStep::Active
            }
        } else if opens {
            self.active = true;
            self.start_time_s = time_s;
            self.last_time_s = time_s;
            self.count = 1;
            self.sum = *signals;
            self.max = *signals;
            self.open_approach_speed_mps = self.approach_speed_max_mps.max(speed_mps);
            self.open_accel_max_mps2 = accel;
            EventStep::Active
        } else if self.pending.is_some() {
            EventStep::Active
        } else {
            EventStep::Idle
        };
        self.approach_speed_max_mps = self.approach_speed_max_mps.max(speed_mps);
        self.approach_decel_max_mps2 = self.approach_decel_max_mps2.max(-accel);
        completed.unwrap_or(step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg() -> SegmentationConfig {
        SegmentationConfig {
            on_threshold_rad: 1.0,
            off_threshold_rad: 0.9,
            min_duration_s: 0.05,
            exit_window_s: 0.25,
            accel_time_constant_s: 0.5,
        }
    }

    #[test]
    fn hysteresis_keeps_one_event_means_are_exact_and_it_completes_after_its_exit_window() {
        let mut acc = EventAccumulator::new();
        let s = seg();
        // Angles: below, above on, between off and on (stays in), above, below off (closes),
        // then idle through the 0.25 s exit window: the event completes at t = 0.6 s (> 0.3 +
        // 0.25).
        let angles = [0.5, 1.2, 0.95, 1.4, 0.2, 0.1, 0.1];
        let mut steps = [EventStep::Idle; 7];
        for (i, &a) in angles.iter().enumerate() {
            let sig = [a, 2.0 * a, 0.0, 0.0, 1.0];
            steps[i] = acc.step(&s, i as f64 * 0.1, a, 10.0, &sig);
        }
        assert_eq!(steps[2], EventStep::Active);
        assert_eq!(steps[4], EventStep::Active, "closed, in its exit window");
        assert_eq!(
            steps[5],
            EventStep::Active,
            "t = 0.5 s is within 0.3 + 0.25"
        );
        match steps[6] {
            EventStep::Completed {
                features,
                start_time_s,
                end_time_s,
                samples,
            } => {
                assert_eq!(samples, 3);
                assert!((start_time_s - 0.1).abs() < 1e-12 && (end_time_s - 0.3).abs() < 1e-12);
                let mean = (1.2 + 0.95 + 1.4) / 3.0;
                assert!((features[0] - mean).abs() < 1e-12);
                assert!((features[1] - 1.4).abs() < 1e-12);
                assert!((features[3] - 2.8).abs() < 1e-12);
                assert!((features[8] - 1.0).abs() < 1e-12);
                // Constant speed: approach speed 10 m/s, no braking, no acceleration.
                assert!((features[10] - 10.0).abs() < 1e-12);
                assert!(features[11].abs() < 1e-12 && features[12].abs() < 1e-12);
            }
            other => panic!("expected a completed event, got {other:?}"),
        }
        assert_eq!(
            acc.step(&s, 0.7, 0.1, 10.0, &[0.0; N_SIGNALS]),
            EventStep::Idle
        );
    }

    #[test]
    fn the_next_opening_ends_the_exit_window_and_the_speed_choice_is_read_around_the_event() {
        let mut s = seg();
        s.exit_window_s = 100.0;
        let mut acc = EventAccumulator::new();
        // 1 kHz. Approach at 20 m/s then 30 m/s, brake at 2 m/s^2 from t = 2 s into the curve
        // (angle 1.2 from t = 4 s to 7 s), accelerate at 1 m/s^2 from t = 6.5 s; the next event
        // opens at t = 10 s. Each phase lasts at least seven of the filter's time constants.
        let speed = |t: f64| -> f64 {
            if t < 0.2 {
                20.0
            } else if t < 2.0 {
                30.0
            } else if t < 6.0 {
                30.0 - 2.0 * (t - 2.0)
            } else if t < 6.5 {
                22.0
            } else {
                22.0 + (t - 6.5)
            }
        };
        let angle = |t: f64| {
            if (4.0..7.0).contains(&t) || t >= 10.0 {
                1.2
            } else {
                0.0
            }
        };
        let mut done = None;
        for i in 0..10500 {
            let t = i as f64 * 1e-3;
            if let EventStep::Completed { features, .. } =
                acc.step(&s, t, angle(t), speed(t), &[0.0; N_SIGNALS])
            {
                assert!(done.is_none());
                done = Some((t, features));
            }
        }
        let (t, f) = done.expect("completed at the next opening");
        assert!((t - 10.0).abs() < 1e-9, "{t}");
        assert!((f[10] - 30.0).abs() < 1e-9, "approach speed {}", f[10]);
        assert!((f[11] - 2.0).abs() < 0.05, "braking {}", f[11]);
        assert!((f[12] - 1.0).abs() < 0.05, "exit acceleration {}", f[12]);
    }

    #[test]
    fn short_blip_is_discarded_and_an_abort_drops_the_waiting_event() {
        let mut acc = EventAccumulator::new();
        let s = seg();
        let sig = [0.0; N_SIGNALS];
        assert_eq!(acc.step(&s, 0.0, 1.5, 5.0, &sig), EventStep::Active);
        assert_eq!(acc.step(&s, 0.01, 0.1, 5.0, &sig), EventStep::Discarded);
        assert_eq!(acc.step(&s, 0.02, 0.1, 5.0, &sig), EventStep::Idle);
        assert_eq!(acc.step(&s, 0.03, 1.5, 5.0, &sig), EventStep::Active);
        assert_eq!(acc.step(&s, 0.2, 1.5, 5.0, &sig), EventStep::Active);
        assert_eq!(acc.step(&s, 0.21, 0.1, 5.0, &sig), EventStep::Active);
        assert!(acc.is_pending());
        acc.abort();
        assert!(!acc.is_pending());
        assert_eq!(acc.step(&s, 1.0, 0.1, 5.0, &sig), EventStep::Idle);
    }
}
