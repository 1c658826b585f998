//! Feel maps (paper §3.1, Fig. 5): intended torque to target steering motion intensity, one map per
//! style, tabulated over speed, and the time blend between styles.
//!
//! A map is
//!
//! ```text
//! x = max(|T| - T_db, 0) / G
//! u = sinh(s x) / s            (u = x where s = 0)
//! a = sign(T) a_sat tanh(u / a_sat)
//! ```
//!
//! zero inside the deadband `T_db`, then a torque gradient `G` (Nm per m/s^2) at 0 g that softens
//! with intensity, `dT/da = G / sqrt(1 + (s a)^2)` before the saturation, the way a car's
//! conventional assist builds its torque up (the softening `s`, crates/core/README.md, "Feel
//! presets"), saturating smoothly at `a_sat`. It is continuous and odd, so no torque change ever
//! produces a step in the target. The inverse
//! `T = T_db + G asinh(s a_sat atanh(a / a_sat)) / s` is what a driver feels in steady state (plus
//! the simulated hysteresis), see [`torque_for_intensity`].
//!
//! Style changes never switch maps in one step: [`StyleBlend`] moves a weight vector over the three
//! styles toward the requested one at `1 / blend_time_s` per second, and the target is the weighted
//! sum of the three maps.

use crate::error::CalibrationError;
use crate::schedule::{SCHEDULE_POINTS, SCHEDULE_SPEEDS_MPS};
use crate::single_track::GRAVITY_MPS2;
use crate::table::Located;
use crate::validate::{check_fields, Fields};
use crate::Style;

/// One style's feel map: intended torque to target intensity, over [`FeelCalibration`]'s speeds
/// (the form is in [`crate::feel_map`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct FeelMapCalibration {
    /// Intended torque below which the target is zero, Nm.
    pub deadband_nm: [f64; SCHEDULE_POINTS],
    /// Torque per intensity just outside the deadband, Nm per m/s^2 (x g = Nm/g).
    pub gradient_nm_per_mps2: [f64; SCHEDULE_POINTS],
    /// Intensity the map saturates at, m/s^2.
    pub saturation_mps2: [f64; SCHEDULE_POINTS],
    /// How the torque gradient softens with intensity, per m/s^2: `dT/da = G / sqrt(1 + (s a)^2)`
    /// (before the saturation). 0 is a gradient that stays `G`; a calibration without the field
    /// has 0 everywhere.
    #[cfg_attr(feature = "serde", serde(default))]
    pub softening_per_mps2: [f64; SCHEDULE_POINTS],
}

/// The three feel maps and how style changes blend.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct FeelCalibration {
    /// Speed breakpoints of the maps, m/s.
    pub speed_breakpoints_mps: [f64; SCHEDULE_POINTS],
    /// Aggressive style: heavier, firmer.
    pub aggressive: FeelMapCalibration,
    /// Normal style.
    pub normal: FeelMapCalibration,
    /// Conservative style: lighter.
    pub conservative: FeelMapCalibration,
    /// Time to move fully from one style's map to another's, s.
    pub blend_time_s: f64,
    /// Virtual steering-wheel inertia, kg m^2. The target intensity follows the map through a
    /// second-order filter whose natural frequency is `1/sqrt(J_v g)`, g being the map's angle per
    /// torque at 0 g, so the wheel renders a mass-spring of inertia `J_v` to the driver. `J_v` larger
    /// than the driver's arm inertia keeps the driver-wheel loop stable whatever the grip.
    pub virtual_inertia_kg_m2: f64,
    /// Damping ratio of that filter.
    pub virtual_damping_ratio: f64,
    /// Upper bound of its natural frequency, rad/s.
    pub virtual_max_frequency_radps: f64,
    /// Lower bound of its natural frequency, rad/s, over `speed_breakpoints_mps`
    /// (crates/core/README.md, "The virtual wheel's bandwidth"). On a compliant map
    /// `1/sqrt(J_v g)` falls into the driver's steering band at speed (a lane change steers at
    /// 0.5-0.7 Hz): the rendered torque then lags the motion and the lightest map becomes the
    /// heaviest lane change. Where the bound applies, the inertia rendered is `1 / (w_min^2 g)`
    /// instead of `J_v`. Zero at parking and town speeds, where the full inertia keeps the
    /// hands-off and parking loops stable.
    pub virtual_min_frequency_radps: [f64; SCHEDULE_POINTS],
    /// Transient damping of the virtual wheel, Nm s/rad at the wheel, acting on the wheel rate
    /// high-passed at `virtual_transient_corner_radps`. It damps the mode the virtual inertia forms
    /// with a stiff hold (hand or steering robot) on the torsion bar, about
    /// `sqrt(k_tb / J_v)`, while the slow on-center weave feels almost none of it.
    pub virtual_transient_damping_nm_s_per_rad: f64,
    /// Corner of that high-pass, rad/s.
    pub virtual_transient_corner_radps: f64,

    /// Damping across the torsion bar, Nm s/rad: the virtual wheel is driven by the intended
    /// torque plus this times the bar's measured twist rate (steering-wheel rate minus column
    /// rate). A damper in parallel with the torsion bar: it damps the mode the virtual inertia
    /// forms with a stiff hold on the bar (there the bar twists and the rim stands still), while a
    /// hand that steers the wheel and the column together twists the bar only as fast as its
    /// torque changes, so the driver feels it as a small lead on the torque, not as damping.
    #[cfg_attr(feature = "serde", serde(default))]
    pub virtual_twist_damping_nm_s_per_rad: f64,
    /// Time constant of the low-pass on that twist rate, s (0: none).
    #[cfg_attr(feature = "serde", serde(default))]
    pub virtual_twist_rate_filter_s: f64,
    /// Over `speed_breakpoints_mps`, 0..1: the share of the virtual wheel's extra damping that
    /// acts across the torsion bar (`virtual_twist_damping_nm_s_per_rad`); the rest is the
    /// transient damping on the wheel's own rate (crates/core/README.md, "Damping across the
    /// torsion bar"). Experimental and off by default (0 everywhere): with the wheel released
    /// from a large angle at 60 km/h the loop runs away (documented there); do not enable it on a
    /// vehicle. Measured with 0 at 0-20 km/h, where it feeds the released wheel's mode on the bar
    /// (9.5 Hz) through the position loop, and 1 from 40 km/h.
    #[cfg_attr(feature = "serde", serde(default))]
    pub virtual_twist_share: [f64; SCHEDULE_POINTS],
}

/// The softening of every preset over Table 2's speeds (0, 20, ..., 140 km/h), per m/s^2: that of
/// the simulator's conventional assist (its baseline column EPS), fitted to its torsion-bar torque
/// against lateral acceleration in a quasi-static sine steer at each speed from 40 km/h
/// (crates/core/README.md, "Feel presets"; `steerfeel-sim` test `feel_map_shape`). None at 0-20
/// km/h, where the intensity is the angle's kinematic equivalent rather than a lateral
/// acceleration, so a preset keeps its gradient there.
pub const CAR_SOFTENING_PER_MPS2: [f64; SCHEDULE_POINTS] =
    [0.0, 0.0, 1.0, 0.53, 0.44, 0.35, 0.35, 0.35];

/// Beyond this `s x` the map is saturated to machine precision (`sinh(s x) / s` past
/// `a_sat atanh(1 - 1e-16)` for any softening and saturation a calibration allows), so the
/// `sinh` is never evaluated where it could overflow.
const SOFTENING_ARGUMENT_MAX: f64 = 40.0;

impl FeelMapCalibration {
    /// Speed-scheduled map from three numbers: deadband, the gradient at speed, and a factor for
    /// the low-speed gradient. The gradient ramps from `low_speed_factor * gradient` at 0-20 km/h
    /// to `gradient` at 80 km/h and above, because at parking speed the intensity is the
    /// kinematic equivalent (see [`crate::intensity`]), where a lighter wheel is wanted.
    pub fn scheduled(deadband_nm: f64, gradient_nm_per_mps2: f64, low_speed_factor: f64) -> Self {
        let mut gradient = [0.0; SCHEDULE_POINTS];
        // 0, 20, 40, 60, 80, 100, 120, 140 km/h
        let shape = [0.0, 0.0, 0.35, 0.7, 1.0, 1.0, 1.0, 1.0];
        for (g, s) in gradient.iter_mut().zip(shape) {
            *g = gradient_nm_per_mps2 * (low_speed_factor + (1.0 - low_speed_factor) * s);
        }
        Self {
            deadband_nm: [deadband_nm; SCHEDULE_POINTS],
            gradient_nm_per_mps2: gradient,
            saturation_mps2: [10.0; SCHEDULE_POINTS],
            softening_per_mps2: CAR_SOFTENING_PER_MPS2,
        }
    }

    /// Aggressive preset: 27 Nm/g at 0 g (80 km/h and up), no deadband, and a gradient that does
    /// not soften (a linear build-up; with the car's softening the aggressive driver's lane change
    /// on softer tires ran away, see the README).
    pub fn aggressive() -> Self {
        Self {
            softening_per_mps2: [0.0; SCHEDULE_POINTS],
            ..Self::scheduled(0.0, 27.0 / GRAVITY_MPS2, 0.6)
        }
    }

    /// Normal preset: 19 Nm/g at 0 g (80 km/h and up), no deadband, the car's softening. See the
    /// README.
    pub fn normal() -> Self {
        Self::scheduled(0.0, 19.0 / GRAVITY_MPS2, 0.6)
    }

    /// Conservative preset: 13 Nm/g at 0 g (80 km/h and up), no deadband, the car's softening. See
    /// the README.
    pub fn conservative() -> Self {
        Self::scheduled(0.0, 13.0 / GRAVITY_MPS2, 0.6)
    }
}

impl FeelMapCalibration {
    /// Checks every field; the error names the first bad one under `fields`.
    pub fn validate(&self, fields: Fields) -> Result<(), CalibrationError> {
        check_fields!(fields, self,
            non_negative: deadband_nm, softening_per_mps2;
            positive: gradient_nm_per_mps2, saturation_mps2;
        );
        Ok(())
    }
}

impl Default for FeelCalibration {
    /// The three presets over Table 2's speeds, blended over 2 s, with the virtual wheel's defaults.
    fn default() -> Self {
        Self {
            speed_breakpoints_mps: SCHEDULE_SPEEDS_MPS,
            aggressive: FeelMapCalibration::aggressive(),
            normal: FeelMapCalibration::normal(),
            conservative: FeelMapCalibration::conservative(),
            blend_time_s: 2.0,
            // Arms weigh in at a few hundredths of kg m^2 at the rim; 0.15 leaves a margin of three.
            virtual_inertia_kg_m2: 0.15,
            virtual_damping_ratio: 0.5,
            virtual_max_frequency_radps: 20.0,
            // 1.3 Hz from 60 km/h: about twice a lane change's steering frequency (assumed;
            // 10 rad/s rang on the conservative map, see the README); none at 0-20 km/h.
            virtual_min_frequency_radps: [0.0, 0.0, 4.0, 8.0, 8.0, 8.0, 8.0, 8.0],
            virtual_transient_damping_nm_s_per_rad: 4.0,
            virtual_transient_corner_radps: 8.0,
            virtual_twist_damping_nm_s_per_rad: 6.0,
            virtual_twist_rate_filter_s: 0.002,
            // Off: on this controller the twist damping is not yet stable with the wheel released
            // on a low-friction column (crates/core/README.md, "Damping across the torsion
            // bar"). Measured on: [0, 0, 1, 1, 1, 1, 1, 1].
            virtual_twist_share: [0.0; SCHEDULE_POINTS],
        }
    }
}

impl FeelCalibration {
    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        f.breakpoints("speed_breakpoints_mps", &self.speed_breakpoints_mps)?;
        for style in Style::ALL {
            map_of(self, style).validate(f.sub(style.name()))?;
        }
        check_fields!(f, self,
            positive: blend_time_s, virtual_inertia_kg_m2, virtual_damping_ratio,
                virtual_max_frequency_radps;
            non_negative: virtual_min_frequency_radps, virtual_transient_damping_nm_s_per_rad,
                virtual_twist_damping_nm_s_per_rad, virtual_twist_rate_filter_s,
                virtual_twist_share;
            positive: virtual_transient_corner_radps;
        );
        if self
            .virtual_min_frequency_radps
            .iter()
            .any(|w| *w > self.virtual_max_frequency_radps)
        {
            return Err(f.out_of_range("virtual_min_frequency_radps"));
        }
        if self.virtual_twist_share.iter().any(|s| *s > 1.0) {
            return Err(f.out_of_range("virtual_twist_share"));
        }
        Ok(())
    }
}

/// The map's parameters at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeelPoint {
    /// Deadband, Nm.
    pub deadband_nm: f64,
    /// Torque gradient at 0 g, Nm per m/s^2.
    pub gradient_nm_per_mps2: f64,
    /// Saturation, m/s^2.
    pub saturation_mps2: f64,
    /// Softening of the gradient, per m/s^2.
    pub softening_per_mps2: f64,
}

/// Interpolates a style's map at `speed_mps`.
pub fn feel_point(speeds: &[f64], map: &FeelMapCalibration, speed_mps: f64) -> FeelPoint {
    point_at(&Located::new(speeds, libm::fabs(speed_mps)), map)
}

/// A style's map at a speed already located on its breakpoints.
#[inline]
fn point_at(at: &Located, map: &FeelMapCalibration) -> FeelPoint {
    FeelPoint {
        deadband_nm: at.interp(&map.deadband_nm),
        gradient_nm_per_mps2: at.interp(&map.gradient_nm_per_mps2),
        saturation_mps2: at.interp(&map.saturation_mps2),
        softening_per_mps2: at.interp(&map.softening_per_mps2),
    }
}

/// Target intensity for an intended torque, m/s^2.
pub fn intensity_for_torque(p: &FeelPoint, intended_torque_nm: f64) -> f64 {
    let excess = libm::fabs(intended_torque_nm) - p.deadband_nm;
    if excess <= 0.0 {
        return 0.0;
    }
    let x = excess / p.gradient_nm_per_mps2;
    let s = p.softening_per_mps2;
    let u = if s > 0.0 {
        let sx = s * x;
        if sx >= SOFTENING_ARGUMENT_MAX {
            return libm::copysign(p.saturation_mps2, intended_torque_nm);
        }
        // sinh from one exp: its absolute error is a few ulps, so u's is a few ulps over s (a
        // relative error only where u is within ulps of zero), at under half libm::sinh's cost.
        let e = libm::exp(sx);
        0.5 * (e - 1.0 / e) / s
    } else {
        x
    };
    let a = p.saturation_mps2 * libm::tanh(u / p.saturation_mps2);
    libm::copysign(a, intended_torque_nm)
}

/// Intended torque that gives `intensity_mps2` in steady state (the map's inverse), Nm. Intensities
/// at or beyond the saturation return `None`.
pub fn torque_for_intensity(p: &FeelPoint, intensity_mps2: f64) -> Option<f64> {
    let r = libm::fabs(intensity_mps2) / p.saturation_mps2;
    if r >= 1.0 {
        return None;
    }
    if r == 0.0 {
        return Some(0.0);
    }
    let u = p.saturation_mps2 * libm::atanh(r);
    let s = p.softening_per_mps2;
    let x = if s > 0.0 { libm::asinh(s * u) / s } else { u };
    let t = p.deadband_nm + p.gradient_nm_per_mps2 * x;
    Some(libm::copysign(t, intensity_mps2))
}

/// The calibration of `style`'s map.
pub fn map_of(feel: &FeelCalibration, style: Style) -> &FeelMapCalibration {
    match style {
        Style::Aggressive => &feel.aggressive,
        Style::Normal => &feel.normal,
        Style::Conservative => &feel.conservative,
    }
}

/// The blended maps at one step ([`StyleBlend::evaluate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendedFeel {
    /// Target intensity for the intended torque, m/s^2.
    pub target_mps2: f64,
    /// Torque gradient at 0 g, Nm per m/s^2.
    pub gradient_nm_per_mps2: f64,
    /// Torque gradient at the intensity asked about (before the saturation), Nm per m/s^2.
    pub local_gradient_nm_per_mps2: f64,
}

/// Weights of the three styles' maps, summing to 1, moving toward the requested style.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StyleBlend {
    /// Weight of each style, in [`Style::ALL`] order.
    pub weights: [f64; 3],
}

impl StyleBlend {
    /// Fully on `style`.
    pub fn new(style: Style) -> Self {
        let mut weights = [0.0; 3];
        weights[style.index()] = 1.0;
        Self { weights }
    }

    /// Moves toward `requested` by `rate_per_step` (= dt / blend time). Each weight moves linearly,
    /// the requested one up and the others down in proportion, so the sum stays 1.
    pub fn advance(&mut self, requested: Style, rate_per_step: f64) {
        let r = requested.index();
        let room = 1.0 - self.weights[r];
        if room <= 0.0 {
            return;
        }
        let step = rate_per_step.min(room);
        let scale = (room - step) / room;
        for (i, w) in self.weights.iter_mut().enumerate() {
            if i != r {
                *w *= scale;
            }
        }
        self.weights[r] = 1.0 - (room - step);
    }

    /// The style with the largest weight.
    pub fn dominant(&self) -> Style {
        let mut best = 0;
        for i in 1..3 {
            if self.weights[i] > self.weights[best] {
                best = i;
            }
        }
        Style::from_index(best).unwrap_or(Style::Normal)
    }

    /// Weighted torque gradient at 0 g over the three maps, Nm per m/s^2.
    pub fn gradient(&self, feel: &FeelCalibration, speed_mps: f64) -> f64 {
        let mut g = 0.0;
        for s in Style::ALL {
            let w = self.weights[s.index()];
            if w > 0.0 {
                g += w * feel_point(&feel.speed_breakpoints_mps, map_of(feel, s), speed_mps)
                    .gradient_nm_per_mps2;
            }
        }
        g
    }

    /// One step's look at the blended maps at `speed_mps`: the target intensity for
    /// `intended_torque_nm`, the torque gradient at 0 g and the gradient at `intensity_mps2`
    /// (before the saturation), each weighted over the styles. The speed is located once and
    /// each style's map interpolated once.
    pub fn evaluate(
        &self,
        feel: &FeelCalibration,
        intended_torque_nm: f64,
        speed_mps: f64,
        intensity_mps2: f64,
    ) -> BlendedFeel {
        let at = Located::new(&feel.speed_breakpoints_mps, libm::fabs(speed_mps));
        let mut out = BlendedFeel {
            target_mps2: 0.0,
            gradient_nm_per_mps2: 0.0,
            local_gradient_nm_per_mps2: 0.0,
        };
        for s in Style::ALL {
            let w = self.weights[s.index()];
            if w > 0.0 {
                let p = point_at(&at, map_of(feel, s));
                out.target_mps2 += w * intensity_for_torque(&p, intended_torque_nm);
                out.gradient_nm_per_mps2 += w * p.gradient_nm_per_mps2;
                let sa = p.softening_per_mps2 * intensity_mps2;
                out.local_gradient_nm_per_mps2 +=
                    w * p.gradient_nm_per_mps2 / libm::sqrt(1.0 + sa * sa);
            }
        }
        out
    }

    /// Weighted target intensity over the three maps, m/s^2.
    pub fn target_intensity(
        &self,
        feel: &FeelCalibration,
        intended_torque_nm: f64,
        speed_mps: f64,
    ) -> f64 {
        let mut a = 0.0;
        for s in Style::ALL {
            let w = self.weights[s.index()];
            if w > 0.0 {
                let p = feel_point(&feel.speed_breakpoints_mps, map_of(feel, s), speed_mps);
                a += w * intensity_for_torque(&p, intended_torque_nm);
            }
        }
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::single_track::GRAVITY_MPS2;
    use crate::Calibration;

    #[test]
    fn map_has_deadband_gradient_and_saturation() {
        let p = FeelPoint {
            deadband_nm: 0.3,
            gradient_nm_per_mps2: 1.2,
            saturation_mps2: 10.0,
            softening_per_mps2: 0.0,
        };
        assert_eq!(intensity_for_torque(&p, 0.29), 0.0);
        // Just outside the deadband the slope is 1/G.
        let da = intensity_for_torque(&p, 0.3 + 1e-4) / 1e-4;
        assert!((da - 1.0 / 1.2).abs() < 1e-3);
        assert!(intensity_for_torque(&p, 500.0) <= 10.0);
        assert!((intensity_for_torque(&p, 500.0) - 10.0).abs() < 1e-9);
        assert_eq!(
            intensity_for_torque(&p, -2.0),
            -intensity_for_torque(&p, 2.0)
        );
    }

    #[test]
    fn inverse_round_trips_linear_or_softened() {
        for softening_per_mps2 in [0.0, 0.78] {
            let p = FeelPoint {
                deadband_nm: 0.3,
                gradient_nm_per_mps2: 1.2,
                saturation_mps2: 10.0,
                softening_per_mps2,
            };
            for a in [0.01, 0.1, 1.0, 3.0, -5.0, 9.0, 9.5] {
                let t = torque_for_intensity(&p, a).unwrap();
                assert!((intensity_for_torque(&p, t) - a).abs() < 1e-9, "{a}");
            }
            assert_eq!(torque_for_intensity(&p, 10.0), None);
        }
    }

    #[test]
    fn a_softened_map_has_gradient_g_on_center_and_g_over_root_1_plus_sa_squared_above() {
        let p = FeelPoint {
            deadband_nm: 0.0,
            gradient_nm_per_mps2: 1.7,
            saturation_mps2: 1.0e6,
            softening_per_mps2: 0.5,
        };
        // dT/da by central differences of the inverse, against G / sqrt(1 + (s a)^2) (the
        // saturation far away, so the sinh alone shapes it).
        for a in [0.0, 0.5, 2.0, 4.0, 8.0] {
            let h = 1e-5;
            let t = |x: f64| torque_for_intensity(&p, x).unwrap();
            let slope = (t(a + h) - t(a - h)) / (2.0 * h);
            let want = 1.7 / (1.0 + (0.5 * a) * (0.5 * a)).sqrt();
            assert!(
                (slope - want).abs() < 1e-6 * want.max(1.0),
                "{a}: {slope} vs {want}"
            );
        }
        // Lighter than the unsoftened map above center, never heavier.
        let linear = FeelPoint {
            softening_per_mps2: 0.0,
            ..p
        };
        for a in [0.5, 2.0, 4.0] {
            let (soft, lin) = (
                torque_for_intensity(&p, a).unwrap(),
                torque_for_intensity(&linear, a).unwrap(),
            );
            assert!(soft < lin, "{a}: {soft} vs {lin}");
        }
    }

    #[test]
    fn a_softened_map_saturates_and_never_overflows() {
        let p = FeelPoint {
            deadband_nm: 0.2,
            gradient_nm_per_mps2: 1.2,
            saturation_mps2: 10.0,
            softening_per_mps2: 0.78,
        };
        for t in [40.0, 1.0e3, 1.0e300, f64::MAX] {
            let a = intensity_for_torque(&p, t);
            assert!(a.is_finite() && (a - 10.0).abs() < 1e-12, "{t}: {a}");
            assert_eq!(intensity_for_torque(&p, -t), -a);
        }
    }

    #[test]
    fn presets_are_ordered_and_differ_by_more_than_20_percent() {
        let c = Calibration::default();
        let v = 100.0 / 3.6;
        let g = |s| {
            feel_point(&c.feel.speed_breakpoints_mps, map_of(&c.feel, s), v).gradient_nm_per_mps2
                * GRAVITY_MPS2
        };
        let (a, n, k) = (
            g(Style::Aggressive),
            g(Style::Normal),
            g(Style::Conservative),
        );
        assert!((a - 27.0).abs() < 1e-9 && (n - 19.0).abs() < 1e-9 && (k - 13.0).abs() < 1e-9);
        assert!(a > 1.2 * n && n > 1.2 * k);
    }

    #[test]
    fn blend_is_gradual_and_sums_to_one() {
        let mut b = StyleBlend::new(Style::Normal);
        let dt = 0.001;
        let rate = dt / 2.0;
        let mut last = b.weights;
        for _ in 0..1000 {
            b.advance(Style::Aggressive, rate);
            let sum: f64 = b.weights.iter().sum();
            assert!((sum - 1.0).abs() < 1e-12);
            for (w, l) in b.weights.iter().zip(last) {
                assert!((w - l).abs() <= rate + 1e-12);
            }
            last = b.weights;
        }
        // Half way after 1 s of a 2 s blend.
        assert!((b.weights[Style::Aggressive.index()] - 0.5).abs() < 1e-9);
        for _ in 0..1500 {
            b.advance(Style::Aggressive, rate);
        }
        assert_eq!(b.weights, [1.0, 0.0, 0.0]);
        assert_eq!(b.dominant(), Style::Aggressive);
    }
}
