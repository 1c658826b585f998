//! Writing the report: the files it produces, typed errors for bad ids and unwritable paths,
//! and that a write failing part-way leaves no `index.html` behind.

#[path = "common/sample.rs"]
mod sample;

use std::fs;
use std::path::PathBuf;

use steerfeel_report::*;

/// A fresh, empty directory under the target's test scratch space.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("write")
        .join(name);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(dir.parent().expect("has parent")).expect("scratch parent");
    dir
}

fn small_report(ids: &[&str]) -> Report {
    let mut r = Report::new("small & <plain>");
    let s = r.section("Only section");
    s.paragraph("Text with <b>markup</b> that must be escaped.");
    for id in ids {
        let chart = XyChart::new(
            format!("chart {id}"),
            Axis::new("x", "m"),
            Axis::new("y", "m"),
        )
        .with_series(Series::line("s", &[0.0, 1.0], &[0.0, 1.0]));
        s.figure(Figure::new(*id, format!("Caption of {id}."), chart));
    }
    r
}

fn listing(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn write_produces_the_page_and_every_figure_as_svg_and_png() {
    let dir = scratch("full");
    let report = sample::report();
    let n = report.figures().count();
    let written = report.write(&dir).expect("write");
    assert_eq!(written.index_html, dir.join("index.html"));
    assert_eq!(written.figure_files.len(), 2 * n);
    let mut expected: Vec<String> = report
        .figures()
        .flat_map(|f| [format!("{}.png", f.id), format!("{}.svg", f.id)])
        .chain(["index.html".to_string()])
        .collect();
    expected.sort();
    assert_eq!(
        listing(&dir),
        expected,
        "exactly these files, no temporaries"
    );

    let page = fs::read_to_string(&written.index_html).expect("read page");
    assert_eq!(page.matches("<figure class=\"sf-figure\"").count(), n);
    assert_eq!(
        page.matches("<svg ").count(),
        n,
        "one inline SVG per figure"
    );
    for f in report.figures() {
        assert!(page.contains(&format!("id=\"fig-{}\"", f.id)));
        let svg = fs::read_to_string(dir.join(format!("{}.svg", f.id))).expect("svg file");
        roxmltree::Document::parse(&svg).expect("figure SVG file is well-formed");
        let png = fs::read(dir.join(format!("{}.png", f.id))).expect("png file");
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    }
    // No markup from outside, no external resources.
    assert!(page.starts_with("<!DOCTYPE html>"));
    for forbidden in ["<script", "<link", "<img", "http://", "https://"] {
        let outside_svg_ns = page.replace("http://www.w3.org/2000/svg", "");
        assert!(
            !outside_svg_ns.contains(forbidden),
            "page contains {forbidden}"
        );
    }
}

#[test]
fn text_is_escaped_and_tables_are_formatted() {
    let mut r = small_report(&["a"]);
    r.section("Numbers").table(
        Table::new(["Name", "Value (N·m)"])
            .with_caption("Values")
            .with_row(vec![Cell::text("x<y"), Cell::number(1.23456, 2)])
            .with_row(vec![Cell::text("missing"), Cell::number(f64::NAN, 2)]),
    );
    let page = r.to_html().expect("render");
    assert!(page.contains("<title>small &amp; &lt;plain&gt;</title>"));
    assert!(page.contains("Text with &lt;b&gt;markup&lt;/b&gt;"));
    assert!(page.contains("<td>x&lt;y</td><td class=\"num\">1.23</td>"));
    assert!(page.contains("<td class=\"num missing\">n/a</td>"));
}

#[test]
fn duplicate_or_unsafe_figure_ids_are_rejected_before_anything_is_written() {
    let dir = scratch("dup");
    match small_report(&["a", "b", "a"]).write(&dir) {
        Err(ReportError::DuplicateFigureId { id }) => assert_eq!(id, "a"),
        other => panic!("expected DuplicateFigureId, got {other:?}"),
    }
    assert!(
        !dir.exists(),
        "nothing may be written for an invalid report"
    );
    assert!(matches!(
        small_report(&["../escape"]).write(&dir),
        Err(ReportError::InvalidFigureId { .. })
    ));
    assert!(!dir.exists());
}

#[test]
fn a_chart_error_names_the_figure_and_writes_nothing() {
    let dir = scratch("bad-chart");
    let mut r = small_report(&["good"]);
    r.section("Bad").figure(Figure::new(
        "bad_hist",
        "A histogram with no bins.",
        HistogramChart::new("h", Axis::unitless("m"), (0.0, 1.0), 0),
    ));
    match r.write(&dir) {
        Err(ReportError::Plot {
            figure,
            source: PlotError::InvalidBins { .. },
        }) => assert_eq!(figure, "bad_hist"),
        other => panic!("expected Plot error, got {other:?}"),
    }
    assert!(!dir.exists());
}

#[test]
fn an_output_path_that_cannot_be_a_directory_is_a_clear_error() {
    let base = scratch("not-a-dir");
    fs::create_dir_all(&base).expect("base");
    let file = base.join("plain-file");
    fs::write(&file, b"x").expect("file");

    let err = small_report(&["a"])
        .write(&file)
        .expect_err("a file is not a directory");
    assert!(matches!(err, ReportError::NotADirectory { .. }), "{err:?}");
    assert!(err.to_string().contains("plain-file"), "{err}");

    // Below a regular file nothing can be created, even as root.
    let below = file.join("report");
    let err = ensure_writable(&below).expect_err("cannot create below a file");
    assert!(
        matches!(
            err,
            ReportError::Io {
                action: "create directory",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("cannot create directory"), "{err}");
    assert!(err.to_string().contains("plain-file/report"), "{err}");
}

#[test]
fn ensure_writable_creates_the_directory_and_leaves_no_probe() {
    let dir = scratch("probe").join("nested/deeper");
    ensure_writable(&dir).expect("writable");
    assert!(dir.is_dir());
    assert!(
        listing(&dir).is_empty(),
        "probe file left behind: {:?}",
        listing(&dir)
    );
}

#[test]
fn a_write_failing_part_way_leaves_no_index_html() {
    let dir = scratch("interrupted");
    small_report(&["a", "b"]).write(&dir).expect("first write");
    assert!(dir.join("index.html").exists());

    // Block the second figure's PNG: a directory where the file must go makes the rename fail
    // after figure `a` is already written.
    fs::remove_file(dir.join("b.png")).expect("remove b.png");
    fs::create_dir(dir.join("b.png")).expect("blocker");
    fs::write(dir.join("b.png").join("keep"), b"x").expect("non-empty blocker");
    let err = small_report(&["a", "b"])
        .write(&dir)
        .expect_err("rename onto a directory fails");
    assert!(matches!(err, ReportError::Io { .. }), "{err:?}");

    assert!(
        !dir.join("index.html").exists(),
        "a stale or partial index.html would make the half-written report look complete"
    );
    let leftovers: Vec<String> = listing(&dir)
        .into_iter()
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn rewriting_replaces_the_report_in_place() {
    let dir = scratch("rewrite");
    small_report(&["a"]).write(&dir).expect("first");
    let mut r = small_report(&["a"]);
    r.intro("Second run.");
    r.write(&dir).expect("second");
    let page = fs::read_to_string(dir.join("index.html")).expect("page");
    assert!(page.contains("Second run."));
    assert_eq!(listing(&dir), ["a.png", "a.svg", "index.html"]);
}

#[test]
fn a_figure_dir_holds_the_figure_files_and_the_page_links_there() {
    let dir = scratch("figure-dir");
    let mut report = small_report(&["a", "b"]);
    report.with_figure_dir("plots");
    report.write(&dir).expect("write");
    assert_eq!(listing(&dir), vec!["index.html", "plots"]);
    assert_eq!(
        listing(&dir.join("plots")),
        vec!["a.png", "a.svg", "b.png", "b.svg"]
    );
    let html = fs::read_to_string(dir.join("index.html")).expect("page");
    assert!(html.contains("href=\"plots/a.svg\"") && html.contains("href=\"plots/b.png\""));
    assert!(!html.contains("href=\"a.svg\""));
    // Only a plain relative name is accepted.
    let mut bad = small_report(&["a"]);
    bad.with_figure_dir("../elsewhere");
    assert!(bad.write(&scratch("figure-dir-bad")).is_err());
}
