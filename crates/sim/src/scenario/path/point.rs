//! A point on the path at a station.

/// A point on the path at a station.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Station (arc length from the start).
    pub station_m: f64,
    /// World X.
    pub x_m: f64,
    /// World Y.
    pub y_m: f64,
    /// Tangent heading, counter-clockwise from world X (continuous, not wrapped).
    pub heading_rad: f64,
    /// Curvature, 1/m, positive left.
    pub curvature_1pm: f64,
}
