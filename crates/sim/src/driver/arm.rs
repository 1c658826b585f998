//! How the path-following driver's arms turn the intended steering-wheel angle into rim torque.
//!
//! Two laws, chosen by [`ArmModel`]:
//! - [`ArmModel::Servo`] (the old arm, kept so earlier figures can be reproduced): a fixed
//!   stiffness and damping to the commanded angle plus a feedforward of the felt torsion-bar
//!   torque, `T = K (phi_cmd - theta) + C (dphi_cmd - omega) + g_ff T_felt`. The feedforward
//!   cancels most of the steering torque, so the wheel goes where the driver means whatever the
//!   assist: an angle servo.
//! - [`ArmModel::Impedance`] (the torque-aware arm): the arm is a spring and damper about the
//!   intended angle, `T = K(g) (phi_cmd - theta) + C(g) (dphi_cmd - omega)`, with no
//!   feedforward. The wheel torque the hands feel deflects the arm: in a steady turn the wheel
//!   lags the intention by `T_tb / K`, and only the visual loop (the path error it causes) makes
//!   up for it. Heavier steering therefore changes the path, and the torque the driver gives is
//!   whatever the column asks. The stiffness rises with the grip `g` (relaxed 0, firm 1):
//!   drivers co-contract opposing arm muscles and so stiffen the arms when the task demands it
//!   (Pick & Cole 2006, Vehicle System Dynamics 44 sup. 1, "Neuromuscular dynamics in the
//!   driver-vehicle system"; Pick & Cole 2008, J. Dyn. Sys. Meas. Control 130(3) 031004). Here
//!   the demand is the felt lateral acceleration against the driver's own tolerance and the
//!   perceived body slip (a car sliding on a low-grip road).

use super::style_params::StyleParams;
use serde::Serialize;

/// Which arm law the path-following driver uses.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub enum ArmModel {
    /// Stiffness, damping and felt-torque feedforward: an angle servo (the earlier model).
    Servo,
    /// Grip-dependent stiffness and damping about the intended angle, no feedforward (the
    /// default: the torque-aware driver).
    #[default]
    Impedance,
}

impl ArmModel {
    /// Name used on the command line and in logs.
    pub fn name(self) -> &'static str {
        match self {
            ArmModel::Servo => "servo",
            ArmModel::Impedance => "impedance",
        }
    }
}

/// What sets the impedance arm's grip (fixed, not style-dependent).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GripConfig {
    /// Arm damping over arm stiffness (the arm's own time constant), in both grips. Assumed:
    /// 0.075 s is the 3 Nm s/rad over 40 Nm/rad of the servo arm.
    pub damping_time_s: f64,
    /// Time constant with which the grip follows the demand (co-contraction builds up over
    /// some 0.1-0.3 s; assumed 0.2 s).
    pub lag_s: f64,
    /// Perceived body slip angle at which the grip is fully firm (assumed 3 deg: a car drifting
    /// this much is sliding).
    pub full_slip_rad: f64,
}

impl Default for GripConfig {
    /// The assumed values above.
    fn default() -> Self {
        GripConfig {
            damping_time_s: 0.075,
            lag_s: 0.2,
            full_slip_rad: 3f64.to_radians(),
        }
    }
}

/// Grip demand in [0, 1] from the felt lateral acceleration (against the driver's tolerance)
/// and the perceived body slip.
pub fn grip_demand(
    lateral_accel_mps2: f64,
    slip_rad: f64,
    style: &StyleParams,
    config: &GripConfig,
) -> f64 {
    let by_accel = lateral_accel_mps2.abs() / style.lateral_accel_tolerance_mps2.max(0.1);
    let by_slip = slip_rad.abs() / config.full_slip_rad.max(1e-6);
    by_accel.max(by_slip).clamp(0.0, 1.0)
}

/// Impedance arm torque: stiffness and damping at grip `grip` (0 relaxed, 1 firm) about the
/// commanded angle and rate.
pub fn impedance_torque_nm(
    angle_error_rad: f64,
    rate_error_radps: f64,
    grip: f64,
    style: &StyleParams,
    config: &GripConfig,
) -> f64 {
    let k = arm_stiffness_nm_per_rad(grip, style);
    k * (angle_error_rad + config.damping_time_s * rate_error_radps)
}

/// Arm stiffness at `grip`, between the style's relaxed and firm values.
pub fn arm_stiffness_nm_per_rad(grip: f64, style: &StyleParams) -> f64 {
    let g = grip.clamp(0.0, 1.0);
    style.arm_stiffness_relaxed_nm_per_rad
        + g * (style.arm_stiffness_firm_nm_per_rad - style.arm_stiffness_relaxed_nm_per_rad)
}

#[cfg(test)]
mod tests {
    use super::*;
    use steerfeel_core::Style;

    #[test]
    fn torque_is_stiffness_times_deflection_with_no_feedforward_term() {
        let s = StyleParams::typical(Style::Normal);
        let c = GripConfig::default();
        // On target: no torque, whatever the grip (nothing fed forward).
        assert_eq!(impedance_torque_nm(0.0, 0.0, 0.0, &s, &c), 0.0);
        assert_eq!(impedance_torque_nm(0.0, 0.0, 1.0, &s, &c), 0.0);
        let t = impedance_torque_nm(0.1, 0.0, 0.0, &s, &c);
        assert!((t - 0.1 * s.arm_stiffness_relaxed_nm_per_rad).abs() < 1e-12);
        let t = impedance_torque_nm(0.1, 0.0, 1.0, &s, &c);
        assert!((t - 0.1 * s.arm_stiffness_firm_nm_per_rad).abs() < 1e-12);
    }

    #[test]
    fn grip_firms_with_lateral_demand_and_slip() {
        let s = StyleParams::typical(Style::Normal);
        let c = GripConfig::default();
        assert_eq!(grip_demand(0.0, 0.0, &s, &c), 0.0);
        let half = grip_demand(0.5 * s.lateral_accel_tolerance_mps2, 0.0, &s, &c);
        assert!((half - 0.5).abs() < 1e-12);
        assert_eq!(grip_demand(0.0, -c.full_slip_rad, &s, &c), 1.0);
        assert_eq!(grip_demand(20.0, 0.0, &s, &c), 1.0);
    }
}
