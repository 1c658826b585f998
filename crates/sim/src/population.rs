//! Recognition data acquisition: a population of drivers, 1:2:1 aggressive / normal / conservative,
//! each driving the eleven-curve course with the baseline controller. Writes one CSV log per driver
//! and `truth.csv` with each driver's latent style and parameters.

use crate::controller::BaselineController;
use crate::driver::style_params::StyleParams;
use crate::plant::PlantConfig;
use crate::runner::{run_scenario, RunError, RunSpec};
use crate::scenario::course::course_for_driver;
use crate::scenario::ScenarioError;
use crate::trace::{trace_to_csv, CsvColumns, Trace};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use steerfeel_io::{write_atomic, WriteError};

/// Logging rate of population logs: 50 Hz keeps a 10-minute drive at 30 000 rows.
pub const POPULATION_LOG_RATE_HZ: f64 = 50.0;

/// Why a population could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PopulationError {
    /// The count is zero.
    #[error("--drivers must be at least 1")]
    NoDrivers,
    /// The course could not be built.
    #[error("course: {0}")]
    Scenario(#[from] ScenarioError),
    /// A run failed.
    #[error("driver {driver}: {source}")]
    Run {
        /// Driver index.
        driver: usize,
        /// Why.
        source: RunError,
    },
    /// A worker thread died before reporting its driver.
    #[error("driver {driver}: the worker thread stopped before finishing")]
    Lost {
        /// Driver index.
        driver: usize,
    },
    /// A file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// One driver of a population and the trace of its drive.
#[derive(Debug, Clone)]
pub struct DriverRun {
    /// Index in the population, from 0.
    pub driver: usize,
    /// Latent parameters (ground truth).
    pub params: StyleParams,
    /// Log file name (inside the output directory).
    pub log: String,
    /// The drive.
    pub trace: Trace,
}

/// Drives `count` drivers drawn with `seed` around the course, on up to `threads` threads.
/// `progress` is called once per finished driver with the number done so far.
pub fn drive_population(
    count: usize,
    seed: u64,
    plant: &PlantConfig,
    threads: usize,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<DriverRun>, PopulationError> {
    drive_drivers(
        &StyleParams::population(count, seed),
        seed,
        plant,
        threads,
        progress,
    )
}

/// Drives the given drivers around the course (see [`drive_population`]); driver `i`'s noise is
/// seeded with `seed * 1000 + i`.
pub fn drive_drivers(
    drivers: &[StyleParams],
    seed: u64,
    plant: &PlantConfig,
    threads: usize,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<DriverRun>, PopulationError> {
    if drivers.is_empty() {
        return Err(PopulationError::NoDrivers);
    }
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<DriverRun, PopulationError>>>> =
        Mutex::new((0..drivers.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..threads.clamp(1, drivers.len()) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                if i >= drivers.len() {
                    break;
                }
                let r = drive_one(i, &drivers[i], seed, plant);
                if let Ok(mut slots) = results.lock() {
                    slots[i] = Some(r);
                }
                progress(done.fetch_add(1, Ordering::SeqCst) + 1);
            });
        }
    });
    let slots = results.into_inner().unwrap_or_default();
    slots
        .into_iter()
        .enumerate()
        .map(|(i, r)| r.unwrap_or(Err(PopulationError::Lost { driver: i })))
        .collect()
}

fn drive_one(
    i: usize,
    params: &StyleParams,
    seed: u64,
    plant: &PlantConfig,
) -> Result<DriverRun, PopulationError> {
    let spec = RunSpec {
        scenario: course_for_driver(params)?,
        plant: plant.clone(),
        style: *params,
        seed: seed.wrapping_mul(1000).wrapping_add(i as u64),
        log_rate_hz: POPULATION_LOG_RATE_HZ,
        sensors: crate::sensors::SensorConfig::default(),
    };
    let mut controller = BaselineController::default();
    let result = run_scenario(&spec, &mut controller)
        .map_err(|source| PopulationError::Run { driver: i, source })?;
    Ok(DriverRun {
        driver: i,
        params: *params,
        log: format!("driver_{i:03}.csv"),
        trace: result.trace,
    })
}

/// The `truth.csv` text: one row per driver with its style, log file and latent parameters, and
/// the ideal classifier's call from those parameters (`ideal_style`, the recognition ceiling;
/// [`crate::driver::ideal_classifier`]).
pub fn truth_csv(runs: &[DriverRun]) -> String {
    let mut out = String::from(
        "driver,style,log,lateral_accel_tolerance_mps2,straight_speed_mps,preview_time_s,\
         steering_gain,reaction_time_s,max_accel_mps2,max_brake_mps2,steering_noise_rad,\
         ideal_style\n",
    );
    for r in runs {
        let p = &r.params;
        out.push_str(&format!(
            "{},{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{}\n",
            r.driver,
            p.style.name(),
            r.log,
            p.lateral_accel_tolerance_mps2,
            p.straight_speed_mps,
            p.preview_time_s,
            p.steering_gain,
            p.reaction_time_s,
            p.max_accel_mps2,
            p.max_brake_mps2,
            p.steering_noise_rad,
            crate::driver::ideal_classifier::ideal_style(p).name()
        ));
    }
    out
}

/// Writes every log and then `truth.csv` (last, so a directory with a truth file is complete).
pub fn write_population(dir: &Path, runs: &[DriverRun]) -> Result<(), PopulationError> {
    let io = |path: PathBuf| move |source| PopulationError::Io { path, source };
    std::fs::create_dir_all(dir).map_err(io(dir.to_path_buf()))?;
    let written = |e: WriteError| PopulationError::Io {
        path: e.path,
        source: e.source,
    };
    for r in runs {
        let path = dir.join(&r.log);
        write_atomic(&path, trace_to_csv(&r.trace, CsvColumns::Plant).as_bytes())
            .map_err(written)?;
    }
    write_atomic(&dir.join("truth.csv"), truth_csv(runs).as_bytes()).map_err(written)
}
