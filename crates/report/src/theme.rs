//! One place for the look of every chart: colours, font sizes, line widths. Consistency between
//! figures is what lets a reader compare them at a glance.

use plotters::style::RGBColor;

use crate::color::Rgb;

/// The colour of item `i`: its own when set, else palette colour `i` ([`Rgb::palette`]).
pub(crate) fn series_color(own: Option<Rgb>, i: usize) -> RGBColor {
    own.unwrap_or_else(|| Rgb::palette(i)).plotters()
}

/// Target / reference curves: black, dashed, so they read as "what should happen".
pub(crate) const TARGET: RGBColor = RGBColor(0x11, 0x11, 0x11);
/// Text colour.
pub(crate) const INK: RGBColor = RGBColor(0x22, 0x22, 0x22);
/// Secondary text (notes, empty-plot message).
pub(crate) const MUTED: RGBColor = RGBColor(0x66, 0x66, 0x66);
/// Major gridlines.
pub(crate) const GRID_MAJOR: RGBColor = RGBColor(0xD0, 0xD0, 0xD0);
/// Minor gridlines.
pub(crate) const GRID_MINOR: RGBColor = RGBColor(0xEE, 0xEE, 0xEE);
/// Axis lines.
pub(crate) const AXIS: RGBColor = RGBColor(0x55, 0x55, 0x55);

// Text sizes follow plotters' convention: the drawn em square is `size / 1.24` px (so 23 gives
// an 18.5 px title), in SVG and PNG alike.

/// Chart title size.
pub(crate) const TITLE_PX: f64 = 23.0;
/// Axis title size.
pub(crate) const AXIS_TITLE_PX: f64 = 18.0;
/// Tick label size.
pub(crate) const TICK_PX: f64 = 16.0;
/// Legend text size.
pub(crate) const LEGEND_PX: f64 = 17.0;
/// Notes under the legend.
pub(crate) const NOTE_PX: f64 = 15.5;
/// Numbers written inside heat-map cells.
pub(crate) const CELL_PX: f64 = 20.0;

/// Width of data lines, px.
pub(crate) const LINE_W: u32 = 2;
/// Radius of scatter / marker points, px.
pub(crate) const POINT_R: u32 = 3;
/// Dash length and gap of target curves, px.
pub(crate) const DASH: (u32, u32) = (8, 5);

/// Maximum number of tick labels on x and y; plotters picks "nice" values up to this many.
pub(crate) const X_TICKS: usize = 8;
/// See [`X_TICKS`].
pub(crate) const Y_TICKS: usize = 7;
