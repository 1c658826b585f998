//! With no constraint active, the MPC's move must be the unconstrained finite-horizon LQ optimum.
//! The reference here is computed independently of the crate's condensation: a backward Riccati
//! recursion (dynamic programming) on the state augmented with the previous move and a constant,
//! from the cost as the crate documents it:
//!
//! sum over k = 0..N-1, s_k = dt_k / T_s:
//!   q_angle s_k (theta_sw(k+1) - r - r_dot t(k+1))^2 + q_rate s_k (omega_sw(k+1) - r_dot)^2
//!   + r_u s_k (u_k - u_ss)^2 + r_du (u_k - u_{k-1})^2.

use nalgebra::{DMatrix, DVector};
use steerfeel_mpc::{
    DiscreteModel, MpcConfig, MpcInput, MpcStatus, MpcTracker, QpPolicy, SteeringModel,
};

/// Augmented state: x (4), previous move, constant 1.
const NX: usize = 6;

/// One initial condition of the reference problem.
struct Case {
    speed: f64,
    x0: [f64; 4],
    hand: f64,
    target: (f64, f64),
    previous: f64,
    steady: f64,
}

fn lq_first_move(config: &MpcConfig, model: &SteeringModel, case: &Case) -> f64 {
    let Case {
        speed,
        x0,
        hand,
        target,
        previous,
        steady,
    } = *case;
    let n = config.horizon_steps;
    let continuous = model.continuous(speed);
    let dt = |k: usize| {
        if k == 0 {
            config.control_period_s
        } else {
            config.sample_time_s
        }
    };
    let times: Vec<f64> = (0..=n).map(|j| (0..j).map(dt).sum()).collect();
    // Output cost on x_j as a quadratic form in the augmented state.
    let output_cost = |j: usize| -> DMatrix<f64> {
        let s = dt(j - 1) / config.sample_time_s;
        let mut angle = DVector::zeros(NX);
        angle[0] = 1.0;
        angle[5] = -(target.0 + target.1 * times[j]);
        let mut rate = DVector::zeros(NX);
        rate[1] = 1.0;
        rate[5] = -target.1;
        &angle * angle.transpose() * (config.angle_error_weight_per_rad2 * s)
            + &rate * rate.transpose() * (config.rate_error_weight_s2_per_rad2 * s)
    };
    let mut p = output_cost(n);
    let mut first_gain = DMatrix::zeros(1, NX);
    for k in (0..n).rev() {
        let d = DiscreteModel::zero_order_hold(&continuous, dt(k));
        // xi+ = F xi + G u
        let mut f = DMatrix::zeros(NX, NX);
        for i in 0..4 {
            for j in 0..4 {
                f[(i, j)] = d.a[(i, j)];
            }
            f[(i, 5)] = d.e[(i, 0)] * hand;
        }
        f[(5, 5)] = 1.0;
        let mut g = DMatrix::zeros(NX, 1);
        for i in 0..4 {
            g[(i, 0)] = d.b[i];
        }
        g[(4, 0)] = 1.0;
        // Stage terms in (xi, u): r_du (u - xi_4)^2 + r_u s (u - u_ss xi_5)^2.
        let s = dt(k) / config.sample_time_s;
        let mut w = DMatrix::zeros(NX + 1, NX + 1);
        let mut change = DVector::zeros(NX + 1);
        change[NX] = 1.0;
        change[4] = -1.0;
        let mut level = DVector::zeros(NX + 1);
        level[NX] = 1.0;
        level[5] = -steady;
        w += &change * change.transpose() * config.torque_change_weight_per_nm2;
        w += &level * level.transpose() * (config.torque_weight_per_nm2 * s);
        let mut fg = DMatrix::zeros(NX, NX + 1);
        fg.view_mut((0, 0), (NX, NX)).copy_from(&f);
        fg.view_mut((0, NX), (NX, 1)).copy_from(&g);
        w += fg.transpose() * &p * &fg;
        let w_uu = w[(NX, NX)];
        let w_ux = w.view((NX, 0), (1, NX)).into_owned();
        let w_xx = w.view((0, 0), (NX, NX)).into_owned();
        let gain = -&w_ux / w_uu;
        p = &w_xx - w_ux.transpose() * &w_ux / w_uu;
        if k > 0 {
            p += output_cost(k);
        }
        first_gain = gain;
    }
    let xi = DVector::from_column_slice(&[x0[0], x0[1], x0[2], x0[3], previous, 1.0]);
    (first_gain * xi)[0]
}

#[test]
fn unconstrained_moves_match_the_riccati_recursion() {
    let model = SteeringModel::default();
    let k_tb = model.vehicle.torsion_bar_stiffness_nm_per_rad;
    let cases = [
        // speed, wheel angle, wheel rate, torsion-bar torque, target, target rate, previous
        (20.0, 0.10, 0.0, 1.0, 0.11, 0.0, 2.0),
        (0.0, -0.30, 0.2, -2.0, -0.31, 0.1, -8.0),
        (35.0, 0.05, -0.1, 0.5, 0.05, -0.2, 1.5),
    ];
    for policy in [
        QpPolicy::Always,
        QpPolicy::WhenConstrained,
        QpPolicy::ClipUnconstrained,
    ] {
        let config = MpcConfig {
            qp_policy: policy,
            ..MpcConfig::default()
        };
        for &(speed, angle, rate, torsion, target, target_rate, previous) in &cases {
            let mut mpc = MpcTracker::new(config, model).unwrap();
            let out = mpc.step(&MpcInput {
                target_angle_rad: target,
                target_rate_radps: target_rate,
                steering_wheel_angle_rad: angle,
                steering_wheel_rate_radps: rate,
                torsion_bar_torque_nm: torsion,
                held_torsion_bar_torque_nm: None,
                speed_mps: speed,
                previous_assist_torque_nm: previous,
                fallback_assist_torque_nm: f64::NAN,
            });
            // First step: no twist-rate history, so the column state is the static twist.
            let hand = torsion + model.vehicle.steering_wheel_damping_nm_s_per_rad * rate;
            let x0 = [angle, rate, angle - torsion / k_tb, rate];
            let steady = model.rack_stiffness_nm_per_rad(speed) * (target - hand / k_tb) - hand;
            let case = Case {
                speed,
                x0,
                hand,
                target: (target, target_rate),
                previous,
                steady,
            };
            let reference = lq_first_move(&config, &model, &case);
            let expected_status = match policy {
                QpPolicy::Always => MpcStatus::Solved,
                QpPolicy::WhenConstrained | QpPolicy::ClipUnconstrained => {
                    MpcStatus::SolvedUnconstrained
                }
            };
            assert_eq!(out.status, expected_status, "speed {speed}");
            assert!(
                (reference - previous).abs() < 0.9 * mpc.constraints().max_step_nm,
                "case must leave the rate limit inactive: {reference} from {previous}"
            );
            assert!(
                (out.assist_torque_nm - reference).abs() < 1e-4 * (1.0 + reference.abs()),
                "{policy:?} at {speed} m/s: MPC {} vs LQ {reference}",
                out.assist_torque_nm
            );
        }
    }
}
