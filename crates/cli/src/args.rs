//! Command-line values shared by several subcommands, each mapped onto the library's type.

use clap::ValueEnum;
use steerfeel_core::recognizer::RecognizerMode;
use steerfeel_core::Style;
use steerfeel_sim::scenario::ScenarioKind;

/// A driving style.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StyleArg {
    /// Aggressive.
    Aggressive,
    /// Normal.
    Normal,
    /// Conservative.
    Conservative,
}

impl From<StyleArg> for Style {
    fn from(s: StyleArg) -> Style {
        match s {
            StyleArg::Aggressive => Style::Aggressive,
            StyleArg::Normal => Style::Normal,
            StyleArg::Conservative => Style::Conservative,
        }
    }
}

/// A scenario.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ScenarioArg {
    /// Static steering at standstill.
    Static,
    /// ISO 3888-1 double lane change.
    Dlc,
    /// On-center weave.
    OnCenter,
    /// Return to center after release.
    Return,
    /// The eleven-curve recognition course.
    Course,
    /// ISO 7401 continuous sinusoidal steering (yaw-rate and lateral-acceleration frequency
    /// response).
    SineSteer,
}

impl From<ScenarioArg> for ScenarioKind {
    fn from(s: ScenarioArg) -> ScenarioKind {
        match s {
            ScenarioArg::Static => ScenarioKind::Static,
            ScenarioArg::Dlc => ScenarioKind::Dlc,
            ScenarioArg::OnCenter => ScenarioKind::OnCenter,
            ScenarioArg::Return => ScenarioKind::Return,
            ScenarioArg::Course => ScenarioKind::Course,
            ScenarioArg::SineSteer => ScenarioKind::SineSteer,
        }
    }
}

/// The online recognizer's decision mode.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModeArg {
    /// The paper's: the first event decides and locks.
    Once,
    /// Keeps recognizing sustained changes, with confidence and hysteresis.
    Continuous,
}

impl From<ModeArg> for RecognizerMode {
    fn from(m: ModeArg) -> RecognizerMode {
        match m {
            ModeArg::Once => RecognizerMode::Once,
            ModeArg::Continuous => RecognizerMode::Continuous,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn command_line_names_are_the_libraries_names() {
        for s in StyleArg::value_variants() {
            let name = s.to_possible_value().map(|v| v.get_name().to_string());
            assert_eq!(name.as_deref(), Some(Style::from(*s).name()));
        }
        for k in ScenarioArg::value_variants() {
            let name = k.to_possible_value().map(|v| v.get_name().to_string());
            assert_eq!(name.as_deref(), Some(ScenarioKind::from(*k).name()));
        }
    }
}
