//! The decision rule over classified events: the paper's one-shot Flag, or continuous recognition
//! with a confidence threshold and hysteresis.

use super::config::N_STYLES;
use super::config::{ContinuousConfig, RecognizerMode};
use crate::Style;

/// The decision so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecisionState {
    /// The recognized style, `None` before the first event.
    pub style: Option<Style>,
    /// Probabilities of the event that last informed the decision (`Once`: the locking event).
    pub probabilities: [f64; N_STYLES],
    /// Events classified so far (`Once`: 0 or 1).
    pub events_used: u32,
    /// The paper's Flag: set once `Once` mode has decided.
    pub locked: bool,
    /// Continuous mode: the accumulated log evidence of each style, `e = lambda e + ln p` per
    /// event (the log of a running posterior with forgetting, up to a constant).
    pub log_evidence: [f64; N_STYLES],
}

impl Default for DecisionState {
    fn default() -> Self {
        Self::new()
    }
}

/// Index of the largest value (first on ties).
pub(crate) fn argmax(p: &[f64; N_STYLES]) -> usize {
    let mut best = 0;
    for k in 1..N_STYLES {
        if p[k] > p[best] {
            best = k;
        }
    }
    best
}

impl DecisionState {
    /// Nothing decided.
    pub const fn new() -> Self {
        DecisionState {
            style: None,
            probabilities: [0.0; N_STYLES],
            events_used: 0,
            locked: false,
            log_evidence: [0.0; N_STYLES],
        }
    }

    /// Takes one classified event into account.
    ///
    /// `Once`: the first event decides and locks. `Continuous`: the event's log probabilities
    /// (floored) are added to the evidence, which first decays by `rule.forgetting`; the first
    /// event decides; afterwards the style changes only when another style's evidence leads the
    /// current one's by at least `rule.switch_margin`. Consistent events pile up evidence (the
    /// decision rests on all of them, weighted toward the recent), one odd event never switches,
    /// and a sustained change of style is followed after a few events.
    pub fn add_event(
        &mut self,
        mode: RecognizerMode,
        rule: &ContinuousConfig,
        probabilities: &[f64; N_STYLES],
    ) {
        if self.locked {
            return;
        }
        self.events_used = self.events_used.saturating_add(1);
        self.probabilities = *probabilities;
        for (e, &p) in self.log_evidence.iter_mut().zip(probabilities) {
            // A NaN probability counts as the floor.
            *e = rule.forgetting * *e + libm::log(p.max(rule.probability_floor));
        }
        let winner_index = argmax(probabilities);
        let winner = Style::from_index(winner_index).unwrap_or(Style::Normal);
        match (mode, self.style) {
            (RecognizerMode::Once, _) => {
                self.style = Some(winner);
                self.locked = true;
            }
            // The first event decides, as in the paper: there is nothing to hold on to yet.
            (RecognizerMode::Continuous, None) => self.style = Some(winner),
            (RecognizerMode::Continuous, Some(current)) => {
                let leader = argmax(&self.log_evidence);
                if self.log_evidence[leader] - self.log_evidence[current.index()]
                    >= rule.switch_margin
                {
                    self.style = Style::from_index(leader);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const AGG: [f64; 3] = [0.9, 0.08, 0.02];
    const CONS: [f64; 3] = [0.02, 0.08, 0.9];
    const WEAK_AGG: [f64; 3] = [0.45, 0.3, 0.25];

    #[test]
    fn once_locks_after_first_event() {
        let mut d = DecisionState::new();
        let rule = ContinuousConfig::default();
        d.add_event(RecognizerMode::Once, &rule, &CONS);
        for _ in 0..5 {
            d.add_event(RecognizerMode::Once, &rule, &AGG);
        }
        assert_eq!(d.style, Some(Style::Conservative));
        assert_eq!(d.events_used, 1);
        assert!(d.locked);
    }

    #[test]
    fn continuous_ignores_one_odd_event_and_follows_a_sustained_change() {
        let mut d = DecisionState::new();
        let rule = ContinuousConfig::default();
        let m = RecognizerMode::Continuous;
        for _ in 0..5 {
            d.add_event(m, &rule, &CONS);
        }
        d.add_event(m, &rule, &AGG);
        assert_eq!(
            d.style,
            Some(Style::Conservative),
            "one odd event must not switch"
        );
        d.add_event(m, &rule, &CONS);
        d.add_event(m, &rule, &WEAK_AGG);
        assert_eq!(
            d.style,
            Some(Style::Conservative),
            "an unconfident event moves the evidence only a little"
        );
        // A sustained change: followed within three events.
        let mut followed = None;
        for k in 1..=6 {
            d.add_event(m, &rule, &AGG);
            if d.style == Some(Style::Aggressive) {
                followed = Some(k);
                break;
            }
        }
        assert!(matches!(followed, Some(1..=3)), "{followed:?}");
        assert_eq!(d.events_used, 8 + followed.unwrap_or(0));
    }

    #[test]
    fn evidence_accumulates_so_that_agreeing_weak_events_decide_together() {
        // The first event decides (weakly normal); then events that each lean conservative
        // only a little overturn it once together they lead by the margin.
        let mut d = DecisionState::new();
        let rule = ContinuousConfig::default();
        let m = RecognizerMode::Continuous;
        d.add_event(m, &rule, &[0.1, 0.5, 0.4]);
        assert_eq!(d.style, Some(Style::Normal));
        let lean = [0.1, 0.35, 0.55];
        let mut n = 0;
        while d.style == Some(Style::Normal) && n < 20 {
            d.add_event(m, &rule, &lean);
            n += 1;
        }
        assert_eq!(d.style, Some(Style::Conservative));
        // ln(0.55 / 0.35) = 0.45 per event, forgetting 0.7: the lead approaches 1.5 and passes
        // ln 4 = 1.39 only after several events, never after one.
        assert!(n > 1, "{n}");
    }

    #[test]
    fn a_nan_probability_counts_as_the_floor() {
        let mut d = DecisionState::new();
        let rule = ContinuousConfig::default();
        d.add_event(RecognizerMode::Continuous, &rule, &[f64::NAN, 0.5, 0.5]);
        assert!(d.log_evidence.iter().all(|e| e.is_finite()));
    }
}
