//! The safe Rust layer under the C ABI: a controller built from a calibration TOML text or a
//! vehicle preset, stepped with [`SteerfeelInput`], returning [`SteerfeelOutput`]. The C functions
//! in [`crate::abi`] only translate pointers and errors around it.

use crate::types::{SteerfeelInput, SteerfeelOutput, SteerfeelStatus};
use core::fmt;
use steerfeel_core::{
    step, Calibration, CalibrationError, ControllerConfig, ControllerState, StepInput, Style,
};
use steerfeel_sim::controller::personalized::core_vehicle_parameters;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::vehicle::params::PRESET_NAMES;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

/// The controller period, s: the library steps at 1 kHz.
pub const PERIOD_S: f64 = crate::abi::STEERFEEL_PERIOD_S;

/// Why a call failed.
#[derive(Debug, Clone, PartialEq)]
pub enum FfiError {
    /// A required pointer argument was null; names the argument.
    NullPointer(&'static str),
    /// The handle is not a live controller of this library.
    InvalidHandle,
    /// A string argument is not UTF-8; names the argument.
    InvalidUtf8(&'static str),
    /// The calibration TOML did not parse; the parser's message.
    CalibrationParse(String),
    /// The calibration failed validation.
    CalibrationInvalid(CalibrationError),
    /// No vehicle preset has this name.
    UnknownVehicle(String),
    /// The style code is not a style.
    InvalidStyle(u32),
    /// A panic was caught at the boundary; its message.
    Internal(String),
}

impl FfiError {
    /// The C status code of this error.
    pub fn status(&self) -> SteerfeelStatus {
        match self {
            Self::NullPointer(_) => SteerfeelStatus::NullPointer,
            Self::InvalidHandle => SteerfeelStatus::InvalidHandle,
            Self::InvalidUtf8(_) => SteerfeelStatus::InvalidUtf8,
            Self::CalibrationParse(_) => SteerfeelStatus::CalibrationParse,
            Self::CalibrationInvalid(_) => SteerfeelStatus::CalibrationInvalid,
            Self::UnknownVehicle(_) => SteerfeelStatus::UnknownVehicle,
            Self::InvalidStyle(_) => SteerfeelStatus::InvalidStyle,
            Self::Internal(_) => SteerfeelStatus::Internal,
        }
    }
}

impl fmt::Display for FfiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NullPointer(arg) => write!(f, "argument `{arg}` is a null pointer"),
            Self::InvalidHandle => f.write_str(
                "the controller handle is not one this library created, or it was already freed",
            ),
            Self::InvalidUtf8(arg) => write!(f, "argument `{arg}` is not valid UTF-8"),
            Self::CalibrationParse(msg) => write!(f, "calibration TOML: {msg}"),
            Self::CalibrationInvalid(e) => write!(f, "{e}"),
            Self::UnknownVehicle(name) => write!(
                f,
                "unknown vehicle preset `{name}` (presets: {})",
                PRESET_NAMES.join(", ")
            ),
            Self::InvalidStyle(code) => write!(
                f,
                "style code {code} is not a style (0 aggressive, 1 normal, 2 conservative)"
            ),
            Self::Internal(msg) => write!(f, "internal error caught at the boundary: {msg}"),
        }
    }
}

impl std::error::Error for FfiError {}

/// The style with code `code` (a `SteerfeelStyle` value).
pub fn style_from_code(code: u32) -> Result<Style, FfiError> {
    usize::try_from(code)
        .ok()
        .and_then(Style::from_index)
        .ok_or(FfiError::InvalidStyle(code))
}

/// Parses and validates a calibration TOML text (every section and key, as
/// `steerfeel vehicle calibration` writes it).
pub fn calibration_from_toml(text: &str) -> Result<Calibration, FfiError> {
    let cal: Calibration = toml::from_str(text)
        .map_err(|e| FfiError::CalibrationParse(e.to_string().trim().replace('\n', " ")))?;
    cal.validate().map_err(FfiError::CalibrationInvalid)?;
    Ok(cal)
}

/// The default calibration of a vehicle preset (`paper`, `paper-as-printed`, `rav4-2017`): computed
/// from its parameters with the default column EPS, as `simulate --vehicle NAME` does.
pub fn calibration_for_vehicle(name: &str) -> Result<Calibration, FfiError> {
    let vehicle =
        VehicleParams::preset(name).ok_or_else(|| FfiError::UnknownVehicle(name.to_string()))?;
    let plant = PlantConfig {
        vehicle,
        eps: EpsParams::default(),
        road: RoadSurface { mu: 1.0 },
    };
    let cal = Calibration::for_vehicle(&core_vehicle_parameters(&plant));
    cal.validate().map_err(FfiError::CalibrationInvalid)?;
    Ok(cal)
}

/// One controller: a validated configuration at 1 kHz and its state.
#[derive(Debug, Clone)]
pub struct Controller {
    config: ControllerConfig,
    state: ControllerState,
    initial_style: Style,
}

impl Controller {
    /// A controller on `calibration`, starting fully on `style`'s map.
    pub fn new(calibration: &Calibration, style: Style) -> Result<Self, FfiError> {
        let config =
            ControllerConfig::new(calibration, PERIOD_S).map_err(FfiError::CalibrationInvalid)?;
        Ok(Self {
            state: ControllerState::with_style(&config, style),
            config,
            initial_style: style,
        })
    }

    /// One 1 ms step. An invalid style code is refused and changes nothing; a bad sensor value is
    /// not an error here: the core faults (`status` `Fault`) and ramps its output to zero.
    pub fn step(&mut self, input: &SteerfeelInput) -> Result<SteerfeelOutput, FfiError> {
        let style = style_from_code(input.style)?;
        let out = step(
            &self.config,
            &mut self.state,
            &StepInput {
                torsion_bar_torque_nm: input.torsion_bar_torque_nm,
                steering_wheel_angle_rad: input.steering_wheel_angle_rad,
                steering_wheel_rate_radps: input.steering_wheel_rate_radps,
                column_angle_rad: input.column_angle_rad,
                speed_mps: input.speed_mps,
                lateral_accel_mps2: input.lateral_accel_mps2,
                yaw_rate_radps: input.yaw_rate_radps,
                style,
            },
        );
        Ok(SteerfeelOutput::from(&out))
    }

    /// Back to the state right after creation (fresh, fully on the creation style's map).
    pub fn reset(&mut self) {
        self.state = ControllerState::with_style(&self.config, self.initial_style);
    }

    /// The validated calibration.
    pub fn calibration(&self) -> &Calibration {
        self.config.calibration()
    }
}
