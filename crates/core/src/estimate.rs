//! Estimates of the signals the controller reads, formed at the 1 kHz step rate from the raw
//! measurements (see crates/core/README.md, "Signal estimates").
//!
//! ```text
//! theta_hat = prediction + k_th (theta - prediction),  prediction = theta_hat + dt (omega_k + omega_k-1) / 2
//! T_hat     = T_hat + k_T (T_tb - T_hat)
//! a_hat     = u + LP2_ay(a_y - u)
//! u         = v r, or LP_vr(v r) (use_yaw_rate), or a_y itself (not use_yaw_rate)
//! u         = M + LP2_vr(v r - M), M = lag(theta_hat v^2 / (i_s (L + K v^2)))   (use_angle_model)
//! ```
//!
//! - **Angle.** A complementary filter of the measured angle and the integrated measured rate:
//!   below `1 / angle_crossover_s` rad/s the angle, above it the rate's integral. With an exact rate
//!   it returns the angle (up to the trapezoid's error); with a quantized angle it spreads the
//!   0.1 deg steps that the position loop's derivative would turn into torque spikes.
//! - **Torque.** A first-order low-pass of `torque_filter_s` on the torsion-bar torque that feeds
//!   the column-angle estimate and the cancellation (and the derivative of its lead).
//! - **Lateral acceleration.** `LP2` is two first-order stages, each stage's gain raised to
//!   `k (1 + (e / e0)^2)` (at most 1) for its innovation `e` (`innovation_scale_mps2`). The weights of
//!   a_y, `v r` and the model sum to one at every frequency. The defaults make it a pass-through
//!   (`a_hat = a_y` exactly, its stages skipped): with `v r` and the model on, the on-center ripple on
//!   realistic sensors meets the issue's bar, but the lag it adds in the vehicle loop's band breaks
//!   the 35 km/h return on the ideal plant (crates/core/README.md, "Signal estimates").

use crate::error::CalibrationError;
use crate::filters::lowpass_coefficient;
use crate::intensity::kinematic_gain;
use crate::validate::{check_fields, Fields};
use crate::vehicle::VehicleCalibration;

/// Bandwidths of the signal estimates (see [`crate::estimate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct EstimateCalibration {
    /// Whether the lateral acceleration's fast part is `v r` (true) or the measured a_y itself.
    pub use_yaw_rate: bool,
    /// Time constant of each of the two low-pass stages through which the measured a_y corrects
    /// the yaw-rate estimate `v r`, s.
    pub lateral_accel_crossover_s: f64,
    /// Crossover between the angle model (above) and `v r` (below): time constant of the low-pass
    /// through which `v r` corrects the model, s. Without the model, of the low-pass on `v r`.
    pub yaw_rate_filter_s: f64,
    /// Whether the top band is the linear single-track a_y of the estimated angle.
    pub use_angle_model: bool,
    /// Lag of the angle model behind the angle, s (about the chassis' response time).
    pub angle_model_lag_s: f64,
    /// Innovation scale of the a_y and `v r` corrections, m/s^2: each stage's gain is
    /// `k (1 + (e / e_0)^2)` (at most 1) for its input-minus-state `e`, so a correction of the
    /// noise's size (a few 0.1 m/s^2) is slow and a model error of 1 m/s^2 or more is followed
    /// within milliseconds.
    pub innovation_scale_mps2: f64,
    /// Crossover of the angle/rate complementary filter, s.
    pub angle_crossover_s: f64,
    /// Time constant of the low-pass on the torsion-bar torque, s.
    pub torque_filter_s: f64,
}

impl Default for EstimateCalibration {
    fn default() -> Self {
        Self {
            use_yaw_rate: false,
            lateral_accel_crossover_s: 0.0,
            yaw_rate_filter_s: 0.0,
            use_angle_model: false,
            angle_model_lag_s: 0.15,
            innovation_scale_mps2: 0.5,
            angle_crossover_s: 0.05,
            torque_filter_s: 0.001,
        }
    }
}

impl EstimateCalibration {
    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        check_fields!(f, self,
            non_negative: lateral_accel_crossover_s, yaw_rate_filter_s, angle_crossover_s,
                torque_filter_s, angle_model_lag_s;
            positive: innovation_scale_mps2;
        );
        Ok(())
    }
}

/// Low-pass coefficients of the estimates at the controller period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimateCoefficients {
    /// Of each a_y correction stage.
    pub lateral_accel: f64,
    /// Of the `v r` low-pass.
    pub yaw_rate: f64,
    /// Of the angle correction.
    pub angle: f64,
    /// Of the angle model's lag.
    pub angle_model: f64,
    /// Of the torque low-pass.
    pub torque: f64,
    /// The a_y estimate is the measurement itself (neither `v r` nor the model, no low-pass on
    /// the fast part: the correction, starting at zero, stays zero), so its stages are skipped.
    pub lateral_accel_pass_through: bool,
}

impl EstimateCoefficients {
    /// The coefficients of `cal` at period `dt_s`.
    pub fn new(cal: &EstimateCalibration, dt_s: f64) -> Self {
        Self {
            lateral_accel: lowpass_coefficient(cal.lateral_accel_crossover_s, dt_s),
            yaw_rate: lowpass_coefficient(cal.yaw_rate_filter_s, dt_s),
            angle: lowpass_coefficient(cal.angle_crossover_s, dt_s),
            angle_model: lowpass_coefficient(cal.angle_model_lag_s, dt_s),
            torque: lowpass_coefficient(cal.torque_filter_s, dt_s),
            lateral_accel_pass_through: !cal.use_yaw_rate
                && !cal.use_angle_model
                && cal.yaw_rate_filter_s <= 0.0,
        }
    }
}

/// The raw measurements an estimate step reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// Steering-wheel angle, rad.
    pub angle_rad: f64,
    /// Steering-wheel rate, rad/s.
    pub rate_radps: f64,
    /// Torsion-bar torque, Nm.
    pub torque_nm: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Lateral acceleration, m/s^2.
    pub lateral_accel_mps2: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate_radps: f64,
}

/// State of the estimates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EstimateState {
    /// Low-passed `v r` (with the angle model: the model corrected by the low-passed `v r` minus
    /// model), m/s^2.
    pub yaw_accel_mps2: f64,
    /// The angle model's lateral acceleration, lagged, m/s^2.
    pub model_mps2: f64,
    /// `v r` minus model after the first low-pass stage, m/s^2.
    pub yaw_correction_first_mps2: f64,
    /// `v r` minus model after both low-pass stages, m/s^2.
    pub yaw_correction_mps2: f64,
    /// a_y-minus-`v r` correction after the first stage, m/s^2.
    pub correction_first_mps2: f64,
    /// a_y-minus-`v r` correction after both stages, m/s^2.
    pub correction_mps2: f64,
    /// Angle estimate, rad.
    pub angle_rad: f64,
    /// Previous measured rate, rad/s.
    pub last_rate_radps: f64,
    /// Torque estimate, Nm.
    pub torque_nm: f64,
}

/// One step's estimates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimates {
    /// Lateral acceleration, m/s^2.
    pub lateral_accel_mps2: f64,
    /// Steering-wheel angle, rad.
    pub angle_rad: f64,
    /// Torsion-bar torque, Nm.
    pub torque_nm: f64,
}

impl EstimateState {
    /// Starts at the measurements, every filter in its steady state, except the a_y correction,
    /// which starts at zero: the first a_y frame carries the full frame noise (0.13 m/s^2 RMS), and
    /// taking it as the correction at once would step the vehicle loop's target by it; from zero it
    /// converges over the crossover's time constants like any offset.
    pub fn new(cal: &EstimateCalibration, vehicle: &VehicleCalibration, m: &Measured) -> Self {
        let u = if cal.use_yaw_rate {
            m.speed_mps * m.yaw_rate_radps
        } else {
            m.lateral_accel_mps2
        };
        let model = m.angle_rad * kinematic_gain(vehicle, libm::fabs(m.speed_mps));
        Self {
            yaw_accel_mps2: u,
            model_mps2: model,
            yaw_correction_first_mps2: u - model,
            yaw_correction_mps2: u - model,
            correction_first_mps2: 0.0,
            correction_mps2: 0.0,
            angle_rad: m.angle_rad,
            last_rate_radps: m.rate_radps,
            torque_nm: m.torque_nm,
        }
    }

    /// One step of period `dt_s`.
    pub fn update(
        &mut self,
        cal: &EstimateCalibration,
        vehicle: &VehicleCalibration,
        k: &EstimateCoefficients,
        m: &Measured,
        dt_s: f64,
    ) -> Estimates {
        let predicted = self.angle_rad + 0.5 * dt_s * (m.rate_radps + self.last_rate_radps);
        self.last_rate_radps = m.rate_radps;
        self.angle_rad = predicted + k.angle * (m.angle_rad - predicted);

        self.torque_nm += k.torque * (m.torque_nm - self.torque_nm);
        Estimates {
            lateral_accel_mps2: self.lateral_accel(cal, vehicle, k, m),
            angle_rad: self.angle_rad,
            torque_nm: self.torque_nm,
        }
    }
}

impl EstimateState {
    fn lateral_accel(
        &mut self,
        cal: &EstimateCalibration,
        vehicle: &VehicleCalibration,
        k: &EstimateCoefficients,
        m: &Measured,
    ) -> f64 {
        if k.lateral_accel_pass_through {
            return m.lateral_accel_mps2;
        }
        let raw = if cal.use_yaw_rate {
            m.speed_mps * m.yaw_rate_radps
        } else {
            m.lateral_accel_mps2
        };
        if cal.use_angle_model {
            let steady = self.angle_rad * kinematic_gain(vehicle, libm::fabs(m.speed_mps));
            self.model_mps2 += k.angle_model * (steady - self.model_mps2);
            let e0 = cal.innovation_scale_mps2;
            let e = raw - self.model_mps2 - self.yaw_correction_first_mps2;
            self.yaw_correction_first_mps2 += adaptive(k.yaw_rate, e, e0) * e;
            let e = self.yaw_correction_first_mps2 - self.yaw_correction_mps2;
            self.yaw_correction_mps2 += adaptive(k.yaw_rate, e, e0) * e;
            self.yaw_accel_mps2 = self.model_mps2 + self.yaw_correction_mps2;
        } else {
            self.yaw_accel_mps2 += k.yaw_rate * (raw - self.yaw_accel_mps2);
        }
        let u = self.yaw_accel_mps2;
        let e0 = cal.innovation_scale_mps2;
        let e = m.lateral_accel_mps2 - u - self.correction_first_mps2;
        self.correction_first_mps2 += adaptive(k.lateral_accel, e, e0) * e;
        let e = self.correction_first_mps2 - self.correction_mps2;
        self.correction_mps2 += adaptive(k.lateral_accel, e, e0) * e;

        u + self.correction_mps2
    }
}

/// Gain of a correction stage with coefficient `k` for innovation `e` at scale `e0`.
fn adaptive(k: f64, e: f64, e0: f64) -> f64 {
    let x = e / e0;
    (k * (1.0 + x * x)).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.001;

    fn input(t: f64) -> Measured {
        let w = 2.0 * core::f64::consts::PI * 2.0;
        Measured {
            angle_rad: 0.3 * libm::sin(w * t),
            rate_radps: 0.3 * w * libm::cos(w * t),
            torque_nm: 1.0,
            speed_mps: 27.0,
            lateral_accel_mps2: 2.0 * libm::sin(w * t),
            yaw_rate_radps: 0.05,
        }
    }

    #[test]
    fn default_passes_a_y_exactly_and_follows_an_exact_angle() {
        let cal = EstimateCalibration::default();
        let vehicle = crate::calibration::Calibration::default().vehicle;
        let k = EstimateCoefficients::new(&cal, DT);
        let mut s = EstimateState::new(&cal, &vehicle, &input(0.0));
        let mut worst = 0.0f64;
        for i in 1..3000 {
            let m = input(i as f64 * DT);
            let e = s.update(&cal, &vehicle, &k, &m, DT);
            assert_eq!(e.lateral_accel_mps2, m.lateral_accel_mps2);
            worst = worst.max(libm::fabs(e.angle_rad - m.angle_rad));
        }
        // A 2 Hz, 0.3 rad sine with its exact rate: the trapezoid's error only (3.8 rad/s peak rate,
        // 1e-3 of its 1 ms step would be 3.8e-6 rad).
        assert!(worst < 1e-5, "angle error {worst}");
    }

    #[test]
    fn the_a_y_estimate_settles_on_a_y_and_spreads_its_frame_noise() {
        let cal = EstimateCalibration {
            use_yaw_rate: true,
            use_angle_model: true,
            yaw_rate_filter_s: 0.15,
            lateral_accel_crossover_s: 0.3,
            ..EstimateCalibration::default()
        };
        let vehicle = crate::calibration::Calibration::default().vehicle;
        let k = EstimateCoefficients::new(&cal, DT);
        let v = 27.0;
        let angle = 0.02;
        let a_model = angle * kinematic_gain(&vehicle, v);
        // A steady turn whose true a_y (= v r) is 20 % below the linear model's, and an
        // accelerometer that reads it with +-0.13 m/s^2 alternating every 20 ms frame.
        let a_true = 0.8 * a_model;
        let at = |i: usize| Measured {
            angle_rad: angle,
            rate_radps: 0.0,
            torque_nm: 0.0,
            speed_mps: v,
            lateral_accel_mps2: a_true + if (i / 20) & 1 == 0 { 0.13 } else { -0.13 },
            yaw_rate_radps: a_true / v,
        };
        let mut s = EstimateState::new(&cal, &vehicle, &at(0));
        let mut last = s.update(&cal, &vehicle, &k, &at(0), DT).lateral_accel_mps2;
        let mut largest_step = 0.0f64;
        for i in 1..5000 {
            let a = s.update(&cal, &vehicle, &k, &at(i), DT).lateral_accel_mps2;
            if i > 4000 {
                largest_step = largest_step.max(libm::fabs(a - last));
                assert!(libm::fabs(a - a_true) < 0.01, "at {i}: {a} vs {a_true}");
            }
            last = a;
        }
        // The raw frame steps by 0.26 m/s^2; through the 0.3 s double stage about 1e-3 per step.
        assert!(largest_step < 0.26 / 100.0, "largest step {largest_step}");
    }

    #[test]
    fn a_quantization_step_of_the_angle_is_spread_over_the_crossover() {
        let cal = EstimateCalibration::default();
        let vehicle = crate::calibration::Calibration::default().vehicle;
        let k = EstimateCoefficients::new(&cal, DT);
        let still = Measured {
            rate_radps: 0.0,
            angle_rad: 0.0,
            ..input(0.0)
        };
        let mut s = EstimateState::new(&cal, &vehicle, &still);
        let step = 0.1f64.to_radians();
        let moved = Measured {
            angle_rad: step,
            ..still
        };
        let first = s.update(&cal, &vehicle, &k, &moved, DT).angle_rad;
        // One step moves the estimate by k = 1 - exp(-1 ms / 50 ms), about 2 % of the step.
        assert!(first > 0.0 && first < 0.03 * step, "first step {first}");
        let mut last = first;
        for _ in 0..500 {
            last = s.update(&cal, &vehicle, &k, &moved, DT).angle_rad;
        }
        assert!(libm::fabs(last - step) < 1e-4 * step, "settled at {last}");
    }
}
