//! Scenarios as data: static steering, double lane change, on-center, return-to-center, course,
//! sine steer, braking in a turn.
//!
//! A [`Scenario`] is a pure description: how long, how fast, who drives and along what path,
//! where the cones stand. The runner executes it; [`Scenario::build_driver`] turns its driver
//! description into a [`Driver`]. Builders for the standard tests live one per file.

pub mod brake_in_turn;
pub mod course;
pub mod double_lane_change;
pub mod kind;
pub mod on_center;
pub mod path;
pub mod return_to_center;
pub mod sine_steer;
pub mod static_steering;

pub use double_lane_change::{Cone, DoubleLaneChangeTrack};
pub use kind::{ScenarioKind, UnknownScenario};
pub use path::{Path, PathError, PathPoint, PathSegment, Projection};

use crate::driver::{
    AngleProfile, ArmModel, Driver, DriverContext, HandsOff, PathFollower, PathFollowerConfig,
    ServoGains, SteeringRobot, StyleParams,
};
use serde::Serialize;
use thiserror::Error;

/// Why a scenario could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioError {
    /// A parameter was NaN or infinite.
    #[error("scenario: `{0}` is not finite")]
    NonFinite(&'static str),
    /// A parameter was out of its range.
    #[error("scenario: `{field}` must be {requirement}")]
    OutOfRange {
        /// The parameter.
        field: &'static str,
        /// What it must be.
        requirement: &'static str,
    },
    /// The path could not be built.
    #[error(transparent)]
    Path(#[from] PathError),
}

pub(crate) fn check_finite(v: f64, field: &'static str) -> Result<f64, ScenarioError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ScenarioError::NonFinite(field))
    }
}

pub(crate) fn check_range(
    v: f64,
    field: &'static str,
    lo: f64,
    hi: f64,
    requirement: &'static str,
) -> Result<f64, ScenarioError> {
    let v = check_finite(v, field)?;
    if v < lo || v > hi {
        return Err(ScenarioError::OutOfRange { field, requirement });
    }
    Ok(v)
}

/// Who sets the longitudinal speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum SpeedControl {
    /// The runner's cruise controller holds this speed; the driver's acceleration demand is
    /// ignored.
    Cruise {
        /// Held speed.
        speed_mps: f64,
    },
    /// The driver's `longitudinal_accel_cmd_mps2` drives the car.
    Driver,
    /// Cruise at `speed_mps` until `brake_at_s`, then demand a constant deceleration (the
    /// driver's demand is ignored).
    CruiseThenBrake {
        /// Held speed before braking.
        speed_mps: f64,
        /// When the brakes come on.
        brake_at_s: f64,
        /// Deceleration demand from then on (positive).
        decel_mps2: f64,
    },
}

/// Description of the driver a scenario needs (built by [`Scenario::build_driver`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum DriverSpec {
    /// Zero torque from the start.
    HandsOff,
    /// A steering robot on an angle profile, letting go at `release_at_s` if given.
    Robot {
        /// The imposed steering-wheel angle.
        profile: AngleProfile,
        /// Time at which the robot lets go (hands off from then on).
        release_at_s: Option<f64>,
    },
    /// The path-following torque driver on the scenario's path, with the given style.
    PathFollower {
        /// Its arm law (the old angle servo or the torque-aware impedance).
        arm: ArmModel,
    },
}

/// Initial pose of the vehicle (CG) in world coordinates.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Pose {
    /// World X.
    pub x_m: f64,
    /// World Y.
    pub y_m: f64,
    /// Heading, counter-clockwise from world X.
    pub yaw_rad: f64,
}

/// A scenario: pure data. The runner reads it, builds the driver, and runs for `duration_s`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scenario {
    /// Which standard test this is (selects the metrics).
    pub kind: ScenarioKind,
    /// Human-readable name, e.g. `dlc-60kph`.
    pub name: String,
    /// One-line description for logs and reports.
    pub description: String,
    /// How long to simulate.
    pub duration_s: f64,
    /// Speed at t = 0.
    pub initial_speed_mps: f64,
    /// Who sets the speed.
    pub speed_control: SpeedControl,
    /// Steering-wheel angle at t = 0 (the plant starts at rest there).
    pub initial_steering_wheel_angle_rad: f64,
    /// Pose at t = 0.
    pub initial_pose: Pose,
    /// The reference path, if the driver follows one.
    pub path: Option<Path>,
    /// Cones, if the scenario has a cone track.
    pub cones: Vec<Cone>,
    /// The driver to build.
    pub driver: DriverSpec,
    /// Metrics use the trace from this time on (after start-up transients).
    pub analysis_start_s: f64,
    /// ... and up to this time (infinite: to the end of the trace).
    pub analysis_end_s: f64,
}

impl Scenario {
    /// A steering-robot test at constant speed on an open road, straight ahead at the start: the
    /// base the robot scenarios fill in (name, description, duration and analysis window).
    pub(crate) fn robot_cruise(
        kind: ScenarioKind,
        speed_mps: f64,
        profile: AngleProfile,
        release_at_s: Option<f64>,
    ) -> Self {
        Self {
            kind,
            name: String::new(),
            description: String::new(),
            duration_s: profile.end_time_s(),
            initial_speed_mps: speed_mps,
            speed_control: SpeedControl::Cruise { speed_mps },
            initial_steering_wheel_angle_rad: 0.0,
            initial_pose: Pose::default(),
            path: None,
            cones: Vec::new(),
            driver: DriverSpec::Robot {
                profile,
                release_at_s,
            },
            analysis_start_s: 0.0,
            analysis_end_s: 0.0,
        }
    }

    /// Builds the driver this scenario describes. `style` only matters for the path-following
    /// driver (its latent parameters); `seed` seeds its steering noise. A path-following driver
    /// without a path (which the builders never produce) falls back to hands off.
    pub fn build_driver(
        &self,
        ctx: &DriverContext,
        style: &StyleParams,
        seed: u64,
    ) -> Box<dyn Driver> {
        match &self.driver {
            DriverSpec::HandsOff => Box::new(HandsOff),
            DriverSpec::Robot {
                profile,
                release_at_s,
            } => Box::new(SteeringRobot::new(
                profile.clone(),
                ServoGains::default(),
                *release_at_s,
            )),
            DriverSpec::PathFollower { arm } => match &self.path {
                Some(path) => Box::new(PathFollower::new(
                    path.clone(),
                    ctx,
                    style,
                    PathFollowerConfig::for_arm(*arm),
                    seed,
                )),
                None => Box::new(HandsOff),
            },
        }
    }

    /// Gives a path-following driver the arm law `arm` (other drivers are left as they are).
    pub fn set_driver_arm(&mut self, arm: ArmModel) {
        if let DriverSpec::PathFollower { arm: a } = &mut self.driver {
            *a = arm;
        }
    }

    /// Release time of a robot driver, if it lets go.
    pub fn release_time_s(&self) -> Option<f64> {
        match &self.driver {
            DriverSpec::Robot { release_at_s, .. } => *release_at_s,
            _ => None,
        }
    }

    /// Speed the scenario is run at: the cruise speed, else the initial speed.
    pub fn nominal_speed_mps(&self) -> f64 {
        match self.speed_control {
            SpeedControl::Cruise { speed_mps }
            | SpeedControl::CruiseThenBrake { speed_mps, .. } => speed_mps,
            SpeedControl::Driver => self.initial_speed_mps,
        }
    }
}

/// The standard scenario of `kind` with its defaults: static at standstill, double
/// lane change at 60 km/h for `ctx`'s vehicle width, robot on-center weave at 100 km/h, 0.2 Hz,
/// 0.2 g, return from 90 deg at 35 km/h, the course sized for `style`, and the sine steer at
/// 60 km/h, 1 Hz, 10 deg (other frequencies and amplitudes: [`sine_steer::sine_steer`]), and the
/// brake-in-turn at 80 km/h, 0.7 g on a dry road, 4 m/s^2 (other roads, levels and decelerations:
/// [`brake_in_turn::brake_in_turn`]). `speed_mps`
/// overrides the speed, except on the course, where the driver chooses it (giving one there is
/// an error).
pub fn standard_scenario(
    kind: ScenarioKind,
    ctx: &DriverContext,
    style: &StyleParams,
    speed_mps: Option<f64>,
) -> Result<Scenario, ScenarioError> {
    match kind {
        ScenarioKind::Static => static_steering::static_steering(speed_mps.unwrap_or(0.0)),
        ScenarioKind::Dlc => double_lane_change::double_lane_change(
            speed_mps.unwrap_or(60.0 / 3.6),
            ctx.vehicle_width_m,
        ),
        ScenarioKind::OnCenter => on_center::on_center_robot(
            ctx,
            speed_mps.unwrap_or(on_center::ON_CENTER_SPEED_MPS),
            on_center::ON_CENTER_FREQUENCY_HZ,
            on_center::ON_CENTER_PEAK_LATERAL_ACCEL_MPS2,
        ),
        ScenarioKind::Return => return_to_center::return_to_center(
            speed_mps.unwrap_or(return_to_center::RETURN_SPEED_MPS),
            return_to_center::RETURN_ANGLE_RAD,
        ),
        ScenarioKind::SineSteer => sine_steer::sine_steer(
            speed_mps.unwrap_or(sine_steer::SINE_STEER_SPEED_MPS),
            sine_steer::SINE_STEER_FREQUENCY_HZ,
            sine_steer::SINE_STEER_AMPLITUDE_RAD,
        ),
        ScenarioKind::BrakeInTurn => brake_in_turn::brake_in_turn(
            ctx,
            speed_mps.unwrap_or(brake_in_turn::BRAKE_IN_TURN_SPEED_MPS),
            brake_in_turn::BRAKE_IN_TURN_LATERAL_ACCEL_MPS2,
            brake_in_turn::BRAKE_IN_TURN_DECEL_MPS2,
        ),
        ScenarioKind::Course => match speed_mps {
            None => course::course_for_driver(style),
            Some(_) => Err(ScenarioError::OutOfRange {
                field: "speed_mps",
                requirement: "unset on the course (the driver chooses the speed)",
            }),
        },
    }
}
