//! What can stop the demo. Each variant's text names what was being done; the cause is its
//! [`std::error::Error::source`].

use std::path::PathBuf;

/// A boxed library error (a scenario, a run, a calibration, the MPC).
pub type BoxedError = Box<dyn std::error::Error + Send + Sync>;

/// An error of the demo.
#[derive(Debug, thiserror::Error)]
pub enum DemoError {
    /// The output directory cannot be created or written.
    #[error("output directory {} is not usable", path.display())]
    Unusable {
        /// The directory.
        path: PathBuf,
        /// Why.
        #[source]
        source: steerfeel_report::ReportError,
    },
    /// A file operation in the output directory failed.
    #[error("cannot {what}")]
    Io {
        /// The operation and its path, e.g. `write /tmp/x/summary.json`.
        what: String,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// The report page or a plot could not be written.
    #[error("cannot write the report in {}", dir.display())]
    Report {
        /// The staging directory.
        dir: PathBuf,
        /// Why.
        #[source]
        source: steerfeel_report::ReportError,
    },
    /// A chart could not be drawn.
    #[error("cannot draw {}", path.display())]
    Plot {
        /// The file it was for.
        path: PathBuf,
        /// Why.
        #[source]
        source: steerfeel_report::PlotError,
    },
    /// A population drive failed.
    #[error(transparent)]
    Population(#[from] steerfeel_sim::population::PopulationError),
    /// Training or recognition failed.
    #[error(transparent)]
    Style(#[from] steerfeel_style::StyleError),
    /// One feel or compare run failed.
    #[error("{run}")]
    Run {
        /// Which run, e.g. `normal dlc on dry road with personalized-pid`.
        run: String,
        /// Why.
        #[source]
        source: BoxedError,
    },
    /// A worker thread panicked.
    #[error("a feel-run worker panicked or stopped early")]
    Worker,
    /// A stage failed.
    #[error("stage `{stage}`")]
    Stage {
        /// The stage's name.
        stage: String,
        /// Why.
        #[source]
        source: Box<DemoError>,
    },
}

impl DemoError {
    /// A file operation error.
    pub fn io(what: impl Into<String>, source: std::io::Error) -> Self {
        DemoError::Io {
            what: what.into(),
            source,
        }
    }

    /// A run error.
    pub fn run(run: impl Into<String>, source: impl Into<BoxedError>) -> Self {
        DemoError::Run {
            run: run.into(),
            source: source.into(),
        }
    }
}
