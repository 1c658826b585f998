//! What every section of the page shares: one colour per style and per controller, figure and
//! test names, trace decimation and table cells.

use steerfeel_core::Style;
use steerfeel_report::{Cell, Rgb};
use steerfeel_sim::scenario::ScenarioKind;
use steerfeel_sim::trace::Sample;

/// Colour of a style, the same in every chart.
pub fn style_color(style: Style) -> Rgb {
    match style {
        Style::Aggressive => Rgb(213, 94, 0),
        Style::Normal => Rgb(0, 114, 178),
        Style::Conservative => Rgb(0, 158, 115),
    }
}

/// Colour of the baseline controller.
pub const BASELINE_COLOR: Rgb = Rgb(120, 120, 120);
/// Colour of the MPC tracker.
pub const MPC_COLOR: Rgb = Rgb(204, 121, 167);
/// Colour of the Table 2 schedule.
pub const TABLE2_COLOR: Rgb = Rgb(86, 180, 233);

/// Most points drawn per series (traces are decimated evenly beyond this).
pub const MAX_POINTS: usize = 1200;

/// Style names in index order, for chart legends.
pub const STYLE_LABELS: [&str; 3] = [
    Style::Aggressive.name(),
    Style::Normal.name(),
    Style::Conservative.name(),
];

/// The paper's figure of a style's feel runs.
pub fn paper_figure(style: Style) -> &'static str {
    match style {
        Style::Normal => "Fig. 9",
        Style::Aggressive => "Fig. 10",
        Style::Conservative => "Fig. 11",
    }
}

/// A test's name in titles and captions.
pub fn test_title(kind: ScenarioKind) -> &'static str {
    match kind {
        ScenarioKind::Static => "static steering",
        ScenarioKind::Dlc => "double lane change",
        ScenarioKind::OnCenter => "on-center",
        ScenarioKind::Return => "return-to-center",
        ScenarioKind::Course => "course",
        ScenarioKind::SineSteer => "sine steer",
        ScenarioKind::BrakeInTurn => "braking in a turn",
    }
}

/// Every `k`-th sample so at most [`MAX_POINTS`] remain.
pub fn decimate(trace: &[Sample]) -> Vec<Sample> {
    let k = trace.len().div_ceil(MAX_POINTS).max(1);
    trace.iter().step_by(k).copied().collect()
}

/// One signal of a trace.
pub fn column(trace: &[Sample], f: fn(&Sample) -> f64) -> Vec<f64> {
    trace.iter().map(f).collect()
}

/// The x of a feel diagram: the controller's steering motion intensity, or the lateral
/// acceleration where a controller has none (the baseline).
pub fn intensity(s: &Sample) -> f64 {
    if s.intensity_mps2.is_finite() {
        s.intensity_mps2
    } else {
        s.lateral_accel_mps2
    }
}

/// A confusion matrix as chart counts.
pub fn matrix(m: &[[usize; 3]; 3]) -> Vec<Vec<u64>> {
    m.iter()
        .map(|r| r.iter().map(|&c| c as u64).collect())
        .collect()
}

/// A table cell of an optional number (`n/a` when absent).
pub fn opt_cell(v: Option<f64>, decimals: usize) -> Cell {
    Cell::number(v.unwrap_or(f64::NAN), decimals)
}
