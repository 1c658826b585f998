//! Column maps: how a log's columns and units become our signals.
//!
//! A map is TOML with one `[signals.<our name>]` table per signal it changes:
//!
//! ```toml
//! [signals.steering_wheel_angle_rad]
//! column = "steering_wheel_angle_deg"   # the column in the log
//! unit = "deg"                          # si (default) | deg | degps | kph | raw
//! scale = 1.0                           # extra factor; required for unit = "raw"
//! flip_sign = false                     # true negates the value (after scaling)
//! ```
//!
//! A signal the map does not mention is read from the column of its own name, in SI. The value
//! used is `sign * scale * unit_factor * cell`, with unit factors deg -> rad and deg/s -> rad/s
//! = pi/180, km/h -> m/s = 1/3.6, si and raw = 1.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::StyleError;

/// The signals the recognizer reads from a log, by our column name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Signal {
    /// `time_s`.
    Time,
    /// `speed_mps`.
    Speed,
    /// `steering_wheel_angle_rad`.
    SteeringWheelAngle,
    /// `steering_wheel_rate_radps`.
    SteeringWheelRate,
    /// `torsion_bar_torque_nm` (the driver's torque).
    TorsionBarTorque,
    /// `lateral_accel_mps2`.
    LateralAccel,
    /// `yaw_rate_radps`.
    YawRate,
}

impl Signal {
    /// All signals, in the order logs are read.
    pub const ALL: [Signal; 7] = [
        Signal::Time,
        Signal::Speed,
        Signal::SteeringWheelAngle,
        Signal::SteeringWheelRate,
        Signal::TorsionBarTorque,
        Signal::LateralAccel,
        Signal::YawRate,
    ];

    /// Our column name (unit-suffixed).
    pub const fn name(self) -> &'static str {
        match self {
            Signal::Time => "time_s",
            Signal::Speed => "speed_mps",
            Signal::SteeringWheelAngle => "steering_wheel_angle_rad",
            Signal::SteeringWheelRate => "steering_wheel_rate_radps",
            Signal::TorsionBarTorque => "torsion_bar_torque_nm",
            Signal::LateralAccel => "lateral_accel_mps2",
            Signal::YawRate => "yaw_rate_radps",
        }
    }

    /// Parses our column name.
    pub fn from_name(name: &str) -> Option<Signal> {
        Signal::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// The unit a log column is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Unit {
    /// Already in our SI unit.
    #[default]
    Si,
    /// Degrees (to rad).
    Deg,
    /// Degrees per second (to rad/s).
    Degps,
    /// Kilometres per hour (to m/s).
    Kph,
    /// Raw sensor counts; `scale` gives the SI value per count.
    Raw,
}

impl Unit {
    fn factor(self) -> f64 {
        match self {
            Unit::Si | Unit::Raw => 1.0,
            Unit::Deg | Unit::Degps => std::f64::consts::PI / 180.0,
            Unit::Kph => 1.0 / 3.6,
        }
    }
}

/// Where one signal comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnSpec {
    /// Column name in the log.
    pub column: String,
    /// Its unit.
    #[serde(default)]
    pub unit: Unit,
    /// Extra multiplier (required for `raw`).
    #[serde(default)]
    pub scale: Option<f64>,
    /// Negate the value (for logs with the opposite sign convention).
    #[serde(default)]
    pub flip_sign: bool,
}

impl ColumnSpec {
    /// The identity spec: our own column name, SI.
    pub fn identity(signal: Signal) -> Self {
        ColumnSpec {
            column: signal.name().to_string(),
            unit: Unit::Si,
            scale: None,
            flip_sign: false,
        }
    }

    /// Multiplier from cell value to SI value.
    pub fn gain(&self) -> f64 {
        let sign = if self.flip_sign { -1.0 } else { 1.0 };
        sign * self.scale.unwrap_or(1.0) * self.unit.factor()
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ColumnMapFile {
    #[serde(default)]
    signals: BTreeMap<String, ColumnSpec>,
}

/// A validated column map: a spec for every signal.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnMap {
    specs: BTreeMap<Signal, ColumnSpec>,
}

impl Default for ColumnMap {
    /// Our own column names in SI, as the simulator writes them.
    fn default() -> Self {
        ColumnMap {
            specs: Signal::ALL
                .iter()
                .map(|&s| (s, ColumnSpec::identity(s)))
                .collect(),
        }
    }
}

/// Prefix of the columns in a steerfeel log that hold what the ECU measured.
pub const MEASURED_PREFIX: &str = "ecu_";

impl ColumnMap {
    /// Our own column names with the measured prefix: `ecu_speed_mps` and so on (time stays
    /// `time_s`). In a steerfeel log these are what the ECU's sensors read (noise, resolution,
    /// bias, bus rate and latency; docs/plant.md), which is what the recognizer on an ECU sees.
    pub fn measured() -> Self {
        ColumnMap {
            specs: Signal::ALL
                .iter()
                .map(|&s| {
                    let mut spec = ColumnSpec::identity(s);
                    if s != Signal::Time {
                        spec.column = format!("{MEASURED_PREFIX}{}", s.name());
                    }
                    (s, spec)
                })
                .collect(),
        }
    }

    /// The map for a log in our column names: [`Self::measured`] when its header has every
    /// measured column (a steerfeel simulation log), else the default (the signals as named).
    pub fn for_log(path: &Path) -> Result<Self, StyleError> {
        use std::io::BufRead;
        let file = std::fs::File::open(path).map_err(|e| StyleError::io(path, e))?;
        let mut header = String::new();
        std::io::BufReader::new(file)
            .read_line(&mut header)
            .map_err(|e| StyleError::io(path, e))?;
        let columns: Vec<&str> = header.trim_end().split(',').map(str::trim).collect();
        let measured = Self::measured();
        let has_all = Signal::ALL
            .iter()
            .all(|&s| columns.contains(&measured.spec(s).column.as_str()));
        Ok(if has_all { measured } else { Self::default() })
    }

    /// The spec for a signal.
    pub fn spec(&self, signal: Signal) -> &ColumnSpec {
        // Every signal has an entry: `default()` fills all and parsing only replaces entries.
        &self.specs[&signal]
    }

    /// Parses TOML text; `origin` names the file in errors.
    pub fn from_toml_str(text: &str, origin: &Path) -> Result<Self, StyleError> {
        let err = |message: String| StyleError::ColumnMap {
            path: origin.to_path_buf(),
            message,
        };
        let file: ColumnMapFile = toml::from_str(text).map_err(|e| err(e.to_string()))?;
        let mut map = ColumnMap::default();
        for (name, spec) in file.signals {
            let signal = Signal::from_name(&name).ok_or_else(|| {
                let known: Vec<&str> = Signal::ALL.iter().map(|s| s.name()).collect();
                err(format!(
                    "unknown signal `{name}` (known: {})",
                    known.join(", ")
                ))
            })?;
            if spec.unit == Unit::Raw && spec.scale.is_none() {
                return Err(err(format!(
                    "signals.{name}: unit \"raw\" needs a `scale` (SI units per count)"
                )));
            }
            if let Some(scale) = spec.scale {
                if !scale.is_finite() || scale == 0.0 {
                    return Err(err(format!(
                        "signals.{name}.scale must be finite and non-zero"
                    )));
                }
            }
            if signal == Signal::Time && (spec.flip_sign || spec.gain() <= 0.0) {
                return Err(err("signals.time_s must keep its sign".to_string()));
            }
            map.specs.insert(signal, spec);
        }
        Ok(map)
    }

    /// Reads a TOML map file.
    pub fn from_file(path: &Path) -> Result<Self, StyleError> {
        let text = std::fs::read_to_string(path).map_err(|e| StyleError::io(path, e))?;
        Self::from_toml_str(&text, path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degrees_raw_and_sign_flip_convert() {
        let text = r#"
            [signals.steering_wheel_angle_rad]
            column = "angle_deg"
            unit = "deg"
            [signals.torsion_bar_torque_nm]
            column = "tq"
            unit = "raw"
            scale = 0.01
            [signals.lateral_accel_mps2]
            column = "ay"
            flip_sign = true
        "#;
        let map = ColumnMap::from_toml_str(text, Path::new("m.toml")).expect("valid map");
        let a = map.spec(Signal::SteeringWheelAngle);
        assert_eq!(a.column, "angle_deg");
        assert!((a.gain() * 180.0 - std::f64::consts::PI).abs() < 1e-12);
        assert!((map.spec(Signal::TorsionBarTorque).gain() - 0.01).abs() < 1e-15);
        assert_eq!(map.spec(Signal::LateralAccel).gain(), -1.0);
        assert_eq!(map.spec(Signal::Speed).column, "speed_mps");
    }

    #[test]
    fn raw_without_scale_and_unknown_signal_are_refused() {
        let raw = "[signals.torsion_bar_torque_nm]\ncolumn = \"t\"\nunit = \"raw\"\n";
        let e = ColumnMap::from_toml_str(raw, Path::new("m.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("torsion_bar_torque_nm") && e.contains("scale"),
            "{e}"
        );
        let unknown = "[signals.wheel_speed]\ncolumn = \"w\"\n";
        let e = ColumnMap::from_toml_str(unknown, Path::new("m.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("wheel_speed"), "{e}");
    }
}
