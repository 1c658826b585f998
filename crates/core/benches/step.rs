//! Criterion benchmark of one controller `step` (PID path) at 1 kHz on a representative input.

#![allow(missing_docs)] // criterion's macros generate undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use steerfeel_core::{step, Calibration, ControllerState, StepInput, Style};

fn bench_step(c: &mut Criterion) {
    let config = match steerfeel_core::ControllerConfig::new(&Calibration::default(), 0.001) {
        Ok(c) => c,
        Err(e) => panic!("default calibration must compile: {e}"),
    };
    let mut state = ControllerState::new(&config);
    let mut k: u64 = 0;
    c.bench_function("core_step_pid", |b| {
        b.iter(|| {
            // A slow sine steer at 80 km/h, so every branch sees realistic values.
            k = k.wrapping_add(1);
            let t = (k % 5000) as f64 * 0.001;
            let s = libm::sin(2.0 * core::f64::consts::PI * 0.2 * t);
            let input = StepInput {
                torsion_bar_torque_nm: 2.0 * s,
                steering_wheel_angle_rad: 0.3 * s,
                column_angle_rad: 0.3 * s,
                steering_wheel_rate_radps: 0.377 * libm::cos(2.0 * core::f64::consts::PI * 0.2 * t),
                speed_mps: 22.2,
                lateral_accel_mps2: 2.5 * s,
                yaw_rate_radps: 0.11 * s,
                style: Style::Normal,
            };
            black_box(step(&config, &mut state, black_box(&input)))
        })
    });
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
