//! The column prediction (`Prediction::ColumnHeldTorsionBar`) on the independent RK4 plant of
//! `common`: the column angle follows a step whether a stiff servo holds the steering wheel (a
//! steering robot: the torsion bar then adds its full stiffness to the column's load) or the wheel
//! is let go (the wheel then follows the column), settling without overshoot and within the limits.

mod common;

use common::Plant;
use steerfeel_mpc::{MpcConfig, MpcInput, MpcTracker, Prediction, QpPolicy, SteeringModel};

/// Runs 600 ms tracking a column-angle step to `target_rad` from rest, with `hand(plant)` the
/// torque on the rim; returns the column angle per step.
fn column_step(target_rad: f64, hand: impl Fn(&Plant) -> f64) -> Vec<f64> {
    let config = MpcConfig {
        prediction: Prediction::ColumnHeldTorsionBar,
        qp_policy: QpPolicy::WhenConstrained,
        ..MpcConfig::default()
    };
    let mut mpc = MpcTracker::new(config, SteeringModel::default()).unwrap();
    let mut plant = Plant::new(20.0);
    let mut previous = 0.0;
    let mut column = Vec::new();
    for _ in 0..600 {
        let out = mpc.step(&MpcInput {
            target_angle_rad: target_rad,
            target_rate_radps: 0.0,
            steering_wheel_angle_rad: plant.x[0],
            steering_wheel_rate_radps: plant.x[1],
            torsion_bar_torque_nm: plant.torsion_bar_torque(),
            held_torsion_bar_torque_nm: None,
            speed_mps: plant.speed_mps,
            previous_assist_torque_nm: previous,
            fallback_assist_torque_nm: f64::NAN,
        });
        assert!(out.status.is_solved(), "{:?}", out.status);
        let limits = mpc.constraints();
        assert!(out.assist_torque_nm.abs() <= limits.max_torque_nm);
        assert!((out.assist_torque_nm - previous).abs() <= limits.max_step_nm + 1e-12);
        let h = hand(&plant);
        plant.advance_1ms(out.assist_torque_nm, h);
        previous = out.assist_torque_nm;
        column.push(plant.x[2]);
    }
    column
}

fn assert_settles(column: &[f64], target: f64, what: &str) {
    let peak = column.iter().fold(0.0f64, |m, &c| m.max(c));
    assert!(
        peak <= target * 1.05,
        "{what}: overshoot to {peak} of {target}"
    );
    // Within 2 % from 200 ms on.
    for (i, &c) in column.iter().enumerate().skip(200) {
        assert!(
            (c - target).abs() <= 0.02 * target,
            "{what}: column {c} at {} ms, target {target}",
            i + 1
        );
    }
}

#[test]
fn column_follows_a_step_with_the_wheel_held_by_a_stiff_servo() {
    // The steering robot's servo (1000 Nm/rad, 8 Nm s/rad) holding the wheel at 0.1 rad; the
    // column is asked to sit 0.05 rad below it, a 7 Nm twist of the torsion bar.
    let held = |p: &Plant| 1000.0 * (0.1 - p.x[0]) - 8.0 * p.x[1];
    let column = column_step(0.05, held);
    assert_settles(&column, 0.05, "held wheel");
}

#[test]
fn column_follows_a_step_with_the_wheel_let_go() {
    let column = column_step(0.05, |_| 0.0);
    assert_settles(&column, 0.05, "hands off");
}
