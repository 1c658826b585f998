//! One MPC step, median, in steady tracking at 20 m/s: with clarabel every step (`always`) and with
//! the unconstrained shortcut (`when_constrained`, clarabel skipped while no constraint binds), plus
//! a step whose rate limit binds so clarabel must run (or, `clip_unconstrained`, the unconstrained
//! move is clipped instead).

use criterion::{black_box, criterion_main, Criterion};
use steerfeel_mpc::{MpcConfig, MpcInput, MpcTracker, QpPolicy, SteeringModel};

fn input(target: f64, previous: f64) -> MpcInput {
    MpcInput {
        target_angle_rad: target,
        target_rate_radps: 0.0,
        steering_wheel_angle_rad: 0.10,
        steering_wheel_rate_radps: 0.05,
        torsion_bar_torque_nm: 1.2,
        held_torsion_bar_torque_nm: None,
        speed_mps: 20.0,
        previous_assist_torque_nm: previous,
        fallback_assist_torque_nm: previous,
    }
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("mpc_step");
    for (name, policy) in [
        ("always", QpPolicy::Always),
        ("when_constrained", QpPolicy::WhenConstrained),
        ("clip_unconstrained", QpPolicy::ClipUnconstrained),
    ] {
        let config = MpcConfig {
            qp_policy: policy,
            ..MpcConfig::default()
        };
        let mut mpc = MpcTracker::new(config, SteeringModel::default()).expect("default config");
        // Near steady state: the target is 2 mrad off, no constraint binds.
        let steady = input(0.102, 0.9);
        group.bench_function(format!("{name}/tracking"), |b| {
            b.iter(|| mpc.step(black_box(&steady)))
        });
        // A 0.5 rad target jump: the first moves ride the rate limit.
        let jump = input(0.6, 0.9);
        group.bench_function(format!("{name}/rate_limited"), |b| {
            b.iter(|| mpc.step(black_box(&jump)))
        });
    }
    group.finish();
}

// criterion's macro generates an undocumented function.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group!(benches, super::bench);
}
use group::benches;
criterion_main!(benches);
