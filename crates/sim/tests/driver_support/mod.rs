//! A small test plant, written independently of `steerfeel-sim`'s plant, to close the loop
//! around the driver models: a linear-tire single-track vehicle (force clamped at mu Fz) and
//! a two-inertia column (steering wheel on a torsion bar, column with boost assist, smoothed
//! Coulomb friction, aligning torque from a fixed trail). Numbers from the plant contract
//! (`docs/plant-contract.md`), the `paper` preset.

#![allow(dead_code)]

use steerfeel_sim::driver::{Driver, DriverObservation};
use steerfeel_sim::scenario::{Scenario, SpeedControl};
use steerfeel_sim::trace::Sample;

pub const M: f64 = 1800.0;
pub const LF: f64 = 1.02;
pub const LR: f64 = 1.68;
pub const CF: f64 = 68_000.0;
pub const CR: f64 = 64_000.0;
pub const IZ: f64 = 1536.7;
pub const IS: f64 = 16.0;
pub const G: f64 = 9.80665;

/// Test plant state and parameters.
pub struct TestPlant {
    pub vx: f64,
    pub vy: f64,
    pub r: f64,
    pub x: f64,
    pub y: f64,
    pub psi: f64,
    pub th_sw: f64,
    pub w_sw: f64,
    pub th_c: f64,
    pub w_c: f64,
    pub ay: f64,
    pub t_tb: f64,
    /// Assist = boost * torsion-bar torque.
    pub boost: f64,
    pub mu: f64,
}

impl TestPlant {
    pub fn new(scenario: &Scenario, boost: f64) -> TestPlant {
        TestPlant {
            vx: scenario.initial_speed_mps,
            vy: 0.0,
            r: 0.0,
            x: scenario.initial_pose.x_m,
            y: scenario.initial_pose.y_m,
            psi: scenario.initial_pose.yaw_rad,
            th_sw: scenario.initial_steering_wheel_angle_rad,
            w_sw: 0.0,
            th_c: scenario.initial_steering_wheel_angle_rad,
            w_c: 0.0,
            ay: 0.0,
            t_tb: 0.0,
            boost,
            mu: 1.0,
        }
    }

    fn tire(c: f64, alpha: f64, fz: f64, mu: f64) -> f64 {
        let lim = mu * fz;
        lim * (c * alpha / lim).tanh()
    }

    /// One sub-step of `h` with hand torque `t_hand` and longitudinal acceleration `ax`.
    pub fn substep(&mut self, t_hand: f64, ax: f64, h: f64) {
        let l = LF + LR;
        let delta = self.th_c / IS;
        let vx = self.vx.max(1.0);
        let alpha_f = delta - (self.vy + LF * self.r) / vx;
        let alpha_r = -(self.vy - LR * self.r) / vx;
        let fzf = M * G * LR / l;
        let fzr = M * G * LF / l;
        let fyf = Self::tire(CF, alpha_f, fzf, self.mu);
        let fyr = Self::tire(CR, alpha_r, fzr, self.mu);
        let dvy = (fyf * delta.cos() + fyr) / M - vx * self.r;
        let dr = (LF * fyf * delta.cos() - LR * fyr) / IZ;
        self.ay = dvy + vx * self.r;

        // Steering: torsion bar, column with boost, friction, aligning torque (trail 0.06 m).
        let t_tb = 143.0 * (self.th_sw - self.th_c) + 0.05 * (self.w_sw - self.w_c);
        self.t_tb = t_tb;
        let t_align = -fyf * 0.06;
        let j_c = 0.005 + 4.5e-4 * 18.0 * 18.0 + 2.0 * 1.2 / 256.0;
        let dw_sw = (t_hand - t_tb - 0.02 * self.w_sw) / 0.04;
        let dw_c = (t_tb * (1.0 + self.boost) - 0.6 * self.w_c - (self.w_c / 0.02).tanh()
            + t_align / IS)
            / j_c;
        self.w_sw += h * dw_sw;
        self.w_c += h * dw_c;
        self.th_sw += h * self.w_sw;
        self.th_c += h * self.w_c;

        self.vy += h * dvy;
        self.r += h * dr;
        self.vx = (self.vx + h * ax).max(0.0);
        self.psi += h * self.r;
        self.x += h * (self.vx * self.psi.cos() - self.vy * self.psi.sin());
        self.y += h * (self.vx * self.psi.sin() + self.vy * self.psi.cos());
    }

    pub fn observe(&self, t: f64) -> DriverObservation {
        DriverObservation {
            time_s: t,
            x_m: self.x,
            y_m: self.y,
            yaw_rad: self.psi,
            speed_mps: self.vx,
            lateral_accel_mps2: self.ay,
            yaw_rate_radps: self.r,
            steering_wheel_angle_rad: self.th_sw,
            steering_wheel_rate_radps: self.w_sw,
            torsion_bar_torque_nm: self.t_tb,
        }
    }

    pub fn sample(&self, t: f64, hand: f64) -> Sample {
        Sample {
            time_s: t,
            speed_mps: self.vx,
            steering_wheel_angle_rad: self.th_sw,
            steering_wheel_rate_radps: self.w_sw,
            torsion_bar_torque_nm: self.t_tb,
            hand_torque_nm: hand,
            assist_torque_nm: self.boost * self.t_tb,
            lateral_accel_mps2: self.ay,
            yaw_rate_radps: self.r,
            road_wheel_angle_rad: self.th_c / IS,
            x_m: self.x,
            y_m: self.y,
            yaw_rad: self.psi,
            target_intensity_mps2: f64::NAN,
            intensity_mps2: f64::NAN,
            intended_torque_nm: f64::NAN,
            target_steering_wheel_angle_rad: f64::NAN,
            ..Sample::default()
        }
    }
}

/// Runs `driver` on `scenario` in the test plant: driver at 1 kHz, plant at 10 kHz, logged at
/// 100 Hz. Cruise holds the scenario speed with a stiff proportional loop.
pub fn run(scenario: &Scenario, driver: &mut dyn Driver, boost: f64) -> Vec<Sample> {
    run_with_substeps(scenario, driver, boost, 10)
}

/// As [`run`], with `substeps` plant steps per 1 ms driver step.
pub fn run_with_substeps(
    scenario: &Scenario,
    driver: &mut dyn Driver,
    boost: f64,
    substeps: usize,
) -> Vec<Sample> {
    let mut plant = TestPlant::new(scenario, boost);
    let dt = 1e-3;
    let n = (scenario.duration_s / dt).round() as usize;
    let mut out = Vec::with_capacity(n / 10 + 1);
    for k in 0..n {
        let t = k as f64 * dt;
        let cmd = driver.step(&plant.observe(t), dt);
        let ax = match scenario.speed_control {
            SpeedControl::Cruise { speed_mps } => 2.0 * (speed_mps - plant.vx),
            SpeedControl::Driver => cmd.longitudinal_accel_cmd_mps2,
            SpeedControl::CruiseThenBrake { .. } => unimplemented!("not used by the driver tests"),
        };
        if k % 10 == 0 {
            out.push(plant.sample(t, cmd.hand_torque_nm));
        }
        for _ in 0..substeps {
            plant.substep(cmd.hand_torque_nm, ax, dt / substeps as f64);
        }
    }
    out
}
