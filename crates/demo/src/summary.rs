//! `summary.json`: every number the demo measured, unit-suffixed keys (accuracies and ratios are
//! fractions 0..1), deterministic for a seed (wall-clock times go to `timings.json` instead).

use serde::Serialize;
use steerfeel_core::recognizer::N_STYLES;
use steerfeel_sim::metrics::RunMetrics;
use steerfeel_sim::population::DriverRun;
use steerfeel_style::{PopulationRow, StyleCounts};

use steerfeel_sim::margin_sweep::{MarginsTable, Schedule};

use crate::feel_runs::{pid_vs_mpc, Controller, FeelRun, StepStatus};
use crate::population::simulated_s;
use crate::recognition::{Offline, Online};
use crate::DemoConfig;

/// Version of the `summary.json` layout.
pub const SUMMARY_FORMAT_VERSION: u32 = 1;

/// Counts per style of a population.
fn style_counts(runs: &[DriverRun]) -> StyleCounts {
    let mut c = StyleCounts::default();
    runs.iter().for_each(|r| c.add(r.params.style));
    c
}

/// The training population.
#[derive(Debug, Clone, Serialize)]
pub struct PopulationSummary {
    /// Drivers.
    pub drivers: usize,
    /// Drivers per latent style.
    pub drivers_per_style: StyleCounts,
    /// Seed of the draw.
    pub seed: u64,
    /// Simulated time driven, all drivers.
    pub simulated_s: f64,
}

/// The offline model.
#[derive(Debug, Clone, Serialize)]
pub struct OfflineSummary {
    /// Steering events found.
    pub events_total: usize,
    /// Events kept by screening.
    pub events_kept: usize,
    /// Share of the scaled variance along each principal axis.
    pub explained_variance_ratio: Vec<f64>,
    /// Share the three used components keep.
    pub retained_variance_ratio: f64,
    /// FCM iterations.
    pub fcm_iterations: usize,
    /// FCM met its tolerance.
    pub fcm_converged: bool,
    /// FCM hard-label counts.
    pub cluster_sizes: StyleCounts,
    /// Fraction of kept events whose FCM label equals their driver's latent style.
    pub fcm_agreement_with_truth: Option<f64>,
    /// Latent truth (rows) against FCM label (columns).
    pub truth_vs_fcm_confusion: Option<[[usize; N_STYLES]; N_STYLES]>,
    /// Network training samples.
    pub training_samples: usize,
    /// Held-out samples per FCM class.
    pub held_out_per_style: StyleCounts,
    /// Network accuracy against FCM labels, training samples.
    pub training_accuracy: f64,
    /// Network accuracy against FCM labels, held-out samples (the paper's Fig. 2: 100 %).
    pub held_out_accuracy: f64,
    /// FCM label (rows) against network (columns), held-out samples.
    pub held_out_confusion: [[usize; N_STYLES]; N_STYLES],
}

/// The online check on new drivers.
#[derive(Debug, Clone, Serialize)]
pub struct OnlineSummary {
    /// `once` (the paper's one-shot recognition).
    pub mode: &'static str,
    /// Drivers.
    pub drivers: usize,
    /// Drivers per latent style.
    pub drivers_per_style: StyleCounts,
    /// Seed of their draw.
    pub seed: u64,
    /// Drivers without any steering event.
    pub drivers_without_event: usize,
    /// Fraction recognized as the FCM label of their first event (the paper's Fig. 3: 95 %).
    pub accuracy_vs_fcm: f64,
    /// Fraction recognized as their latent style.
    pub accuracy_vs_truth: f64,
    /// FCM label (rows) against recognized (columns).
    pub confusion_vs_fcm: [[usize; N_STYLES]; N_STYLES],
    /// Latent truth (rows) against recognized (columns).
    pub confusion_vs_truth: [[usize; N_STYLES]; N_STYLES],
    /// Per driver.
    pub rows: Vec<PopulationRow>,
}

/// One feel run: its key and every metric of the run.
#[derive(Debug, Clone, Serialize)]
pub struct RunRow {
    /// Driver and feel style.
    pub style: &'static str,
    /// Road name.
    pub road: &'static str,
    /// Road friction.
    pub mu: f64,
    /// Controller.
    pub controller: &'static str,
    /// Scenario speed, km/h.
    pub speed_kph: f64,
    /// Controller step status counts.
    #[serde(flatten)]
    pub status: StepStatus,
    /// The run's metrics (scenario, kind and the kind's metric set).
    #[serde(flatten)]
    pub metrics: RunMetrics,
}

/// PID against MPC on one run.
#[derive(Debug, Clone, Serialize)]
pub struct PidMpcSummary {
    /// Style.
    pub style: &'static str,
    /// Test.
    pub kind: &'static str,
    /// Road.
    pub road: &'static str,
    /// PID intensity tracking RMS error, m/s^2.
    pub pid_ay_tracking_rms_mps2: Option<f64>,
    /// MPC intensity tracking RMS error, m/s^2.
    pub mpc_ay_tracking_rms_mps2: Option<f64>,
    /// PID normalized RMS error.
    pub pid_ay_tracking_nrmse: Option<f64>,
    /// MPC normalized RMS error.
    pub mpc_ay_tracking_nrmse: Option<f64>,
}

/// The tuning sweep and its verdicts.
#[derive(Debug, Clone, Serialize)]
pub struct TuningSummary {
    /// Smallest gain margin of our schedule, hands off or on, dB.
    pub ours_min_gain_margin_db: f64,
    /// Smallest phase margin of our schedule, deg.
    pub ours_min_phase_margin_deg: f64,
    /// Our schedule is stable with >= 6 dB and >= 45 deg at every speed.
    pub ours_meets_criteria: bool,
    /// The same for Table 2.
    pub table2_min_gain_margin_db: f64,
    /// Table 2's smallest phase margin, deg.
    pub table2_min_phase_margin_deg: f64,
    /// Table 2 meets the criteria at every speed.
    pub table2_meets_criteria: bool,
    /// Speeds where Table 2 misses them, km/h.
    pub table2_failing_speeds_kph: Vec<f64>,
    /// Every speed.
    #[serde(flatten)]
    pub table: MarginsTable,
}

/// Headline numbers.
#[derive(Debug, Clone, Serialize)]
pub struct Headline {
    /// Offline held-out accuracy.
    pub offline_held_out_accuracy: f64,
    /// Online accuracy against FCM labels.
    pub online_accuracy_vs_fcm: f64,
    /// Online accuracy against latent truth.
    pub online_accuracy_vs_truth: f64,
    /// Largest PID intensity-tracking NRMSE over the feel runs that have a target.
    pub worst_pid_ay_tracking_nrmse: Option<f64>,
    /// Largest MPC intensity-tracking NRMSE.
    pub worst_mpc_ay_tracking_nrmse: Option<f64>,
    /// Smallest phase margin of our schedule, deg.
    pub min_phase_margin_deg: f64,
    /// Smallest gain margin of our schedule, dB.
    pub min_gain_margin_db: f64,
}

/// All of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Layout version.
    pub format_version: u32,
    /// Demo seed.
    pub seed: u64,
    /// Whether `--quick` was given.
    pub quick: bool,
    /// Headline numbers.
    pub headline: Headline,
    /// Training population.
    pub population: PopulationSummary,
    /// Offline model.
    pub offline: OfflineSummary,
    /// Online check.
    pub online: OnlineSummary,
    /// Every feel run, plan order.
    pub feel_runs: Vec<RunRow>,
    /// PID against MPC.
    pub pid_vs_mpc: Vec<PidMpcSummary>,
    /// Tuning margins.
    pub tuning: TuningSummary,
}

fn worst_nrmse(runs: &[FeelRun], controller: Controller) -> Option<f64> {
    runs.iter()
        .filter(|r| r.key.controller == controller)
        .filter_map(|r| r.metrics.tracking.and_then(|t| t.ay_tracking_nrmse))
        .fold(None, |acc: Option<f64>, x| {
            Some(acc.map_or(x, |a| a.max(x)))
        })
}

impl Summary {
    /// Collects every stage's numbers.
    pub fn new(
        config: &DemoConfig,
        training: &[DriverRun],
        offline: &Offline,
        online: &Online,
        runs: &[FeelRun],
        margins: &MarginsTable,
    ) -> Self {
        let r = &offline.report;
        let s = &online.score;
        let tuning = TuningSummary {
            ours_min_gain_margin_db: margins.min_gain_margin_db(Schedule::Ours),
            ours_min_phase_margin_deg: margins.min_phase_margin_deg(Schedule::Ours),
            ours_meets_criteria: margins.meets_criteria(Schedule::Ours),
            table2_min_gain_margin_db: margins.min_gain_margin_db(Schedule::Table2),
            table2_min_phase_margin_deg: margins.min_phase_margin_deg(Schedule::Table2),
            table2_meets_criteria: margins.meets_criteria(Schedule::Table2),
            table2_failing_speeds_kph: margins.failing_speeds_kph(Schedule::Table2),
            table: margins.clone(),
        };
        let mut drivers_new = StyleCounts::default();
        s.rows
            .iter()
            .filter_map(|row| row.truth_style)
            .for_each(|t| drivers_new.add(t));
        Summary {
            format_version: SUMMARY_FORMAT_VERSION,
            seed: config.seed,
            quick: config.quick,
            headline: Headline {
                offline_held_out_accuracy: r.held_out_accuracy,
                online_accuracy_vs_fcm: s.accuracy_vs_fcm,
                online_accuracy_vs_truth: s.accuracy_vs_truth,
                worst_pid_ay_tracking_nrmse: worst_nrmse(runs, Controller::Pid),
                worst_mpc_ay_tracking_nrmse: worst_nrmse(runs, Controller::Mpc),
                min_phase_margin_deg: tuning.ours_min_phase_margin_deg,
                min_gain_margin_db: tuning.ours_min_gain_margin_db,
            },
            population: PopulationSummary {
                drivers: training.len(),
                drivers_per_style: style_counts(training),
                seed: config.seed,
                simulated_s: simulated_s(training),
            },
            offline: OfflineSummary {
                events_total: r.events_total,
                events_kept: r.events_kept,
                explained_variance_ratio: r.explained_variance_ratio.clone(),
                retained_variance_ratio: r.retained_variance_ratio,
                fcm_iterations: r.fcm_iterations,
                fcm_converged: r.fcm_converged,
                cluster_sizes: r.cluster_sizes,
                fcm_agreement_with_truth: r.fcm_agreement_with_truth,
                truth_vs_fcm_confusion: r.truth_vs_fcm_confusion,
                training_samples: r.training_samples,
                held_out_per_style: r.held_out_per_style,
                training_accuracy: r.training_accuracy,
                held_out_accuracy: r.held_out_accuracy,
                held_out_confusion: r.held_out_confusion,
            },
            online: OnlineSummary {
                mode: s.mode,
                drivers: s.drivers,
                drivers_per_style: drivers_new,
                seed: config.new_driver_seed(),
                drivers_without_event: s.drivers_without_event,
                accuracy_vs_fcm: s.accuracy_vs_fcm,
                accuracy_vs_truth: s.accuracy_vs_truth,
                confusion_vs_fcm: online.confusion_vs_fcm,
                confusion_vs_truth: s.confusion_vs_truth,
                rows: s.rows.clone(),
            },
            feel_runs: runs
                .iter()
                .map(|f| RunRow {
                    style: f.key.style.name(),
                    road: f.key.road.name(),
                    mu: f.key.road.mu,
                    controller: f.key.controller.name(),
                    speed_kph: f.speed_mps * 3.6,
                    status: f.status.clone(),
                    metrics: f.metrics.clone(),
                })
                .collect(),
            pid_vs_mpc: pid_vs_mpc(runs)
                .iter()
                .map(|row| {
                    let t = |f: &FeelRun| f.metrics.tracking;
                    PidMpcSummary {
                        style: row.pid.key.style.name(),
                        kind: row.pid.key.kind.name(),
                        road: row.pid.key.road.name(),
                        pid_ay_tracking_rms_mps2: t(row.pid).map(|m| m.ay_tracking_rms_mps2),
                        mpc_ay_tracking_rms_mps2: t(row.mpc).map(|m| m.ay_tracking_rms_mps2),
                        pid_ay_tracking_nrmse: t(row.pid).and_then(|m| m.ay_tracking_nrmse),
                        mpc_ay_tracking_nrmse: t(row.mpc).and_then(|m| m.ay_tracking_nrmse),
                    }
                })
                .collect(),
            tuning,
        }
    }

    /// Pretty JSON (non-finite numbers become `null`).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|_| "{}".to_string())
    }
}
