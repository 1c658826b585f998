//! Latent driving-style parameters, drawn per driver from overlapping per-style distributions.
//!
//! A style is not a label the driver model reads: it is the distribution its parameters come
//! from. The distributions overlap, so a cautious "aggressive" driver can drive like a brisk
//! "normal" one and recognition is not trivial. The true style is kept with the parameters as
//! ground truth.
//!
//! Anchor for the lateral-acceleration tolerance: comfort studies of curve driving rate
//! 2 m/s^2 as too slow, 3 m/s^2 as balanced and 4 m/s^2 as too fast, so the style means are
//! 2.0 / 3.0 / 4.5 m/s^2 (conservative / normal / aggressive). The other means
//! and spreads are our choice, sized so neighbouring styles overlap by roughly one standard
//! deviation.

use super::noise::standard_normal;
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use serde::{Serialize, Serializer};
use steerfeel_core::Style;

/// One driver's latent parameters (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StyleParams {
    /// The style these parameters were drawn from (ground truth for recognition).
    #[serde(serialize_with = "serialize_style")]
    pub style: Style,
    /// Lateral acceleration the driver accepts in curves; curve speed is sqrt(a_tol R).
    pub lateral_accel_tolerance_mps2: f64,
    /// Speed the driver chooses on a straight road.
    pub straight_speed_mps: f64,
    /// Far-point preview time (Salvucci & Gray: about 0.9 s).
    pub preview_time_s: f64,
    /// Multiplier on the visual steering gains (1 = nominal).
    pub steering_gain: f64,
    /// Perception-to-action delay.
    pub reaction_time_s: f64,
    /// Largest forward acceleration the driver uses.
    pub max_accel_mps2: f64,
    /// Largest deceleration the driver uses (positive number).
    pub max_brake_mps2: f64,
    /// Standard deviation of the steering-wheel angle noise added to the intended angle.
    pub steering_noise_rad: f64,
    /// Arm stiffness on the wheel with a relaxed grip (impedance arm only).
    pub arm_stiffness_relaxed_nm_per_rad: f64,
    /// Arm stiffness on the wheel with a firm grip, muscles co-contracted (impedance arm only).
    pub arm_stiffness_firm_nm_per_rad: f64,
}

fn serialize_style<S: Serializer>(style: &Style, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(style.name())
}

/// Mean, standard deviation, and the bounds a draw is clamped to.
#[derive(Debug, Clone, Copy)]
pub(super) struct Spread {
    pub(super) mean: f64,
    pub(super) std_dev: f64,
    min: f64,
    max: f64,
}

const fn sp(mean: f64, std_dev: f64, min: f64, max: f64) -> Spread {
    Spread {
        mean,
        std_dev,
        min,
        max,
    }
}

/// Per-style distributions, in field order of [`StyleParams`] after `style`.
pub(super) struct StyleDistribution {
    lateral_accel_tolerance_mps2: Spread,
    straight_speed_mps: Spread,
    preview_time_s: Spread,
    steering_gain: Spread,
    reaction_time_s: Spread,
    max_accel_mps2: Spread,
    max_brake_mps2: Spread,
    steering_noise_rad: Spread,
    arm_stiffness_relaxed_nm_per_rad: Spread,
    arm_stiffness_firm_nm_per_rad: Spread,
}

const KPH: f64 = 1.0 / 3.6;

impl StyleDistribution {
    /// Every parameter's spread, in field order.
    pub(super) fn spreads(&self) -> [Spread; 10] {
        [
            self.lateral_accel_tolerance_mps2,
            self.straight_speed_mps,
            self.preview_time_s,
            self.steering_gain,
            self.reaction_time_s,
            self.max_accel_mps2,
            self.max_brake_mps2,
            self.steering_noise_rad,
            self.arm_stiffness_relaxed_nm_per_rad,
            self.arm_stiffness_firm_nm_per_rad,
        ]
    }
}

impl StyleParams {
    /// Every drawn parameter, in field order (that of `StyleDistribution::spreads`).
    pub fn values(&self) -> [f64; 10] {
        [
            self.lateral_accel_tolerance_mps2,
            self.straight_speed_mps,
            self.preview_time_s,
            self.steering_gain,
            self.reaction_time_s,
            self.max_accel_mps2,
            self.max_brake_mps2,
            self.steering_noise_rad,
            self.arm_stiffness_relaxed_nm_per_rad,
            self.arm_stiffness_firm_nm_per_rad,
        ]
    }
}

pub(super) fn distribution(style: Style) -> StyleDistribution {
    match style {
        Style::Aggressive => StyleDistribution {
            lateral_accel_tolerance_mps2: sp(4.5, 0.6, 1.2, 8.0),
            straight_speed_mps: sp(100.0 * KPH, 7.0 * KPH, 50.0 * KPH, 140.0 * KPH),
            preview_time_s: sp(0.80, 0.10, 0.4, 1.6),
            steering_gain: sp(1.15, 0.10, 0.6, 1.6),
            reaction_time_s: sp(0.09, 0.015, 0.05, 0.25),
            max_accel_mps2: sp(2.5, 0.4, 0.5, 4.0),
            max_brake_mps2: sp(4.0, 0.6, 1.0, 7.0),
            steering_noise_rad: sp(0.8f64.to_radians(), 0.2f64.to_radians(), 0.0, 0.05),
            arm_stiffness_relaxed_nm_per_rad: sp(45.0, 5.0, 15.0, 80.0),
            arm_stiffness_firm_nm_per_rad: sp(130.0, 15.0, 60.0, 250.0),
        },
        Style::Normal => StyleDistribution {
            lateral_accel_tolerance_mps2: sp(3.0, 0.45, 1.2, 8.0),
            straight_speed_mps: sp(90.0 * KPH, 6.0 * KPH, 50.0 * KPH, 140.0 * KPH),
            preview_time_s: sp(0.90, 0.10, 0.4, 1.6),
            steering_gain: sp(1.0, 0.10, 0.6, 1.6),
            reaction_time_s: sp(0.10, 0.015, 0.05, 0.25),
            max_accel_mps2: sp(1.8, 0.3, 0.5, 4.0),
            max_brake_mps2: sp(3.0, 0.5, 1.0, 7.0),
            steering_noise_rad: sp(0.5f64.to_radians(), 0.15f64.to_radians(), 0.0, 0.05),
            arm_stiffness_relaxed_nm_per_rad: sp(40.0, 5.0, 15.0, 80.0),
            arm_stiffness_firm_nm_per_rad: sp(120.0, 15.0, 60.0, 250.0),
        },
        Style::Conservative => StyleDistribution {
            lateral_accel_tolerance_mps2: sp(2.0, 0.3, 1.2, 8.0),
            straight_speed_mps: sp(80.0 * KPH, 6.0 * KPH, 50.0 * KPH, 140.0 * KPH),
            preview_time_s: sp(1.05, 0.12, 0.4, 1.6),
            steering_gain: sp(0.85, 0.08, 0.6, 1.6),
            reaction_time_s: sp(0.12, 0.02, 0.05, 0.25),
            max_accel_mps2: sp(1.2, 0.25, 0.5, 4.0),
            max_brake_mps2: sp(2.2, 0.4, 1.0, 7.0),
            steering_noise_rad: sp(0.35f64.to_radians(), 0.1f64.to_radians(), 0.0, 0.05),
            arm_stiffness_relaxed_nm_per_rad: sp(35.0, 5.0, 15.0, 80.0),
            arm_stiffness_firm_nm_per_rad: sp(110.0, 15.0, 60.0, 250.0),
        },
    }
}

fn draw<R: RngCore + ?Sized>(s: Spread, rng: &mut R) -> f64 {
    (s.mean + s.std_dev * standard_normal(rng)).clamp(s.min, s.max)
}

impl StyleParams {
    /// The distribution means of `style` (a "typical" driver of that style).
    pub fn typical(style: Style) -> StyleParams {
        let d = distribution(style);
        StyleParams {
            style,
            lateral_accel_tolerance_mps2: d.lateral_accel_tolerance_mps2.mean,
            straight_speed_mps: d.straight_speed_mps.mean,
            preview_time_s: d.preview_time_s.mean,
            steering_gain: d.steering_gain.mean,
            reaction_time_s: d.reaction_time_s.mean,
            max_accel_mps2: d.max_accel_mps2.mean,
            max_brake_mps2: d.max_brake_mps2.mean,
            steering_noise_rad: d.steering_noise_rad.mean,
            arm_stiffness_relaxed_nm_per_rad: d.arm_stiffness_relaxed_nm_per_rad.mean,
            arm_stiffness_firm_nm_per_rad: d.arm_stiffness_firm_nm_per_rad.mean,
        }
    }

    /// Draws one driver of `style`: each parameter independently normal, clamped to plausible
    /// bounds. Uses a fixed number of draws, so the generator's position afterwards does not
    /// depend on the values.
    pub fn sample<R: RngCore + ?Sized>(style: Style, rng: &mut R) -> StyleParams {
        let d = distribution(style);
        StyleParams {
            style,
            lateral_accel_tolerance_mps2: draw(d.lateral_accel_tolerance_mps2, rng),
            straight_speed_mps: draw(d.straight_speed_mps, rng),
            preview_time_s: draw(d.preview_time_s, rng),
            steering_gain: draw(d.steering_gain, rng),
            reaction_time_s: draw(d.reaction_time_s, rng),
            max_accel_mps2: draw(d.max_accel_mps2, rng),
            max_brake_mps2: draw(d.max_brake_mps2, rng),
            steering_noise_rad: draw(d.steering_noise_rad, rng),
            // Drawn last, so the fields before keep the values they had before these existed.
            arm_stiffness_relaxed_nm_per_rad: draw(d.arm_stiffness_relaxed_nm_per_rad, rng),
            arm_stiffness_firm_nm_per_rad: draw(d.arm_stiffness_firm_nm_per_rad, rng),
        }
    }

    /// Draws a population of `count` drivers, styles in the ratio 1:2:1 (aggressive : normal :
    /// conservative): `count / 4` aggressive and conservative each, the rest normal, except that
    /// a remainder of 3 gives one more aggressive. The order is a seeded shuffle.
    /// Driver `i` draws from its own stream `i` of the seed, so its parameters do not change
    /// when the population grows (only the style order does).
    pub fn population(count: usize, seed: u64) -> Vec<StyleParams> {
        let styles = population_styles(count, seed);
        styles
            .into_iter()
            .enumerate()
            .map(|(i, style)| {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(i as u64 + 1);
                StyleParams::sample(style, &mut rng)
            })
            .collect()
    }
}

/// The style of each driver in a 1:2:1 population, shuffled by `seed` (Fisher-Yates).
fn population_styles(count: usize, seed: u64) -> Vec<Style> {
    let aggressive = count / 4 + usize::from(count % 4 == 3);
    let conservative = count / 4;
    let normal = count - aggressive - conservative;
    let mut styles = vec![Style::Aggressive; aggressive];
    styles.extend(vec![Style::Normal; normal]);
    styles.extend(vec![Style::Conservative; conservative]);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for i in (1..styles.len()).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        styles.swap(i, j);
    }
    styles
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn population_ratio_is_one_two_one() {
        for (n, a, nn, c) in [(4, 1, 2, 1), (30, 7, 16, 7), (31, 8, 16, 7), (1, 0, 1, 0)] {
            let s = population_styles(n, 3);
            let count = |x| s.iter().filter(|&&y| y == x).count();
            assert_eq!(
                (
                    count(Style::Aggressive),
                    count(Style::Normal),
                    count(Style::Conservative)
                ),
                (a, nn, c),
                "n = {n}"
            );
        }
    }
}
