//! Confusion-matrix heat map: rows are the true class, columns the predicted class, each cell
//! shows its count and its share of the row, shaded by that share.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::chart::frame::{self, text};
use crate::color::Rgb;
use crate::error::PlotError;
use crate::theme;

/// A confusion matrix of counts.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfusionChart {
    /// Title drawn above the plot.
    pub title: String,
    /// Class names, in row / column order.
    pub class_labels: Vec<String>,
    /// `counts[true][predicted]`, square, one row and column per label.
    pub counts: Vec<Vec<u64>>,
    /// Axis title of the rows, e.g. "True style".
    pub true_label: String,
    /// Axis title of the columns, e.g. "Recognized style".
    pub predicted_label: String,
}

impl ConfusionChart {
    /// A confusion matrix with axis titles "True class" and "Predicted class".
    pub fn new(title: impl Into<String>, class_labels: &[&str], counts: Vec<Vec<u64>>) -> Self {
        Self {
            title: title.into(),
            class_labels: class_labels.iter().map(|s| (*s).to_string()).collect(),
            counts,
            true_label: "True class".to_string(),
            predicted_label: "Predicted class".to_string(),
        }
    }

    /// Sets the axis titles (rows, columns).
    pub fn with_axis_titles(
        mut self,
        true_label: impl Into<String>,
        predicted_label: impl Into<String>,
    ) -> Self {
        self.true_label = true_label.into();
        self.predicted_label = predicted_label.into();
        self
    }

    fn validate(&self) -> Result<usize, PlotError> {
        let n = self.class_labels.len();
        let bad = |reason: String| PlotError::InvalidMatrix {
            chart: self.title.clone(),
            reason,
        };
        if n == 0 {
            return Err(bad("no class labels".to_string()));
        }
        if self.counts.len() != n {
            return Err(bad(format!(
                "{} rows for {n} class labels",
                self.counts.len()
            )));
        }
        if let Some((i, row)) = self.counts.iter().enumerate().find(|(_, r)| r.len() != n) {
            return Err(bad(format!(
                "row {i} has {} columns, expected {n}",
                row.len()
            )));
        }
        Ok(n)
    }

    /// Overall accuracy (trace over total), `None` when the matrix is empty.
    pub fn accuracy(&self) -> Option<f64> {
        let total: u64 = self.counts.iter().flatten().sum();
        let hits: u64 = self
            .counts
            .iter()
            .enumerate()
            .filter_map(|(i, r)| r.get(i))
            .sum();
        (total > 0).then(|| hits as f64 / total as f64)
    }

    pub(crate) fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), PlotError> {
        let n = self.validate()?;
        let total: u64 = self.counts.iter().flatten().sum();
        let hits: u64 = (0..n).map(|i| self.counts[i][i]).sum();
        let note = match self.accuracy() {
            Some(a) => format!(
                "Accuracy {:.1} % ({hits} of {total}); shading and percentages are shares of each true-class row",
                100.0 * a
            ),
            None => "No samples".to_string(),
        };
        let plot = frame::header(root, &self.title, &[], &[note])?;

        let row_labels: Vec<String> = self
            .class_labels
            .iter()
            .zip(&self.counts)
            .map(|(l, r)| format!("{l} (n = {})", r.iter().sum::<u64>()))
            .collect();
        let tick = text(theme::TICK_PX + 1.0, theme::INK);
        let mut widest = 0;
        for l in &row_labels {
            widest = widest.max(plot.estimate_text_size(l, &tick).map_err(frame::backend)?.0);
        }
        let y_area = widest as i32 + 16 + theme::AXIS_TITLE_PX as i32 + 14;
        let x_area = 56;
        // Square cells: centre a square plotting area in what is left.
        let (w, h) = plot.dim_in_pixel();
        let side = (h as i32 - x_area - 10).min(w as i32 - y_area - 20).max(50);
        let spare = (w as i32 - y_area - side).max(0);

        let mut chart = ChartBuilder::on(&plot)
            .margin_top(10)
            .margin_left(spare / 2)
            .margin_right(spare - spare / 2)
            .x_label_area_size(x_area)
            .y_label_area_size(y_area)
            .build_cartesian_2d(0.0..n as f64, 0.0..n as f64)
            .map_err(frame::backend)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(0)
            .y_labels(0)
            .x_desc(self.predicted_label.clone())
            .y_desc(self.true_label.clone())
            .axis_desc_style(text(theme::AXIS_TITLE_PX, theme::INK))
            .axis_style(theme::AXIS.stroke_width(1))
            .draw()
            .map_err(frame::backend)?;

        // Row 0 is drawn at the top, as matrices are written.
        let y_of = |i: usize| (n - 1 - i) as f64;
        // Cells shade from white to the palette's first colour as the row share goes to 1.
        let Rgb(r0, g0, b0) = Rgb::BLUE;
        let (r0, g0, b0) = (f64::from(r0), f64::from(g0), f64::from(b0));
        for (i, row) in self.counts.iter().enumerate() {
            let row_total: u64 = row.iter().sum();
            for (j, &c) in row.iter().enumerate() {
                let share = if row_total > 0 {
                    c as f64 / row_total as f64
                } else {
                    0.0
                };
                let mixc = |a: f64| (255.0 + (a - 255.0) * share).round() as u8;
                let fill = RGBColor(mixc(r0), mixc(g0), mixc(b0));
                let y = y_of(i);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(j as f64, y), (j as f64 + 1.0, y + 1.0)],
                        fill.filled(),
                    )))
                    .map_err(frame::backend)?;
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(j as f64, y), (j as f64 + 1.0, y + 1.0)],
                        theme::GRID_MAJOR.stroke_width(1),
                    )))
                    .map_err(frame::backend)?;
                let ink = if share > 0.5 { WHITE } else { theme::INK };
                let centre = chart.backend_coord(&(j as f64 + 0.5, y + 0.5));
                plot.draw(&Text::new(
                    c.to_string(),
                    (
                        centre.0 - plot.get_base_pixel().0,
                        centre.1 - plot.get_base_pixel().1 - 10,
                    ),
                    text(theme::CELL_PX + 2.0, ink).pos(Pos::new(HPos::Center, VPos::Center)),
                ))
                .map_err(frame::backend)?;
                if row_total > 0 {
                    plot.draw(&Text::new(
                        format!("{:.1} %", 100.0 * share),
                        (
                            centre.0 - plot.get_base_pixel().0,
                            centre.1 - plot.get_base_pixel().1 + 12,
                        ),
                        text(theme::TICK_PX, ink).pos(Pos::new(HPos::Center, VPos::Center)),
                    ))
                    .map_err(frame::backend)?;
                }
            }
        }
        // Class names at the cell centres, drawn in pixels on the plot area.
        let base = plot.get_base_pixel();
        for (j, label) in self.class_labels.iter().enumerate() {
            let p = chart.backend_coord(&(j as f64 + 0.5, 0.0));
            plot.draw(&Text::new(
                label.clone(),
                (p.0 - base.0, p.1 - base.1 + 8),
                tick.pos(Pos::new(HPos::Center, VPos::Top)),
            ))
            .map_err(frame::backend)?;
        }
        for (i, label) in row_labels.iter().enumerate() {
            let p = chart.backend_coord(&(0.0, y_of(i) + 0.5));
            plot.draw(&Text::new(
                label.clone(),
                (p.0 - base.0 - 8, p.1 - base.1),
                tick.pos(Pos::new(HPos::Right, VPos::Center)),
            ))
            .map_err(frame::backend)?;
        }
        root.present().map_err(frame::backend)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape_errors_are_reported() {
        let c = ConfusionChart::new("c", &["a", "b"], vec![vec![1, 2], vec![3]]);
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("row 1"), "{e}");
        let c = ConfusionChart::new("c", &["a", "b"], vec![vec![1, 2]]);
        assert!(c.validate().is_err());
    }

    #[test]
    fn accuracy_is_trace_over_total() {
        let c = ConfusionChart::new("c", &["a", "b"], vec![vec![8, 2], vec![1, 9]]);
        assert_eq!(c.accuracy(), Some(17.0 / 20.0));
        let c = ConfusionChart::new("c", &["a"], vec![vec![0]]);
        assert_eq!(c.accuracy(), None);
    }
}
