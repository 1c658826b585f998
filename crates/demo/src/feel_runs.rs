//! Stage (d): for each style, the standard tests (static, double lane change, on-center,
//! return-to-center) with the personalized controller (PID and MPC trackers) and the baseline, on
//! each road, through `steerfeel_sim::runner::run_scenario` ([`crate::run_pool::run_all`] spreads
//! them over worker threads).
//!
//! Every controller step is timed (`steerfeel_sim`'s `Timed`, mean and longest, in
//! `timings.json`). The report's PID-against-MPC table (Fig. 12) comes from `steerfeel_sim::compare`
//! ([`crate::run_pool::compare_rows`], the `steerfeel compare` runs: 1 kHz logging, median and p99
//! step times, run one at a time); the deterministic PID/MPC rows of `summary.json` pair this
//! module's own runs ([`pid_vs_mpc`]).

use steerfeel_core::Style;
use steerfeel_sim::controller::personalized::CONTROL_PERIOD_S;
use steerfeel_sim::controller::timed::Timed;
use steerfeel_sim::controller::{
    BaselineController, EpsController, PersonalizedController, PersonalizedMpcController,
};
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::metrics::RunMetrics;
use steerfeel_sim::runner::{driver_context, run_scenario, RunResult, RunSpec};
use steerfeel_sim::scenario::{standard_scenario, ScenarioError, ScenarioKind};
use steerfeel_sim::trace::Trace;
use steerfeel_sim::vehicle::RoadSurface;

use crate::error::BoxedError;
use crate::plant;

/// The tests of the feel runs, in report order.
pub const TESTS: [ScenarioKind; 4] = [
    ScenarioKind::Static,
    ScenarioKind::Dlc,
    ScenarioKind::OnCenter,
    ScenarioKind::Return,
];

/// Logging rate of the feel runs.
pub const LOG_RATE_HZ: f64 = 100.0;

/// Which controller a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Controller {
    /// The conventional boost-curve controller.
    Baseline,
    /// The personalized controller with its PID position loop.
    Pid,
    /// The personalized controller with the MPC position tracker.
    Mpc,
}

impl Controller {
    /// Name in tables and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Controller::Baseline => "baseline",
            Controller::Pid => "personalized-pid",
            Controller::Mpc => "personalized-mpc",
        }
    }
}

/// One run of the plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunKey {
    /// The driver's style and the personalized controller's feel style.
    pub style: Style,
    /// The test.
    pub kind: ScenarioKind,
    /// The road.
    pub road: RoadSurface,
    /// The controller.
    pub controller: Controller,
}

/// Wall-clock cost of the controller's steps.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepTiming {
    /// Steps taken.
    pub steps: u64,
    /// Mean time per step, microseconds.
    pub mean_us: f64,
    /// Longest step, microseconds.
    pub max_us: f64,
}

/// How the personalized controller's steps went (deterministic, unlike [`StepTiming`]).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct StepStatus {
    /// Steps the core spent in a fault or recovering (output ramping to zero).
    pub core_fault_steps: u64,
    /// Steps whose output the limiter clipped.
    pub limited_steps: u64,
    /// MPC steps that fell back to the PID.
    pub mpc_fallback_steps: u64,
    /// The first input fault the core reported (PID runs), e.g. `TorsionBarTorque OutOfRange`.
    pub first_fault: Option<String>,
    /// Time of that fault, s.
    pub first_fault_time_s: Option<f64>,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct FeelRun {
    /// What was run.
    pub key: RunKey,
    /// Its metrics.
    pub metrics: RunMetrics,
    /// Its trace at [`LOG_RATE_HZ`].
    pub trace: Trace,
    /// Controller step timing (measured, not deterministic).
    pub timing: StepTiming,
    /// Controller status counts (personalized controllers; zero for the baseline).
    pub status: StepStatus,
    /// Scenario speed, m/s.
    pub speed_mps: f64,
}

/// The run plan: every style x road x test with the baseline and the PID tracker, and the MPC
/// tracker for `mpc_styles`.
pub fn plan(roads: &[RoadSurface], mpc_styles: &[Style]) -> Vec<RunKey> {
    let mut keys = Vec::new();
    for style in Style::ALL {
        for &road in roads {
            for kind in TESTS {
                let mut controllers = vec![Controller::Baseline, Controller::Pid];
                if mpc_styles.contains(&style) {
                    controllers.push(Controller::Mpc);
                }
                for controller in controllers {
                    keys.push(RunKey {
                        style,
                        kind,
                        road,
                        controller,
                    });
                }
            }
        }
    }
    keys
}

/// The spec of one run: the `paper` vehicle on the key's road, a driver with the style's typical
/// latent parameters, the standard scenario at its standard speed.
pub fn run_spec(key: &RunKey, seed: u64) -> Result<RunSpec, ScenarioError> {
    let plant = plant(key.road);
    let style = StyleParams::typical(key.style);
    let ctx = driver_context(&plant.vehicle);
    let scenario = standard_scenario(key.kind, &ctx, &style, None)?;
    Ok(RunSpec {
        scenario,
        plant,
        style,
        seed,
        log_rate_hz: LOG_RATE_HZ,
        sensors: steerfeel_sim::sensors::SensorConfig::default(),
    })
}

/// Runs `controller` on `spec` with every step timed.
fn timed_run<C: EpsController>(
    spec: &RunSpec,
    controller: C,
) -> Result<(RunResult, StepTiming, Timed<C>), BoxedError> {
    let steps = (spec.scenario.duration_s / CONTROL_PERIOD_S).ceil() as usize + 1;
    let mut timed = Timed::new(controller, steps);
    let result = run_scenario(spec, &mut timed)?;
    let timing = StepTiming {
        steps: timed.times().map_or(0, |t| t.steps as u64),
        mean_us: timed.mean_us().unwrap_or(0.0),
        max_us: timed.times().map_or(0.0, |t| t.max_us),
    };
    Ok((result, timing, timed))
}

/// Runs one key.
pub fn run_one(key: &RunKey, seed: u64) -> Result<FeelRun, BoxedError> {
    let spec = run_spec(key, seed)?;
    let (result, timing, status) = match key.controller {
        Controller::Baseline => {
            let (r, t, _) = timed_run(&spec, BaselineController::default())?;
            (r, t, StepStatus::default())
        }
        Controller::Pid => {
            let c = PersonalizedController::for_plant(&spec.plant, key.style)?;
            let (r, t, timed) = timed_run(&spec, c)?;
            let c = timed.inner();
            let first = c.first_fault();
            let status = StepStatus {
                core_fault_steps: c.fault_steps(),
                limited_steps: c.limited_steps(),
                mpc_fallback_steps: 0,
                first_fault: first.map(|f| format!("{:?} {:?}", f.fault.field, f.fault.kind)),
                first_fault_time_s: first.map(|f| f.step as f64 * CONTROL_PERIOD_S),
            };
            (r, t, status)
        }
        Controller::Mpc => {
            let c = PersonalizedMpcController::for_plant(&spec.plant, key.style)?;
            let (r, t, timed) = timed_run(&spec, c)?;
            let status = StepStatus {
                core_fault_steps: timed.inner().fault_steps(),
                mpc_fallback_steps: timed.inner().counts().fallback,
                ..StepStatus::default()
            };
            (r, t, status)
        }
    };
    Ok(FeelRun {
        key: *key,
        metrics: result.metrics,
        trace: result.trace,
        timing,
        status,
        speed_mps: spec.scenario.nominal_speed_mps(),
    })
}

/// The run of a key, if it was in the plan.
pub fn find(
    runs: &[FeelRun],
    style: Style,
    kind: ScenarioKind,
    road: RoadSurface,
    controller: Controller,
) -> Option<&FeelRun> {
    runs.iter().find(|r| {
        r.key.style == style
            && r.key.kind == kind
            && r.key.road == road
            && r.key.controller == controller
    })
}

/// One PID-against-MPC row: the same style, test and road with both trackers.
#[derive(Debug, Clone, Copy)]
pub struct PidMpcRow<'a> {
    /// The PID run.
    pub pid: &'a FeelRun,
    /// The MPC run.
    pub mpc: &'a FeelRun,
}

/// Every (style, test, road) run with both trackers.
pub fn pid_vs_mpc(runs: &[FeelRun]) -> Vec<PidMpcRow<'_>> {
    runs.iter()
        .filter(|r| r.key.controller == Controller::Mpc)
        .filter_map(|mpc| {
            find(
                runs,
                mpc.key.style,
                mpc.key.kind,
                mpc.key.road,
                Controller::Pid,
            )
            .map(|pid| PidMpcRow { pid, mpc })
        })
        .collect()
}
