//! Fixed-size lookup tables: piecewise-linear in one variable (speed schedules) and bilinear in two
//! (speed x steering angle). Inputs outside the breakpoints clamp to the end values, so a table never
//! extrapolates into numbers nobody calibrated.

/// Index of the segment holding `x` and the interpolation fraction in it, clamped to the ends.
///
/// `breakpoints` must be strictly increasing (calibration validation checks it). A non-finite `x`
/// lands on the first breakpoint rather than producing NaN.
fn locate(breakpoints: &[f64], x: f64) -> (usize, f64) {
    let n = breakpoints.len();
    if n < 2 || x.is_nan() || x <= breakpoints[0] {
        return (0, 0.0);
    }
    if x >= breakpoints[n - 1] {
        return (n - 2, 1.0);
    }
    // Tables are short (<= 16 points): a linear scan beats a binary search on branch prediction.
    let mut i = 0;
    while i + 2 < n && x >= breakpoints[i + 1] {
        i += 1;
    }
    let span = breakpoints[i + 1] - breakpoints[i];
    (i, (x - breakpoints[i]) / span)
}

/// Piecewise-linear interpolation of `values` over `breakpoints`, clamped at both ends.
pub fn interp1(breakpoints: &[f64], values: &[f64], x: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    if values.len() == 1 || breakpoints.len() != values.len() {
        return values[0];
    }
    let (i, t) = locate(breakpoints, x);
    values[i] + t * (values[i + 1] - values[i])
}

/// A point located once in a breakpoint table, to interpolate several value tables that share
/// those breakpoints with one search (the speed schedules of one section).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Located {
    index: usize,
    fraction: f64,
    breakpoints: usize,
}

impl Located {
    /// Locates `x` in `breakpoints` (clamped at both ends, as [`interp1`]).
    pub fn new(breakpoints: &[f64], x: f64) -> Self {
        let (index, fraction) = locate(breakpoints, x);
        Self {
            index,
            fraction,
            breakpoints: breakpoints.len(),
        }
    }

    /// `interp1(breakpoints, values, x)` for the breakpoints and `x` this point was located with,
    /// bit for bit.
    pub fn interp(&self, values: &[f64]) -> f64 {
        if values.is_empty() {
            return 0.0;
        }
        if values.len() == 1 || self.breakpoints != values.len() {
            return values[0];
        }
        let i = self.index;
        values[i] + self.fraction * (values[i + 1] - values[i])
    }
}

/// Bilinear interpolation of `values[row][col]`, rows over `row_breakpoints`, columns over
/// `col_breakpoints`, clamped at the edges.
pub fn interp2<const R: usize, const C: usize>(
    row_breakpoints: &[f64; R],
    col_breakpoints: &[f64; C],
    values: &[[f64; C]; R],
    row: f64,
    col: f64,
) -> f64 {
    Located2::new(row_breakpoints, col_breakpoints, row, col).interp(values)
}

/// A point located once in a row and a column breakpoint table, to interpolate several bilinear
/// tables that share those breakpoints with one search per axis (the hysteresis model's four
/// speed x angle tables).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Located2<const R: usize, const C: usize> {
    row: (usize, f64),
    col: (usize, f64),
}

impl<const R: usize, const C: usize> Located2<R, C> {
    /// Locates `(row, col)` in the breakpoints (clamped at the edges, as [`interp2`]).
    pub fn new(row_breakpoints: &[f64; R], col_breakpoints: &[f64; C], row: f64, col: f64) -> Self {
        Self {
            row: if R > 1 {
                locate(row_breakpoints, row)
            } else {
                (0, 0.0)
            },
            col: if C > 1 {
                locate(col_breakpoints, col)
            } else {
                (0, 0.0)
            },
        }
    }

    /// `interp2(row_breakpoints, col_breakpoints, values, row, col)` for the breakpoints and
    /// point this was located with.
    pub fn interp(&self, values: &[[f64; C]; R]) -> f64 {
        if R == 0 || C == 0 {
            return 0.0;
        }
        let ((i, ti), (j, tj)) = (self.row, self.col);
        let i1 = if R > 1 { i + 1 } else { i };
        let j1 = if C > 1 { j + 1 } else { j };
        let a = values[i][j] + tj * (values[i][j1] - values[i][j]);
        let b = values[i1][j] + tj * (values[i1][j1] - values[i1][j]);
        a + ti * (b - a)
    }
}

/// True when `breakpoints` are all finite and strictly increasing.
pub fn strictly_increasing(breakpoints: &[f64]) -> bool {
    breakpoints.iter().all(|b| b.is_finite()) && breakpoints.windows(2).all(|w| w[1] > w[0])
}

/// Smoothstep 0..1 between `a` and `b`.
pub fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    if b <= a {
        return if x >= b { 1.0 } else { 0.0 };
    }
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One search for several tables gives interp1's result bit for bit, at and between the
    /// breakpoints, outside them, for NaN, and for a table whose length does not match.
    #[test]
    fn located_point_interpolates_exactly_like_interp1() {
        let x = crate::schedule::SCHEDULE_SPEEDS_MPS;
        let y = [0.0, 1.5, 1.8, 2.0, 2.0, 2.7, 3.1, -4.0];
        let short = [7.0, 8.0];
        let mut v = -3.0;
        while v < 60.0 {
            let at = Located::new(&x, v);
            assert_eq!(at.interp(&y).to_bits(), interp1(&x, &y, v).to_bits(), "{v}");
            assert_eq!(at.interp(&short), interp1(&x, &short, v), "{v}");
            v += 0.173;
        }
        for v in x
            .iter()
            .copied()
            .chain([f64::NAN, f64::INFINITY, f64::NEG_INFINITY])
        {
            let at = Located::new(&x, v);
            assert_eq!(at.interp(&y).to_bits(), interp1(&x, &y, v).to_bits(), "{v}");
        }
        assert_eq!(Located::new(&x, 1.0).interp(&[]), 0.0);
    }

    #[test]
    fn interp1_hits_breakpoints_midpoints_and_clamps() {
        let x = [0.0, 1.0, 3.0];
        let y = [10.0, 20.0, 0.0];
        assert_eq!(interp1(&x, &y, 0.0), 10.0);
        assert_eq!(interp1(&x, &y, 0.5), 15.0);
        assert_eq!(interp1(&x, &y, 2.0), 10.0);
        assert_eq!(interp1(&x, &y, 3.0), 0.0);
        assert_eq!(interp1(&x, &y, -5.0), 10.0);
        assert_eq!(interp1(&x, &y, 99.0), 0.0);
        assert_eq!(interp1(&x, &y, f64::NAN), 10.0);
    }

    #[test]
    fn interp2_is_bilinear() {
        let r = [0.0, 2.0];
        let c = [0.0, 1.0];
        let v = [[0.0, 1.0], [2.0, 3.0]]; // v = row + col
        let got = interp2(&r, &c, &v, 1.0, 0.25);
        assert!((got - 1.25).abs() < 1e-12);
        assert_eq!(interp2(&r, &c, &v, 9.0, 9.0), 3.0);
    }

    #[test]
    fn one_located_point_serves_several_tables_on_the_same_grid() {
        // 3 x 4 grid, points inside, on breakpoints, outside and NaN: each table's value is the
        // bilinear formula, checked against the plane it was made from.
        let r = [0.0, 10.0, 30.0];
        let c = [0.0, 0.5, 1.5, 6.0];
        let plane = |k: f64| -> [[f64; 4]; 3] {
            core::array::from_fn(|i| core::array::from_fn(|j| k * r[i] + c[j] - 2.0))
        };
        let (p1, p2) = (plane(0.1), plane(-3.0));
        for (row, col) in [
            (5.0, 1.0),
            (10.0, 0.5),
            (45.0, 7.0),
            (-1.0, -1.0),
            (20.0, 3.0),
        ] {
            let at = Located2::new(&r, &c, row, col);
            let (rr, cc) = (row.clamp(0.0, 30.0), col.clamp(0.0, 6.0));
            assert!((at.interp(&p1) - (0.1 * rr + cc - 2.0)).abs() < 1e-12);
            assert!((at.interp(&p2) - (-3.0 * rr + cc - 2.0)).abs() < 1e-12);
        }
        let nan = Located2::new(&r, &c, f64::NAN, f64::NAN);
        assert_eq!(nan.interp(&p1), p1[0][0]);
    }

    #[test]
    fn monotonicity_check() {
        assert!(strictly_increasing(&[0.0, 1.0, 2.0]));
        assert!(!strictly_increasing(&[0.0, 1.0, 1.0]));
        assert!(!strictly_increasing(&[0.0, f64::NAN]));
    }
}
