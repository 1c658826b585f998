//! The parts of `summary.json`, one struct per stage.

use serde::Serialize;
use steerfeel_core::recognizer::N_STYLES;
use steerfeel_sim::margin_sweep::{MarginsTable, Schedule};
use steerfeel_sim::metrics::RunMetrics;
use steerfeel_style::{PopulationRow, StyleCounts};

use crate::feel_runs::StepStatus;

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
    /// The features clustered (`driver`, `curve` or `paper`).
    pub features: &'static str,
    /// Per feature, the one-way ANOVA eta^2 of the latent style, Table 1 and clustered value.
    pub style_effect_sizes: Option<Vec<steerfeel_style::FeatureEffect>>,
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
    /// FCM hard-label counts of the kept events.
    pub cluster_sizes: StyleCounts,
    /// Drivers per cluster when FCM clustered the drivers' mean points (the default).
    pub driver_cluster_sizes: Option<StyleCounts>,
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
    /// The ceiling: the ideal classifier (latent parameters, generating distributions) against
    /// the latent style.
    pub accuracy_ideal_vs_truth: Option<f64>,
    /// Continuous mode on the same drivers: accuracy against latent truth after every event.
    pub continuous_accuracy_vs_truth: f64,
    /// Continuous mode: against the plurality FCM label of the events used.
    pub continuous_accuracy_vs_fcm: f64,
    /// Continuous mode: accuracy after 1, 3, 5 and all events.
    pub continuous_accuracy_after_events: Vec<steerfeel_style::AccuracyAfterEvents>,
    /// Per driver.
    pub rows: Vec<PopulationRow>,
}

/// Recognition over several populations: each seed's figures and their mean and least.
#[derive(Debug, Clone, Serialize)]
pub struct RecognitionSpread {
    /// One row per training population, the demo's seed first.
    pub seeds: Vec<crate::recognition::SeedRecognition>,
    /// Mean over the seeds of the driver features' one-shot accuracy against truth.
    pub mean_driver_once_vs_truth: f64,
    /// The least of the same.
    pub min_driver_once_vs_truth: f64,
    /// Mean of the driver features' continuous accuracy against truth.
    pub mean_driver_continuous_vs_truth: f64,
    /// Mean of the driver features' one-shot accuracy against the FCM labels.
    pub mean_driver_once_vs_fcm: f64,
    /// Mean of the paper features' one-shot accuracy against truth.
    pub mean_paper_once_vs_truth: f64,
    /// Mean of the paper features' continuous accuracy against truth.
    pub mean_paper_continuous_vs_truth: f64,
}

impl RecognitionSpread {
    /// The spread of `seeds` (NaN means for none).
    pub fn new(seeds: &[crate::recognition::SeedRecognition]) -> Self {
        let mean = |f: fn(&crate::recognition::SeedRecognition) -> f64| {
            seeds.iter().map(f).sum::<f64>() / seeds.len() as f64
        };
        RecognitionSpread {
            seeds: seeds.to_vec(),
            mean_driver_once_vs_truth: mean(|s| s.driver_once_vs_truth),
            min_driver_once_vs_truth: seeds
                .iter()
                .map(|s| s.driver_once_vs_truth)
                .fold(f64::NAN, f64::min),
            mean_driver_continuous_vs_truth: mean(|s| s.driver_continuous_vs_truth),
            mean_driver_once_vs_fcm: mean(|s| s.driver_once_vs_fcm),
            mean_paper_once_vs_truth: mean(|s| s.paper_once_vs_truth),
            mean_paper_continuous_vs_truth: mean(|s| s.paper_continuous_vs_truth),
        }
    }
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

impl TuningSummary {
    /// The verdicts of `margins` for both schedules, and the sweep itself.
    pub fn new(margins: &MarginsTable) -> Self {
        TuningSummary {
            ours_min_gain_margin_db: margins.min_gain_margin_db(Schedule::Ours),
            ours_min_phase_margin_deg: margins.min_phase_margin_deg(Schedule::Ours),
            ours_meets_criteria: margins.meets_criteria(Schedule::Ours),
            table2_min_gain_margin_db: margins.min_gain_margin_db(Schedule::Table2),
            table2_min_phase_margin_deg: margins.min_phase_margin_deg(Schedule::Table2),
            table2_meets_criteria: margins.meets_criteria(Schedule::Table2),
            table2_failing_speeds_kph: margins.failing_speeds_kph(Schedule::Table2),
            table: margins.clone(),
        }
    }
}
