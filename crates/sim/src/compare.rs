//! PID against MPC position tracking (the paper's §4, Fig. 12): the same personalized controller
//! with either tracker, per style and scenario, with the compute cost of each step measured inside
//! the run.

use crate::controller::timed::{StepTimes, Timed};
use crate::controller::{EpsController, PersonalizedController, PersonalizedMpcController};
use crate::driver::style_params::StyleParams;
use crate::plant::PlantConfig;
use crate::runner::{driver_context, run_scenario, RunError, RunSpec};
use crate::scenario::{standard_scenario, ScenarioError, ScenarioKind};
use crate::trace::Trace;
use serde::Serialize;
use steerfeel_core::Style;

/// The steering-position tracker of the personalized controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Tracker {
    /// Speed-scheduled PID (Table 2).
    Pid,
    /// Linear MPC with the PID as fallback.
    Mpc,
}

impl Tracker {
    /// Both, PID first.
    pub const ALL: [Tracker; 2] = [Tracker::Pid, Tracker::Mpc];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Tracker::Pid => "pid",
            Tracker::Mpc => "mpc",
        }
    }

    /// The personalized controller with this tracker, calibrated for `plant`, feel `style`.
    pub fn controller(
        self,
        plant: &PlantConfig,
        style: Style,
    ) -> Result<Box<dyn EpsController>, crate::controller::personalized_mpc::PersonalizedMpcError>
    {
        let cal = steerfeel_core::Calibration::for_vehicle(
            &crate::controller::personalized::core_vehicle_parameters(plant),
        );
        self.controller_with(&cal, plant, style)
    }

    /// The same on an explicit core calibration (`plant` is the MPC's prediction model).
    pub fn controller_with(
        self,
        calibration: &steerfeel_core::Calibration,
        plant: &PlantConfig,
        style: Style,
    ) -> Result<Box<dyn EpsController>, crate::controller::personalized_mpc::PersonalizedMpcError>
    {
        Ok(match self {
            Tracker::Pid => Box::new(PersonalizedController::new(calibration, style)?),
            Tracker::Mpc => Box::new(PersonalizedMpcController::with_calibration(
                calibration,
                plant,
                style,
            )?),
        })
    }
}

/// One run of the comparison.
#[derive(Debug, Clone, Serialize)]
pub struct CompareRow {
    /// Feel style (the driver has the same style).
    pub style: &'static str,
    /// Scenario kind name.
    pub scenario: &'static str,
    /// Tracker.
    pub tracker: Tracker,
    /// Road friction.
    pub mu: f64,
    /// RMS intensity error over peak target.
    pub ay_tracking_nrmse: Option<f64>,
    /// RMS intensity error, m/s^2.
    pub ay_tracking_rms_mps2: Option<f64>,
    /// On-center torque gradient at 0 g (on-center only).
    pub torque_gradient_0g_nm_per_g: Option<f64>,
    /// Cones hit (double lane change only).
    pub cones_hit: Option<usize>,
    /// Peak |torsion-bar torque|, Nm.
    pub max_torque_nm: f64,
    /// Median controller step time, µs.
    pub step_us_median: f64,
    /// 99th percentile step time, µs.
    pub step_us_p99: f64,
    /// Largest step time, µs.
    pub step_us_max: f64,
    /// Steps whose MPC solve fell back to the PID (0 for the PID).
    pub mpc_fallback_steps: u64,
    /// Steps the core controller spent faulted or recovering (output ramping to zero).
    pub core_fault_steps: u64,
    /// Largest |assist torque|, Nm.
    pub max_assist_nm: f64,
    /// Largest |assist rate|, Nm/s (from consecutive logged samples at 1 kHz).
    pub max_assist_rate_nm_per_s: f64,
}

/// Why a comparison run failed.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// The scenario could not be built.
    #[error("scenario: {0}")]
    Scenario(#[from] ScenarioError),
    /// The run failed.
    #[error("run: {0}")]
    Run(#[from] RunError),
    /// The controller could not be built.
    #[error("controller: {0}")]
    Controller(String),
}

/// The scenarios of the comparison: double lane change, on-center and static steering.
pub const COMPARE_SCENARIOS: [ScenarioKind; 3] = [
    ScenarioKind::Dlc,
    ScenarioKind::OnCenter,
    ScenarioKind::Static,
];

/// Runs one style, scenario and tracker, logging at 1 kHz so the assist rate is exact.
pub fn compare_one(
    plant: &PlantConfig,
    style: Style,
    kind: ScenarioKind,
    tracker: Tracker,
) -> Result<(CompareRow, Trace), CompareError> {
    let driver = StyleParams::typical(style);
    let ctx = driver_context(&plant.vehicle);
    let scenario = standard_scenario(kind, &ctx, &driver, None)?;
    let steps = (scenario.duration_s * 1000.0).ceil() as usize + 1;
    let spec = RunSpec {
        scenario,
        plant: plant.clone(),
        style: driver,
        seed: 1,
        log_rate_hz: 1000.0,
        sensors: crate::sensors::SensorConfig::default(),
    };
    let (result, times, (fallbacks, faults)) = match tracker {
        Tracker::Pid => {
            let c = PersonalizedController::for_plant(plant, style)
                .map_err(|e| CompareError::Controller(e.to_string()))?;
            run_timed(&spec, c, steps, |c| (0, c.fault_steps()))?
        }
        Tracker::Mpc => {
            let c = PersonalizedMpcController::for_plant(plant, style)
                .map_err(|e| CompareError::Controller(e.to_string()))?;
            run_timed(&spec, c, steps, |c| (c.counts().fallback, c.fault_steps()))?
        }
    };
    let m = &result.metrics;
    let tr = &result.trace;
    let max_torque = tr
        .iter()
        .fold(0.0f64, |a, s| a.max(s.torsion_bar_torque_nm.abs()));
    let max_assist = tr
        .iter()
        .fold(0.0f64, |a, s| a.max(s.assist_torque_nm.abs()));
    let max_rate = tr.windows(2).fold(0.0f64, |a, w| {
        let dt = w[1].time_s - w[0].time_s;
        if dt > 0.0 {
            a.max(((w[1].assist_torque_nm - w[0].assist_torque_nm) / dt).abs())
        } else {
            a
        }
    });
    let row = CompareRow {
        style: style.name(),
        scenario: kind.name(),
        tracker,
        mu: plant.road.mu,
        ay_tracking_nrmse: m.tracking.and_then(|t| t.ay_tracking_nrmse),
        ay_tracking_rms_mps2: m.tracking.map(|t| t.ay_tracking_rms_mps2),
        torque_gradient_0g_nm_per_g: m.on_center.and_then(|o| o.torque_gradient_0g_nm_per_g),
        cones_hit: m.double_lane_change.map(|d| d.cones_hit),
        max_torque_nm: max_torque,
        step_us_median: times.median_us,
        step_us_p99: times.p99_us,
        step_us_max: times.max_us,
        mpc_fallback_steps: fallbacks,
        core_fault_steps: faults,
        max_assist_nm: max_assist,
        max_assist_rate_nm_per_s: max_rate,
    };
    Ok((row, result.trace))
}

fn run_timed<C: EpsController>(
    spec: &RunSpec,
    controller: C,
    steps: usize,
    counts: impl Fn(&C) -> (u64, u64),
) -> Result<(crate::runner::RunResult, StepTimes, (u64, u64)), CompareError> {
    let mut timed = Timed::new(controller, steps);
    let result = run_scenario(spec, &mut timed)?;
    let times = timed.times().unwrap_or(StepTimes {
        steps: 0,
        median_us: f64::NAN,
        p99_us: f64::NAN,
        max_us: f64::NAN,
    });
    Ok((result, times, counts(timed.inner())))
}

/// MPC over PID ratios of one style and scenario.
#[derive(Debug, Clone, Serialize)]
pub struct CompareRatio {
    /// Style.
    pub style: &'static str,
    /// Scenario.
    pub scenario: &'static str,
    /// MPC nrmse minus PID nrmse.
    pub nrmse_difference: Option<f64>,
    /// MPC gradient over PID gradient.
    pub gradient_ratio: Option<f64>,
    /// MPC median step time over PID's.
    pub step_time_ratio_median: f64,
    /// MPC p99 step time over PID's.
    pub step_time_ratio_p99: f64,
}

/// Pairs each PID row with the MPC row of the same style and scenario.
pub fn ratios(rows: &[CompareRow]) -> Vec<CompareRatio> {
    let mut out = Vec::new();
    for pid in rows.iter().filter(|r| r.tracker == Tracker::Pid) {
        let Some(mpc) = rows.iter().find(|r| {
            r.tracker == Tracker::Mpc && r.style == pid.style && r.scenario == pid.scenario
        }) else {
            continue;
        };
        out.push(CompareRatio {
            style: pid.style,
            scenario: pid.scenario,
            nrmse_difference: pid
                .ay_tracking_nrmse
                .zip(mpc.ay_tracking_nrmse)
                .map(|(p, m)| m - p),
            gradient_ratio: pid
                .torque_gradient_0g_nm_per_g
                .zip(mpc.torque_gradient_0g_nm_per_g)
                .map(|(p, m)| m / p),
            step_time_ratio_median: mpc.step_us_median / pid.step_us_median,
            step_time_ratio_p99: mpc.step_us_p99 / pid.step_us_p99,
        });
    }
    out
}
