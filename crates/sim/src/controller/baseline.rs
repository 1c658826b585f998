//! The conventional EPS controller the car has before personalization: a speed-dependent boost
//! curve, speed-dependent damping and a simple active return. The recognition data is driven with it
//! and every personalized result is compared with it.

use super::{interp, EcuOutput, EcuSensors, EpsController, FeelSignals};

/// Tuning of the baseline controller. Tables are over `speeds_kph`.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineConfig {
    /// Speed breakpoints of every table.
    pub speeds_kph: [f64; 8],
    /// Torque below which the boost curve gives nothing.
    pub boost_deadband_nm: f64,
    /// Linear boost gain (assist Nm per Nm of torsion-bar torque above the deadband).
    pub boost_linear_gain: [f64; 8],
    /// Quadratic boost gain (assist Nm per Nm^2 above the deadband).
    pub boost_quadratic_gain_per_nm: [f64; 8],
    /// Assist damping on the steering-wheel rate.
    pub damping_nm_s_per_rad: [f64; 8],
    /// Active-return stiffness on the steering-wheel angle.
    pub return_gain_nm_per_rad: [f64; 8],
    /// Active-return torque limit.
    pub return_limit_nm: f64,
    /// The return fades out as |torsion-bar torque| rises to this (the driver is steering).
    pub return_fade_torque_nm: f64,
}

impl Default for BaselineConfig {
    /// A typical column-EPS calibration: parking effort about 4-5 Nm against 30 Nm unassisted,
    /// about 2.5 Nm at 0.1 g on-center at 100 km/h.
    /// The tables are those of the core's conventional assist at the grip limit
    /// (`steerfeel_core::grip_limit::GripLimitCalibration::default`), one source for both.
    fn default() -> Self {
        let c = steerfeel_core::grip_limit::GripLimitCalibration::default();
        BaselineConfig {
            speeds_kph: [0.0, 20.0, 40.0, 60.0, 80.0, 100.0, 120.0, 140.0],
            boost_deadband_nm: c.boost_deadband_nm,
            boost_linear_gain: c.boost_linear_gain,
            boost_quadratic_gain_per_nm: c.boost_quadratic_gain_per_nm,
            damping_nm_s_per_rad: c.damping_nm_s_per_rad,
            return_gain_nm_per_rad: c.return_gain_nm_per_rad,
            return_limit_nm: c.return_limit_nm,
            return_fade_torque_nm: c.return_fade_torque_nm,
        }
    }
}

/// The baseline controller (stateless but for nothing; kept as a struct for the trait).
#[derive(Debug, Clone, Default)]
pub struct BaselineController {
    config: BaselineConfig,
}

impl BaselineController {
    /// A controller with the given tuning.
    pub fn new(config: BaselineConfig) -> Self {
        BaselineController { config }
    }

    /// Boost-curve assist for a torsion-bar torque at a speed.
    pub fn boost_nm(&self, torsion_bar_torque_nm: f64, speed_mps: f64) -> f64 {
        let c = &self.config;
        let v_kph = speed_mps * 3.6;
        let x = (torsion_bar_torque_nm.abs() - c.boost_deadband_nm).max(0.0);
        let k1 = interp(&c.speeds_kph, &c.boost_linear_gain, v_kph);
        let k2 = interp(&c.speeds_kph, &c.boost_quadratic_gain_per_nm, v_kph);
        torsion_bar_torque_nm.signum() * (k1 * x + k2 * x * x)
    }
}

impl EpsController for BaselineController {
    fn name(&self) -> &str {
        "baseline"
    }

    fn step(&mut self, s: &EcuSensors) -> EcuOutput {
        let c = &self.config;
        let finite = [
            s.torsion_bar_torque_nm,
            s.steering_wheel_angle_rad,
            s.steering_wheel_rate_radps,
            s.speed_mps,
        ]
        .iter()
        .all(|x| x.is_finite());
        if !finite {
            return EcuOutput {
                assist_torque_nm: 0.0,
                signals: FeelSignals::NONE,
            };
        }
        let v_kph = s.speed_mps * 3.6;
        let boost = self.boost_nm(s.torsion_bar_torque_nm, s.speed_mps);
        let damping =
            -interp(&c.speeds_kph, &c.damping_nm_s_per_rad, v_kph) * s.steering_wheel_rate_radps;
        let fade = (1.0 - s.torsion_bar_torque_nm.abs() / c.return_fade_torque_nm).clamp(0.0, 1.0);
        let k_ret = interp(&c.speeds_kph, &c.return_gain_nm_per_rad, v_kph);
        let ret = (-k_ret * s.steering_wheel_angle_rad)
            .clamp(-c.return_limit_nm, c.return_limit_nm)
            * fade;
        EcuOutput {
            assist_torque_nm: boost + damping + ret,
            signals: FeelSignals::NONE,
        }
    }
}
