//! `steerfeel-demo`: the whole paper end to end on built-in defaults, as a library.
//!
//! Stages, each timed: [`population`] drives the training drivers around the recognition course
//! (in memory); [`recognition`] trains the offline model (features, PCA, FCM, BPNN) and recognizes
//! new drivers online; [`feel_runs`] runs the standard tests with the personalized controller
//! (PID and MPC trackers) and the baseline on each road ([`run_pool`] spreads them over threads);
//! `steerfeel_sim::margin_sweep` computes the position loop's margins against Table 2; [`page`]
//! draws the plots and the page; [`output`] stages every file in a hidden directory and moves
//! them into place at the end. [`summary`] is `summary.json`, [`stdout_table`] the short table.
//! [`run_plots`] holds the charts of one closed-loop run that `steerfeel simulate --plot` draws.

pub mod config;
pub mod error;
pub mod feel_runs;
pub mod measured_margins;
pub mod output;
pub mod page;
pub mod population;
pub mod progress;
pub mod recognition;
pub mod run_plots;
pub mod run_pool;
pub mod stdout_table;
pub mod summary;

pub use config::{plant, DemoConfig};
pub use error::DemoError;
pub use progress::{NoProgress, Progress, StageTimes};
pub use summary::Summary;

use std::path::PathBuf;
use std::time::Instant;
use steerfeel_sim::margin_sweep::margins_table;
use steerfeel_sim::vehicle::RoadSurface;

/// What a finished demo leaves for its caller to print.
#[derive(Debug, Clone)]
pub struct DemoOutcome {
    /// Every number of `summary.json`.
    pub summary: Summary,
    /// Each stage's wall-clock time.
    pub times: StageTimes,
    /// Wall-clock time of the whole run, s.
    pub total_s: f64,
    /// The report page.
    pub index_html: PathBuf,
}

/// Runs the demo: checks the output directory first, then every stage, then moves the finished
/// files into place (`index.html` last).
pub fn run(config: &DemoConfig, progress: &dyn Progress) -> Result<DemoOutcome, DemoError> {
    let start = Instant::now();
    let staging = output::Staging::prepare(&config.out)?;
    let mut times = StageTimes::default();
    progress.message(&format!(
        "steerfeel demo: seed {}, {}, {} threads -> {}",
        config.seed,
        if config.quick { "quick" } else { "full" },
        config.threads,
        config.out.display()
    ));
    let dry = plant(RoadSurface::DRY);
    let training = times.time("population drive", progress, || {
        population::drive(
            config.training_drivers(),
            config.seed,
            &dry,
            config.threads,
            "training",
            progress,
        )
    })?;
    let offline = times.time("offline training", progress, || {
        recognition::train_offline(&training, config.seed)
    })?;
    let (online, new) = times.time("online recognition", progress, || {
        let new = population::drive(
            config.new_drivers(),
            config.new_driver_seed(),
            &dry,
            config.threads,
            "new drivers",
            progress,
        )?;
        Ok((recognition::recognize_online(&offline.model, &new), new))
    })?;
    let seeds = times.time("recognition over seeds", progress, || {
        let mut out = Vec::new();
        for seed in config.recognition_seeds() {
            let new_seed = DemoConfig::new_driver_seed_for(seed);
            let r = if seed == config.seed {
                recognition::recognize_seed(&training, &new, seed, new_seed)?
            } else {
                let t = population::drive(
                    config.training_drivers(),
                    seed,
                    &dry,
                    config.threads,
                    &format!("training, seed {seed}"),
                    progress,
                )?;
                let n = population::drive(
                    config.new_drivers(),
                    new_seed,
                    &dry,
                    config.threads,
                    &format!("new drivers, seed {new_seed}"),
                    progress,
                )?;
                recognition::recognize_seed(&t, &n, seed, new_seed)?
            };
            out.push(r);
        }
        Ok(out)
    })?;
    let runs = times.time("feel runs", progress, || {
        let plan = feel_runs::plan(&config.roads(), &config.mpc_styles());
        run_pool::run_all(&plan, config.seed, config.threads, progress)
    })?;
    let compare = times.time("PID vs MPC (compare)", progress, || {
        run_pool::compare_rows(&dry, &config.mpc_styles(), progress)
    })?;
    let margins = times.time("tuning margins", progress, || Ok(margins_table(&dry)))?;
    let measured = times.time("measured margins", progress, || {
        measured_margins::measure(config, &dry, progress)
    })?;
    let summary = Summary::new(&summary::SummaryInputs {
        config,
        training: &training,
        offline: &offline,
        online: &online,
        seeds: &seeds,
        runs: &runs,
        margins: &margins,
        measured: &measured,
    });
    times.time("plots and report", progress, || {
        let inputs = page::PageInputs {
            config,
            summary: &summary,
            offline: &offline,
            online: &online,
            runs: &runs,
            compare: &compare,
            margins: &margins,
        };
        staging.write(&page::build(&inputs), &summary)
    })?;
    let total_s = start.elapsed().as_secs_f64();
    staging.finish(&times, total_s, &runs, &compare)?;
    Ok(DemoOutcome {
        summary,
        times,
        total_s,
        index_html: config.out.join("index.html"),
    })
}
