//! The standard scenario kinds and their CLI names.

use serde::Serialize;
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// One of the standard tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum ScenarioKind {
    /// Static (parking) steering: standstill or walking pace, wheel to about +-360 deg and back.
    Static,
    /// ISO 3888-1 double lane change.
    Dlc,
    /// On-center weave, ISO 13674-1 style.
    OnCenter,
    /// Return-to-center after release.
    Return,
    /// The eleven-curve recognition course.
    Course,
    /// ISO 7401 continuous sinusoidal steering (frequency response).
    SineSteer,
    /// ISO 7975 braking in a turn (friction circle).
    BrakeInTurn,
}

/// A scenario name that is not one of [`ScenarioKind::NAMES`].
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown scenario `{name}`; valid scenarios are: static, dlc, on-center, return, course, sine-steer, brake-in-turn")]
pub struct UnknownScenario {
    /// The name given.
    pub name: String,
}

impl ScenarioKind {
    /// All kinds, in CLI order.
    pub const ALL: [ScenarioKind; 7] = [
        ScenarioKind::Static,
        ScenarioKind::Dlc,
        ScenarioKind::OnCenter,
        ScenarioKind::Return,
        ScenarioKind::Course,
        ScenarioKind::SineSteer,
        ScenarioKind::BrakeInTurn,
    ];

    /// The CLI names, in the order of [`ScenarioKind::ALL`].
    pub const NAMES: [&'static str; 7] = [
        "static",
        "dlc",
        "on-center",
        "return",
        "course",
        "sine-steer",
        "brake-in-turn",
    ];

    /// The CLI name.
    pub const fn name(self) -> &'static str {
        match self {
            ScenarioKind::Static => "static",
            ScenarioKind::Dlc => "dlc",
            ScenarioKind::OnCenter => "on-center",
            ScenarioKind::Return => "return",
            ScenarioKind::Course => "course",
            ScenarioKind::SineSteer => "sine-steer",
            ScenarioKind::BrakeInTurn => "brake-in-turn",
        }
    }
}

impl fmt::Display for ScenarioKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ScenarioKind {
    type Err = UnknownScenario;

    /// Parses a CLI name exactly (lower case).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ScenarioKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownScenario {
                name: s.to_string(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_lists_valid() {
        for (k, n) in ScenarioKind::ALL.iter().zip(ScenarioKind::NAMES) {
            assert_eq!(n.parse::<ScenarioKind>(), Ok(*k));
            assert_eq!(k.name(), n);
        }
        let e = "slalom".parse::<ScenarioKind>().unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("slalom"));
        for n in ScenarioKind::NAMES {
            assert!(msg.contains(n), "{msg}");
        }
    }
}
