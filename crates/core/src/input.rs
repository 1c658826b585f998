//! What the controller reads each step: the ECU's 1 kHz sensor signals and the requested style.

use crate::Style;

/// Sensor inputs of one step (the ECU's 1 kHz signals) and the requested style.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInput {
    /// Torsion-bar torque, Nm, positive = the driver turns left.
    pub torsion_bar_torque_nm: f64,
    /// Steering-wheel angle, rad, positive = left.
    pub steering_wheel_angle_rad: f64,
    /// Steering-wheel rate, rad/s.
    pub steering_wheel_rate_radps: f64,
    /// Column angle from the assist motor's position sensor, referred to the steering wheel (motor
    /// angle over the gear ratio), rad, positive = left, zero where the steering-wheel angle is
    /// zero with no torsion-bar twist. The position loop closes on it.
    pub column_angle_rad: f64,
    /// Vehicle speed, m/s.
    pub speed_mps: f64,
    /// Lateral acceleration, m/s^2, positive = left.
    pub lateral_accel_mps2: f64,
    /// Yaw rate, rad/s, positive = left.
    pub yaw_rate_radps: f64,
    /// Requested style (from the recognizer or the user); changes are blended over time.
    pub style: Style,
}
