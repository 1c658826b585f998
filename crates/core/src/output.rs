//! What one controller step returns: the assist torque, the step's health, and every intermediate
//! signal of the three modules, for logging and calibration.

use crate::fault::InputFault;
use crate::limiter::LimitDirection;
use crate::Style;

/// Health of the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Normal control.
    Ok,
    /// Normal control, but the output limiter clipped the command.
    Limited,
    /// An input (or internal signal) was bad this step; the output is ramping to zero.
    Fault(InputFault),
    /// Inputs are valid again, waiting out the recovery time; the output keeps ramping to zero.
    Recovering,
}

/// Everything one step computed. All torques are at the column, Nm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutput {
    /// Assist torque command at the column, Nm (after the limiter).
    pub assist_torque_nm: f64,
    /// Health.
    pub status: Status,
    /// Simulated friction torque, Nm.
    pub friction_torque_nm: f64,
    /// Simulated damping torque, Nm.
    pub damping_torque_nm: f64,
    /// Simulated inertia torque, Nm.
    pub inertia_torque_nm: f64,
    /// Estimated hand torque = torsion-bar torque + wheel inertia x acceleration + wheel damping x
    /// rate, Nm.
    pub hand_torque_nm: f64,
    /// Driver's intended torque = hand torque - the three simulated hysteresis torques, Nm.
    pub intended_torque_nm: f64,
    /// Actual steering motion intensity, m/s^2 (see [`crate::intensity`]).
    pub intensity_mps2: f64,
    /// Target intensity: the (blended) feel map through the virtual-wheel dynamics, m/s^2.
    pub target_intensity_mps2: f64,
    /// The (blended) feel map's static output, m/s^2.
    pub map_intensity_mps2: f64,
    /// Nominal intensity after the vehicle loop, m/s^2.
    pub nominal_intensity_mps2: f64,
    /// Vehicle loop feedthrough term, m/s^2.
    pub vehicle_ff_mps2: f64,
    /// Vehicle loop P term, m/s^2.
    pub vehicle_p_mps2: f64,
    /// Vehicle loop I term, m/s^2.
    pub vehicle_i_mps2: f64,
    /// Vehicle loop D term, m/s^2.
    pub vehicle_d_mps2: f64,
    /// Grip factor of the vehicle loop's anti-windup, 0 (saturated tire) ..1.
    pub grip_factor: f64,
    /// Weight of the conventional assist in the output, 0..1: the grip-limit handover
    /// ([`crate::grip_limit`]); 0 is the personalized law alone.
    pub conventional_weight: f64,
    /// Target steering-wheel angle from the inverse chassis map, rad.
    pub target_steering_wheel_angle_rad: f64,
    /// Position reference after return-to-center and the reference rate limit, rad.
    pub position_reference_rad: f64,
    /// Measured position the position loop feeds back, rad.
    pub measured_position_rad: f64,
    /// Nominal position from the tracker, rad.
    pub nominal_position_rad: f64,
    /// Position loop feedthrough term, rad.
    pub position_ff_rad: f64,
    /// Position loop P term, rad.
    pub position_p_rad: f64,
    /// Position loop I term, rad.
    pub position_i_rad: f64,
    /// Position loop D term, rad.
    pub position_d_rad: f64,
    /// Steady hold torque of the reference (inverse steering map), Nm.
    pub hold_torque_nm: f64,
    /// Feedback torque k_fb (nominal - reference), Nm.
    pub feedback_torque_nm: f64,
    /// Assist command before the limiter, Nm.
    pub assist_command_nm: f64,
    /// Which way the limiter clipped.
    pub limited: LimitDirection,
    /// Return-to-center is (at least partly) active.
    pub return_to_center_active: bool,
    /// Return-to-center activation 0..1.
    pub return_to_center_activation: f64,
    /// Return-to-center desired position, rad.
    pub return_to_center_desired_angle_rad: f64,
    /// Return-to-center target return velocity, rad/s.
    pub return_to_center_rate_radps: f64,
    /// Return-to-center compensation torque: the static torque its reference shift adds, Nm.
    pub return_to_center_torque_nm: f64,
    /// Style with the largest blend weight.
    pub active_style: Style,
    /// Blend weight of the requested style, 0..1 (1 = fully on its map).
    pub style_blend_weight: f64,
}

impl StepOutput {
    pub(crate) fn safe(assist_torque_nm: f64, status: Status, style: Style) -> Self {
        Self {
            assist_torque_nm,
            status,
            friction_torque_nm: 0.0,
            damping_torque_nm: 0.0,
            inertia_torque_nm: 0.0,
            hand_torque_nm: 0.0,
            intended_torque_nm: 0.0,
            intensity_mps2: 0.0,
            target_intensity_mps2: 0.0,
            map_intensity_mps2: 0.0,
            nominal_intensity_mps2: 0.0,
            vehicle_ff_mps2: 0.0,
            vehicle_p_mps2: 0.0,
            vehicle_i_mps2: 0.0,
            vehicle_d_mps2: 0.0,
            grip_factor: 1.0,
            conventional_weight: 0.0,
            target_steering_wheel_angle_rad: 0.0,
            position_reference_rad: 0.0,
            measured_position_rad: 0.0,
            nominal_position_rad: 0.0,
            position_ff_rad: 0.0,
            position_p_rad: 0.0,
            position_i_rad: 0.0,
            position_d_rad: 0.0,
            hold_torque_nm: 0.0,
            feedback_torque_nm: 0.0,
            assist_command_nm: 0.0,
            limited: LimitDirection::None,
            return_to_center_active: false,
            return_to_center_activation: 0.0,
            return_to_center_desired_angle_rad: 0.0,
            return_to_center_rate_radps: 0.0,
            return_to_center_torque_nm: 0.0,
            active_style: style,
            style_blend_weight: 0.0,
        }
    }
}
