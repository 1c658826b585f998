//! Steering-position closed loop (paper §3.3, Fig. 7, Table 2): nominal position = reference +
//! PID(reference - measured), with gains scheduled over speed, then the inverse steady-state steering
//! map to the assist torque.
//!
//! **The tracker seam.** The PID part sits behind [`PositionTracker`]; [`crate::step`] uses the
//! built-in [`PidTracker`], and [`crate::step_with_tracker`] takes any other tracker (the MPC of
//! `steerfeel-mpc`). A tracker returns a *nominal position* in rad, so its output passes through the
//! same inverse steering map, limiter and fault handling; it never commands torque directly.
//!
//! **Measured position.** The loop feeds back the column angle `y = theta_c` from the assist motor's
//! position sensor (`StepInput::column_angle_rad`), collocated with the motor, so the lightly damped steering-wheel-on-torsion-bar mode (about
//! 9.5 Hz hands off) does not sit inside the loop; feeding back `theta_sw` itself, or even its
//! low-frequency part, makes that mode unstable (see [`crate::tuning`]). The steady twist
//! `T_tb/k_tb` (0.4 deg per Nm) that this leaves between wheel and reference is closed out by the
//! vehicle-motion loop, which measures the result.
//!
//! **Inverse steady-state steering map.** Holding the column at `theta` takes the column torque
//! `T_hold(theta, v) = T_max tanh(k_hold theta / T_max)` (road stiffness at the column, saturating at
//! tire twist or aligning peak). The loop's total column torque is `T_hold(reference) + k_fb (nominal -
//! reference)` with `k_fb = max(k_hold, floor)`, which normalizes the plant gain to 1 so Table 2's
//! gains are dimensionless; the floor keeps authority at low speed, where the road gives almost no
//! stiffness. The driver already supplies the measured torsion-bar torque, so
//! `assist = total - (T_tb + tau_c dT_tb/dt)`, the lead `tau_c` making up for the motor lag.

use crate::error::CalibrationError;
use crate::filters::FilteredDerivative;
pub use crate::limiter::LimitDirection;
use crate::schedule::{CHASSIS_POINTS, CHASSIS_SPEEDS_MPS, SCHEDULE_POINTS, SCHEDULE_SPEEDS_MPS};
use crate::table::Located;
use crate::validate::{check_fields, Fields};
use crate::vehicle::VehicleParameters;

/// Steering-position loop (paper §3.3, Fig. 7, Table 2).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct PositionLoopCalibration {
    /// Speed breakpoints of the gain schedule, m/s.
    pub speed_breakpoints_mps: [f64; SCHEDULE_POINTS],
    /// Proportional gain (normalized plant), dimensionless.
    pub kp: [f64; SCHEDULE_POINTS],
    /// Derivative gain, s.
    pub kd_s: [f64; SCHEDULE_POINTS],
    /// Integral gain, 1/s.
    pub ki_per_s: [f64; SCHEDULE_POINTS],
    /// Derivative filter time constant, s.
    pub derivative_filter_s: f64,
    /// Limit of the integral term, rad.
    pub integrator_limit_rad: f64,
    /// Lead of the torsion-bar torque cancellation `T_tb + tau_c dT_tb/dt`, s. It makes up for the
    /// motor lag and the sample hold, which otherwise leave a residual coupling that destabilizes
    /// the hands-off steering-wheel mode (see [`crate::tuning`]).
    pub torque_cancellation_lead_s: f64,
    /// Speed breakpoints of the inverse steering map, m/s.
    pub hold_speed_breakpoints_mps: [f64; CHASSIS_POINTS],
    /// Inverse steady-state steering map: column torque per angle to hold, Nm/rad.
    pub hold_stiffness_nm_per_rad: [f64; CHASSIS_POINTS],
    /// Level at which the hold torque saturates (tire twist or aligning peak), Nm.
    pub hold_torque_max_nm: [f64; CHASSIS_POINTS],
    /// Floor of the stiffness that scales the feedback, Nm/rad, so the loop keeps authority where
    /// the road gives almost no stiffness (low speed).
    pub stiffness_floor_nm_per_rad: f64,
    /// Largest rate of the position reference outside return-to-center, rad/s.
    pub reference_rate_limit_radps: f64,
    /// Largest acceleration of the position reference, rad/s^2. With the rate limit it shapes the
    /// reference into what the column can follow without saturating the assist (the derivative
    /// term acts on the error, so a reference kink would otherwise ask for a torque spike).
    pub reference_accel_limit_radps2: f64,
}

/// Table 2 of the paper: P over 0..140 km/h.
pub const TABLE2_KP: [f64; SCHEDULE_POINTS] = [9.10, 8.52, 8.21, 6.37, 4.23, 2.78, 2.02, 1.69];
/// Table 2 of the paper: D over 0..140 km/h, s.
pub const TABLE2_KD_S: [f64; SCHEDULE_POINTS] = [0.12, 0.23, 0.56, 0.68, 0.87, 0.86, 0.84, 0.73];

/// Default P schedule: Table 2, except at standstill (see [`DEFAULT_KD_S`]; D also differs at
/// 20 km/h).
pub const DEFAULT_KP: [f64; SCHEDULE_POINTS] = [1.44, 8.52, 8.21, 6.37, 4.23, 2.78, 2.02, 1.69];
/// Default D schedule, s: Table 2, except at standstill and 20 km/h.
/// - Standstill: on the plant contract's steering, Table 2's point (P 9.10, D 0.12) has a phase
///   margin of only about 30 deg, because the tire twist makes the column a lightly damped 2.5 Hz
///   resonator; the default there is the [`crate::tuning::design_gains`] point for 160 rad/s (the
///   bandwidth Table 2 has at 100-140 km/h).
/// - 20 km/h: D 1.0 s instead of 0.23 s. Table 2's point has the lowest D-to-P ratio of the
///   schedule; with the wheel held stiffly (the steering robot) the loop measured by sine
///   injection then has 3.6 dB and 25 deg at a 2 Hz hold mode (docs/loop-margins.md). 1.0 s has
///   the largest worst-case phase margin of a sweep of 0.6-1.1 s (every style, hands off, firm
///   and robot, 5-35 km/h: 30, 37, 38, 43, 46 and 46 deg); more D loses phase at 40 Hz.
pub const DEFAULT_KD_S: [f64; SCHEDULE_POINTS] = [0.65, 1.0, 0.56, 0.68, 0.87, 0.86, 0.84, 0.73];

impl PositionLoopCalibration {
    /// Table 2's schedule (with the standstill point of [`DEFAULT_KP`]) and the inverse steering
    /// map computed from the vehicle: standstill hold from tire twist and jacking, saturating at the
    /// twist limit; rolling, the steady aligning and jacking stiffness, saturating at the aligning
    /// peak.
    pub fn for_vehicle(p: &VehicleParameters) -> Self {
        let mut hold = [0.0; CHASSIS_POINTS];
        let mut hold_max = [0.0; CHASSIS_POINTS];
        for (k, v) in CHASSIS_SPEEDS_MPS.iter().enumerate() {
            if *v <= 0.0 {
                hold[k] = p.standstill_column_stiffness_nm_per_rad();
                hold_max[k] = p.twist_saturation_column_nm();
            } else {
                hold[k] = p.rolling_column_stiffness_nm_per_rad(*v);
                hold_max[k] = p.aligning_peak_column_nm();
            }
        }
        Self {
            speed_breakpoints_mps: SCHEDULE_SPEEDS_MPS,
            kp: DEFAULT_KP,
            kd_s: DEFAULT_KD_S,
            // The paper's I is 0; a small Ki removes drift from plant-model mismatch.
            ki_per_s: [1.0; SCHEDULE_POINTS],
            derivative_filter_s: 0.0015,
            integrator_limit_rad: 0.2,
            torque_cancellation_lead_s: 0.0025,
            hold_speed_breakpoints_mps: CHASSIS_SPEEDS_MPS,
            hold_stiffness_nm_per_rad: hold,
            hold_torque_max_nm: hold_max,
            stiffness_floor_nm_per_rad: 10.0,
            reference_rate_limit_radps: 10.0,
            reference_accel_limit_radps2: 200.0,
        }
    }

    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        check_fields!(f, self,
            breakpoints: speed_breakpoints_mps;
            non_negative: kp, kd_s, ki_per_s;
            positive: derivative_filter_s;
            non_negative: integrator_limit_rad;
        );
        f.in_range(
            "torque_cancellation_lead_s",
            &self.torque_cancellation_lead_s,
            0.0,
            0.1,
        )?;
        check_fields!(f, self,
            breakpoints: hold_speed_breakpoints_mps;
            non_negative: hold_stiffness_nm_per_rad;
            positive: hold_torque_max_nm, stiffness_floor_nm_per_rad, reference_rate_limit_radps,
                reference_accel_limit_radps2;
        );
        Ok(())
    }
}

/// What a tracker gets each step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerInput {
    /// Position reference, rad.
    pub reference_rad: f64,
    /// Rate of the reference, rad/s.
    pub reference_rate_radps: f64,
    /// Measured position `y`, rad.
    pub measured_rad: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Controller period, s.
    pub dt_s: f64,
    /// Whether the output was limited last step, and which way.
    pub limited: LimitDirection,
    /// Stiffness that maps the tracker's correction to torque, Nm/rad (k_fb).
    pub feedback_stiffness_nm_per_rad: f64,
    /// Steady hold torque of the reference, `T_hold(reference)` (the inverse steering map), Nm.
    pub hold_torque_nm: f64,
    /// What the driver already supplies, `T_tb + tau_c dT_tb/dt`, Nm.
    pub cancellation_torque_nm: f64,
    /// Measured steering-wheel angle, rad.
    pub steering_wheel_angle_rad: f64,
    /// Measured steering-wheel rate, rad/s.
    pub steering_wheel_rate_radps: f64,
    /// Measured torsion-bar torque, Nm.
    pub torsion_bar_torque_nm: f64,
    /// The assist torque the limiter put out last step, Nm.
    pub last_assist_nm: f64,
}

impl TrackerInput {
    /// The assist command a nominal position stands for:
    /// `T_hold(reference) + k_fb (nominal - reference) - (T_tb + tau_c dT_tb/dt)`, Nm.
    pub fn assist_command_nm(&self, nominal_position_rad: f64) -> f64 {
        self.hold_torque_nm
            + self.feedback_stiffness_nm_per_rad * (nominal_position_rad - self.reference_rad)
            - self.cancellation_torque_nm
    }

    /// The nominal position that stands for the assist command `assist_nm`, the inverse of
    /// [`TrackerInput::assist_command_nm`], rad: how a tracker that computes torque (the MPC)
    /// reports through this seam.
    pub fn nominal_position_for(&self, assist_nm: f64) -> f64 {
        self.reference_rad
            + (assist_nm + self.cancellation_torque_nm - self.hold_torque_nm)
                / self.feedback_stiffness_nm_per_rad
    }
}

/// What a tracker returns: a nominal position and, for logging, its parts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackerOutput {
    /// Nominal position = ff + p + i + d, rad.
    pub nominal_position_rad: f64,
    /// Feedthrough (the reference), rad.
    pub ff_rad: f64,
    /// Proportional term, rad.
    pub p_rad: f64,
    /// Integral term, rad.
    pub i_rad: f64,
    /// Derivative term, rad.
    pub d_rad: f64,
}

/// The replaceable position-tracking law. Implementations must return a finite output for finite
/// input; the controller treats a non-finite output as a fault. Whatever the tracker, its nominal
/// position becomes the assist command through [`TrackerInput::assist_command_nm`], and the
/// controller's authority ramp, limiter and fault handling act on that command.
pub trait PositionTracker {
    /// One period: the nominal position for the inverse steering map.
    fn track(&mut self, input: &TrackerInput) -> TrackerOutput;
    /// Restart from a measured position with no memory (after a fault).
    fn reset(&mut self, measured_rad: f64);
}

/// Table-2 PID with direct feedthrough, filtered derivative and conditional-integration anti-windup.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidTracker {
    /// Gain schedule and filters.
    pub calibration: PositionLoopCalibration,
    /// Low-pass coefficient of the derivative filter.
    pub derivative_coefficient: f64,
    /// Integral term, rad.
    pub integral_rad: f64,
    /// Error differentiator.
    pub derivative: FilteredDerivative,
    /// No step since the last reset: the differentiator starts from the first error.
    pub fresh: bool,
}

/// Scheduled gains at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    /// Proportional, dimensionless.
    pub kp: f64,
    /// Integral, 1/s.
    pub ki_per_s: f64,
    /// Derivative, s.
    pub kd_s: f64,
}

/// The gains of `cal`'s schedule at `speed_mps`.
pub fn scheduled_gains(cal: &PositionLoopCalibration, speed_mps: f64) -> PidGains {
    let at = Located::new(&cal.speed_breakpoints_mps, libm::fabs(speed_mps));
    PidGains {
        kp: at.interp(&cal.kp),
        ki_per_s: at.interp(&cal.ki_per_s),
        kd_s: at.interp(&cal.kd_s),
    }
}

impl PidTracker {
    /// A fresh tracker for `calibration` at period `dt_s`.
    pub fn new(calibration: PositionLoopCalibration, dt_s: f64) -> Self {
        Self {
            calibration,
            derivative_coefficient: crate::filters::lowpass_coefficient(
                calibration.derivative_filter_s,
                dt_s,
            ),
            integral_rad: 0.0,
            derivative: FilteredDerivative::new(0.0),
            fresh: true,
        }
    }
}

impl PositionTracker for PidTracker {
    fn track(&mut self, input: &TrackerInput) -> TrackerOutput {
        let g = scheduled_gains(&self.calibration, input.speed_mps);
        let error = input.reference_rad - input.measured_rad;
        if self.fresh {
            self.derivative = FilteredDerivative::new(error);
            self.fresh = false;
        }
        // Conditional integration: do not integrate further into a limit that is already clipping.
        let into_limit = match input.limited {
            LimitDirection::Upper => error > 0.0,
            LimitDirection::Lower => error < 0.0,
            LimitDirection::None => false,
        };
        if !into_limit {
            self.integral_rad += g.ki_per_s * error * input.dt_s;
        }
        let lim = self.calibration.integrator_limit_rad;
        self.integral_rad = self.integral_rad.clamp(-lim, lim);
        let d = g.kd_s
            * self
                .derivative
                .update(error, self.derivative_coefficient, input.dt_s);
        let p = g.kp * error;
        TrackerOutput {
            nominal_position_rad: input.reference_rad + p + self.integral_rad + d,
            ff_rad: input.reference_rad,
            p_rad: p,
            i_rad: self.integral_rad,
            d_rad: d,
        }
    }

    fn reset(&mut self, measured_rad: f64) {
        let _ = measured_rad;
        self.integral_rad = 0.0;
        self.fresh = true;
    }
}

/// Hold stiffness k_hold(v), Nm/rad, and its saturation T_max(v), Nm.
pub fn hold_parameters(cal: &PositionLoopCalibration, speed_mps: f64) -> (f64, f64) {
    let at = Located::new(&cal.hold_speed_breakpoints_mps, libm::fabs(speed_mps));
    (
        at.interp(&cal.hold_stiffness_nm_per_rad),
        at.interp(&cal.hold_torque_max_nm),
    )
}

/// Feedback stiffness k_fb = max(k_hold, floor), Nm/rad.
pub fn feedback_stiffness(cal: &PositionLoopCalibration, speed_mps: f64) -> f64 {
    hold_parameters(cal, speed_mps)
        .0
        .max(cal.stiffness_floor_nm_per_rad)
}

/// Column torque to hold `angle_rad` in steady state, Nm (the inverse steady-state steering map).
pub fn hold_torque(cal: &PositionLoopCalibration, angle_rad: f64, speed_mps: f64) -> f64 {
    let (k, t_max) = hold_parameters(cal, speed_mps);
    t_max * libm::tanh(k * angle_rad / t_max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Calibration;

    fn input(reference: f64, measured: f64) -> TrackerInput {
        TrackerInput {
            reference_rad: reference,
            reference_rate_radps: 0.0,
            measured_rad: measured,
            speed_mps: 100.0 / 3.6,
            dt_s: 0.001,
            limited: LimitDirection::None,
            feedback_stiffness_nm_per_rad: 30.0,
            hold_torque_nm: 1.0,
            cancellation_torque_nm: 0.5,
            steering_wheel_angle_rad: measured,
            steering_wheel_rate_radps: 0.0,
            torsion_bar_torque_nm: 0.5,
            last_assist_nm: 0.0,
        }
    }

    #[test]
    fn table2_schedule_is_the_default() {
        let c = Calibration::default().position_loop;
        let g = scheduled_gains(&c, 100.0 / 3.6);
        assert!((g.kp - 2.78).abs() < 1e-12 && (g.kd_s - 0.86).abs() < 1e-12);
        let g = scheduled_gains(&c, 50.0 / 3.6);
        assert!((g.kp - 0.5 * (8.21 + 6.37)).abs() < 1e-9);
    }

    #[test]
    fn proportional_and_feedthrough_terms() {
        let c = Calibration::default().position_loop;
        let mut t = PidTracker::new(c, 0.001);
        let o = t.track(&input(0.2, 0.1));
        assert!((o.p_rad - 2.78 * 0.1).abs() < 1e-12);
        assert_eq!(o.ff_rad, 0.2);
        assert!((o.nominal_position_rad - (o.ff_rad + o.p_rad + o.i_rad + o.d_rad)).abs() < 1e-15);
    }

    #[test]
    fn torque_and_nominal_position_convert_both_ways() {
        let i = input(0.2, 0.1);
        let u = i.assist_command_nm(0.25);
        assert!((u - (1.0 + 30.0 * 0.05 - 0.5)).abs() < 1e-12);
        assert!((i.nominal_position_for(u) - 0.25).abs() < 1e-12);
    }

    #[test]
    fn integrator_freezes_into_a_clipping_limit_and_is_bounded() {
        let c = Calibration::default().position_loop;
        let mut t = PidTracker::new(c, 0.001);
        let mut i = input(0.2, 0.1);
        i.limited = LimitDirection::Upper;
        for _ in 0..1000 {
            t.track(&i);
        }
        assert_eq!(t.integral_rad, 0.0);
        i.limited = LimitDirection::None;
        for _ in 0..100_000 {
            t.track(&i);
        }
        assert_eq!(t.integral_rad, c.integrator_limit_rad);
    }

    #[test]
    fn hold_torque_is_linear_then_saturates() {
        let c = Calibration::default().position_loop;
        let (k, tmax) = hold_parameters(&c, 0.0);
        let small = hold_torque(&c, 1e-3, 0.0);
        assert!((small / 1e-3 - k).abs() / k < 1e-3);
        assert!(hold_torque(&c, 50.0, 0.0) <= tmax + 1e-12);
        assert_eq!(feedback_stiffness(&c, 4.0), c.stiffness_floor_nm_per_rad);
    }
}
