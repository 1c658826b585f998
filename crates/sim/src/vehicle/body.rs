//! Nonlinear single-track (bicycle) body dynamics with a longitudinal speed state and world pose,
//! blended into a kinematic model at parking speeds.
//!
//! At speed the body is the classic dynamic bicycle with Fiala tires. Below
//! [`KINEMATIC_BLEND_END_MPS`] it blends smoothly into the kinematic (no-slip) bicycle, whose yaw rate
//! is v tan(delta) / L: slip angles are undefined at standstill, and the dynamic equations would
//! divide by zero and chatter there.
//!
//! Each axle's slip angle lags its steady-state (kinematic) value over the tires' relaxation
//! length sigma: sigma d(alpha)/dt + u alpha = u alpha_ss, with u floored at
//! [`SLIP_SPEED_FLOOR_MPS`]; the lagged angle drives the Fiala force. A zero relaxation length
//! (every preset's default) is the instantaneous tire, computed exactly as before the lag.
//!
//! The tire forces come from static axle loads in pure lateral slip (the default), or, with
//! [`CombinedSlip`], from load transfer and combined slip: the longitudinal force then goes
//! through the tires too (`docs/plant.md`).

use super::combined_slip::{CombinedSlip, LoadInputs, LOAD_TRANSFER_LAG_S};
use super::params::{VehicleParams, GRAVITY_MPS2};
use super::tire::fiala_force_from_tan_n;
use steerfeel_core::SingleTrack;

/// Below this speed the body is purely kinematic.
pub const KINEMATIC_BLEND_START_MPS: f64 = 1.0;
/// Above this speed the body is purely dynamic.
pub const KINEMATIC_BLEND_END_MPS: f64 = 3.0;
/// Time constant with which the kinematic part pulls lateral velocity and yaw rate to their
/// no-slip values.
const KINEMATIC_TIME_CONSTANT_S: f64 = 0.02;
/// Lag of the achieved longitudinal acceleration behind its command (drivetrain and brakes).
const LONGITUDINAL_LAG_S: f64 = 0.25;
/// Floor on the speed used in slip-angle formulas and the tire lag (the kinematic blend owns
/// lower speeds; at the floor, the lag's time constant is sigma / 0.5 m/s, 1 s for 0.5 m).
pub const SLIP_SPEED_FLOOR_MPS: f64 = 0.5;

/// The road surface under the car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadSurface {
    /// Tire-road friction coefficient: 1.0 dry, 0.5 wet, 0.3 snow.
    pub mu: f64,
}

impl RoadSurface {
    /// Dry asphalt, mu 1.0.
    pub const DRY: RoadSurface = RoadSurface { mu: 1.0 };
    /// Wet asphalt, mu 0.5.
    pub const WET: RoadSurface = RoadSurface { mu: 0.5 };
    /// Packed snow, mu 0.3.
    pub const SNOW: RoadSurface = RoadSurface { mu: 0.3 };

    /// `dry`, `wet` or `snow` for the three named surfaces, `custom` for any other friction.
    pub fn name(self) -> &'static str {
        if self == Self::DRY {
            "dry"
        } else if self == Self::WET {
            "wet"
        } else if self == Self::SNOW {
            "snow"
        } else {
            "custom"
        }
    }
}

/// Body state: world pose, body-frame velocities, achieved longitudinal acceleration.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BodyState {
    /// World X of the CG.
    pub x_m: f64,
    /// World Y of the CG.
    pub y_m: f64,
    /// Heading, counter-clockwise from X.
    pub yaw_rad: f64,
    /// Longitudinal velocity (never negative: the car does not reverse).
    pub vx_mps: f64,
    /// Lateral velocity at the CG.
    pub vy_mps: f64,
    /// Yaw rate.
    pub yaw_rate_radps: f64,
    /// Static tire forces: the achieved longitudinal acceleration (a lagged, friction-limited
    /// command). Combined slip: the lagged acceleration demand, which the tires then deliver
    /// within their grip.
    pub ax_mps2: f64,
    /// Front axle slip angle as the tires see it, lagging the kinematic one over the relaxation
    /// length (unused, held, when the relaxation length is zero).
    pub front_slip_angle_rad: f64,
    /// Rear axle slip angle, as the front.
    pub rear_slip_angle_rad: f64,
    /// Combined slip: the body's longitudinal acceleration as the load transfer sees it, lagging
    /// the true one by [`LOAD_TRANSFER_LAG_S`] (held at 0 with static tire forces).
    pub load_transfer_ax_mps2: f64,
    /// Combined slip: the lateral acceleration as the load transfer sees it, as the longitudinal.
    pub load_transfer_ay_mps2: f64,
}

/// Time derivative of [`BodyState`] plus the forces behind it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BodyRates {
    /// d/dt of the state, field by field.
    pub d: BodyState,
    /// Lateral acceleration at the CG (what an accelerometer reads), dvy/dt + vx r.
    pub lateral_accel_mps2: f64,
    /// Longitudinal acceleration of the CG in the body frame, dvx/dt - r vy (the body's true
    /// acceleration from the forces on it; before the standstill clamp).
    pub longitudinal_accel_mps2: f64,
    /// Front axle load (static, or with load transfer).
    pub front_axle_load_n: f64,
    /// Combined slip: the front lateral force weighted by each wheel's remaining pneumatic-trail
    /// fraction, blended with its kinematic estimate (full trail) like the force; the aligning
    /// moment is this times the zero-slip trail. `None` with static tire forces (the trail then
    /// follows the slip angle, [`crate::vehicle::tire::pneumatic_trail_m`]).
    pub front_trail_weighted_force_n: Option<f64>,
    /// Front axle lateral force in the wheel frame, blended with its kinematic estimate.
    pub front_lateral_force_n: f64,
    /// Front slip angle the force comes from (the lagged one when the tires relax).
    pub front_slip_angle_rad: f64,
    /// Weight of the dynamic model, 0 (kinematic) to 1 (dynamic).
    pub dynamic_weight: f64,
    /// sin of the road-wheel angle (computed here anyway; the kingpin jacking torque needs it).
    pub sin_road_wheel_angle: f64,
}

/// Largest slip angle whose tangent the tire force takes (86 deg, far past full sliding).
const MAX_LAGGED_SLIP_RAD: f64 = 1.5;

/// An axle's slip angle as its tires see it, and how fast it moves.
struct RelaxedSlip {
    /// The angle, when it was computed (always with relaxation; without, only on demand).
    angle_rad: Option<f64>,
    /// Its tangent, what the Fiala force needs.
    tan: f64,
    /// d/dt of the lagged angle (0 without relaxation: the state is then unused).
    rate_radps: f64,
}

/// The lagged slip angle `lagged_rad` relaxing toward the steady-state one over
/// `relaxation_length_m` at `speed_mps`: sigma d(alpha)/dt = u (alpha_ss - alpha). Without
/// relaxation (zero length) the tire sees the steady-state slip itself, whose tangent
/// `steady_tan` gives without the angle `steady_angle`.
fn relaxed_slip(
    steady_angle: impl FnOnce() -> f64,
    steady_tan: impl FnOnce() -> f64,
    lagged_rad: f64,
    relaxation_length_m: f64,
    speed_mps: f64,
) -> RelaxedSlip {
    if relaxation_length_m > 0.0 {
        RelaxedSlip {
            angle_rad: Some(lagged_rad),
            // Beyond full sliding the force no longer depends on the angle; the clamp keeps the
            // tangent finite and of the right sign for a car sliding sideways.
            tan: lagged_rad
                .clamp(-MAX_LAGGED_SLIP_RAD, MAX_LAGGED_SLIP_RAD)
                .tan(),
            rate_radps: speed_mps / relaxation_length_m * (steady_angle() - lagged_rad),
        }
    } else {
        RelaxedSlip {
            angle_rad: None,
            tan: steady_tan(),
            rate_radps: 0.0,
        }
    }
}

/// Smooth 0..1 weight of the dynamic model at a speed (C1 smoothstep).
pub fn dynamic_weight(speed_mps: f64) -> f64 {
    let x = ((speed_mps - KINEMATIC_BLEND_START_MPS)
        / (KINEMATIC_BLEND_END_MPS - KINEMATIC_BLEND_START_MPS))
        .clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// d/dt of the achieved longitudinal acceleration: it lags the command, within the friction
/// limit. The only part of [`body_rates`] that depends on the acceleration command. With combined
/// slip (`combined`) the state is the demand, which the tires limit, so it is not clamped.
pub fn longitudinal_accel_rate(
    road: RoadSurface,
    s: &BodyState,
    ax_cmd_mps2: f64,
    combined: bool,
) -> f64 {
    if combined {
        return (ax_cmd_mps2 - s.ax_mps2) / LONGITUDINAL_LAG_S;
    }
    let ax_limit = 0.9 * road.mu * GRAVITY_MPS2;
    let ax_target = ax_cmd_mps2.clamp(-ax_limit, ax_limit);
    (ax_target - s.ax_mps2) / LONGITUDINAL_LAG_S
}

/// Body derivatives for a front road-wheel angle and a longitudinal acceleration command, with
/// static tire forces (`combined` `None`) or load transfer and combined slip.
pub fn body_rates(
    p: &VehicleParams,
    road: RoadSurface,
    s: &BodyState,
    road_wheel_angle_rad: f64,
    ax_cmd_mps2: f64,
    combined: Option<&CombinedSlip>,
) -> BodyRates {
    let m = p.mass_kg;
    let (lf, lr) = (p.cg_to_front_axle_m, p.cg_to_rear_axle_m);
    let l = lf + lr;
    let delta = road_wheel_angle_rad;
    let (fz_f, fz_r) = (p.front_axle_load_n(), p.rear_axle_load_n());
    let vx = s.vx_mps.max(0.0);
    let vx_slip = vx.max(SLIP_SPEED_FLOOR_MPS);
    let w = dynamic_weight(vx);

    // Dynamic bicycle. The tires need tan(slip angle). Without relaxation: the rear slip angle
    // is -atan(y), so its tangent is -y; the front one is delta - atan(y), whose tangent follows
    // from the angle difference formula with tan(delta) from the sine and cosine already needed,
    // and only the front slip angle itself (for the pneumatic trail) costs an atan. With
    // relaxation the lagged angles are states and their tangents cost a tan each.
    let (sin_d, cos_d) = delta.sin_cos();
    let tan_d = sin_d / cos_d;
    let y_f = (s.vy_mps + lf * s.yaw_rate_radps) / vx_slip;
    let y_r = (s.vy_mps - lr * s.yaw_rate_radps) / vx_slip;
    let front = relaxed_slip(
        || delta - y_f.atan(),
        || (tan_d - y_f) / (1.0 + tan_d * y_f),
        s.front_slip_angle_rad,
        p.front_relaxation_length_m,
        vx_slip,
    );
    let rear = relaxed_slip(
        || -y_r.atan(),
        || -y_r,
        s.rear_slip_angle_rad,
        p.rear_relaxation_length_m,
        vx_slip,
    );
    let alpha_f = front.angle_rad.unwrap_or_else(|| delta - y_f.atan());
    // Tire forces: static loads in pure lateral slip, or load transfer and combined slip, where
    // the brake and drive forces (fxf, fxr, in the wheel frames) go through the tires as well.
    let (fxf, fyf, fxr, fyr, front_load_n, trail_weighted) = match combined {
        None => {
            let cf = p.front_cornering_stiffness_n_per_rad;
            let fyf = fiala_force_from_tan_n(front.tan, cf, road.mu, fz_f);
            let fyr = fiala_force_from_tan_n(
                rear.tan,
                p.rear_cornering_stiffness_n_per_rad,
                road.mu,
                fz_r,
            );
            (0.0, fyf, 0.0, fyr, fz_f, None)
        }
        Some(c) => {
            let inputs = LoadInputs {
                longitudinal_accel_mps2: s.load_transfer_ax_mps2,
                lateral_accel_mps2: s.load_transfer_ay_mps2,
                demand_mps2: s.ax_mps2,
            };
            let (f, r) = c.axle_forces(road.mu, front.tan, rear.tan, &inputs);
            (
                f.longitudinal_n,
                f.lateral_n,
                r.longitudinal_n,
                r.lateral_n,
                f.load_n,
                Some(f.trail_weighted_lateral_n),
            )
        }
    };
    let (dvy_dyn, dr_dyn) = if combined.is_some() {
        let front_y = fyf * cos_d + fxf * sin_d;
        (
            (front_y + fyr) / m - vx * s.yaw_rate_radps,
            (lf * front_y - lr * fyr) / p.yaw_inertia_kg_m2,
        )
    } else {
        (
            (fyf * cos_d + fyr) / m - vx * s.yaw_rate_radps,
            (lf * fyf * cos_d - lr * fyr) / p.yaw_inertia_kg_m2,
        )
    };

    // Kinematic bicycle: no slip, yaw rate v tan(delta) / L, CG side-slip from the rear axle.
    let r_kin = vx * tan_d / l;
    let vy_kin = lr * r_kin;
    let dvy_kin = (vy_kin - s.vy_mps) / KINEMATIC_TIME_CONSTANT_S;
    let dr_kin = (r_kin - s.yaw_rate_radps) / KINEMATIC_TIME_CONSTANT_S;
    // The front axle's share of the centripetal force, for the aligning torque at parking speed.
    let fyf_kin = m * lr / l * vx * r_kin;

    let dvy = w * dvy_dyn + (1.0 - w) * dvy_kin;
    let dr = w * dr_dyn + (1.0 - w) * dr_kin;

    // Longitudinal: the achieved acceleration lags the command, within the friction limit; with
    // combined slip the lagged demand goes through the tires, which deliver what their grip allows.
    let dax = longitudinal_accel_rate(road, s, ax_cmd_mps2, combined.is_some());
    let ax_body = if combined.is_some() {
        (fxf * cos_d + fxr - w * fyf * sin_d) / m
    } else {
        s.ax_mps2 - w * fyf * sin_d / m
    };
    let mut dvx = if combined.is_some() {
        ax_body + s.yaw_rate_radps * s.vy_mps
    } else {
        s.ax_mps2 + s.yaw_rate_radps * s.vy_mps - w * fyf * sin_d / m
    };
    if vx <= 0.0 && dvx < 0.0 {
        dvx = 0.0;
    }
    let ay_body = dvy + vx * s.yaw_rate_radps;
    let (d_lt_ax, d_lt_ay) = if combined.is_some() {
        (
            (ax_body - s.load_transfer_ax_mps2) / LOAD_TRANSFER_LAG_S,
            (ay_body - s.load_transfer_ay_mps2) / LOAD_TRANSFER_LAG_S,
        )
    } else {
        (0.0, 0.0)
    };
    let (sin_psi, cos_psi) = s.yaw_rad.sin_cos();
    BodyRates {
        d: BodyState {
            x_m: vx * cos_psi - s.vy_mps * sin_psi,
            y_m: vx * sin_psi + s.vy_mps * cos_psi,
            yaw_rad: s.yaw_rate_radps,
            vx_mps: dvx,
            vy_mps: dvy,
            yaw_rate_radps: dr,
            ax_mps2: dax,
            front_slip_angle_rad: front.rate_radps,
            rear_slip_angle_rad: rear.rate_radps,
            load_transfer_ax_mps2: d_lt_ax,
            load_transfer_ay_mps2: d_lt_ay,
        },
        lateral_accel_mps2: ay_body,
        longitudinal_accel_mps2: ax_body,
        front_axle_load_n: front_load_n,
        front_trail_weighted_force_n: trail_weighted.map(|t| w * t + (1.0 - w) * fyf_kin),
        front_lateral_force_n: w * fyf + (1.0 - w) * fyf_kin,
        front_slip_angle_rad: alpha_f,
        dynamic_weight: w,
        sin_road_wheel_angle: sin_d,
    }
}
