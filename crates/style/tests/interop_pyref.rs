//! Independent checks against Python reference implementations: our PCA against scikit-learn's,
//! our FCM against scikit-fuzzy's `cmeans` (over events and over drivers' mean points), the curve
//! normalization and effect size against numpy and scipy, and the speed-choice features against
//! a scipy implementation, on the same data.
//!
//! Python is `$STEERFEEL_PYREF_PYTHON` or `<workspace>/.venv-pyref/bin/python`, created by
//! `scripts/setup-pyref.sh` (which `scripts/test.sh` runs first). Without it these tests are skipped
//! with a printed reason, or fail under `CI=true`.

#![allow(clippy::needless_range_loop)] // index loops read clearest for small matrices

mod common;

use std::path::Path;
use std::process::Command;

use steerfeel_core::recognizer::{N_FEATURES, N_SPEED_FEATURES, N_TABLE1_FEATURES};
use steerfeel_style::fcm::{fcm, random_memberships};
use steerfeel_style::pca::{project, Pca};
use steerfeel_style::scaler::MinMaxScaler;
use steerfeel_style::screening::screen_outliers;
use steerfeel_style::{segment_events, train, ClusterUnit, TrainOptions};
use steerfeel_testkit::workspace_root;

fn run(python: &Path, script: &str, args: &[&Path], extra: &[String]) -> serde_json::Value {
    let out_dir = args[0].parent().expect("temp dir");
    let out = out_dir.join(format!("{script}.json"));
    let status = Command::new(python)
        .arg(workspace_root().join("scripts/pyref").join(script))
        .args(args)
        .args(extra)
        .arg(&out)
        .status()
        .expect("python runs");
    assert!(status.success(), "{script} failed: {status}");
    serde_json::from_str(&std::fs::read_to_string(&out).expect("output")).expect("json")
}

fn write_rows<const N: usize>(path: &Path, rows: &[[f64; N]]) {
    let text: String = rows
        .iter()
        .map(|r| {
            r.iter()
                .map(|v| format!("{v:.17e}"))
                .collect::<Vec<_>>()
                .join(",")
                + "\n"
        })
        .collect();
    std::fs::write(path, text).expect("write");
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn scaled_data() -> Vec<[f64; N_FEATURES]> {
    let raw: Vec<[f64; N_FEATURES]> = common::synthetic_features([40, 80, 40], 5)
        .into_iter()
        .map(|s| s.features)
        .collect();
    let scaler = MinMaxScaler::fit(&raw);
    raw.iter().map(|r| scaler.transform(r)).collect()
}

/// 13D data with well-separated variance directions: latent normals with standard deviations
/// 1, 0.6, 0.35, ... mixed by a random matrix, so every principal axis is well defined.
fn structured_data(n: usize) -> Vec<[f64; N_FEATURES]> {
    let mut rng = steerfeel_style::rng::SplitMix64::new(23);
    let sd = [
        1.0, 0.6, 0.35, 0.2, 0.12, 0.08, 0.05, 0.03, 0.02, 0.01, 0.007, 0.005, 0.003,
    ];
    let mix: Vec<[f64; N_FEATURES]> = (0..N_FEATURES)
        .map(|_| std::array::from_fn(|_| rng.normal()))
        .collect();
    (0..n)
        .map(|_| {
            let z: [f64; N_FEATURES] = std::array::from_fn(|k| sd[k] * rng.normal());
            std::array::from_fn(|j| (0..N_FEATURES).map(|k| mix[j][k] * z[k]).sum::<f64>())
        })
        .collect()
}

/// Which of the reference's cluster centres each of ours is (nearest), checking that every
/// coordinate agrees within `tol` and that the correspondence is a permutation.
fn match_centres(ours: &[[f64; 3]], theirs: &[Vec<f64>], tol: f64) -> [usize; 3] {
    let mut perm = [0usize; 3];
    for (k, c) in ours.iter().enumerate() {
        let dist = |t: &Vec<f64>| c.iter().zip(t).map(|(a, b)| (a - b).powi(2)).sum::<f64>();
        perm[k] = (0..3)
            .min_by(|&a, &b| dist(&theirs[a]).total_cmp(&dist(&theirs[b])))
            .expect("3 clusters");
        for d in 0..3 {
            assert!(
                (c[d] - theirs[perm[k]][d]).abs() < tol,
                "centre {k} dim {d}: {} vs {}",
                c[d],
                theirs[perm[k]][d]
            );
        }
    }
    let mut sorted = perm;
    sorted.sort_unstable();
    assert_eq!(
        sorted,
        [0, 1, 2],
        "cluster correspondence must be a permutation"
    );
    perm
}

#[test]
fn pca_matches_scikit_learn() {
    let Some(python) = steerfeel_testkit::require_or_skip(
        steerfeel_testkit::Tool::PyrefPython,
        "pca_matches_scikit_learn",
    ) else {
        return;
    };
    let data = structured_data(300);
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("pca.csv");
    write_rows(&input, &data);
    let reference = run(&python, "pca_ref.py", &[&input], &[]);
    let ours = Pca::fit(&data).expect("fits");
    // Explained variance (n - 1 denominator) and its ratio: relative 1e-9 for every axis.
    let ev = floats(&reference["explained_variance"]);
    let evr = floats(&reference["explained_variance_ratio"]);
    for k in 0..N_FEATURES {
        assert!(
            (ours.explained_variance[k] - ev[k]).abs() <= 1e-9 * ev[0],
            "variance {k}: {} vs {}",
            ours.explained_variance[k],
            ev[k]
        );
        assert!(
            (ours.explained_variance_ratio[k] - evr[k]).abs() <= 1e-9,
            "ratio {k}"
        );
    }
    // Components up to sign: 1e-7 per loading for the three we use (their eigenvalues are well
    // separated here; trailing near-equal noise axes are only defined up to rotation).
    let comps = reference["components"].as_array().expect("components");
    for k in 0..3 {
        assert!(
            ev[k] - ev[k + 1] > 1e-3 * ev[0],
            "axis {k} not separated: test data unsuitable"
        );
        let theirs = floats(&comps[k]);
        let dot: f64 = theirs
            .iter()
            .zip(&ours.components[k])
            .map(|(a, b)| a * b)
            .sum();
        let sign = dot.signum();
        for j in 0..N_FEATURES {
            assert!(
                (ours.components[k][j] - sign * theirs[j]).abs() < 1e-7,
                "component {k} loading {j}"
            );
        }
    }
    let mean = floats(&reference["mean"]);
    for j in 0..N_FEATURES {
        assert!((ours.mean[j] - mean[j]).abs() < 1e-12);
    }
}

#[test]
fn fcm_matches_scikit_fuzzy_cmeans_from_the_same_start() {
    let Some(python) = steerfeel_testkit::require_or_skip(
        steerfeel_testkit::Tool::PyrefPython,
        "fcm_matches_scikit_fuzzy_cmeans_from_the_same_start",
    ) else {
        return;
    };
    let scaled = scaled_data();
    let pca = Pca::fit(&scaled).expect("fits");
    let p = pca.projection();
    let data: Vec<[f64; 3]> = scaled.iter().map(|z| project(z, &pca.mean, &p)).collect();
    let u0 = random_memberships(data.len(), 17);
    let dir = tempfile::tempdir().unwrap();
    let data_path = dir.path().join("fcm.csv");
    let u0_path = dir.path().join("u0.csv");
    write_rows(&data_path, &data);
    write_rows(&u0_path, &u0);
    let (m, error, maxiter) = (2.0, 1e-9, 1000);
    let reference = run(
        &python,
        "fcm_ref.py",
        &[&data_path, &u0_path],
        &[m.to_string(), error.to_string(), maxiter.to_string()],
    );
    let ours = fcm(&data, &u0, m, error, maxiter).expect("runs");
    assert!(ours.converged);
    // Same start, same update order: the clusters must correspond one to one. Find the
    // permutation from the centres, then memberships agree within 1e-6 and centres within 1e-6
    // (both stop at a membership change below 1e-9; the tolerance allows for different
    // floating-point summation order over many iterations).
    let centers = reference["centers"].as_array().expect("centers");
    let theirs_c: Vec<Vec<f64>> = centers.iter().map(floats).collect();
    let perm = match_centres(&ours.centers, &theirs_c, 1e-6);
    let u = reference["u"].as_array().expect("u");
    let mut worst = 0.0f64;
    for (i, row) in u.iter().enumerate() {
        let theirs = floats(row);
        for k in 0..3 {
            worst = worst.max((ours.memberships[i][k] - theirs[perm[k]]).abs());
        }
    }
    println!(
        "max membership difference {worst:e}, iterations ours {} skfuzzy {}",
        ours.iterations, reference["iterations"]
    );
    assert!(worst < 1e-6, "max membership difference {worst}");
    let their_iter = reference["iterations"].as_i64().expect("iterations");
    assert!(
        (ours.iterations as i64 - their_iter).abs() <= 2,
        "iterations {} vs {their_iter}",
        ours.iterations
    );
}

#[test]
fn curve_normalization_and_effect_size_match_numpy_and_scipy() {
    use steerfeel_core::recognizer::{curve_radius_m, FeatureVector};
    use steerfeel_core::Style;
    let Some(python) = steerfeel_testkit::require_or_skip(
        steerfeel_testkit::Tool::PyrefPython,
        "curve_normalization_and_effect_size_match_numpy_and_scipy",
    ) else {
        return;
    };
    // Events on three radii by three styles: feature 0 depends on the radius, the style and a
    // spread that grows with the radius; features 4 and 6 carry the radius (mean a_y = R r^2).
    let mut rng = steerfeel_style::rng::SplitMix64::new(31);
    let mut features: Vec<FeatureVector> = Vec::new();
    let mut styles = Vec::new();
    for i in 0..600 {
        let radius = [40.0, 100.0, 250.0][i % 3];
        let style = Style::ALL[[0, 1, 1, 2][(i / 3) % 4]];
        let l = f64::ln(radius);
        let r = 0.15 + 0.05 * rng.uniform(0.0, 1.0);
        let mut f = [0.0; N_FEATURES];
        f[0] = 3.0 - 0.4 * l
            + 0.02 * l * l
            + [0.5, 0.0, -0.4][style.index()]
            + 0.1 * (0.2 * l).exp() * rng.normal();
        f[4] = radius * r * r;
        f[6] = r;
        features.push(f);
        styles.push(Some(style));
    }
    let params = steerfeel_style::fit_normalization(&features);
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("norm.csv");
    let rows: Vec<[f64; 3]> = features
        .iter()
        .zip(&styles)
        .map(|(f, s)| {
            [
                curve_radius_m(f).ln(),
                f[0],
                s.map_or(0, |s| s.index()) as f64,
            ]
        })
        .collect();
    write_rows(&input, &rows);
    let reference = run(&python, "normalize_ref.py", &[&input], &[]);
    let mean = floats(&reference["mean_coefficients"]);
    let log_scale = floats(&reference["log_scale_coefficients"]);
    // Same least squares: the fitted functions agree over the radii's range (their coefficients
    // are ill-conditioned, so compare values).
    for r in [40.0f64, 70.0, 100.0, 170.0, 250.0] {
        let l = r.ln();
        let q = |c: &[f64]| c[0] + l * (c[1] + l * c[2]);
        assert!(
            (q(&params.mean[0]) - q(&mean)).abs() < 1e-9,
            "mean at {r} m: {} vs {}",
            q(&params.mean[0]),
            q(&mean)
        );
        assert!(
            (q(&params.log_scale[0]) - q(&log_scale)).abs() < 1e-6,
            "log spread at {r} m: {} vs {}",
            q(&params.log_scale[0]),
            q(&log_scale)
        );
    }
    let values: Vec<f64> = features.iter().map(|f| f[0]).collect();
    let ours = steerfeel_style::eta_squared(&values, &styles);
    let theirs = reference["eta_squared"].as_f64().expect("eta^2");
    println!("eta^2 ours {ours}, scipy {theirs}");
    assert!((ours - theirs).abs() < 1e-12, "{ours} vs {theirs}");
}

#[test]
fn speed_choice_features_match_an_independent_scipy_implementation() {
    use steerfeel_core::recognizer::{RecognizerInput, SegmentationConfig, SpeedDerivative};
    let Some(python) = steerfeel_testkit::require_or_skip(
        steerfeel_testkit::Tool::PyrefPython,
        "speed_choice_features_match_an_independent_scipy_implementation",
    ) else {
        return;
    };
    // 128 Hz (a binary-exact step), 150 s: cruise, brake into a curve, accelerate out, with
    // speed noise; curves (|angle| 0.5 rad) at 20-30 s, 60-66 s, 66.5-70 s (a second curve
    // opening inside the first one's exit window), 71-71.5 s (a blip: discarded, but its
    // opening ends the exit window of the one before), 100-108 s, 130-140 s, and 143 s to the
    // end (open when the log ends: dropped, but its opening ends the exit window of the one
    // before).
    let dt = 1.0 / 128.0;
    let mut rng = steerfeel_style::rng::SplitMix64::new(41);
    let speed = |t: f64| -> f64 {
        let base = 25.0 + 2.0 * (0.05 * t).sin();
        let brake = |t0: f64| 6.0 * (1.0 / (1.0 + (-(t - t0)).exp()));
        base - brake(18.0) + brake(32.0) - brake(57.0) + brake(72.0) - brake(97.0) + brake(110.0)
    };
    let curves = [
        (20.0, 30.0),
        (60.0, 66.0),
        (66.5, 70.0),
        (71.0, 71.5),
        (100.0, 108.0),
        (130.0, 140.0),
        (143.0, 151.0),
    ];
    let samples: Vec<RecognizerInput> = (0..(150.0 / dt) as usize)
        .map(|i| {
            let t = i as f64 * dt;
            let angle = if curves.iter().any(|&(a, b)| (a..b).contains(&t)) {
                0.5
            } else {
                0.0
            };
            RecognizerInput {
                time_s: t,
                speed_mps: speed(t) + 0.02 * rng.normal(),
                steering_wheel_angle_rad: angle,
                ..Default::default()
            }
        })
        .collect();
    let seg = SegmentationConfig::default();
    let ours = segment_events(&samples, &seg);
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("speed.csv");
    let rows: Vec<[f64; 3]> = samples
        .iter()
        .map(|s| [s.time_s, s.speed_mps, s.steering_wheel_angle_rad.abs()])
        .collect();
    write_rows(&input, &rows);
    let args: Vec<String> = [
        seg.on_threshold_rad,
        seg.off_threshold_rad,
        seg.min_duration_s,
        seg.exit_window_s,
        seg.accel_time_constant_s,
    ]
    .iter()
    .map(|v| format!("{v:.17e}"))
    .collect();
    let reference = run(&python, "speed_features_ref.py", &[&input], &args);
    // The filtered derivative, sample by sample.
    let accel_ref = floats(&reference["accel"]);
    let mut d = SpeedDerivative::new();
    let mut worst: f64 = 0.0;
    for (s, theirs) in samples.iter().zip(&accel_ref) {
        let a = d.update(s.time_s, s.speed_mps, seg.accel_time_constant_s);
        worst = worst.max((a - theirs).abs());
    }
    println!("speed derivative: largest difference {worst:.2e} m/s^2");
    assert!(worst < 1e-9, "{worst}");
    // The events: the same five kept, the same three features.
    let theirs = reference["events"].as_array().expect("events");
    assert_eq!(ours.len(), 5, "kept events");
    assert_eq!(theirs.len(), ours.len());
    for (e, r) in ours.iter().zip(theirs) {
        let r = floats(r);
        for k in 0..N_SPEED_FEATURES {
            let a = e.features[N_TABLE1_FEATURES + k];
            println!(
                "event at {:.1} s, feature {k}: ours {a:.9}, scipy {:.9}",
                e.start_time_s, r[k]
            );
            assert!((a - r[k]).abs() < 1e-9, "{a} vs {}", r[k]);
        }
    }
    // And they read what was driven: braking of about 1.5 m/s^2 before the first curve and
    // acceleration of about the same out of it (a logistic of 6 m/s, peak slope 1.5 m/s^2).
    let first = &ours[0].features[N_TABLE1_FEATURES..];
    assert!(
        (1.2..1.6).contains(&first[1]) && (1.2..1.6).contains(&first[2]),
        "{first:?}"
    );
}

#[test]
fn driver_clustering_matches_numpy_and_scikit_fuzzy() {
    let Some(python) = steerfeel_testkit::require_or_skip(
        steerfeel_testkit::Tool::PyrefPython,
        "driver_clustering_matches_numpy_and_scikit_fuzzy",
    ) else {
        return;
    };
    // 160 events of 16 drivers (3 / 8 / 5: uneven, so that swapped style names show), each
    // driver's events of one style, interleaved so that drivers first appear in a mixed order;
    // three gross errors (a stuck sensor reading 20x) for screening to remove.
    let mut samples = common::synthetic_features([30, 80, 50], 5);
    for i in [3usize, 100, 150] {
        samples[i].features[4] *= 20.0;
    }
    let per_style = [3usize, 8, 5];
    let mut seen = [0usize; 3];
    for s in samples.iter_mut() {
        let style = s.truth.expect("synthetic truth");
        let j = seen[style.index()];
        seen[style.index()] += 1;
        s.driver = Some(format!("{}-{}", style.name(), j % per_style[style.index()]));
    }
    let options = TrainOptions {
        cluster: ClusterUnit::Drivers,
        fcm_tolerance: 1e-9,
        ..TrainOptions::paper()
    };
    let (model, report) = train(&samples, &options).expect("trains");
    assert!(report.fcm_converged);
    assert!(report.events_removed >= 3, "{}", report.events_removed);
    // The kept events and their projected points, as training computed them.
    let inputs: Vec<_> = samples
        .iter()
        .map(|s| model.input_features(&s.features))
        .collect();
    let kept = screen_outliers(&inputs, options.outlier_iqr_k).kept;
    assert_eq!(kept.len(), report.events_kept);
    let points: Vec<[f64; 3]> = kept.iter().map(|&i| model.project(&inputs[i])).collect();
    let drivers: Vec<&str> = kept
        .iter()
        .map(|&i| samples[i].driver.as_deref().expect("driver"))
        .collect();
    let mut first_seen: Vec<&str> = Vec::new();
    for d in &drivers {
        if !first_seen.contains(d) {
            first_seen.push(d);
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let points_path = dir.path().join("points.csv");
    let drivers_path = dir.path().join("drivers.txt");
    let u0_path = dir.path().join("u0.csv");
    write_rows(&points_path, &points);
    std::fs::write(&drivers_path, drivers.join("\n") + "\n").expect("write");
    write_rows(
        &u0_path,
        &random_memberships(first_seen.len(), options.seed),
    );
    let reference = run(
        &python,
        "driver_fcm_ref.py",
        &[&points_path, &drivers_path, &u0_path],
        &[
            options.fuzzifier_m.to_string(),
            options.fcm_tolerance.to_string(),
            options.fcm_max_iterations.to_string(),
        ],
    );
    // Our centres are in style order: find which of theirs each one is.
    let theirs_c: Vec<Vec<f64>> = reference["centers"]
        .as_array()
        .expect("centers")
        .iter()
        .map(floats)
        .collect();
    let ours_c: Vec<[f64; 3]> = model
        .fcm
        .centers
        .iter()
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let perm = match_centres(&ours_c, &theirs_c, 1e-6);
    let their_iter = reference["iterations"].as_i64().expect("iterations");
    assert!(
        (report.fcm_iterations as i64 - their_iter).abs() <= 2,
        "iterations {} vs {their_iter}",
        report.fcm_iterations
    );
    // How many of the reference's membership rows have each style (argmax, our style order).
    let styles_of = |key: &str| -> [usize; 3] {
        let mut counts = [0usize; 3];
        for row in reference[key].as_array().expect(key) {
            let u = floats(row);
            let best = (0..3).fold(0, |b, k| if u[k] > u[b] { k } else { b });
            counts[(0..3).find(|&s| perm[s] == best).expect("mapped")] += 1;
        }
        counts
    };
    // Every kept event's memberships: the model labels new events from its centres, and the
    // network was trained on the events' memberships, whose labels are the report's cluster sizes.
    let event_u = reference["event_u"].as_array().expect("event_u");
    assert_eq!(event_u.len(), kept.len());
    let mut worst = 0.0f64;
    for (row, &i) in event_u.iter().zip(&kept) {
        let theirs = floats(row);
        let (_, ours) = model.fcm_label_of(&inputs[i]);
        for s in 0..3 {
            worst = worst.max((ours[s] - theirs[perm[s]]).abs());
        }
    }
    println!(
        "max event membership difference {worst:e}; iterations ours {} skfuzzy {their_iter}",
        report.fcm_iterations
    );
    assert!(worst < 1e-6, "max membership difference {worst}");
    let c = report.cluster_sizes;
    let events = styles_of("event_u");
    assert_eq!(
        [c.aggressive, c.normal, c.conservative],
        events,
        "events per cluster"
    );
    // Drivers per cluster, from their own memberships.
    let d = report.driver_cluster_sizes.expect("drivers clustered");
    let drivers_per = styles_of("driver_u");
    assert_eq!(
        [d.aggressive, d.normal, d.conservative],
        drivers_per,
        "drivers per cluster"
    );
    assert_eq!(drivers_per.iter().sum::<usize>(), first_seen.len());
    println!("drivers per cluster {drivers_per:?}, events {events:?}");
}
