//! The eleven-curve recognition course: low, medium and high radius curves with bends of 90,
//! 120 and 180 deg, joined by straights, with a clothoid into and out of each arc.
//!
//! Each curve is `clothoid (L_c) + arc + clothoid (L_c)` with `L_c = R * bend / 4`: each
//! clothoid turns `L_c / (2R) = bend / 8`, so the arc carries three quarters of the bend. Radii:
//! low 40 m, medium 100 m, high 250 m; at the style tolerances 2 / 3 / 4.5 m/s^2 these are
//! driven at about 32-48, 49-76 and 80-96 (capped) km/h. Every radius appears with every bend,
//! plus two more curves (the low-radius 180 deg and the medium-radius 90 deg, the most
//! discriminating), alternating left and right. A normal driver takes about ten minutes
//! (checked in `tests/scenario_course.rs`).
//!
//! | # | turn | radius | bend |
//! |---|---|---|---|
//! | 1 | left | 100 m | 90 deg |
//! | 2 | right | 40 m | 120 deg |
//! | 3 | left | 250 m | 90 deg |
//! | 4 | right | 100 m | 180 deg |
//! | 5 | left | 40 m | 90 deg |
//! | 6 | right | 250 m | 120 deg |
//! | 7 | left | 100 m | 120 deg |
//! | 8 | right | 40 m | 180 deg |
//! | 9 | left | 250 m | 180 deg |
//! | 10 | right | 100 m | 90 deg |
//! | 11 | left | 40 m | 180 deg |

use super::path::{Path, PathSegment};
use super::{DriverSpec, Pose, Scenario, ScenarioError, ScenarioKind, SpeedControl};
use crate::driver::{ArmModel, SpeedPlanner, StyleParams};
use serde::Serialize;
use steerfeel_core::Style;

/// Which way a curve turns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Turn {
    /// Counter-clockwise (positive curvature).
    Left,
    /// Clockwise.
    Right,
}

/// One curve of the course.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CourseCurve {
    /// Direction.
    pub turn: Turn,
    /// Arc radius.
    pub radius_m: f64,
    /// Total heading change, clothoids included, in degrees.
    pub bend_deg: f64,
}

const fn curve(turn: Turn, radius_m: f64, bend_deg: f64) -> CourseCurve {
    CourseCurve {
        turn,
        radius_m,
        bend_deg,
    }
}

/// Low, medium and high radius.
pub const COURSE_RADII_M: [f64; 3] = [40.0, 100.0, 250.0];

/// The eleven curves, in driving order (see the module table).
pub const COURSE_CURVES: [CourseCurve; 11] = [
    curve(Turn::Left, 100.0, 90.0),
    curve(Turn::Right, 40.0, 120.0),
    curve(Turn::Left, 250.0, 90.0),
    curve(Turn::Right, 100.0, 180.0),
    curve(Turn::Left, 40.0, 90.0),
    curve(Turn::Right, 250.0, 120.0),
    curve(Turn::Left, 100.0, 120.0),
    curve(Turn::Right, 40.0, 180.0),
    curve(Turn::Left, 250.0, 180.0),
    curve(Turn::Right, 100.0, 90.0),
    curve(Turn::Left, 40.0, 180.0),
];

/// Straight before the first curve, between curves, and after the last.
pub const COURSE_STRAIGHT_M: f64 = 850.0;
/// Speed at the start (the driver then picks its own).
pub const COURSE_START_SPEED_MPS: f64 = 15.0;

/// The course's segments.
pub fn course_segments() -> Vec<PathSegment> {
    let mut segs = vec![PathSegment::Line {
        length_m: COURSE_STRAIGHT_M,
    }];
    for c in COURSE_CURVES {
        let sign = match c.turn {
            Turn::Left => 1.0,
            Turn::Right => -1.0,
        };
        let bend = c.bend_deg.to_radians();
        let k = sign / c.radius_m;
        let l_c = c.radius_m * bend / 4.0;
        let l_arc = c.radius_m * bend - l_c; // bend - 2 * (L_c / 2R) = 3/4 bend of arc
        segs.push(PathSegment::Clothoid {
            length_m: l_c,
            start_curvature_1pm: 0.0,
            end_curvature_1pm: k,
        });
        segs.push(PathSegment::Arc {
            length_m: l_arc,
            curvature_1pm: k,
        });
        segs.push(PathSegment::Clothoid {
            length_m: l_c,
            start_curvature_1pm: k,
            end_curvature_1pm: 0.0,
        });
        segs.push(PathSegment::Line {
            length_m: COURSE_STRAIGHT_M,
        });
    }
    segs
}

/// The course path, sampled every 0.5 m, starting at the origin heading along +X.
pub fn course_path() -> Result<Path, ScenarioError> {
    Ok(Path::from_segments(0.0, 0.0, 0.0, &course_segments(), 0.5)?)
}

/// Time a driver with `style`'s speed choice needs for the course, from the start speed:
/// the planner's target speed, reached within the driver's acceleration limit (braking is
/// already planned into the target). A kinematic estimate, not a simulation.
pub fn estimated_course_time_s(path: &Path, style: &StyleParams) -> f64 {
    let planner = SpeedPlanner::new(
        path,
        style.lateral_accel_tolerance_mps2,
        style.straight_speed_mps,
        style.max_accel_mps2,
        style.max_brake_mps2,
    );
    let ds = 1.0;
    let n = (path.length_m() / ds).ceil() as usize;
    let mut v: f64 = COURSE_START_SPEED_MPS;
    let mut t = 0.0;
    for i in 0..n {
        let s = i as f64 * ds;
        let v_next = planner
            .target_speed_mps(s + ds)
            .min((v * v + 2.0 * style.max_accel_mps2 * ds).sqrt())
            .max(0.5);
        t += 2.0 * ds / (v + v_next);
        v = v_next;
    }
    t
}

/// The course for a driver of `style`: the run lasts the estimated course time plus 5 % and
/// 10 s, so the driver finishes; speed is the driver's.
pub fn course_for_driver(style: &StyleParams) -> Result<Scenario, ScenarioError> {
    let path = course_path()?;
    let t = estimated_course_time_s(&path, style);
    Ok(Scenario {
        kind: ScenarioKind::Course,
        name: "course".to_string(),
        description: format!(
            "eleven-curve recognition course, {:.1} km, driver-chosen speed",
            path.length_m() / 1000.0
        ),
        duration_s: (1.05 * t + 10.0).ceil(),
        initial_speed_mps: COURSE_START_SPEED_MPS,
        speed_control: SpeedControl::Driver,
        initial_steering_wheel_angle_rad: 0.0,
        initial_pose: Pose::default(),
        path: Some(path),
        cones: Vec::new(),
        driver: DriverSpec::PathFollower {
            arm: ArmModel::default(),
        },
        analysis_start_s: 0.0,
        analysis_end_s: f64::INFINITY,
    })
}

/// The course sized for a typical normal driver.
pub fn course() -> Result<Scenario, ScenarioError> {
    course_for_driver(&StyleParams::typical(Style::Normal))
}
