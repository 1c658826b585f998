//! The on-center weave (ISO 13674-1 style): a 0.2 Hz sinusoid at 100 km/h reaching about 0.2 g.
//!
//! Two variants:
//! - robot: the steering-wheel angle is imposed, `theta = A sin(2 pi f t)` with the amplitude
//!   from the linear steady-state gain, `A = i_s (L / v^2 + K) a_peak` (at 0.2 Hz the yaw
//!   response is close to steady state, so the peak comes out near `a_peak`);
//! - path: the path-following driver tracks a sinusoidal lane, `y = A_p sin(2 pi x / lambda)`,
//!   `lambda = v / f`; driven at constant speed `v` this is a lateral motion of frequency `f`,
//!   whose peak acceleration `a_peak` needs `A_p = a_peak / (2 pi f)^2`.
//!
//! Both fade the amplitude in over the first period (no step at the start), run
//! `ON_CENTER_CYCLES` full periods, which the metrics analyse, and fade out over one more
//! period (no kink in the lane, no jerk of the robot at the end).

use super::path::Path;
use super::{check_range, DriverSpec, Pose, Scenario, ScenarioError, ScenarioKind, SpeedControl};
use crate::driver::{AngleProfile, ArmModel, DriverContext, ProfileSegment};
use std::f64::consts::PI;

/// Standard speed, 100 km/h.
pub const ON_CENTER_SPEED_MPS: f64 = 100.0 / 3.6;
/// Standard frequency.
pub const ON_CENTER_FREQUENCY_HZ: f64 = 0.2;
/// Standard peak lateral acceleration, 0.2 g.
pub const ON_CENTER_PEAK_LATERAL_ACCEL_MPS2: f64 = 0.2 * steerfeel_core::GRAVITY_MPS2;
/// Full periods after the fade-in.
pub const ON_CENTER_CYCLES: usize = 4;
/// Straight hold before the weave starts.
const SETTLE_S: f64 = 1.0;

fn check(speed_mps: f64, frequency_hz: f64, peak: f64) -> Result<(), ScenarioError> {
    check_range(speed_mps, "speed_mps", 5.0, 60.0, "between 5 and 60 m/s")?;
    check_range(
        frequency_hz,
        "frequency_hz",
        0.02,
        2.0,
        "between 0.02 and 2 Hz",
    )?;
    check_range(
        peak,
        "peak_lateral_accel_mps2",
        0.05,
        8.0,
        "between 0.05 and 8 m/s^2",
    )?;
    Ok(())
}

/// Robot variant at `speed_mps`, `frequency_hz` and `peak_lateral_accel_mps2`; the amplitude
/// uses the car's steady-state gain from `ctx`.
pub fn on_center_robot(
    ctx: &DriverContext,
    speed_mps: f64,
    frequency_hz: f64,
    peak_lateral_accel_mps2: f64,
) -> Result<Scenario, ScenarioError> {
    check(speed_mps, frequency_hz, peak_lateral_accel_mps2)?;
    let gain = ctx.steering_wheel_angle_per_lateral_accel(speed_mps);
    if !gain.is_finite() || gain <= 0.0 {
        return Err(ScenarioError::OutOfRange {
            field: "speed_mps",
            requirement: "below the vehicle's critical speed (steady-state gain must be positive)",
        });
    }
    let amplitude = gain * peak_lateral_accel_mps2;
    let period = 1.0 / frequency_hz;
    let profile = AngleProfile {
        start_time_s: SETTLE_S,
        start_angle_rad: 0.0,
        segments: vec![ProfileSegment::Sine {
            duration_s: period * (ON_CENTER_CYCLES + 2) as f64,
            amplitude_rad: amplitude,
            frequency_hz,
            fade_in_s: period,
            fade_out_s: period,
        }],
    };
    let kph = (speed_mps * 3.6).round();
    Ok(Scenario {
        name: format!("on-center-robot-{kph}kph"),
        description: format!(
            "on-center weave, robot: {:.1} deg at {frequency_hz} Hz, {kph} km/h",
            amplitude.to_degrees()
        ),
        duration_s: profile.end_time_s() + 0.5,
        analysis_start_s: SETTLE_S + period,
        analysis_end_s: SETTLE_S + period * (ON_CENTER_CYCLES + 1) as f64,
        ..Scenario::robot_cruise(ScenarioKind::OnCenter, speed_mps, profile, None)
    })
}

/// Path-following variant: the driver tracks a sinusoidal lane at constant speed.
pub fn on_center_path(
    speed_mps: f64,
    frequency_hz: f64,
    peak_lateral_accel_mps2: f64,
) -> Result<Scenario, ScenarioError> {
    check(speed_mps, frequency_hz, peak_lateral_accel_mps2)?;
    let wavelength = speed_mps / frequency_hz;
    let amplitude = peak_lateral_accel_mps2 / (2.0 * PI * frequency_hz).powi(2);
    let lead_in = speed_mps * SETTLE_S + 20.0;
    let weave_len = wavelength * (ON_CENTER_CYCLES + 2) as f64;
    let total = lead_in + weave_len + 2.0 * speed_mps + 50.0;
    let n = (total / 0.5).round() as usize;
    let pts: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let x = total * i as f64 / n as f64;
            let u = x - lead_in;
            let y = if u <= 0.0 || u >= weave_len {
                0.0
            } else {
                let edge = u.min(weave_len - u);
                let envelope = if edge < wavelength {
                    0.5 * (1.0 - (PI * edge / wavelength).cos())
                } else {
                    1.0
                };
                amplitude * envelope * (2.0 * PI * u / wavelength).sin()
            };
            (x, y)
        })
        .collect();
    let path = Path::from_points(&pts)?;
    let kph = (speed_mps * 3.6).round();
    Ok(Scenario {
        kind: ScenarioKind::OnCenter,
        name: format!("on-center-path-{kph}kph"),
        description: format!(
            "on-center weave, driver on a sinusoidal lane: +-{amplitude:.2} m, {frequency_hz} Hz, {kph} km/h"
        ),
        duration_s: (lead_in + weave_len) / speed_mps + 1.0,
        initial_speed_mps: speed_mps,
        speed_control: SpeedControl::Cruise { speed_mps },
        initial_steering_wheel_angle_rad: 0.0,
        initial_pose: Pose::default(),
        path: Some(path),
        cones: Vec::new(),
        driver: DriverSpec::PathFollower {
            arm: ArmModel::default(),
        },
        analysis_start_s: (lead_in + wavelength) / speed_mps,
        analysis_end_s: (lead_in + weave_len - wavelength) / speed_mps,
    })
}
