//! Input plausibility: every input must be finite and inside [`InputLimits`]. The first failure is
//! reported by field and kind, and the step then enters its safe ramp-down.

use crate::error::CalibrationError;
use crate::input::StepInput;
use crate::validate::{check_fields, Fields};

/// Plausibility limits of the inputs; outside them the step faults.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct InputLimits {
    /// Largest |torsion-bar torque|, Nm (sensor range).
    pub max_torque_nm: f64,
    /// Largest |steering-wheel angle| and |column angle|, rad.
    pub max_angle_rad: f64,
    /// Largest |steering-wheel rate|, rad/s.
    pub max_rate_radps: f64,
    /// Largest |speed|, m/s (reverse counts by magnitude).
    pub max_speed_mps: f64,
    /// Largest |lateral acceleration|, m/s^2.
    pub max_lateral_accel_mps2: f64,
    /// Largest |yaw rate|, rad/s.
    pub max_yaw_rate_radps: f64,
    /// Time all inputs must stay valid before control resumes after a fault, s.
    pub recovery_time_s: f64,
}

impl Default for InputLimits {
    fn default() -> Self {
        Self {
            max_torque_nm: 40.0,
            max_angle_rad: 12.0,
            max_rate_radps: 40.0,
            max_speed_mps: 90.0,
            max_lateral_accel_mps2: 30.0,
            max_yaw_rate_radps: 5.0,
            recovery_time_s: 0.1,
        }
    }
}

impl InputLimits {
    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        check_fields!(f, self,
            positive: max_torque_nm, max_angle_rad, max_rate_radps, max_speed_mps,
                max_lateral_accel_mps2, max_yaw_rate_radps;
            non_negative: recovery_time_s;
        );
        Ok(())
    }
}

/// Which input was bad.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum InputField {
    /// `torsion_bar_torque_nm`.
    TorsionBarTorque,
    /// `steering_wheel_angle_rad`.
    SteeringWheelAngle,
    /// `steering_wheel_rate_radps`.
    SteeringWheelRate,
    /// `speed_mps`.
    Speed,
    /// `lateral_accel_mps2`.
    LateralAccel,
    /// `yaw_rate_radps`.
    YawRate,
    /// Not an input: an internal signal went non-finite (a defect; reported, never propagated).
    Internal,
    /// `column_angle_rad`.
    ColumnAngle,
}

/// How it was bad.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FaultKind {
    /// NaN or infinite.
    NonFinite,
    /// Outside the plausibility limits.
    OutOfRange,
}

/// One detected input fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct InputFault {
    /// The input.
    pub field: InputField,
    /// The kind.
    pub kind: FaultKind,
}

/// Checks one value.
fn check(value: f64, max_abs: f64, field: InputField) -> Result<(), InputFault> {
    if !value.is_finite() {
        Err(InputFault {
            field,
            kind: FaultKind::NonFinite,
        })
    } else if libm::fabs(value) > max_abs {
        Err(InputFault {
            field,
            kind: FaultKind::OutOfRange,
        })
    } else {
        Ok(())
    }
}

/// Checks all inputs, in the order of [`crate::StepInput`]'s fields.
pub fn check_input(limits: &InputLimits, input: &StepInput) -> Result<(), InputFault> {
    check(
        input.torsion_bar_torque_nm,
        limits.max_torque_nm,
        InputField::TorsionBarTorque,
    )?;
    check(
        input.steering_wheel_angle_rad,
        limits.max_angle_rad,
        InputField::SteeringWheelAngle,
    )?;
    check(
        input.steering_wheel_rate_radps,
        limits.max_rate_radps,
        InputField::SteeringWheelRate,
    )?;
    check(
        input.column_angle_rad,
        limits.max_angle_rad,
        InputField::ColumnAngle,
    )?;
    check(input.speed_mps, limits.max_speed_mps, InputField::Speed)?;
    check(
        input.lateral_accel_mps2,
        limits.max_lateral_accel_mps2,
        InputField::LateralAccel,
    )?;
    check(
        input.yaw_rate_radps,
        limits.max_yaw_rate_radps,
        InputField::YawRate,
    )?;
    Ok(())
}
