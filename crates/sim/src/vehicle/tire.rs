//! Fiala brush tire: lateral force and pneumatic trail, saturating at the road friction.

/// Lateral force of an axle by the Fiala brush model (parabolic pressure, one friction coefficient).
///
/// `slip_angle_rad` is positive when the force it produces points left. The force saturates at
/// `mu * load_n` beyond the sliding slip angle atan(3 mu Fz / C).
pub fn fiala_lateral_force_n(
    slip_angle_rad: f64,
    cornering_stiffness_n_per_rad: f64,
    mu: f64,
    load_n: f64,
) -> f64 {
    fiala_force_from_tan_n(
        slip_angle_rad.tan(),
        cornering_stiffness_n_per_rad,
        mu,
        load_n,
    )
}

/// [`fiala_lateral_force_n`] from the tangent of the slip angle (|slip| < 90 deg), for callers
/// that have the tangent without the angle.
pub fn fiala_force_from_tan_n(
    tan_slip: f64,
    cornering_stiffness_n_per_rad: f64,
    mu: f64,
    load_n: f64,
) -> f64 {
    let c = cornering_stiffness_n_per_rad;
    let f_max = mu * load_n;
    if f_max <= 0.0 {
        return 0.0;
    }
    let t = tan_slip;
    let z = c * t.abs() / (3.0 * f_max);
    if z >= 1.0 {
        return f_max * t.signum();
    }
    // C tan(a) (1 - z + z^2/3), z = C|tan a| / (3 mu Fz).
    c * t * (1.0 - z + z * z / 3.0)
}

/// Lateral force of one tire by the brush model with two friction coefficients (adhesion mu_a in
/// the contact patch, sliding mu_s = `sliding_ratio` mu_a where it slides), from the tangent of
/// the slip angle, and how far the patch slides: `(force, z)` with z = C |tan a| / (3 mu_a Fz),
/// 1 at full sliding (then the force is mu_s Fz, the trail zero).
///
/// F = C t (1 - (2 - u) z + (1 - 2u/3) z^2), u = mu_s / mu_a, below full sliding: the Fiala form
/// with the sliding part of the patch at mu_s (with u = 1 it is [`fiala_force_from_tan_n`]). Its
/// peak, at z = 1 / (3 - 2u), is [`brush_peak_share`] (u) mu_a Fz. `adhesion_limit_n` is mu_a Fz.
pub fn brush_force_from_tan_n(
    tan_slip: f64,
    cornering_stiffness_n_per_rad: f64,
    adhesion_limit_n: f64,
    sliding_ratio: f64,
) -> (f64, f64) {
    if adhesion_limit_n <= 0.0 {
        return (0.0, 1.0);
    }
    let c = cornering_stiffness_n_per_rad;
    let t = tan_slip;
    let u = sliding_ratio;
    let z = c * t.abs() / (3.0 * adhesion_limit_n);
    if z >= 1.0 {
        return (u * adhesion_limit_n * t.signum(), 1.0);
    }
    (
        c * t * (1.0 - (2.0 - u) * z + (1.0 - 2.0 * u / 3.0) * z * z),
        z,
    )
}

/// Peak of the two-coefficient brush force over mu_a Fz: (4 - 3u) / (3 - 2u)^2 (1 at u = 1).
pub fn brush_peak_share(sliding_ratio: f64) -> f64 {
    let u = sliding_ratio;
    (4.0 - 3.0 * u) / ((3.0 - 2.0 * u) * (3.0 - 2.0 * u))
}

/// The brush model's own sliding ratio u = mu_s / mu_a for which the sliding force over the peak
/// force, u / [`brush_peak_share`] (u), is `sliding_over_peak` (in (0, 1]; it rises monotonically
/// from 0 at u = 0 to 1 at u = 1, flat there: 1 - ratio is cubic in 1 - u). Bisection on the
/// ratio, to rounding; exactly 1 for 1.
pub fn brush_sliding_ratio_for(sliding_over_peak: f64) -> f64 {
    if sliding_over_peak >= 1.0 {
        return 1.0;
    }
    let r = sliding_over_peak.max(1e-6);
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if mid / brush_peak_share(mid) < r {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Slip angle at which the Fiala tire starts to slide completely.
pub fn sliding_slip_angle_rad(cornering_stiffness_n_per_rad: f64, mu: f64, load_n: f64) -> f64 {
    (3.0 * mu * load_n / cornering_stiffness_n_per_rad).atan()
}

/// Pneumatic trail, falling linearly from `trail0_m` at zero slip to zero at full sliding
/// (the brush model's trail falls from a/3 to zero; the linear fall keeps the aligning torque
/// peaking before the lateral force, as measured tires do).
pub fn pneumatic_trail_m(slip_angle_rad: f64, sliding_slip_angle_rad: f64, trail0_m: f64) -> f64 {
    if sliding_slip_angle_rad <= 0.0 {
        return 0.0;
    }
    let x = (slip_angle_rad.abs() / sliding_slip_angle_rad).min(1.0);
    trail0_m * (1.0 - x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_coefficient_brush_peaks_where_derived_and_slides_at_mu_s() {
        let (c, fa) = (34_000.0, 5_000.0);
        for u in [0.5, 0.7, 0.9, 1.0] {
            // Scan the force: its maximum is at z = 1 / (3 - 2u), of size brush_peak_share(u) mu_a Fz.
            let t_sl = 3.0 * fa / c;
            let (mut best, mut best_z) = (0.0, 0.0);
            for i in 0..=100_000 {
                let t = t_sl * i as f64 / 100_000.0;
                let (f, z) = brush_force_from_tan_n(t, c, fa, u);
                if f > best {
                    (best, best_z) = (f, z);
                }
            }
            assert!((best / fa - brush_peak_share(u)).abs() < 1e-6, "u {u}");
            if u < 1.0 {
                assert!(
                    (best_z - 1.0 / (3.0 - 2.0 * u)).abs() < 1e-3,
                    "u {u}: {best_z}"
                );
            }
            // Continuous at full sliding, where it is mu_s Fz.
            let (below, _) = brush_force_from_tan_n(t_sl * (1.0 - 1e-9), c, fa, u);
            let (above, z) = brush_force_from_tan_n(t_sl * 1.5, c, fa, u);
            assert!((below - u * fa).abs() < 1e-3 && (above - u * fa).abs() < 1e-9 && z == 1.0);
        }
        // The ratio solved for: sliding over peak 0.8 is u = 0.5 exactly (0.5 / (2.5 / 4)).
        assert!((brush_sliding_ratio_for(0.8) - 0.5).abs() < 1e-9);
        assert!((brush_sliding_ratio_for(1.0) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn linear_at_small_slip_and_saturates_at_mu_fz() {
        let (c, mu, fz) = (68_000.0, 1.0, 11_000.0);
        let a = 1e-4;
        let f = fiala_lateral_force_n(a, c, mu, fz);
        assert!((f / (c * a) - 1.0).abs() < 1e-3);
        assert_eq!(fiala_lateral_force_n(0.5, c, mu, fz), mu * fz);
        assert_eq!(fiala_lateral_force_n(-0.5, c, 0.3, fz), -0.3 * fz);
        // Continuous at the sliding limit.
        let a_sl = sliding_slip_angle_rad(c, mu, fz);
        let below = fiala_lateral_force_n(a_sl * 0.9999, c, mu, fz);
        assert!((below - mu * fz).abs() < 1e-3 * mu * fz);
        // The two-coefficient brush model with u = 1 is the Fiala tire.
        for i in -50..=50 {
            let t = (i as f64 * 0.004).tan();
            let (f2, _) = brush_force_from_tan_n(t, c, mu * fz, 1.0);
            assert!((f2 - fiala_force_from_tan_n(t, c, mu, fz)).abs() < 1e-9);
        }
        // Odd and monotone.
        let mut last = f64::NEG_INFINITY;
        for i in -100..=100 {
            let a = i as f64 * 0.005;
            let f = fiala_lateral_force_n(a, c, mu, fz);
            assert!((f + fiala_lateral_force_n(-a, c, mu, fz)).abs() < 1e-9);
            assert!(f >= last);
            last = f;
        }
    }
}
