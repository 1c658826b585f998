//! Per-sample cost of the online recognizer (`steerfeel_core::recognizer::update`), DESIGN §8
//! budget: <= 100 ns per sample, goal 20 ns. The stream is a 0.25 Hz steering sine of 30 deg
//! amplitude at 100 Hz, so about two events close every 4 s (each running scaling, projection
//! and the network); continuous mode never locks, which is the worst case.

// criterion_group! generates an undocumented function.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use steerfeel_core::recognizer::{update, RecognizerInput, RecognizerMode, RecognizerState};
use steerfeel_core::Style;
use steerfeel_style::rng::SplitMix64;
use steerfeel_style::{train, TrainOptions, TrainingSample};

fn model() -> steerfeel_style::Model {
    let mut rng = SplitMix64::new(3);
    let samples: Vec<TrainingSample> = Style::ALL
        .iter()
        .flat_map(|&s| (0..60).map(move |_| s))
        .map(|s| {
            let lam = [1.6, 1.0, 0.6][s.index()] * (0.1 * rng.normal()).exp();
            let features =
                std::array::from_fn(|j| (1.0 + j as f64 * 0.1) * lam * (0.05 * rng.normal()).exp());
            TrainingSample {
                features,
                driver: None,
                truth: Some(s),
            }
        })
        .collect();
    let mut model = train(&samples, &TrainOptions::paper())
        .expect("bench model trains")
        .0;
    // Keep the stream's 1.6 s events (the default minimum is 2 s): an event every 2 s is the
    // worst case this bench measures.
    model.thresholds.min_duration_s = 0.2;
    model
}

fn stream(n: usize) -> Vec<RecognizerInput> {
    (0..n)
        .map(|i| {
            let t = i as f64 * 0.01;
            let w = 2.0 * std::f64::consts::PI * 0.25;
            let a = 30f64.to_radians() * (w * t).sin();
            RecognizerInput {
                time_s: t,
                speed_mps: 15.0,
                steering_wheel_angle_rad: a,
                steering_wheel_rate_radps: 30f64.to_radians() * w * (w * t).cos(),
                torsion_bar_torque_nm: 2.0 * a,
                lateral_accel_mps2: 15.0 * 15.0 * a / 16.0 / 2.7,
                yaw_rate_radps: 15.0 * a / 16.0 / 2.7,
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let model = model();
    let samples = stream(10_000);
    let mut group = c.benchmark_group("recognizer");
    group.throughput(Throughput::Elements(samples.len() as u64));
    for (name, mode) in [
        ("continuous", RecognizerMode::Continuous),
        ("once", RecognizerMode::Once),
    ] {
        let cfg = model.recognizer_config(mode);
        group.bench_function(format!("update_{name}_10k_samples"), |b| {
            b.iter(|| {
                let mut state = RecognizerState::new();
                let mut events = 0u32;
                for s in &samples {
                    events = update(&cfg, &mut state, black_box(s)).events_used;
                }
                black_box(events)
            })
        });
    }
    group.finish();
    // One event's classification (scaling, projection, 3-10-3 network), run once per event.
    let cfg = model.recognizer_config(RecognizerMode::Continuous);
    let features = [
        0.5, 1.0, 0.3, 0.9, 1.5, 2.5, 0.1, 0.2, 1.2, 2.0, 25.0, 2.0, 1.5,
    ];
    c.bench_function("recognizer/classify_one_event", |b| {
        b.iter(|| steerfeel_core::recognizer::classify(&cfg, black_box(&features)))
    });
    // Offline training on 300 synthetic events of 28 drivers (screening, scaling, PCA, FCM of the
    // drivers, 3000-epoch network).
    let mut rng = SplitMix64::new(5);
    let samples: Vec<TrainingSample> = (0..300)
        .map(|i| {
            let s = Style::ALL[[0, 1, 1, 2][i % 4]];
            let lam = [1.6, 1.0, 0.6][s.index()] * (0.1 * rng.normal()).exp();
            let features =
                std::array::from_fn(|j| (1.0 + j as f64 * 0.1) * lam * (0.05 * rng.normal()).exp());
            // 28 drivers, each of one style (28 is a multiple of the style cycle's 4).
            TrainingSample {
                features,
                driver: Some((i % 28).to_string()),
                truth: Some(s),
            }
        })
        .collect();
    let mut g = c.benchmark_group("training");
    g.sample_size(10);
    // The paper's features; the curve normalization (its fit is thirteen pairs of 3 x 3
    // least-squares problems, so the cost is the pipeline's); the default driver set.
    for (name, features) in [
        ("train_300_events", steerfeel_style::FeatureSet::Paper),
        ("train_300_events_curve", steerfeel_style::FeatureSet::Curve),
        (
            "train_300_events_driver",
            steerfeel_style::FeatureSet::Driver,
        ),
    ] {
        let options = TrainOptions {
            features,
            ..TrainOptions::default()
        };
        g.bench_function(name, |b| b.iter(|| train(black_box(&samples), &options)));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
