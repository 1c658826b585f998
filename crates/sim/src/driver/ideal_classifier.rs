//! The recognition ceiling: the ideal classifier that knows the distributions the population's
//! drivers are drawn from ([`StyleParams::sample`]) and sees every latent parameter.
//!
//! It picks the style of largest posterior, prior 1:2:1 (the population's ratio) times the
//! product of the ten parameters' normal densities. No recognizer that sees only the driving can
//! beat it on average: its accuracy is the ceiling against which recognition is judged (issue
//! 11). Two simplifications, both conservative for the ceiling's purpose: the draws' clamps are
//! ignored (they are 2.7 standard deviations or more from every mean, so a clamped value is
//! rare), and so is the small extra information a clamped value would carry.

use super::style_params::{distribution, StyleParams};
use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;
use steerfeel_core::Style;

/// Prior share of each style in [`StyleParams::population`] (aggressive, normal, conservative).
const PRIOR: [(Style, f64); 3] = [
    (Style::Aggressive, 0.25),
    (Style::Normal, 0.5),
    (Style::Conservative, 0.25),
];

/// Log posterior of `style` for parameters `values`, up to a constant.
fn log_posterior(style: Style, prior: f64, values: &[f64; 10]) -> f64 {
    let spreads = distribution(style).spreads();
    values.iter().zip(spreads).fold(prior.ln(), |acc, (&x, s)| {
        let z = (x - s.mean) / s.std_dev;
        acc - 0.5 * z * z - s.std_dev.ln()
    })
}

/// The ideal classifier's call for one driver: the style of largest posterior.
pub fn ideal_style(params: &StyleParams) -> Style {
    let values = params.values();
    let mut best = (f64::NEG_INFINITY, Style::Normal);
    for (style, prior) in PRIOR {
        let lp = log_posterior(style, prior, &values);
        if lp > best.0 {
            best = (lp, style);
        }
    }
    best.1
}

/// The ideal classifier's expected accuracy, by Monte Carlo over `drivers` drivers drawn as a
/// 1:2:1 population with `seed`.
pub fn ideal_accuracy(drivers: usize, seed: u64) -> f64 {
    let mut right = 0usize;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for i in 0..drivers {
        let style = match i % 4 {
            0 => Style::Aggressive,
            3 => Style::Conservative,
            _ => Style::Normal,
        };
        let p = StyleParams::sample(style, &mut rng);
        right += usize::from(ideal_style(&p) == style);
    }
    right as f64 / drivers.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typical_drivers_are_called_their_own_style() {
        for style in Style::ALL {
            assert_eq!(ideal_style(&StyleParams::typical(style)), style);
        }
    }

    #[test]
    fn the_ceiling_is_high_but_not_perfect() {
        // The ten parameters together separate the styles well; each alone does not. The
        // figure is a property of the distributions (docs/driver.md), measured here, not tuned:
        // 0.993 with 20 000 drivers (an independent Monte Carlo in Python over the first eight
        // parameters gave 0.992).
        let a = ideal_accuracy(20_000, 7);
        eprintln!("ideal classifier: {a}");
        assert!(a > 0.95 && a < 1.0, "{a}");
    }
}
