//! Vehicle-motion closed loop (paper §3.2, Fig. 6): nominal intensity = target + PID(target -
//! actual), with direct feedthrough of the target (internal-model style), then the inverse
//! steady-state chassis map (a calibratable table over speed) to the target steering-wheel angle.
//!
//! Anti-windup on a saturating road: the tire is judged *grip-limited* when the actual intensity
//! falls short of what the current wheel angle gives in the linear range (`grip ratio` below
//! `grip_ratio_saturated`). Then no extra angle would buy more lateral acceleration, so the
//! integrator freezes and leaks toward zero, and the whole correction fades out, leaving the pure
//! feedthrough. The integrator also freezes while return-to-center owns the reference or the
//! downstream position loop is limited.

use crate::error::CalibrationError;
use crate::filters::{lowpass_coefficient, FilteredDerivative};
use crate::intensity::{steady_state_intensity_per_angle, IntensityCalibration};
use crate::schedule::{CHASSIS_POINTS, CHASSIS_SPEEDS_MPS, SCHEDULE_POINTS, SCHEDULE_SPEEDS_MPS};
use crate::table::interp1;
use crate::table::smoothstep;
use crate::validate::{check_fields, Fields};
use crate::vehicle::VehicleCalibration;

/// Default `kp_speed_share`: a quarter of `kp` (0.375) up to 20 km/h, all of it from 40 km/h. At
/// 20 km/h the steering robot's hold under a 1.5x relaxation length keeps 6 dB / 45 deg with 0.375
/// (55.6 deg); a third (0.5), the default until return-to-center stopped holding a wheel within
/// 1 deg of center, left 44.4 deg (docs/loop-margins.md).
pub const DEFAULT_KP_SPEED_SHARE: [f64; SCHEDULE_POINTS] =
    [0.25, 0.25, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];

#[cfg(feature = "serde")]
fn all_of_kp() -> [f64; SCHEDULE_POINTS] {
    [1.0; SCHEDULE_POINTS]
}

/// Vehicle-motion loop (paper §3.2, Fig. 6).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct VehicleLoopCalibration {
    /// Proportional gain, dimensionless (intensity per intensity), before `kp_speed_share`.
    pub kp: f64,
    /// Over Table 2's speeds ([`SCHEDULE_SPEEDS_MPS`], 0, 20, ..., 140 km/h; linear between,
    /// held beyond), the share of `kp` used at each speed (all ones, `kp` everywhere, when a file
    /// leaves it out). The loop closes through the tires' relaxation lag `sigma / u`, which grows
    /// as the speed falls (0.09 s at 20 km/h for a 0.5 m relaxation length, 0.03 s at 60 km/h),
    /// and at 20 km/h with a stiff hold on the wheel it is where the margins are thinnest
    /// (docs/loop-margins.md, "The vehicle loop's gain at 20 km/h").
    #[cfg_attr(feature = "serde", serde(default = "all_of_kp"))]
    pub kp_speed_share: [f64; SCHEDULE_POINTS],
    /// Integral gain, 1/s.
    pub ki_per_s: f64,
    /// Derivative gain, s.
    pub kd_s: f64,
    /// Derivative filter time constant, s.
    pub derivative_filter_s: f64,
    /// Limit of the integral term, m/s^2.
    pub integrator_limit_mps2: f64,
    /// Limit of the whole PID correction, m/s^2.
    pub correction_limit_mps2: f64,
    /// Grip ratio (actual / linear-predicted intensity) below which the tire counts as saturated.
    pub grip_ratio_saturated: f64,
    /// Grip ratio above which the tire counts as fully gripping.
    pub grip_ratio_gripping: f64,
    /// Predicted intensity below which the grip check is not trusted, m/s^2; it is fully trusted
    /// from twice this level.
    pub grip_check_min_mps2: f64,
    /// Lag of the linear-range prediction the grip check compares with, s (about the chassis'
    /// lateral-acceleration response time).
    pub grip_prediction_lag_s: f64,
    /// Time constant of the grip factor's low-pass, s: the sum of its two equal first-order
    /// stages (two, so the factor's rate is continuous where the bus's lateral acceleration steps
    /// at each frame; the correction it scales then never steps in rate, and neither does the
    /// position reference nor the position loop's derivative term).
    pub grip_filter_s: f64,
    /// Time constant with which a frozen integrator leaks to zero, s.
    pub integrator_leak_s: f64,
    /// Speed breakpoints of the inverse chassis map, m/s.
    pub chassis_speed_breakpoints_mps: [f64; CHASSIS_POINTS],
    /// Inverse steady-state chassis map: steering-wheel angle per intensity, rad per m/s^2.
    pub angle_per_intensity_rad_per_mps2: [f64; CHASSIS_POINTS],
}

impl VehicleLoopCalibration {
    /// The loop's defaults, with the inverse chassis map computed from the vehicle constants and
    /// the intensity definition.
    pub fn for_vehicle(vehicle: &VehicleCalibration, intensity: &IntensityCalibration) -> Self {
        let mut angle_per_intensity = [0.0; CHASSIS_POINTS];
        for (k, v) in CHASSIS_SPEEDS_MPS.iter().enumerate() {
            angle_per_intensity[k] = 1.0 / steady_state_intensity_per_angle(vehicle, intensity, *v);
        }
        Self {
            kp: 1.5,
            kp_speed_share: DEFAULT_KP_SPEED_SHARE,
            ki_per_s: 1.5,
            kd_s: 0.0,
            derivative_filter_s: 0.02,
            integrator_limit_mps2: 2.0,
            correction_limit_mps2: 3.0,
            grip_ratio_saturated: 0.7,
            grip_ratio_gripping: 0.9,
            grip_check_min_mps2: 1.0,
            grip_prediction_lag_s: 0.15,
            grip_filter_s: 0.1,
            integrator_leak_s: 0.5,
            chassis_speed_breakpoints_mps: CHASSIS_SPEEDS_MPS,
            angle_per_intensity_rad_per_mps2: angle_per_intensity,
        }
    }

    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        check_fields!(f, self,
            non_negative: kp, kp_speed_share, ki_per_s, kd_s;
            positive: derivative_filter_s;
            non_negative: integrator_limit_mps2, correction_limit_mps2;
        );
        f.in_range("grip_ratio_saturated", &self.grip_ratio_saturated, 0.0, 1.0)?;
        f.in_range("grip_ratio_gripping", &self.grip_ratio_gripping, 0.0, 1.0)?;
        if self.grip_ratio_gripping <= self.grip_ratio_saturated {
            return Err(f.out_of_range("grip_ratio_gripping"));
        }
        check_fields!(f, self,
            positive: grip_check_min_mps2;
            non_negative: grip_prediction_lag_s, grip_filter_s;
            positive: integrator_leak_s;
            breakpoints: chassis_speed_breakpoints_mps;
            positive: angle_per_intensity_rad_per_mps2;
        );
        Ok(())
    }
}

/// Width of the smooth step from "asks for less angle" to "asks for more", in `error x
/// predicted`, (m/s^2)^2: 0.2 m/s^2 of error at 0.25 m/s^2 of prediction.
const ASKS_MORE_BAND_MPS2_SQ: f64 = 0.05;

/// Grip factor below which the integrator no longer integrates.
const GRIP_TO_INTEGRATE: f64 = 0.99;

/// Vehicle-loop state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VehicleLoopState {
    /// Integral term, m/s^2.
    pub integral_mps2: f64,
    /// Error differentiator.
    pub derivative: FilteredDerivative,
    /// The differentiator has seen an error since the last reset.
    pub started: bool,
    /// Linear-range intensity predicted from the steering-wheel angle, lagged like the chassis
    /// responds, m/s^2.
    pub predicted_mps2: f64,
    /// Grip factor after the first stage of its low-pass, 0..1.
    pub grip_stage: f64,
    /// Grip factor after its low-pass, 0..1.
    pub grip_factor: f64,
}

/// One step's vehicle-loop signals.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VehicleLoopOutput {
    /// Nominal intensity after the PID, m/s^2.
    pub nominal_intensity_mps2: f64,
    /// Target steering-wheel angle from the inverse chassis map, rad.
    pub target_angle_rad: f64,
    /// Feedthrough term (= target), m/s^2.
    pub ff_mps2: f64,
    /// Proportional term, m/s^2.
    pub p_mps2: f64,
    /// Integral term, m/s^2.
    pub i_mps2: f64,
    /// Derivative term, m/s^2.
    pub d_mps2: f64,
    /// Grip factor 0..1 (0 = tire saturated, correction faded out).
    pub grip_factor: f64,
    /// The inverse chassis map's gain at this speed, rad per m/s^2 ([`angle_per_intensity`]).
    pub angle_per_intensity_rad_per_mps2: f64,
}

/// Inverse steady-state chassis map at `speed_mps`: steering-wheel angle per intensity, rad per m/s^2.
pub fn angle_per_intensity(cal: &VehicleLoopCalibration, speed_mps: f64) -> f64 {
    interp1(
        &cal.chassis_speed_breakpoints_mps,
        &cal.angle_per_intensity_rad_per_mps2,
        libm::fabs(speed_mps),
    )
}

/// The proportional gain at `speed_mps`: `kp` times `kp_speed_share` at that speed.
pub fn proportional_gain(cal: &VehicleLoopCalibration, speed_mps: f64) -> f64 {
    cal.kp
        * interp1(
            &SCHEDULE_SPEEDS_MPS,
            &cal.kp_speed_share,
            libm::fabs(speed_mps),
        )
}

/// Inputs of one vehicle-loop step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleLoopInput {
    /// Target intensity, m/s^2.
    pub target_mps2: f64,
    /// Actual intensity, m/s^2.
    pub actual_mps2: f64,
    /// Actual intensity from the measured lateral acceleration as it arrives, m/s^2: the grip
    /// check reads it, because the estimate in `actual_mps2` leans on the linear model between
    /// corrections and so would see a saturating tire late.
    pub measured_mps2: f64,
    /// Measured steering-wheel angle, rad.
    pub steering_wheel_angle_rad: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// The inverse chassis map's gain at `speed_mps`, rad per m/s^2 ([`angle_per_intensity`];
    /// the controller looks it up once per step for this loop and the virtual wheel).
    pub angle_per_intensity_rad_per_mps2: f64,
    /// Freeze the integrator this step (return-to-center active, downstream limited).
    pub freeze_integrator: bool,
    /// Share of the measured lateral acceleration in the intensity, 0..1 (see
    /// [`crate::intensity::measured_weight`]). The correction is scaled by it: where the intensity
    /// is the kinematic equivalent of the angle (parking), the inverse chassis map is exact and a
    /// feedback on it would only fight the driver's hand.
    pub measured_weight: f64,
    /// Weight of the proportional and derivative correction, 0..1: the controller passes one
    /// minus the grip-limit handover's weight ([`crate::grip_limit`]), so while the output is
    /// handed over and the wheel moves freely the correction does not wind up against it.
    pub correction_weight: f64,
}

/// The loop's low-pass coefficients for one controller period, computed once per configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleLoopCoefficients {
    /// The derivative filter's.
    pub derivative: f64,
    /// The grip check's linear-range prediction lag.
    pub grip_prediction: f64,
    /// Each of the grip factor's two stages.
    pub grip_stage: f64,
}

impl VehicleLoopCoefficients {
    /// For `cal` at the controller period `dt_s`.
    pub fn new(cal: &VehicleLoopCalibration, dt_s: f64) -> Self {
        Self {
            derivative: lowpass_coefficient(cal.derivative_filter_s, dt_s),
            grip_prediction: lowpass_coefficient(cal.grip_prediction_lag_s, dt_s),
            grip_stage: lowpass_coefficient(0.5 * cal.grip_filter_s, dt_s),
        }
    }
}

/// One step, with the coefficients of [`VehicleLoopCoefficients::new`] for this `dt_s`.
pub fn update(
    cal: &VehicleLoopCalibration,
    state: &mut VehicleLoopState,
    input: &VehicleLoopInput,
    coefficients: &VehicleLoopCoefficients,
    dt_s: f64,
) -> VehicleLoopOutput {
    let gain = input.angle_per_intensity_rad_per_mps2;
    let error = input.measured_weight * (input.target_mps2 - input.actual_mps2);
    let steady_prediction = input.steering_wheel_angle_rad / gain;
    if !state.started {
        state.derivative = FilteredDerivative::new(error);
        state.predicted_mps2 = steady_prediction;
        state.grip_stage = 1.0;
        state.grip_factor = 1.0;
        state.started = true;
    }

    // Grip check: what the angle would give in the linear range, lagged by the chassis' own
    // response time so a transient (the yaw build-up) does not read as a saturated tire. The check
    // fades in between grip_check_min and twice that, and the factor itself is low-passed, so the
    // correction it scales never steps.
    state.predicted_mps2 +=
        coefficients.grip_prediction * (steady_prediction - state.predicted_mps2);
    let predicted = state.predicted_mps2;
    let trust = smoothstep(
        cal.grip_check_min_mps2,
        2.0 * cal.grip_check_min_mps2,
        libm::fabs(predicted),
    );
    let ratio_grip = if trust > 0.0 {
        let ratio = input.measured_mps2 / predicted; // negative = pointing the wrong way: saturated too
        smoothstep(cal.grip_ratio_saturated, cal.grip_ratio_gripping, ratio)
    } else {
        1.0
    };
    let instant_grip = 1.0 - trust * (1.0 - ratio_grip);
    let stage = coefficients.grip_stage;
    state.grip_stage += stage * (instant_grip - state.grip_stage);
    state.grip_factor += stage * (state.grip_stage - state.grip_factor);
    let grip_factor = state.grip_factor;
    // Only a correction that asks for *more* angle in the direction of the predicted force is
    // useless on a saturated tire; a correction back toward grip stays. The switch between the two
    // is a smooth step in `error x predicted`, so the correction never steps when the lagged
    // prediction or the error passes through zero while the grip factor is below one.
    let asks_more = smoothstep(0.0, ASKS_MORE_BAND_MPS2_SQ, error * predicted);
    let effective_grip = 1.0 - asks_more * (1.0 - grip_factor);

    // The integrator only integrates on a gripping tire, whichever way the error points: on a
    // saturated one neither more nor less angle changes the lateral acceleration at once (a
    // sliding car, or a wheel held by a robot), so integrating would only wind it up.
    if input.freeze_integrator || effective_grip < 1.0 || grip_factor < GRIP_TO_INTEGRATE {
        let leak = (1.0 - grip_factor.min(effective_grip)) * dt_s / cal.integrator_leak_s;
        state.integral_mps2 *= 1.0 - leak.min(1.0);
    } else {
        state.integral_mps2 += cal.ki_per_s * error * dt_s;
    }
    state.integral_mps2 = state
        .integral_mps2
        .clamp(-cal.integrator_limit_mps2, cal.integrator_limit_mps2);

    let d = cal.kd_s
        * state
            .derivative
            .update(error, coefficients.derivative, dt_s);
    let p = proportional_gain(cal, input.speed_mps) * error;
    let pd_weight = input.correction_weight * effective_grip;
    let correction = (pd_weight * (p + d) + state.integral_mps2)
        .clamp(-cal.correction_limit_mps2, cal.correction_limit_mps2);
    let nominal = input.target_mps2 + correction;
    VehicleLoopOutput {
        nominal_intensity_mps2: nominal,
        target_angle_rad: nominal * gain,
        ff_mps2: input.target_mps2,
        p_mps2: pd_weight * p,
        i_mps2: state.integral_mps2,
        d_mps2: pd_weight * d,
        grip_factor,
        angle_per_intensity_rad_per_mps2: gain,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Calibration;

    fn input(target: f64, actual: f64, angle: f64) -> VehicleLoopInput {
        VehicleLoopInput {
            target_mps2: target,
            actual_mps2: actual,
            measured_mps2: actual,
            steering_wheel_angle_rad: angle,
            speed_mps: 25.0,
            angle_per_intensity_rad_per_mps2: angle_per_intensity(
                &Calibration::default().vehicle_loop,
                25.0,
            ),
            freeze_integrator: false,
            measured_weight: 1.0,
            correction_weight: 1.0,
        }
    }

    #[test]
    fn the_proportional_gain_is_a_quarter_up_to_20_kph_and_all_from_40() {
        let c = Calibration::default().vehicle_loop;
        let kph = |v: f64| proportional_gain(&c, v / 3.6);
        assert!((kph(0.0) - c.kp / 4.0).abs() < 1e-12);
        assert!((kph(20.0) - c.kp / 4.0).abs() < 1e-12);
        assert!((kph(30.0) - 0.625 * c.kp).abs() < 1e-12);
        assert_eq!(kph(40.0), c.kp);
        assert_eq!(kph(60.0), c.kp);
        assert_eq!(kph(-60.0), c.kp);
        // A share of all ones is the unscheduled gain.
        let flat = VehicleLoopCalibration {
            kp_speed_share: [1.0; SCHEDULE_POINTS],
            ..c
        };
        assert_eq!(proportional_gain(&flat, 5.0), c.kp);
    }

    #[test]
    fn feedthrough_alone_when_tracking_is_perfect() {
        let c = Calibration::default().vehicle_loop;
        let mut s = VehicleLoopState::default();
        let g = angle_per_intensity(&c, 25.0);
        let o = update(
            &c,
            &mut s,
            &input(2.0, 2.0, 2.0 * g),
            &VehicleLoopCoefficients::new(&c, 0.001),
            0.001,
        );
        assert_eq!(o.nominal_intensity_mps2, 2.0);
        assert!((o.target_angle_rad - 2.0 * g).abs() < 1e-12);
    }

    #[test]
    fn integrator_corrects_a_model_error_when_gripping() {
        let c = Calibration::default().vehicle_loop;
        let mut s = VehicleLoopState::default();
        let g = angle_per_intensity(&c, 25.0);
        for _ in 0..1000 {
            update(
                &c,
                &mut s,
                &input(2.0, 1.9, 1.9 * g),
                &VehicleLoopCoefficients::new(&c, 0.001),
                0.001,
            );
        }
        // 1 s of 0.1 m/s^2 error at Ki = 1.5 /s.
        assert!((s.integral_mps2 - 0.15).abs() < 1e-6, "{}", s.integral_mps2);
    }

    #[test]
    fn saturated_tire_does_not_wind_up() {
        // mu = 0.3: actual stuck at 2.9 m/s^2 while the angle predicts 6 m/s^2.
        let c = Calibration::default().vehicle_loop;
        let mut s = VehicleLoopState::default();
        let g = angle_per_intensity(&c, 25.0);
        let mut o = VehicleLoopOutput::default();
        for _ in 0..10_000 {
            o = update(
                &c,
                &mut s,
                &input(6.0, 2.9, 6.0 * g),
                &VehicleLoopCoefficients::new(&c, 0.001),
                0.001,
            );
        }
        assert!(o.grip_factor < 1e-6, "{}", o.grip_factor);
        assert!(s.integral_mps2.abs() < 1e-6, "{}", s.integral_mps2);
        assert!((o.nominal_intensity_mps2 - 6.0).abs() < 1e-4);
    }
}
