//! Lateral-acceleration observer: a steady-state Kalman filter of the linear single-track model,
//! driven by the 1 kHz steering-wheel angle and corrected by the chassis bus's yaw rate and lateral
//! acceleration (see crates/core/README.md, "Signal estimates").
//!
//! ```text
//! x = [v_y, r, d_a, d_r, z_a, z_r]  body lateral velocity, yaw rate, two model-error states, and
//!                                   the low-passed a_y and r that the ECU reads
//! dv_y/dt = -(C_f + C_r)/(m u) v_y - ((l_f C_f - l_r C_r)/(m u) + u) r + C_f/m delta + d_a
//! dr/dt   = -(l_f C_f - l_r C_r)/(I_z u) v_y - (l_f^2 C_f + l_r^2 C_r)/(I_z u) r + l_f C_f/I_z delta + d_r
//! dd_a/dt = white noise, dd_r/dt = -d_r / T_r + white noise   (the tire forces' error against
//!                                   the linear model: a random walk and a Gauss-Markov process)
//! a_y = dv_y/dt + u r             (with d_a; the observer's output)
//! dz_a/dt = (a_y - z_a) / tau,  dz_r/dt = (r - z_r) / tau   (measured: z_a, z_r)
//! delta = theta / i_s             (the road-wheel angle from the estimated steering-wheel angle)
//! ```
//!
//! Why: the chassis bus delivers a_y every 20 ms with 0.13 m/s^2 of noise per frame. Fed straight
//! into the vehicle-motion loop, its frame steps become reference steps for the position loop and
//! then torque steps at the wheel; low-passed, its lag destabilizes the loop. The model predicts
//! a_y from the angle without lag; the measurements correct only the model's error, at the
//! bandwidth the noise allows. The model-error states make the estimate's steady state the
//! measurements' (on a low-grip road, with a tire stiffness that is not the nominal one), so the
//! vehicle loop still closes on what the car does.
//!
//! The filter is discretized by forward Euler at the controller period. The chassis samples are
//! held between frames and pass the ECU's low-pass `tau` (Euler too, so model and filter agree);
//! the update runs every period with the noise variance raised by the frame-to-period ratio, which
//! gives the same information rate as one update per frame. The
//! steady-state gains are computed once per speed breakpoint, by iterating the Riccati recursion in
//! [`ObserverGains::new`], and interpolated over speed on line.

use crate::error::CalibrationError;
use crate::table::Located;
use crate::validate::{check_fields, Fields};
use crate::vehicle::VehicleParameters;
use nalgebra::{Matrix2, SMatrix, SVector, Vector2};

/// Number of speed breakpoints of the gain schedule.
pub const OBSERVER_POINTS: usize = 9;

/// Speeds at which the steady-state gains are computed, m/s. The lowest is also the floor of the
/// speed the model runs at.
pub const OBSERVER_SPEEDS_MPS: [f64; OBSERVER_POINTS] =
    [3.0, 5.0, 8.0, 12.0, 17.0, 23.0, 30.0, 38.0, 46.0];

/// The observer's model and noise figures.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct LateralObserverCalibration {
    /// Whether the a_y estimate is the observer's (true) or the measurement itself.
    pub enabled: bool,
    /// Vehicle mass, kg (nominal).
    pub mass_kg: f64,
    /// Yaw moment of inertia, kg m^2 (nominal).
    pub yaw_inertia_kg_m2: f64,
    /// Centre of gravity to front axle, m.
    pub cg_to_front_axle_m: f64,
    /// Centre of gravity to rear axle, m.
    pub cg_to_rear_axle_m: f64,
    /// Front axle cornering stiffness, N/rad (nominal).
    pub front_cornering_stiffness_n_per_rad: f64,
    /// Rear axle cornering stiffness, N/rad (nominal).
    pub rear_cornering_stiffness_n_per_rad: f64,
    /// RMS noise of one lateral-acceleration frame, m/s^2.
    pub lateral_accel_noise_mps2: f64,
    /// RMS noise of one yaw-rate frame (its quantization step over sqrt 12), rad/s.
    pub yaw_rate_noise_radps: f64,
    /// Period of the chassis frames, s.
    pub frame_period_s: f64,
    /// Random-walk intensity of the lateral model error d_a, m/s^2 per sqrt(s).
    pub lateral_error_rate_mps2_per_sqrt_s: f64,
    /// Driving-noise intensity of the yaw model error d_r, rad/s^2 per sqrt(s).
    pub yaw_error_rate_radps2_per_sqrt_s: f64,
    /// Correlation time of the yaw model error d_r, s: it is a first-order Gauss-Markov process,
    /// not a random walk, because in a steady turn a_y = u r, so the two measurements pin down only
    /// one steady model error; with two random walks one combination would be unobservable and its
    /// covariance would grow without bound (no steady-state Kalman gain exists).
    pub yaw_error_time_constant_s: f64,
    /// Process noise of the lateral-velocity equation, m/s^2 per sqrt(s) (unmodelled transients).
    pub lateral_velocity_noise_mps2_per_sqrt_s: f64,
    /// Process noise of the yaw-rate equation, rad/s^2 per sqrt(s).
    pub yaw_rate_process_noise_radps2_per_sqrt_s: f64,
    /// Time constant of the first-order low-pass through which the ECU reads both chassis
    /// signals, s (at least two controller periods are used). It turns the held frames' staircase
    /// into ramps, so the corrections carry no frame-rate steps into the vehicle loop; the model
    /// carries the same low-pass, so the gains account for its lag.
    pub measurement_filter_s: f64,
    /// Mean age of a chassis sample when it is read, s: the bus latency plus half a frame. The
    /// innovation compares the measurement with the model's output this long ago (at most
    /// [`MAX_DELAY_STEPS`] periods).
    pub measurement_delay_s: f64,
}

impl LateralObserverCalibration {
    /// The observer of the vehicle `p`: its nominal single-track parameters, the chassis bus's
    /// noise figures (the RAV4 log's: 0.13 m/s^2 per a_y frame, yaw rate quantized at 0.244 deg/s,
    /// 50 Hz frames), and model-error rates chosen for a correction bandwidth of about 1-3 Hz
    /// (crates/core/README.md).
    pub fn for_vehicle(p: &VehicleParameters) -> Self {
        Self {
            enabled: true,
            mass_kg: p.mass_kg,
            yaw_inertia_kg_m2: p.yaw_inertia_kg_m2,
            cg_to_front_axle_m: p.cg_to_front_axle_m,
            cg_to_rear_axle_m: p.cg_to_rear_axle_m,
            front_cornering_stiffness_n_per_rad: p.front_cornering_stiffness_n_per_rad,
            rear_cornering_stiffness_n_per_rad: p.rear_cornering_stiffness_n_per_rad,
            lateral_accel_noise_mps2: 0.13,
            yaw_rate_noise_radps: 0.244_f64 * (core::f64::consts::PI / 180.0) / 3.464_101_615,
            frame_period_s: 0.02,
            lateral_error_rate_mps2_per_sqrt_s: 0.1,
            yaw_error_rate_radps2_per_sqrt_s: 0.1,
            yaw_error_time_constant_s: 1.0,
            lateral_velocity_noise_mps2_per_sqrt_s: 0.05,
            yaw_rate_process_noise_radps2_per_sqrt_s: 0.005,
            measurement_filter_s: 0.2,
            // 5 ms latency + 10 ms, half of a 20 ms frame.
            measurement_delay_s: 0.015,
        }
    }

    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        check_fields!(f, self,
            positive: mass_kg, yaw_inertia_kg_m2, cg_to_front_axle_m, cg_to_rear_axle_m,
                front_cornering_stiffness_n_per_rad, rear_cornering_stiffness_n_per_rad,
                lateral_accel_noise_mps2, yaw_rate_noise_radps, frame_period_s,
                yaw_error_time_constant_s;
            non_negative: lateral_error_rate_mps2_per_sqrt_s, yaw_error_rate_radps2_per_sqrt_s,
                lateral_velocity_noise_mps2_per_sqrt_s, yaw_rate_process_noise_radps2_per_sqrt_s,
                measurement_filter_s, measurement_delay_s;
        );
        Ok(())
    }
}

impl Default for LateralObserverCalibration {
    /// The `paper` vehicle's observer, switched off: a calibration written before the observer
    /// existed runs as it did.
    fn default() -> Self {
        Self {
            enabled: false,
            ..Self::for_vehicle(&VehicleParameters::paper())
        }
    }
}

/// `x^2`.
fn sq(x: f64) -> f64 {
    x * x
}

/// Longest measurement delay the observer compensates, periods.
pub const MAX_DELAY_STEPS: usize = 32;

/// Number of states.
const N: usize = 6;
type State = SVector<f64, N>;
type Square = SMatrix<f64, N, N>;
type Gain = SMatrix<f64, N, 2>;
type Output = SMatrix<f64, 1, N>;

/// The continuous model at speed `u` with measurement low-pass `tau`: (A, B, C, D) with input
/// delta and output a_y.
fn model(c: &LateralObserverCalibration, u: f64, tau: f64) -> (Square, State, Output, f64) {
    let (m, iz) = (c.mass_kg, c.yaw_inertia_kg_m2);
    let (lf, lr) = (c.cg_to_front_axle_m, c.cg_to_rear_axle_m);
    let (cf, cr) = (
        c.front_cornering_stiffness_n_per_rad,
        c.rear_cornering_stiffness_n_per_rad,
    );
    let a11 = -(cf + cr) / (m * u);
    let a12 = -(lf * cf - lr * cr) / (m * u);
    let a21 = -(lf * cf - lr * cr) / (iz * u);
    let a22 = -(lf * lf * cf + lr * lr * cr) / (iz * u);
    let d = cf / m;
    let w = 1.0 / tau;
    let m_r = 1.0 / c.yaw_error_time_constant_s;
    #[rustfmt::skip]
    let a = Square::from_row_slice(&[
        a11,     a12 - u, 1.0,   0.0, 0.0, 0.0,
        a21,     a22,     0.0,   1.0, 0.0, 0.0,
        0.0,     0.0,     0.0,   0.0, 0.0, 0.0,
        0.0,     0.0,     0.0,   -m_r, 0.0, 0.0,
        w * a11, w * a12, w,     0.0, -w,  0.0,
        0.0,     w,       0.0,   0.0, 0.0, -w,
    ]);
    let b = State::from_row_slice(&[d, lf * cf / iz, 0.0, 0.0, w * d, 0.0]);
    // a_y = dv_y/dt + u r.
    let c_row = Output::from_row_slice(&[a11, a12, 1.0, 0.0, 0.0, 0.0]);
    (a, b, c_row, d)
}

/// The measurements: the low-passed a_y and r.
fn measurement() -> SMatrix<f64, 2, N> {
    #[rustfmt::skip]
    let h = SMatrix::<f64, 2, N>::from_row_slice(&[
        0.0, 0.0, 0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ]);
    h
}

/// The measurement low-pass's time constant at period `dt_s`: at least two periods, so its Euler
/// step stays stable.
fn filter_time_constant(c: &LateralObserverCalibration, dt_s: f64) -> f64 {
    libm::fmax(c.measurement_filter_s, 2.0 * dt_s)
}

/// The steady-state Kalman gains over speed: `gains[2 i + j][k]` is the gain from measurement `j`
/// (a_y, r) to state `i` at `OBSERVER_SPEEDS_MPS[k]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverGains {
    gains: [[f64; OBSERVER_POINTS]; 2 * N],
    tau_s: f64,
    delay_steps: usize,
}

/// Most Riccati iterations per speed (30 s of filter time at 1 kHz).
const MAX_ITERATIONS: usize = 30_000;

impl ObserverGains {
    /// Iterates the Riccati recursion of the Euler-discretized model at period `dt_s` to its steady
    /// state at each breakpoint speed.
    pub fn new(c: &LateralObserverCalibration, dt_s: f64) -> Self {
        let tau_s = filter_time_constant(c, dt_s);
        let mut gains = [[0.0; OBSERVER_POINTS]; 2 * N];
        if c.enabled {
            for (k, &u) in OBSERVER_SPEEDS_MPS.iter().enumerate() {
                let g = steady_state_gain(c, u, tau_s, dt_s);
                for i in 0..N {
                    for j in 0..2 {
                        gains[2 * i + j][k] = g[(i, j)];
                    }
                }
            }
        }
        let delay = libm::round(c.measurement_delay_s / dt_s);
        let delay_steps = if delay >= MAX_DELAY_STEPS as f64 {
            MAX_DELAY_STEPS
        } else if delay >= 0.0 {
            delay as usize
        } else {
            0
        };
        Self {
            gains,
            tau_s,
            delay_steps,
        }
    }

    /// The gain at speed `u` (clamped to the breakpoints), interpolated entry by entry.
    fn at(&self, u: f64) -> Gain {
        let at = Located::new(&OBSERVER_SPEEDS_MPS, u);
        Gain::from_fn(|i, j| at.interp(&self.gains[2 * i + j]))
    }
}

/// The discrete filtering problem at speed `u`: (F, H, Q, R).
fn discrete_problem(
    c: &LateralObserverCalibration,
    u: f64,
    tau: f64,
    dt: f64,
) -> (Square, SMatrix<f64, 2, N>, Square, Matrix2<f64>) {
    let (a, _, _, _) = model(c, u, tau);
    let f = Square::identity() + a * dt;
    let mut q_diag = State::zeros();
    q_diag[0] = sq(c.lateral_velocity_noise_mps2_per_sqrt_s) * dt;
    q_diag[1] = sq(c.yaw_rate_process_noise_radps2_per_sqrt_s) * dt;
    q_diag[2] = sq(c.lateral_error_rate_mps2_per_sqrt_s) * dt;
    q_diag[3] = sq(c.yaw_error_rate_radps2_per_sqrt_s) * dt;
    // A held frame used at every period counts as frame/period independent samples.
    let frames = libm::fmax(c.frame_period_s / dt, 1.0);
    let r = Matrix2::from_diagonal(&Vector2::new(
        sq(c.lateral_accel_noise_mps2) * frames,
        sq(c.yaw_rate_noise_radps) * frames,
    ));
    (f, measurement(), Square::from_diagonal(&q_diag), r)
}

/// The Kalman gain `P H' (H P H' + R)^-1` of a predicted covariance `P`.
fn gain_of(p: &Square, h: &SMatrix<f64, 2, N>, r: &Matrix2<f64>) -> Option<Gain> {
    let s = h * p * h.transpose() + r;
    s.try_inverse().map(|s_inv| p * h.transpose() * s_inv)
}

/// Most doublings: each doubles the horizon, so 64 is far beyond any convergence.
const MAX_DOUBLINGS: usize = 64;

/// The steady-state gain, from the doubling's covariance ([`doubled_covariance`]), or from the
/// recursion if the doubling cannot finish.
fn steady_state_gain(c: &LateralObserverCalibration, u: f64, tau: f64, dt: f64) -> Gain {
    let (_, h, _, r) = discrete_problem(c, u, tau, dt);
    doubled_covariance(c, u, tau, dt)
        .and_then(|p| gain_of(&p, &h, &r))
        .unwrap_or_else(|| iterated_gain(c, u, tau, dt))
}

/// The steady predicted covariance from the structure-preserving doubling algorithm on the
/// filtering Riccati equation `P = F P F' - F P H' (H P H' + R)^-1 H P F' + Q` (the control form
/// with A = F', B = H'): `A <- A W^-1 A`, `G <- G + A W^-1 G A'`, `X <- X + A' X W^-1 A`,
/// `W = I + G X`, from `A = F'`, `G = H' R^-1 H`, `X = Q`. `X` converges to `P` in a few dozen
/// doublings instead of the recursion's thousands of steps. `None` if a step cannot be taken or it
/// does not converge.
fn doubled_covariance(c: &LateralObserverCalibration, u: f64, tau: f64, dt: f64) -> Option<Square> {
    let (f, h, q, r) = discrete_problem(c, u, tau, dt);
    let r_inv = r.try_inverse()?;
    let mut a = f.transpose();
    let mut g = h.transpose() * r_inv * h;
    let mut x = q;
    for _ in 0..MAX_DOUBLINGS {
        let w_inv = (Square::identity() + g * x).try_inverse()?;
        let next_x = x + a.transpose() * x * w_inv * a;
        let next_g = g + a * w_inv * g * a.transpose();
        a = a * w_inv * a;
        let change = (next_x - x).abs().max();
        x = (next_x + next_x.transpose()) * 0.5;
        g = (next_g + next_g.transpose()) * 0.5;
        if !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        if change <= 1.0e-13 * x.abs().max() {
            return Some(x);
        }
    }
    None
}

/// The steady-state gain by iterating the Riccati recursion (the reference the doubling is
/// checked against, and its fallback).
fn iterated_gain(c: &LateralObserverCalibration, u: f64, tau: f64, dt: f64) -> Gain {
    let (f, h, q, r) = discrete_problem(c, u, tau, dt);
    let mut p = Square::identity();
    let mut gain = Gain::zeros();
    for n in 0..MAX_ITERATIONS {
        let Some(k) = gain_of(&p, &h, &r) else {
            break;
        };
        let p_post = (Square::identity() - k * h) * p;
        p = f * p_post * f.transpose() + q;
        // Symmetrize against round-off.
        p = (p + p.transpose()) * 0.5;
        let change = (k - gain).abs().max();
        gain = k;
        if n > 100 && change < 1.0e-13 * (1.0 + gain.abs().max()) {
            break;
        }
    }
    gain
}

/// The observer's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralObserverState {
    /// [v_y, r, d_a, d_r, z_a, z_r].
    x: [f64; N],
    /// The ECU's low-passed measurements [a_y, r].
    filtered: [f64; 2],
    /// The model's measured outputs [z_a, z_r] of the last [`MAX_DELAY_STEPS`] periods, a ring.
    history: [[f64; 2]; MAX_DELAY_STEPS],
    /// Where the next entry of `history` goes.
    head: usize,
}

impl Default for LateralObserverState {
    fn default() -> Self {
        Self {
            x: [0.0; N],
            filtered: [0.0; 2],
            history: [[0.0; 2]; MAX_DELAY_STEPS],
            head: 0,
        }
    }
}

impl LateralObserverState {
    /// Starts in the linear model's steady turn at the angle, with no model error and the
    /// low-passed measurements at the model's values; the error states converge within the
    /// correction bandwidth.
    pub fn new(
        c: &LateralObserverCalibration,
        steering_ratio: f64,
        angle_rad: f64,
        speed_mps: f64,
    ) -> Self {
        let u = libm::fabs(speed_mps).max(OBSERVER_SPEEDS_MPS[0]);
        let (a, b, c_row, d) = model(c, u, 1.0);
        let delta = angle_rad / steering_ratio;
        let a2 = Matrix2::new(a[(0, 0)], a[(0, 1)], a[(1, 0)], a[(1, 1)]);
        let b2 = Vector2::new(b[0], b[1]);
        let x2 = a2
            .try_inverse()
            .map_or(Vector2::zeros(), |inv| -(inv * b2) * delta);
        let a_y = c_row[0] * x2[0] + c_row[1] * x2[1] + d * delta;
        Self {
            x: [x2[0], x2[1], 0.0, 0.0, a_y, x2[1]],
            filtered: [a_y, x2[1]],
            history: [[a_y, x2[1]]; MAX_DELAY_STEPS],
            head: 0,
        }
    }

    /// One step: low-pass the held a_y and yaw-rate frames, predict with the angle, correct;
    /// returns the a_y estimate, m/s^2.
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        c: &LateralObserverCalibration,
        gains: &ObserverGains,
        steering_ratio: f64,
        angle_rad: f64,
        speed_mps: f64,
        lateral_accel_mps2: f64,
        yaw_rate_radps: f64,
        dt_s: f64,
    ) -> f64 {
        let k = dt_s / gains.tau_s;
        self.filtered[0] += k * (lateral_accel_mps2 - self.filtered[0]);
        self.filtered[1] += k * (yaw_rate_radps - self.filtered[1]);
        let u = libm::fabs(speed_mps).max(OBSERVER_SPEEDS_MPS[0]);
        let (a, b, c_row, d) = model(c, u, gains.tau_s);
        let delta = angle_rad / steering_ratio;
        let x = State::from(self.x);
        let predicted = x + (a * x + b * delta) * dt_s;
        // The model's measured outputs `delay_steps` periods ago (this period's when 0).
        let now = [predicted[4], predicted[5]];
        let then = if gains.delay_steps == 0 {
            now
        } else {
            self.history[(self.head + MAX_DELAY_STEPS - gains.delay_steps) % MAX_DELAY_STEPS]
        };
        self.history[self.head] = now;
        self.head = (self.head + 1) % MAX_DELAY_STEPS;
        let innovation = Vector2::from(self.filtered) - Vector2::from(then);
        let corrected = predicted + gains.at(u) * innovation;
        self.x = corrected.into();
        (c_row * corrected)[0] + d * delta
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SingleTrack;

    const DT: f64 = 0.001;
    const RATIO: f64 = 16.0;

    fn observer() -> (LateralObserverCalibration, ObserverGains) {
        let c = LateralObserverCalibration::for_vehicle(&VehicleParameters::paper());
        let g = ObserverGains::new(&c, DT);
        (c, g)
    }

    /// The doubling solves the Riccati equation (its residual is at round-off) and agrees with
    /// the slowly converging recursion to the recursion's own accuracy.
    #[test]
    fn the_doubled_gain_solves_the_riccati_equation_and_matches_the_recursion() {
        let c = LateralObserverCalibration::for_vehicle(&VehicleParameters::paper());
        for u in OBSERVER_SPEEDS_MPS {
            let tau = filter_time_constant(&c, DT);
            let (f, h, q, r) = discrete_problem(&c, u, tau, DT);
            let p = doubled_covariance(&c, u, tau, DT).expect("the doubling converges");
            let k = gain_of(&p, &h, &r).expect("invertible");
            let next = f * (Square::identity() - k * h) * p * f.transpose() + q;
            let residual = (next - p).abs().max() / p.abs().max();
            let i = iterated_gain(&c, u, tau, DT);
            let off = (k - i).abs().max() / i.abs().max();
            std::eprintln!("{u} m/s: residual {residual:.1e}, doubling vs recursion {off:.1e}");
            assert!(residual < 1e-10, "{u} m/s: Riccati residual {residual}");
            assert!(off < 1e-5, "{u} m/s: doubling off the recursion by {off}");
        }
    }

    #[test]
    fn a_steady_turn_settles_on_the_single_track_steady_state() {
        let (c, g) = observer();
        let p = VehicleParameters::paper();
        for u in [8.0, 20.0, 35.0] {
            let delta = 0.01;
            // The textbook steady state (single_track.rs), not the observer's own model.
            let a_y = p.lateral_accel_gain_mps2_per_rad(u) * delta;
            let r = p.yaw_rate_gain_per_s(u) * delta;
            let mut s = LateralObserverState::new(&c, RATIO, 0.0, u);
            let mut est = 0.0;
            for _ in 0..20_000 {
                est = s.update(&c, &g, RATIO, delta * RATIO, u, a_y, r, DT);
            }
            assert!((est - a_y).abs() < 1e-3 * a_y, "{u} m/s: {est} vs {a_y}");
        }
    }

    #[test]
    fn a_model_error_is_absorbed_so_the_estimate_settles_on_the_measurement() {
        // A car whose tires give 20 % less than the linear model (a low-grip road): the
        // measurements are 0.8 of the model's steady state.
        let (c, g) = observer();
        let p = VehicleParameters::paper();
        let (u, delta) = (25.0, 0.02);
        let a_y = 0.8 * p.lateral_accel_gain_mps2_per_rad(u) * delta;
        let mut s = LateralObserverState::new(&c, RATIO, delta * RATIO, u);
        let mut est = 0.0;
        for _ in 0..30_000 {
            est = s.update(&c, &g, RATIO, delta * RATIO, u, a_y, a_y / u, DT);
        }
        assert!((est - a_y).abs() < 0.01 * a_y, "{est} vs {a_y}");
    }

    #[test]
    fn frame_noise_is_attenuated_and_spread_without_steps() {
        let (c, g) = observer();
        let u = 25.0;
        let mut s = LateralObserverState::new(&c, RATIO, 0.0, u);
        // A deterministic +-0.13 m/s^2 pattern, held for 20 ms frames (the bus's noise figure).
        let noise = |frame: usize| {
            0.13 * if (frame * 7 + frame / 3).is_multiple_of(2) {
                1.0
            } else {
                -1.0
            }
        };
        let (mut sum_sq, mut n, mut largest_step) = (0.0, 0, 0.0f64);
        let mut last = 0.0;
        for i in 0..20_000 {
            let est = s.update(&c, &g, RATIO, 0.0, u, noise(i / 20), 0.0, DT);
            if i > 5_000 {
                sum_sq += est * est;
                n += 1;
                largest_step = largest_step.max((est - last).abs());
            }
            last = est;
        }
        let rms = (sum_sq / n as f64).sqrt();
        // The raw signal is 0.13 RMS and steps by up to 0.26 per frame.
        assert!(rms < 0.13 / 5.0, "rms {rms}");
        assert!(largest_step < 0.26 / 200.0, "largest step {largest_step}");
    }

    /// The linear single-track model, integrated here by RK4 at 0.1 ms (independently of the
    /// observer's Euler model): returns (a_y, r) after advancing by `dt`.
    fn truth_step(
        p: &VehicleParameters,
        iz: f64,
        u: f64,
        x: &mut [f64; 2],
        delta: f64,
        dt: f64,
    ) -> (f64, f64) {
        let (m, lf, lr) = (p.mass_kg, p.cg_to_front_axle_m, p.cg_to_rear_axle_m);
        let (cf, cr) = (
            p.front_cornering_stiffness_n_per_rad,
            p.rear_cornering_stiffness_n_per_rad,
        );
        let forces = |vy: f64, r: f64| {
            let ff = cf * (delta - (vy + lf * r) / u);
            let fr = cr * (-(vy - lr * r) / u);
            (ff, fr)
        };
        let deriv = |vy: f64, r: f64| {
            let (ff, fr) = forces(vy, r);
            ((ff + fr) / m - u * r, (lf * ff - lr * fr) / iz)
        };
        let h = dt / 10.0;
        for _ in 0..10 {
            let k1 = deriv(x[0], x[1]);
            let k2 = deriv(x[0] + 0.5 * h * k1.0, x[1] + 0.5 * h * k1.1);
            let k3 = deriv(x[0] + 0.5 * h * k2.0, x[1] + 0.5 * h * k2.1);
            let k4 = deriv(x[0] + h * k3.0, x[1] + h * k3.1);
            x[0] += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            x[1] += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        }
        let (ff, fr) = forces(x[0], x[1]);
        ((ff + fr) / m, x[1])
    }

    #[test]
    fn a_2_hz_steer_is_tracked_without_the_lag_of_its_measurements() {
        // The bus delivers a_y and r every 20 ms, 5 ms late; the observer reads them through its
        // 0.2 s low-pass, which alone would lag 2 Hz by 68 deg. The model carries the phase.
        let (c, g) = observer();
        let p = VehicleParameters::paper();
        let u = 22.0;
        let w = 2.0 * core::f64::consts::PI * 2.0;
        let mut x = [0.0; 2];
        let mut s = LateralObserverState::new(&c, RATIO, 0.0, u);
        let mut frame = (0.0, 0.0);
        let mut history = std::vec::Vec::new();
        let (mut tt, mut te, mut ee) = (0.0, 0.0, 0.0);
        let (mut ts, mut tc, mut es, mut ec) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..10_000 {
            let t = i as f64 * DT;
            let delta = 0.01 * libm::sin(w * t);
            let (a_y, r) = truth_step(&p, 1536.7, u, &mut x, delta, DT);
            history.push((a_y, r));
            if i % 20 == 0 && i >= 5 {
                frame = history[i - 5];
            }
            let est = s.update(&c, &g, RATIO, delta * RATIO, u, frame.0, frame.1, DT);
            if i >= 5_000 {
                // Whole cycles (2 Hz: 500 steps each).
                tt += a_y * a_y;
                te += a_y * est;
                ee += est * est;
                ts += a_y * libm::sin(w * t);
                tc += a_y * libm::cos(w * t);
                es += est * libm::sin(w * t);
                ec += est * libm::cos(w * t);
            }
        }
        let gain = libm::sqrt(ee / tt);
        let phase_deg = (libm::atan2(ec, es) - libm::atan2(tc, ts)).to_degrees();
        assert!((gain - 1.0).abs() < 0.05, "gain {gain}");
        assert!(phase_deg.abs() < 5.0, "phase {phase_deg} deg");
        assert!(te > 0.0);
    }
}
