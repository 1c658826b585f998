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
    /// Continuous mode: the style that recent confident events vote for, if not the current one.
    pub candidate: Option<Style>,
    /// Continuous mode: consecutive confident votes for `candidate`.
    pub candidate_votes: u16,
}

impl Default for DecisionState {
    fn default() -> Self {
        Self::new()
    }
}

/// Index of the largest probability (first on ties).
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
            candidate: None,
            candidate_votes: 0,
        }
    }

    /// Takes one classified event into account.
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
                if winner == current {
                    // Evidence for the current style breaks any streak toward another one.
                    self.candidate = None;
                    self.candidate_votes = 0;
                } else if probabilities[winner_index] >= rule.confidence {
                    if self.candidate == Some(winner) {
                        self.candidate_votes = self.candidate_votes.saturating_add(1);
                    } else {
                        self.candidate = Some(winner);
                        self.candidate_votes = 1;
                    }
                    if self.candidate_votes >= rule.switch_events {
                        self.style = Some(winner);
                        self.candidate = None;
                        self.candidate_votes = 0;
                    }
                }
                // An unconfident event for another style neither counts nor resets the streak.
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
    fn continuous_ignores_one_odd_event_and_follows_two() {
        let mut d = DecisionState::new();
        let rule = ContinuousConfig {
            confidence: 0.6,
            switch_events: 2,
        };
        let m = RecognizerMode::Continuous;
        d.add_event(m, &rule, &CONS);
        d.add_event(m, &rule, &AGG);
        assert_eq!(
            d.style,
            Some(Style::Conservative),
            "one odd event must not switch"
        );
        d.add_event(m, &rule, &CONS);
        d.add_event(m, &rule, &AGG);
        assert_eq!(d.style, Some(Style::Conservative), "streak was broken");
        d.add_event(m, &rule, &WEAK_AGG);
        assert_eq!(
            d.style,
            Some(Style::Conservative),
            "unconfident votes do not count"
        );
        d.add_event(m, &rule, &AGG);
        assert_eq!(d.style, Some(Style::Aggressive));
        assert_eq!(d.events_used, 6);
    }
}
