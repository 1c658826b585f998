//! ISO 7401 continuous sinusoidal steering: the robot weaves the steering wheel at a fixed
//! frequency and amplitude at constant speed, for the yaw-rate and lateral-acceleration
//! frequency response (gain and phase at that frequency).
//!
//! The wheel is held straight for 1 s, the sinusoid fades in over one period, the response
//! settles for [`SINE_STEER_SETTLE_S`] (rounded up to whole periods), [`SINE_STEER_CYCLES`]
//! whole periods are analysed, and the sinusoid fades out over one more period.

use super::{check_range, Scenario, ScenarioError, ScenarioKind};
use crate::driver::{AngleProfile, ProfileSegment};

/// Standard speed, 60 km/h.
pub const SINE_STEER_SPEED_MPS: f64 = 60.0 / 3.6;
/// Standard frequency.
pub const SINE_STEER_FREQUENCY_HZ: f64 = 1.0;
/// Standard steering-wheel amplitude, 10 deg.
pub const SINE_STEER_AMPLITUDE_RAD: f64 = 10.0 * std::f64::consts::PI / 180.0;
/// Whole periods analysed.
pub const SINE_STEER_CYCLES: usize = 4;
/// Least settling time after the fade-in (several yaw time constants of a car at speed).
pub const SINE_STEER_SETTLE_S: f64 = 1.5;
/// Straight hold before the sinusoid starts.
const HOLD_S: f64 = 1.0;

/// The sine steer at `speed_mps`, `frequency_hz` and steering-wheel `amplitude_rad`.
pub fn sine_steer(
    speed_mps: f64,
    frequency_hz: f64,
    amplitude_rad: f64,
) -> Result<Scenario, ScenarioError> {
    let v = check_range(speed_mps, "speed_mps", 5.0, 60.0, "between 5 and 60 m/s")?;
    let f = check_range(
        frequency_hz,
        "frequency_hz",
        0.05,
        5.0,
        "between 0.05 and 5 Hz",
    )?;
    let a = check_range(
        amplitude_rad,
        "amplitude_rad",
        1e-3,
        std::f64::consts::FRAC_PI_2,
        "between 0.001 rad and 90 deg",
    )?;
    let period = 1.0 / f;
    let settle_periods = (SINE_STEER_SETTLE_S / period).ceil();
    let periods = 1.0 + settle_periods + SINE_STEER_CYCLES as f64 + 1.0;
    let profile = AngleProfile {
        start_time_s: HOLD_S,
        start_angle_rad: 0.0,
        segments: vec![ProfileSegment::Sine {
            duration_s: period * periods,
            amplitude_rad: a,
            frequency_hz: f,
            fade_in_s: period,
            fade_out_s: period,
        }],
    };
    let start = HOLD_S + period * (1.0 + settle_periods);
    let kph = (v * 3.6).round();
    Ok(Scenario {
        name: format!("sine-steer-{kph}kph-{f}hz"),
        description: format!(
            "ISO 7401 sine steer, robot: {:.1} deg at {f} Hz, {kph} km/h",
            a.to_degrees()
        ),
        duration_s: profile.end_time_s() + 0.5,
        analysis_start_s: start,
        analysis_end_s: start + period * SINE_STEER_CYCLES as f64,
        ..Scenario::robot_cruise(ScenarioKind::SineSteer, v, profile, None)
    })
}

/// The frequency of a sine-steer scenario's sinusoid (the robot profile's first sine segment).
pub fn sine_frequency_hz(scenario: &Scenario) -> Option<f64> {
    match &scenario.driver {
        super::DriverSpec::Robot { profile, .. } => profile.segments.iter().find_map(|s| match s {
            ProfileSegment::Sine { frequency_hz, .. } => Some(*frequency_hz),
            _ => None,
        }),
        _ => None,
    }
}
