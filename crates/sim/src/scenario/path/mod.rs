//! Reference path geometry: a planar curve sampled by station, with heading and curvature.
//!
//! A path is built either from analytic pieces ([`PathSegment`]: straight lines, circular arcs and
//! clothoids) or from a dense list of points. Internally it is one polyline with a fixed sample
//! spacing, carrying station `s`, position, continuous (unwrapped) heading and curvature at every
//! sample. Drivers look points up by station and project the vehicle onto it; the metrics use it to
//! measure lateral deviation.

use serde::Serialize;

mod angle;
mod error;
mod point;
mod projection;
mod segment;

pub use angle::wrap_angle_rad;
pub use error::PathError;
pub use point::PathPoint;
pub use projection::Projection;
pub use segment::PathSegment;

/// A reference path: a polyline with station, heading and curvature at every sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Path {
    station_m: Vec<f64>,
    x_m: Vec<f64>,
    y_m: Vec<f64>,
    heading_rad: Vec<f64>,
    curvature_1pm: Vec<f64>,
}

/// Integration sub-step for analytic segments; small enough that clothoid position errors stay
/// far below a millimetre over a kilometre of road.
const INTEGRATION_STEP_M: f64 = 0.05;

impl Path {
    /// Builds a path from analytic segments, starting at `(x0, y0)` with heading `heading0`,
    /// sampled every `spacing_m` metres (plus the exact end point).
    pub fn from_segments(
        start_x_m: f64,
        start_y_m: f64,
        start_heading_rad: f64,
        segments: &[PathSegment],
        spacing_m: f64,
    ) -> Result<Path, PathError> {
        for (v, name) in [
            (start_x_m, "start_x_m"),
            (start_y_m, "start_y_m"),
            (start_heading_rad, "start_heading_rad"),
            (spacing_m, "spacing_m"),
        ] {
            if !v.is_finite() {
                return Err(PathError::NonFinite(name));
            }
        }
        if spacing_m <= 0.0 {
            return Err(PathError::NonPositive("spacing_m"));
        }
        for seg in segments {
            let ok = match *seg {
                PathSegment::Line { length_m } => length_m.is_finite(),
                PathSegment::Arc {
                    length_m,
                    curvature_1pm,
                } => length_m.is_finite() && curvature_1pm.is_finite(),
                PathSegment::Clothoid {
                    length_m,
                    start_curvature_1pm,
                    end_curvature_1pm,
                } => {
                    length_m.is_finite()
                        && start_curvature_1pm.is_finite()
                        && end_curvature_1pm.is_finite()
                }
            };
            if !ok {
                return Err(PathError::NonFinite("segment"));
            }
            if seg.length_m() <= 0.0 {
                return Err(PathError::NonPositive("segment.length_m"));
            }
        }
        if segments.is_empty() {
            return Err(PathError::TooFewPoints);
        }

        let mut path = Path {
            station_m: vec![0.0],
            x_m: vec![start_x_m],
            y_m: vec![start_y_m],
            heading_rad: vec![start_heading_rad],
            curvature_1pm: vec![segments[0].curvature_at(0.0)],
        };
        let (mut x, mut y, mut psi) = (start_x_m, start_y_m, start_heading_rad);
        let mut s = 0.0;
        let mut segment_start_s = 0.0;
        let mut next_sample_s = spacing_m;
        for seg in segments {
            let length = seg.length_m();
            let n = (length / INTEGRATION_STEP_M).ceil().max(1.0) as usize;
            let h = length / n as f64;
            for i in 0..n {
                let u0 = i as f64 * h;
                // Heading is the integral of curvature; curvature is at most linear within a
                // segment, so the midpoint rule for heading is exact and Simpson's rule on
                // (cos, sin) gives the position to high order.
                let k0 = seg.curvature_at(u0);
                let km = seg.curvature_at(u0 + 0.5 * h);
                let k1 = seg.curvature_at(u0 + h);
                let psi_m = psi + 0.5 * h * (k0 + km) * 0.5;
                let psi_1 = psi + h * km;
                x += h / 6.0 * (psi.cos() + 4.0 * psi_m.cos() + psi_1.cos());
                y += h / 6.0 * (psi.sin() + 4.0 * psi_m.sin() + psi_1.sin());
                psi = psi_1;
                // From the segment start, not by summing steps, so the end lands exactly.
                s = segment_start_s + (i + 1) as f64 * h;
                if s >= next_sample_s - 1e-9 {
                    path.push(s, x, y, psi, k1);
                    next_sample_s += spacing_m;
                }
            }
            segment_start_s += length;
            s = segment_start_s;
        }
        let last = path.station_m.len() - 1;
        if s - path.station_m[last] > 1e-9 {
            let k_end = segments[segments.len() - 1].curvature_at(f64::INFINITY);
            path.push(s, x, y, psi, k_end);
        }
        Ok(path)
    }

    /// Builds a path through dense points (e.g. a sampled analytic curve). Station is the
    /// cumulative chord length; heading and curvature come from central differences.
    pub fn from_points(points: &[(f64, f64)]) -> Result<Path, PathError> {
        let mut xs: Vec<f64> = Vec::with_capacity(points.len());
        let mut ys: Vec<f64> = Vec::with_capacity(points.len());
        for &(x, y) in points {
            if !x.is_finite() || !y.is_finite() {
                return Err(PathError::NonFinite("points"));
            }
            // Drop repeated points: they have no direction.
            if let (Some(&px), Some(&py)) = (xs.last(), ys.last()) {
                if (x - px).hypot(y - py) < 1e-9 {
                    continue;
                }
            }
            xs.push(x);
            ys.push(y);
        }
        let n = xs.len();
        if n < 2 {
            return Err(PathError::TooFewPoints);
        }
        let mut station = vec![0.0; n];
        for i in 1..n {
            station[i] = station[i - 1] + (xs[i] - xs[i - 1]).hypot(ys[i] - ys[i - 1]);
        }
        // Central differences inside, one-sided at the ends.
        let stencil = |i: usize| {
            if i == 0 {
                (0, 1)
            } else if i == n - 1 {
                (n - 2, n - 1)
            } else {
                (i - 1, i + 1)
            }
        };
        let mut heading: Vec<f64> = (0..n)
            .map(|i| {
                let (a, b) = stencil(i);
                (ys[b] - ys[a]).atan2(xs[b] - xs[a])
            })
            .collect();
        for i in 1..n {
            heading[i] = heading[i - 1] + wrap_angle_rad(heading[i] - heading[i - 1]);
        }
        let curvature: Vec<f64> = (0..n)
            .map(|i| {
                if n < 3 {
                    return 0.0;
                }
                let (a, b) = stencil(i);
                (heading[b] - heading[a]) / (station[b] - station[a])
            })
            .collect();
        Ok(Path {
            station_m: station,
            x_m: xs,
            y_m: ys,
            heading_rad: heading,
            curvature_1pm: curvature,
        })
    }

    fn push(&mut self, s: f64, x: f64, y: f64, psi: f64, k: f64) {
        self.station_m.push(s);
        self.x_m.push(x);
        self.y_m.push(y);
        self.heading_rad.push(psi);
        self.curvature_1pm.push(k);
    }

    /// Total length.
    pub fn length_m(&self) -> f64 {
        self.station_m[self.station_m.len() - 1]
    }

    /// Number of stored samples.
    pub fn sample_count(&self) -> usize {
        self.station_m.len()
    }

    /// The stored sample `i` (clamped to the last one).
    pub fn sample(&self, i: usize) -> PathPoint {
        let i = i.min(self.station_m.len() - 1);
        PathPoint {
            station_m: self.station_m[i],
            x_m: self.x_m[i],
            y_m: self.y_m[i],
            heading_rad: self.heading_rad[i],
            curvature_1pm: self.curvature_1pm[i],
        }
    }

    /// Index of the polyline piece that contains station `s` (clamped), a starting hint for
    /// [`Path::project_local`].
    pub fn piece_at(&self, station_m: f64) -> usize {
        self.piece_index(station_m)
    }

    /// Index `i` of the polyline piece `[i, i+1]` that contains station `s` (clamped).
    fn piece_index(&self, s: f64) -> usize {
        let n = self.station_m.len();
        match self
            .station_m
            .binary_search_by(|probe| probe.partial_cmp(&s).unwrap_or(std::cmp::Ordering::Less))
        {
            Ok(i) => i.min(n - 2),
            Err(i) => i.saturating_sub(1).min(n - 2),
        }
    }

    /// The point at station `s`, linearly interpolated. Before the start and past the end the
    /// path continues straight along its end tangents with zero curvature.
    pub fn point_at(&self, station_m: f64) -> PathPoint {
        let n = self.station_m.len();
        let s = if station_m.is_finite() {
            station_m
        } else {
            0.0
        };
        if s <= 0.0 {
            let p = self.sample(0);
            return PathPoint {
                station_m: s,
                x_m: p.x_m + s * p.heading_rad.cos(),
                y_m: p.y_m + s * p.heading_rad.sin(),
                heading_rad: p.heading_rad,
                curvature_1pm: if s < 0.0 { 0.0 } else { p.curvature_1pm },
            };
        }
        let end = self.length_m();
        if s >= end {
            let p = self.sample(n - 1);
            let d = s - end;
            return PathPoint {
                station_m: s,
                x_m: p.x_m + d * p.heading_rad.cos(),
                y_m: p.y_m + d * p.heading_rad.sin(),
                heading_rad: p.heading_rad,
                curvature_1pm: if d > 0.0 { 0.0 } else { p.curvature_1pm },
            };
        }
        let i = self.piece_index(s);
        let (s0, s1) = (self.station_m[i], self.station_m[i + 1]);
        let t = ((s - s0) / (s1 - s0)).clamp(0.0, 1.0);
        let lerp = |v: &[f64]| v[i] + t * (v[i + 1] - v[i]);
        PathPoint {
            station_m: s,
            x_m: lerp(&self.x_m),
            y_m: lerp(&self.y_m),
            heading_rad: lerp(&self.heading_rad),
            curvature_1pm: lerp(&self.curvature_1pm),
        }
    }

    /// Curvature at station `s` (see [`Path::point_at`]).
    pub fn curvature_at(&self, station_m: f64) -> f64 {
        self.point_at(station_m).curvature_1pm
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn arc_closes_a_circle() {
        let r = 50.0;
        let p = Path::from_segments(
            0.0,
            0.0,
            0.0,
            &[PathSegment::Arc {
                length_m: 2.0 * PI * r,
                curvature_1pm: 1.0 / r,
            }],
            0.5,
        )
        .unwrap();
        let end = p.point_at(p.length_m());
        assert!(end.x_m.abs() < 1e-6 && end.y_m.abs() < 1e-6, "{end:?}");
        assert!((end.heading_rad - 2.0 * PI).abs() < 1e-9);
        // Quarter circle: (R, R).
        let q = p.point_at(0.5 * PI * r);
        assert!(
            (q.x_m - r).abs() < 1e-6 && (q.y_m - r).abs() < 1e-6,
            "{q:?}"
        );
    }

    #[test]
    fn clothoid_heading_is_quadratic_in_station() {
        let l = 40.0;
        let k1 = 0.02;
        let p = Path::from_segments(
            0.0,
            0.0,
            0.0,
            &[PathSegment::Clothoid {
                length_m: l,
                start_curvature_1pm: 0.0,
                end_curvature_1pm: k1,
            }],
            0.25,
        )
        .unwrap();
        for s in [10.0, 20.0, 40.0] {
            let expect = k1 * s * s / (2.0 * l);
            assert!((p.point_at(s).heading_rad - expect).abs() < 1e-9);
            assert!((p.curvature_at(s) - k1 * s / l).abs() < 1e-9);
        }
        // Fresnel-integral series for the end point: x = l(1 - a^2/10), y = l(a/3 - a^3/42),
        // with a = k1 l / 2 the end heading.
        let a: f64 = k1 * l / 2.0;
        let x = l * (1.0 - a.powi(2) / 10.0 + a.powi(4) / 216.0);
        let y = l * (a / 3.0 - a.powi(3) / 42.0 + a.powi(5) / 1320.0);
        let e = p.point_at(l);
        assert!(
            (e.x_m - x).abs() < 1e-4 && (e.y_m - y).abs() < 1e-4,
            "{e:?}"
        );
    }

    #[test]
    fn projection_signs_and_extension() {
        let p = Path::from_segments(0.0, 0.0, 0.0, &[PathSegment::Line { length_m: 100.0 }], 1.0)
            .unwrap();
        let pr = p.project(30.3, 2.0);
        assert!((pr.station_m - 30.3).abs() < 1e-9);
        assert!((pr.lateral_offset_m - 2.0).abs() < 1e-9);
        let pr = p.project(130.0, -1.5);
        assert!((pr.station_m - 130.0).abs() < 1e-9);
        assert!((pr.lateral_offset_m + 1.5).abs() < 1e-9);
        assert!((pr.heading_error_rad(0.1) - 0.1).abs() < 1e-12);
    }

    #[test]
    fn local_projection_follows_a_point_around_an_arc() {
        // A point circling at radius 40 + offset, 0.3 m of arc per call: the walk from the
        // last piece must give the radial offset and the arc station of the angle.
        let r = 40.0;
        let p = Path::from_segments(
            0.0,
            -r,
            0.0,
            &[PathSegment::Arc {
                length_m: 1.5 * PI * r,
                curvature_1pm: 1.0 / r,
            }],
            0.5,
        )
        .unwrap();
        let mut piece = 0;
        for k in 0..300 {
            let theta = k as f64 * 0.3 / r;
            let off = 0.8 * (k as f64 * 0.05).sin();
            let rr = r - off;
            let (x, y) = (rr * theta.sin(), -rr * theta.cos());
            let (pr, i) = p.project_local(x, y, piece, 10.0);
            piece = i;
            assert!(
                (pr.station_m - r * theta).abs() < 1e-2,
                "k {k}: {}",
                pr.station_m
            );
            assert!((pr.lateral_offset_m - off).abs() < 1e-2, "k {k}");
            let full = p.project(x, y);
            assert!((full.station_m - pr.station_m).abs() < 1e-9, "k {k}");
        }
        // A hint far behind the point is limited to the window.
        let (pr, _) = p.project_local(r, 0.0, 0, 5.0);
        assert!(pr.station_m < 8.0, "{}", pr.station_m);
    }

    #[test]
    fn projection_on_circle_gives_radial_offset() {
        let r = 40.0;
        let p = Path::from_segments(
            0.0,
            0.0,
            0.0,
            &[PathSegment::Arc {
                length_m: PI * r,
                curvature_1pm: 1.0 / r,
            }],
            0.2,
        )
        .unwrap();
        // Centre at (0, r). A point at radius r - 1 (inside, i.e. left) at angle 60 deg.
        let th = 60f64.to_radians();
        let (x, y) = ((r - 1.0) * th.sin(), r - (r - 1.0) * th.cos());
        let pr = p.project_near(x, y, 40.0, 20.0);
        assert!((pr.lateral_offset_m - 1.0).abs() < 1e-3, "{pr:?}");
        assert!((pr.station_m - r * th).abs() < 0.05, "{pr:?}");
    }

    #[test]
    fn from_points_recovers_circle_curvature() {
        let r = 30.0;
        let pts: Vec<(f64, f64)> = (0..=200)
            .map(|i| {
                let a = i as f64 * 0.01;
                (r * a.sin(), r - r * a.cos())
            })
            .collect();
        let p = Path::from_points(&pts).unwrap();
        assert!((p.curvature_at(30.0) - 1.0 / r).abs() < 1e-4);
        assert!((p.length_m() - 2.0 * r).abs() < 1e-3);
    }

    #[test]
    fn bad_input_is_refused() {
        assert_eq!(
            Path::from_segments(0.0, 0.0, 0.0, &[PathSegment::Line { length_m: -1.0 }], 1.0),
            Err(PathError::NonPositive("segment.length_m"))
        );
        assert_eq!(
            Path::from_points(&[(0.0, 0.0), (0.0, 0.0)]),
            Err(PathError::TooFewPoints)
        );
        assert_eq!(
            Path::from_points(&[(0.0, f64::NAN), (1.0, 0.0)]),
            Err(PathError::NonFinite("points"))
        );
    }
}
