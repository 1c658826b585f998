//! `summary.json`: every number the demo measured, unit-suffixed keys (accuracies and ratios are
//! fractions 0..1), deterministic for a seed (wall-clock times go to `timings.json` instead).

mod sections;

pub use sections::{
    OfflineSummary, OnlineSummary, PidMpcSummary, PopulationSummary, RecognitionSpread, RunRow,
    TuningSummary,
};

use serde::Serialize;
use steerfeel_sim::margin_sweep::MarginsTable;
use steerfeel_sim::population::DriverRun;
use steerfeel_style::StyleCounts;

use crate::feel_runs::{pid_vs_mpc, Controller, FeelRun};
use crate::population::simulated_s;
use crate::recognition::{Offline, Online, SeedRecognition};
use crate::DemoConfig;

/// Version of the `summary.json` layout.
pub const SUMMARY_FORMAT_VERSION: u32 = 1;

/// Counts per style of a population.
fn style_counts(runs: &[DriverRun]) -> StyleCounts {
    let mut c = StyleCounts::default();
    runs.iter().for_each(|r| c.add(r.params.style));
    c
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
    /// Recognition trained and scored on several populations (the demo's seed first), with the
    /// default driver features and the paper's: the spread of the figures above.
    pub recognition_over_seeds: RecognitionSpread,
    /// Every feel run, plan order.
    pub feel_runs: Vec<RunRow>,
    /// PID against MPC.
    pub pid_vs_mpc: Vec<PidMpcSummary>,
    /// Tuning margins.
    pub tuning: TuningSummary,
    /// Margins measured in the closed loop by sine injection (docs/loop-margins.md).
    pub measured_margins: MeasuredMarginsSummary,
}

/// What [`Summary::new`] summarizes: every stage's result.
#[derive(Clone, Copy)]
pub struct SummaryInputs<'a> {
    /// The demo's configuration.
    pub config: &'a DemoConfig,
    /// The training population.
    pub training: &'a [DriverRun],
    /// The offline model.
    pub offline: &'a Offline,
    /// The online check.
    pub online: &'a Online,
    /// Recognition over several populations.
    pub seeds: &'a [SeedRecognition],
    /// The feel runs.
    pub runs: &'a [FeelRun],
    /// The linearized model's margins.
    pub margins: &'a MarginsTable,
    /// The margins measured in the closed loop.
    pub measured: &'a [crate::measured_margins::MeasuredMargin],
}

/// The measured margins and how many conditions meet the bar.
#[derive(Debug, Clone, Serialize)]
pub struct MeasuredMarginsSummary {
    /// Conditions measured.
    pub conditions: usize,
    /// Of them, with gain margins of at least 6 dB and a phase margin of at least 45 deg.
    pub meeting_bar: usize,
    /// Every condition: tracker, hand condition, speed, margins.
    pub rows: Vec<crate::measured_margins::MeasuredMargin>,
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
    pub fn new(inputs: &SummaryInputs) -> Self {
        let SummaryInputs {
            config,
            training,
            offline,
            online,
            seeds,
            runs,
            margins,
            measured,
        } = *inputs;
        let r = &offline.report;
        let s = &online.score;
        let tuning = TuningSummary::new(margins);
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
                features: r.options.features.name(),
                style_effect_sizes: r.style_effect_sizes.clone(),
                events_total: r.events_total,
                events_kept: r.events_kept,
                explained_variance_ratio: r.explained_variance_ratio.clone(),
                retained_variance_ratio: r.retained_variance_ratio,
                fcm_iterations: r.fcm_iterations,
                fcm_converged: r.fcm_converged,
                cluster_sizes: r.cluster_sizes,
                driver_cluster_sizes: r.driver_cluster_sizes,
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
                accuracy_ideal_vs_truth: s.accuracy_ideal_vs_truth,
                continuous_accuracy_vs_truth: online.continuous.accuracy_vs_truth,
                continuous_accuracy_vs_fcm: online.continuous.accuracy_vs_fcm,
                continuous_accuracy_after_events: online.continuous.accuracy_after_events.clone(),
                rows: s.rows.clone(),
            },
            recognition_over_seeds: RecognitionSpread::new(seeds),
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
            measured_margins: MeasuredMarginsSummary {
                conditions: measured.len(),
                meeting_bar: measured.iter().filter(|m| m.meets_bar).count(),
                rows: measured.to_vec(),
            },
        }
    }

    /// Pretty JSON (non-finite numbers become `null`).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|_| "{}".to_string())
    }
}
