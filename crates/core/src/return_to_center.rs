//! Return-to-center (paper §3.1, Fig. 4): when the driver releases the wheel or holds it without
//! torque, a target return velocity (from angle and speed) is integrated into a desired position
//! that moves toward center, and the steering-position loop tracks it; the torque this adds is the
//! return-to-center compensation torque. While the driver steers, or returns the wheel actively
//! (torque toward center), it is off.
//!
//! Switching is smooth: a ramp `p` in [0, 1] runs up in `engage_time_s` and down in
//! `disengage_time_s`, the activation `s` is `p` low-passed over `activation_smoothing_s`, and the
//! position reference is `theta_map + s (theta_rtc - theta_map)`. The low-pass makes `ds/dt`
//! continuous: a ramp that starts or turns around changes the reference's *rate* by
//! `(1/T) (theta_rtc - theta_map)` in one step otherwise, which the position loop's derivative turns
//! into a torque step (`crates/core/README.md`, the on-center limit cycle). The
//! desired position starts from wherever the reference is when the function engages, so engaging
//! never moves the reference in a step either. The decision uses the torsion-bar torque low-passed
//! over `torque_filter_s`; the torque is the estimated *hand* torque, so what only accelerates the
//! wheel's own inertia during a hands-off return does not read as the driver. The desired position
//! is never farther from center than the wheel, so a driver who returns the wheel lightly but faster
//! than the trajectory (a light map near zero torque) is never pulled back. A wheel held within
//! `engage_min_angle_rad` of center does not engage it (there is nothing to return); a wheel let go
//! does, at any angle.

use crate::error::CalibrationError;
use crate::schedule::{SCHEDULE_POINTS, SCHEDULE_SPEEDS_MPS};
use crate::table::Located;
use crate::validate::{check_fields, Fields};

/// Return-to-center (paper §3.1, Fig. 4).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ReturnToCenterCalibration {
    /// Speed breakpoints, m/s.
    pub speed_breakpoints_mps: [f64; SCHEDULE_POINTS],
    /// Return velocity per angle off center, 1/s.
    pub return_gain_per_s: [f64; SCHEDULE_POINTS],
    /// Largest return velocity, rad/s.
    pub max_return_rate_radps: [f64; SCHEDULE_POINTS],
    /// Smallest return velocity while off center, rad/s (so the last degrees do not crawl).
    pub min_return_rate_radps: [f64; SCHEDULE_POINTS],
    /// Deceleration with which the trajectory arrives at center, rad/s^2: its rate is at most
    /// `sqrt(2 a |theta|)`, so it reaches zero with the angle instead of stepping from the
    /// minimum rate to zero (a reference-rate step that the position loop's derivative turns into
    /// a torque step). 0 stops at once. (A calibration without it stops at once, as before.)
    #[cfg_attr(feature = "serde", serde(default))]
    pub arrival_decel_radps2: f64,
    /// Largest acceleration of the desired position while the wheel is held (not let go),
    /// rad/s^2: its rate never steps, even where a
    /// wheel that the driver swings back faster than the trajectory (the desired position follows
    /// it) reaches center, where the trajectory stops. Without it the desired position's rate fell
    /// from the wheel's (1-3 rad/s in a lane change) to zero in one step, and the position loop's
    /// derivative turned that into a 5-10 Nm kick against the driver. 0: no limit (a calibration
    /// without it behaves as before).
    #[cfg_attr(feature = "serde", serde(default))]
    pub desired_accel_limit_radps2: f64,
    /// |torsion-bar torque| below which the wheel counts as released or held, Nm.
    pub release_torque_nm: f64,
    /// How long the release condition must hold before the function engages, s (a torque that
    /// only passes through zero while the driver steers does not engage it).
    pub release_delay_s: f64,
    /// |steering-wheel rate| below which a wheel without torque counts as held, rad/s: a held
    /// wheel is nearly still (an on-center weave turns it at a few deg/s), while one that swings
    /// at rad/s under no torque is being swung by the driver (a lane change's steer-back passes
    /// center at 2-3 rad/s with under 0.4 Nm) or has been let go, which `let_go_accel_radps2`
    /// catches without the delay. 0: no limit (a calibration without it behaves as before).
    #[cfg_attr(feature = "serde", serde(default))]
    pub release_max_rate_radps: f64,
    /// Steering-wheel acceleration toward center, rad/s^2, above which a released wheel counts as
    /// let go (driven back by the aligning torque through the column, not held): then the function
    /// engages without the delay.
    pub let_go_accel_radps2: f64,
    /// |torsion-bar torque| above which the driver counts as steering, Nm.
    pub steer_torque_nm: f64,
    /// Torque toward center above which the driver counts as returning actively, Nm.
    pub active_return_torque_nm: f64,
    /// Time constant of the torque filter used for the decision, s.
    pub torque_filter_s: f64,
    /// Ramp time of the activation from 0 to 1, s.
    pub engage_time_s: f64,
    /// Ramp time of the activation from 1 to 0, s.
    pub disengage_time_s: f64,
    /// Time constant of the low-pass between the ramp and the activation, s.
    pub activation_smoothing_s: f64,
    /// Column angle off center within which a held wheel does not engage the function, rad. There
    /// it has nothing to return, and engaged it only held the wheel at center with the position
    /// loop's stiffness: a driver turning in from a held straight pushed against that hold until
    /// it had disengaged (2.7 Nm of the lane change's 7.3 Nm turn-in peak, crates/core/README.md,
    /// "Lane-change effort"). A wheel let go engages it at any angle, and once engaged it returns
    /// the wheel all the way to center. 0: everywhere (a calibration without it behaves as
    /// before).
    #[cfg_attr(feature = "serde", serde(default))]
    pub engage_min_angle_rad: f64,
}

impl Default for ReturnToCenterCalibration {
    /// No return at standstill (a parked car's wheel stays where it is left); brisk above.
    fn default() -> Self {
        Self {
            speed_breakpoints_mps: SCHEDULE_SPEEDS_MPS,
            return_gain_per_s: [0.0, 1.5, 1.8, 2.0, 2.0, 2.0, 2.0, 2.0],
            max_return_rate_radps: [0.0, 1.2, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5],
            min_return_rate_radps: [0.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1],
            // Assumed: from the 0.1 rad/s minimum rate it brakes over the last 1 mrad, in 20 ms.
            arrival_decel_radps2: 5.0,
            // Off by default: it matters with the twist damping only (crates/core/README.md,
            // "Damping across the torsion bar"), which is off by default; there 30 rad/s^2.
            desired_accel_limit_radps2: 0.0,
            release_torque_nm: 0.4,
            release_delay_s: 0.2,
            // Off by default, as `desired_accel_limit_radps2`; with the twist damping 1 rad/s.
            release_max_rate_radps: 0.0,
            // Between the ~130 rad/s^2 of a wheel let go at 20 deg, 100 km/h and the 20-40 rad/s^2
            // a light-handed path follower reaches in the lane change (crates/core/README.md).
            let_go_accel_radps2: 40.0,
            steer_torque_nm: 0.8,
            active_return_torque_nm: 0.4,
            torque_filter_s: 0.02,
            engage_time_s: 0.3,
            disengage_time_s: 0.3,
            // Assumed: a third of the ramp time, which bounds the activation's second derivative
            // at 2 / (0.3 s * 0.1 s) = 67 1/s^2.
            activation_smoothing_s: 0.1,
            // Assumed: ten times the angle sensor's 0.1 deg step, and the width of a driver's
            // corrections on a straight (within +-0.5 deg in the lane change's approach).
            engage_min_angle_rad: 1.0_f64.to_radians(),
        }
    }
}

impl ReturnToCenterCalibration {
    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        check_fields!(f, self,
            breakpoints: speed_breakpoints_mps;
            non_negative: return_gain_per_s, max_return_rate_radps, min_return_rate_radps,
                arrival_decel_radps2, desired_accel_limit_radps2, engage_min_angle_rad;
            positive: release_torque_nm;
            non_negative: release_delay_s, release_max_rate_radps;
            positive: let_go_accel_radps2;
            positive: steer_torque_nm;
        );
        if self.steer_torque_nm < self.release_torque_nm {
            return Err(f.out_of_range("steer_torque_nm"));
        }
        check_fields!(f, self,
            positive: active_return_torque_nm, torque_filter_s, engage_time_s, disengage_time_s,
                activation_smoothing_s;
        );
        Ok(())
    }
}

/// Return-to-center state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReturnToCenterState {
    /// Low-passed torsion-bar torque, Nm.
    pub torque_filtered_nm: f64,
    /// The linear ramp 0..1 the activation follows.
    pub ramp: f64,
    /// Activation 0..1: the ramp low-passed.
    pub activation: f64,
    /// Whether the decision logic currently wants the function on (hysteresis between the torque
    /// thresholds).
    pub wanted: bool,
    /// Desired steering-wheel position, rad.
    pub desired_angle_rad: f64,
    /// Its rate over the last step, rad/s.
    pub desired_rate_radps: f64,
    /// The position reference the last step was given, rad.
    pub last_reference_rad: f64,
    /// Whether the function engaged on a wheel let go (`let_go_accel_radps2`), until the driver
    /// steers again.
    pub let_go: bool,
    /// How long the release condition has held without interruption, s.
    pub released_for_s: f64,
}

/// One step's return-to-center signals.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReturnToCenterOutput {
    /// Activation 0..1 (1 = the reference is the return trajectory).
    pub activation: f64,
    /// Desired position on the return trajectory, rad.
    pub desired_angle_rad: f64,
    /// Target return velocity, rad/s (toward center, so of opposite sign to the angle).
    pub target_rate_radps: f64,
}

/// Target return velocity at `angle_rad` and `speed_mps`, rad/s: `-sign(angle) clamp(k |angle|,
/// w_min, w_max)`, and zero on center.
pub fn target_return_rate(cal: &ReturnToCenterCalibration, angle_rad: f64, speed_mps: f64) -> f64 {
    let at = Located::new(&cal.speed_breakpoints_mps, libm::fabs(speed_mps));
    return_rate_at(cal, angle_rad, &at, at.interp(&cal.max_return_rate_radps))
}

/// [`target_return_rate`] with the speed already located and `w_max` looked up.
fn return_rate_at(
    cal: &ReturnToCenterCalibration,
    angle_rad: f64,
    at: &Located,
    w_max: f64,
) -> f64 {
    let k = at.interp(&cal.return_gain_per_s);
    let w_min = at.interp(&cal.min_return_rate_radps).min(w_max);
    let a = libm::fabs(angle_rad);
    if a == 0.0 {
        return 0.0;
    }
    let w = (k * a).clamp(w_min, w_max);
    let w = if cal.arrival_decel_radps2 > 0.0 {
        w.min(libm::sqrt(2.0 * cal.arrival_decel_radps2 * a))
    } else {
        w
    };
    -libm::copysign(w, angle_rad)
}

/// Below this, `s |theta_rtc - theta_map|`, rad, the low-passed activation snaps to zero, so the
/// function ends exactly: a reference step this small is far below any angle sensor's resolution.
const ACTIVATION_SNAP_RAD: f64 = 1e-7;

/// Low-pass coefficients of one step (from [`crate::filters::lowpass_coefficient`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReturnToCenterCoefficients {
    /// Of the decision's torque filter.
    pub torque: f64,
    /// Of the activation's low-pass.
    pub activation: f64,
}

/// One step. `wheel_angle_rad` is the wheel's position in the space of the position reference (the
/// controller passes the column angle); `reference_rad` is the position reference the loop used
/// last step (where the trajectory starts when the function engages); `target_angle_rad` is the
/// map's target angle (what the activation blends from).
#[allow(clippy::too_many_arguments)]
pub fn update(
    cal: &ReturnToCenterCalibration,
    state: &mut ReturnToCenterState,
    hand_torque_nm: f64,
    wheel_angle_rad: f64,
    steering_wheel_rate_radps: f64,
    steering_wheel_accel_radps2: f64,
    speed_mps: f64,
    reference_rad: f64,
    target_angle_rad: f64,
    coefficients: ReturnToCenterCoefficients,
    dt_s: f64,
) -> ReturnToCenterOutput {
    let torque_coefficient = coefficients.torque;
    state.torque_filtered_nm += torque_coefficient * (hand_torque_nm - state.torque_filtered_nm);
    let t = state.torque_filtered_nm;
    // Positive when the driver pushes away from center.
    let outward = if wheel_angle_rad >= 0.0 { t } else { -t };
    let returning_actively = outward < -cal.active_return_torque_nm;
    let outward_accel = if wheel_angle_rad >= 0.0 {
        steering_wheel_accel_radps2
    } else {
        -steering_wheel_accel_radps2
    };
    let let_go = outward_accel < -cal.let_go_accel_radps2;
    let still = cal.release_max_rate_radps <= 0.0
        || libm::fabs(steering_wheel_rate_radps) < cal.release_max_rate_radps;
    let released_now = libm::fabs(t) < cal.release_torque_nm && !returning_actively;
    if released_now && still {
        state.released_for_s = (state.released_for_s + dt_s).min(1.0e3);
    } else {
        state.released_for_s = 0.0;
    }
    // Where the calibration asks for no return (standstill), there is nothing to engage.
    let at = Located::new(&cal.speed_breakpoints_mps, libm::fabs(speed_mps));
    let w_max = at.interp(&cal.max_return_rate_radps);
    let no_return = w_max <= 0.0;
    // The latch below clears on the unfiltered torque: the filtered one still reads the release's
    // torque for tens of ms after the hand has left.
    if libm::fabs(hand_torque_nm) > cal.steer_torque_nm || no_return {
        state.let_go = false;
    }
    // Let go, seen at once: no hand torque now (unfiltered) and the wheel flung toward center.
    // The filtered torque the decision reads lags the release by tens of ms, by when the wheel
    // may have passed its largest acceleration; the latch holds what was seen until the driver
    // steers again (and tells the virtual wheel at once, see crate::controller).
    if let_go && libm::fabs(hand_torque_nm) < cal.release_torque_nm && !no_return {
        state.let_go = true;
    }
    if libm::fabs(t) > cal.steer_torque_nm || returning_actively || no_return {
        state.wanted = false;
    } else if state.released_for_s >= cal.release_delay_s
        && libm::fabs(wheel_angle_rad) >= cal.engage_min_angle_rad
    {
        // Once the release has lasted: a torque that passes through zero while the driver
        // steers, however slowly (an on-center weave turns the wheel at a few deg/s), does not
        // engage it.
        state.wanted = true;
    } else if released_now && (let_go || (state.let_go && cal.release_max_rate_radps > 0.0)) {
        // Let go: no hand torque, and the column accelerates the wheel back toward center (a held
        // wheel at a weave's zero crossing accelerates at well under 1 rad/s^2). Engage at once;
        // from off, the ramp jumps to full and the activation rises as 1 - e^(-t / smoothing).
        // Its rate steps only here, where the desired position still equals the reference, so
        // the reference's rate does not step (it is s' (theta_rtc - theta_map)).
        state.wanted = true;
        state.let_go = true;
        if state.activation <= 0.0 {
            state.ramp = 1.0;
        }
    }

    if state.activation <= 0.0 {
        // Off: the trajectory waits where the reference is, so engaging starts without a step.
        if cal.desired_accel_limit_radps2 > 0.0 {
            state.desired_rate_radps = (reference_rad - state.last_reference_rad) / dt_s;
        }
        state.desired_angle_rad = reference_rad;
    }
    state.last_reference_rad = reference_rad;
    let rate = if state.wanted {
        dt_s / cal.engage_time_s
    } else {
        -dt_s / cal.disengage_time_s
    };
    state.ramp = (state.ramp + rate).clamp(0.0, 1.0);
    if state.ramp > 0.0 {
        state.activation += coefficients.activation * (state.ramp - state.activation);
    } else if state.activation > 0.0 {
        state.activation -= coefficients.activation * state.activation;
        if state.activation * libm::fabs(state.desired_angle_rad - target_angle_rad)
            < ACTIVATION_SNAP_RAD
        {
            state.activation = 0.0;
        }
    }

    let w = return_rate_at(cal, state.desired_angle_rad, &at, w_max);
    let next = state.desired_angle_rad + w * dt_s;
    // Arrive at center, never cross it.
    let next = if next * state.desired_angle_rad < 0.0 {
        0.0
    } else {
        next
    };
    // A wheel the driver brings back faster than the trajectory is never held back: the desired
    // position is never farther from center than the wheel itself (on the same side).
    let wanted = if wheel_angle_rad * next > 0.0 && libm::fabs(wheel_angle_rad) < libm::fabs(next) {
        wheel_angle_rad
    } else {
        next
    };
    // A wheel let go has no hand on it to kick: there the trajectory stops it at center at once.
    if cal.desired_accel_limit_radps2 > 0.0 {
        let rate = (wanted - state.desired_angle_rad) / dt_s;
        let rate = if state.let_go {
            rate
        } else {
            let dv = cal.desired_accel_limit_radps2 * dt_s;
            rate.clamp(state.desired_rate_radps - dv, state.desired_rate_radps + dv)
        };
        state.desired_angle_rad += rate * dt_s;
        state.desired_rate_radps = rate;
    } else {
        state.desired_angle_rad = wanted;
    }
    ReturnToCenterOutput {
        activation: state.activation,
        desired_angle_rad: state.desired_angle_rad,
        target_rate_radps: w,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filters::lowpass_coefficient;
    use crate::Calibration;

    fn coefficients(c: &ReturnToCenterCalibration, dt: f64) -> ReturnToCenterCoefficients {
        ReturnToCenterCoefficients {
            torque: lowpass_coefficient(c.torque_filter_s, dt),
            activation: lowpass_coefficient(c.activation_smoothing_s, dt),
        }
    }

    /// The trajectory arrives at center with its rate falling to zero at the arrival deceleration,
    /// not stepping from the minimum return rate (0.1 rad/s) to zero in one period.
    #[test]
    fn the_trajectory_brakes_into_center() {
        let c = Calibration::default().return_to_center;
        let dt = 0.001;
        let at = Located::new(&c.speed_breakpoints_mps, 20.0);
        let w_max = at.interp(&c.max_return_rate_radps);
        let mut angle = 0.01;
        let mut last_rate = return_rate_at(&c, angle, &at, w_max);
        let mut largest_change = 0.0f64;
        for _ in 0..2_000 {
            let next = angle + return_rate_at(&c, angle, &at, w_max) * dt;
            angle = if next * angle < 0.0 { 0.0 } else { next };
            let rate = return_rate_at(&c, angle, &at, w_max);
            largest_change = largest_change.max((rate - last_rate).abs());
            last_rate = rate;
        }
        assert_eq!(angle, 0.0, "arrived");
        // One period's change at 5 rad/s^2 is 0.005 rad/s; the discrete sqrt profile's last step
        // is at most twice that.
        assert!(
            largest_change <= 2.0 * c.arrival_decel_radps2 * dt,
            "{largest_change}"
        );
    }

    /// The activation's rate never steps: with the ramp `p` moving at most dt/T per step and
    /// s += k (p - s), the second difference of s is k (dp - ds_prev), at most 2 k dt / T. A bare
    /// linear ramp that turns around has a second difference of 2 dt / T, 1/k (about 100) times
    /// more: that step in the reference's rate is what the position loop's derivative turned into
    /// a torque step.
    #[test]
    fn activation_rate_is_continuous_when_the_ramp_turns_around() {
        let c = Calibration::default().return_to_center;
        let dt = 0.001;
        let k = coefficients(&c, dt);
        let mut s = ReturnToCenterState::default();
        let mut hist = [0.0f64; 3];
        let mut max_second_difference: f64 = 0.0;
        let mut peak: f64 = 0.0;
        for i in 0..3000 {
            // Released for 0.4 s (engages at 0.2 s), then steering until 1 s, then released.
            let t = i as f64 * dt;
            let hand = if (0.4..1.0).contains(&t) { 2.0 } else { 0.0 };
            let o = update(&c, &mut s, hand, 0.3, 0.0, 0.0, 20.0, 0.3, 0.0, k, dt);
            hist = [hist[1], hist[2], o.activation];
            peak = peak.max(o.activation);
            if i >= 2 {
                max_second_difference =
                    max_second_difference.max((hist[2] - 2.0 * hist[1] + hist[0]).abs());
            }
        }
        let t_min = c.engage_time_s.min(c.disengage_time_s);
        assert!(peak > 0.3, "the function engaged: {peak}");
        assert!(
            max_second_difference <= 2.0 * k.activation * dt / t_min + 1e-15,
            "{max_second_difference}"
        );
    }

    /// A wheel let go (no hand torque, the column accelerating it back toward center) engages on
    /// the first step; a wheel held through a weave's zero crossing (no hand torque, moving
    /// slowly, accelerating at well under 1 rad/s^2) does not, on either side of center, until the
    /// release has lasted `release_delay_s`; and a wheel accelerating *away* from center is no
    /// let-go either.
    #[test]
    fn let_go_engages_at_once_and_a_held_zero_crossing_does_not() {
        let c = Calibration::default().return_to_center;
        let dt = 0.001;
        let k = coefficients(&c, dt);
        let v = 100.0 / 3.6;
        let a_let_go = 2.0 * c.let_go_accel_radps2;
        for (angle, accel, engages_at_once) in [
            (0.3, -a_let_go, true),
            (-0.3, a_let_go, true),
            (0.3, a_let_go, false),
            (0.05, -0.5, false),
            (-0.05, 0.5, false),
        ] {
            let mut s = ReturnToCenterState::default();
            let o = update(&c, &mut s, 0.0, angle, 0.0, accel, v, angle, angle, k, dt);
            assert_eq!(s.wanted, engages_at_once, "{angle} {accel}");
            assert_eq!(o.activation > 0.0, engages_at_once, "{angle} {accel}");
            // Held (not let go) through the delay: engaged only once it has lasted.
            let mut s = ReturnToCenterState::default();
            let steps = (c.release_delay_s / dt).round() as usize;
            for i in 1..=steps + 2 {
                update(&c, &mut s, 0.0, angle, 0.0, 0.0, v, angle, angle, k, dt);
                if i + 1 < steps {
                    assert!(!s.wanted, "{angle}: engaged after {i} steps");
                }
            }
            assert!(s.wanted, "{angle}: never engaged");
        }
    }

    /// From let-go the activation rises as 1 - e^(-t / smoothing): its rate steps only on the
    /// first step, then changes smoothly (second difference bounded as for the ramp).
    #[test]
    fn let_go_activation_rises_exponentially() {
        let c = Calibration::default().return_to_center;
        let dt = 0.001;
        let k = coefficients(&c, dt);
        let mut s = ReturnToCenterState::default();
        let n = (c.activation_smoothing_s / dt).round() as usize;
        let mut last = 0.0;
        for i in 1..=n {
            let o = update(&c, &mut s, 0.0, 0.3, 0.0, -50.0, 20.0, 0.3, 0.3, k, dt);
            assert!(o.activation > last, "step {i}");
            last = o.activation;
        }
        let expected = 1.0 - (-1.0f64).exp();
        assert!((last - expected).abs() < 1e-9, "{last}");
    }

    #[test]
    fn return_rate_is_clamped_and_points_to_center() {
        let c = Calibration::default().return_to_center;
        let v = 100.0 / 3.6; // k = 2, w in [0.1, 1.5]
        assert!((target_return_rate(&c, 0.5, v) + 1.0).abs() < 1e-12);
        assert!((target_return_rate(&c, -2.0, v) - 1.5).abs() < 1e-12);
        assert!((target_return_rate(&c, 0.01, v) + 0.1).abs() < 1e-12);
        assert_eq!(target_return_rate(&c, 0.5, 0.0), 0.0);
    }

    #[test]
    fn released_wheel_trajectory_reaches_center_without_crossing() {
        let c = Calibration::default().return_to_center;
        let dt = 0.001;
        let k = coefficients(&c, dt);
        let mut s = ReturnToCenterState::default();
        let theta0 = core::f64::consts::FRAC_PI_2;
        let mut out = ReturnToCenterOutput::default();
        let mut min_seen = theta0;
        for _ in 0..3000 {
            out = update(
                &c,
                &mut s,
                0.0,
                theta0,
                0.0,
                0.0,
                35.0 / 3.6,
                theta0,
                theta0,
                k,
                dt,
            );
            min_seen = min_seen.min(out.desired_angle_rad);
        }
        // The ramp is full from 0.5 s (0.2 s delay, 0.3 s ramp); 2.5 s = 25 smoothing time
        // constants later the activation is within e^-25 of 1.
        assert_eq!(s.ramp, 1.0);
        assert!(1.0 - out.activation < 1e-9, "{}", out.activation);
        assert_eq!(out.desired_angle_rad, 0.0);
        assert!(min_seen >= 0.0);
    }

    #[test]
    fn steering_torque_disengages_smoothly() {
        let c = Calibration::default().return_to_center;
        let dt = 0.001;
        let k = coefficients(&c, dt);
        let mut s = ReturnToCenterState {
            ramp: 1.0,
            activation: 1.0,
            wanted: true,
            ..Default::default()
        };
        let mut last = 1.0;
        // The ramp is down at 0.3 s; the low-passed activation then decays as e^(-t/0.1 s) and
        // snaps to 0 once s * 0.3 rad < 1e-7 rad, after about 0.1 s * ln(3e6) = 1.5 s.
        for _ in 0..2000 {
            let o = update(&c, &mut s, 2.0, 0.3, 0.0, 0.0, 20.0, 0.3, 0.3, k, dt);
            assert!(last - o.activation <= dt / c.disengage_time_s + 1e-12);
            last = o.activation;
        }
        assert_eq!(last, 0.0);
        // Pushing toward center (negative torque at a positive angle) also counts as steering.
        let mut s = ReturnToCenterState {
            ramp: 1.0,
            activation: 1.0,
            wanted: true,
            ..Default::default()
        };
        for _ in 0..200 {
            update(&c, &mut s, -0.6, 0.3, 0.0, 0.0, 20.0, 0.3, 0.0, k, dt);
        }
        assert!(!s.wanted);
    }

    /// The two options of the twist damping (crates/core/README.md, "Damping across the torsion
    /// bar"), as it sets them.
    fn with_twist_damping_options() -> ReturnToCenterCalibration {
        ReturnToCenterCalibration {
            release_max_rate_radps: 1.0,
            desired_accel_limit_radps2: 30.0,
            ..Calibration::default().return_to_center
        }
    }

    /// With `release_max_rate_radps`, a wheel swung at 2 rad/s with no torque on it (a lane
    /// change's steer-back through center) is not taken for a held wheel however long it lasts,
    /// while one that moves at 0.5 rad/s still engages after the release delay; without the
    /// option the fast one engages too, as before.
    #[test]
    fn a_fast_wheel_without_torque_is_not_taken_for_held() {
        let dt = 0.001;
        let v = 60.0 / 3.6;
        for (cal, rate, engages) in [
            (with_twist_damping_options(), 2.0, false),
            (with_twist_damping_options(), 0.5, true),
            (Calibration::default().return_to_center, 2.0, true),
        ] {
            let k = coefficients(&cal, dt);
            let mut s = ReturnToCenterState::default();
            for _ in 0..((cal.release_delay_s / dt) as usize + 50) {
                update(&cal, &mut s, 0.0, 0.2, rate, 0.0, v, 0.2, 0.2, k, dt);
            }
            assert_eq!(s.wanted, engages, "rate {rate}");
        }
    }

    /// With `desired_accel_limit_radps2`, the desired position that follows a wheel swung back
    /// through center faster than the trajectory never changes its rate by more than the limit
    /// in one step (it passes center a little and comes back), where it stopped at center in one
    /// step before.
    #[test]
    fn the_desired_position_rate_never_steps_at_center_with_the_limit() {
        let dt = 0.001;
        let v = 60.0 / 3.6;
        for (cal, limited) in [
            (with_twist_damping_options(), true),
            (Calibration::default().return_to_center, false),
        ] {
            let k = coefficients(&cal, dt);
            // Engaged on a held wheel at 0.05 rad, then the wheel is swung through center at
            // 1.2 rad/s without torque.
            let mut s = ReturnToCenterState {
                ramp: 1.0,
                activation: 1.0,
                wanted: true,
                desired_angle_rad: 0.05,
                last_reference_rad: 0.05,
                ..Default::default()
            };
            let mut wheel = 0.05;
            let mut last = s.desired_angle_rad;
            let mut last_rate: f64 = 0.0;
            let mut largest_change: f64 = 0.0;
            for i in 0..200 {
                wheel -= 1.2 * dt;
                update(&cal, &mut s, 0.0, wheel, -1.2, 0.0, v, 0.05, 0.05, k, dt);
                let rate = (s.desired_angle_rad - last) / dt;
                if i > 0 {
                    largest_change = largest_change.max((rate - last_rate).abs());
                }
                last = s.desired_angle_rad;
                last_rate = rate;
            }
            let step = cal.desired_accel_limit_radps2 * dt;
            if limited {
                assert!(largest_change <= step + 1e-9, "{largest_change} > {step}");
            } else {
                assert!(largest_change > 1.0, "stops at once: {largest_change}");
            }
        }
    }

    /// A wheel flung toward center with no hand torque on it latches `let_go` at once, before the
    /// filtered torque the decision reads has fallen (the release's torque still in it), and the
    /// latch holds until the driver's torque comes back.
    #[test]
    fn a_let_go_latches_at_once_and_clears_when_the_driver_steers() {
        let cal = with_twist_damping_options();
        let dt = 0.001;
        let k = coefficients(&cal, dt);
        let v = 100.0 / 3.6;
        // Held at 0.3 rad with 3 Nm (steering), then released: the wheel accelerates back.
        let mut s = ReturnToCenterState::default();
        for _ in 0..100 {
            update(&cal, &mut s, 3.0, 0.3, 0.0, 0.0, v, 0.3, 0.3, k, dt);
        }
        assert!(!s.let_go && !s.wanted);
        let accel = -2.0 * cal.let_go_accel_radps2;
        update(&cal, &mut s, 0.0, 0.3, -0.1, accel, v, 0.3, 0.3, k, dt);
        assert!(s.let_go, "latched on the first step");
        assert!(
            s.torque_filtered_nm > cal.steer_torque_nm,
            "before the filter has let go"
        );
        for _ in 0..100 {
            update(&cal, &mut s, 0.0, 0.2, -2.0, 0.0, v, 0.2, 0.2, k, dt);
        }
        assert!(s.let_go && s.wanted, "held, and engaged on the latch");
        update(&cal, &mut s, 2.0, 0.2, 0.0, 0.0, v, 0.2, 0.2, k, dt);
        assert!(!s.let_go, "cleared by the driver's torque");
    }
}
