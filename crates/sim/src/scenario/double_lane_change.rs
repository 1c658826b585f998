//! The ISO 3888-1 double lane change: cone track, centre-line path, and the scenario.
//!
//! Track (ISO 3888-1, w = vehicle width):
//!
//! | section | length | width | lane centre |
//! |---|---|---|---|
//! | 1 entry | 15 m | 1.1 w + 0.25 | 0 |
//! | 2 gap | 30 m | - | - |
//! | 3 offset lane | 25 m | 1.2 w + 0.25 | shifted left |
//! | 4 gap | 25 m | - | - |
//! | 5 exit | 15 m | 1.3 w + 0.25 | back on the right |
//!
//! The 3.5 m offset is read, as in the standard's figure, between the right-hand cone rows of
//! sections 1 and 3; sections 1 and 5 share their right-hand row. Cones stand in pairs every
//! 5 m along each gated section (at the section's start and end and in between), so each row
//! of a 15 m section has 4 cones and of the 25 m section 6. The driver's path is the lane
//! centre line, joined across the gaps by cycloidal steps (continuous curvature) that begin
//! and end [`TRANSITION_OVERLAP_M`] inside the neighbouring gates.

use super::path::Path;
use super::{check_range, DriverSpec, Pose, Scenario, ScenarioError, ScenarioKind, SpeedControl};
use crate::driver::ArmModel;
use serde::Serialize;

/// One traffic cone on the ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cone {
    /// World X of the cone's centre.
    pub x_m: f64,
    /// World Y of the cone's centre.
    pub y_m: f64,
}

/// Longitudinal layout: section lengths in order 1..5.
pub const SECTION_LENGTHS_M: [f64; 5] = [15.0, 30.0, 25.0, 25.0, 15.0];
/// Lateral offset between the right-hand cone rows of sections 1 and 3.
pub const LANE_OFFSET_M: f64 = 3.5;
/// Cone spacing along a row.
pub const CONE_SPACING_M: f64 = 5.0;
/// How far each lane-change transition of the driver's path reaches into the gated sections
/// on either side. Over a 30 m gap alone the 3.6 m step needs about 0.7 g at 60 km/h; spread
/// over 38 m it needs 0.45 g, while the path leaves a gate by only 3 cm in its last 4 m.
pub const TRANSITION_OVERLAP_M: f64 = 4.0;
/// Straight road before the entry, so the driver settles at speed.
pub const LEAD_IN_M: f64 = 60.0;
/// Straight road after the exit.
pub const RUN_OUT_M: f64 = 60.0;

/// The cone track for one vehicle width. X = 0 at the entry gate, Y = 0 on the entry lane's
/// centre line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DoubleLaneChangeTrack {
    /// Vehicle width the track is sized for.
    pub vehicle_width_m: f64,
    /// Lane widths of sections 1, 3 and 5.
    pub lane_widths_m: [f64; 3],
    /// Lane centre Y of sections 1, 3 and 5.
    pub lane_centers_m: [f64; 3],
    /// Start X of sections 1, 3 and 5.
    pub lane_starts_m: [f64; 3],
    /// Length of sections 1, 3 and 5.
    pub lane_lengths_m: [f64; 3],
}

impl DoubleLaneChangeTrack {
    /// The ISO 3888-1 track for a vehicle `vehicle_width_m` wide.
    pub fn iso3888_1(vehicle_width_m: f64) -> Result<Self, ScenarioError> {
        let w = check_range(
            vehicle_width_m,
            "vehicle_width_m",
            0.5,
            3.0,
            "between 0.5 and 3 m",
        )?;
        let widths = [1.1 * w + 0.25, 1.2 * w + 0.25, 1.3 * w + 0.25];
        // Right-hand rows: section 1 at y_r, section 3 at y_r + 3.5, section 5 at y_r, with
        // y_r chosen so the entry lane is centred on y = 0.
        let y_r = -0.5 * widths[0];
        let centers = [
            0.0,
            y_r + LANE_OFFSET_M + 0.5 * widths[1],
            y_r + 0.5 * widths[2],
        ];
        let l = SECTION_LENGTHS_M;
        Ok(DoubleLaneChangeTrack {
            vehicle_width_m: w,
            lane_widths_m: widths,
            lane_centers_m: centers,
            lane_starts_m: [0.0, l[0] + l[1], l[0] + l[1] + l[2] + l[3]],
            lane_lengths_m: [l[0], l[2], l[4]],
        })
    }

    /// X where the exit section ends.
    pub fn end_x_m(&self) -> f64 {
        SECTION_LENGTHS_M.iter().sum()
    }

    /// All cones: for each gated section, left row then right row, from entry to exit.
    pub fn cones(&self) -> Vec<Cone> {
        let mut cones = Vec::new();
        for k in 0..3 {
            let n = (self.lane_lengths_m[k] / CONE_SPACING_M).round() as usize;
            for side in [0.5, -0.5] {
                let y = self.lane_centers_m[k] + side * self.lane_widths_m[k];
                for i in 0..=n {
                    let x = self.lane_starts_m[k] + self.lane_lengths_m[k] * i as f64 / n as f64;
                    cones.push(Cone { x_m: x, y_m: y });
                }
            }
        }
        cones
    }

    /// Lane centre line at `x`: flat in the gated sections, a cycloidal step across the gaps,
    /// straight before and after.
    pub fn center_y_m(&self, x_m: f64) -> f64 {
        let ends = [
            self.lane_starts_m[0] + self.lane_lengths_m[0],
            self.lane_starts_m[1] + self.lane_lengths_m[1],
        ];
        let c = self.lane_centers_m;
        // A cycloidal step, u - sin(2 pi u) / (2 pi): zero slope and zero curvature at both
        // ends, so the path's curvature is continuous where the gates begin and end.
        let blend = |x: f64, x0: f64, x1: f64, y0: f64, y1: f64| {
            let u = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
            let two_pi = 2.0 * std::f64::consts::PI;
            y0 + (y1 - y0) * (u - (two_pi * u).sin() / two_pi)
        };
        let o = TRANSITION_OVERLAP_M;
        let (a0, a1) = (ends[0] - o, self.lane_starts_m[1] + o);
        let (b0, b1) = (ends[1] - o, self.lane_starts_m[2] + o);
        if x_m <= a0 {
            c[0]
        } else if x_m <= a1 {
            blend(x_m, a0, a1, c[0], c[1])
        } else if x_m <= b0 {
            c[1]
        } else {
            blend(x_m, b0, b1, c[1], c[2])
        }
    }

    /// The driver's path: centre line from `LEAD_IN_M` before the entry to `RUN_OUT_M` after
    /// the exit, sampled every 0.25 m.
    pub fn center_path(&self) -> Result<Path, ScenarioError> {
        let x0 = -LEAD_IN_M;
        let x1 = self.end_x_m() + RUN_OUT_M;
        let n = ((x1 - x0) / 0.25).round() as usize;
        let pts: Vec<(f64, f64)> = (0..=n)
            .map(|i| {
                let x = x0 + (x1 - x0) * i as f64 / n as f64;
                (x, self.center_y_m(x))
            })
            .collect();
        Ok(Path::from_points(&pts)?)
    }
}

/// The double lane change at `speed_mps` (held by cruise; 60 km/h in the CLI by default), for
/// a vehicle `vehicle_width_m` wide, driven by the path-following driver.
pub fn double_lane_change(speed_mps: f64, vehicle_width_m: f64) -> Result<Scenario, ScenarioError> {
    let v = check_range(speed_mps, "speed_mps", 1.0, 60.0, "between 1 and 60 m/s")?;
    let track = DoubleLaneChangeTrack::iso3888_1(vehicle_width_m)?;
    let path = track.center_path()?;
    let length = LEAD_IN_M + track.end_x_m() + RUN_OUT_M;
    let kph = (v * 3.6).round();
    Ok(Scenario {
        kind: ScenarioKind::Dlc,
        name: format!("dlc-{kph}kph"),
        description: format!(
            "ISO 3888-1 double lane change at {kph} km/h, vehicle width {vehicle_width_m} m"
        ),
        // Stop a little before the path runs out.
        duration_s: (length - 10.0) / v,
        initial_speed_mps: v,
        speed_control: SpeedControl::Cruise { speed_mps: v },
        initial_steering_wheel_angle_rad: 0.0,
        initial_pose: Pose {
            x_m: -LEAD_IN_M,
            y_m: 0.0,
            yaw_rad: 0.0,
        },
        path: Some(path),
        cones: track.cones(),
        driver: DriverSpec::PathFollower {
            arm: ArmModel::default(),
        },
        analysis_start_s: 0.0,
        analysis_end_s: f64::INFINITY,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn track_matches_the_iso_table() {
        let w = 1.8;
        let t = DoubleLaneChangeTrack::iso3888_1(w).unwrap();
        assert!((t.lane_widths_m[0] - 2.23).abs() < 1e-12);
        assert!((t.lane_widths_m[1] - 2.41).abs() < 1e-12);
        assert!((t.lane_widths_m[2] - 2.59).abs() < 1e-12);
        // Right-hand rows: sections 1 and 5 aligned, section 3 3.5 m to the left.
        let right = |k: usize| t.lane_centers_m[k] - 0.5 * t.lane_widths_m[k];
        assert!((right(1) - right(0) - 3.5).abs() < 1e-12);
        assert!((right(2) - right(0)).abs() < 1e-12);
        assert_eq!(t.lane_starts_m, [0.0, 45.0, 95.0]);
        assert!((t.end_x_m() - 110.0).abs() < 1e-12);
        let cones = t.cones();
        assert_eq!(cones.len(), 2 * (4 + 6 + 4));
        assert!(DoubleLaneChangeTrack::iso3888_1(f64::NAN).is_err());
    }
}
