//! Estimates of the signals the controller reads, formed at the 1 kHz step rate from the raw
//! measurements (see crates/core/README.md, "Signal estimates").
//!
//! ```text
//! theta_hat = prediction + k_th (theta - prediction),  prediction = theta_hat + dt (omega_k + omega_k-1) / 2
//! T_hat     = T_hat + k_T (T_tb - T_hat)
//! a_hat     = the lateral observer's a_y (crate::lateral_observer), or a_y itself when it is off
//! ```
//!
//! - **Angle.** A complementary filter of the measured angle and the integrated measured rate:
//!   below `1 / angle_crossover_s` rad/s the angle, above it the rate's integral. With an exact rate
//!   it returns the angle (up to the trapezoid's error); with a quantized angle it spreads the
//!   0.1 deg steps that the position loop's derivative would turn into torque spikes.
//! - **Torque.** A first-order low-pass of `torque_filter_s` on the torsion-bar torque that feeds
//!   the column-angle estimate and the cancellation (and the derivative of its lead).
//! - **Lateral acceleration.** The single-track Kalman observer of [`crate::lateral_observer`],
//!   driven by the column angle `theta_hat - T_hat / k_tb` and corrected by the chassis bus's a_y
//!   and yaw rate.

use crate::error::CalibrationError;
use crate::filters::lowpass_coefficient;
use crate::lateral_observer::{LateralObserverCalibration, LateralObserverState, ObserverGains};
use crate::validate::{check_fields, Fields};
use crate::vehicle::VehicleCalibration;

/// Bandwidths of the signal estimates (see [`crate::estimate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct EstimateCalibration {
    /// Crossover of the angle/rate complementary filter, s.
    pub angle_crossover_s: f64,
    /// Time constant of the low-pass on the torsion-bar torque, s.
    pub torque_filter_s: f64,
    /// The lateral-acceleration observer ([`crate::lateral_observer`]). A calibration without this
    /// table runs without it (a_y read as measured).
    #[cfg_attr(feature = "serde", serde(default))]
    pub lateral_observer: LateralObserverCalibration,
}

impl Default for EstimateCalibration {
    /// The angle and torque estimates' defaults, the observer off (see
    /// [`crate::calibration::Calibration::for_vehicle`] for the vehicle's observer).
    fn default() -> Self {
        Self {
            angle_crossover_s: 0.05,
            torque_filter_s: 0.001,
            lateral_observer: LateralObserverCalibration::default(),
        }
    }
}

impl EstimateCalibration {
    /// The defaults with the observer of the vehicle `p`.
    pub fn for_vehicle(p: &crate::vehicle::VehicleParameters) -> Self {
        Self {
            lateral_observer: LateralObserverCalibration::for_vehicle(p),
            ..Self::default()
        }
    }

    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        check_fields!(f, self, non_negative: angle_crossover_s, torque_filter_s);
        self.lateral_observer.validate(section)
    }
}

/// Low-pass coefficients of the estimates at the controller period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimateCoefficients {
    /// Of the angle correction.
    pub angle: f64,
    /// Of the torque low-pass.
    pub torque: f64,
    /// The observer's steady-state gains over speed.
    pub observer_gains: ObserverGains,
}

impl EstimateCoefficients {
    /// The coefficients of `cal` at period `dt_s`.
    pub fn new(cal: &EstimateCalibration, dt_s: f64) -> Self {
        Self {
            angle: lowpass_coefficient(cal.angle_crossover_s, dt_s),
            torque: lowpass_coefficient(cal.torque_filter_s, dt_s),
            observer_gains: ObserverGains::new(&cal.lateral_observer, dt_s),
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
    /// Angle estimate, rad.
    pub angle_rad: f64,
    /// Previous measured rate, rad/s.
    pub last_rate_radps: f64,
    /// Torque estimate, Nm.
    pub torque_nm: f64,
    /// The lateral-acceleration observer.
    pub observer: LateralObserverState,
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
    /// Starts at the measurements, every filter in its steady state; the observer in the linear
    /// model's steady turn at the column angle (see [`LateralObserverState::new`]).
    pub fn new(cal: &EstimateCalibration, vehicle: &VehicleCalibration, m: &Measured) -> Self {
        Self {
            angle_rad: m.angle_rad,
            last_rate_radps: m.rate_radps,
            torque_nm: m.torque_nm,
            observer: LateralObserverState::new(
                &cal.lateral_observer,
                vehicle.steering_ratio,
                column_angle(vehicle, m.angle_rad, m.torque_nm),
                m.speed_mps,
            ),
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
        let lateral_accel_mps2 = if cal.lateral_observer.enabled {
            // The road wheels follow the column, not the steering wheel: the column angle keeps the
            // steering-wheel mode out of the prediction, as it is kept out of the position loop.
            self.observer.update(
                &cal.lateral_observer,
                &k.observer_gains,
                vehicle.steering_ratio,
                column_angle(vehicle, self.angle_rad, self.torque_nm),
                m.speed_mps,
                m.lateral_accel_mps2,
                m.yaw_rate_radps,
                dt_s,
            )
        } else {
            m.lateral_accel_mps2
        };
        Estimates {
            lateral_accel_mps2,
            angle_rad: self.angle_rad,
            torque_nm: self.torque_nm,
        }
    }
}

/// The column angle: the steering-wheel angle less the torsion bar's twist, rad.
fn column_angle(vehicle: &VehicleCalibration, angle_rad: f64, torque_nm: f64) -> f64 {
    angle_rad - torque_nm / vehicle.torsion_bar_stiffness_nm_per_rad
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
