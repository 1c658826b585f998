//! Per-scenario metrics, computed from a [`Scenario`] and its [`Trace`](crate::trace::Trace), serialized as one
//! flat JSON object with unit-suffixed keys. Exact definitions: `docs/metrics.md`.
//!
//! [`compute`] picks the metric set from the scenario kind: on-center loop metrics, double
//! lane change cone hits and peaks, static-steering effort and hysteresis, return-to-center
//! residual and overshoot, the course summary, the sine steer's frequency response, or the
//! brake-in-turn's combined acceleration; plus intensity tracking whenever the trace
//! carries a target (the personalized controller).

pub mod brake_in_turn;
pub mod course;
pub mod double_lane_change;
pub mod felt_torque;
pub mod on_center;
pub mod return_to_center;
pub mod signal;
pub mod sine_steer;
pub mod static_steering;
pub mod target_feel;
pub mod tracking;

pub use brake_in_turn::BrakeInTurnMetrics;
pub use course::CourseMetrics;
pub use double_lane_change::DoubleLaneChangeMetrics;
pub use felt_torque::{FeelErrorSplit, FeltTorqueMetrics};
pub use on_center::OnCenterMetrics;
pub use return_to_center::ReturnMetrics;
pub use sine_steer::SineSteerMetrics;
pub use static_steering::StaticSteeringMetrics;
pub use tracking::TrackingMetrics;

use crate::scenario::{Scenario, ScenarioKind};
use crate::trace::Sample;
use serde::Serialize;
use thiserror::Error;

/// Standard gravity, for the `_g` quantities.
pub use steerfeel_core::GRAVITY_MPS2;

/// The vehicle's outline for cone checks: a rectangle about the CG.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VehicleFootprint {
    /// Overall length.
    pub length_m: f64,
    /// Overall width (mirrors folded).
    pub width_m: f64,
    /// From the CG forward to the front bumper.
    pub cg_to_front_bumper_m: f64,
}

impl VehicleFootprint {
    /// A footprint from the axle distances and overhangs: the front bumper lies `lf + front
    /// overhang` ahead of the CG.
    pub fn from_axles(
        lf_m: f64,
        lr_m: f64,
        front_overhang_m: f64,
        rear_overhang_m: f64,
        width_m: f64,
    ) -> VehicleFootprint {
        VehicleFootprint {
            length_m: lf_m + lr_m + front_overhang_m + rear_overhang_m,
            width_m,
            cg_to_front_bumper_m: lf_m + front_overhang_m,
        }
    }

    /// Checks that the numbers describe a rectangle containing the CG.
    pub fn validate(&self) -> Result<(), MetricsError> {
        for (v, name) in [
            (self.length_m, "length_m"),
            (self.width_m, "width_m"),
            (self.cg_to_front_bumper_m, "cg_to_front_bumper_m"),
        ] {
            if !v.is_finite() || v <= 0.0 {
                return Err(MetricsError::InvalidFootprint(name));
            }
        }
        if self.cg_to_front_bumper_m >= self.length_m {
            return Err(MetricsError::InvalidFootprint("cg_to_front_bumper_m"));
        }
        Ok(())
    }
}

/// Why metrics could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MetricsError {
    /// The trace has no samples in the analysed window.
    #[error("metrics: the trace has no samples after t = {0} s")]
    EmptyTrace(f64),
    /// The trace ends before a time the metric needs.
    #[error("metrics: the trace ends at {got_s} s but the metric needs {needed_s} s")]
    TraceTooShort {
        /// Time needed.
        needed_s: f64,
        /// Last time in the trace.
        got_s: f64,
    },
    /// A return-to-center scenario without a release time.
    #[error("metrics: return-to-center scenario has no release time")]
    NoRelease,
    /// The wheel was at centre at release.
    #[error("metrics: the steering wheel was at centre at release")]
    NothingToReturn,
    /// A sine-steer scenario whose robot profile has no sinusoid, or whose trace has no
    /// steering at its frequency.
    #[error("metrics: sine steer without a sinusoid at a frequency to fit")]
    NoSinusoid,
    /// A footprint field is not a positive finite number (or the CG lies outside).
    #[error("metrics: footprint `{0}` is invalid")]
    InvalidFootprint(&'static str),
}

/// All metrics of one run. Serialized flat: the sections present for the scenario kind add
/// their keys to the top level.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunMetrics {
    /// Scenario name.
    pub scenario: String,
    /// Scenario kind (CLI name).
    pub kind: String,
    /// Simulated time covered by the trace.
    pub duration_s: f64,
    /// On-center weave metrics.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub on_center: Option<OnCenterMetrics>,
    /// Double lane change metrics.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub double_lane_change: Option<DoubleLaneChangeMetrics>,
    /// Static-steering metrics.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub static_steering: Option<StaticSteeringMetrics>,
    /// Return-to-center metrics.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub return_to_center: Option<ReturnMetrics>,
    /// Course summary.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub course: Option<CourseMetrics>,
    /// Sine-steer frequency response.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub sine_steer: Option<SineSteerMetrics>,
    /// Brake-in-turn combined acceleration.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub brake_in_turn: Option<BrakeInTurnMetrics>,
    /// Intensity tracking (personalized controller only).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub tracking: Option<TrackingMetrics>,
    /// Felt torque, at the 1 kHz loop rate: set by the run itself
    /// ([`crate::runner::run_scenario`]), since a logged trace may be decimated; `None` from
    /// [`compute`] alone.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub felt_torque: Option<FeltTorqueMetrics>,
}

impl RunMetrics {
    /// The test's own peak torsion-bar torque, where it has one: the static test's peak, the
    /// double lane change's maximum, the on-center torque at 0.1 g.
    pub fn peak_torque_nm(&self) -> Option<f64> {
        if let Some(s) = &self.static_steering {
            return Some(s.peak_torque_nm);
        }
        if let Some(d) = &self.double_lane_change {
            return Some(d.max_torque_nm);
        }
        self.on_center.as_ref().and_then(|o| o.torque_at_0p1g_nm)
    }

    /// Pretty JSON (non-finite numbers become `null`).
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|_| "{}".to_string())
    }
}

/// Computes the metrics of `scenario` from its `trace`. `footprint` is used for cone checks.
pub fn compute(
    scenario: &Scenario,
    trace: &[Sample],
    footprint: &VehicleFootprint,
) -> Result<RunMetrics, MetricsError> {
    let start = scenario.analysis_start_s;
    let end = scenario.analysis_end_s;
    let window: Vec<Sample> = trace
        .iter()
        .filter(|s| s.time_s >= start && s.time_s <= end)
        .copied()
        .collect();
    if window.is_empty() {
        return Err(MetricsError::EmptyTrace(start));
    }
    let col = |f: fn(&Sample) -> f64| window.iter().map(f).collect::<Vec<f64>>();
    let mut m = RunMetrics {
        scenario: scenario.name.clone(),
        kind: scenario.kind.name().to_string(),
        duration_s: trace.last().map_or(0.0, |s| s.time_s) - trace[0].time_s,
        on_center: None,
        double_lane_change: None,
        static_steering: None,
        return_to_center: None,
        course: None,
        sine_steer: None,
        brake_in_turn: None,
        tracking: tracking::tracking_metrics(&window),
        felt_torque: None,
    };
    match scenario.kind {
        ScenarioKind::OnCenter => {
            m.on_center = Some(on_center::on_center_metrics(
                &col(|s| s.torsion_bar_torque_nm),
                &col(|s| s.lateral_accel_mps2),
                &col(|s| s.steering_wheel_angle_rad),
                &col(|s| s.steering_wheel_rate_radps),
            ));
        }
        ScenarioKind::Dlc => {
            m.double_lane_change = Some(double_lane_change::double_lane_change_metrics(
                &window,
                &scenario.cones,
                footprint,
            )?);
        }
        ScenarioKind::Static => {
            m.static_steering = Some(static_steering::static_steering_metrics(
                &col(|s| s.torsion_bar_torque_nm),
                &col(|s| s.steering_wheel_angle_rad),
            ));
        }
        ScenarioKind::Return => {
            let release = scenario.release_time_s().ok_or(MetricsError::NoRelease)?;
            let time: Vec<f64> = trace.iter().map(|s| s.time_s).collect();
            let angle: Vec<f64> = trace.iter().map(|s| s.steering_wheel_angle_rad).collect();
            m.return_to_center = Some(return_to_center::return_metrics(&time, &angle, release)?);
        }
        ScenarioKind::Course => {
            if let Some(path) = &scenario.path {
                m.course = Some(course::course_metrics(&window, path));
            }
        }
        ScenarioKind::SineSteer => {
            let f = crate::scenario::sine_steer::sine_frequency_hz(scenario)
                .ok_or(MetricsError::NoSinusoid)?;
            m.sine_steer = Some(
                sine_steer::sine_steer_metrics(
                    &col(|s| s.time_s),
                    &col(|s| s.steering_wheel_angle_rad),
                    &col(|s| s.yaw_rate_radps),
                    &col(|s| s.lateral_accel_mps2),
                    f,
                )
                .ok_or(MetricsError::NoSinusoid)?,
            );
        }
        ScenarioKind::BrakeInTurn => {
            let brake_at_s = match scenario.speed_control {
                crate::scenario::SpeedControl::CruiseThenBrake { brake_at_s, .. } => brake_at_s,
                _ => f64::INFINITY,
            };
            m.brake_in_turn = Some(brake_in_turn::brake_in_turn_metrics(
                &col(|s| s.time_s),
                &col(|s| s.longitudinal_accel_mps2),
                &col(|s| s.lateral_accel_mps2),
                brake_at_s,
            ));
        }
    }
    Ok(m)
}
