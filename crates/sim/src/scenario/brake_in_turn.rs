//! Braking in a turn, after ISO 7975 (open loop): the robot steers into a steady turn at the
//! lateral acceleration the road allows and holds the wheel there; after the turn has settled the
//! car brakes at a fixed deceleration demand, the steering wheel still held.
//!
//! The steering-wheel angle for the turn comes from the driver's linear model of the car
//! (delta = (L + K v^2) a_y / v^2, times the steering ratio); on a slippery road the tires give a
//! little less than the linear model, so the steady turn sits somewhat below the target. The run
//! ends before the speed falls to [`BRAKE_IN_TURN_END_SPEED_MPS`], where the body is fully dynamic.

use super::{check_range, Scenario, ScenarioError, ScenarioKind, SpeedControl};
use crate::driver::{AngleProfile, DriverContext, ProfileSegment};
use steerfeel_core::GRAVITY_MPS2;

/// Standard speed, 80 km/h.
pub const BRAKE_IN_TURN_SPEED_MPS: f64 = 80.0 / 3.6;
/// Standard deceleration demand.
pub const BRAKE_IN_TURN_DECEL_MPS2: f64 = 4.0;
/// Share of mu g the steady turn aims at: near the limit, with room left for the brakes to act
/// before the tires saturate (a choice, not from ISO 7975, which leaves the level to the tester).
pub const BRAKE_IN_TURN_LATERAL_SHARE: f64 = 0.7;
/// Steady-turn target of the standard scenario: the share of mu g on a dry road (mu 1).
pub const BRAKE_IN_TURN_LATERAL_ACCEL_MPS2: f64 = BRAKE_IN_TURN_LATERAL_SHARE * GRAVITY_MPS2;
/// Longest braking phase: the response in the first two seconds after the brakes come on (a
/// choice). With combined slip the `paper` car on dry starts to spin about 1.5 s into braking
/// (yaw rate 0.26 -> 0.8 rad/s after 2 s, `docs/plant.md`); longer runs reach parking speed
/// sideways, where the kinematic low-speed blend does not describe a sliding car.
pub const BRAKE_IN_TURN_BRAKING_S: f64 = 2.0;
/// The run ends before the deceleration demand could bring the speed below this.
pub const BRAKE_IN_TURN_END_SPEED_MPS: f64 = 5.0;
/// Straight, then the steering ramp, then the steady turn.
const STRAIGHT_S: f64 = 1.0;
const STEER_IN_S: f64 = 2.0;
const SETTLE_S: f64 = 4.0;
/// The analysis starts this long before the brakes come on (the steady turn's last second).
const STEADY_WINDOW_S: f64 = 1.0;

/// The steady-turn lateral acceleration that [`BRAKE_IN_TURN_LATERAL_SHARE`] of a road's grip
/// gives.
pub fn lateral_accel_for_mu_mps2(mu: f64) -> f64 {
    BRAKE_IN_TURN_LATERAL_SHARE * mu * GRAVITY_MPS2
}

/// The time at which the brakes come on.
pub const fn brake_onset_s() -> f64 {
    STRAIGHT_S + STEER_IN_S + SETTLE_S
}

/// Braking in a turn at `speed_mps`, turning at `lateral_accel_mps2` (left), then braking with
/// `decel_mps2`.
pub fn brake_in_turn(
    ctx: &DriverContext,
    speed_mps: f64,
    lateral_accel_mps2: f64,
    decel_mps2: f64,
) -> Result<Scenario, ScenarioError> {
    let v = check_range(speed_mps, "speed_mps", 10.0, 60.0, "between 10 and 60 m/s")?;
    let ay = check_range(
        lateral_accel_mps2,
        "lateral_accel_mps2",
        0.1,
        15.0,
        "between 0.1 and 15 m/s^2",
    )?;
    let decel = check_range(
        decel_mps2,
        "decel_mps2",
        0.1,
        15.0,
        "between 0.1 and 15 m/s^2",
    )?;
    let road_wheel_rad =
        (ctx.wheelbase_m + ctx.understeer_gradient_rad_per_mps2 * v * v) * ay / (v * v);
    let wheel_rad = road_wheel_rad * ctx.steering_ratio;
    let braking_s = BRAKE_IN_TURN_BRAKING_S.min((v - BRAKE_IN_TURN_END_SPEED_MPS) / decel);
    let onset = brake_onset_s();
    let profile = AngleProfile {
        start_time_s: STRAIGHT_S,
        start_angle_rad: 0.0,
        segments: vec![
            ProfileSegment::Ramp {
                duration_s: STEER_IN_S,
                to_angle_rad: wheel_rad,
            },
            ProfileSegment::Hold {
                duration_s: SETTLE_S + braking_s,
            },
        ],
    };
    let kph = (v * 3.6).round();
    Ok(Scenario {
        name: format!("brake-in-turn-{kph}kph"),
        description: format!(
            "ISO 7975 braking in a turn, robot: {ay:.2} m/s^2 turn at {kph} km/h, then {decel} m/s^2"
        ),
        duration_s: onset + braking_s,
        analysis_start_s: onset - STEADY_WINDOW_S,
        analysis_end_s: f64::INFINITY,
        speed_control: SpeedControl::CruiseThenBrake {
            speed_mps: v,
            brake_at_s: onset,
            decel_mps2: decel,
        },
        ..Scenario::robot_cruise(ScenarioKind::BrakeInTurn, v, profile, None)
    })
}
