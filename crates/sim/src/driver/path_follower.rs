//! The path-following torque driver: a two-point visual steering model (Salvucci & Gray 2004)
//! behind a reaction delay, a neuromuscular arm that turns the intended steering-wheel angle
//! into torque on the rim, and a speed choice from a lateral-acceleration tolerance.
//!
//! Steering law. Salvucci & Gray write the steering rate as
//! `dphi/dt = k_far dtheta_far/dt + k_near dtheta_near/dt + k_I theta_near`, with `theta_near`
//! the visual angle of a near point (about 8 m ahead) and `theta_far` that of a far point
//! (about 0.9 s ahead). Integrated, that is
//! `phi = k_far theta_far + k_near theta_near + k_I integral(theta_near)`, which is what this
//! model computes (it avoids differentiating the visual angles). Two changes, both so the same
//! model drives the low-speed course and 100 km/h weaves without retuning:
//! - the gains are scaled by what the driver knows of the car (`DriverContext`): the far-point
//!   term is pure pursuit, `k_far = G i_s 2 (L + K v^2) / d_far`, so on a steady arc it alone
//!   gives the steady-state steering angle `i_s (L + K v^2) / R` and closes the heading loop at
//!   `2 / t_preview` rad/s at any speed; the near gains are rates (1/s) times `(L + K v^2) / v`,
//!   the road-wheel angle per unit yaw-rate demand, so they too act alike at every speed;
//! - the near and far angles are measured against the angles those points would have if the
//!   car sat on the path at its projection, heading along the tangent. On a straight path
//!   each error is then `-(heading error + lateral offset / distance)`; without the reference
//!   the integral term drives `theta_near` to zero, which on an arc of radius R means cutting
//!   the corner by `d_near^2 / (2R)` (0.6 m on a 50 m radius), and a cruder reference (half
//!   the path's heading change, exact only on an arc) counter-steers at every clothoid.
//!
//! On top of the two points the driver anticipates: the steady-state angle
//! `i_s (L + K v^2) kappa` for the curvature half a preview time ahead (an internal model of
//! the car, not scaled by the style's steering gain), and it damps with the heading error
//! (path tangent minus direction of travel) and the yaw-rate error (felt yaw rate minus
//! `v kappa`), both perceived through vision and the vestibular sense.
//!
//! Arm. Two laws, chosen by `PathFollowerConfig::arm` ([`ArmModel`]; `docs/driver.md`): the
//! servo arm described next (the default), and the torque-aware impedance arm of
//! [`super::arm`], a grip-dependent spring and damper about the commanded angle with no
//! feedforward. Servo arm: the intended angle passes a neuromuscular lag (0.1 s in all: a 10 ms stage that
//! smooths the 100 Hz renewal of the intended angle, then a first-order 90 ms stage) and
//! becomes torque through arm stiffness and damping on the wheel,
//! `T_hand = K_arm (phi_cmd - theta_sw) + C_arm (dphi_cmd/dt - omega_sw) + g_ff T_felt`,
//! where `T_felt` is the torsion-bar torque the hands feel, low-passed; the feedforward lets the
//! same arm hold the wheel under light and under heavy assist. (With a steady command the
//! damping term is the `-C_arm omega_sw` of the usual arm model.) The loop is closed on path
//! error and angle, torque is only the arm's output, so the driver follows the same path
//! with heavier or lighter steering (checked with the assist scaled 0.3x and 3x).
//!
//! Parameters and sources (defaults of [`PathFollowerConfig`] and the style means of
//! [`StyleParams`]):
//!
//! | parameter | value | source / range |
//! |---|---|---|
//! | near point | 8 m, out to 0.5 s above 58 km/h | Salvucci & Gray 2004 (near point ~8 m) |
//! | far point (preview) | 0.8 / 0.9 / 1.05 s (aggr. / normal / cons.) | Salvucci & Gray 0.9 s; Sharp, Casanova & Symonds 2000 preview 0.5-1.5 s |
//! | reaction delay | 0.09 / 0.10 / 0.12 s | Salvucci & Gray 0.1 s; McRuer effective delay 0.1-0.3 s |
//! | neuromuscular lag | 0.1 s | McRuer & Jex 1967, Pick & Cole 2008 (2-3 Hz arm bandwidth) |
//! | arm stiffness, damping | 40 Nm/rad, 3 Nm s/rad | Pick & Cole 2006/2008 relaxed-grip arm impedance (tens of Nm/rad); about 2.3 Hz against the wheel and column |
//! | felt-torque feedforward | 0.8, through 0.1 s | internal model of the steering torque (Pick & Cole) |
//! | far-point gain | 0.5 x pure pursuit (`2 L (1 + K v^2 / L) / d_far`) | tuned |
//! | near-point gain | 0.5 rad/s heading-loop crossover | tuned; McRuer crossover 2-4 rad/s in all |
//! | near integral | 0.1 1/s^2 | tuned (Salvucci & Gray `k_I`) |
//! | heading damping | 2 rad/s crossover | tuned |
//! | yaw-rate damping | 0.6, falling as 1/v above 60 km/h | tuned; crossover adaptation (McRuer) |
//! | anticipation | 0.5 x preview (0.45 s for a normal driver) | covers delay + lag + vehicle lag (0.3-0.4 s) |
//! | lead equalization | off; `T_L = 1.55 (T_path(v) + 0.045 s) / g^2.5`, `T_I` 0.08 s | McRuer & Jex 1967 (lead cancels the controlled element's lag); 1.55 and 2.5 fitted to the crossover bar (`docs/driver.md`) |
//!
//! With these, in the real closed loop (column EPS, baseline controller), typical drivers of
//! all three styles drive the ISO 3888-1 double lane change at 60 km/h on mu 1 without a cone
//! (`tests/driver_closed_loop.rs`), at peak torques of 5-6 Nm, and stay stable on snow.

use super::arm::{self, ArmModel, GripConfig};
use super::context::DriverContext;
use super::delay_line::DelayLine;
use super::noise::ColoredNoise;
use super::speed_planner::SpeedPlanner;
use super::style_params::StyleParams;
use super::{Driver, DriverCommand, DriverObservation};
use crate::identification::SumOfSines;
use crate::scenario::path::{wrap_angle_rad, Path};
use serde::Serialize;

/// Fixed (non-style) parameters of the path-following driver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathFollowerConfig {
    /// Distance to the near point (Salvucci & Gray: about 8 m) at moderate speed.
    pub near_distance_m: f64,
    /// Near-point preview time: above `near_distance_m / near_time_s` the near point moves out
    /// with speed. At 100 km/h an 8 m near point makes the lateral-position loop too stiff for
    /// the driver's 0.3 s of delay and lag (the weave then resonates).
    pub near_time_s: f64,
    /// Smallest far-point distance, used at low speed; kept beyond the near point.
    pub min_far_distance_m: f64,
    /// Multiplier on the far-point (pure pursuit) gain.
    pub far_gain: f64,
    /// Heading gain: road-wheel angle per rad of heading error (path tangent minus yaw), as
    /// the heading-loop crossover it adds (rad/s), times `(L + K v^2) / v`. Damps the lateral
    /// position loop without stiffening it.
    pub heading_gain_per_s: f64,
    /// Yaw-rate damping: share of the yaw-rate error (felt yaw rate minus the path's
    /// `v * curvature`) taken off the road-wheel angle, as `(L + K v^2) / v` times it.
    pub yaw_rate_gain: f64,
    /// Above this speed the yaw-rate damping falls as `1 / v`: the car's yaw mode loses
    /// damping with speed and drifts down toward the frequencies the driver's delay limits,
    /// and drivers lower their gain there (McRuer's crossover adaptation).
    pub yaw_rate_gain_speed_mps: f64,
    /// Near-point proportional gain, as the heading-loop crossover it adds (rad/s), before the
    /// style gain.
    pub near_gain_per_s: f64,
    /// Near-point integral gain, as crossover times the integral corner (1/s^2).
    pub near_integral_gain_per_s2: f64,
    /// The near gains are scaled by `(L + K v^2) / v`; below this speed `v` is held here.
    pub min_gain_speed_mps: f64,
    /// Neuromuscular lag time constant.
    pub neuromuscular_lag_s: f64,
    /// Arm law: the old angle servo or the torque-aware impedance ([`ArmModel`]).
    pub arm: ArmModel,
    /// Servo arm only: arm stiffness on the wheel.
    pub arm_stiffness_nm_per_rad: f64,
    /// Servo arm only: arm damping on the wheel.
    pub arm_damping_nm_s_per_rad: f64,
    /// Servo arm only: share of the felt torsion-bar torque fed forward (< 1 for stability).
    pub torque_feedforward_gain: f64,
    /// Impedance arm only: damping and what sets the grip (the stiffnesses are the style's).
    pub grip: GripConfig,
    /// Low-pass time constant of the felt torque.
    pub felt_torque_lag_s: f64,
    /// Largest torque a driver puts on the rim.
    pub max_hand_torque_nm: f64,
    /// Correlation time of the steering noise.
    pub noise_correlation_s: f64,
    /// Low-pass time constant of the perceived body slip angle.
    pub slip_perception_lag_s: f64,
    /// Period at which the driver re-reads the road (vision); the arm runs at every step.
    /// 10 ms: far below the 0.1 s reaction delay, and it keeps the driver cheap at 1 kHz.
    pub perception_period_s: f64,
    /// Anticipation preview as a share of the style's far-point preview time: the curvature
    /// feedforward reads the path this far ahead, covering the delay and lags of the driver,
    /// steering and vehicle.
    pub anticipation_share: f64,
    /// Lead equalization `(T_L s + 1) / (T_I s + 1)` on the visual feedback (near and far
    /// point, heading), McRuer's adaptation: on or off.
    pub lead: bool,
    /// Lag of the steering system behind the commanded angle that the lead also cancels (servo
    /// arm, column and EPS: the phase of steering-wheel angle over command at 2.7 rad/s, less
    /// the neuromuscular lag, measured by the identification).
    pub lead_steering_lag_s: f64,
    /// `T_L = lead_scale (T_path(v) + lead_steering_lag_s) / g^lead_gain_exponent`, with
    /// `T_path` the car's path lag ([`crate::driver::context::PathLag`]) and `g` the style's
    /// steering gain. Fitted (see `docs/driver.md`).
    pub lead_scale: f64,
    /// See `lead_scale`: a driver steering with a lower gain crosses over lower, where more of
    /// the position loop's lag remains, and leads more. Fitted.
    pub lead_gain_exponent: f64,
    /// Lag time constant `T_I` of the equalization: the lead's high-frequency gain is
    /// `T_L / T_I`, and too much of it closes an unstable loop on heading rate.
    pub lead_lag_s: f64,
}

/// One step of the lead equalization `(T_L s + 1) / (T_I s + 1)` on `x`: with `state` the
/// input through `1 / (T_I s + 1)`, the output is `state + T_L d(state)/dt`. Off (`x` itself)
/// when `T_L` is 0.
fn lead_step(state: &mut f64, x: f64, dt_s: f64, lead_s: f64, lag_s: f64) -> f64 {
    if lead_s <= 0.0 {
        return x;
    }
    let t_i = lag_s.max(1e-3);
    *state += (1.0 - (-dt_s / t_i).exp()) * (x - *state);
    *state + lead_s * (x - *state) / t_i
}

/// Anticipation time for a preview time.
fn c_anticipation(preview_time_s: f64, config: &PathFollowerConfig) -> f64 {
    (config.anticipation_share * preview_time_s).max(0.0)
}

impl Default for PathFollowerConfig {
    /// The torque-aware driver: [`PathFollowerConfig::for_arm`] with the default arm,
    /// [`ArmModel::Impedance`].
    fn default() -> Self {
        PathFollowerConfig::for_arm(ArmModel::default())
    }
}

impl PathFollowerConfig {
    /// The driver for an arm law, tuned in the closed loop with the realistic plant and the
    /// baseline EPS controller (the module docs give the sources of each number;
    /// `docs/driver.md` the identification):
    /// - [`ArmModel::Impedance`], the torque-aware driver: McRuer's lead on (fading when the
    ///   car slides), yaw-rate damping 0.45;
    /// - [`ArmModel::Servo`], the earlier angle servo, exactly as it was (lead off, yaw-rate
    ///   damping 0.6), so that figures made with it can be reproduced.
    pub fn for_arm(arm: ArmModel) -> Self {
        let torque_aware = arm == ArmModel::Impedance;
        PathFollowerConfig {
            yaw_rate_gain: if torque_aware { 0.45 } else { 0.6 },
            arm,
            lead: torque_aware,
            ..PathFollowerConfig::base()
        }
    }

    /// The fields both arm laws share (as the servo driver has them).
    fn base() -> Self {
        PathFollowerConfig {
            near_distance_m: 8.0,
            near_time_s: 0.5,
            min_far_distance_m: 13.0,
            far_gain: 0.5,
            yaw_rate_gain: 0.6,
            yaw_rate_gain_speed_mps: 60.0 / 3.6,
            heading_gain_per_s: 2.0,
            near_gain_per_s: 0.5,
            near_integral_gain_per_s2: 0.1,
            min_gain_speed_mps: 3.0,
            neuromuscular_lag_s: 0.1,
            arm: ArmModel::Servo,
            arm_stiffness_nm_per_rad: 40.0,
            arm_damping_nm_s_per_rad: 3.0,
            torque_feedforward_gain: 0.8,
            felt_torque_lag_s: 0.1,
            grip: GripConfig::default(),
            max_hand_torque_nm: 40.0,
            noise_correlation_s: 0.5,
            slip_perception_lag_s: 0.1,
            perception_period_s: 0.01,
            anticipation_share: 0.5,
            lead: false,
            lead_steering_lag_s: 0.045,
            lead_scale: 1.55,
            lead_gain_exponent: 2.5,
            lead_lag_s: 0.08,
        }
    }
}

/// What the driver sees of the road at one instant (delayed by the reaction time).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Percept {
    /// Near-point angle minus the angle it would have on the path, tangent to it.
    near_error_rad: f64,
    /// Far-point visual angle minus the angle it would have from the path, tangent to it.
    far_error_rad: f64,
    /// Path curvature at the anticipation point.
    anticipated_curvature_1pm: f64,
    /// Path tangent heading minus vehicle heading.
    heading_error_rad: f64,
    /// Felt yaw rate minus the path's yaw rate at the current speed and station.
    yaw_rate_error_radps: f64,
    far_distance_m: f64,
    speed_mps: f64,
    station_m: f64,
}

/// What the intended angle and arm are doing, for logging and tests.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PathFollowerTerms {
    /// Station of the vehicle on the path.
    pub station_m: f64,
    /// Lateral offset from the path, positive left.
    pub lateral_offset_m: f64,
    /// Intended steering-wheel angle (before noise and the neuromuscular lag).
    pub intended_angle_rad: f64,
    /// Its anticipatory (curvature feedforward) part.
    pub anticipatory_rad: f64,
    /// Its far-point part.
    pub far_term_rad: f64,
    /// Its near-point proportional part.
    pub near_term_rad: f64,
    /// Its near-point integral part.
    pub integral_rad: f64,
    /// Its yaw-rate damping part.
    pub damping_rad: f64,
    /// Commanded angle after the lag (what the arm servoes to).
    pub commanded_angle_rad: f64,
    /// Hand torque.
    pub hand_torque_nm: f64,
    /// Grip of the impedance arm, 0 relaxed to 1 firm (0 with the servo arm).
    pub grip: f64,
    /// Identification forcing added to the intended angle (0 without one).
    pub forcing_rad: f64,
    /// Steering noise (remnant) added to the intended angle.
    pub noise_rad: f64,
    /// Speed the driver wants.
    pub target_speed_mps: f64,
}

/// The path-following torque driver.
#[derive(Debug, Clone)]
pub struct PathFollower {
    path: Path,
    config: PathFollowerConfig,
    style: StyleParams,
    ctx: DriverContext,
    planner: SpeedPlanner,
    delay: DelayLine<Percept>,
    noise: ColoredNoise,
    started: bool,
    /// Position at the previous step, for the direction of travel.
    last_position_m: Option<(f64, f64)>,
    /// Perceived body slip angle (direction of travel minus yaw), low-passed.
    slip_rad: f64,
    /// The latest road percept, held between perception instants.
    percept: Percept,
    /// Time since the road was last perceived.
    since_perception_s: f64,
    /// Steering noise, drawn at perception instants and held between them.
    noise_rad: f64,
    /// Step period the lag coefficients below were computed for.
    coefficient_dt_s: f64,
    /// Per-step coefficients of the neuromuscular lag and the felt-torque filter.
    lag_coefficients: (f64, f64),
    /// Per-step coefficient of the smoothing stage before the neuromuscular lag.
    smoothing_coefficient: f64,
    station_m: f64,
    /// Path piece of the last projection (where the next one starts its search).
    piece: usize,
    /// `((station, speed), target speed, acceleration demand)` for the last percept seen.
    speed_choice: ((f64, f64), f64, f64),
    integral_rad: f64,
    /// State of the lead equalization: the visual feedback through `1 / (T_I s + 1)`.
    lead_state_rad: f64,
    /// First stage of the neuromuscular lag.
    activation_rad: f64,
    commanded_rad: f64,
    felt_torque_nm: f64,
    /// Grip of the impedance arm (0 relaxed, 1 firm).
    grip: f64,
    /// Per-step coefficient of the grip lag.
    grip_coefficient: f64,
    /// Optional sum-of-sines added to the intended angle (loop identification).
    forcing: Option<SumOfSines>,
    /// Time since the start, for the forcing.
    time_s: f64,
    terms: PathFollowerTerms,
}

impl PathFollower {
    /// A driver of the given style on `path`, with steering noise from `seed`.
    pub fn new(
        path: Path,
        ctx: &DriverContext,
        style: &StyleParams,
        config: PathFollowerConfig,
        seed: u64,
    ) -> PathFollower {
        let planner = SpeedPlanner::new(
            &path,
            style.lateral_accel_tolerance_mps2,
            style.straight_speed_mps,
            style.max_accel_mps2,
            style.max_brake_mps2,
        );
        PathFollower {
            planner,
            delay: DelayLine::new(style.reaction_time_s, ctx.step_s),
            noise: ColoredNoise::new(style.steering_noise_rad, config.noise_correlation_s, seed),
            path,
            config,
            style: *style,
            ctx: *ctx,
            started: false,
            last_position_m: None,
            slip_rad: 0.0,
            percept: Percept::default(),
            since_perception_s: 0.0,
            noise_rad: 0.0,
            coefficient_dt_s: f64::NAN,
            lag_coefficients: (0.0, 0.0),
            smoothing_coefficient: 1.0,
            station_m: 0.0,
            piece: 0,
            speed_choice: ((f64::NAN, f64::NAN), 0.0, 0.0),
            integral_rad: 0.0,
            lead_state_rad: 0.0,
            activation_rad: 0.0,
            commanded_rad: 0.0,
            felt_torque_nm: 0.0,
            grip: 0.0,
            grip_coefficient: 0.0,
            forcing: None,
            time_s: 0.0,
            terms: PathFollowerTerms::default(),
        }
    }

    /// Adds `forcing` to the intended angle, where the driver's feedback paths join: with it the
    /// driver-vehicle loop can be identified broken at that point
    /// ([`crate::identification`]). The forcing is a known input, not part of the driver.
    pub fn with_intent_forcing(mut self, forcing: SumOfSines) -> PathFollower {
        self.forcing = Some(forcing);
        self
    }

    /// The terms of the last step.
    pub fn terms(&self) -> PathFollowerTerms {
        self.terms
    }

    /// The speed-choice part of the model.
    pub fn speed_planner(&self) -> &SpeedPlanner {
        &self.planner
    }

    /// Understeer factor `1 + K v^2 / L`, kept at or above 0.3 so an oversteering car above its
    /// critical speed does not flip the sign of the gains.
    fn understeer_factor(&self, speed_mps: f64) -> f64 {
        let v2 = speed_mps * speed_mps;
        (1.0 + self.ctx.understeer_gradient_rad_per_mps2 * v2 / self.ctx.wheelbase_m).max(0.3)
    }

    /// Direction the car is travelling in: the focus of expansion of the optical flow, which
    /// is what a driver aims with. It differs from the yaw angle by the body slip angle (about
    /// 1 deg at 0.2 g and 100 km/h); aiming with the yaw angle instead makes the model drift
    /// outward in every curve by an amount that feedback gains cannot tune away. Taken from
    /// the CG's motion since the last step; below walking pace, where that direction is
    /// ill-defined, the yaw angle. The slip part is low-passed (`slip_perception_lag_s`): a
    /// driver senses it from the flow over a moment, and an instant slip signal would feed the
    /// tyres' fast response straight back into the steering.
    fn direction_of_travel_rad(&mut self, obs: &DriverObservation, dt_s: f64) -> f64 {
        let previous = self.last_position_m.replace((obs.x_m, obs.y_m));
        let slip_now = match previous {
            Some((x0, y0)) if obs.speed_mps > 1.0 => {
                let (dx, dy) = (obs.x_m - x0, obs.y_m - y0);
                if dx.hypot(dy) > 1e-9 {
                    wrap_angle_rad(dy.atan2(dx) - obs.yaw_rad)
                } else {
                    0.0
                }
            }
            _ => 0.0,
        };
        let a = 1.0 - (-dt_s / self.config.slip_perception_lag_s.max(1e-6)).exp();
        self.slip_rad += a * (slip_now - self.slip_rad);
        obs.yaw_rad + self.slip_rad
    }

    fn perceive(&mut self, obs: &DriverObservation, dt_s: f64) -> Percept {
        let v = obs.speed_mps.max(0.0);
        let window = 5.0 + 2.0 * v * dt_s.max(0.0);
        let proj = if self.started {
            let (proj, piece) = self
                .path
                .project_local(obs.x_m, obs.y_m, self.piece, window);
            self.piece = piece;
            proj
        } else {
            let proj = self.path.project(obs.x_m, obs.y_m);
            self.piece = self.path.piece_at(proj.station_m);
            proj
        };
        self.station_m = proj.station_m;
        self.terms.station_m = proj.station_m;
        self.terms.lateral_offset_m = proj.lateral_offset_m;
        let here = self.path.point_at(proj.station_m);
        let travel = self.direction_of_travel_rad(obs, dt_s);
        let visual_angle = |p: &crate::scenario::path::PathPoint| {
            wrap_angle_rad((p.y_m - obs.y_m).atan2(p.x_m - obs.x_m) - travel)
        };
        let d_near = self.config.near_distance_m.max(v * self.config.near_time_s);
        let near = self.path.point_at(proj.station_m + d_near);
        let on_path_angle = |p: &crate::scenario::path::PathPoint| {
            wrap_angle_rad((p.y_m - here.y_m).atan2(p.x_m - here.x_m) - here.heading_rad)
        };
        let near_reference = on_path_angle(&near);
        let d_far = (v * self.style.preview_time_s)
            .max(self.config.min_far_distance_m)
            .max(d_near + 5.0);
        let far = self.path.point_at(proj.station_m + d_far);
        let far_reference = on_path_angle(&far);
        let anticipation_m = v * c_anticipation(self.style.preview_time_s, &self.config);
        Percept {
            near_error_rad: visual_angle(&near) - near_reference,
            far_error_rad: visual_angle(&far) - far_reference,
            anticipated_curvature_1pm: self.path.curvature_at(proj.station_m + anticipation_m),
            yaw_rate_error_radps: obs.yaw_rate_radps - v * here.curvature_1pm,
            heading_error_rad: wrap_angle_rad(here.heading_rad - travel),
            far_distance_m: d_far,
            speed_mps: v,
            station_m: proj.station_m,
        }
    }
}

impl Driver for PathFollower {
    fn step(&mut self, obs: &DriverObservation, dt_s: f64) -> DriverCommand {
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        let finite = [
            obs.x_m,
            obs.y_m,
            obs.yaw_rad,
            obs.speed_mps,
            obs.steering_wheel_angle_rad,
            obs.steering_wheel_rate_radps,
            obs.torsion_bar_torque_nm,
        ]
        .iter()
        .all(|v| v.is_finite());
        if !finite {
            // A broken sensor picture: let go rather than act on garbage.
            return DriverCommand::default();
        }
        self.since_perception_s += dt;
        if !self.started || self.since_perception_s >= self.config.perception_period_s - 1e-9 {
            let interval = if self.started {
                self.since_perception_s
            } else {
                dt
            };
            self.percept = self.perceive(obs, interval);
            self.noise_rad = self.noise.step(interval);
            self.since_perception_s = 0.0;
        }
        let seen = self.delay.push(self.percept);

        let c = &self.config;
        let i_s = self.ctx.steering_ratio;
        let g = self.style.steering_gain;
        // Road-wheel angle per rad/s of yaw-rate demand: (L + K v^2) / v, the inverse of the
        // steady-state yaw-rate gain. Multiplying a visual angle by a rate (1/s) and by this
        // gives a road-wheel angle whose heading-loop crossover is that rate, at any speed.
        let factor = self.understeer_factor(seen.speed_mps);
        let wheel_per_yaw_rate =
            self.ctx.wheelbase_m * factor / seen.speed_mps.max(c.min_gain_speed_mps);
        let k_far =
            c.far_gain * g * i_s * 2.0 * self.ctx.wheelbase_m * factor / seen.far_distance_m;
        let k_near = g * i_s * c.near_gain_per_s * wheel_per_yaw_rate;
        let k_int = g * i_s * c.near_integral_gain_per_s2 * wheel_per_yaw_rate;
        // Anticipation: the steady-state angle for the curvature just ahead.
        let anticipatory = i_s * self.ctx.wheelbase_m * factor * seen.anticipated_curvature_1pm;
        let yaw_rate_gain = c.yaw_rate_gain
            * (c.yaw_rate_gain_speed_mps / seen.speed_mps.max(c.min_gain_speed_mps)).min(1.0);
        let damping = -g * i_s * yaw_rate_gain * wheel_per_yaw_rate * seen.yaw_rate_error_radps;
        let heading = g * i_s * c.heading_gain_per_s * wheel_per_yaw_rate * seen.heading_error_rad;
        let visual = heading + k_far * seen.far_error_rad + k_near * seen.near_error_rad;
        if !self.started {
            self.lead_state_rad = visual;
        }
        let lead_s = if c.lead {
            let full = c.lead_scale
                * (self.ctx.path_lag.lag_s(seen.speed_mps) + c.lead_steering_lag_s)
                / g.max(0.1).powf(c.lead_gain_exponent);
            // The lead is adapted to the linear car: as the perceived body slip grows toward
            // `grip.full_slip_rad` (the car sliding) it fades to none, `T_L -> T_I`.
            let sliding = (self.slip_rad.abs() / c.grip.full_slip_rad.max(1e-6)).clamp(0.0, 1.0);
            c.lead_lag_s + (1.0 - sliding) * (full.max(c.lead_lag_s) - c.lead_lag_s)
        } else {
            0.0
        };
        let visual = lead_step(&mut self.lead_state_rad, visual, dt, lead_s, c.lead_lag_s);
        let proportional = anticipatory + damping + visual;
        if !self.started {
            // Take the wheel where it is: no jump in the intended angle at the first step.
            self.integral_rad = obs.steering_wheel_angle_rad - proportional;
            self.commanded_rad = obs.steering_wheel_angle_rad;
            self.activation_rad = obs.steering_wheel_angle_rad;
            self.felt_torque_nm = obs.torsion_bar_torque_nm;
            self.started = true;
        }
        self.integral_rad += k_int * seen.near_error_rad * dt;
        let intended = proportional + self.integral_rad;
        let forcing = self
            .forcing
            .as_ref()
            .map_or(0.0, |f| f.value_at(self.time_s));
        self.time_s += dt;
        let noisy = intended + self.noise_rad + forcing;

        if dt != self.coefficient_dt_s {
            // exp() only when the step changes: the runner's step is fixed.
            self.coefficient_dt_s = dt;
            let smoothing = c
                .perception_period_s
                .clamp(0.0, 0.5 * c.neuromuscular_lag_s);
            self.lag_coefficients = (
                1.0 - (-dt / (c.neuromuscular_lag_s - smoothing).max(1e-6)).exp(),
                1.0 - (-dt / c.felt_torque_lag_s.max(1e-6)).exp(),
            );
            self.smoothing_coefficient = 1.0 - (-dt / smoothing.max(1e-6)).exp();
            self.grip_coefficient = 1.0 - (-dt / c.grip.lag_s.max(1e-6)).exp();
        }
        let (a, b) = self.lag_coefficients;
        let previous = self.commanded_rad;
        // A short first stage (the perception period) smooths the steps in which the intended
        // angle is renewed, so the commanded rate stays continuous; the second stage carries
        // the rest of `neuromuscular_lag_s`.
        self.activation_rad += self.smoothing_coefficient * (noisy - self.activation_rad);
        self.commanded_rad += a * (self.activation_rad - self.commanded_rad);
        let commanded_rate = if dt > 0.0 {
            (self.commanded_rad - previous) / dt
        } else {
            0.0
        };
        let angle_error = self.commanded_rad - obs.steering_wheel_angle_rad;
        let rate_error = commanded_rate - obs.steering_wheel_rate_radps;
        let torque = match c.arm {
            ArmModel::Servo => {
                self.felt_torque_nm += b * (obs.torsion_bar_torque_nm - self.felt_torque_nm);
                c.arm_stiffness_nm_per_rad * angle_error
                    + c.arm_damping_nm_s_per_rad * rate_error
                    + c.torque_feedforward_gain * self.felt_torque_nm
            }
            ArmModel::Impedance => {
                // The wheel torque is felt only as the arm's deflection: nothing cancels it.
                let demand =
                    arm::grip_demand(obs.lateral_accel_mps2, self.slip_rad, &self.style, &c.grip);
                self.grip += self.grip_coefficient * (demand - self.grip);
                arm::impedance_torque_nm(angle_error, rate_error, self.grip, &self.style, &c.grip)
            }
        };
        let torque = torque.clamp(-c.max_hand_torque_nm, c.max_hand_torque_nm);

        // The delayed percept changes only at perception instants: plan speed only then.
        let key = (seen.station_m, seen.speed_mps);
        if self.speed_choice.0 != key {
            self.speed_choice = (
                key,
                self.planner.target_speed_mps(seen.station_m),
                self.planner.accel_cmd_mps2(seen.station_m, seen.speed_mps),
            );
        }
        let (_, target_speed, accel) = self.speed_choice;
        self.terms.intended_angle_rad = intended;
        self.terms.anticipatory_rad = anticipatory;
        self.terms.far_term_rad = k_far * seen.far_error_rad;
        self.terms.near_term_rad = k_near * seen.near_error_rad;
        self.terms.integral_rad = self.integral_rad;
        self.terms.damping_rad = damping;
        self.terms.commanded_angle_rad = self.commanded_rad;
        self.terms.hand_torque_nm = torque;
        self.terms.grip = self.grip;
        self.terms.forcing_rad = forcing;
        self.terms.noise_rad = self.noise_rad;
        self.terms.target_speed_mps = target_speed;
        DriverCommand {
            hand_torque_nm: torque,
            longitudinal_accel_cmd_mps2: accel,
        }
    }
}
