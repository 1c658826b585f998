//! End to end on the real simulator: drivers of the closed loop (vehicle, EPS with the baseline
//! controller, path-following driver) drive the eleven-curve course; the pipeline trains on one
//! population and the online recognizer is scored on new drivers, under sensor noise, and on a
//! driver who switches from conservative to aggressive.
//!
//! One population is driven once for all tests (about 50 course drives, ~30 s CPU): 28
//! training drivers (seed 1, about 300 events after screening, the paper's count), 20 new
//! drivers (seed 2) and the two typical drivers of the switch.

use std::sync::OnceLock;

use steerfeel_core::recognizer::{RecognizerInput, RecognizerMode};
use steerfeel_core::Style;
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::population::drive_drivers;
use steerfeel_sim::trace::recognizer_inputs;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};
use steerfeel_style::rng::SplitMix64;
use steerfeel_style::{
    recognize_samples, segment_events, train, Model, TrainOptions, TrainReport, TrainingSample,
};

const TRAIN_DRIVERS: usize = 28;
const NEW_DRIVERS: usize = 20;

struct Fixture {
    model: Model,
    report: TrainReport,
    /// New drivers: latent style and samples.
    new: Vec<(Style, Vec<RecognizerInput>)>,
    /// Typical conservative drive, then typical aggressive drive, time continuous.
    switch: Vec<RecognizerInput>,
    /// Start time of the aggressive half (s).
    switch_time_s: f64,
    /// The same events trained with the paper's Table 1 features.
    paper_report: TrainReport,
}

fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let start = std::time::Instant::now();
        let mut params = StyleParams::population(TRAIN_DRIVERS, 1);
        params.extend(StyleParams::population(NEW_DRIVERS, 2));
        params.push(StyleParams::typical(Style::Conservative));
        params.push(StyleParams::typical(Style::Aggressive));
        let plant = PlantConfig {
            vehicle: VehicleParams::paper(),
            eps: EpsParams::default(),
            road: RoadSurface::DRY,
        };
        let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
        let runs = drive_drivers(&params, 11, &plant, threads, &|_| {}).expect("drives");
        println!(
            "drove {} drivers in {:.1} s",
            runs.len(),
            start.elapsed().as_secs_f64()
        );
        let options = TrainOptions::default();
        let mut samples = Vec::new();
        for r in &runs[..TRAIN_DRIVERS] {
            for e in segment_events(&recognizer_inputs(&r.trace), &options.segmentation) {
                samples.push(TrainingSample {
                    features: e.features,
                    driver: Some(r.driver.to_string()),
                    truth: Some(r.params.style),
                });
            }
        }
        let (model, report) = train(&samples, &options).expect("trains");
        let (_, paper_report) = train(&samples, &TrainOptions::paper()).expect("trains");
        let new = runs[TRAIN_DRIVERS..TRAIN_DRIVERS + NEW_DRIVERS]
            .iter()
            .map(|r| (r.params.style, recognizer_inputs(&r.trace)))
            .collect();
        let mut switch = recognizer_inputs(&runs[TRAIN_DRIVERS + NEW_DRIVERS].trace);
        let t0 = switch.last().map_or(0.0, |s| s.time_s) + 0.02;
        switch.extend(
            recognizer_inputs(&runs[TRAIN_DRIVERS + NEW_DRIVERS + 1].trace)
                .into_iter()
                .map(|s| RecognizerInput {
                    time_s: s.time_s + t0,
                    ..s
                }),
        );
        println!("fixture ready in {:.1} s", start.elapsed().as_secs_f64());
        Fixture {
            model,
            report,
            paper_report,
            new,
            switch,
            switch_time_s: t0,
        }
    })
}

/// Scores of the new drivers: (vs FCM labels, vs latent truth, each driver's probabilities).
fn score(f: &Fixture, noise: Option<u64>, mode: RecognizerMode) -> (f64, f64, Vec<[f64; 3]>) {
    let (mut ok_fcm, mut ok_truth) = (0usize, 0usize);
    let mut probabilities = Vec::new();
    for (i, (truth, samples)) in f.new.iter().enumerate() {
        let samples = match noise {
            Some(seed) => noisy(samples, seed.wrapping_add(i as u64)),
            None => samples.clone(),
        };
        let rep = recognize_samples(&f.model, &samples, mode);
        probabilities.push(rep.probabilities.to_array());
        let events = segment_events(&samples, &f.model.thresholds.segmentation());
        let Some(style) = rep.style else { continue };
        // The FCM label of the event the one-shot decision used (the first).
        let fcm = f.model.fcm_label(&events[0].features).0;
        println!(
            "driver {i:2} noise {noise:?}: truth {truth:?} fcm {fcm:?} recognized {style:?} {:?}",
            rep.probabilities.to_array()
        );
        ok_fcm += usize::from(fcm == style);
        ok_truth += usize::from(*truth == style);
    }
    let n = f.new.len() as f64;
    (ok_fcm as f64 / n, ok_truth as f64 / n, probabilities)
}

/// Sensor noise at the documented levels (1 sigma, white, per sample): angle 0.2 deg, rate
/// 1 deg/s, torque 0.05 Nm, lateral acceleration 0.05 m/s^2, yaw rate 0.2 deg/s. Speed is left
/// clean (wheel-speed sensors are far better than these).
fn noisy(samples: &[RecognizerInput], seed: u64) -> Vec<RecognizerInput> {
    let mut rng = SplitMix64::new(seed);
    samples
        .iter()
        .map(|s| RecognizerInput {
            steering_wheel_angle_rad: s.steering_wheel_angle_rad
                + 0.2f64.to_radians() * rng.normal(),
            steering_wheel_rate_radps: s.steering_wheel_rate_radps
                + 1f64.to_radians() * rng.normal(),
            torsion_bar_torque_nm: s.torsion_bar_torque_nm + 0.05 * rng.normal(),
            lateral_accel_mps2: s.lateral_accel_mps2 + 0.05 * rng.normal(),
            yaw_rate_radps: s.yaw_rate_radps + 0.2f64.to_radians() * rng.normal(),
            ..*s
        })
        .collect()
}

#[test]
fn offline_training_on_simulated_drivers() {
    let r = &fixture().report;
    println!(
        "events {} kept {} retained {:.4} clusters {:?} held-out {:.3} confusion {:?} \
         fcm-vs-truth events {:?} drivers {:?} truth-vs-fcm {:?}",
        r.events_total,
        r.events_kept,
        r.retained_variance_ratio,
        r.cluster_sizes,
        r.held_out_accuracy,
        r.held_out_confusion,
        r.fcm_agreement_with_truth,
        r.fcm_driver_agreement_with_truth,
        r.truth_vs_fcm_confusion
    );
    // About eleven curves per driver, each one event (a driver who loses control adds a few).
    assert!(
        (9 * TRAIN_DRIVERS..=15 * TRAIN_DRIVERS).contains(&r.events_total),
        "{}",
        r.events_total
    );
    // The paper's sample count: about 300 after screening.
    assert!((240..=380).contains(&r.events_kept), "{}", r.events_kept);
    // The paper's claim (DESIGN: PCA 10D -> 3D keeps > 95 %) is about its Table 1 features,
    // eight of which measure one thing, the curve speed. The default driver set keeps six less
    // redundant features, so three components carry less of their variance (README).
    let paper = &fixture().paper_report;
    println!(
        "retained by three components: driver features {:.4}, paper's {:.4}",
        r.retained_variance_ratio, paper.retained_variance_ratio
    );
    assert!(
        paper.retained_at_least_95_percent,
        "{}",
        paper.retained_variance_ratio
    );
    assert_eq!(r.held_out_per_style.aggressive, 20);
    assert_eq!(r.held_out_per_style.normal, 20);
    assert_eq!(r.held_out_per_style.conservative, 20);
    assert!(r.held_out_accuracy >= 0.95, "{}", r.held_out_accuracy);
    // Every cluster is a real share of the events (1:2:1 would be 25 / 50 / 25 %).
    let n = r.events_kept as f64;
    for s in Style::ALL {
        let share = r.cluster_sizes.get(s) as f64 / n;
        assert!((0.12..=0.55).contains(&share), "{s:?} {share}");
    }
    // The FCM labels follow the latent styles better than chance per event and per driver.
    // regression guard: the bar it stands for is "better than chance" (1/3 for three styles);
    // 0.45 held the level measured with the paper's features and an earlier driver model (0.50
    // per event and per driver). With the defaults (driver features, FCM over the drivers) it
    // measures 0.81 per event and 0.93 per driver. A drop below 0.45 means the driver model or
    // the pipeline changed, not that the criterion failed. The style README reports the figures.
    let chance = 1.0 / 3.0;
    let (per_event, per_driver) = (
        r.fcm_agreement_with_truth.unwrap_or(0.0),
        r.fcm_driver_agreement_with_truth.unwrap_or(0.0),
    );
    assert!(
        per_event > chance && per_driver > chance,
        "{per_event} {per_driver}"
    );
    assert!(
        per_event > 0.45,
        "regression guard (measured 0.50): {per_event}"
    );
    assert!(
        per_driver > 0.45,
        "regression guard (measured 0.50): {per_driver}"
    );
}

/// One-shot scores of the new drivers, clean and under added sensor noise, and the largest
/// probability change the noise makes.
fn one_shot_scores() -> ((f64, f64), (f64, f64), f64) {
    let f = fixture();
    let (fcm, truth, p) = score(f, None, RecognizerMode::Once);
    let (fcm_noisy, truth_noisy, p_noisy) = score(f, Some(99), RecognizerMode::Once);
    let shift = p
        .iter()
        .zip(&p_noisy)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max);
    println!(
        "one-shot on {NEW_DRIVERS} new drivers: vs FCM {fcm:.3}, vs truth {truth:.3}; \
         with sensor noise: vs FCM {fcm_noisy:.3}, vs truth {truth_noisy:.3}; largest \
         probability change {shift:.3}"
    );
    ((fcm, truth), (fcm_noisy, truth_noisy), shift)
}

#[test]
fn one_shot_on_new_drivers_and_under_sensor_noise() {
    let ((fcm, truth), _, shift) = one_shot_scores();
    // The README's bar for one-shot recognition of new drivers: >= 90 % against the FCM labels
    // (measured 1.00 with the defaults, driver features and FCM over the drivers, on the
    // realistic plant; 0.90 with FCM over the events; 0.90 with the paper's on the ideal plant).
    assert!(fcm >= 0.90, "vs FCM {fcm}");
    // Latent styles overlap on purpose; the honest figure is reported above. Always answering
    // "normal" would score 0.5, so the criterion is "better than always normal".
    // regression guard: 0.6 was the measured value with the paper's features on the ideal plant
    // (12 of 20 drivers; 0.70 on the realistic one; 0.90 with the defaults, driver features and
    // FCM over the drivers), above the 0.5 bar it stands for; a drop means the driver model or
    // the pipeline changed.
    assert!(truth > 0.5, "vs truth {truth}");
    assert!(
        truth >= 0.6,
        "regression guard (measured 0.60): vs truth {truth}"
    );
    // Added sensor noise moves every probability only a little.
    assert!(shift <= 0.1, "{shift}");
}

// With the paper's features this bar was missed on the realistic plant: the added noise cost
// 0.10 against the FCM labels (1.00 -> 0.90) and against truth (0.70 -> 0.60). With the curve
// normalization it costs nothing (vs FCM 1.00, vs truth 0.95, both with and without noise).
#[test]
fn sensor_noise_costs_at_most_five_points() {
    let ((fcm, truth), (fcm_noisy, truth_noisy), _) = one_shot_scores();
    // Design bar: noise costs at most 5 points. It can also gain: drivers whose first event sits
    // on the normal / conservative boundary, with the two probabilities within 0.02, may flip
    // either way.
    assert!(fcm_noisy >= fcm - 0.05 - 1e-9, "{fcm} -> {fcm_noisy}");
    assert!(
        truth_noisy >= truth - 0.05 - 1e-9,
        "{truth} -> {truth_noisy}"
    );
}

#[test]
fn continuous_mode_follows_a_switch_to_aggressive_and_one_shot_does_not() {
    let f = fixture();
    let once = recognize_samples(&f.model, &f.switch, RecognizerMode::Once);
    let cont = recognize_samples(&f.model, &f.switch, RecognizerMode::Continuous);
    for e in &cont.events {
        println!(
            "{:8.1} s {:?} {:?} -> {:?}",
            e.start_time_s,
            e.style,
            e.probabilities.to_array(),
            e.decision
        );
    }
    assert_eq!(once.style, Some(Style::Conservative));
    assert_eq!(once.events_used, 1);
    assert_eq!(cont.style, Some(Style::Aggressive));
    // While the conservative driver drives, continuous mode says conservative throughout.
    let (before, after): (Vec<_>, Vec<_>) = cont
        .events
        .iter()
        .partition(|e| e.end_time_s < f.switch_time_s);
    assert!(before.len() >= 9, "{}", before.len());
    assert!(before
        .iter()
        .all(|e| e.decision == Some(Style::Conservative)));
    // After the switch it follows within four events and stays.
    let k = after
        .iter()
        .position(|e| e.decision == Some(Style::Aggressive))
        .expect("follows the switch");
    println!("switched after {} aggressive events", k + 1);
    assert!(k < 4, "{k}");
    assert!(after[k..]
        .iter()
        .all(|e| e.decision == Some(Style::Aggressive)));
}
