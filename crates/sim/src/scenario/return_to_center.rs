//! Return-to-center: the robot steers to an angle, holds it in a steady turn, then lets go and
//! the wheel returns hands off. Standard cases: 90 deg at 35 km/h, and from near lock at
//! 10 km/h.

use super::{check_range, Scenario, ScenarioError, ScenarioKind};
use crate::driver::{AngleProfile, ProfileSegment};

/// Standard speed of the 90 deg case, 35 km/h.
pub const RETURN_SPEED_MPS: f64 = 35.0 / 3.6;
/// Standard held angle.
pub const RETURN_ANGLE_RAD: f64 = std::f64::consts::FRAC_PI_2;
/// Speed of the from-lock case, 10 km/h.
pub const RETURN_FROM_LOCK_SPEED_MPS: f64 = 10.0 / 3.6;
/// Steering-wheel angle of the from-lock case: 500 deg, just short of the lock of a 16:1 car
/// with about 33 deg of road-wheel lock (528 deg), so the robot never pushes on an end stop.
pub const NEAR_LOCK_ANGLE_RAD: f64 = 500.0 * std::f64::consts::PI / 180.0;
/// Hands-off time after release: the metrics read the angle 3 s and 20 s after release; the
/// extra half second keeps the 20 s sample inside the run at any log rate.
pub const RETURN_OBSERVE_S: f64 = 20.5;
const SETTLE_S: f64 = 1.0;
const HOLD_S: f64 = 3.0;

/// Hold `angle_rad` at `speed_mps`, then release. The ramp takes 1.5 s (3 s from lock).
pub fn return_to_center(speed_mps: f64, angle_rad: f64) -> Result<Scenario, ScenarioError> {
    let v = check_range(speed_mps, "speed_mps", 0.0, 40.0, "between 0 and 40 m/s")?;
    let a = check_range(angle_rad, "angle_rad", -12.0, 12.0, "within +-12 rad")?;
    if a.abs() < 1e-3 {
        return Err(ScenarioError::OutOfRange {
            field: "angle_rad",
            requirement: "non-zero (there is nothing to return from)",
        });
    }
    let ramp_s = if a.abs() > 4.0 { 3.0 } else { 1.5 };
    let release = SETTLE_S + ramp_s + HOLD_S;
    let profile = AngleProfile {
        start_time_s: SETTLE_S,
        start_angle_rad: 0.0,
        segments: vec![
            ProfileSegment::Ramp {
                duration_s: ramp_s,
                to_angle_rad: a,
            },
            ProfileSegment::Hold { duration_s: HOLD_S },
        ],
    };
    let kph = (v * 3.6).round();
    let deg = a.to_degrees().round();
    Ok(Scenario {
        name: format!("return-{deg}deg-{kph}kph"),
        description: format!(
            "return-to-center: hold {deg} deg at {kph} km/h, release at {release} s, hands off"
        ),
        duration_s: release + RETURN_OBSERVE_S,
        analysis_start_s: release,
        analysis_end_s: f64::INFINITY,
        ..Scenario::robot_cruise(ScenarioKind::Return, v, profile, Some(release))
    })
}

/// The from-lock case: 500 deg at 10 km/h.
pub fn return_from_lock() -> Result<Scenario, ScenarioError> {
    return_to_center(RETURN_FROM_LOCK_SPEED_MPS, NEAR_LOCK_ANGLE_RAD)
}
