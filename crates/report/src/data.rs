//! Data preparation shared by the charts: dropping non-finite values, fitting axis ranges, tick
//! label precision and thinning long lines to the pixel grid.

/// Running min / max of the finite values seen.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Extent {
    /// `(min, max)` once a finite value has been seen.
    pub bounds: Option<(f64, f64)>,
}

impl Extent {
    /// Widens the extent by `v` when `v` is finite.
    pub fn add(&mut self, v: f64) {
        if !v.is_finite() {
            return;
        }
        self.bounds = Some(match self.bounds {
            None => (v, v),
            Some((lo, hi)) => (lo.min(v), hi.max(v)),
        });
    }
}

/// The axis range to draw: `fixed` when given, else the data extent padded by `pad` of its span
/// on each side. A single value gets a symmetric window around it; no data gets `[0, 1]`.
pub(crate) fn fit_range(extent: Extent, fixed: Option<(f64, f64)>, pad: f64) -> (f64, f64) {
    if let Some(r) = fixed {
        return r;
    }
    match extent.bounds {
        None => (0.0, 1.0),
        Some((lo, hi)) => {
            let span = hi - lo;
            // A flat signal still needs a visible window; scale it with the value so 1e-6 and
            // 1e6 both read well.
            if span <= f64::EPSILON * lo.abs().max(hi.abs()).max(1.0) {
                let half = (lo.abs() * 0.1)
                    .max(1.0e-9)
                    .max(if lo == 0.0 { 1.0 } else { 0.0 });
                (lo - half, hi + half)
            } else {
                (lo - pad * span, hi + pad * span)
            }
        }
    }
}

/// Splits `points` into runs of finite points (a line must not bridge a gap in the data).
/// Returns the runs and how many points were dropped.
pub(crate) fn finite_runs(points: &[(f64, f64)]) -> (Vec<Vec<(f64, f64)>>, usize) {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    let mut dropped = 0;
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            run.push((x, y));
        } else {
            dropped += 1;
            if !run.is_empty() {
                runs.push(std::mem::take(&mut run));
            }
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    (runs, dropped)
}

/// Clips runs of points to the box `x` x `y`: segments crossing the edge are cut where they
/// cross it (Liang-Barsky), segments fully outside are dropped, so a line leaves the plot
/// instead of being squashed onto its border.
pub(crate) fn clip_runs(
    runs: &[Vec<(f64, f64)>],
    x: (f64, f64),
    y: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: (f64, f64)| p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1;
    let mut out = Vec::new();
    for run in runs {
        if run.len() == 1 {
            if inside(run[0]) {
                out.push(run.clone());
            }
            continue;
        }
        let mut current: Vec<(f64, f64)> = Vec::new();
        for w in run.windows(2) {
            match clip_segment(w[0], w[1], x, y) {
                Some((a, b)) => {
                    if current.last() != Some(&a) {
                        if !current.is_empty() {
                            out.push(std::mem::take(&mut current));
                        }
                        current.push(a);
                    }
                    current.push(b);
                }
                None => {
                    if !current.is_empty() {
                        out.push(std::mem::take(&mut current));
                    }
                }
            }
        }
        if !current.is_empty() {
            out.push(current);
        }
    }
    out
}

/// The part of segment `a`-`b` inside the box, if any.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    x: (f64, f64),
    y: (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x.0),
        (dx, x.1 - a.0),
        (-dy, a.1 - y.0),
        (dy, y.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

/// How many finite points lie outside the box (those a fixed axis range hides).
pub(crate) fn count_outside(points: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> usize {
    points
        .iter()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .filter(|p| p.0 < x.0 || p.0 > x.1 || p.1 < y.0 || p.1 > y.1)
        .count()
}

/// Largest distance, in pixels, of a dropped point from the thinned line.
pub(crate) const THIN_TOLERANCE_PX: f64 = 0.25;

/// Simplifies a polyline in pixel space (Ramer-Douglas-Peucker): every dropped point lies within
/// [`THIN_TOLERANCE_PX`] of the segment between the kept points around it. A 1 kHz trace of 10 s
/// has 10 000 points for some 800 pixel columns; keeping only the vertices the shape needs keeps
/// the SVG small, and it keeps a smooth curve smooth: the backends round every vertex to a whole
/// pixel, so a vertex every pixel drew a gentle slope as a staircase of one-pixel jogs, while a
/// few long segments draw it straight. The first and last points are always kept.
pub(crate) fn thin(
    points: &[(f64, f64)],
    x_units_per_px: f64,
    y_units_per_px: f64,
) -> Vec<(f64, f64)> {
    if points.len() <= 2 || !(x_units_per_px > 0.0 && y_units_per_px > 0.0) {
        return points.to_vec();
    }
    let px = |p: (f64, f64)| (p.0 / x_units_per_px, p.1 / y_units_per_px);
    let mut keep = vec![false; points.len()];
    keep[0] = true;
    keep[points.len() - 1] = true;
    let mut stack = vec![(0usize, points.len() - 1)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (pa, pb) = (px(points[a]), px(points[b]));
        let (dx, dy) = (pb.0 - pa.0, pb.1 - pa.1);
        let len2 = dx * dx + dy * dy;
        let mut worst = (0.0, a);
        for (k, &p) in points.iter().enumerate().take(b).skip(a + 1) {
            let q = px(p);
            // Distance to the segment (to its nearer end beyond either end).
            let t = if len2 > 0.0 {
                (((q.0 - pa.0) * dx + (q.1 - pa.1) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (ex, ey) = (q.0 - (pa.0 + t * dx), q.1 - (pa.1 + t * dy));
            let d = (ex * ex + ey * ey).sqrt();
            if d > worst.0 {
                worst = (d, k);
            }
        }
        if worst.0 > THIN_TOLERANCE_PX {
            keep[worst.1] = true;
            stack.push((a, worst.1));
            stack.push((worst.1, b));
        }
    }
    points
        .iter()
        .zip(&keep)
        .filter_map(|(p, &k)| k.then_some(*p))
        .collect()
}

/// Decimal places for the tick labels plotters puts on `[lo, hi]` with at most `max_ticks`
/// labels. Plotters steps by 1, 2 or 5 times a power of ten, choosing the finest step that
/// keeps the count within `max_ticks`; the same choice here makes every label show exactly the
/// digits its step needs (0.0, 0.5, 1.0 rather than 0, 0.5, 1).
pub(crate) fn tick_decimals(lo: f64, hi: f64, max_ticks: usize) -> usize {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) || max_ticks == 0 {
        return 0;
    }
    let mut exp = span.log10().floor() as i32 + 1;
    let count = |step: f64| ((hi / step).floor() - (lo / step).ceil() + 1.0).max(0.0) as usize;
    // Walk from coarse to fine steps; stop before the count exceeds the limit.
    let mut best_exp = exp;
    'search: for _ in 0..40 {
        for mantissa in [5.0, 2.0, 1.0] {
            let step = mantissa * 10f64.powi(exp - 1);
            if count(step) > max_ticks {
                break 'search;
            }
            best_exp = exp - 1;
        }
        exp -= 1;
    }
    (-best_exp).max(0) as usize
}

/// Formats a tick value with `decimals` places, without a "-0".
pub(crate) fn format_tick(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::coord::ranged1d::Ranged;
    use plotters::coord::types::RangedCoordf64;

    #[test]
    fn runs_break_at_non_finite_points() {
        let pts = [
            (0.0, 0.0),
            (1.0, f64::NAN),
            (2.0, 2.0),
            (3.0, 3.0),
            (f64::INFINITY, 4.0),
        ];
        let (runs, dropped) = finite_runs(&pts);
        assert_eq!(dropped, 2);
        assert_eq!(runs, vec![vec![(0.0, 0.0)], vec![(2.0, 2.0), (3.0, 3.0)]]);
    }

    /// Distance in pixels from `p` to the polyline through `kept` (x increasing).
    fn distance_px(p: (f64, f64), kept: &[(f64, f64)], xpp: f64, ypp: f64) -> f64 {
        kept.windows(2)
            .map(|w| {
                let (a, b) = ((w[0].0 / xpp, w[0].1 / ypp), (w[1].0 / xpp, w[1].1 / ypp));
                let q = (p.0 / xpp, p.1 / ypp);
                let (dx, dy) = (b.0 - a.0, b.1 - a.1);
                let len2 = dx * dx + dy * dy;
                let t = if len2 > 0.0 {
                    (((q.0 - a.0) * dx + (q.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                ((q.0 - a.0 - t * dx).powi(2) + (q.1 - a.1 - t * dy).powi(2)).sqrt()
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn thinning_keeps_the_line_within_a_quarter_pixel_with_few_vertices() {
        // A sine sampled at 10 kHz over 1 s on an 800 x 400 px plot.
        let n = 10_000;
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let t = i as f64 / n as f64;
                (t, (2.0 * std::f64::consts::PI * t).sin())
            })
            .collect();
        let (xpp, ypp) = (1.0 / 800.0, 2.0 / 400.0);
        let kept = thin(&pts, xpp, ypp);
        // A sine over 800 px needs a few dozen chords at a quarter pixel, not one per pixel.
        assert!(kept.len() < 100, "kept {} of {n}", kept.len());
        assert_eq!(kept.first(), pts.first());
        assert_eq!(kept.last(), pts.last());
        for p in pts.iter().step_by(7) {
            let d = distance_px(*p, &kept, xpp, ypp);
            assert!(
                d <= THIN_TOLERANCE_PX + 1e-9,
                "point {p:?} is {d} px from the thinned line"
            );
        }
        // A straight line keeps its two ends only: no vertex to round into a jog.
        let line: Vec<(f64, f64)> = (0..241).map(|i| (i as f64, 0.3 * i as f64)).collect();
        assert_eq!(thin(&line, 0.3, 0.3), vec![line[0], line[240]]);
    }

    #[test]
    fn flat_and_empty_data_still_get_a_window() {
        let mut e = Extent::default();
        assert_eq!(fit_range(e, None, 0.05), (0.0, 1.0));
        e.add(f64::NAN);
        assert_eq!(fit_range(e, None, 0.05), (0.0, 1.0));
        e.add(0.0);
        let (lo, hi) = fit_range(e, None, 0.05);
        assert!(lo < 0.0 && hi > 0.0);
        let mut e = Extent::default();
        e.add(50.0);
        let (lo, hi) = fit_range(e, None, 0.05);
        assert!(lo < 50.0 && hi > 50.0 && hi - lo < 20.0);
    }

    #[test]
    fn tick_precision_matches_the_ticks_plotters_draws() {
        // Independent check: ask plotters for its tick values and require that the chosen
        // precision prints each one exactly, and that one fewer decimal would not.
        let ranges = [
            (0.0, 1.0),
            (-0.05, 1.05),
            (-3.2, 4.7),
            (0.0, 120.0),
            (-0.013, 0.021),
            (12.3, 12.9),
            (-1500.0, 2600.0),
            (0.001, 0.0042),
        ];
        for &(lo, hi) in &ranges {
            for max_ticks in [5, 7, 8, 10] {
                let ticks = RangedCoordf64::from(lo..hi).key_points(max_ticks);
                let d = tick_decimals(lo, hi, max_ticks);
                for &t in &ticks {
                    let back: f64 = format_tick(t, d).parse().unwrap();
                    assert!(
                        (back - t).abs() <= 1e-9 * t.abs().max(1.0),
                        "[{lo}, {hi}] max {max_ticks}: {t} printed as {}",
                        format_tick(t, d)
                    );
                }
                if d > 0 && ticks.len() > 1 {
                    let coarser = ticks.iter().any(|&t| {
                        let back: f64 = format_tick(t, d - 1).parse().unwrap();
                        (back - t).abs() > 1e-9 * t.abs().max(1.0)
                    });
                    assert!(coarser, "[{lo}, {hi}] max {max_ticks}: {d} decimals is more than needed for {ticks:?}");
                }
            }
        }
    }

    #[test]
    fn clipping_cuts_lines_at_the_box_edge() {
        // y = x from 0 to 4 in the box [0, 4] x [0, 2]: visible from (0,0) to (2,2).
        let runs = vec![vec![(0.0, 0.0), (1.0, 1.0), (3.0, 3.0), (4.0, 4.0)]];
        let c = clip_runs(&runs, (0.0, 4.0), (0.0, 2.0));
        assert_eq!(c, vec![vec![(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)]]);
        // Leaving and re-entering gives two runs.
        let runs = vec![vec![(0.0, 1.0), (1.0, 3.0), (2.0, 1.0)]];
        let c = clip_runs(&runs, (0.0, 2.0), (0.0, 2.0));
        assert_eq!(
            c,
            vec![vec![(0.0, 1.0), (0.5, 2.0)], vec![(1.5, 2.0), (2.0, 1.0)]]
        );
        // Wholly outside: nothing.
        assert!(clip_runs(&[vec![(5.0, 5.0), (6.0, 6.0)]], (0.0, 1.0), (0.0, 1.0)).is_empty());
        assert_eq!(
            count_outside(
                &[(0.5, 0.5), (2.0, 0.5), (f64::NAN, 9.0)],
                (0.0, 1.0),
                (0.0, 1.0)
            ),
            1
        );
    }

    #[test]
    fn no_negative_zero_labels() {
        assert_eq!(format_tick(-0.0001, 2), "0.00");
        assert_eq!(format_tick(-0.5, 1), "-0.5");
    }
}
