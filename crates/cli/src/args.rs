//! Command-line values shared by several subcommands, each mapped onto the library's type.

use clap::ValueEnum;
use steerfeel_core::recognizer::RecognizerMode;
use steerfeel_core::{Calibration, Style};
use steerfeel_sim::driver::ArmModel;
use steerfeel_sim::scenario::ScenarioKind;
use steerfeel_sim::sensors::SensorMode;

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
    /// ISO 7975 braking in a turn (friction circle): a robot-held turn, then braking.
    BrakeInTurn,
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
            ScenarioArg::BrakeInTurn => ScenarioKind::BrakeInTurn,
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

/// What the ECU measures of the plant.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SensorsArg {
    /// Measured signals: torque 0.01 Nm steps + 0.02 Nm rms noise; angle 0.1 deg, rate 1 deg/s
    /// steps; speed, yaw rate (0.244 deg/s steps, 0.1 deg/s bias) and lateral acceleration
    /// (0.13 m/s^2 rms noise, 0.05 m/s^2 bias) on a 50 Hz bus with 5 ms latency.
    Realistic,
    /// The plant's exact state every millisecond.
    Ideal,
}

impl From<SensorsArg> for SensorMode {
    fn from(s: SensorsArg) -> SensorMode {
        match s {
            SensorsArg::Realistic => SensorMode::Realistic,
            SensorsArg::Ideal => SensorMode::Ideal,
        }
    }
}

/// The path-following driver's arm law on the command line.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Debug)]
pub enum DriverArmArg {
    /// The earlier arm: stiffness, damping and a feedforward of the felt torque (an angle servo,
    /// steers the same path whatever the assist).
    Servo,
    /// Torque-aware arm: a grip-dependent spring and damper about the intended angle, no
    /// feedforward; the wheel torque deflects it (docs/driver.md).
    Impedance,
}

impl From<DriverArmArg> for ArmModel {
    fn from(a: DriverArmArg) -> ArmModel {
        match a {
            DriverArmArg::Servo => ArmModel::Servo,
            DriverArmArg::Impedance => ArmModel::Impedance,
        }
    }
}

impl From<ArmModel> for DriverArmArg {
    fn from(a: ArmModel) -> DriverArmArg {
        match a {
            ArmModel::Servo => DriverArmArg::Servo,
            ArmModel::Impedance => DriverArmArg::Impedance,
        }
    }
}

impl From<SensorMode> for SensorsArg {
    fn from(s: SensorMode) -> SensorsArg {
        match s {
            SensorMode::Realistic => SensorsArg::Realistic,
            SensorMode::Ideal => SensorsArg::Ideal,
        }
    }
}

/// Reads a complete calibration file (TOML) and validates it; an error names the file.
pub fn load_calibration(path: &std::path::Path) -> anyhow::Result<Calibration> {
    use anyhow::Context;
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let cal: Calibration =
        toml::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    cal.validate()
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    Ok(cal)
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
        for a in DriverArmArg::value_variants() {
            let name = a.to_possible_value().map(|v| v.get_name().to_string());
            assert_eq!(name.as_deref(), Some(ArmModel::from(*a).name()));
        }
        for k in ScenarioArg::value_variants() {
            let name = k.to_possible_value().map(|v| v.get_name().to_string());
            assert_eq!(name.as_deref(), Some(ScenarioKind::from(*k).name()));
        }
        for m in SensorsArg::value_variants() {
            let name = m.to_possible_value().map(|v| v.get_name().to_string());
            assert_eq!(name.as_deref(), Some(SensorMode::from(*m).name()));
        }
    }
}
