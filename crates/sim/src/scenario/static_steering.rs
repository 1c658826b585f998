//! Static (parking) steering: the robot turns the wheel from centre to +360 deg, across to
//! -360 deg, back to +360 deg and home, at standstill or at walking pace (5 km/h).
//!
//! Every move is a half-cosine ramp (zero rate at the turning points). The two centre
//! crossings in the middle of the full sweeps happen at peak rate, one in each direction; the
//! static hysteresis is read there.

use super::{check_range, Scenario, ScenarioKind};
use crate::driver::{AngleProfile, ProfileSegment};

/// Peak steering-wheel angle.
pub const STATIC_AMPLITUDE_RAD: f64 = 2.0 * std::f64::consts::PI;
/// Duration of each full sweep (+360 -> -360 deg): peak rate pi/2 * 720 deg / 10 s = 113 deg/s,
/// a brisk parking manoeuvre.
pub const STATIC_SWEEP_S: f64 = 10.0;
/// Settling hold before the first move.
pub const STATIC_SETTLE_S: f64 = 1.0;

/// The static-steering scenario at `speed_mps` (0 for standstill; 5 km/h is the moving
/// variant). Speed is held by the cruise controller.
pub fn static_steering(speed_mps: f64) -> Result<Scenario, super::ScenarioError> {
    let v = check_range(speed_mps, "speed_mps", 0.0, 10.0, "between 0 and 10 m/s")?;
    let a = STATIC_AMPLITUDE_RAD;
    let half = 0.5 * STATIC_SWEEP_S;
    let profile = AngleProfile {
        start_time_s: STATIC_SETTLE_S,
        start_angle_rad: 0.0,
        segments: vec![
            ProfileSegment::Ramp {
                duration_s: half,
                to_angle_rad: a,
            },
            ProfileSegment::Ramp {
                duration_s: STATIC_SWEEP_S,
                to_angle_rad: -a,
            },
            ProfileSegment::Ramp {
                duration_s: STATIC_SWEEP_S,
                to_angle_rad: a,
            },
            ProfileSegment::Ramp {
                duration_s: half,
                to_angle_rad: 0.0,
            },
            ProfileSegment::Hold { duration_s: 1.0 },
        ],
    };
    let kph = (v * 3.6).round();
    Ok(Scenario {
        name: format!("static-{kph}kph"),
        description: format!(
            "static steering at {kph} km/h: robot sweeps 0 -> +360 -> -360 -> +360 -> 0 deg"
        ),
        duration_s: profile.end_time_s(),
        analysis_start_s: STATIC_SETTLE_S,
        analysis_end_s: f64::INFINITY,
        ..Scenario::robot_cruise(ScenarioKind::Static, v, profile, None)
    })
}
