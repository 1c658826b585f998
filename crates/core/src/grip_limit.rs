//! Grip-limit handover: where the tires are saturated, the style's feel cannot be honoured (the
//! map asks for a lateral acceleration the road does not give), and holding the wheel on a
//! reference built from that map makes the position loop fight the driver (crates/core/README.md,
//! "At the grip limit"). Then the controller hands its output over to a conventional assist, a
//! boost curve on the torsion-bar torque with damping and an active return, which passes the rack's
//! own load, and so the aligning torque's drop, on to the driver; while handed over, the position
//! reference follows the wheel, so the handback starts from where the wheel is.
//!
//! The handover is a latch, not a gain: it engages when the vehicle loop's grip factor falls below
//! `engage_grip_factor` and releases only after the factor has stayed above `release_grip_factor`
//! for `release_hold_s`. A weight that followed the grip factor itself would close a loop through
//! the angle (more lock, less grip factor, more assist, more lock) that rang when tried. The weight
//! `w` runs between 0 and 1 over `transition_s` along a smoothstep, so the output's rate stays
//! bounded and continuous at either end.

use crate::error::CalibrationError;
use crate::schedule::{SCHEDULE_POINTS, SCHEDULE_SPEEDS_MPS};
use crate::validate::{check_fields, Fields};

/// Grip-limit handover to a conventional assist.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct GripLimitCalibration {
    /// Whether the handover is on at all (off: the personalized law everywhere, as before).
    pub enabled: bool,
    /// Grip factor below which the handover engages.
    pub engage_grip_factor: f64,
    /// Grip factor above which it may release.
    pub release_grip_factor: f64,
    /// How long the grip factor must stay above `release_grip_factor` before the handover
    /// releases, s.
    pub release_hold_s: f64,
    /// Largest difference between the intensity achieved and what the wheel angle gives in the
    /// linear range for which the tires count as gripping again, m/s^2 (the grip factor does not
    /// judge small angles, where a car still sliding with the wheel near center would read as
    /// gripping).
    pub release_band_mps2: f64,
    /// Largest steering-wheel rate at which the handover may release, rad/s: the personalized law
    /// takes the wheel back only in steady steering, since its reference lags a wheel the driver
    /// turns quickly.
    pub release_rate_radps: f64,
    /// Time the weight takes from 0 to 1 or back, s.
    pub transition_s: f64,
    /// Time constant with which the bumpless-transfer offset of the position reference decays
    /// after the handback, s.
    pub transfer_decay_s: f64,
    /// Speed breakpoints of the assist tables, m/s.
    pub speed_breakpoints_mps: [f64; SCHEDULE_POINTS],
    /// Torsion-bar torque below which the boost gives nothing, Nm.
    pub boost_deadband_nm: f64,
    /// Boost gain, assist Nm per Nm of torsion-bar torque above the deadband.
    pub boost_linear_gain: [f64; SCHEDULE_POINTS],
    /// Quadratic boost gain, assist Nm per Nm^2 above the deadband.
    pub boost_quadratic_gain_per_nm: [f64; SCHEDULE_POINTS],
    /// Assist damping on the steering-wheel rate, Nm s/rad.
    pub damping_nm_s_per_rad: [f64; SCHEDULE_POINTS],
    /// Active-return stiffness on the steering-wheel angle, Nm/rad.
    pub return_gain_nm_per_rad: [f64; SCHEDULE_POINTS],
    /// Active-return torque limit, Nm.
    pub return_limit_nm: f64,
    /// The active return fades out as |torsion-bar torque| rises to this, Nm.
    pub return_fade_torque_nm: f64,
}

impl Default for GripLimitCalibration {
    /// The conventional assist is the simulator's baseline column EPS (`steerfeel-sim`'s
    /// `BaselineConfig::default` takes these tables, at the same speeds): the car's assist before
    /// personalization.
    /// The thresholds are assumed: engage where the grip check reads the tires saturating (a
    /// factor of 0.15: the lateral acceleration about 0.75 of what the angle gives in the linear
    /// range, for about the check's 0.1 s filter time; the factor is 0 at 0.7 and 1 at 0.9),
    /// release once they have gripped again for half a second. The engage level was 0.05 (about
    /// 0.73) until a sweep of 0.05 / 0.1 / 0.15 on the snow lane change (crates/core/README.md,
    /// "At the grip limit"): 0.15 is the lowest at which no style hits more cones than the
    /// baseline.
    fn default() -> Self {
        Self {
            enabled: true,
            engage_grip_factor: 0.15,
            release_grip_factor: 0.9,
            release_hold_s: 0.5,
            release_band_mps2: 0.5,
            release_rate_radps: 0.35,
            transition_s: 0.25,
            // Assumed: slower than the half period of a lane change's steering (0.7-1 s), so the
            // offset's decay is not felt as a pull, and about the vehicle loop integrator's own
            // time (1 / 1.5 per s).
            transfer_decay_s: 1.0,
            speed_breakpoints_mps: SCHEDULE_SPEEDS_MPS,
            boost_deadband_nm: 0.5,
            boost_linear_gain: [1.5, 1.3, 1.1, 0.9, 0.75, 0.6, 0.5, 0.45],
            boost_quadratic_gain_per_nm: [1.2, 0.8, 0.4, 0.2, 0.1, 0.05, 0.04, 0.03],
            damping_nm_s_per_rad: [0.02, 0.05, 0.08, 0.1, 0.12, 0.14, 0.15, 0.16],
            return_gain_nm_per_rad: [0.5, 2.0, 1.5, 1.0, 0.5, 0.3, 0.2, 0.2],
            return_limit_nm: 2.0,
            return_fade_torque_nm: 1.5,
        }
    }
}

impl GripLimitCalibration {
    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        f.in_range("engage_grip_factor", &self.engage_grip_factor, 0.0, 1.0)?;
        f.in_range("release_grip_factor", &self.release_grip_factor, 0.0, 1.0)?;
        if self.release_grip_factor <= self.engage_grip_factor {
            return Err(f.out_of_range("release_grip_factor"));
        }
        check_fields!(f, self,
            non_negative: release_hold_s;
            positive: release_band_mps2, release_rate_radps, transition_s, transfer_decay_s;
            breakpoints: speed_breakpoints_mps;
            non_negative: boost_deadband_nm, boost_linear_gain, boost_quadratic_gain_per_nm,
                damping_nm_s_per_rad, return_gain_nm_per_rad, return_limit_nm;
            positive: return_fade_torque_nm;
        );
        Ok(())
    }
}

/// The handover's memory.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GripLimitState {
    /// Whether the latch wants the conventional assist.
    pub engaged: bool,
    /// How long the grip factor has stayed above the release threshold while engaged, s.
    pub gripping_for_s: f64,
    /// Linear ramp 0..1 the weight follows.
    pub ramp: f64,
}

impl GripLimitState {
    /// The conventional assist's weight, 0..1: the ramp along a smoothstep.
    pub fn weight(&self) -> f64 {
        let r = self.ramp;
        r * r * (3.0 - 2.0 * r)
    }
}

/// One step: updates the latch and returns the conventional assist's weight, 0..1.
/// `linear_mismatch_mps2` is the intensity achieved minus what the wheel angle gives in the linear
/// range; `steering_wheel_rate_radps` the wheel's rate.
pub fn update(
    cal: &GripLimitCalibration,
    state: &mut GripLimitState,
    grip_factor: f64,
    linear_mismatch_mps2: f64,
    steering_wheel_rate_radps: f64,
    dt_s: f64,
) -> f64 {
    if !cal.enabled {
        *state = GripLimitState::default();
        return 0.0;
    }
    if grip_factor < cal.engage_grip_factor {
        state.engaged = true;
        state.gripping_for_s = 0.0;
    } else if state.engaged {
        if grip_factor > cal.release_grip_factor
            && libm::fabs(linear_mismatch_mps2) < cal.release_band_mps2
            && libm::fabs(steering_wheel_rate_radps) < cal.release_rate_radps
        {
            state.gripping_for_s += dt_s;
            if state.gripping_for_s >= cal.release_hold_s {
                state.engaged = false;
                state.gripping_for_s = 0.0;
            }
        } else {
            state.gripping_for_s = 0.0;
        }
    }
    if !state.engaged && state.ramp == 0.0 {
        return 0.0;
    }
    let step = dt_s / cal.transition_s;
    state.ramp = if state.engaged {
        (state.ramp + step).min(1.0)
    } else {
        (state.ramp - step).max(0.0)
    };
    state.weight()
}

/// The conventional assist: boost on the torsion-bar torque above the deadband, minus damping on
/// the steering-wheel rate, plus an active return on the angle that fades out as the driver
/// steers, Nm.
pub fn conventional_assist_nm(
    cal: &GripLimitCalibration,
    torsion_bar_torque_nm: f64,
    steering_wheel_angle_rad: f64,
    steering_wheel_rate_radps: f64,
    speed_mps: f64,
) -> f64 {
    let at = crate::table::Located::new(&cal.speed_breakpoints_mps, libm::fabs(speed_mps));
    let k1 = at.interp(&cal.boost_linear_gain);
    let k2 = at.interp(&cal.boost_quadratic_gain_per_nm);
    let c = at.interp(&cal.damping_nm_s_per_rad);
    let x = (libm::fabs(torsion_bar_torque_nm) - cal.boost_deadband_nm).max(0.0);
    let fade = (1.0 - libm::fabs(torsion_bar_torque_nm) / cal.return_fade_torque_nm).max(0.0);
    let ret = (-at.interp(&cal.return_gain_nm_per_rad) * steering_wheel_angle_rad)
        .min(cal.return_limit_nm)
        .max(-cal.return_limit_nm);
    libm::copysign(k1 * x + k2 * x * x, torsion_bar_torque_nm) - c * steering_wheel_rate_radps
        + fade * ret
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latch_engages_at_once_and_releases_after_the_hold() {
        let c = GripLimitCalibration::default();
        let mut s = GripLimitState::default();
        let dt = 0.001;
        assert_eq!(update(&c, &mut s, 1.0, 0.0, 0.0, dt), 0.0);
        update(&c, &mut s, 0.02, 0.0, 0.0, dt);
        assert!(s.engaged);
        // A grip factor between the thresholds keeps it engaged indefinitely.
        for _ in 0..2000 {
            update(&c, &mut s, 0.6, 0.0, 0.0, dt);
        }
        assert!(s.engaged);
        let w = update(&c, &mut s, 0.6, 0.0, 0.0, dt);
        assert!((w - 1.0).abs() < 1e-12, "{w}");
        // Gripping again: still engaged until release_hold_s has passed.
        for _ in 0..450 {
            update(&c, &mut s, 0.95, 0.0, 0.0, dt);
        }
        assert!(s.engaged);
        for _ in 0..60 {
            update(&c, &mut s, 0.95, 0.0, 0.0, dt);
        }
        assert!(!s.engaged);
    }

    #[test]
    fn weight_moves_smoothly_over_the_transition_time() {
        let c = GripLimitCalibration::default();
        let mut s = GripLimitState::default();
        let dt = 0.001;
        let mut last = 0.0;
        let mut largest_step = 0.0f64;
        let steps = (c.transition_s / dt).round() as usize;
        for k in 0..steps {
            let w = update(&c, &mut s, 0.0, 0.0, 0.0, dt);
            largest_step = largest_step.max(w - last);
            assert!(w >= last, "monotonic at {k}");
            last = w;
        }
        assert!((last - 1.0).abs() < 1e-9, "{last}");
        // Smoothstep: the largest step is 1.5x the linear ramp's.
        assert!(largest_step <= 1.5 * dt / c.transition_s + 1e-12);
    }

    #[test]
    fn conventional_assist_matches_the_boost_curve() {
        let c = GripLimitCalibration::default();
        // 60 km/h (breakpoint 3): 0.9 x 2.5 + 0.2 x 2.5^2 = 3.5 Nm for 3 Nm, minus 0.1 x 1 rad/s.
        let v = c.speed_breakpoints_mps[3];
        // At 3 Nm the active return has faded out (beyond 1.5 Nm).
        let a = conventional_assist_nm(&c, 3.0, 0.5, 1.0, v);
        assert!((a - (3.5 - 0.1)).abs() < 1e-12, "{a}");
        assert!((conventional_assist_nm(&c, -3.0, 0.0, 0.0, v) + 3.5).abs() < 1e-12);
        assert_eq!(conventional_assist_nm(&c, 0.4, 0.0, 0.0, v), 0.0);
        // Below the deadband, the return only: 1 Nm/rad x 0.5 rad faded to (1 - 0.4 / 1.5).
        let r = conventional_assist_nm(&c, 0.4, 0.5, 0.0, v);
        assert!((r + 0.5 * (1.0 - 0.4 / 1.5)).abs() < 1e-12, "{r}");
    }

    #[test]
    fn validate_names_bad_thresholds() {
        let c = GripLimitCalibration {
            release_grip_factor: 0.03,
            ..GripLimitCalibration::default()
        };
        let e = c.validate("grip_limit").unwrap_err();
        assert!(e.field().unwrap().is("grip_limit.release_grip_factor"));
        let c = GripLimitCalibration {
            transition_s: 0.0,
            ..GripLimitCalibration::default()
        };
        assert!(c.validate("grip_limit").is_err());
    }
}
