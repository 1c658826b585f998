//! The torque a style's target feel prescribes for the motion the car achieved: the feel map's
//! inverse at the achieved steering motion intensity, plus the designed hysteresis (friction,
//! damping, inertia) at the achieved wheel motion (docs/metrics.md, `feel_torque_error_rms_nm`).
//! It reads the plant's true signals, not the ECU's, and the controller's own calibration.

use steerfeel_core::feel_map::{feel_point, map_of, torque_for_intensity};
use steerfeel_core::filters::lowpass_coefficient;
use steerfeel_core::hysteresis::{self, HysteresisState};
use steerfeel_core::intensity::steering_motion_intensity;
use steerfeel_core::{Calibration, Style};

/// The achieved motion of one step (true plant signals).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AchievedMotion {
    /// Steering-wheel angle, rad.
    pub steering_wheel_angle_rad: f64,
    /// Steering-wheel rate, rad/s.
    pub steering_wheel_rate_radps: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Lateral acceleration, m/s^2.
    pub lateral_accel_mps2: f64,
}

/// The target feel of one calibration, with the designed hysteresis's own state.
#[derive(Debug, Clone)]
pub struct TargetFeel {
    calibration: Calibration,
    hysteresis: HysteresisState,
    accel_coefficient: f64,
    dt_s: f64,
}

impl TargetFeel {
    /// The target feel of `calibration`, stepped every `dt_s`.
    pub fn new(calibration: &Calibration, dt_s: f64) -> Self {
        Self {
            calibration: *calibration,
            hysteresis: HysteresisState::default(),
            accel_coefficient: lowpass_coefficient(
                calibration.hysteresis.acceleration_filter_s,
                dt_s,
            ),
            dt_s,
        }
    }

    /// One step: the torque `style`'s feel prescribes for `motion`, Nm, or `None` where the
    /// achieved intensity is at or beyond the map's saturation (no torque gives it in steady
    /// state). The hysteresis state advances either way.
    pub fn prescribed_nm(&mut self, style: Style, motion: &AchievedMotion) -> Option<f64> {
        self.prescription(style, motion).map(|p| p.total_nm())
    }

    /// One step, as [`Self::prescribed_nm`], with the prescription's two terms apart.
    pub fn prescription(&mut self, style: Style, motion: &AchievedMotion) -> Option<Prescription> {
        let c = &self.calibration;
        let hyst = hysteresis::update(
            &c.hysteresis,
            &mut self.hysteresis,
            motion.steering_wheel_angle_rad,
            motion.steering_wheel_rate_radps,
            motion.speed_mps,
            self.accel_coefficient,
            self.dt_s,
        );
        let intensity = steering_motion_intensity(
            &c.vehicle,
            &c.intensity,
            motion.steering_wheel_angle_rad,
            motion.speed_mps,
            motion.lateral_accel_mps2,
        );
        let hysteresis_nm = hyst.total_nm();
        self.map_torque_nm(style, motion.speed_mps, intensity)
            .map(|map_nm| Prescription {
                map_nm,
                hysteresis_nm,
            })
    }

    /// The torque `style`'s map gives `intensity_mps2` at `speed_mps` (its inverse), Nm, or `None`
    /// at or beyond its saturation.
    pub fn map_torque_nm(&self, style: Style, speed_mps: f64, intensity_mps2: f64) -> Option<f64> {
        let c = &self.calibration;
        let point = feel_point(
            &c.feel.speed_breakpoints_mps,
            map_of(&c.feel, style),
            speed_mps,
        );
        torque_for_intensity(&point, intensity_mps2)
    }
}

/// The torque a target feel prescribes for one step, in its two terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prescription {
    /// The style's map inverted at the achieved intensity, Nm.
    pub map_nm: f64,
    /// The designed hysteresis (friction, damping, inertia) at the achieved wheel motion, Nm.
    pub hysteresis_nm: f64,
}

impl Prescription {
    /// The whole prescription, Nm.
    pub fn total_nm(&self) -> f64 {
        self.map_nm + self.hysteresis_nm
    }
}

/// Where a step's felt-torque error comes from: `torsion-bar torque - prescription`, cut at the
/// controller's own two intermediate signals into three terms that sum to it exactly
/// (docs/metrics.md, `feel_error_split`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeelErrorParts {
    /// Torsion-bar torque minus the controller's intended torque and the prescription's
    /// hysteresis: what the controller misreads of the driver's intent (sensor noise and delay,
    /// the wheel's own inertia and damping, its hysteresis run on measured signals), Nm.
    pub intended_nm: f64,
    /// Intended torque minus the map's torque for the controller's target intensity: what the
    /// rendering between map and target adds (the virtual wheel's inertia and damping), Nm.
    pub rendering_nm: f64,
    /// The map's torque for the target intensity minus that for the achieved one: the vehicle and
    /// position loops' tracking error, seen as torque, Nm.
    pub tracking_nm: f64,
}

impl FeelErrorParts {
    /// The parts of one step, given the torsion-bar torque, the controller's intended torque, the
    /// map's torque for its target intensity and the prescription; `None` if any is not finite.
    pub fn of(
        torsion_bar_torque_nm: f64,
        intended_nm: f64,
        target_map_nm: f64,
        prescription: &Prescription,
    ) -> Option<Self> {
        let parts = Self {
            intended_nm: torsion_bar_torque_nm - intended_nm - prescription.hysteresis_nm,
            rendering_nm: intended_nm - target_map_nm,
            tracking_nm: target_map_nm - prescription.map_nm,
        };
        (parts.intended_nm.is_finite()
            && parts.rendering_nm.is_finite()
            && parts.tracking_nm.is_finite())
        .then_some(parts)
    }

    /// The sum of the parts: the step's felt-torque error, Nm.
    pub fn sum_nm(&self) -> f64 {
        self.intended_nm + self.rendering_nm + self.tracking_nm
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steady_turn_prescribes_the_maps_inverse_with_the_friction_envelope() {
        let cal = Calibration::default();
        let mut f = TargetFeel::new(&cal, 0.001);
        let v = 25.0;
        let point = feel_point(
            &cal.feel.speed_breakpoints_mps,
            map_of(&cal.feel, Style::Normal),
            v,
        );
        // Held still (rate 0): no damping, no inertia, friction at its initial zero.
        let motion = AchievedMotion {
            steering_wheel_angle_rad: 0.05,
            steering_wheel_rate_radps: 0.0,
            speed_mps: v,
            lateral_accel_mps2: 2.0,
        };
        let got = f
            .prescribed_nm(Style::Normal, &motion)
            .expect("inside the map");
        // Intensity at 25 m/s is the measured a_y (the kinematic blend ends below).
        let want = torque_for_intensity(&point, 2.0).expect("inside");
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
        // A heavier style prescribes more torque for the same motion.
        let aggressive = f.prescribed_nm(Style::Aggressive, &motion).expect("inside");
        let conservative = f
            .prescribed_nm(Style::Conservative, &motion)
            .expect("inside");
        assert!(
            aggressive > got && got > conservative,
            "{aggressive} {got} {conservative}"
        );
        // Beyond the saturation there is no prescription.
        let beyond = AchievedMotion {
            lateral_accel_mps2: 1.0e3,
            ..motion
        };
        assert_eq!(f.prescribed_nm(Style::Normal, &beyond), None);
    }
}
