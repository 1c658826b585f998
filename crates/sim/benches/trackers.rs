//! Criterion benchmark of one personalized-controller step with the PID position loop and with the
//! MPC tracker, measured in the same run, so their ratio is meaningful on a shared machine.
//!
//! - `controller_step`: both on the same recorded sensor sequence (an on-center weave at 100 km/h
//!   driven with the PID controller, logged at 1 kHz), stepping round it. Open loop, this is not
//!   the MPC's own path: its commands are not what moved the recorded plant, so its estimate and
//!   its previous command drift from the sensors and the rate constraint binds on most steps,
//!   which forces the clarabel solve that the closed loop rarely needs.
//! - `own_loop`: each controller replays the sensor sequence of its own closed-loop run from a
//!   fresh start (the plant is deterministic and noise-free, so the replay retraces the run the
//!   controller drove, with the QP path it took there), timed over the whole 31.5 s sequence and
//!   reported per step.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use std::hint::black_box;
use steerfeel_core::Style;
use steerfeel_sim::controller::{
    EcuSensors, EpsController, PersonalizedController, PersonalizedMpcController,
};
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunSpec};
use steerfeel_sim::scenario::{standard_scenario, ScenarioKind};
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

fn recorded_sensors(plant: &PlantConfig) -> Vec<EcuSensors> {
    let mut c = PersonalizedController::for_plant(plant, Style::Normal).expect("calibration");
    recorded_sensors_of(plant, &mut c)
}

fn recorded_sensors_of(
    plant: &PlantConfig,
    controller: &mut impl EpsController,
) -> Vec<EcuSensors> {
    let style = StyleParams::typical(Style::Normal);
    let scenario = standard_scenario(
        ScenarioKind::OnCenter,
        &driver_context(&plant.vehicle),
        &style,
        None,
    )
    .expect("standard on-center scenario");
    let spec = RunSpec {
        scenario,
        plant: plant.clone(),
        style,
        seed: 1,
        log_rate_hz: 1000.0,
        sensors: steerfeel_sim::sensors::SensorConfig::default(),
    };
    let run = run_scenario(&spec, controller).expect("run");
    run.trace
        .iter()
        .map(|s| EcuSensors {
            torsion_bar_torque_nm: s.torsion_bar_torque_nm,
            steering_wheel_angle_rad: s.steering_wheel_angle_rad,
            column_angle_rad: s.ecu_column_angle_rad,
            steering_wheel_rate_radps: s.steering_wheel_rate_radps,
            speed_mps: s.speed_mps,
            lateral_accel_mps2: s.lateral_accel_mps2,
            yaw_rate_radps: s.yaw_rate_radps,
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let plant = PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface::DRY,
    };
    let sensors = recorded_sensors(&plant);
    let mut group = c.benchmark_group("controller_step");
    let mut pid = PersonalizedController::for_plant(&plant, Style::Normal).expect("calibration");
    let mut k = 0usize;
    group.bench_function("personalized_pid", |b| {
        b.iter(|| {
            k = (k + 1) % sensors.len();
            black_box(pid.step(black_box(&sensors[k])))
        })
    });
    let mut mpc = PersonalizedMpcController::for_plant(&plant, Style::Normal).expect("mpc");
    let mut k = 0usize;
    group.bench_function("personalized_mpc", |b| {
        b.iter(|| {
            k = (k + 1) % sensors.len();
            black_box(mpc.step(black_box(&sensors[k])))
        })
    });
    group.finish();

    let mut own = c.benchmark_group("own_loop");
    let mut first = PersonalizedController::for_plant(&plant, Style::Normal).expect("calibration");
    let pid_sensors = recorded_sensors_of(&plant, &mut first);
    own.throughput(Throughput::Elements(pid_sensors.len() as u64));
    own.bench_function("personalized_pid", |b| {
        b.iter_batched(
            || PersonalizedController::for_plant(&plant, Style::Normal).expect("calibration"),
            |mut c| {
                for s in &pid_sensors {
                    black_box(c.step(black_box(s)));
                }
            },
            BatchSize::PerIteration,
        )
    });
    let mut first = PersonalizedMpcController::for_plant(&plant, Style::Normal).expect("mpc");
    let mpc_sensors = recorded_sensors_of(&plant, &mut first);
    let mut replay = PersonalizedMpcController::for_plant(&plant, Style::Normal).expect("mpc");
    for s in &mpc_sensors {
        replay.step(s);
    }
    eprintln!(
        "own_loop/personalized_mpc: closed loop {:?}, replay {:?}",
        first.counts(),
        replay.counts()
    );
    own.throughput(Throughput::Elements(mpc_sensors.len() as u64));
    own.bench_function("personalized_mpc", |b| {
        b.iter_batched(
            || PersonalizedMpcController::for_plant(&plant, Style::Normal).expect("mpc"),
            |mut c| {
                for s in &mpc_sensors {
                    black_box(c.step(black_box(s)));
                }
            },
            BatchSize::PerIteration,
        )
    });
    own.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
