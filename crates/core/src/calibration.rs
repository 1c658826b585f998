//! The controller's calibration, in physical units, as it is written in TOML: one section per
//! module, each defined, defaulted and validated next to the module that uses it. `validate()` names
//! the first bad field by its dotted path; [`crate::ControllerConfig::new`] turns a calibration into
//! what `step` runs.
//!
//! `Default` is the calibration for the `paper` vehicle ([`VehicleParameters::paper`]), computed by
//! [`Calibration::for_vehicle`]; each section's defaults say where they come from. With the `serde`
//! feature every section refuses unknown keys, and every section must be present.

use crate::error::CalibrationError;
pub use crate::fault::InputLimits;
pub use crate::feel_map::{FeelCalibration, FeelMapCalibration};
pub use crate::grip_limit::GripLimitCalibration;
pub use crate::hysteresis::HysteresisCalibration;
pub use crate::intensity::IntensityCalibration;
pub use crate::limiter::TorqueLimits;
pub use crate::position_loop::{
    PositionLoopCalibration, DEFAULT_KD_S, DEFAULT_KP, TABLE2_KD_S, TABLE2_KP,
};
pub use crate::return_to_center::ReturnToCenterCalibration;
pub use crate::schedule::{
    ANGLE_POINTS, CHASSIS_POINTS, CHASSIS_SPEEDS_MPS, SCHEDULE_POINTS, SCHEDULE_SPEEDS_MPS,
};
use crate::validate::Fields;
pub use crate::vehicle::VehicleCalibration;
use crate::vehicle::VehicleParameters;
pub use crate::vehicle_loop::VehicleLoopCalibration;

/// The whole calibration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Calibration {
    /// Vehicle constants.
    pub vehicle: VehicleCalibration,
    /// Intensity definition.
    pub intensity: IntensityCalibration,
    /// Estimates of the measured signals.
    pub estimate: crate::estimate::EstimateCalibration,
    /// Simulated hysteresis.
    pub hysteresis: HysteresisCalibration,
    /// Feel maps.
    pub feel: FeelCalibration,
    /// Return-to-center.
    pub return_to_center: ReturnToCenterCalibration,
    /// Vehicle-motion loop.
    pub vehicle_loop: VehicleLoopCalibration,
    /// Steering-position loop.
    pub position_loop: PositionLoopCalibration,
    /// Output limits.
    pub limits: TorqueLimits,
    /// Input plausibility limits.
    pub input_limits: InputLimits,
    /// Handover to a conventional assist at the grip limit. (A calibration without it gets the
    /// default.)
    #[cfg_attr(feature = "serde", serde(default))]
    pub grip_limit: GripLimitCalibration,
}

impl Calibration {
    /// The calibration derived from a vehicle's physical parameters: the inverse chassis map and the
    /// hold-stiffness table are computed from them; the rest are the documented defaults.
    pub fn for_vehicle(p: &VehicleParameters) -> Self {
        let vehicle = VehicleCalibration::for_vehicle(p);
        let intensity = IntensityCalibration::default();
        Self {
            vehicle,
            intensity,
            estimate: crate::estimate::EstimateCalibration::for_vehicle(p),
            hysteresis: HysteresisCalibration::default(),
            feel: FeelCalibration::default(),
            return_to_center: ReturnToCenterCalibration::default(),
            vehicle_loop: VehicleLoopCalibration::for_vehicle(&vehicle, &intensity),
            position_loop: PositionLoopCalibration::for_vehicle(p),
            limits: TorqueLimits::default(),
            input_limits: InputLimits::default(),
            grip_limit: GripLimitCalibration::default(),
        }
    }

    /// Checks every field; the error names the first bad one by its dotted path.
    pub fn validate(&self) -> Result<(), CalibrationError> {
        self.vehicle.validate("vehicle")?;
        self.intensity.validate("intensity")?;
        // Oversteering vehicles: L + K v^2 must stay positive over the kinematic range.
        let v = &self.vehicle;
        let v_kin = self.intensity.kinematic_speed_mps;
        if v.wheelbase_m + v.understeer_gradient_rad_per_mps2 * v_kin * v_kin <= 0.0 {
            return Err(Fields::new("vehicle").out_of_range("understeer_gradient_rad_per_mps2"));
        }
        self.estimate.validate("estimate")?;
        self.hysteresis.validate("hysteresis")?;
        self.feel.validate("feel")?;
        self.return_to_center.validate("return_to_center")?;
        self.vehicle_loop.validate("vehicle_loop")?;
        self.position_loop.validate("position_loop")?;
        self.limits.validate("limits")?;
        self.input_limits.validate("input_limits")?;
        self.grip_limit.validate("grip_limit")
    }
}

impl Default for Calibration {
    /// [`Calibration::for_vehicle`] of the `paper` vehicle.
    fn default() -> Self {
        Self::for_vehicle(&VehicleParameters::paper())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ControllerConfig;
    use std::format;

    /// `result` is the error `kind` naming the field at `path`.
    fn assert_named(result: Result<(), CalibrationError>, path: &str, kind: &str) {
        let err = result.expect_err(path);
        let field = err.field().expect("a field error");
        assert!(field.is(path), "{err} does not name {path}");
        assert!(
            format!("{err:?}").starts_with(kind),
            "{err:?} is not {kind}"
        );
    }

    #[test]
    fn default_validates_and_compiles() {
        let c = Calibration::default();
        assert_eq!(c.validate(), Ok(()));
        assert!(ControllerConfig::new(&c, 0.001).is_ok());
        assert_eq!(
            ControllerConfig::new(&c, 0.0).err(),
            Some(CalibrationError::TimeStep)
        );
        assert_eq!(
            ControllerConfig::new(&c, f64::NAN).err(),
            Some(CalibrationError::TimeStep)
        );
    }

    #[test]
    fn validate_names_the_bad_field() {
        let mut c = Calibration::default();
        c.feel.normal.gradient_nm_per_mps2[3] = -1.0;
        assert_named(
            c.validate(),
            "feel.normal.gradient_nm_per_mps2",
            "OutOfRange",
        );
        let mut c = Calibration::default();
        c.position_loop.kp[0] = f64::NAN;
        assert_named(c.validate(), "position_loop.kp", "NonFinite");
        let mut c = Calibration::default();
        c.vehicle_loop.chassis_speed_breakpoints_mps[4] = 0.5;
        assert_named(
            c.validate(),
            "vehicle_loop.chassis_speed_breakpoints_mps",
            "NotIncreasing",
        );
        let mut c = Calibration::default();
        c.limits.max_assist_nm = 0.0;
        assert_named(c.validate(), "limits.max_assist_nm", "OutOfRange");
    }

    #[test]
    fn default_chassis_inverse_matches_textbook_steady_state_at_speed() {
        // Above the blend, delta_sw = i_s (L/v^2 + K) a_y (docs/plant-contract.md), checked independently.
        let c = Calibration::default();
        let v = 21.0;
        let expect = 16.0 * (2.7 / (v * v) + 0.005_838);
        let got = c.vehicle_loop.angle_per_intensity_rad_per_mps2[9];
        assert!((got / expect - 1.0).abs() < 0.01, "{got} vs {expect}");
    }

    #[test]
    fn default_hold_stiffness_is_physical() {
        let c = Calibration::default();
        // Standstill: 2 x 5000 Nm/rad twist + 10 990 N x 0.008 m jacking, over 16^2.
        let k0 = c.position_loop.hold_stiffness_nm_per_rad[0];
        assert!((k0 - (10_000.0 + 87.9) / 256.0).abs() < 0.5, "{k0}");
        // 39 m/s: 0.06 m x 1120 N/(m/s^2) x v^2/(L + K v^2) + jacking, over 256 -> about 35 Nm/rad.
        let k = c.position_loop.hold_stiffness_nm_per_rad[11];
        let v2: f64 = 39.0 * 39.0;
        let expect = (0.06 * 1800.0 * 1.68 / 2.7 * v2 / (2.7 + 0.005_838 * v2) + 87.9) / 256.0;
        assert!((k - expect).abs() < 0.3, "{k} vs {expect}");
    }
}
