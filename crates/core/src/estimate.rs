//! Estimates of the signals the controller reads, formed at the 1 kHz step rate from the raw
//! measurements (see crates/core/README.md, "Signal estimates").
//!
//! ```text
//! T_hat = T_hat + k_T (T_tb - T_hat)
//! a_hat = the lateral observer's a_y (crate::lateral_observer), or a_y itself when it is off
//! ```
//!
//! - **Torque.** A first-order low-pass of `torque_filter_s` on the torsion-bar torque that feeds
//!   the cancellation (and the derivative of its lead). 20 ms by default: hands off, the torsion
//!   bar's torque is the steering wheel's own mode (about 9.5 Hz), and cancelled unfiltered it is
//!   fed straight back to the motor (gain margin 1.6 dB at 20 km/h measured by sine injection;
//!   10.4-25.3 dB with it, docs/loop-margins.md). The driver's torque that the feel reads is
//!   not filtered here.
//! - **Lateral acceleration.** The single-track Kalman observer of [`crate::lateral_observer`],
//!   driven by the measured column angle and corrected by the chassis bus's a_y and yaw rate.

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
    /// Time constant of the low-pass on the torsion-bar torque the position loop cancels, s.
    pub torque_filter_s: f64,
    /// The lateral-acceleration observer ([`crate::lateral_observer`]). A calibration without this
    /// table runs without it (a_y read as measured).
    #[cfg_attr(feature = "serde", serde(default))]
    pub lateral_observer: LateralObserverCalibration,
}

impl Default for EstimateCalibration {
    /// The torque estimate's default, the observer off (see
    /// [`crate::calibration::Calibration::for_vehicle`] for the vehicle's observer).
    fn default() -> Self {
        Self {
            torque_filter_s: 0.02,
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
        check_fields!(f, self, non_negative: torque_filter_s);
        self.lateral_observer.validate(section)
    }
}

/// Low-pass coefficients of the estimates at the controller period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimateCoefficients {
    /// Of the torque low-pass.
    pub torque: f64,
    /// The observer's steady-state gains over speed.
    pub observer_gains: ObserverGains,
}

impl EstimateCoefficients {
    /// The coefficients of `cal` at period `dt_s`.
    pub fn new(cal: &EstimateCalibration, dt_s: f64) -> Self {
        Self {
            torque: lowpass_coefficient(cal.torque_filter_s, dt_s),
            observer_gains: ObserverGains::new(&cal.lateral_observer, dt_s),
        }
    }
}

/// The raw measurements an estimate step reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// Column angle (the motor's position sensor), rad.
    pub column_angle_rad: f64,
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
    /// Torsion-bar torque, Nm.
    pub torque_nm: f64,
}

impl EstimateState {
    /// Starts at the measurements, the torque filter in its steady state, the observer in the
    /// linear model's steady turn at the column angle (see [`LateralObserverState::new`]).
    pub fn new(cal: &EstimateCalibration, vehicle: &VehicleCalibration, m: &Measured) -> Self {
        Self {
            torque_nm: m.torque_nm,
            observer: LateralObserverState::new(
                &cal.lateral_observer,
                vehicle.steering_ratio,
                m.column_angle_rad,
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
        self.torque_nm += k.torque * (m.torque_nm - self.torque_nm);
        let lateral_accel_mps2 = if cal.lateral_observer.enabled {
            // The road wheels follow the column, not the steering wheel: the column angle keeps the
            // steering-wheel mode out of the prediction, as it is kept out of the position loop.
            self.observer.update(
                &cal.lateral_observer,
                &k.observer_gains,
                vehicle.steering_ratio,
                m.column_angle_rad,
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
            torque_nm: self.torque_nm,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.001;

    fn measured(a_y: f64) -> Measured {
        Measured {
            column_angle_rad: 0.0,
            torque_nm: 1.0,
            speed_mps: 27.0,
            lateral_accel_mps2: a_y,
            yaw_rate_radps: 0.0,
        }
    }

    #[test]
    fn without_the_observer_a_y_passes_exactly_and_the_torque_is_low_passed() {
        let cal = EstimateCalibration::default();
        let vehicle = crate::calibration::Calibration::default().vehicle;
        let k = EstimateCoefficients::new(&cal, DT);
        let mut s = EstimateState::new(&cal, &vehicle, &measured(0.0));
        let e = s.update(
            &cal,
            &vehicle,
            &k,
            &Measured {
                torque_nm: 2.0,
                ..measured(1.7)
            },
            DT,
        );
        assert_eq!(e.lateral_accel_mps2, 1.7);
        // One step of the low-pass: 1 - e^(-dt / tau) of the 1 Nm step.
        let expect = 1.0 + (1.0 - (-DT / cal.torque_filter_s).exp());
        assert!((e.torque_nm - expect).abs() < 1e-12, "{}", e.torque_nm);
    }
}
