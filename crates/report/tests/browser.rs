//! Renders the sample report (every chart type) in headless Chromium and checks that the page
//! loads without console messages, loads nothing but itself, and that every figure is in the
//! DOM with its SVG; then takes a screenshot to look at.
//!
//! Needs Debian's `chromium`: run `scripts/setup-chromium.sh` (as root) first. Set
//! `STEERFEEL_CHROMIUM` to use another binary. Without it the tests are skipped with a printed
//! reason, or fail under `CI=true`.

#[path = "common/sample.rs"]
mod sample;

use std::path::{Path, PathBuf};
use std::time::Duration;

use steerfeel_testkit::{
    assert_figure_rendered, assert_quiet_self_contained_load, console_lines, dump_dom,
    require_or_skip, run_chromium, Tool,
};

/// The watchdog on each Chromium run: it only stops a hung browser; a normal run takes a few
/// seconds.
const LIMIT: Duration = Duration::from_secs(60);

fn tmp(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join(name)
}

#[test]
fn console_detection_catches_a_scripted_error() {
    let Some(chromium) =
        require_or_skip(Tool::Chromium, "console_detection_catches_a_scripted_error")
    else {
        return;
    };
    // Negative control: proves the log scan below can fail with this Chromium version.
    let dir = tmp("browser-control");
    std::fs::create_dir_all(&dir).expect("create dir");
    let page = dir.join("bad.html");
    std::fs::write(
        &page,
        "<!DOCTYPE html><html><body><script>console.error('control-error')</script></body></html>",
    )
    .expect("write page");
    let run = dump_dom(&chromium, &page, &dir.join("profile"), LIMIT);
    let lines = console_lines(&run.log);
    assert!(
        lines.iter().any(|l| l.contains("control-error")),
        "the console scan missed a console.error; log lines containing CONSOLE: {lines:?}"
    );
}

#[test]
fn report_renders_in_chromium_with_every_figure() {
    let Some(chromium) = require_or_skip(
        Tool::Chromium,
        "report_renders_in_chromium_with_every_figure",
    ) else {
        return;
    };
    let report = sample::report();
    let ids: Vec<String> = report.figures().map(|f| f.id.clone()).collect();
    assert_eq!(
        ids.len(),
        6,
        "the sample should hold one figure of each chart type"
    );

    let dir = tmp("browser-report");
    let _ = std::fs::remove_dir_all(&dir);
    let written = report.write(&dir).expect("write report");
    let page = std::fs::canonicalize(&written.index_html).expect("index path");
    let shot = dir.join("screenshot.png");

    // DOM dump (with the console log) and screenshot in parallel: two cores, two browsers.
    let dom_page = page.clone();
    let dom_profile = dir.join("profile-dom");
    let dom_chromium = chromium.clone();
    let dom = std::thread::spawn(move || dump_dom(&dom_chromium, &dom_page, &dom_profile, LIMIT));
    let _shot_run = run_chromium(
        &chromium,
        &page,
        &dir.join("profile-shot"),
        &[
            "--window-size=1800,3200".into(),
            format!("--screenshot={}", shot.display()),
        ],
        LIMIT,
    );
    let dom = dom.join().expect("dom thread");

    assert_quiet_self_contained_load(&dom.log, &page);

    let html = &dom.dom;
    assert!(
        html.contains("<h1>steerfeel sample report</h1>"),
        "page did not load: {}",
        &html[..html.len().min(500)]
    );
    assert_eq!(
        html.matches("<figure class=\"sf-figure\"").count(),
        ids.len(),
        "figure count in the DOM"
    );
    for id in &ids {
        assert_figure_rendered(html, id);
    }
    for forbidden in [
        "<script", "<link", "<img", "<iframe", "url(", "https://", "@import",
    ] {
        assert!(
            !html.contains(forbidden),
            "page is not self-contained: contains `{forbidden}`"
        );
    }
    assert!(html.contains("<table class=\"sf-table\">"), "table missing");

    // The screenshot exists, has the window size and is not blank.
    let file =
        std::fs::File::open(&shot).unwrap_or_else(|e| panic!("screenshot {}: {e}", shot.display()));
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().expect("screenshot is a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("decode screenshot");
    assert_eq!((info.width, info.height), (1800, 3200));
    let channels = info.color_type.samples();
    let pixels = &buf[..info.buffer_size()];
    let inked = pixels
        .chunks(channels)
        .filter(|p| p.iter().take(3).any(|&c| c < 200))
        .count();
    let share = inked as f64 / (info.width * info.height) as f64;
    assert!(
        share > 0.01,
        "screenshot is nearly blank ({:.2} % inked pixels)",
        100.0 * share
    );
    println!("screenshot: {}", shot.display());
}
