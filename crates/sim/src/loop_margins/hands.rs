//! What holds the steering wheel while the EPS loop is measured: nothing, a relaxed or a firm
//! human grip, or the steering robot's servo. Each holds the wheel at one angle.

use crate::driver::{
    AngleProfile, Driver, DriverCommand, DriverObservation, GripConfig, HandsOff, ServoGains,
    SteeringRobot, StyleParams,
};
use serde::Serialize;

/// The hand impedance on the rim, from none to the robot's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum HandCondition {
    /// Hands off: no torque on the rim.
    Off,
    /// A relaxed grip: the style's relaxed arm stiffness (`arm_stiffness_relaxed_nm_per_rad`)
    /// with the impedance arm's damping time (`GripConfig::damping_time_s`).
    Relaxed,
    /// A firm grip, muscles co-contracted: the style's firm arm stiffness, same damping time.
    Firm,
    /// The steering robot's angle servo (`ServoGains::default()`: 1 000 Nm/rad, PID).
    Robot,
}

impl HandCondition {
    /// Every condition, softest first.
    pub const ALL: [HandCondition; 4] = [
        HandCondition::Off,
        HandCondition::Relaxed,
        HandCondition::Firm,
        HandCondition::Robot,
    ];

    /// Name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            HandCondition::Off => "off",
            HandCondition::Relaxed => "relaxed",
            HandCondition::Firm => "firm",
            HandCondition::Robot => "robot",
        }
    }

    /// The driver that holds the wheel at `angle_rad` with this impedance; `style` gives the arm
    /// stiffness of the human grips.
    pub fn driver(self, angle_rad: f64, style: &StyleParams) -> Box<dyn Driver> {
        let damping_time_s = GripConfig::default().damping_time_s;
        match self {
            HandCondition::Off => Box::new(HandsOff),
            HandCondition::Relaxed => Box::new(HandHold::new(
                style.arm_stiffness_relaxed_nm_per_rad,
                damping_time_s * style.arm_stiffness_relaxed_nm_per_rad,
                angle_rad,
            )),
            HandCondition::Firm => Box::new(HandHold::new(
                style.arm_stiffness_firm_nm_per_rad,
                damping_time_s * style.arm_stiffness_firm_nm_per_rad,
                angle_rad,
            )),
            HandCondition::Robot => Box::new(SteeringRobot::new(
                AngleProfile {
                    start_time_s: 0.0,
                    start_angle_rad: angle_rad,
                    segments: Vec::new(),
                },
                ServoGains::default(),
                None,
            )),
        }
    }
}

/// A spring and damper from the rim to a fixed angle: `T = -K (theta - theta_0) - C omega`. No
/// vision, no path: the arm alone, as when a driver holds the wheel still.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandHold {
    stiffness_nm_per_rad: f64,
    damping_nm_s_per_rad: f64,
    angle_rad: f64,
}

impl HandHold {
    /// A hold at `angle_rad` with the given stiffness and damping.
    pub fn new(stiffness_nm_per_rad: f64, damping_nm_s_per_rad: f64, angle_rad: f64) -> Self {
        HandHold {
            stiffness_nm_per_rad,
            damping_nm_s_per_rad,
            angle_rad,
        }
    }
}

impl Driver for HandHold {
    fn step(&mut self, obs: &DriverObservation, _dt_s: f64) -> DriverCommand {
        let torque = -self.stiffness_nm_per_rad * (obs.steering_wheel_angle_rad - self.angle_rad)
            - self.damping_nm_s_per_rad * obs.steering_wheel_rate_radps;
        DriverCommand {
            hand_torque_nm: if torque.is_finite() { torque } else { 0.0 },
            longitudinal_accel_cmd_mps2: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hold_is_a_spring_and_damper_to_its_angle() {
        let mut h = HandHold::new(40.0, 3.0, 0.1);
        let obs = DriverObservation {
            steering_wheel_angle_rad: 0.2,
            steering_wheel_rate_radps: 1.0,
            ..DriverObservation::default()
        };
        let t = h.step(&obs, 1e-3).hand_torque_nm;
        assert!((t - (-40.0 * 0.1 - 3.0)).abs() < 1e-12);
        let bad = DriverObservation {
            steering_wheel_angle_rad: f64::NAN,
            ..obs
        };
        assert_eq!(h.step(&bad, 1e-3).hand_torque_nm, 0.0);
    }
}
