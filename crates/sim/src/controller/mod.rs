//! The ECU seam: what an EPS controller reads and returns each 1 ms step, and the controllers the
//! simulator can run (the conventional baseline here; the personalized one wraps `steerfeel-core`).

pub mod baseline;
pub mod personalized;
pub mod personalized_mpc;
pub mod recognizing;
pub mod timed;

pub use baseline::{BaselineConfig, BaselineController};
pub use personalized::PersonalizedController;
pub use personalized_mpc::PersonalizedMpcController;
pub use recognizing::RecognizingController;

/// The ECU's sensor inputs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EcuSensors {
    /// Torsion-bar torque, positive left.
    pub torsion_bar_torque_nm: f64,
    /// Steering-wheel angle, positive left.
    pub steering_wheel_angle_rad: f64,
    /// Steering-wheel rate.
    pub steering_wheel_rate_radps: f64,
    /// Column angle from the assist motor's position sensor, referred to the steering wheel.
    pub column_angle_rad: f64,
    /// Vehicle speed.
    pub speed_mps: f64,
    /// Lateral acceleration.
    pub lateral_accel_mps2: f64,
    /// Yaw rate.
    pub yaw_rate_radps: f64,
}

/// Signals a feel controller exposes for logging; NaN where a controller has no such signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeelSignals {
    /// Target steering motion intensity.
    pub target_intensity_mps2: f64,
    /// Actual steering motion intensity.
    pub intensity_mps2: f64,
    /// Intended torque (measured minus simulated hysteresis).
    pub intended_torque_nm: f64,
    /// Target steering-wheel angle.
    pub target_steering_wheel_angle_rad: f64,
}

impl FeelSignals {
    /// No feel signals (a conventional controller).
    pub const NONE: FeelSignals = FeelSignals {
        target_intensity_mps2: f64::NAN,
        intensity_mps2: f64::NAN,
        intended_torque_nm: f64::NAN,
        target_steering_wheel_angle_rad: f64::NAN,
    };
}

/// What a controller returns each step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EcuOutput {
    /// Assist torque command at the column.
    pub assist_torque_nm: f64,
    /// Feel signals, for logging.
    pub signals: FeelSignals,
}

/// An EPS controller running at a fixed rate.
pub trait EpsController {
    /// Short name for logs and reports.
    fn name(&self) -> &str;
    /// One step.
    fn step(&mut self, sensors: &EcuSensors) -> EcuOutput;
    /// The calibration whose feel maps this controller aims at, and the style it aims at now;
    /// `None` for a controller without a target feel (the baseline).
    fn target_feel(&self) -> Option<(&steerfeel_core::Calibration, steerfeel_core::Style)> {
        None
    }
}

/// No assist at all (an unassisted rack), for physics checks.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoAssist;

impl EpsController for NoAssist {
    fn name(&self) -> &str {
        "none"
    }
    fn step(&mut self, _sensors: &EcuSensors) -> EcuOutput {
        EcuOutput {
            assist_torque_nm: 0.0,
            signals: FeelSignals::NONE,
        }
    }
}

/// Linear interpolation in a breakpoint table, clamped at both ends.
pub fn interp(breakpoints: &[f64], values: &[f64], x: f64) -> f64 {
    let n = breakpoints.len().min(values.len());
    if n == 0 {
        return 0.0;
    }
    if x.is_nan() || x <= breakpoints[0] {
        return values[0];
    }
    for i in 1..n {
        if x <= breakpoints[i] {
            let t = (x - breakpoints[i - 1]) / (breakpoints[i] - breakpoints[i - 1]);
            return values[i - 1] + t * (values[i] - values[i - 1]);
        }
    }
    values[n - 1]
}
