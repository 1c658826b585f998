//! Simulated steering hysteresis (paper §3.1, eqs. 4-6): friction, damping and inertia torques
//! that are subtracted from the measured torsion-bar torque to get the driver's *intended* torque.
//! The driver therefore feels them on top of the feel map, as a designed-in hysteresis.
//!
//! Friction is eq. 4 in its well-posed relaxation form (DESIGN.md §5):
//! `dT_f/dt = |rate| (T_env - T_f) / beta`, `T_env = sign(rate) T_f0`, a first-order relaxation in
//! *angle* toward the friction envelope. It is integrated exactly for a rate held over the period,
//! so it cannot overshoot the envelope at any step size. Damping is `K_d rate` (eq. 5) and inertia is
//! `K_i accel` (eq. 6), the acceleration being a filtered derivative of the measured rate.
//! All coefficients are tables over speed x |angle|.

use crate::error::CalibrationError;
use crate::filters::FilteredDerivative;
use crate::schedule::{ANGLE_POINTS, SCHEDULE_POINTS, SCHEDULE_SPEEDS_MPS};
use crate::table::smoothstep;
use crate::table::Located2;
use crate::validate::{check_fields, Fields};

/// Simulated hysteresis (paper eqs. 4-6), tables over speed (rows) x |steering-wheel angle| (cols).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct HysteresisCalibration {
    /// Row breakpoints, m/s.
    pub speed_breakpoints_mps: [f64; SCHEDULE_POINTS],
    /// Column breakpoints, |steering-wheel angle| in rad.
    pub angle_breakpoints_rad: [f64; ANGLE_POINTS],
    /// Friction envelope T_f0, Nm.
    pub friction_nm: [[f64; ANGLE_POINTS]; SCHEDULE_POINTS],
    /// Friction relaxation angle beta, rad of steering-wheel angle.
    pub friction_relaxation_rad: [[f64; ANGLE_POINTS]; SCHEDULE_POINTS],
    /// Damping coefficient K_d, Nm s/rad.
    pub damping_nm_s_per_rad: [[f64; ANGLE_POINTS]; SCHEDULE_POINTS],
    /// Inertia coefficient K_i, kg m^2 (Nm per rad/s^2).
    pub inertia_kg_m2: [[f64; ANGLE_POINTS]; SCHEDULE_POINTS],
    /// Time constant of the filter that differentiates the wheel rate into acceleration, s.
    pub acceleration_filter_s: f64,
}

impl Default for HysteresisCalibration {
    /// Friction 0.8 Nm at standstill falling to 0.5 Nm at speed (about the Coulomb friction of a
    /// column EPS, so the feel keeps a familiar on-center hysteresis width), +20 % at large angles;
    /// relaxation over ~3 deg of wheel; light damping and inertia.
    fn default() -> Self {
        let mut friction = [[0.0; ANGLE_POINTS]; SCHEDULE_POINTS];
        let mut beta = [[0.0; ANGLE_POINTS]; SCHEDULE_POINTS];
        let mut damping = [[0.0; ANGLE_POINTS]; SCHEDULE_POINTS];
        let mut inertia = [[0.0; ANGLE_POINTS]; SCHEDULE_POINTS];
        for (i, v) in SCHEDULE_SPEEDS_MPS.iter().enumerate() {
            let at_speed = smoothstep(0.0, 40.0 / 3.6, *v);
            for j in 0..ANGLE_POINTS {
                let big_angle = [1.0, 1.0, 1.1, 1.2][j];
                friction[i][j] = (0.8 - 0.3 * at_speed) * big_angle;
                beta[i][j] = 0.05;
                damping[i][j] = 0.08 - 0.03 * at_speed;
                inertia[i][j] = 0.005;
            }
        }
        Self {
            speed_breakpoints_mps: SCHEDULE_SPEEDS_MPS,
            angle_breakpoints_rad: [0.0, 0.5, 1.5, 6.0],
            friction_nm: friction,
            friction_relaxation_rad: beta,
            damping_nm_s_per_rad: damping,
            inertia_kg_m2: inertia,
            // Short: the same acceleration also cancels the wheel's own inertia in the hand-torque
            // estimate, which must stay accurate up to the 9.5 Hz steering-wheel mode.
            acceleration_filter_s: 0.002,
        }
    }
}

impl HysteresisCalibration {
    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        check_fields!(f, self,
            breakpoints: speed_breakpoints_mps, angle_breakpoints_rad;
            non_negative: friction_nm;
            positive: friction_relaxation_rad;
            non_negative: damping_nm_s_per_rad, inertia_kg_m2;
            positive: acceleration_filter_s;
        );
        Ok(())
    }
}

/// Hysteresis state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HysteresisState {
    /// Friction torque T_f, Nm.
    pub friction_nm: f64,
    /// Rate differentiator for the inertia torque.
    pub acceleration: FilteredDerivative,
}

/// The three hysteresis torques of one step, Nm.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HysteresisTorques {
    /// Friction, Nm.
    pub friction_nm: f64,
    /// Damping, Nm.
    pub damping_nm: f64,
    /// Inertia, Nm.
    pub inertia_nm: f64,
    /// Filtered steering-wheel acceleration, rad/s^2 (shared with the hand-torque estimate).
    pub acceleration_radps2: f64,
}

impl HysteresisTorques {
    /// Sum of the three, Nm.
    pub fn total_nm(&self) -> f64 {
        // acceleration_radps2 is a signal, not a torque: not part of the sum.
        self.friction_nm + self.damping_nm + self.inertia_nm
    }
}

/// One step of the hysteresis simulation. `accel_coefficient` is the low-pass coefficient of the
/// acceleration filter (precomputed in the config).
pub fn update(
    cal: &HysteresisCalibration,
    state: &mut HysteresisState,
    angle_rad: f64,
    rate_radps: f64,
    speed_mps: f64,
    accel_coefficient: f64,
    dt_s: f64,
) -> HysteresisTorques {
    let v = libm::fabs(speed_mps);
    let a = libm::fabs(angle_rad);
    // One search per axis for the four tables on the same breakpoints.
    let at = Located2::new(&cal.speed_breakpoints_mps, &cal.angle_breakpoints_rad, v, a);
    let t_f0 = at.interp(&cal.friction_nm);
    let beta = at.interp(&cal.friction_relaxation_rad);
    let k_d = at.interp(&cal.damping_nm_s_per_rad);
    let k_i = at.interp(&cal.inertia_kg_m2);

    if rate_radps != 0.0 {
        let envelope = libm::copysign(t_f0, rate_radps);
        let decay = libm::exp(-libm::fabs(rate_radps) * dt_s / beta);
        state.friction_nm = envelope + (state.friction_nm - envelope) * decay;
    }
    // The envelope may shrink with speed or angle: keep T_f inside it.
    state.friction_nm = state.friction_nm.clamp(-t_f0, t_f0);

    let accel = state
        .acceleration
        .update(rate_radps, accel_coefficient, dt_s);
    HysteresisTorques {
        friction_nm: state.friction_nm,
        damping_nm: k_d * rate_radps,
        inertia_nm: k_i * accel,
        acceleration_radps2: accel,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filters::lowpass_coefficient;
    use crate::Calibration;

    fn run(
        angle_path: impl Fn(f64) -> f64,
        rate_path: impl Fn(f64) -> f64,
        t_end: f64,
    ) -> (HysteresisState, HysteresisTorques) {
        let c = Calibration::default().hysteresis;
        let dt = 0.001;
        let k = lowpass_coefficient(c.acceleration_filter_s, dt);
        let mut s = HysteresisState::default();
        let mut out = HysteresisTorques::default();
        let n = (t_end / dt) as usize;
        for i in 0..n {
            let t = i as f64 * dt;
            out = update(&c, &mut s, angle_path(t), rate_path(t), 30.0, k, dt);
        }
        (s, out)
    }

    #[test]
    fn friction_relaxes_in_angle_to_the_envelope() {
        // At 30 m/s, small angle: T_f0 = 0.5 Nm, beta = 0.05 rad. Turning at 0.2 rad/s for 0.25 s
        // covers 0.05 rad = one beta: T_f = 0.5 (1 - e^-1) from zero, independent of time step.
        let (s, _) = run(|t| 0.2 * t, |_| 0.2, 0.25);
        let expect = 0.5 * (1.0 - (-1.0f64).exp());
        assert!((s.friction_nm - expect).abs() < 2e-3, "{}", s.friction_nm);
        // Further (0.4 rad = 8 beta, still in the 0.5 Nm angle band): at the envelope, never beyond.
        let (s, _) = run(|t| 0.2 * t, |_| 0.2, 2.0);
        assert!((s.friction_nm - 0.5 * (1.0 - (-8.0f64).exp())).abs() < 2e-4);
        assert!(s.friction_nm <= 0.5);
    }

    #[test]
    fn friction_holds_when_the_wheel_stops_and_reverses_with_direction() {
        // 0.2 rad = 4 beta of travel, then 1 s standing still: T_f stays where it got to.
        let held = 0.5 * (1.0 - (-4.0f64).exp());
        let (s, _) = run(
            |t| if t < 1.0 { 0.2 * t } else { 0.2 },
            |t| if t < 1.0 { 0.2 } else { 0.0 },
            2.0,
        );
        assert!((s.friction_nm - held).abs() < 2e-4, "{}", s.friction_nm);
        let (s, _) = run(|t| -0.2 * t, |_| -0.2, 2.0);
        assert!((s.friction_nm + 0.5 * (1.0 - (-8.0f64).exp())).abs() < 2e-4);
    }

    #[test]
    fn damping_and_inertia_follow_rate_and_acceleration() {
        // Constant acceleration 2 rad/s^2 at 30 m/s: K_d = 0.05, K_i = 0.005.
        let (_, out) = run(|t| t * t, |t| 2.0 * t, 1.0);
        assert!(
            (out.damping_nm - 0.05 * 2.0).abs() < 1e-3,
            "{}",
            out.damping_nm
        );
        assert!(
            (out.inertia_nm - 0.005 * 2.0).abs() < 1e-4,
            "{}",
            out.inertia_nm
        );
    }
}
