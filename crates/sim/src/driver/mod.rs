//! Driver models: path-following torque driver, steering robot, hands off.
//!
//! No human drives the simulator, so these stand in for one. Every driver sees the same
//! [`DriverObservation`] each step and answers with a [`DriverCommand`]: a torque on the
//! steering-wheel rim and a longitudinal acceleration demand.
//!
//! - [`PathFollower`]: two-point visual model, reaction delay, neuromuscular arm, speed choice.
//! - [`SteeringRobot`]: imposes an [`AngleProfile`] through a stiff servo; can let go.
//! - [`HandsOff`]: zero torque.
//! - [`StyleParams`]: the latent style parameters each driver is drawn with;
//!   [`ideal_classifier`] the recognition ceiling they allow.

pub mod angle_profile;
pub mod arm;
pub mod context;
pub mod delay_line;
pub mod hands_off;
pub mod ideal_classifier;
pub mod noise;
pub mod path_follower;
pub mod speed_planner;
pub mod steering_robot;
pub mod style_params;

pub use angle_profile::{AngleProfile, ProfileSegment};
pub use arm::{ArmModel, GripConfig};
pub use context::DriverContext;
pub use hands_off::HandsOff;
pub use path_follower::{PathFollower, PathFollowerConfig, PathFollowerTerms};
pub use speed_planner::SpeedPlanner;
pub use steering_robot::{ServoGains, SteeringRobot};
pub use style_params::StyleParams;

/// What a driver perceives at one instant. SI units, ISO 8855 axes (x forward, y left, z up).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DriverObservation {
    /// Simulation time.
    pub time_s: f64,
    /// Vehicle reference point (centre of gravity), world X.
    pub x_m: f64,
    /// Vehicle reference point (centre of gravity), world Y.
    pub y_m: f64,
    /// Heading, counter-clockwise from world X.
    pub yaw_rad: f64,
    /// Longitudinal speed.
    pub speed_mps: f64,
    /// Lateral acceleration at the CG, positive left.
    pub lateral_accel_mps2: f64,
    /// Yaw rate, positive left.
    pub yaw_rate_radps: f64,
    /// Steering-wheel angle, positive left.
    pub steering_wheel_angle_rad: f64,
    /// Steering-wheel angular rate.
    pub steering_wheel_rate_radps: f64,
    /// Torsion-bar torque (what the torque sensor reads and the driver feels), positive left.
    pub torsion_bar_torque_nm: f64,
}

/// What a driver does at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DriverCommand {
    /// Torque the hands put on the steering-wheel rim, positive left.
    pub hand_torque_nm: f64,
    /// Longitudinal acceleration demand (positive accelerates, negative brakes).
    pub longitudinal_accel_cmd_mps2: f64,
}

/// A driver model. Deterministic: all randomness comes from a seeded generator owned by the model.
pub trait Driver {
    /// One fixed step of `dt_s` seconds.
    fn step(&mut self, observation: &DriverObservation, dt_s: f64) -> DriverCommand;
}
