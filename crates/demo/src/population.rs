//! Stage (a): a population of drivers (1:2:1 aggressive / normal / conservative) around the
//! recognition course with the baseline controller, kept in memory, and its steering events.

use steerfeel_core::recognizer::SegmentationConfig;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::population::{drive_population, DriverRun};
use steerfeel_sim::trace::recognizer_inputs;
use steerfeel_style::{segment_events, TrainingSample};

use crate::{DemoError, Progress};

/// Drives `count` drivers drawn with `seed` on `threads` threads, reporting each finished driver.
pub fn drive(
    count: usize,
    seed: u64,
    plant: &PlantConfig,
    threads: usize,
    what: &str,
    progress: &dyn Progress,
) -> Result<Vec<DriverRun>, DemoError> {
    progress.begin(what, count);
    let runs = drive_population(count, seed, plant, threads, &|done| progress.advance(done));
    progress.end();
    Ok(runs?)
}

/// Every steering event of every driver, with the driver's id and latent style.
pub fn training_samples(runs: &[DriverRun], seg: &SegmentationConfig) -> Vec<TrainingSample> {
    let mut out = Vec::new();
    for r in runs {
        for e in segment_events(&recognizer_inputs(&r.trace), seg) {
            out.push(TrainingSample {
                features: e.features,
                driver: Some(r.driver.to_string()),
                truth: Some(r.params.style),
            });
        }
    }
    out
}

/// Simulated seconds driven by a population.
pub fn simulated_s(runs: &[DriverRun]) -> f64 {
    runs.iter()
        .map(|r| r.trace.last().map_or(0.0, |s| s.time_s))
        .sum()
}
