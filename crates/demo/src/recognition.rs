//! Stages (b) and (c): the offline recognition model (screening, scaling, PCA, FCM, BPNN) from the
//! training population's events, and the online recognizer, one-shot, on new drivers.

use serde::Serialize;
use steerfeel_core::recognizer::{N_COMPONENTS, N_STYLES};
use steerfeel_core::Style;
use steerfeel_sim::population::DriverRun;
use steerfeel_style::screening::screen_outliers;
use steerfeel_style::train::driver_mean_points;
use steerfeel_style::{
    score_drivers, train, DriverLog, Model, PopulationScore, RecognizerMode, TrainOptions,
    TrainReport,
};

use crate::population::training_samples;
use crate::DemoError;
use steerfeel_sim::trace::recognizer_inputs;

/// One kept training event as the report draws it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectedEvent {
    /// Scaled features projected on the three principal components.
    pub projected: [f64; N_COMPONENTS],
    /// Memberships in the trained clusters, style order.
    pub memberships: [f64; N_STYLES],
    /// FCM label (argmax membership).
    pub label: Style,
    /// The driver's latent style.
    pub truth: Option<Style>,
}

/// One training driver as the report draws it: the mean of its kept events' projected points,
/// the point FCM clustered (with the default `cluster = drivers`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectedDriver {
    /// Mean projected point of the driver's kept events.
    pub projected: [f64; N_COMPONENTS],
    /// FCM label of that point (argmax membership to the trained clusters).
    pub label: Style,
    /// The driver's latent style.
    pub truth: Option<Style>,
}

/// The trained model and what training measured.
#[derive(Debug, Clone)]
pub struct Offline {
    /// The model.
    pub model: Model,
    /// The training report.
    pub report: TrainReport,
    /// The kept events, projected and labelled by the model's clusters.
    pub events: Vec<ProjectedEvent>,
    /// The training drivers with a kept event, in the order they first appear.
    pub drivers: Vec<ProjectedDriver>,
}

/// The options the demo trains with: the library defaults with the demo's seed.
pub fn train_options(seed: u64) -> TrainOptions {
    TrainOptions {
        seed,
        ..TrainOptions::default()
    }
}

/// Trains on every event of the training drivers.
pub fn train_offline(runs: &[DriverRun], seed: u64) -> Result<Offline, DemoError> {
    let options = train_options(seed);
    let samples = training_samples(runs, &options.segmentation);
    let (model, mut report) = train(&samples, &options)?;
    report.drivers = runs.len();
    // What training screened and clustered: the pipeline's input (the driver set by default).
    let all: Vec<_> = samples
        .iter()
        .map(|s| model.input_features(&s.features))
        .collect();
    let kept = screen_outliers(&all, options.outlier_iqr_k).kept;
    let events: Vec<ProjectedEvent> = kept
        .iter()
        .map(|&i| {
            let (label, memberships) = model.fcm_label_of(&all[i]);
            ProjectedEvent {
                projected: model.project(&all[i]),
                memberships,
                label,
                truth: samples[i].truth,
            }
        })
        .collect();
    // Each driver's mean point, as training clustered them.
    let kept_samples: Vec<_> = kept.iter().map(|&i| &samples[i]).collect();
    let projected: Vec<_> = events.iter().map(|e| e.projected).collect();
    let drivers = driver_mean_points(&kept_samples, &projected)?
        .into_iter()
        .map(|(first, point)| ProjectedDriver {
            projected: point,
            label: model.fcm_label_of_point(&point).0,
            truth: first.truth,
        })
        .collect();
    Ok(Offline {
        model,
        report,
        events,
        drivers,
    })
}

/// The online result and the confusion of FCM labels (rows) against the recognizer (columns).
#[derive(Debug, Clone)]
pub struct Online {
    /// Per-driver scores, one-shot (the paper's Flag).
    pub score: PopulationScore,
    /// The same drivers in continuous mode (evidence accumulated over every event).
    pub continuous: PopulationScore,
    /// FCM label of the used events (rows) against recognized style (columns).
    pub confusion_vs_fcm: [[usize; N_STYLES]; N_STYLES],
}

/// Scores `model` over the new drivers' drives in `mode`.
fn score_runs(model: &Model, runs: &[DriverRun], mode: RecognizerMode) -> PopulationScore {
    let inputs: Vec<_> = runs.iter().map(|r| recognizer_inputs(&r.trace)).collect();
    let ids: Vec<String> = runs.iter().map(|r| r.driver.to_string()).collect();
    let logs: Vec<DriverLog> = runs
        .iter()
        .zip(&inputs)
        .zip(&ids)
        .map(|((r, samples), id)| DriverLog {
            driver: id,
            log: &r.log,
            truth: Some(r.params.style),
            ideal: Some(steerfeel_sim::driver::ideal_classifier::ideal_style(
                &r.params,
            )),
            samples,
        })
        .collect();
    score_drivers(model, &logs, mode)
}

/// Runs the one-shot and the continuous recognizer over each new driver's drive.
pub fn recognize_online(model: &Model, runs: &[DriverRun]) -> Online {
    let score = score_runs(model, runs, RecognizerMode::Once);
    Online {
        confusion_vs_fcm: score.confusion_vs_fcm,
        continuous: score_runs(model, runs, RecognizerMode::Continuous),
        score,
    }
}

/// One seed's recognition: trained on one population, scored on new drivers, with the default
/// driver features and the paper's pipeline (its features, FCM over events), one-shot and
/// continuous.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SeedRecognition {
    /// Seed of the training population.
    pub training_seed: u64,
    /// Seed of the new drivers.
    pub new_driver_seed: u64,
    /// Driver features (the default), one-shot, against the latent style.
    pub driver_once_vs_truth: f64,
    /// Driver features, one-shot, against the FCM label of the deciding event.
    pub driver_once_vs_fcm: f64,
    /// Driver features, continuous, against the latent style.
    pub driver_continuous_vs_truth: f64,
    /// The paper's pipeline, one-shot, against the latent style.
    pub paper_once_vs_truth: f64,
    /// The paper's pipeline, continuous, against the latent style.
    pub paper_continuous_vs_truth: f64,
    /// The ideal classifier (latent parameters, generating distributions) on the same drivers.
    pub ideal_vs_truth: Option<f64>,
}

/// Trains both feature sets on `training` (seed `training_seed`) and scores `new`.
pub fn recognize_seed(
    training: &[DriverRun],
    new: &[DriverRun],
    training_seed: u64,
    new_driver_seed: u64,
) -> Result<SeedRecognition, DemoError> {
    let model = |options: TrainOptions| -> Result<Model, DemoError> {
        let samples = training_samples(training, &options.segmentation);
        Ok(train(&samples, &options)?.0)
    };
    let driver = model(train_options(training_seed))?;
    let paper = model(TrainOptions {
        seed: training_seed,
        ..TrainOptions::paper()
    })?;
    let once = score_runs(&driver, new, RecognizerMode::Once);
    Ok(SeedRecognition {
        training_seed,
        new_driver_seed,
        driver_once_vs_truth: once.accuracy_vs_truth,
        driver_once_vs_fcm: once.accuracy_vs_fcm,
        driver_continuous_vs_truth: score_runs(&driver, new, RecognizerMode::Continuous)
            .accuracy_vs_truth,
        paper_once_vs_truth: score_runs(&paper, new, RecognizerMode::Once).accuracy_vs_truth,
        paper_continuous_vs_truth: score_runs(&paper, new, RecognizerMode::Continuous)
            .accuracy_vs_truth,
        ideal_vs_truth: once.accuracy_ideal_vs_truth,
    })
}
