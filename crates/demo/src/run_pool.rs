//! Running many independent runs: the feel-run plan on worker threads ([`run_all`]), and
//! `steerfeel compare`'s PID-against-MPC runs one at a time ([`compare_rows`]).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use steerfeel_core::Style;
use steerfeel_sim::compare::{compare_one, CompareRow, Tracker, COMPARE_SCENARIOS};
use steerfeel_sim::plant::PlantConfig;

use crate::feel_runs::{run_one, Controller, FeelRun, RunKey};
use crate::{DemoError, Progress};

fn describe(k: &RunKey) -> String {
    format!(
        "{} {} on {} road with {}",
        k.style.name(),
        k.kind.name(),
        k.road.name(),
        k.controller.name()
    )
}

/// Runs the plan on `threads` threads (MPC runs first: they take longest), results in plan order.
pub fn run_all(
    keys: &[RunKey],
    seed: u64,
    threads: usize,
    progress: &dyn Progress,
) -> Result<Vec<FeelRun>, DemoError> {
    let mut order: Vec<usize> = (0..keys.len()).collect();
    order.sort_by_key(|&i| keys[i].controller != Controller::Mpc);
    progress.begin("feel runs", keys.len());
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<Result<FeelRun, DemoError>>>> =
        Mutex::new((0..keys.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..threads.clamp(1, keys.len().max(1)) {
            scope.spawn(|| loop {
                let n = next.fetch_add(1, Ordering::SeqCst);
                let Some(&i) = order.get(n) else { break };
                let r = run_one(&keys[i], seed).map_err(|e| DemoError::run(describe(&keys[i]), e));
                if let Ok(mut s) = slots.lock() {
                    s[i] = Some(r);
                }
                progress.advance(done.fetch_add(1, Ordering::SeqCst) + 1);
            });
        }
    });
    progress.end();
    let slots = slots.into_inner().map_err(|_| DemoError::Worker)?;
    slots
        .into_iter()
        .map(|r| r.unwrap_or(Err(DemoError::Worker)))
        .collect()
}

/// `steerfeel compare`'s runs on `plant` for `styles`, every compare scenario with both trackers,
/// one at a time (so the measured step times are not disturbed by other runs of this process).
pub fn compare_rows(
    plant: &PlantConfig,
    styles: &[Style],
    progress: &dyn Progress,
) -> Result<Vec<CompareRow>, DemoError> {
    let n = styles.len() * COMPARE_SCENARIOS.len() * Tracker::ALL.len();
    progress.begin("PID vs MPC", n);
    let mut rows = Vec::with_capacity(n);
    for &style in styles {
        for kind in COMPARE_SCENARIOS {
            for tracker in Tracker::ALL {
                let (row, _) = compare_one(plant, style, kind, tracker).map_err(|e| {
                    let run = format!(
                        "compare {} {} {}",
                        style.name(),
                        kind.name(),
                        tracker.name()
                    );
                    DemoError::run(run, e)
                })?;
                rows.push(row);
                progress.advance(rows.len());
            }
        }
    }
    progress.end();
    Ok(rows)
}
