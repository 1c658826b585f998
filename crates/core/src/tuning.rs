//! Off-line tuning of the steering-position loop: a linearized model of the column EPS (plant-contract
//! mechanics, speed-dependent road stiffness from aligning torque, jacking and tire twist), the loop
//! transfer function of the position loop as `step` implements it, its gain and phase margins and
//! crossover frequency, and a gain design for a desired closed-loop bandwidth. no_std, no allocation:
//! frequency sweeps are evaluated point by point.
//!
//! **Model.** Steering wheel (with optional hand impedance) on the torsion bar, lower column with
//! inertia, damping and the road stiffness `k_road(s)`; the assist acts through the motor lag and a
//! delay of half a controller period (zero-order hold). The controller subtracts the measured
//! torsion-bar torque with a lead, `T_tb + tau_c dT_tb/dt`, feeds back the column angle (the model
//! writes it `y = theta_sw - T_tb/k_tb`, which is `theta_c` less `(c_tb/k_tb)(omega_sw - omega_c)`,
//! 0.35 ms of relative rate, from before the controller read the motor's position sensor) and applies
//! `k_fb (kp + ki/s + kd s/(tau_d s + 1))`. Coulomb friction is left out (it is a constant torque
//! while the wheel moves). The road stiffness is the steady one (aligning + jacking) below about
//! `chassis_bandwidth_radps`; above it the chassis does not follow and the front tires act with their
//! cornering stiffness ("frozen chassis"); the tire twist of each wheel is a spring that relaxes with
//! rolling, `k_tw s/(s + v/sigma)`.
//!
//! **Gain design.** With the plant normalized by `k_fb` and approximated by the column, `J s^2 + c s +
//! k`, choosing `kp = c w_b/k_fb - 1` and `kd = J w_b/k_fb` puts the PD zero on the column's slow pole,
//! so the closed loop is first order with bandwidth `w_b`. At 100-140 km/h the paper's Table 2 is
//! close to this with `w_b` about 160 rad/s.

use crate::calibration::Calibration;
use crate::position_loop::{feedback_stiffness, scheduled_gains, PidGains};
use crate::single_track::SingleTrack;
use crate::table::smoothstep;
use crate::vehicle::VehicleParameters;

/// A complex number (just what frequency responses need).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// `re + j im`.
    pub const fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }
    /// A real number.
    pub const fn real(re: f64) -> Self {
        Self { re, im: 0.0 }
    }
    /// Magnitude.
    pub fn abs(self) -> f64 {
        libm::hypot(self.re, self.im)
    }
    /// Argument, rad in (-pi, pi].
    pub fn arg(self) -> f64 {
        libm::atan2(self.im, self.re)
    }
    /// `e^{j phi}`.
    pub fn unit(phi: f64) -> Self {
        Self::new(libm::cos(phi), libm::sin(phi))
    }
    /// Reciprocal.
    pub fn inv(self) -> Self {
        let d = self.re * self.re + self.im * self.im;
        Self::new(self.re / d, -self.im / d)
    }
}

impl core::ops::Add for Complex {
    type Output = Complex;
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}
impl core::ops::Sub for Complex {
    type Output = Complex;
    fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}
impl core::ops::Mul for Complex {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}
impl core::ops::Div for Complex {
    type Output = Complex;
    #[allow(clippy::suspicious_arithmetic_impl)] // division as multiplication by the reciprocal
    fn div(self, o: Complex) -> Complex {
        self * o.inv()
    }
}
impl core::ops::Mul<f64> for Complex {
    type Output = Complex;
    fn mul(self, k: f64) -> Complex {
        Complex::new(self.re * k, self.im * k)
    }
}

/// The driver's hands on the steering wheel, as an impedance to ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Hands {
    /// Hands off (the least damped case).
    Off,
    /// Hands on: added inertia, damping and stiffness of the arms.
    On {
        /// Inertia, kg m^2.
        inertia_kg_m2: f64,
        /// Damping, Nm s/rad.
        damping_nm_s_per_rad: f64,
        /// Stiffness, Nm/rad.
        stiffness_nm_per_rad: f64,
    },
}

impl Hands {
    /// A relaxed grip (arm impedance of the order reported for drivers holding a wheel lightly).
    pub const RELAXED: Hands = Hands::On {
        inertia_kg_m2: 0.05,
        damping_nm_s_per_rad: 0.5,
        stiffness_nm_per_rad: 5.0,
    };
}

/// Linear steering-system model at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopPlantModel {
    /// Physical parameters.
    pub vehicle: VehicleParameters,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Hands.
    pub hands: Hands,
    /// Bandwidth above which the chassis no longer follows the steering, rad/s.
    pub chassis_bandwidth_radps: f64,
    /// Pure delay between sensing and assist, s (half a period for a zero-order hold).
    pub delay_s: f64,
}

impl LoopPlantModel {
    /// The model at `speed_mps` with the defaults: 10 rad/s chassis bandwidth, half-period delay.
    pub fn new(vehicle: VehicleParameters, speed_mps: f64, hands: Hands, dt_s: f64) -> Self {
        Self {
            vehicle,
            speed_mps,
            hands,
            chassis_bandwidth_radps: 10.0,
            delay_s: 0.5 * dt_s,
        }
    }

    /// Road stiffness at the column at `s`, Nm/rad.
    pub fn road_stiffness(&self, s: Complex) -> Complex {
        let p = &self.vehicle;
        let v = libm::fabs(self.speed_mps);
        let is2 = p.steering_ratio * p.steering_ratio;
        let jacking = p.front_axle_load_n() * p.jacking_lever_m_per_rad / is2;
        let rolling = smoothstep(0.0, 2.0, v);
        let steady_aligning = p.rolling_column_stiffness_nm_per_rad(v) - jacking;
        let frozen_aligning = rolling
            * p.front_cornering_stiffness_n_per_rad
            * (p.pneumatic_trail_m + p.mechanical_trail_m)
            / is2;
        let wv = Complex::real(self.chassis_bandwidth_radps);
        let low = wv / (s + wv);
        let aligning = low * steady_aligning + (Complex::real(1.0) - low) * frozen_aligning;
        let relax = Complex::real(v / p.tire_twist_relaxation_m);
        let twist = s / (s + relax) * p.twist_column_stiffness_nm_per_rad();
        aligning + twist + Complex::real(jacking)
    }
}

/// Controller parameters of the position loop, as `step` uses them at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopController {
    /// PID gains (normalized).
    pub gains: PidGains,
    /// Feedback stiffness k_fb, Nm/rad.
    pub feedback_stiffness_nm_per_rad: f64,
    /// Derivative filter, s.
    pub derivative_filter_s: f64,
    /// Torsion-bar stiffness used in the measured position, Nm/rad.
    pub torsion_bar_stiffness_nm_per_rad: f64,
    /// Lead of the torsion-bar torque cancellation, s.
    pub torque_cancellation_lead_s: f64,
}

impl LoopController {
    /// The controller of `cal` at `speed_mps`.
    pub fn from_calibration(cal: &Calibration, speed_mps: f64) -> Self {
        Self {
            gains: scheduled_gains(&cal.position_loop, speed_mps),
            feedback_stiffness_nm_per_rad: feedback_stiffness(&cal.position_loop, speed_mps),
            derivative_filter_s: cal.position_loop.derivative_filter_s,
            torsion_bar_stiffness_nm_per_rad: cal.vehicle.torsion_bar_stiffness_nm_per_rad,
            torque_cancellation_lead_s: cal.position_loop.torque_cancellation_lead_s,
        }
    }
}

/// Open-loop transfer function of the position loop at angular frequency `w_radps` (broken at the
/// controller output, negative feedback convention: closed loop is L/(1+L)).
pub fn loop_gain(model: &LoopPlantModel, ctrl: &LoopController, w_radps: f64) -> Complex {
    let p = &model.vehicle;
    let s = Complex::new(0.0, w_radps);
    let one = Complex::real(1.0);
    let (jh, ch, kh) = match model.hands {
        Hands::Off => (0.0, 0.0, 0.0),
        Hands::On {
            inertia_kg_m2,
            damping_nm_s_per_rad,
            stiffness_nm_per_rad,
        } => (inertia_kg_m2, damping_nm_s_per_rad, stiffness_nm_per_rad),
    };
    let m_sw = s * s * (p.steering_wheel_inertia_kg_m2 + jh)
        + s * (p.steering_wheel_damping_nm_s_per_rad + ch)
        + Complex::real(kh);
    let z =
        Complex::real(p.torsion_bar_stiffness_nm_per_rad) + s * p.torsion_bar_damping_nm_s_per_rad;
    let h = z / (m_sw + z); // theta_sw / theta_c
    let q = z * (h - one); // T_tb / theta_c
    let m_c = s * s * p.column_inertia_kg_m2
        + s * p.column_damping_nm_s_per_rad
        + model.road_stiffness(s);
    let act = Complex::unit(-w_radps * model.delay_s) / (s * p.motor_lag_s + one);
    let y_per_c = h - q * (1.0 / ctrl.torsion_bar_stiffness_nm_per_rad);
    let cancel = one + s * ctrl.torque_cancellation_lead_s;
    let plant = act * y_per_c / (m_c - (one - act * cancel) * q);
    let g = &ctrl.gains;
    let pid = Complex::real(g.kp)
        + Complex::new(0.0, -g.ki_per_s / w_radps)
        + s * g.kd_s / (s * ctrl.derivative_filter_s + one);
    pid * ctrl.feedback_stiffness_nm_per_rad * plant
}

/// Stability margins of a loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margins {
    /// Smallest gain margin over the phase crossovers, dB: at a crossover with |L| < 1 the gain
    /// increase, at one with |L| > 1 (a lightly damped mode) the gain decrease that would make the
    /// loop unstable. Infinite if the phase never reaches -180 deg. Meaningful together with
    /// [`Margins::stable`].
    pub gain_margin_db: f64,
    /// Frequency of that phase crossover, rad/s (NaN if none).
    pub phase_crossover_radps: f64,
    /// Smallest phase margin over the gain crossovers, deg (infinite if |L| never crosses 1).
    pub phase_margin_deg: f64,
    /// Frequency of that gain crossover, rad/s (NaN if none).
    pub crossover_radps: f64,
    /// Largest gain crossover frequency, rad/s (the loop bandwidth; NaN if none).
    pub bandwidth_radps: f64,
    /// Closed loop stable by the Nyquist criterion (winding of 1 + L, open loop assumed stable
    /// except for at most one integrator).
    pub stable: bool,
}

/// Margins from a log sweep of `l` over `[w_min, w_max]` with `points` samples; crossings are
/// located by linear interpolation in log frequency. `integrator` says whether `l` has one pole at
/// the origin (the rest of the open loop must be stable for [`Margins::stable`] to hold).
pub fn margins_of(
    mut l: impl FnMut(f64) -> Complex,
    w_min: f64,
    w_max: f64,
    points: usize,
    integrator: bool,
) -> Margins {
    let mut m = Margins {
        gain_margin_db: f64::INFINITY,
        phase_crossover_radps: f64::NAN,
        phase_margin_deg: f64::INFINITY,
        crossover_radps: f64::NAN,
        bandwidth_radps: f64::NAN,
        stable: false,
    };
    let pi = core::f64::consts::PI;
    let unwrap = |prev: f64, now: f64| {
        let mut d = now - prev;
        while d > pi {
            d -= 2.0 * pi;
        }
        while d < -pi {
            d += 2.0 * pi;
        }
        prev + d
    };
    let n = points.max(2);
    let ratio = libm::log(w_max / w_min);
    let mut prev_w = w_min;
    let first = l(w_min);
    let mut prev_mag = first.abs();
    let mut prev_phase = first.arg(); // unwrapped, rad
    let return_difference = |z: Complex| z + Complex::real(1.0);
    let mut rd_phase = return_difference(first).arg(); // unwrapped arg of 1 + L
    let rd_start = rd_phase;
    for k in 1..n {
        let w = w_min * libm::exp(ratio * k as f64 / (n - 1) as f64);
        let z = l(w);
        let mag = z.abs();
        let phase = unwrap(prev_phase, z.arg());
        rd_phase = unwrap(rd_phase, return_difference(z).arg());
        // Gain crossover.
        if (prev_mag - 1.0) * (mag - 1.0) <= 0.0 && prev_mag != mag {
            let t = (1.0 - prev_mag) / (mag - prev_mag);
            let ph = prev_phase + t * (phase - prev_phase);
            let deg = libm::remainder(ph * 180.0 / core::f64::consts::PI + 180.0, 360.0);
            let wc = prev_w * libm::pow(w / prev_w, t);
            if deg < m.phase_margin_deg {
                m.phase_margin_deg = deg;
                m.crossover_radps = wc;
            }
            if m.bandwidth_radps.is_nan() || wc > m.bandwidth_radps {
                m.bandwidth_radps = wc;
            }
        }
        // Phase crossover: the unwrapped phase passes an odd multiple of -180 deg.
        let band = |x: f64| libm::floor((x + pi) / (2.0 * pi));
        if band(prev_phase) != band(phase) {
            let target = if phase < prev_phase {
                band(prev_phase) * 2.0 * pi - pi
            } else {
                band(phase) * 2.0 * pi - pi
            };
            let t = if phase != prev_phase {
                ((target - prev_phase) / (phase - prev_phase)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mg = libm::exp(libm::log(prev_mag) + t * (libm::log(mag) - libm::log(prev_mag)));
            let db = libm::fabs(20.0 * libm::log10(mg));
            if db < m.gain_margin_db {
                m.gain_margin_db = db;
                m.phase_crossover_radps = prev_w * libm::pow(w / prev_w, t);
            }
        }
        prev_w = w;
        prev_mag = mag;
        prev_phase = phase;
    }
    // Nyquist: along w > 0 the arg of 1 + L must change by +pi/2 with an integrator (the
    // indentation around s = 0 contributes -pi) and by 0 without, for no closed-loop RHP pole.
    let expected = if integrator { 0.5 * pi } else { 0.0 };
    m.stable = libm::fabs((rd_phase - rd_start) - expected) < 0.5 * pi;
    m
}

/// Margins of the position loop of `model` with `ctrl`, swept over 1e-4 .. 20 000 rad/s.
pub fn margins(model: &LoopPlantModel, ctrl: &LoopController) -> Margins {
    margins_of(
        |w| loop_gain(model, ctrl, w),
        1e-4,
        20_000.0,
        8000,
        ctrl.gains.ki_per_s > 0.0,
    )
}

/// PID gains for a first-order closed loop of bandwidth `bandwidth_radps` (see the module docs),
/// with integral gain `ki_per_s`. `kp` is clamped at zero where the road stiffness alone exceeds
/// what the bandwidth needs.
pub fn design_gains(
    vehicle: &VehicleParameters,
    feedback_stiffness_nm_per_rad: f64,
    bandwidth_radps: f64,
    ki_per_s: f64,
) -> PidGains {
    let j = vehicle.column_inertia_kg_m2;
    let c = vehicle.column_damping_nm_s_per_rad;
    let k = feedback_stiffness_nm_per_rad;
    PidGains {
        kp: (c * bandwidth_radps / k - 1.0).max(0.0),
        ki_per_s,
        kd_s: j * bandwidth_radps / k,
    }
}

/// Everything `steerfeel tune --speed-kph V` reports at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TuneReport {
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Feedback stiffness k_fb, Nm/rad.
    pub feedback_stiffness_nm_per_rad: f64,
    /// The calibration's scheduled gains (Table 2 by default).
    pub scheduled: PidGains,
    /// Their margins, hands off.
    pub scheduled_margins_hands_off: Margins,
    /// Their margins, relaxed hands on.
    pub scheduled_margins_hands_on: Margins,
    /// Gains designed for the requested bandwidth.
    pub designed: PidGains,
    /// Their margins, hands off.
    pub designed_margins_hands_off: Margins,
    /// Their margins, relaxed hands on.
    pub designed_margins_hands_on: Margins,
}

/// Analyses the scheduled gains and designs gains for `bandwidth_radps` at `speed_mps`.
pub fn tune(
    cal: &Calibration,
    vehicle: &VehicleParameters,
    speed_mps: f64,
    bandwidth_radps: f64,
    dt_s: f64,
) -> TuneReport {
    let ctrl = LoopController::from_calibration(cal, speed_mps);
    let off = LoopPlantModel::new(*vehicle, speed_mps, Hands::Off, dt_s);
    let on = LoopPlantModel::new(*vehicle, speed_mps, Hands::RELAXED, dt_s);
    let designed = design_gains(
        vehicle,
        ctrl.feedback_stiffness_nm_per_rad,
        bandwidth_radps,
        ctrl.gains.ki_per_s,
    );
    let dctrl = LoopController {
        gains: designed,
        ..ctrl
    };
    TuneReport {
        speed_mps,
        feedback_stiffness_nm_per_rad: ctrl.feedback_stiffness_nm_per_rad,
        scheduled: ctrl.gains,
        scheduled_margins_hands_off: margins(&off, &ctrl),
        scheduled_margins_hands_on: margins(&on, &ctrl),
        designed,
        designed_margins_hands_off: margins(&off, &dctrl),
        designed_margins_hands_on: margins(&on, &dctrl),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn margins_of_a_known_loop() {
        // L = K/(s(s+1)(s+2)) with K = 1 (textbook):
        // phase crossover at w = sqrt(2), |L| = 1/6 -> GM = 20 log10 6 = 15.56 dB.
        let l = |w: f64| {
            let s = Complex::new(0.0, w);
            (s * (s + Complex::real(1.0)) * (s + Complex::real(2.0))).inv()
        };
        let m = margins_of(l, 1e-4, 100.0, 20_000, true);
        assert!(m.stable);
        assert!((m.gain_margin_db - 15.563).abs() < 0.01, "{m:?}");
        assert!((m.phase_crossover_radps - 2f64.sqrt()).abs() < 1e-3);
        // Gain crossover: |L| = 1 at w ~ 0.4457, PM = 180 - 90 - atan(w) - atan(w/2) ~ 53.4 deg.
        assert!((m.crossover_radps - 0.4457).abs() < 1e-3, "{m:?}");
        assert!((m.phase_margin_deg - 53.41).abs() < 0.1, "{m:?}");
        // K = 8 > 6 is unstable.
        let l8 = |w: f64| {
            let s = Complex::new(0.0, w);
            (s * (s + Complex::real(1.0)) * (s + Complex::real(2.0))).inv() * 8.0
        };
        assert!(!margins_of(l8, 1e-4, 100.0, 20_000, true).stable);
    }

    #[test]
    fn default_schedule_meets_margins_everywhere_hands_on_and_off() {
        // Issue 3: GM >= 6 dB and PM >= 45 deg across the schedule. Every 5 km/h, so the
        // interpolated gains between Table 2's points are covered too.
        let cal = Calibration::default();
        let p = VehicleParameters::paper();
        let mut kph = 0.0;
        while kph <= 140.0 {
            let v = kph / 3.6;
            let ctrl = LoopController::from_calibration(&cal, v);
            for hands in [Hands::Off, Hands::RELAXED] {
                let m = margins(&LoopPlantModel::new(p, v, hands, 0.001), &ctrl);
                assert!(m.stable, "{kph} km/h {hands:?}: unstable {m:?}");
                assert!(m.gain_margin_db >= 6.0, "{kph} km/h {hands:?}: {m:?}");
                assert!(m.phase_margin_deg >= 45.0, "{kph} km/h {hands:?}: {m:?}");
            }
            kph += 5.0;
        }
    }

    #[test]
    fn table2_standstill_point_is_why_the_default_differs_there() {
        // Documented deviation: Table 2's 0 km/h gains on this plant have too little phase margin.
        let mut cal = Calibration::default();
        cal.position_loop.kp[0] = crate::calibration::TABLE2_KP[0];
        cal.position_loop.kd_s[0] = crate::calibration::TABLE2_KD_S[0];
        let ctrl = LoopController::from_calibration(&cal, 0.0);
        let m = margins(
            &LoopPlantModel::new(VehicleParameters::paper(), 0.0, Hands::RELAXED, 0.001),
            &ctrl,
        );
        assert!(m.phase_margin_deg < 45.0, "{m:?}");
    }

    #[test]
    fn designed_gains_give_the_requested_bandwidth() {
        // The design is exact for the bare column: check it on J s^2 + c s + k with the PD law,
        // closed loop T = k_fb (kd s + 1 + kp) / (J s^2 + (c + k_fb kd) s + k + k_fb kp) with k = k_fb.
        let p = VehicleParameters::paper();
        for (k, wb) in [(10.0, 160.0), (30.0, 100.0), (35.0, 200.0)] {
            let g = design_gains(&p, k, wb, 0.0);
            let (j, c) = (p.column_inertia_kg_m2, p.column_damping_nm_s_per_rad);
            let t = |w: f64| {
                let s = Complex::new(0.0, w);
                (s * (k * g.kd_s) + Complex::real(k * (1.0 + g.kp)))
                    / (s * s * j + s * (c + k * g.kd_s) + Complex::real(k + k * g.kp))
            };
            assert!((t(1e-3).abs() - 1.0).abs() < 1e-6);
            // First order: |T(j wb)| = 1/sqrt(2).
            assert!(
                (t(wb).abs() - core::f64::consts::FRAC_1_SQRT_2).abs() < 1e-6,
                "{k} {wb} {}",
                t(wb).abs()
            );
        }
        // On the full model, hands on, the crossover of the designed loop lands near the request.
        let cal = Calibration::default();
        let r = tune(&cal, &p, 100.0 / 3.6, 160.0, 0.001);
        let wc = r.designed_margins_hands_on.bandwidth_radps;
        assert!((wc / 160.0 - 1.0).abs() < 0.15, "{wc}");
        assert!(r.designed_margins_hands_on.phase_margin_deg >= 45.0);
    }
}
