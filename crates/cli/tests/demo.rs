//! The demo end to end: one `--quick` run in process (`steerfeel_demo::run`) shared by every
//! assertion (summary.json keys and consistency, the page in headless Chromium), plus what only
//! the binary can show: bad output directories and an interrupted run.
//!
//! The browser test needs Debian's `chromium` (`scripts/setup-chromium.sh`, or set
//! `STEERFEEL_CHROMIUM`); without it the test is skipped with a message, except under `CI=true`,
//! where it fails.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use steerfeel_demo::stdout_table::stdout_table;
use steerfeel_demo::{DemoConfig, DemoOutcome, NoProgress};
use steerfeel_testkit::{
    assert_figure_rendered, assert_quiet_self_contained_load, dump_dom, require_or_skip, Tool,
};

fn tmp(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("demo-{name}"))
}

/// The shared `--quick` run: its output directory and what the run returned.
struct QuickRun {
    dir: PathBuf,
    outcome: DemoOutcome,
}

fn quick() -> &'static QuickRun {
    static RUN: OnceLock<QuickRun> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = tmp("quick");
        let _ = std::fs::remove_dir_all(&dir);
        let config = DemoConfig {
            quick: true,
            threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
            ..DemoConfig::new(&dir)
        };
        let outcome = steerfeel_demo::run(&config, &NoProgress)
            .unwrap_or_else(|e| panic!("demo --quick failed: {e}"));
        QuickRun { dir, outcome }
    })
}

fn summary() -> Value {
    let text = std::fs::read_to_string(quick().dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("summary.json parses")
}

fn f(v: &Value, path: &str) -> f64 {
    v.pointer(path)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("summary.json has no number at {path}"))
}

fn confusion_total(v: &Value) -> u64 {
    v.as_array()
        .expect("matrix")
        .iter()
        .flat_map(|r| r.as_array().expect("row").iter())
        .map(|c| c.as_u64().expect("count"))
        .sum()
}

#[test]
fn quick_demo_writes_a_complete_consistent_report() {
    let run = quick();
    let table = stdout_table(&run.outcome.summary);
    assert!(table.contains("recognition:"), "{table}");
    assert_eq!(run.outcome.times.stages.len(), 9);
    assert_eq!(run.outcome.index_html, run.dir.join("index.html"));
    let s = summary();

    // Recognition: fractions, and confusion matrices that count what they claim.
    for p in [
        "/offline/held_out_accuracy",
        "/offline/training_accuracy",
        "/offline/retained_variance_ratio",
        "/online/accuracy_vs_fcm",
        "/online/accuracy_vs_truth",
        "/headline/offline_held_out_accuracy",
    ] {
        let x = f(&s, p);
        assert!((0.0..=1.0).contains(&x), "{p} = {x}");
    }
    let held_out: u64 = ["aggressive", "normal", "conservative"]
        .iter()
        .map(|k| s["offline"]["held_out_per_style"][k].as_u64().unwrap())
        .sum();
    assert_eq!(
        confusion_total(&s["offline"]["held_out_confusion"]),
        held_out
    );
    let drivers = s["online"]["drivers"].as_u64().unwrap();
    let without = s["online"]["drivers_without_event"].as_u64().unwrap();
    assert_eq!(
        s["online"]["rows"].as_array().unwrap().len() as u64,
        drivers
    );
    assert_eq!(
        confusion_total(&s["online"]["confusion_vs_truth"]),
        drivers - without
    );
    // Accuracy vs truth is the confusion's trace over all drivers.
    let c = &s["online"]["confusion_vs_truth"];
    let trace: u64 = (0..3).map(|i| c[i][i].as_u64().unwrap()).sum();
    assert!((f(&s, "/online/accuracy_vs_truth") - trace as f64 / drivers as f64).abs() < 1e-12);
    assert!(f(&s, "/offline/events_kept") <= f(&s, "/offline/events_total"));
    // The spread over populations: the demo's own seed first, with the very figures of the online
    // check (same model, same drivers), then further seeds, each trained and scored afresh.
    let spread = &s["recognition_over_seeds"];
    let seeds = spread["seeds"].as_array().expect("seeds");
    assert_eq!(seeds.len(), 2, "--quick scores two populations");
    assert_eq!(seeds[0]["training_seed"].as_u64(), s["seed"].as_u64());
    assert_eq!(
        seeds[1]["training_seed"].as_u64(),
        Some(s["seed"].as_u64().unwrap() + 1)
    );
    assert_eq!(
        f(&s, "/recognition_over_seeds/seeds/0/driver_once_vs_truth"),
        f(&s, "/online/accuracy_vs_truth")
    );
    for (i, r) in seeds.iter().enumerate() {
        for k in [
            "driver_once_vs_truth",
            "driver_once_vs_fcm",
            "driver_continuous_vs_truth",
            "paper_once_vs_truth",
            "paper_continuous_vs_truth",
        ] {
            let x = r[k].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&x), "seed {i} {k} = {x}");
        }
    }
    let mean: f64 = seeds
        .iter()
        .map(|r| r["driver_once_vs_truth"].as_f64().unwrap())
        .sum::<f64>()
        / 2.0;
    assert!((f(&s, "/recognition_over_seeds/mean_driver_once_vs_truth") - mean).abs() < 1e-12);
    // Measured margins: --quick measures the PID loop, 4 hand conditions x 2 speeds.
    let mm = &s["measured_margins"];
    let rows = mm["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 8);
    assert_eq!(mm["conditions"].as_u64(), Some(8));
    let meeting = rows
        .iter()
        .filter(|r| r["meets_bar"].as_bool().unwrap())
        .count();
    assert_eq!(mm["meeting_bar"].as_u64(), Some(meeting as u64));
    for r in rows {
        assert_eq!(r["tracker"], "pid");
        let m = r["margins"]["modulus_margin"].as_f64().unwrap();
        assert!(m > 0.0 && m < 2.0, "{r}");
    }

    // Feel runs: 3 styles x 4 tests x (baseline, PID) + the aggressive MPC runs, dry road only.
    let runs = s["feel_runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3 * 4 * 2 + 4);
    for r in runs {
        assert_eq!(r["road"], "dry");
        assert_eq!(r["mu"].as_f64(), Some(1.0));
        let personalized = r["controller"]
            .as_str()
            .unwrap()
            .starts_with("personalized");
        let nrmse = r["ay_tracking_nrmse"].as_f64();
        if personalized {
            let x = nrmse.unwrap_or_else(|| panic!("no finite nrmse: {r}"));
            assert!(x.is_finite() && x >= 0.0, "{r}");
        } else {
            assert!(
                r.get("ay_tracking_nrmse").is_none(),
                "baseline has no target: {r}"
            );
        }
    }
    let worst = runs
        .iter()
        .filter(|r| r["controller"] == "personalized-pid")
        .filter_map(|r| r["ay_tracking_nrmse"].as_f64())
        .fold(0.0, f64::max);
    assert_eq!(f(&s, "/headline/worst_pid_ay_tracking_nrmse"), worst);
    assert_eq!(s["pid_vs_mpc"].as_array().unwrap().len(), 4);

    // Tuning: every 5 km/h over 0-140, the minima are the minima of the rows.
    let rows = s["tuning"]["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 29);
    let min_pm = rows
        .iter()
        .flat_map(|r| {
            [
                r["ours"]["phase_margin_hands_off_deg"].as_f64().unwrap(),
                r["ours"]["phase_margin_hands_on_deg"].as_f64().unwrap(),
            ]
        })
        .fold(f64::INFINITY, f64::min);
    assert_eq!(f(&s, "/tuning/ours_min_phase_margin_deg"), min_pm);

    // Files: the page, every plot as SVG and PNG, nothing left in staging.
    let dir = &run.dir;
    let html = std::fs::read_to_string(dir.join("index.html")).expect("index.html");
    let ids = figure_ids(&html);
    // regression guard: bar is every plot the page is meant to hold (the browser test lists the
    // 36 of --quick by id); measured 36.
    assert!(ids.len() >= 30, "only {} figures", ids.len());
    for id in &ids {
        for ext in ["svg", "png"] {
            let p = dir.join("plots").join(format!("{id}.{ext}"));
            assert!(p.is_file(), "missing {}", p.display());
        }
    }
    assert!(dir.join("timings.json").is_file());
    // The compare rows: aggressive only in --quick, both trackers on three scenarios.
    let compare: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("compare.json")).unwrap()).unwrap();
    assert_eq!(compare.as_array().unwrap().len(), 6);
    let leftovers: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .map(|e| e.file_name())
        .collect();
    assert!(leftovers.is_empty(), "staging left behind: {leftovers:?}");
}

/// Figure ids in page order, from `data-figure-id="..."`.
fn figure_ids(html: &str) -> Vec<String> {
    html.match_indices("data-figure-id=\"")
        .map(|(i, m)| {
            let rest = &html[i + m.len()..];
            rest[..rest.find('"').unwrap()].to_string()
        })
        .collect()
}

#[test]
fn report_renders_in_chromium_with_every_plot() {
    let Some(browser) =
        require_or_skip(Tool::Chromium, "report_renders_in_chromium_with_every_plot")
    else {
        return;
    };
    let run = quick();
    let page = std::fs::canonicalize(run.dir.join("index.html")).expect("index.html");
    let source = std::fs::read_to_string(&page).unwrap();
    let ids = figure_ids(&source);
    // The watchdog only stops a hung browser; the page loads in a few seconds.
    let dump = dump_dom(
        &browser,
        &page,
        &tmp("chromium-profile"),
        Duration::from_secs(90),
    );
    assert_quiet_self_contained_load(&dump.log, &page);
    let dom = &dump.dom;
    assert!(dom.contains("<h1>steerfeel demo"), "page did not load");
    assert_eq!(
        dom.matches("<figure class=\"sf-figure\"").count(),
        ids.len()
    );
    // Every plot the report is meant to hold, by kind.
    let mut expected: Vec<String> = vec![
        "pca-scatter-12".into(),
        "confusion-offline".into(),
        "confusion-online".into(),
        "confusion-online-truth".into(),
        "feel-map-low".into(),
        "feel-map-high".into(),
        "gains-p".into(),
        "gains-d".into(),
        "margins-phase".into(),
        "margins-gain".into(),
        "return-dry".into(),
    ];
    for style in ["aggressive", "normal", "conservative"] {
        expected.push(format!("membership-{style}"));
        for test in ["static", "dlc", "on-center"] {
            expected.push(format!("feel-{style}-{test}"));
            expected.push(format!("tracking-{style}-{test}"));
        }
    }
    for test in ["static", "dlc", "on-center"] {
        expected.push(format!("mpc-aggressive-{test}"));
    }
    for id in &expected {
        assert_figure_rendered(dom, id);
    }
    assert!(
        dom.matches("<table class=\"sf-table\">").count() >= 4,
        "tables missing"
    );
}

#[test]
fn unusable_output_directory_fails_before_any_work() {
    let base = tmp("bad-out");
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    let file = base.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    for out in [file.clone(), file.join("sub")] {
        let o = Command::new(env!("CARGO_BIN_EXE_steerfeel"))
            .args(["demo", "--quick", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success());
        assert!(err.contains("error:") && err.contains("a-file"), "{err}");
        assert!(
            !err.contains("population drive"),
            "work started before the check: {err}"
        );
    }
    assert_eq!(std::fs::read(&file).unwrap(), b"x");
}

#[test]
fn interrupted_run_leaves_no_complete_looking_report() {
    let dir = tmp("interrupted");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // A report from an earlier run: it must not survive as if it were this run's.
    std::fs::write(dir.join("index.html"), "<html>old</html>").unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_steerfeel"))
        .args(["demo", "--quick", "--out"])
        .arg(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the run has started (its staging directory exists), then kill it.
    let start = Instant::now();
    loop {
        let staged = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with(".partial-"));
        if staged || start.elapsed() > Duration::from_secs(20) {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap();
    let _ = child.wait();
    assert!(
        !dir.join("index.html").exists(),
        "an interrupted run left an index.html"
    );
}
