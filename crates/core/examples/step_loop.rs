//! Runs `step` N times on the benchmark's input (a slow sine steer at 80 km/h), for instruction
//! counts under `valgrind --tool=callgrind`: the per-step count is the difference between two runs
//! divided by the difference in N, which cancels start-up and calibration compile.
//!
//! `cargo build --release -p steerfeel-core --example step_loop`, then
//! `valgrind --tool=callgrind target/release/examples/step_loop 1000` and `... 11000`.

use steerfeel_core::{step, Calibration, ControllerState, StepInput, Style};

fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    let config = match steerfeel_core::ControllerConfig::new(&Calibration::default(), 0.001) {
        Ok(c) => c,
        Err(e) => panic!("default calibration must compile: {e}"),
    };
    let mut state = ControllerState::new(&config);
    let mut sum = 0.0;
    for k in 0..n {
        let t = (k % 5000) as f64 * 0.001;
        let w = 2.0 * core::f64::consts::PI * 0.2;
        let s = libm::sin(w * t);
        let input = StepInput {
            torsion_bar_torque_nm: 2.0 * s,
            steering_wheel_angle_rad: 0.3 * s,
            column_angle_rad: 0.3 * s,
            steering_wheel_rate_radps: 0.377 * libm::cos(w * t),
            speed_mps: 22.2,
            lateral_accel_mps2: 2.5 * s,
            yaw_rate_radps: 0.11 * s,
            style: Style::Normal,
        };
        sum += std::hint::black_box(step(&config, &mut state, std::hint::black_box(&input)))
            .assist_torque_nm;
    }
    println!("{n} steps, sum of assist {sum:.6}");
}
