//! The whole chain on synthetic CSV logs (kinematic stand-in for the simulator): train from a
//! population directory, recognize new drivers online, a mid-course style switch, sensor noise.

#![allow(clippy::needless_range_loop)] // index loops read clearest for small matrices

mod common;

use std::path::Path;
use std::sync::OnceLock;

use common::{draw_driver, write_log, write_population, Noise};
use steerfeel_core::recognizer::{update, RecognizerMode, RecognizerState, N_FEATURES};
use steerfeel_core::Style;
use steerfeel_style::rng::SplitMix64;
use steerfeel_style::{
    read_log, recognize_log, score_population, segment_events, train_from_dir, ColumnMap,
    FeatureSet, Model, PopulationScore, TrainOptions,
};

/// The training population (32 drivers, seed 1) and its model with the curve features, built
/// once for all tests. The stand-in's drivers differ in curve speed and steering entry time only,
/// and its speed jumps from one curve's value to the next: it has no braking or acceleration to
/// show, so the default driver set's speed-choice features are not modelled here (the simulator's
/// tests, `e2e_sim.rs` and `recognition_vs_truth.rs`, cover that set).
fn trained() -> &'static (tempfile::TempDir, Model) {
    static TRAINED: OnceLock<(tempfile::TempDir, Model)> = OnceLock::new();
    TRAINED.get_or_init(|| {
        let dir = tempfile::tempdir().expect("tmp");
        write_population(dir.path(), 32, 1, Noise::default());
        let options = TrainOptions {
            features: FeatureSet::Curve,
            ..TrainOptions::default()
        };
        let (model, report) = train_from_dir(dir.path(), &options).expect("trains");
        println!("{}", serde_json::to_string_pretty(&report).unwrap());
        assert_eq!(report.drivers, 32);
        // 11 curves per driver, each one event.
        assert_eq!(report.events_total, 32 * 11);
        assert!(
            report.held_out_accuracy >= 0.95,
            "held-out {}",
            report.held_out_accuracy
        );
        (dir, model)
    })
}

#[test]
fn online_and_offline_segmentation_find_the_same_events() {
    let (dir, model) = trained();
    let log = read_log(&dir.path().join("driver_000.csv"), &ColumnMap::default()).unwrap();
    let offline = segment_events(&log.samples, &model.thresholds.segmentation());
    let cfg = model.recognizer_config(RecognizerMode::Continuous);
    let mut state = RecognizerState::new();
    let online: Vec<_> = log
        .samples
        .iter()
        .filter_map(|s| update(&cfg, &mut state, s).completed)
        .collect();
    assert_eq!(offline.len(), 11);
    assert_eq!(online.len(), offline.len());
    for (a, b) in online.iter().zip(&offline) {
        assert_eq!(a.samples as usize, b.samples);
        assert_eq!(a.start_time_s, b.start_time_s);
        // All thirteen: Table 1 and the speed choice around the event (approach speed,
        // braking, exit acceleration), batch against streaming.
        for k in 0..N_FEATURES {
            assert!(
                (a.features[k] - b.features[k]).abs() <= 1e-12 * b.features[k].abs().max(1.0),
                "feature {k}: online {} offline {}",
                a.features[k],
                b.features[k]
            );
        }
    }
}

/// The training population (32 drivers, seed 1) with the paper's features, built once.
fn trained_paper() -> &'static (tempfile::TempDir, Model) {
    static TRAINED: OnceLock<(tempfile::TempDir, Model)> = OnceLock::new();
    TRAINED.get_or_init(|| {
        let dir = tempfile::tempdir().expect("tmp");
        write_population(dir.path(), 32, 1, Noise::default());
        let (model, _) = train_from_dir(dir.path(), &TrainOptions::paper()).expect("trains");
        (dir, model)
    })
}

/// One-shot scores of 20 new drivers (seed 2), clean and under sensor noise at documented
/// levels: angle 0.2 deg, rate 1 deg/s, torque 0.05 Nm, lateral acceleration 0.05 m/s^2, yaw
/// rate 0.2 deg/s (1 sigma, white, per sample).
fn one_shot_scores(model: &Model) -> (PopulationScore, PopulationScore) {
    let new_dir = tempfile::tempdir().unwrap();
    write_population(new_dir.path(), 20, 2, Noise::default());
    let score = score_population(model, new_dir.path(), RecognizerMode::Once).expect("scores");
    println!("{}", serde_json::to_string_pretty(&score).unwrap());
    let noisy_dir = tempfile::tempdir().unwrap();
    let noise = Noise {
        angle_rad: 0.2f64.to_radians(),
        rate_radps: 1f64.to_radians(),
        torque_nm: 0.05,
        accel_mps2: 0.05,
        yaw_radps: 0.2f64.to_radians(),
    };
    write_population(noisy_dir.path(), 20, 2, noise);
    let noisy = score_population(model, noisy_dir.path(), RecognizerMode::Once).expect("scores");
    println!(
        "clean: vs truth {} vs fcm {}; noisy: vs truth {} vs fcm {}",
        score.accuracy_vs_truth,
        score.accuracy_vs_fcm,
        noisy.accuracy_vs_truth,
        noisy.accuracy_vs_fcm
    );
    (score, noisy)
}

/// The clean bars: every driver has its one event, the network matches the FCM labels.
fn check_clean(score: &PopulationScore) {
    assert_eq!(score.drivers, 20);
    assert_eq!(score.drivers_without_event, 0);
    assert!(score.rows.iter().all(|r| r.events_used == 1));
    assert!(
        score.accuracy_vs_fcm >= 0.9,
        "vs FCM {}",
        score.accuracy_vs_fcm
    );
    // Overlapping latent parameters: truth accuracy is reported, expected well above chance.
    assert!(
        score.accuracy_vs_truth >= 0.6,
        "vs truth {}",
        score.accuracy_vs_truth
    );
}

/// The noise bars: at most 5 points against truth, at least 0.85 against FCM.
fn check_noise(score: &PopulationScore, noisy: &PopulationScore) {
    assert!((noisy.accuracy_vs_truth - score.accuracy_vs_truth).abs() <= 0.05 + 1e-9);
    assert!(noisy.accuracy_vs_fcm >= 0.85);
}

#[test]
fn one_shot_recognizes_new_drivers_like_their_fcm_labels() {
    let (score, noisy) = one_shot_scores(&trained().1);
    check_clean(&score);
    // Curve-normalized features, FCM over the drivers, on this stand-in: vs truth 1.00, vs FCM
    // 1.00.
    assert!(
        score.accuracy_vs_truth >= 0.95,
        "{}",
        score.accuracy_vs_truth
    );
    assert!(noisy.accuracy_vs_fcm >= 0.85);
}

// With FCM over the events this bar was missed on this kinematic stand-in: the sensor noise cost
// the curve features 0.10 against truth (1.00 -> 0.90; two of 20 drivers near a boundary). With
// FCM over the drivers (the default since 2026-12-22) it costs 0.05 (1.00 -> 0.95), at the bar.
// (On the simulator it costs nothing: `e2e_sim::sensor_noise_costs_at_most_five_points`.)
#[test]
fn sensor_noise_costs_the_curve_features_at_most_five_points() {
    let (score, noisy) = one_shot_scores(&trained().1);
    check_noise(&score, &noisy);
}

#[test]
fn with_the_papers_features_one_shot_matches_fcm_and_noise_costs_little() {
    let (score, noisy) = one_shot_scores(&trained_paper().1);
    check_clean(&score);
    check_noise(&score, &noisy);
}

#[test]
fn continuous_mode_follows_a_switch_from_conservative_to_aggressive_and_one_shot_does_not() {
    let model = &trained().1;
    let mut rng = SplitMix64::new(77);
    let cons = draw_driver(Style::Conservative, &mut rng);
    let aggr = draw_driver(Style::Aggressive, &mut rng);
    // Six conservative curves, then six aggressive ones.
    let drivers: Vec<_> = (0..12).map(|k| if k < 6 { cons } else { aggr }).collect();
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("switch.csv");
    write_log(&p, &drivers, 12, Noise::default(), 5);
    let once = recognize_log(model, &p, RecognizerMode::Once, None).expect("once");
    let cont = recognize_log(model, &p, RecognizerMode::Continuous, None).expect("continuous");
    assert_eq!(once.style, Some(Style::Conservative));
    assert_eq!(once.events_used, 1);
    assert_eq!(cont.style, Some(Style::Aggressive));
    assert_eq!(cont.events_used, 12);
    // Before the switch continuous mode holds conservative; after it, it follows within four
    // events (two confident aggressive votes are needed; this drawn aggressive driver has some
    // borderline curves that vote below the 0.6 confidence or for normal).
    assert!(cont.events[..6]
        .iter()
        .all(|e| e.decision == Some(Style::Conservative)));
    let switched = cont
        .events
        .iter()
        .position(|e| e.decision == Some(Style::Aggressive));
    println!("switched at event {switched:?}");
    assert!(matches!(switched, Some(7..=9)), "{:?}", cont.events);
    assert!(cont.events[switched.unwrap_or(0)..]
        .iter()
        .all(|e| e.decision == Some(Style::Aggressive)));

    // A single odd event: conservative with one aggressive curve in the middle.
    let drivers: Vec<_> = (0..11).map(|k| if k == 5 { aggr } else { cons }).collect();
    let p = dir.path().join("odd.csv");
    write_log(&p, &drivers, 11, Noise::default(), 6);
    let cont = recognize_log(model, &p, RecognizerMode::Continuous, None).expect("continuous");
    assert_eq!(
        cont.events[5].style,
        Some(Style::Aggressive),
        "the odd event itself is aggressive"
    );
    assert!(
        cont.events
            .iter()
            .all(|e| e.decision == Some(Style::Conservative)),
        "{:?}",
        cont.events
    );
}

fn real_log() -> std::path::PathBuf {
    std::env::var_os("STEERFEEL_REAL_LOG")
        .map(Into::into)
        .unwrap_or_else(|| {
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/real/comma2k19-rav4-60s.csv")
        })
}

#[test]
fn real_comma2k19_log_gives_a_plain_no_event_answer_or_a_style() {
    let path = real_log();
    assert!(
        path.exists(),
        "real log not found at {} (set STEERFEEL_REAL_LOG to its path)",
        path.display()
    );
    let map = ColumnMap::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/comma2k19-rav4.toml"),
    )
    .unwrap();
    let model = &trained().1;
    for mode in [RecognizerMode::Once, RecognizerMode::Continuous] {
        let r = recognize_log(model, &path, mode, Some(&map))
            .expect("the real log reads through the map");
        assert_eq!(r.samples, 3000);
        assert!((r.duration_s - 59.98).abs() < 0.05, "{}", r.duration_s);
        // |angle| never exceeds 4.6 deg there: no event, and it says so.
        assert_eq!(r.style, None);
        assert_eq!(r.events_used, 0);
        let msg = r.message.clone().expect("a plain message");
        assert!(
            msg.contains("no steering event") && msg.contains("10.0 deg"),
            "{msg}"
        );
        let json = serde_json::to_value(&r).unwrap();
        assert!(json["style"].is_null());
    }
    // With the threshold lowered to 2 deg (and events of 0.5 s kept) the same log does yield
    // events: a style with probabilities that sum to one, from real data.
    let mut low = model.clone();
    low.thresholds.on_threshold_rad = 2f64.to_radians();
    low.thresholds.off_threshold_rad = 1.5f64.to_radians();
    low.thresholds.min_duration_s = 0.5;
    let r = recognize_log(&low, &path, RecognizerMode::Continuous, Some(&map)).expect("reads");
    println!("real log at 2 deg: {}", serde_json::to_string(&r).unwrap());
    assert!(r.events_used >= 1 && r.style.is_some());
    let p = r.probabilities;
    assert!((p.aggressive + p.normal + p.conservative - 1.0).abs() < 1e-9);
}
