//! Gain, phase and modulus margins read off a sampled open-loop frequency response.
//!
//! `L(jw)` is known only at the measured frequencies. Between two neighbours the magnitude (in dB)
//! and the unwrapped phase are interpolated linearly in `log f`:
//! - a **gain crossover** is where `|L|` passes 1; its phase margin is the angle between `L` and
//!   -1 there, `180 deg - |arg L|` with `arg L` in (-180, 180]. It has no sign: near a lightly
//!   damped mode the phase turns by more than 180 deg between two measured points, so an
//!   unwrapped phase (and with it the sign) cannot be trusted. That the loop is stable at all is
//!   shown by the run itself (it stays bounded and the modulus margin is above zero);
//! - a **phase crossover** is where the unwrapped phase passes -180 deg (mod 360). Where
//!   `|L| < 1` there, `-20 log10 |L|` is how far the loop gain may *rise* before the Nyquist curve
//!   reaches -1 (the gain margin); where `|L| > 1`, as below the crossover of a loop with an
//!   integrator on an inertia (a conditionally stable loop), `20 log10 |L|` is how far it may
//!   *fall* (the lower gain margin). Both are reported, each the smallest over its crossovers;
//! - the **modulus margin** is the smallest `|1 + L|` over the measured points: the distance of
//!   the Nyquist curve from -1, `1 / M_s` with `M_s` the sensitivity peak.
//!
//! With several crossovers the smallest margin is reported. No crossover: `None` (the bar cannot
//! be broken by that route within the measured band).

use serde::Serialize;

/// The margins of one loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StabilityMargins {
    /// Smallest gain margin (rise) over the phase crossovers with `|L| < 1`, dB.
    pub gain_margin_db: Option<f64>,
    /// Frequency of that phase crossover, Hz.
    pub phase_crossover_hz: Option<f64>,
    /// Smallest lower gain margin (fall) over the phase crossovers with `|L| > 1`, dB.
    pub lower_gain_margin_db: Option<f64>,
    /// Frequency of that phase crossover, Hz.
    pub lower_phase_crossover_hz: Option<f64>,
    /// Smallest phase margin (angle from -1) over the gain crossovers, deg, in [0, 180].
    pub phase_margin_deg: Option<f64>,
    /// Frequency of that gain crossover, Hz.
    pub gain_crossover_hz: Option<f64>,
    /// Smallest `|1 + L|` over the measured points.
    pub modulus_margin: f64,
    /// Frequency of the smallest `|1 + L|`, Hz.
    pub modulus_margin_hz: f64,
}

impl StabilityMargins {
    /// Gain margins (rise and fall) at least `gm_db` and phase margin at least `pm_deg` (a
    /// missing crossover counts as met).
    pub fn meets(&self, gm_db: f64, pm_deg: f64) -> bool {
        self.gain_margin_db.is_none_or(|g| g >= gm_db)
            && self.lower_gain_margin_db.is_none_or(|g| g >= gm_db)
            && self.phase_margin_deg.is_none_or(|p| p >= pm_deg)
    }
}

/// Wraps an angle in degrees to (-180, 180].
fn wrap_deg(a: f64) -> f64 {
    let w = a.rem_euclid(360.0);
    if w > 180.0 {
        w - 360.0
    } else {
        w
    }
}

/// Where the sampled response crosses, between the measured points `index` and `index + 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// The lower of the two bracketing points.
    pub index: usize,
    /// Interpolated frequency of the crossing, Hz.
    pub hz: f64,
    /// What crosses there.
    pub kind: CrossingKind,
}

/// A gain or a phase crossover.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CrossingKind {
    /// `|L|` passes 1; the phase margin there, deg.
    Gain {
        /// `180 - |arg L|`, deg.
        phase_margin_deg: f64,
    },
    /// The unwrapped phase passes -180 deg (mod 360); `-20 log10 |L|` there, dB (negative where
    /// `|L| > 1`).
    Phase {
        /// `-20 log10 |L|`, dB.
        margin_db: f64,
    },
}

/// Every gain and phase crossover of `response` (`L(jw)` as `(re, im)`) sampled at
/// `frequencies_hz` (increasing), in order of frequency within each bracket.
pub fn crossings(frequencies_hz: &[f64], response: &[(f64, f64)]) -> Vec<Crossing> {
    let n = frequencies_hz.len().min(response.len());
    let db: Vec<f64> = response[..n]
        .iter()
        .map(|&(re, im)| 20.0 * re.hypot(im).log10())
        .collect();
    // Unwrapped phase, deg.
    let mut phase = Vec::with_capacity(n);
    for (i, &(re, im)) in response[..n].iter().enumerate() {
        let p = im.atan2(re).to_degrees();
        if i == 0 {
            phase.push(p);
        } else {
            let prev: f64 = phase[i - 1];
            phase.push(prev + wrap_deg(p - prev));
        }
    }
    let logf: Vec<f64> = frequencies_hz[..n].iter().map(|f| f.log10()).collect();
    let at = |i: usize, t: f64, v: &[f64]| v[i] + t * (v[i + 1] - v[i]);
    let mut found = Vec::new();
    for i in 0..n.saturating_sub(1) {
        // A zero or non-finite point (nothing came back) has no phase to cross with.
        if !(db[i].is_finite() && db[i + 1].is_finite()) {
            continue;
        }
        // Gain crossover: 0 dB between i and i + 1.
        if (db[i] >= 0.0) != (db[i + 1] >= 0.0) {
            let t = db[i] / (db[i] - db[i + 1]);
            found.push(Crossing {
                index: i,
                hz: 10f64.powf(at(i, t, &logf)),
                kind: CrossingKind::Gain {
                    phase_margin_deg: 180.0 - wrap_deg(at(i, t, &phase)).abs(),
                },
            });
        }
        // Phase crossovers: every -180 + 360 k between the two phases.
        let (lo, hi) = (phase[i].min(phase[i + 1]), phase[i].max(phase[i + 1]));
        let mut k = ((lo + 180.0) / 360.0).ceil();
        while -180.0 + 360.0 * k <= hi {
            let target = -180.0 + 360.0 * k;
            let span = phase[i + 1] - phase[i];
            let t = if span == 0.0 {
                0.0
            } else {
                (target - phase[i]) / span
            };
            found.push(Crossing {
                index: i,
                hz: 10f64.powf(at(i, t, &logf)),
                kind: CrossingKind::Phase {
                    margin_db: -at(i, t, &db),
                },
            });
            k += 1.0;
        }
    }
    found
}

/// The margins of `response` (`L(jw)` as `(re, im)`) sampled at `frequencies_hz` (increasing).
pub fn stability_margins(frequencies_hz: &[f64], response: &[(f64, f64)]) -> StabilityMargins {
    let n = frequencies_hz.len().min(response.len());
    let (mut gm, mut gm_hz) = (None::<f64>, None);
    let (mut lgm, mut lgm_hz) = (None::<f64>, None);
    let (mut pm, mut pm_hz) = (None::<f64>, None);
    for c in crossings(frequencies_hz, response) {
        match c.kind {
            CrossingKind::Gain { phase_margin_deg } => {
                if pm.is_none_or(|p| phase_margin_deg < p) {
                    pm = Some(phase_margin_deg);
                    pm_hz = Some(c.hz);
                }
            }
            CrossingKind::Phase { margin_db } if margin_db >= 0.0 => {
                if gm.is_none_or(|g| margin_db < g) {
                    gm = Some(margin_db);
                    gm_hz = Some(c.hz);
                }
            }
            CrossingKind::Phase { margin_db } => {
                if lgm.is_none_or(|g| -margin_db < g) {
                    lgm = Some(-margin_db);
                    lgm_hz = Some(c.hz);
                }
            }
        }
    }
    let (mut mm, mut mm_hz) = (f64::INFINITY, f64::NAN);
    for (&f, &(re, im)) in frequencies_hz[..n].iter().zip(&response[..n]) {
        let d = (1.0 + re).hypot(im);
        if d < mm || mm_hz.is_nan() {
            mm = d;
            mm_hz = f;
        }
    }
    StabilityMargins {
        gain_margin_db: gm,
        phase_crossover_hz: gm_hz,
        lower_gain_margin_db: lgm,
        lower_phase_crossover_hz: lgm_hz,
        phase_margin_deg: pm,
        gain_crossover_hz: pm_hz,
        modulus_margin: mm,
        modulus_margin_hz: mm_hz,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// `L(jw) = K / (jw (jw + 1) (jw + 2))`.
    fn third_order(k: f64, w: f64) -> (f64, f64) {
        // 1 / (jw (jw + 1) (jw + 2)) = 1 / (-3 w^2 + j (2 w - w^3))
        let (re, im) = (-3.0 * w * w, 2.0 * w - w * w * w);
        let d = re * re + im * im;
        (k * re / d, -k * im / d)
    }

    fn grid() -> Vec<f64> {
        // 0.01 - 10 Hz, 40 per decade.
        (0..=120)
            .map(|i| 0.01 * 10f64.powf(i as f64 / 40.0))
            .collect()
    }

    #[test]
    fn a_third_order_loop_has_its_textbook_margins() {
        // Phase crossover at w = sqrt(2) where |L| = K / 6: GM = 20 log10(6 / K).
        let k = 1.5;
        let f = grid();
        let l: Vec<_> = f.iter().map(|&f| third_order(k, TAU * f)).collect();
        let m = stability_margins(&f, &l);
        let gm_exact = 20.0 * (6.0 / k).log10();
        assert!((m.gain_margin_db.unwrap() - gm_exact).abs() < 0.05, "{m:?}");
        assert!(
            (m.phase_crossover_hz.unwrap() * TAU - 2f64.sqrt()).abs() < 0.01,
            "{m:?}"
        );
        // Gain crossover by bisection on |L| = 1, independent of the interpolation.
        let (mut a, mut b) = (0.01, 10.0);
        for _ in 0..100 {
            let w: f64 = 0.5 * (a + b);
            let (re, im) = third_order(k, w);
            if re.hypot(im) > 1.0 {
                a = w
            } else {
                b = w
            }
        }
        let (re, im) = third_order(k, a);
        let pm_exact = 180.0 + im.atan2(re).to_degrees();
        assert!(
            (m.phase_margin_deg.unwrap() - pm_exact).abs() < 0.2,
            "{m:?} vs {pm_exact}"
        );
        assert!((m.gain_crossover_hz.unwrap() * TAU - a).abs() < 0.005);
        assert!(m.modulus_margin > 0.0 && m.modulus_margin < 1.0);
        assert!(m.meets(6.0, 45.0) == (gm_exact >= 6.0 && pm_exact >= 45.0));
    }

    #[test]
    fn an_unstable_gain_gives_negative_margins() {
        // K = 12 > 6: |L| = 2 at the phase crossover.
        let f = grid();
        let l: Vec<_> = f.iter().map(|&f| third_order(12.0, TAU * f)).collect();
        let m = stability_margins(&f, &l);
        assert_eq!(m.gain_margin_db, None, "{m:?}");
        assert!(
            (m.lower_gain_margin_db.unwrap() - 20.0 * 2f64.log10()).abs() < 0.05,
            "{m:?}"
        );
        // Past -180 at crossover: the angle from -1 is small.
        assert!(m.phase_margin_deg.unwrap() < 45.0, "{m:?}");
        assert!(!m.meets(6.0, 45.0));
    }

    #[test]
    fn a_conditionally_stable_loop_reports_how_far_its_gain_may_fall() {
        // L = K (s + 0.2)^2 / (s^3 (s + 5)): phase near -270 + lead; at low frequency below -180
        // with |L| >> 1, then above -180 through crossover, then below again.
        let k = 20.0;
        let l_of = |w: f64| {
            let s = num_complex(0.0, w);
            let num = mul(mul(s.add(0.2), s.add(0.2)), (k, 0.0));
            let den = mul(mul(mul(s.0, s.0), s.0), s.add(5.0));
            div(num, den)
        };
        let f = grid();
        let l: Vec<_> = f.iter().map(|&f| l_of(TAU * f)).collect();
        let m = stability_margins(&f, &l);
        let lower = m
            .lower_gain_margin_db
            .expect("a low-frequency phase crossover");
        // Check against the exact point: bisection on the phase = -180 deg at low frequency.
        let phase = |w: f64| {
            let (re, im) = l_of(w);
            let p = im.atan2(re).to_degrees();
            if p > 0.0 {
                p - 360.0
            } else {
                p
            }
        };
        let (mut a, mut b) = (0.01, 1.0);
        assert!(phase(a) < -180.0 && phase(b) > -180.0);
        for _ in 0..100 {
            let w = 0.5 * (a + b);
            if phase(w) < -180.0 {
                a = w
            } else {
                b = w
            }
        }
        let (re, im) = l_of(a);
        assert!((lower - 20.0 * re.hypot(im).log10()).abs() < 0.1, "{m:?}");
        assert!(m.phase_margin_deg.unwrap() > 0.0, "{m:?}");
    }

    // Minimal complex arithmetic on (re, im) pairs for the tests.
    struct C((f64, f64));
    impl C {
        fn add(&self, x: f64) -> (f64, f64) {
            (self.0 .0 + x, self.0 .1)
        }
    }
    fn num_complex(re: f64, im: f64) -> C {
        C((re, im))
    }
    fn mul(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
    }
    fn div(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    }

    #[test]
    fn a_loop_that_never_reaches_unity_has_no_crossover() {
        let f = grid();
        let l: Vec<_> = f.iter().map(|_| (0.3, 0.0)).collect();
        let m = stability_margins(&f, &l);
        assert_eq!(m.phase_margin_deg, None);
        assert_eq!(m.gain_margin_db, None);
        assert!((m.modulus_margin - 1.3).abs() < 1e-12);
        assert!(m.meets(6.0, 45.0));
    }

    #[test]
    fn points_where_nothing_came_back_are_skipped() {
        // A stuck column: L = 0 at the low frequencies, then the third-order loop.
        let f = grid();
        let l: Vec<_> = f
            .iter()
            .map(|&f| {
                if f < 0.05 {
                    (0.0, 0.0)
                } else {
                    third_order(1.5, TAU * f)
                }
            })
            .collect();
        let m = stability_margins(&f, &l);
        assert!(
            (m.gain_margin_db.unwrap() - 20.0 * 4f64.log10()).abs() < 0.05,
            "{m:?}"
        );
        assert!(m.phase_margin_deg.is_some_and(f64::is_finite), "{m:?}");
    }
}
