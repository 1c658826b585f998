//! Angle wrapping for headings.

/// Wraps an angle to (-pi, pi].
pub fn wrap_angle_rad(angle_rad: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut a = angle_rad % two_pi;
    if a > std::f64::consts::PI {
        a -= two_pi;
    } else if a <= -std::f64::consts::PI {
        a += two_pi;
    }
    a
}
