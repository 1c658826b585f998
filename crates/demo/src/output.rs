//! Where the demo's files go, and in which order, so an interrupted run never leaves a report that
//! looks complete.
//!
//! Before any work, the output directory is created and proved writable, and a stale `index.html`
//! from an earlier run is removed. Every file is then written into `DIR/.partial-<pid>/`; only at
//! the end are `plots/`, `summary.json`, `timings.json` and `compare.json` renamed into `DIR`, and
//! `index.html` last. Renames within one directory tree are atomic on POSIX file systems, so `DIR/index.html`
//! exists only when the whole report beside it is in place.

use serde::Serialize;
use std::fs;
use std::path::{Path, PathBuf};
use steerfeel_report::{ensure_writable, Report};
use steerfeel_sim::compare::CompareRow;

use crate::feel_runs::FeelRun;
use crate::{DemoError, StageTimes, Summary};

type Result<T> = std::result::Result<T, DemoError>;

/// Subdirectory of the plots.
pub const PLOTS_DIR: &str = "plots";

/// The staging directory of one run.
#[derive(Debug)]
pub struct Staging {
    out: PathBuf,
    partial: PathBuf,
}

fn remove_if_present(path: &Path) -> Result<()> {
    let r = if path.is_dir() {
        fs::remove_dir_all(path)
    } else {
        fs::remove_file(path)
    };
    match r {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(DemoError::io(format!("remove {}", path.display()), e)),
    }
}

/// Writes one file of the staging directory (the one place the demo writes a file's bytes).
fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    fs::write(path, bytes).map_err(|e| DemoError::io(format!("write {}", path.display()), e))
}

/// Measured wall-clock times (not deterministic, so not in `summary.json`).
#[derive(Debug, Serialize)]
struct Timings<'a> {
    stages_s: Vec<(&'a str, f64)>,
    total_s: f64,
    feel_runs: Vec<RunTiming>,
}

#[derive(Debug, Serialize)]
struct RunTiming {
    style: &'static str,
    kind: &'static str,
    road: &'static str,
    controller: &'static str,
    controller_steps: u64,
    controller_step_mean_us: f64,
    controller_step_max_us: f64,
}

impl Staging {
    /// Proves `out` writable (creating it), removes a stale `index.html` and leftovers of
    /// interrupted runs, and creates the staging directory.
    pub fn prepare(out: &Path) -> Result<Self> {
        ensure_writable(out).map_err(|source| DemoError::Unusable {
            path: out.to_path_buf(),
            source,
        })?;
        remove_if_present(&out.join("index.html"))?;
        if let Ok(entries) = fs::read_dir(out) {
            for e in entries.flatten() {
                if e.file_name().to_string_lossy().starts_with(".partial-") {
                    remove_if_present(&e.path())?;
                }
            }
        }
        let partial = out.join(format!(".partial-{}", std::process::id()));
        fs::create_dir_all(&partial)
            .map_err(|e| DemoError::io(format!("create {}", partial.display()), e))?;
        Ok(Self {
            out: out.to_path_buf(),
            partial,
        })
    }

    /// Writes the page, its plots and `summary.json` into the staging directory.
    pub fn write(&self, page: &Report, summary: &Summary) -> Result<()> {
        page.write(&self.partial)
            .map_err(|source| DemoError::Report {
                dir: self.partial.clone(),
                source,
            })?;
        write_file(
            &self.partial.join("summary.json"),
            summary.to_json().as_bytes(),
        )
    }

    /// Writes `timings.json`, then moves everything into the output directory, `index.html`
    /// last, and removes the staging directory.
    pub fn finish(
        &self,
        times: &StageTimes,
        total_s: f64,
        runs: &[FeelRun],
        compare: &[CompareRow],
    ) -> Result<()> {
        write_file(
            &self.partial.join("compare.json"),
            serde_json::to_string_pretty(compare)
                .unwrap_or_default()
                .as_bytes(),
        )?;
        let timings = Timings {
            stages_s: times.stages.iter().map(|(n, s)| (n.as_str(), *s)).collect(),
            total_s,
            feel_runs: runs
                .iter()
                .map(|r| RunTiming {
                    style: r.key.style.name(),
                    kind: r.key.kind.name(),
                    road: r.key.road.name(),
                    controller: r.key.controller.name(),
                    controller_steps: r.timing.steps,
                    controller_step_mean_us: r.timing.mean_us,
                    controller_step_max_us: r.timing.max_us,
                })
                .collect(),
        };
        write_file(
            &self.partial.join("timings.json"),
            serde_json::to_string_pretty(&timings)
                .unwrap_or_default()
                .as_bytes(),
        )?;
        let plots = self.out.join(PLOTS_DIR);
        remove_if_present(&plots)?;
        for name in [
            PLOTS_DIR,
            "summary.json",
            "timings.json",
            "compare.json",
            "index.html",
        ] {
            let from = self.partial.join(name);
            let to = self.out.join(name);
            fs::rename(&from, &to).map_err(|e| {
                DemoError::io(format!("move {} to {}", from.display(), to.display()), e)
            })?;
        }
        remove_if_present(&self.partial)
    }
}
