//! The analytic pieces a path is built from.

use serde::Serialize;

/// One analytic piece of a path. Positive curvature turns left (ISO 8855).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum PathSegment {
    /// A straight line.
    Line {
        /// Length along the path.
        length_m: f64,
    },
    /// A circular arc of constant curvature (1/R, positive left).
    Arc {
        /// Length along the path.
        length_m: f64,
        /// Curvature, 1/m, positive left.
        curvature_1pm: f64,
    },
    /// A clothoid: curvature varies linearly with station from `start` to `end`.
    Clothoid {
        /// Length along the path.
        length_m: f64,
        /// Curvature at the start, 1/m.
        start_curvature_1pm: f64,
        /// Curvature at the end, 1/m.
        end_curvature_1pm: f64,
    },
}

impl PathSegment {
    pub(super) fn length_m(&self) -> f64 {
        match *self {
            PathSegment::Line { length_m }
            | PathSegment::Arc { length_m, .. }
            | PathSegment::Clothoid { length_m, .. } => length_m,
        }
    }

    /// Curvature at distance `u_m` into the segment.
    pub(super) fn curvature_at(&self, u_m: f64) -> f64 {
        match *self {
            PathSegment::Line { .. } => 0.0,
            PathSegment::Arc { curvature_1pm, .. } => curvature_1pm,
            PathSegment::Clothoid {
                length_m,
                start_curvature_1pm,
                end_curvature_1pm,
            } => {
                start_curvature_1pm
                    + (end_curvature_1pm - start_curvature_1pm) * (u_m / length_m).clamp(0.0, 1.0)
            }
        }
    }
}
