//! The offline pipeline on synthetic event features: three overlapping clusters with known
//! membership, a few gross outliers, 1:2:1 sizes.

#![allow(clippy::needless_range_loop)] // index loops read clearest for small matrices

mod common;

use std::path::Path;

use steerfeel_core::recognizer::{classify, RecognizerMode};
use steerfeel_core::Style;
use steerfeel_style::model::ProjectionSource;
use steerfeel_style::{bpnn, train, ClusterUnit, Model, StyleError, TrainOptions};

/// The paper's features: these synthetic events are three clusters of feature vectors with no
/// vehicle behind them (their mean lateral acceleration and yaw rate do not describe a curve), so
/// the curve normalization, which reads the radius from those two, does not apply to them. They
/// name no driver either, so FCM clusters the events, as in the paper.
fn paper() -> TrainOptions {
    TrainOptions::paper()
}

fn data() -> Vec<steerfeel_style::TrainingSample> {
    let mut d = common::synthetic_features([75, 150, 75], 42);
    // Gross errors (a stuck sensor reading 20x): screening must drop exactly these.
    for i in [3usize, 100, 250] {
        d[i].features[4] *= 20.0;
    }
    d
}

#[test]
fn clusters_network_and_report_on_three_overlapping_groups() {
    let samples = data();
    let (model, r) = train(&samples, &paper()).expect("trains");
    println!("{}", serde_json::to_string_pretty(&r).unwrap());
    assert_eq!(
        r.events_removed, 3,
        "only the three injected outliers are gross"
    );
    assert_eq!(r.events_kept, 297);
    // One latent factor plus 5 % per-feature noise: three components must carry > 95 %.
    assert!(
        r.retained_variance_ratio > 0.95,
        "{}",
        r.retained_variance_ratio
    );
    // Sizes near the generated 75/150/75 (overlap moves some across).
    let s = r.cluster_sizes;
    assert!((55..=95).contains(&s.aggressive), "{s:?}");
    assert!((115..=185).contains(&s.normal), "{s:?}");
    assert!((55..=95).contains(&s.conservative), "{s:?}");
    let agreement = r.fcm_agreement_with_truth.expect("truth given");
    assert!(agreement > 0.8, "FCM vs generating class: {agreement}");
    assert_eq!(r.held_out_per_style.aggressive, 20);
    assert_eq!(r.held_out_per_style.conservative, 20);
    assert!(r.held_out_accuracy >= 0.95, "{}", r.held_out_accuracy);
    let confusion_total: usize = r.held_out_confusion.iter().flatten().sum();
    assert_eq!(confusion_total, 60);
    // Centre order: aggressive has the largest first component (PCA axis signs make PC1 grow
    // with intensity).
    assert!(r.cluster_centers[0][0] > r.cluster_centers[1][0]);
    assert!(r.cluster_centers[1][0] > r.cluster_centers[2][0]);
    model.validate(Path::new("mem")).expect("valid model");
}

#[test]
fn training_is_deterministic_for_a_seed_and_changes_with_it() {
    let samples = data();
    let a = train(&samples, &paper())
        .expect("trains")
        .0
        .to_json_string();
    let b = train(&samples, &paper())
        .expect("trains")
        .0
        .to_json_string();
    assert_eq!(a, b);
    let c = train(&samples, &TrainOptions { seed: 9, ..paper() })
        .expect("trains")
        .0;
    assert_ne!(a, c.to_json_string());
}

#[test]
fn clustering_drivers_depends_on_the_order_drivers_appear_in_not_their_names() {
    // 300 events of 30 drivers, 10 consecutive events each (the data come in style order).
    let named = |name: &dyn Fn(usize) -> String| {
        let mut d = data();
        for (i, s) in d.iter_mut().enumerate() {
            s.driver = Some(name(i / 10));
        }
        d
    };
    let options = TrainOptions {
        cluster: ClusterUnit::Drivers,
        ..paper()
    };
    let model = |samples: &[steerfeel_style::TrainingSample]| {
        let (m, r) = train(samples, &options).expect("trains");
        assert!(r.driver_cluster_sizes.is_some());
        m.to_json_string()
    };
    let a = model(&named(&|k| format!("driver_{k:03}")));
    // Other names in another lexical order: the same model, byte for byte (no map's iteration
    // order reaches the result).
    let b = model(&named(&|k| format!("{}", 1_000_000 - 7 * k)));
    assert_eq!(a, b);
    // Clustering the events gives another model (the option is used).
    let c = train(&named(&|k| k.to_string()), &paper())
        .expect("trains")
        .0
        .to_json_string();
    assert_ne!(a, c);
}

#[test]
fn core_recognizer_classifies_like_the_offline_network() {
    let samples = data();
    let (model, _) = train(&samples, &paper()).expect("trains");
    let cfg = model.recognizer_config(RecognizerMode::Once);
    cfg.validate().expect("valid config");
    let w = model.network_weights();
    for s in samples.iter().take(50) {
        let online = classify(&cfg, &s.features);
        let offline = bpnn::forward(&w, &model.project(&s.features)).1;
        for k in 0..3 {
            assert!((online[k] - offline[k]).abs() < 1e-12);
        }
    }
}

#[test]
fn paper_projection_option_is_used_and_reported() {
    let samples = data();
    let opts = TrainOptions {
        projection: ProjectionSource::Paper,
        ..paper()
    };
    let (model, r) = train(&samples, &opts).expect("trains");
    assert_eq!(model.projection.source, ProjectionSource::Paper);
    assert!((model.projection.matrix[0][0] - 0.3553).abs() < 1e-12);
    assert!((model.projection.matrix[9][2] - 0.3008).abs() < 1e-12);
    assert!(model.projection.mean.iter().all(|&m| m == 0.0));
    // Any 3D subspace keeps at most what the top three principal axes keep.
    let pca3: f64 = r.explained_variance_ratio.iter().take(3).sum();
    assert!(
        r.retained_variance_ratio <= pca3 + 1e-9,
        "{} vs {pca3}",
        r.retained_variance_ratio
    );
    assert!(r.retained_variance_ratio > 0.5);
    // The speed-choice features have no rows in the paper's matrix.
    assert!(model.projection.matrix[10..]
        .iter()
        .flatten()
        .all(|&p| p == 0.0));
    // With the driver set (the default) it would drop them: refused, the option named.
    let driver = TrainOptions {
        projection: ProjectionSource::Paper,
        ..TrainOptions::default()
    };
    let e = train(&samples, &driver).unwrap_err();
    assert!(e.to_string().contains("projection"), "{e}");
}

#[test]
fn model_json_round_trips_and_bad_artifacts_are_refused_by_name() {
    let (model, _) = train(&data(), &paper()).expect("trains");
    let dir = tempfile::tempdir().expect("tmp");
    let path = dir.path().join("model.json");
    model.save(&path).expect("saves");
    assert_eq!(Model::load(&path).expect("loads"), model);
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        names,
        ["model.json"],
        "no temporary file is left beside the model"
    );

    let mut v: serde_json::Value = serde_json::from_str(&model.to_json_string()).unwrap();
    v["format_version"] = 99.into();
    let e = Model::from_json_str(&v.to_string(), &path).unwrap_err();
    assert!(
        matches!(
            e,
            StyleError::ModelVersion {
                found: 99,
                expected: 2,
                ..
            }
        ),
        "{e}"
    );

    let mut v: serde_json::Value = serde_json::from_str(&model.to_json_string()).unwrap();
    v["network"]["hidden_bias"] = serde_json::json!([0.0, 1.0]);
    let e = Model::from_json_str(&v.to_string(), &path)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("network.hidden_bias") && e.contains("expected 10"),
        "{e}"
    );

    let mut v: serde_json::Value = serde_json::from_str(&model.to_json_string()).unwrap();
    v["projection"]["matrix"][4] = serde_json::json!([1.0, 2.0]);
    let e = Model::from_json_str(&v.to_string(), &path)
        .unwrap_err()
        .to_string();
    assert!(e.contains("projection.matrix[4]"), "{e}");

    let mut v: serde_json::Value = serde_json::from_str(&model.to_json_string()).unwrap();
    v["style_names"] = serde_json::json!(["normal", "aggressive", "conservative"]);
    let e = Model::from_json_str(&v.to_string(), &path)
        .unwrap_err()
        .to_string();
    assert!(e.contains("style_names"), "{e}");

    let e = Model::from_json_str("{\"format_version\": 1}", &path)
        .unwrap_err()
        .to_string();
    assert!(e.contains("model.json"), "{e}");
    let _ = Style::Normal;
}
