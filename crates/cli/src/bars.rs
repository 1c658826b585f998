//! Progress on stderr: indicatif bars (hidden when stderr is not a terminal) and stage times.

use indicatif::{ProgressBar, ProgressStyle};
use std::sync::Mutex;
use steerfeel_demo::Progress;

/// A progress bar on stderr for `n` items.
pub fn progress_bar(n: usize, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(n as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix:>12} [{bar:30}] {pos}/{len} {elapsed_precise} eta {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar.set_prefix(what.to_string());
    bar
}

/// Default worker count: the machine's cores.
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The demo's progress on stderr: one bar per counted task, one line per finished stage.
#[derive(Default)]
pub struct Bars {
    current: Mutex<Option<ProgressBar>>,
}

impl Bars {
    fn with_bar(&self, f: impl FnOnce(&mut Option<ProgressBar>)) {
        if let Ok(mut bar) = self.current.lock() {
            f(&mut bar);
        }
    }
}

impl Progress for Bars {
    fn message(&self, text: &str) {
        eprintln!("{text}");
    }

    fn begin(&self, what: &str, total: usize) {
        self.with_bar(|b| *b = Some(progress_bar(total, what)));
    }

    fn advance(&self, done: usize) {
        self.with_bar(|b| {
            if let Some(bar) = b {
                bar.set_position(done as u64);
            }
        });
    }

    fn end(&self) {
        self.with_bar(|b| {
            if let Some(bar) = b.take() {
                bar.finish_and_clear();
            }
        });
    }

    fn stage_done(&self, name: &str, seconds: f64) {
        eprintln!("  {name:<22} {seconds:>7.2} s");
    }
}
