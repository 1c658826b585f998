//! The compiled, validated, immutable configuration that [`crate::step`] runs: the calibration plus
//! the controller period and the filter coefficients derived from it. Built only by
//! [`ControllerConfig::new`], which validates, so holding one proves the calibration passed.

use crate::calibration::Calibration;
use crate::error::CalibrationError;
use crate::filters::lowpass_coefficient;

/// Validated calibration compiled for one controller period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerConfig {
    calibration: Calibration,
    dt_s: f64,
    pub(crate) accel_coefficient: f64,
    pub(crate) rtc_coefficients: crate::return_to_center::ReturnToCenterCoefficients,
    pub(crate) vehicle_coefficients: crate::vehicle_loop::VehicleLoopCoefficients,
    pub(crate) blend_rate_per_step: f64,
    pub(crate) transient_damping_coefficient: f64,
    pub(crate) twist_rate_coefficient: f64,
    /// Whether any speed has a share of damping across the torsion bar.
    pub(crate) twist_damping_on: bool,
    pub(crate) recovery_steps: u32,
    /// Factor by which the grip-limit handover's bumpless-transfer offset decays per step.
    pub(crate) transfer_decay_per_step: f64,
    pub(crate) estimate_coefficients: crate::estimate::EstimateCoefficients,
}

impl ControllerConfig {
    /// Validates `calibration`, then compiles it for a fixed controller period `dt_s` (1 ms on the
    /// ECU).
    pub fn new(calibration: &Calibration, dt_s: f64) -> Result<Self, CalibrationError> {
        if !dt_s.is_finite() || dt_s <= 0.0 || dt_s > 0.1 {
            return Err(CalibrationError::TimeStep);
        }
        calibration.validate()?;
        Ok(Self::from_validated(*calibration, dt_s))
    }

    fn from_validated(calibration: Calibration, dt_s: f64) -> Self {
        let c = &calibration;
        let recovery = libm::ceil(c.input_limits.recovery_time_s / dt_s);
        Self {
            calibration,
            dt_s,
            accel_coefficient: lowpass_coefficient(c.hysteresis.acceleration_filter_s, dt_s),
            rtc_coefficients: crate::return_to_center::ReturnToCenterCoefficients {
                torque: lowpass_coefficient(c.return_to_center.torque_filter_s, dt_s),
                activation: lowpass_coefficient(c.return_to_center.activation_smoothing_s, dt_s),
            },
            vehicle_coefficients: crate::vehicle_loop::VehicleLoopCoefficients::new(
                &c.vehicle_loop,
                dt_s,
            ),
            estimate_coefficients: crate::estimate::EstimateCoefficients::new(&c.estimate, dt_s),
            blend_rate_per_step: dt_s / c.feel.blend_time_s,
            transient_damping_coefficient: lowpass_coefficient(
                1.0 / c.feel.virtual_transient_corner_radps,
                dt_s,
            ),
            twist_rate_coefficient: lowpass_coefficient(c.feel.virtual_twist_rate_filter_s, dt_s),
            twist_damping_on: c.feel.virtual_twist_damping_nm_s_per_rad > 0.0
                && c.feel.virtual_twist_share.iter().any(|s| *s > 0.0),
            transfer_decay_per_step: 1.0 - lowpass_coefficient(c.grip_limit.transfer_decay_s, dt_s),
            recovery_steps: if recovery < 1.0 {
                1
            } else if recovery > 1.0e9 {
                1_000_000_000
            } else {
                recovery as u32
            },
        }
    }

    /// The calibration this was compiled from.
    pub fn calibration(&self) -> &Calibration {
        &self.calibration
    }

    /// The controller period, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }
}
