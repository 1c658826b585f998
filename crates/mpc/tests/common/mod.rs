//! A linear column-EPS plant written from the plant contract, independent of the crate: RK4 of the
//! ODE at 0.1 ms with the 1 ms motor lag and the 81 Nm actuator saturation the MPC's model leaves
//! out, and no Coulomb friction (so the plant is the linear model the MPC claims to predict).

#![allow(dead_code)]

use steerfeel_mpc::{MpcInput, MpcOutput, MpcTracker};

/// Plant-contract constants, typed again here on purpose.
const J_SW: f64 = 0.04;
const C_SW: f64 = 0.02;
const K_TB: f64 = 143.0;
const C_TB: f64 = 0.05;
const C_C: f64 = 0.6;
const MOTOR_LAG_S: f64 = 0.001;
const ACTUATOR_LIMIT_NM: f64 = 81.0;

fn column_inertia() -> f64 {
    0.005 + 4.5e-4 * 18.0 * 18.0 + 2.0 * 1.2 / 256.0
}

/// Road stiffness at the column from the contract's aligning, jacking and tire-twist terms.
pub fn rack_stiffness(speed_mps: f64) -> f64 {
    let (m, lf, lr, cf, cr) = (1800.0, 1.02, 1.68, 68_000.0, 64_000.0);
    let l: f64 = lf + lr;
    let k_us = m / l * (lr / cf - lf / cr);
    let fz_front = m * 9.81 * lr / l;
    let ay_per_delta = speed_mps * speed_mps / (l + k_us * speed_mps * speed_mps);
    let aligning = m * lr / l * (0.04 + 0.02) * ay_per_delta;
    let twist = 2.0 * 5000.0 * (1.0 - speed_mps / 2.0).clamp(0.0, 1.0);
    (aligning + fz_front * 0.008 + twist) / 256.0
}

/// Plant state: wheel angle and rate, column angle and rate, delivered motor torque.
#[derive(Debug, Clone, Copy, Default)]
pub struct Plant {
    pub x: [f64; 5],
    pub speed_mps: f64,
}

impl Plant {
    pub fn new(speed_mps: f64) -> Self {
        Self {
            x: [0.0; 5],
            speed_mps,
        }
    }

    pub fn torsion_bar_torque(&self) -> f64 {
        K_TB * (self.x[0] - self.x[2]) + C_TB * (self.x[1] - self.x[3])
    }

    fn derivative(&self, x: &[f64; 5], command: f64, hand: f64) -> [f64; 5] {
        let t_tb = K_TB * (x[0] - x[2]) + C_TB * (x[1] - x[3]);
        let road = rack_stiffness(self.speed_mps) * x[2];
        [
            x[1],
            (hand - t_tb - C_SW * x[1]) / J_SW,
            x[3],
            (t_tb + x[4] - C_C * x[3] - road) / column_inertia(),
            (command.clamp(-ACTUATOR_LIMIT_NM, ACTUATOR_LIMIT_NM) - x[4]) / MOTOR_LAG_S,
        ]
    }

    /// Advances 1 ms with the command and hand torque held, ten RK4 sub-steps.
    pub fn advance_1ms(&mut self, command: f64, hand: f64) {
        let h = 1.0e-4;
        for _ in 0..10 {
            let x = self.x;
            let add = |a: &[f64; 5], b: &[f64; 5], s: f64| {
                let mut r = *a;
                for i in 0..5 {
                    r[i] += b[i] * s;
                }
                r
            };
            let k1 = self.derivative(&x, command, hand);
            let k2 = self.derivative(&add(&x, &k1, h / 2.0), command, hand);
            let k3 = self.derivative(&add(&x, &k2, h / 2.0), command, hand);
            let k4 = self.derivative(&add(&x, &k3, h), command, hand);
            for i in 0..5 {
                self.x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
}

/// One closed-loop run at 1 kHz. `target(t)` gives angle and rate, `hand(t)` the driver's torque,
/// `fallback(plant, target)` the stand-in PID's command. Returns per-step (t, target, angle, output).
/// What steerfeel-core's output limiter makes of the tracker's command `command_nm` after the
/// applied `previous_nm`, with the tracker's own torque and rate limits.
pub fn applied_torque(mpc: &MpcTracker, command_nm: f64, previous_nm: f64) -> f64 {
    let c = mpc.constraints();
    let limits = steerfeel_core::limiter::StepLimits {
        max_abs_nm: c.max_torque_nm,
        max_step_nm: c.max_step_nm,
    };
    steerfeel_core::limiter::limit(command_nm, previous_nm, &limits).0
}

pub fn run(
    mpc: &mut MpcTracker,
    plant: &mut Plant,
    steps: usize,
    target: impl Fn(f64) -> (f64, f64),
    hand: impl Fn(f64) -> f64,
    mut before_step: impl FnMut(usize, &mut MpcTracker),
) -> Vec<(f64, f64, f64, MpcOutput)> {
    let mut previous = 0.0;
    let mut log = Vec::with_capacity(steps);
    for i in 0..steps {
        let t = i as f64 * 0.001;
        let (angle, rate) = target(t);
        // A plain PD on the angle error as the fallback, as the PID loop would give.
        let fallback = 40.0 * (angle - plant.x[0]) - 1.0 * plant.x[1];
        before_step(i, mpc);
        let out = mpc.step(&MpcInput {
            target_angle_rad: angle,
            target_rate_radps: rate,
            steering_wheel_angle_rad: plant.x[0],
            steering_wheel_rate_radps: plant.x[1],
            torsion_bar_torque_nm: plant.torsion_bar_torque(),
            held_torsion_bar_torque_nm: None,
            speed_mps: plant.speed_mps,
            previous_assist_torque_nm: previous,
            fallback_assist_torque_nm: fallback,
        });
        log.push((t, angle, plant.x[0], out));
        // The controller's limiter acts on whatever the tracker returns, as in steerfeel-core.
        let applied = applied_torque(mpc, out.assist_torque_nm, previous);
        plant.advance_1ms(applied, hand(t));
        previous = applied;
    }
    log
}
