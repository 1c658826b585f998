//! The recognition course's plan view, `docs/course-plan.svg` (issue 11, item 1), drawn from the
//! course definition (`steerfeel_sim::scenario::course`). The test fails when the checked-in
//! figure no longer matches the course; `STEERFEEL_BLESS=1` rewrites it.

use std::path::Path;

use steerfeel_report::{Axis, Chart, ChartSize, Series, XyChart};
use steerfeel_sim::scenario::course::{course_path, course_segments, COURSE_CURVES};
use steerfeel_sim::scenario::path::PathSegment;

/// Plot size: wide, as the course is; the axis ranges below are matched to it so the plan is
/// close to true scale (the plot area is the size less its margins).
const SIZE: ChartSize = ChartSize {
    width_px: 1200,
    height_px: 700,
};

fn plan_svg() -> String {
    let path = course_path().expect("the course is a valid path");
    let step_m = 5.0;
    let n = (path.length_m() / step_m) as usize;
    let (mut xs, mut ys) = (Vec::with_capacity(n + 1), Vec::with_capacity(n + 1));
    for i in 0..=n {
        let p = path.point_at(i as f64 * step_m);
        xs.push(p.x_m / 1000.0);
        ys.push(p.y_m / 1000.0);
    }
    // The middle of each curve's arc, in driving order (the table in docs/course.md).
    let mut station = 0.0;
    let (mut cx, mut cy) = (Vec::new(), Vec::new());
    for seg in course_segments() {
        let length = match seg {
            PathSegment::Line { length_m }
            | PathSegment::Arc { length_m, .. }
            | PathSegment::Clothoid { length_m, .. } => length_m,
        };
        if matches!(seg, PathSegment::Arc { .. }) {
            let p = path.point_at(station + 0.5 * length);
            cx.push(p.x_m / 1000.0);
            cy.push(p.y_m / 1000.0);
        }
        station += length;
    }
    assert_eq!(cx.len(), COURSE_CURVES.len());
    // Equal scale: widen the shorter span to the plot's aspect (about 1.9 after margins).
    let (x0, x1) = span(&xs);
    let (y0, y1) = span(&ys);
    let aspect = 1.9;
    let (w, h) = (
        (x1 - x0).max(aspect * (y1 - y0)),
        (y1 - y0).max((x1 - x0) / aspect),
    );
    let (xm, ym) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let chart = XyChart::new(
        "Recognition course, plan view (11 curves, 40 / 100 / 250 m radius, 90 / 120 / 180 deg)",
        Axis::new("East", "km").with_range(xm - 0.55 * w, xm + 0.55 * w),
        Axis::new("North", "km").with_range(ym - 0.55 * h, ym + 0.55 * h),
    )
    .with_series(Series::line("Path", &xs, &ys))
    .with_series(Series::points("Curves 1-11 (arc middles)", &cx, &cy))
    .with_series(Series::points("Start", &xs[..1], &ys[..1]));
    Chart::Xy(chart).to_svg(SIZE).expect("renders")
}

fn span(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}

#[test]
fn the_course_plan_in_the_docs_is_the_course() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/course-plan.svg");
    let svg = plan_svg();
    if std::env::var_os("STEERFEEL_BLESS").is_some() {
        std::fs::write(&file, &svg).expect("writes the figure");
        return;
    }
    let on_disk = std::fs::read_to_string(&file).unwrap_or_default();
    assert!(
        on_disk == svg,
        "{} is stale: regenerate it with STEERFEEL_BLESS=1 cargo test -p steerfeel-demo --test course_plan",
        file.display()
    );
}
