//! How the demo reports progress: a [`Progress`] the caller supplies (the CLI draws bars and
//! prints stage times; tests pass [`NoProgress`]), and the measured time of each stage.

use std::time::Instant;

use crate::DemoError;

/// Receives the demo's progress. Every method has a no-op default.
pub trait Progress: Sync {
    /// A line for the user (the run's header).
    fn message(&self, _text: &str) {}
    /// A counted task begins: `total` items, `what` names it.
    fn begin(&self, _what: &str, _total: usize) {}
    /// `done` items of the current task are finished (called from worker threads).
    fn advance(&self, _done: usize) {}
    /// The current counted task ended.
    fn end(&self) {}
    /// Stage `name` finished after `seconds`.
    fn stage_done(&self, _name: &str, _seconds: f64) {}
}

/// Reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {}

/// Wall-clock time of each stage, in run order.
#[derive(Debug, Clone, Default)]
pub struct StageTimes {
    /// (stage name, seconds).
    pub stages: Vec<(String, f64)>,
}

impl StageTimes {
    /// Runs `f` as stage `name`, telling `progress` its time when done; an error names the stage.
    pub fn time<T>(
        &mut self,
        name: &str,
        progress: &dyn Progress,
        f: impl FnOnce() -> Result<T, DemoError>,
    ) -> Result<T, DemoError> {
        let start = Instant::now();
        let out = f().map_err(|e| DemoError::Stage {
            stage: name.to_string(),
            source: Box::new(e),
        })?;
        let s = start.elapsed().as_secs_f64();
        progress.stage_done(name, s);
        self.stages.push((name.to_string(), s));
        Ok(out)
    }
}
