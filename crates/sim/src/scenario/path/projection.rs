//! Projecting a world point onto the path: closest point, lateral offset and path heading.

use super::{wrap_angle_rad, Path};

/// Where a world point lies relative to the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Station of the closest path point (may lie before 0 or past the end: the path is
    /// extended by straight lines along its end tangents).
    pub station_m: f64,
    /// Signed distance from the path, positive when the point lies to the left of the path.
    pub lateral_offset_m: f64,
    /// Path tangent heading at the projection.
    pub path_heading_rad: f64,
}

impl Projection {
    /// Heading error of a body with heading `yaw_rad`: `yaw - path heading`, wrapped to (-pi, pi].
    pub fn heading_error_rad(&self, yaw_rad: f64) -> f64 {
        wrap_angle_rad(yaw_rad - self.path_heading_rad)
    }
}

impl Path {
    /// Projects a world point onto the whole path (closest point; O(samples)).
    pub fn project(&self, x_m: f64, y_m: f64) -> Projection {
        self.project_range(x_m, y_m, 0, self.station_m.len() - 1)
    }

    /// Projects a world point onto the part of the path within `window_m` of station `hint_m`.
    /// Cheap, and it cannot jump to another branch where the path crosses itself.
    pub fn project_near(&self, x_m: f64, y_m: f64, hint_m: f64, window_m: f64) -> Projection {
        let w = if window_m.is_finite() {
            window_m.abs()
        } else {
            0.0
        };
        let h = if hint_m.is_finite() { hint_m } else { 0.0 };
        let lo = self.piece_index(h - w);
        let hi = (self.piece_index(h + w) + 1).min(self.station_m.len() - 1);
        self.project_range(x_m, y_m, lo, hi)
    }

    /// Closest point over pieces `[lo, hi)`; pieces at the path ends extend to infinity.
    fn project_range(&self, x_m: f64, y_m: f64, lo: usize, hi: usize) -> Projection {
        let last_piece = self.station_m.len() - 2;
        let mut best = (f64::INFINITY, 0usize, 0.0f64);
        for i in lo..hi.max(lo + 1).min(last_piece + 1) {
            let (d2, t) = self.piece_distance2(x_m, y_m, i);
            if d2 < best.0 {
                best = (d2, i, t);
            }
        }
        let (_, i, t) = best;
        self.projection_on(x_m, y_m, i, t)
    }

    /// Projects a world point by walking from polyline piece `hint` (as returned by an
    /// earlier call) to the nearest piece: forward, or else backward, while the next piece is
    /// closer, at most about `window_m` of path either way. Costs a few pieces per call when
    /// the point moves little between calls, and, like [`Path::project_near`], cannot jump to
    /// another branch where the path crosses itself. Returns the projection and the piece.
    pub fn project_local(
        &self,
        x_m: f64,
        y_m: f64,
        hint: usize,
        window_m: f64,
    ) -> (Projection, usize) {
        let last_piece = self.station_m.len() - 2;
        let spacing = self.length_m() / (last_piece + 1) as f64;
        let max_steps = if window_m.is_finite() && spacing > 0.0 {
            (window_m.abs() / spacing).ceil() as usize + 1
        } else {
            0
        };
        let mut i = hint.min(last_piece);
        let (mut d2, mut t) = self.piece_distance2(x_m, y_m, i);
        let mut moved = false;
        for _ in 0..max_steps {
            if i >= last_piece {
                break;
            }
            let (d2n, tn) = self.piece_distance2(x_m, y_m, i + 1);
            if d2n >= d2 {
                break;
            }
            (i, d2, t, moved) = (i + 1, d2n, tn, true);
        }
        if !moved {
            for _ in 0..max_steps {
                if i == 0 {
                    break;
                }
                let (d2p, tp) = self.piece_distance2(x_m, y_m, i - 1);
                if d2p >= d2 {
                    break;
                }
                (i, d2, t) = (i - 1, d2p, tp);
            }
        }
        (self.projection_on(x_m, y_m, i, t), i)
    }

    /// Squared distance from a point to piece `i` and the foot's parameter on it; the first
    /// and last pieces extend to infinity.
    fn piece_distance2(&self, x_m: f64, y_m: f64, i: usize) -> (f64, f64) {
        let last_piece = self.station_m.len() - 2;
        let (ax, ay) = (self.x_m[i], self.y_m[i]);
        let (dx, dy) = (self.x_m[i + 1] - ax, self.y_m[i + 1] - ay);
        let len2 = dx * dx + dy * dy;
        let mut t = ((x_m - ax) * dx + (y_m - ay) * dy) / len2;
        let t_min = if i == 0 { f64::NEG_INFINITY } else { 0.0 };
        let t_max = if i == last_piece { f64::INFINITY } else { 1.0 };
        t = t.clamp(t_min, t_max);
        let (px, py) = (ax + t * dx, ay + t * dy);
        ((x_m - px).powi(2) + (y_m - py).powi(2), t)
    }

    /// The projection of a point whose foot lies at parameter `t` on piece `i`.
    fn projection_on(&self, x_m: f64, y_m: f64, i: usize, t: f64) -> Projection {
        let (ax, ay) = (self.x_m[i], self.y_m[i]);
        let (dx, dy) = (self.x_m[i + 1] - ax, self.y_m[i + 1] - ay);
        let len = dx.hypot(dy);
        let station = self.station_m[i] + t * (self.station_m[i + 1] - self.station_m[i]);
        // Left of the chord is positive: z-component of chord x (point - foot).
        let (px, py) = (ax + t * dx, ay + t * dy);
        let lateral = (dx * (y_m - py) - dy * (x_m - px)) / len;
        Projection {
            station_m: station,
            lateral_offset_m: lateral,
            path_heading_rad: self.point_at(station).heading_rad,
        }
    }
}
