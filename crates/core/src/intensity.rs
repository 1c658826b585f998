//! *Steering motion intensity*, the variable the driver's torque commands, defined once here.
//!
//! ```text
//! intensity = w(v) * a_y  +  (1 - w(v)) * a_kin(theta_sw, v)
//! a_kin     = (theta_sw / i_s) * v_e^2 / (L + K v_e^2),   v_e = max(v, v_kin)
//! w(v)      = smoothstep(v_start, v_end, v)
//! ```
//!
//! At speed it is the measured lateral acceleration a_y, m/s^2, so the feel maps read as the
//! classic torque-vs-a_y steering-feel diagram. At a standstill a_y is zero whatever the wheel
//! does, so below `blend_start_mps` (3 m/s by default) it is the *kinematic equivalent*: the
//! steady lateral acceleration the current steering-wheel angle would produce at the reference speed
//! `v_kin` (5 m/s by default), which is proportional to angle, i.e. to path curvature. In between the
//! two are blended with a smoothstep, so intensity is continuous in speed and angle. The unit stays
//! m/s^2 everywhere, and a feel map over speed therefore covers parking as well as the motorway.

use crate::error::CalibrationError;
use crate::table::smoothstep;
use crate::validate::{check_fields, Fields};
use crate::vehicle::VehicleCalibration;

/// How *steering motion intensity* is formed (see [`crate::intensity`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct IntensityCalibration {
    /// Reference speed of the kinematic (angle-based) equivalent, m/s. Below it the equivalent is
    /// the lateral acceleration the current angle would give at this speed.
    pub kinematic_speed_mps: f64,
    /// Below this speed intensity is purely the kinematic equivalent, m/s.
    pub blend_start_mps: f64,
    /// Above this speed intensity is purely the measured lateral acceleration, m/s.
    pub blend_end_mps: f64,
}

impl Default for IntensityCalibration {
    /// 18 km/h reference, blended over 3..6 m/s: at walking pace a_y is tiny and noisy, above
    /// 6 m/s (22 km/h) the measured a_y is the honest signal.
    fn default() -> Self {
        Self {
            kinematic_speed_mps: 5.0,
            blend_start_mps: 3.0,
            blend_end_mps: 6.0,
        }
    }
}

impl IntensityCalibration {
    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        check_fields!(f, self,
            positive: kinematic_speed_mps;
            non_negative: blend_start_mps;
            positive: blend_end_mps;
        );
        if self.blend_end_mps <= self.blend_start_mps {
            return Err(f.out_of_range("blend_end_mps"));
        }
        Ok(())
    }
}

/// Weight of the measured lateral acceleration at `speed_mps` (0 = purely kinematic).
pub fn measured_weight(cal: &IntensityCalibration, speed_mps: f64) -> f64 {
    smoothstep(
        cal.blend_start_mps,
        cal.blend_end_mps,
        libm::fabs(speed_mps),
    )
}

/// Steady lateral acceleration per steering-wheel angle at speed `v`, linear range, m/s^2 per rad.
pub(crate) fn kinematic_gain(vehicle: &VehicleCalibration, v: f64) -> f64 {
    let v2 = v * v;
    v2 / (vehicle.steering_ratio
        * (vehicle.wheelbase_m + vehicle.understeer_gradient_rad_per_mps2 * v2))
}

/// The part of the steering motion intensity that does not depend on the lateral acceleration, at
/// one angle and speed: computed once, it gives the intensity of several a_y signals (the estimate
/// and the measurement) without repeating the blend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntensityBlend {
    /// Weight of the lateral acceleration ([`measured_weight`]), 0..1.
    pub weight: f64,
    /// The angle's kinematic equivalent, m/s^2.
    pub kinematic_mps2: f64,
}

impl IntensityBlend {
    /// The blend at `steering_wheel_angle_rad` and `speed_mps`.
    pub fn new(
        vehicle: &VehicleCalibration,
        cal: &IntensityCalibration,
        steering_wheel_angle_rad: f64,
        speed_mps: f64,
    ) -> Self {
        let v = libm::fabs(speed_mps);
        let v_e = v.max(cal.kinematic_speed_mps);
        Self {
            weight: measured_weight(cal, v),
            kinematic_mps2: steering_wheel_angle_rad * kinematic_gain(vehicle, v_e),
        }
    }

    /// The intensity with lateral acceleration `lateral_accel_mps2`, m/s^2.
    pub fn of(&self, lateral_accel_mps2: f64) -> f64 {
        self.weight * lateral_accel_mps2 + (1.0 - self.weight) * self.kinematic_mps2
    }
}

/// The steering motion intensity, m/s^2 (positive = left), from the measured signals.
pub fn steering_motion_intensity(
    vehicle: &VehicleCalibration,
    cal: &IntensityCalibration,
    steering_wheel_angle_rad: f64,
    speed_mps: f64,
    lateral_accel_mps2: f64,
) -> f64 {
    IntensityBlend::new(vehicle, cal, steering_wheel_angle_rad, speed_mps).of(lateral_accel_mps2)
}

/// Steady-state intensity per steering-wheel angle at `speed_mps` (linear tire range), m/s^2 per rad:
/// what [`steering_motion_intensity`] returns in steady cornering, divided by the angle. Its inverse
/// is the default inverse chassis map of the vehicle-motion loop.
pub fn steady_state_intensity_per_angle(
    vehicle: &VehicleCalibration,
    cal: &IntensityCalibration,
    speed_mps: f64,
) -> f64 {
    let v = libm::fabs(speed_mps);
    let w = measured_weight(cal, v);
    let v_e = v.max(cal.kinematic_speed_mps);
    w * kinematic_gain(vehicle, v) + (1.0 - w) * kinematic_gain(vehicle, v_e)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Calibration;

    #[test]
    fn at_speed_it_is_the_measured_lateral_acceleration() {
        let c = Calibration::default();
        let a = steering_motion_intensity(&c.vehicle, &c.intensity, 0.3, 25.0, 3.2);
        assert_eq!(a, 3.2);
    }

    #[test]
    fn at_standstill_it_is_the_kinematic_equivalent() {
        let c = Calibration::default();
        // 90 deg of wheel: delta = pi/2/16; at v_kin = 5 m/s, a = v^2 delta / (L + K v^2).
        let theta: f64 = core::f64::consts::FRAC_PI_2;
        let expect = 25.0 * theta / 16.0 / (2.7 + 0.005_838 * 25.0);
        let a = steering_motion_intensity(&c.vehicle, &c.intensity, theta, 0.0, 0.0);
        assert!((a - expect).abs() < 1e-3, "{a} vs {expect}");
        // Odd in angle; unaffected by a_y at standstill.
        let b = steering_motion_intensity(&c.vehicle, &c.intensity, -theta, 0.0, 5.0);
        assert!((a + b).abs() < 1e-12);
    }

    #[test]
    fn continuous_across_the_blend() {
        let c = Calibration::default();
        let mut last = steady_state_intensity_per_angle(&c.vehicle, &c.intensity, 0.0);
        let mut v = 0.0;
        while v < 10.0 {
            v += 0.01;
            let g = steady_state_intensity_per_angle(&c.vehicle, &c.intensity, v);
            assert!((g - last).abs() < 0.01, "jump at {v}");
            assert!(g > 0.0);
            last = g;
        }
    }
}
