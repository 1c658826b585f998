//! The demo's plan and defaults, and its output directory checked before any work, in process.

use std::sync::Mutex;
use steerfeel_core::Style;
use steerfeel_demo::feel_runs::{plan, Controller, TESTS};
use steerfeel_demo::{DemoConfig, DemoError, Progress};
use steerfeel_sim::vehicle::RoadSurface;

#[test]
fn quick_and_full_defaults() {
    let quick = DemoConfig {
        quick: true,
        ..DemoConfig::new("x")
    };
    assert_eq!(quick.training_drivers(), 8);
    assert_eq!(quick.new_drivers(), 8);
    assert_eq!(quick.roads(), vec![RoadSurface::DRY]);
    assert_eq!(quick.mpc_styles(), vec![Style::Aggressive]);
    let full = DemoConfig {
        drivers: Some(5),
        ..DemoConfig::new("x")
    };
    assert_eq!(full.training_drivers(), 5);
    assert_eq!(full.new_drivers(), 20);
    assert_eq!(full.new_driver_seed(), 1_000_001);
    let names: Vec<_> = full.roads().iter().map(|r| r.name()).collect();
    assert_eq!(names, ["dry", "wet", "snow"]);
    assert_eq!(RoadSurface { mu: 0.7 }.name(), "custom");
}

#[test]
fn the_plan_runs_baseline_and_pid_everywhere_and_mpc_for_the_chosen_styles() {
    let keys = plan(&[RoadSurface::DRY, RoadSurface::SNOW], &[Style::Normal]);
    assert_eq!(keys.len(), 3 * 2 * TESTS.len() * 2 + 2 * TESTS.len());
    assert!(keys
        .iter()
        .filter(|k| k.controller == Controller::Mpc)
        .all(|k| k.style == Style::Normal));
}

/// Records every call, to prove nothing started.
#[derive(Default)]
struct Recorder(Mutex<Vec<String>>);

impl Progress for Recorder {
    fn message(&self, text: &str) {
        self.0.lock().unwrap().push(text.to_string());
    }
    fn begin(&self, what: &str, _total: usize) {
        self.0.lock().unwrap().push(what.to_string());
    }
}

#[test]
fn an_unusable_output_directory_fails_before_any_work() {
    let base = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("demo-lib-bad-out");
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    let file = base.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let progress = Recorder::default();
    let err = steerfeel_demo::run(&DemoConfig::new(file.join("sub")), &progress).unwrap_err();
    assert!(matches!(err, DemoError::Unusable { .. }), "{err}");
    assert!(err.to_string().contains("a-file"), "{err}");
    assert!(progress.0.lock().unwrap().is_empty());
    assert_eq!(std::fs::read(&file).unwrap(), b"x");
}
