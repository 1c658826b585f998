//! The `#[repr(C)]` types of the C ABI: status codes, the step's input and output, and the
//! enumerations they carry. Every field name carries its unit.

use core::ffi::CStr;
use steerfeel_core::{FaultKind, InputField, Status, StepOutput, Style};

/// What a call returned. `STEERFEEL_STATUS_OK` and `STEERFEEL_STATUS_INPUT_FAULT` are the only codes
/// with which `steerfeel_controller_step` wrote its output; every other code changed nothing.
/// `steerfeel_last_error()` gives the text of the last non-OK status on the calling thread.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SteerfeelStatus {
    /// Success.
    Ok = 0,
    /// The step ran and its output is valid, but an input was non-finite or implausible: the
    /// controller is in its fault mode and the assist command ramps to zero at
    /// `limits.fault_ramp_nm_per_s`. The output's `fault_input` and `fault_kind` say which and how.
    InputFault = 1,
    /// A required pointer argument was null.
    NullPointer = 2,
    /// The controller handle is not one this library created, or it was already freed.
    InvalidHandle = 3,
    /// A string argument is not valid UTF-8.
    InvalidUtf8 = 4,
    /// The calibration TOML text could not be parsed (syntax, unknown or missing key).
    CalibrationParse = 5,
    /// The calibration parsed but failed validation; the error text names the field.
    CalibrationInvalid = 6,
    /// The vehicle preset name is unknown.
    UnknownVehicle = 7,
    /// The style code is not a `SteerfeelStyle`.
    InvalidStyle = 8,
    /// An internal error was caught at the boundary (a defect; please report it).
    Internal = 9,
}

impl SteerfeelStatus {
    /// Every status, in code order.
    pub const ALL: [SteerfeelStatus; 10] = [
        Self::Ok,
        Self::InputFault,
        Self::NullPointer,
        Self::InvalidHandle,
        Self::InvalidUtf8,
        Self::CalibrationParse,
        Self::CalibrationInvalid,
        Self::UnknownVehicle,
        Self::InvalidStyle,
        Self::Internal,
    ];

    /// The status with code `code`, if any.
    pub fn from_code(code: u32) -> Option<Self> {
        Self::ALL.into_iter().find(|s| *s as u32 == code)
    }

    /// A short fixed description.
    pub const fn description(self) -> &'static CStr {
        match self {
            Self::Ok => c"ok",
            Self::InputFault => c"input fault: the output is ramping to zero",
            Self::NullPointer => c"null pointer argument",
            Self::InvalidHandle => c"invalid or freed controller handle",
            Self::InvalidUtf8 => c"string argument is not valid UTF-8",
            Self::CalibrationParse => c"calibration TOML could not be parsed",
            Self::CalibrationInvalid => c"calibration failed validation",
            Self::UnknownVehicle => c"unknown vehicle preset",
            Self::InvalidStyle => c"invalid style code",
            Self::Internal => c"internal error caught at the library boundary",
        }
    }
}

/// A driving style. The codes are core's `Style` indices.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SteerfeelStyle {
    /// Fast, high lateral acceleration, brisk steering.
    Aggressive = 0,
    /// The middle of the population.
    Normal = 1,
    /// Slow, gentle steering.
    Conservative = 2,
}

impl From<Style> for SteerfeelStyle {
    fn from(s: Style) -> Self {
        match s {
            Style::Aggressive => Self::Aggressive,
            Style::Normal => Self::Normal,
            Style::Conservative => Self::Conservative,
        }
    }
}

/// The health of one step (core's `Status`).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SteerfeelControllerStatus {
    /// Normal control.
    Ok = 0,
    /// Normal control, but the output limiter clipped the command.
    Limited = 1,
    /// An input was bad this step; the output is ramping to zero.
    Fault = 2,
    /// Inputs are valid again; waiting out the recovery time, the output keeps ramping to zero.
    Recovering = 3,
}

/// Which input faulted (core's `InputField`), or none.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SteerfeelFaultInput {
    /// No fault this step.
    None = 0,
    /// `torsion_bar_torque_nm`.
    TorsionBarTorque = 1,
    /// `steering_wheel_angle_rad`.
    SteeringWheelAngle = 2,
    /// `steering_wheel_rate_radps`.
    SteeringWheelRate = 3,
    /// `speed_mps`.
    Speed = 4,
    /// `lateral_accel_mps2`.
    LateralAccel = 5,
    /// `yaw_rate_radps`.
    YawRate = 6,
    /// Not an input: an internal signal went non-finite (reported, never propagated).
    Internal = 7,
    /// `column_angle_rad`.
    ColumnAngle = 8,
}

impl SteerfeelFaultInput {
    /// The input's field name in `SteerfeelInput` (and the simulator's `ecu_` column without the
    /// prefix).
    pub const fn field_name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::TorsionBarTorque => "torsion_bar_torque_nm",
            Self::SteeringWheelAngle => "steering_wheel_angle_rad",
            Self::SteeringWheelRate => "steering_wheel_rate_radps",
            Self::Speed => "speed_mps",
            Self::LateralAccel => "lateral_accel_mps2",
            Self::YawRate => "yaw_rate_radps",
            Self::Internal => "internal signal",
            Self::ColumnAngle => "column_angle_rad",
        }
    }
}

impl From<InputField> for SteerfeelFaultInput {
    fn from(f: InputField) -> Self {
        match f {
            InputField::TorsionBarTorque => Self::TorsionBarTorque,
            InputField::SteeringWheelAngle => Self::SteeringWheelAngle,
            InputField::SteeringWheelRate => Self::SteeringWheelRate,
            InputField::Speed => Self::Speed,
            InputField::LateralAccel => Self::LateralAccel,
            InputField::YawRate => Self::YawRate,
            InputField::Internal => Self::Internal,
            InputField::ColumnAngle => Self::ColumnAngle,
        }
    }
}

/// How the input faulted (core's `FaultKind`), or none.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SteerfeelFaultKind {
    /// No fault this step.
    None = 0,
    /// NaN or infinite.
    NonFinite = 1,
    /// Outside the calibration's `input_limits`.
    OutOfRange = 2,
}

/// The sensor inputs of one 1 ms step (core's `StepInput`) and the requested style. The names are
/// the simulator's `ecu_` CSV columns without the prefix.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteerfeelInput {
    /// Torsion-bar torque, Nm, positive = the driver turns left.
    pub torsion_bar_torque_nm: f64,
    /// Steering-wheel angle, rad, positive = left.
    pub steering_wheel_angle_rad: f64,
    /// Steering-wheel rate, rad/s.
    pub steering_wheel_rate_radps: f64,
    /// Column angle from the assist motor's position sensor, referred to the steering wheel
    /// (motor angle over the gear ratio), rad, positive = left; the position loop closes on it.
    pub column_angle_rad: f64,
    /// Vehicle speed, m/s.
    pub speed_mps: f64,
    /// Lateral acceleration, m/s^2, positive = left.
    pub lateral_accel_mps2: f64,
    /// Yaw rate, rad/s, positive = left.
    pub yaw_rate_radps: f64,
    /// Requested style, a `SteerfeelStyle` code; a change is blended over the calibration's
    /// `feel.blend_time_s`. Any other value is refused with `STEERFEEL_STATUS_INVALID_STYLE`.
    pub style: u32,
}

/// What one step computed: the assist command and the intermediate signals a calibrator reads.
/// All torques are at the column.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteerfeelOutput {
    /// The assist torque command, Nm: after the output limiter, what goes to the motor (the
    /// simulator's `assist_command_nm` column; core's `assist_torque_nm`).
    pub assist_command_nm: f64,
    /// The command before the output limiter, Nm (core's `assist_command_nm`).
    pub unlimited_assist_command_nm: f64,
    /// Estimated hand torque, Nm.
    pub hand_torque_nm: f64,
    /// Driver's intended torque = hand torque - simulated hysteresis, Nm.
    pub intended_torque_nm: f64,
    /// Measured steering motion intensity, m/s^2.
    pub intensity_mps2: f64,
    /// Target intensity from the (blended) feel map through the virtual wheel, m/s^2.
    pub target_intensity_mps2: f64,
    /// Target steering-wheel angle from the inverse chassis map, rad.
    pub target_steering_wheel_angle_rad: f64,
    /// Position reference after return-to-center, rad.
    pub position_reference_rad: f64,
    /// Blend weight of the requested style, 0..1 (1 = fully on its map).
    pub style_blend_weight: f64,
    /// Health of the step.
    pub status: SteerfeelControllerStatus,
    /// Which input faulted (`STEERFEEL_FAULT_INPUT_NONE` unless `status` is `FAULT`).
    pub fault_input: SteerfeelFaultInput,
    /// How it faulted (`STEERFEEL_FAULT_KIND_NONE` unless `status` is `FAULT`).
    pub fault_kind: SteerfeelFaultKind,
    /// The style with the largest blend weight.
    pub active_style: SteerfeelStyle,
}

impl From<&StepOutput> for SteerfeelOutput {
    fn from(o: &StepOutput) -> Self {
        let (status, fault_input, fault_kind) = match o.status {
            Status::Ok => (
                SteerfeelControllerStatus::Ok,
                SteerfeelFaultInput::None,
                SteerfeelFaultKind::None,
            ),
            Status::Limited => (
                SteerfeelControllerStatus::Limited,
                SteerfeelFaultInput::None,
                SteerfeelFaultKind::None,
            ),
            Status::Recovering => (
                SteerfeelControllerStatus::Recovering,
                SteerfeelFaultInput::None,
                SteerfeelFaultKind::None,
            ),
            Status::Fault(f) => (
                SteerfeelControllerStatus::Fault,
                f.field.into(),
                match f.kind {
                    FaultKind::NonFinite => SteerfeelFaultKind::NonFinite,
                    FaultKind::OutOfRange => SteerfeelFaultKind::OutOfRange,
                },
            ),
        };
        Self {
            assist_command_nm: o.assist_torque_nm,
            unlimited_assist_command_nm: o.assist_command_nm,
            hand_torque_nm: o.hand_torque_nm,
            intended_torque_nm: o.intended_torque_nm,
            intensity_mps2: o.intensity_mps2,
            target_intensity_mps2: o.target_intensity_mps2,
            target_steering_wheel_angle_rad: o.target_steering_wheel_angle_rad,
            position_reference_rad: o.position_reference_rad,
            style_blend_weight: o.style_blend_weight,
            status,
            fault_input,
            fault_kind,
            active_style: o.active_style.into(),
        }
    }
}
