//! Vehicle parameters, presets and TOML loading. The derived linear handling figures come from
//! `steerfeel-core`'s [`SingleTrack`](steerfeel_core::SingleTrack), which this implements.

use super::tire_force_model::TireForceModel;
use crate::fidelity::PlantFidelity;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub use steerfeel_core::GRAVITY_MPS2;

/// Parameters of the single-track vehicle. Every field is in SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleParams {
    /// Preset or file name, for reports.
    pub name: String,
    /// Total mass.
    pub mass_kg: f64,
    /// Distance from the centre of gravity to the front axle.
    pub cg_to_front_axle_m: f64,
    /// Distance from the centre of gravity to the rear axle.
    pub cg_to_rear_axle_m: f64,
    /// Front axle cornering stiffness (both tires).
    pub front_cornering_stiffness_n_per_rad: f64,
    /// Rear axle cornering stiffness (both tires).
    pub rear_cornering_stiffness_n_per_rad: f64,
    /// Yaw moment of inertia.
    pub yaw_inertia_kg_m2: f64,
    /// Overall steering ratio, steering-wheel angle over road-wheel angle.
    pub steering_ratio: f64,
    /// Body width, for cone-gate widths and hit detection.
    pub width_m: f64,
    /// Body length, for hit detection.
    pub length_m: f64,
    /// Road-wheel angle at the rack end stop.
    pub max_road_wheel_angle_rad: f64,
    /// Front tires' lateral relaxation length: the distance rolled for the slip angle to reach
    /// 63 % of a step (see `docs/plant.md`). 0 makes the tire respond instantaneously. May be left
    /// out of a TOML file, then [`default_relaxation_length_m()`] (0, off).
    #[serde(default = "default_relaxation_length_m")]
    pub front_relaxation_length_m: f64,
    /// Rear tires' lateral relaxation length, as the front.
    #[serde(default = "default_relaxation_length_m")]
    pub rear_relaxation_length_m: f64,
    /// Height of the centre of gravity above the ground, for load transfer. May be left out of a
    /// TOML file (then [`TYPICAL_CG_HEIGHT_M`], assumed).
    #[serde(default = "typical_cg_height_m")]
    pub cg_height_m: f64,
    /// Track width (the same front and rear), for lateral load transfer. May be left out (then
    /// [`TYPICAL_TRACK_WIDTH_M`], assumed).
    #[serde(default = "typical_track_width_m")]
    pub track_width_m: f64,
    /// Front axle's share of the total roll stiffness, 0..1: the share of the lateral load
    /// transfer the front axle carries. May be left out (then [`TYPICAL_FRONT_ROLL_STIFFNESS_SHARE`]).
    #[serde(default = "typical_front_roll_stiffness_share")]
    pub front_roll_stiffness_share: f64,
    /// Tire load sensitivity kappa: a wheel's friction coefficient is mu (1 - kappa dFz / Fz0), dFz
    /// its load above its static load Fz0. May be left out (then [`TYPICAL_TIRE_LOAD_SENSITIVITY`]).
    #[serde(default = "typical_tire_load_sensitivity")]
    pub tire_load_sensitivity: f64,
    /// Sliding over peak friction of the tires, 0.5..1 (1: the one-coefficient brush tire). May be
    /// left out (then [`TYPICAL_SLIDING_FRICTION_RATIO`]).
    #[serde(default = "typical_sliding_friction_ratio")]
    pub sliding_friction_ratio: f64,
    /// Front axle's share of the brake force, 0..1. May be left out (then
    /// [`TYPICAL_FRONT_BRAKE_SHARE`]).
    #[serde(default = "typical_front_brake_share")]
    pub front_brake_share: f64,
    /// Front axle's share of the drive force, 0..1 (1 front-wheel drive, 0 rear-wheel drive). May
    /// be left out (then [`TYPICAL_FRONT_DRIVE_SHARE`]).
    #[serde(default = "typical_front_drive_share")]
    pub front_drive_share: f64,
    /// How the tires make their forces: static axle loads and pure lateral slip (the model before
    /// load transfer), or load transfer with combined slip. May be left out: the default plant
    /// fidelity's ([`PlantFidelity::tire_force_model`]).
    #[serde(default)]
    pub tire_force_model: TireForceModel,
}

/// CG height of a mid-size car, when its source gives none: assumed, a typical figure for a
/// passenger car (about a third of its roof height), not measured.
pub const TYPICAL_CG_HEIGHT_M: f64 = 0.55;
/// Track width of a mid-size car, when its source gives none: assumed, typical, not measured.
pub const TYPICAL_TRACK_WIDTH_M: f64 = 1.58;
/// Front share of the roll stiffness: assumed, a typical front-biased set-up of a front-heavy,
/// understeering car (front anti-roll bar), not measured.
pub const TYPICAL_FRONT_ROLL_STIFFNESS_SHARE: f64 = 0.6;
/// Tire load sensitivity kappa: assumed (mu falls 10 % per 100 % of extra load; real tires lose
/// friction with load, the figure is not measured for these tires).
pub const TYPICAL_TIRE_LOAD_SENSITIVITY: f64 = 0.1;
/// Sliding over peak friction: assumed, a typical locked-wheel over peak ratio on asphalt.
pub const TYPICAL_SLIDING_FRICTION_RATIO: f64 = 0.8;
/// Front share of the brake force, a fixed balance: the front axle must reach its grip before the
/// rear at every deceleration up to 0.8 g (the braking-distribution rule of UN ECE Regulation
/// 13-H), so the share is at least the ideal one at 0.8 g, (lr + 0.8 h) / L: 0.785 for `paper`
/// (lr 1.68 m, h 0.55 m, L 2.70 m), 0.76 for `rav4-2017`. 0.78 rounds the former, assumed for
/// both (not a measured balance).
pub const TYPICAL_FRONT_BRAKE_SHARE: f64 = 0.78;
/// Front share of the drive force: front-wheel drive, assumed (transverse engine).
pub const TYPICAL_FRONT_DRIVE_SHARE: f64 = 1.0;

fn typical_cg_height_m() -> f64 {
    TYPICAL_CG_HEIGHT_M
}
fn typical_track_width_m() -> f64 {
    TYPICAL_TRACK_WIDTH_M
}
fn typical_front_roll_stiffness_share() -> f64 {
    TYPICAL_FRONT_ROLL_STIFFNESS_SHARE
}
fn typical_tire_load_sensitivity() -> f64 {
    TYPICAL_TIRE_LOAD_SENSITIVITY
}
fn typical_sliding_friction_ratio() -> f64 {
    TYPICAL_SLIDING_FRICTION_RATIO
}
fn typical_front_brake_share() -> f64 {
    TYPICAL_FRONT_BRAKE_SHARE
}
fn typical_front_drive_share() -> f64 {
    TYPICAL_FRONT_DRIVE_SHARE
}

/// A passenger-car tire's lateral relaxation length: the middle of the range 0.3-0.7 m Pacejka
/// (*Tire and Vehicle Dynamics*) gives for passenger-car tires, the same for both axles for want
/// of per-axle tire data (`docs/plant.md`).
pub const PUBLISHED_RELAXATION_LENGTH_M: f64 = 0.5;

/// Lateral relaxation length of every preset's tires, front and rear, and of a vehicle file that
/// leaves it out: the default plant fidelity's ([`PlantFidelity::relaxation_length_m`]).
pub fn default_relaxation_length_m() -> f64 {
    PlantFidelity::default().relaxation_length_m()
}

/// A vehicle parameter that is missing, non-finite or out of its physical range.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum VehicleError {
    /// A field that must be finite and strictly positive is not.
    #[error("vehicle field `{field}` must be a finite number > 0, got {value}")]
    NotPositive {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A field is out of its plausible range.
    #[error("vehicle field `{field}` = {value} is outside the plausible range {min}..{max}")]
    OutOfRange {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// The TOML file could not be read.
    #[error("cannot read vehicle file {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        message: String,
    },
    /// The TOML file is malformed, has a missing or unknown field.
    #[error("vehicle file {path}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// The parser's message, naming the field and line.
        message: String,
    },
    /// The name is neither a preset nor a readable file.
    #[error(
        "unknown vehicle `{0}`: use a preset (paper, paper-as-printed, rav4-2017) or a TOML file"
    )]
    Unknown(String),
}

/// CG height of the `rav4-2017` preset: assumed (a compact SUV), not from its source.
pub const RAV4_CG_HEIGHT_M: f64 = 0.65;

/// Longest relaxation length accepted, about three times the passenger-car range.
const MAX_RELAXATION_LENGTH_M: f64 = 2.0;

/// Largest tire load sensitivity accepted: with it a wheel carrying the whole car's weight still
/// keeps a positive friction coefficient (`docs/plant.md`, "Load transfer and combined slip").
pub const MAX_TIRE_LOAD_SENSITIVITY: f64 = 0.3;
/// Smallest sliding over peak friction ratio accepted (a locked tire keeping half its peak grip).
pub const MIN_SLIDING_FRICTION_RATIO: f64 = 0.5;

/// Names of the built-in presets.
pub const PRESET_NAMES: [&str; 3] = ["paper", "paper-as-printed", "rav4-2017"];

impl VehicleParams {
    /// The paper's Table 3 car with the two axle distances swapped (the default).
    ///
    /// Table 3 as printed puts the CG 1.02 m from the rear axle and 1.68 m from the front. With its
    /// cornering stiffnesses that car oversteers (-4.2 deg/g, critical speed about 68 km/h), yet the
    /// paper schedules gains up to 140 km/h and tests on-center handling at speed. Swapping the two
    /// distances gives a front-heavy, understeering car (+3.3 deg/g), the plausible reading.
    pub fn paper() -> Self {
        VehicleParams {
            name: "paper".into(),
            mass_kg: 1800.0,
            cg_to_front_axle_m: 1.02,
            cg_to_rear_axle_m: 1.68,
            front_cornering_stiffness_n_per_rad: 68_000.0,
            rear_cornering_stiffness_n_per_rad: 64_000.0,
            yaw_inertia_kg_m2: 1536.7,
            steering_ratio: 16.0,
            // Not in Table 3: a mid-size car.
            width_m: 1.85,
            length_m: 4.75,
            // 35 deg at the road wheel, 560 deg at the steering wheel with ratio 16.
            max_road_wheel_angle_rad: 35.0_f64.to_radians(),
            front_relaxation_length_m: default_relaxation_length_m(),
            rear_relaxation_length_m: default_relaxation_length_m(),
            // Not in Table 3: typical mid-size car values, assumed (docs/plant.md).
            cg_height_m: TYPICAL_CG_HEIGHT_M,
            track_width_m: TYPICAL_TRACK_WIDTH_M,
            front_roll_stiffness_share: TYPICAL_FRONT_ROLL_STIFFNESS_SHARE,
            tire_load_sensitivity: TYPICAL_TIRE_LOAD_SENSITIVITY,
            sliding_friction_ratio: TYPICAL_SLIDING_FRICTION_RATIO,
            front_brake_share: TYPICAL_FRONT_BRAKE_SHARE,
            front_drive_share: TYPICAL_FRONT_DRIVE_SHARE,
            tire_force_model: TireForceModel::default(),
        }
    }

    /// The paper's Table 3 exactly as printed: an oversteering car (see [`VehicleParams::paper`]).
    pub fn paper_as_printed() -> Self {
        VehicleParams {
            name: "paper-as-printed".into(),
            cg_to_front_axle_m: 1.68,
            cg_to_rear_axle_m: 1.02,
            ..Self::paper()
        }
    }

    /// A 2017 Toyota RAV4 from openpilot's car specs: mass 3650 lb = 1656 kg (openpilot adds no
    /// passenger mass to this figure here), wheelbase 2.65 m, CG at 0.44 L behind the front axle,
    /// steer ratio 16.88. Tire stiffness follows openpilot's scaling (`opendbc car/interfaces.py`,
    /// MIT licence): a reference car (Civic: 1326 kg + 136 kg cargo, wheelbase 2.70 m, CG at 0.4 L)
    /// with front/rear axle stiffness 192 150 / 202 500 N/rad, scaled by mass and weight
    /// distribution and by the RAV4's `tireStiffnessFactor` 0.5533. Yaw inertia by openpilot's rule
    /// Iz = 2500 kg m^2 * m / m_ref * (L / 2.70 m)^2.
    pub fn rav4_2017() -> Self {
        let mass_kg = 1656.0;
        let wheelbase_m = 2.65;
        let cg_front_m = 0.44 * wheelbase_m;
        let cg_rear_m = wheelbase_m - cg_front_m;
        let factor = 0.5533;
        let (m_ref, l_ref) = (1326.0 + 136.0, 2.70);
        let (cf_ref, cr_ref) = (192_150.0, 202_500.0);
        let center_to_front_ref = l_ref * 0.4;
        let center_to_rear_ref = l_ref - center_to_front_ref;
        let cf = factor * cf_ref * (mass_kg / m_ref) * (cg_rear_m / wheelbase_m)
            / (center_to_rear_ref / l_ref);
        let cr = factor * cr_ref * (mass_kg / m_ref) * (cg_front_m / wheelbase_m)
            / (center_to_front_ref / l_ref);
        VehicleParams {
            name: "rav4-2017".into(),
            mass_kg,
            cg_to_front_axle_m: cg_front_m,
            cg_to_rear_axle_m: cg_rear_m,
            front_cornering_stiffness_n_per_rad: cf,
            rear_cornering_stiffness_n_per_rad: cr,
            yaw_inertia_kg_m2: 2500.0 * mass_kg / m_ref * (wheelbase_m / 2.70).powi(2),
            steering_ratio: 16.88,
            width_m: 1.85,
            length_m: 4.60,
            max_road_wheel_angle_rad: 33.0_f64.to_radians(),
            front_relaxation_length_m: default_relaxation_length_m(),
            rear_relaxation_length_m: default_relaxation_length_m(),
            // openpilot gives none of these: a compact SUV sits higher than the paper's car (CG
            // height assumed 0.65 m); the rest are the typical values, assumed.
            cg_height_m: RAV4_CG_HEIGHT_M,
            track_width_m: TYPICAL_TRACK_WIDTH_M,
            front_roll_stiffness_share: TYPICAL_FRONT_ROLL_STIFFNESS_SHARE,
            tire_load_sensitivity: TYPICAL_TIRE_LOAD_SENSITIVITY,
            sliding_friction_ratio: TYPICAL_SLIDING_FRICTION_RATIO,
            front_brake_share: TYPICAL_FRONT_BRAKE_SHARE,
            front_drive_share: TYPICAL_FRONT_DRIVE_SHARE,
            tire_force_model: TireForceModel::default(),
        }
    }

    /// A preset by name.
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "paper" => Some(Self::paper()),
            "paper-as-printed" => Some(Self::paper_as_printed()),
            "rav4-2017" => Some(Self::rav4_2017()),
            _ => None,
        }
    }

    /// A preset name, or else the path of a TOML file with every field of [`VehicleParams`] (the
    /// two relaxation lengths may be left out).
    pub fn from_name_or_file(name_or_path: &str) -> Result<Self, VehicleError> {
        if let Some(v) = Self::preset(name_or_path) {
            return Ok(v);
        }
        let path = Path::new(name_or_path);
        if !path.exists() {
            return Err(VehicleError::Unknown(name_or_path.to_string()));
        }
        Self::from_toml_file(path)
    }

    /// Reads and validates a TOML file.
    pub fn from_toml_file(path: &Path) -> Result<Self, VehicleError> {
        let text = std::fs::read_to_string(path).map_err(|e| VehicleError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates TOML text; `origin` names the source in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, VehicleError> {
        let params: VehicleParams = toml::from_str(text).map_err(|e| VehicleError::Parse {
            path: origin.to_string(),
            message: e.to_string().trim().replace('\n', " "),
        })?;
        params.validate()?;
        Ok(params)
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), VehicleError> {
        let positive = [
            ("mass_kg", self.mass_kg),
            ("cg_to_front_axle_m", self.cg_to_front_axle_m),
            ("cg_to_rear_axle_m", self.cg_to_rear_axle_m),
            (
                "front_cornering_stiffness_n_per_rad",
                self.front_cornering_stiffness_n_per_rad,
            ),
            (
                "rear_cornering_stiffness_n_per_rad",
                self.rear_cornering_stiffness_n_per_rad,
            ),
            ("yaw_inertia_kg_m2", self.yaw_inertia_kg_m2),
            ("steering_ratio", self.steering_ratio),
            ("width_m", self.width_m),
            ("length_m", self.length_m),
            ("max_road_wheel_angle_rad", self.max_road_wheel_angle_rad),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(VehicleError::NotPositive { field, value });
            }
        }
        let ranges = [
            ("mass_kg", self.mass_kg, 200.0, 40_000.0),
            ("steering_ratio", self.steering_ratio, 5.0, 40.0),
            (
                "max_road_wheel_angle_rad",
                self.max_road_wheel_angle_rad,
                0.1,
                1.0,
            ),
            (
                "front_relaxation_length_m",
                self.front_relaxation_length_m,
                0.0,
                MAX_RELAXATION_LENGTH_M,
            ),
            (
                "rear_relaxation_length_m",
                self.rear_relaxation_length_m,
                0.0,
                MAX_RELAXATION_LENGTH_M,
            ),
            // Positive and below half the track: a higher CG would tip the car over before the
            // tires slide at mu 1 (static stability factor t / 2h >= 1).
            (
                "cg_height_m",
                self.cg_height_m,
                0.05,
                0.5 * self.track_width_m,
            ),
            ("track_width_m", self.track_width_m, 0.5, 3.0),
            (
                "front_roll_stiffness_share",
                self.front_roll_stiffness_share,
                0.0,
                1.0,
            ),
            (
                "tire_load_sensitivity",
                self.tire_load_sensitivity,
                0.0,
                MAX_TIRE_LOAD_SENSITIVITY,
            ),
            (
                "sliding_friction_ratio",
                self.sliding_friction_ratio,
                MIN_SLIDING_FRICTION_RATIO,
                1.0,
            ),
            ("front_brake_share", self.front_brake_share, 0.0, 1.0),
            ("front_drive_share", self.front_drive_share, 0.0, 1.0),
        ];
        for (field, value, min, max) in ranges {
            if !(min..=max).contains(&value) {
                return Err(VehicleError::OutOfRange {
                    field,
                    value,
                    min,
                    max,
                });
            }
        }
        Ok(())
    }
}

steerfeel_core::impl_single_track!(VehicleParams);

#[cfg(test)]
mod tests {
    use super::*;
    use steerfeel_core::SingleTrack;

    #[test]
    fn paper_understeers_and_printed_oversteers() {
        let p = VehicleParams::paper();
        assert!((p.understeer_gradient_deg_per_g() - 3.28).abs() < 0.05);
        let v_char_kph = p.characteristic_speed_mps().unwrap() * 3.6;
        assert!((v_char_kph - 77.0).abs() < 1.5, "{v_char_kph}");
        let q = VehicleParams::paper_as_printed();
        assert!((q.understeer_gradient_deg_per_g() + 4.2).abs() < 0.1);
        let v_crit_kph = q.critical_speed_mps().unwrap() * 3.6;
        assert!((v_crit_kph - 68.0).abs() < 1.5, "{v_crit_kph}");
        assert!(q.characteristic_speed_mps().is_none());
    }

    #[test]
    fn toml_rejects_bad_fields_by_name() {
        let good = toml::to_string(&VehicleParams::paper()).unwrap();
        // The default (realistic) preset's relaxation lengths, which the cases below replace.
        assert!(good.contains("front_relaxation_length_m = 0.5"), "{good}");
        assert!(good.contains("rear_relaxation_length_m = 0.5"), "{good}");
        assert!(VehicleParams::from_toml_str(&good, "x.toml").is_ok());
        let neg = good.replace("mass_kg = 1800.0", "mass_kg = -5.0");
        let e = VehicleParams::from_toml_str(&neg, "x.toml").unwrap_err();
        assert!(e.to_string().contains("mass_kg"), "{e}");
        let nan = good.replace("yaw_inertia_kg_m2 = 1536.7", "yaw_inertia_kg_m2 = nan");
        let e = VehicleParams::from_toml_str(&nan, "x.toml").unwrap_err();
        assert!(e.to_string().contains("yaw_inertia_kg_m2"), "{e}");
        let missing: String = good
            .lines()
            .filter(|l| !l.starts_with("steering_ratio"))
            .collect::<Vec<_>>()
            .join("\n");
        let e = VehicleParams::from_toml_str(&missing, "x.toml").unwrap_err();
        assert!(e.to_string().contains("steering_ratio"), "{e}");
        let unknown = format!("{good}\nwheel_count = 4\n");
        let e = VehicleParams::from_toml_str(&unknown, "x.toml").unwrap_err();
        assert!(e.to_string().contains("wheel_count"), "{e}");
        let long = good.replace(
            "rear_relaxation_length_m = 0.5",
            "rear_relaxation_length_m = 3.0",
        );
        let e = VehicleParams::from_toml_str(&long, "x.toml").unwrap_err();
        assert!(e.to_string().contains("rear_relaxation_length_m"), "{e}");
        let negative = good.replace(
            "front_relaxation_length_m = 0.5",
            "front_relaxation_length_m = -0.1",
        );
        let e = VehicleParams::from_toml_str(&negative, "x.toml").unwrap_err();
        assert!(e.to_string().contains("front_relaxation_length_m"), "{e}");
    }

    #[test]
    fn a_file_without_relaxation_lengths_takes_the_default_and_a_length_is_read() {
        let good = toml::to_string(&VehicleParams::paper()).unwrap();
        let old: String = good
            .lines()
            .filter(|l| !l.contains("relaxation_length_m"))
            .collect::<Vec<_>>()
            .join("\n");
        assert_ne!(old, good);
        let v = VehicleParams::from_toml_str(&old, "old.toml").unwrap();
        assert_eq!(v.front_relaxation_length_m, default_relaxation_length_m());
        assert_eq!(v.rear_relaxation_length_m, default_relaxation_length_m());
        // The default plant is the realistic one: Pacejka's passenger-car relaxation length.
        assert_eq!(default_relaxation_length_m(), PUBLISHED_RELAXATION_LENGTH_M);
        let lagged = good.replace(
            "front_relaxation_length_m = 0.5",
            "front_relaxation_length_m = 0.8",
        );
        assert_ne!(lagged, good);
        let v = VehicleParams::from_toml_str(&lagged, "x.toml").unwrap();
        assert_eq!(v.front_relaxation_length_m, 0.8);
        assert_eq!(v.rear_relaxation_length_m, 0.5);
    }
}
