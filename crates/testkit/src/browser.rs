//! Loading a page in headless Chromium: the DOM it renders, the console and file-load log, and
//! the checks the report tests make on them.

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use crate::process::{run_with_watchdog, ChildOutput};

/// Flags for a quiet, offline, throw-away browser (root in CI needs --no-sandbox).
pub const CHROMIUM_FLAGS: &[&str] = &[
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
];

/// Runs `chromium` on `page` with [`CHROMIUM_FLAGS`], `extra` flags and a fresh profile in
/// `profile`, and asserts that it exits successfully. `limit` is a watchdog against a hung
/// browser (see [`run_with_watchdog`]); a normal run takes a few seconds.
pub fn run_chromium(
    chromium: &Path,
    page: &Path,
    profile: &Path,
    extra: &[String],
    limit: Duration,
) -> ChildOutput {
    let _ = std::fs::remove_dir_all(profile);
    let out = run_with_watchdog(
        Command::new(chromium)
            .args(CHROMIUM_FLAGS)
            .arg(format!("--user-data-dir={}", profile.display()))
            .args(extra)
            .arg(format!("file://{}", page.display())),
        limit,
    );
    assert!(out.status.success(), "chromium exited with {}", out.status);
    out
}

/// The DOM of a loaded page and the browser's verbose log.
#[derive(Debug)]
pub struct DomDump {
    /// The serialized DOM (`--dump-dom`).
    pub dom: String,
    /// The verbose log (`--enable-logging=stderr --v=1`), with console messages and file loads.
    pub log: String,
}

/// Loads `page` in `chromium` (fresh profile in `profile`) and returns its DOM and log; see
/// [`run_chromium`] for `limit`.
pub fn dump_dom(chromium: &Path, page: &Path, profile: &Path, limit: Duration) -> DomDump {
    let out = run_chromium(
        chromium,
        page,
        profile,
        &[
            "--enable-logging=stderr".into(),
            "--v=1".into(),
            "--dump-dom".into(),
        ],
        limit,
    );
    DomDump {
        dom: out.stdout,
        log: out.stderr,
    }
}

/// Console messages from the log. The reports have no scripts, so any message at all (an error,
/// a failed load, a CSP complaint) is a defect.
pub fn console_lines(log: &str) -> Vec<&str> {
    log.lines().filter(|l| l.contains(":CONSOLE")).collect()
}

/// URLs the page made the browser load, from the file loader's verbose log.
pub fn loaded_urls(log: &str) -> Vec<&str> {
    log.lines()
        .filter_map(|l| {
            l.split_once("FileURLLoader::Start: ")
                .map(|(_, url)| url.trim())
        })
        .collect()
}

/// Asserts that loading `page` logged no console message, and that the log shows the page's own
/// load (or the scan for other loads would prove nothing) and no other file.
pub fn assert_quiet_self_contained_load(log: &str, page: &Path) {
    let console = console_lines(log);
    assert!(
        console.is_empty(),
        "console messages while loading the page: {console:#?}"
    );
    let page_url = format!("file://{}", page.display());
    let loaded = loaded_urls(log);
    assert!(
        loaded.contains(&page_url.as_str()),
        "file loads not visible in the log: {loaded:?}"
    );
    let foreign: Vec<&str> = loaded.into_iter().filter(|u| *u != page_url).collect();
    assert!(
        foreign.is_empty(),
        "the page loaded other files: {foreign:?}"
    );
}

/// Asserts that the figure `id` (element `id="fig-<id>"`) is in `dom` with an inline SVG and a
/// caption.
pub fn assert_figure_rendered(dom: &str, id: &str) {
    let start = dom
        .find(&format!("id=\"fig-{id}\""))
        .unwrap_or_else(|| panic!("figure {id} missing from the DOM"));
    let end = start + dom[start..].find("</figure>").expect("figure closes");
    let fig = &dom[start..end];
    assert!(
        fig.contains("<svg") && fig.contains("</svg>"),
        "figure {id} has no inline SVG"
    );
    assert!(fig.contains("<figcaption>"), "figure {id} has no caption");
}
