//! How far an FCM-labelled recognizer can go on this population (issue 11, "The ceiling"): FCM
//! run on the drivers' latent parameters themselves (`steerfeel_style::ceiling`), over many
//! populations drawn exactly as `steerfeel population` draws them (train 28 drivers of seed S,
//! score 20 new ones of seed S + 500), with an independent check by scikit-fuzzy on the same
//! draws.
//!
//! The parameters a curve event's features can see are the lateral-acceleration tolerance and
//! the speed choice around the curve: the straight speed, the acceleration and the braking limits
//! (`crates/style/README.md`, "Driver features"). The others (preview, steering gain, reaction
//! time, steering noise, arm stiffnesses) shape the steering only in ways the features measure
//! weakly or not at all.

use std::process::Command;

use steerfeel_core::Style;
use steerfeel_sim::driver::StyleParams;
use steerfeel_style::ceiling::{fcm_on_parameters, CeilingScore};
use steerfeel_testkit::{require_or_skip, workspace_root, Tool};

const TRAIN_DRIVERS: usize = 28;
const NEW_DRIVERS: usize = 20;
/// Populations drawn; seeds from 1 000 on (not the recognition tests' 21-25).
const POPULATIONS: u64 = 400;
/// The recognition tests' seeds, for the per-seed figures.
const TEST_SEEDS: [u64; 5] = [21, 22, 23, 24, 25];

fn visible(p: &StyleParams) -> [f64; 4] {
    [
        p.lateral_accel_tolerance_mps2,
        p.straight_speed_mps,
        p.max_accel_mps2,
        p.max_brake_mps2,
    ]
}

/// All ten drawn parameters, in field order.
fn all_ten(p: &StyleParams) -> [f64; 10] {
    p.values()
}

fn rows<const D: usize>(
    count: usize,
    seed: u64,
    pick: fn(&StyleParams) -> [f64; D],
) -> Vec<([f64; D], Style)> {
    StyleParams::population(count, seed)
        .iter()
        .map(|p| (pick(p), p.style))
        .collect()
}

fn score<const D: usize>(seed: u64, m: f64, pick: fn(&StyleParams) -> [f64; D]) -> CeilingScore {
    fcm_on_parameters(
        &rows(TRAIN_DRIVERS, seed, pick),
        &rows(NEW_DRIVERS, seed + 500, pick),
        m,
        1,
    )
    .expect("FCM runs")
}

/// Mean new-driver accuracy over the populations, and the share of five-population groups whose
/// mean reaches 0.95 (the continuous bar is a mean over five seeds).
fn expected<const D: usize>(m: f64, pick: fn(&StyleParams) -> [f64; D]) -> (f64, f64, f64) {
    let scores: Vec<CeilingScore> = (0..POPULATIONS).map(|i| score(1000 + i, m, pick)).collect();
    let n = scores.len() as f64;
    let train = scores.iter().map(|s| s.training_agreement).sum::<f64>() / n;
    let new = scores.iter().map(|s| s.new_accuracy).sum::<f64>() / n;
    let groups: Vec<f64> = scores
        .chunks_exact(5)
        .map(|g| g.iter().map(|s| s.new_accuracy).sum::<f64>() / 5.0)
        .collect();
    let reach = groups.iter().filter(|&&a| a >= 0.95).count() as f64 / groups.len() as f64;
    (train, new, reach)
}

#[test]
fn fcm_on_the_visible_parameters_measured_exactly_sits_at_the_continuous_bar() {
    for (what, m) in [
        ("visible four, m = 2 (training's)", 2.0),
        ("visible four, m = 1.5", 1.5),
    ] {
        let (train, new, reach) = expected(m, visible);
        eprintln!(
            "{what}: training drivers {train:.3}, new drivers {new:.3}, five-seed mean >= 0.95 in {:.0} % of groups",
            100.0 * reach
        );
        // Even measured exactly, the parameters the features see leave FCM's clusters short of
        // the styles: below the 0.95 in expectation, so a recognizer trained on FCM's
        // labels cannot be expected to reach it.
        assert!(new > 0.85 && new < 0.95, "{what}: {new}");
    }
    let (train, new, reach) = expected(2.0, all_ten);
    eprintln!(
        "all ten, m = 2: training drivers {train:.3}, new drivers {new:.3}, five-seed mean >= 0.95 in {:.0} % of groups",
        100.0 * reach
    );
    for seed in TEST_SEEDS {
        let s = score(seed, 2.0, visible);
        eprintln!(
            "seed {seed} / {}: visible four, m = 2: training {:.3}, new {:.2}",
            seed + 500,
            s.training_agreement,
            s.new_accuracy
        );
    }
}

#[test]
fn scikit_fuzzy_finds_the_same_ceiling_on_the_same_draws() {
    let Some(python) = require_or_skip(
        Tool::PyrefPython,
        "fcm_ceiling::scikit_fuzzy_finds_the_same_ceiling_on_the_same_draws",
    ) else {
        return;
    };
    let dir = tempfile::tempdir().expect("temp dir");
    let draws = dir.path().join("draws.csv");
    let out = dir.path().join("ceiling.json");
    let seeds: Vec<u64> = (0..100).map(|i| 1000 + i).collect();
    let mut text = String::from("population,set,style,p0,p1,p2,p3\n");
    for &seed in &seeds {
        for (set, count, s) in [
            ("train", TRAIN_DRIVERS, seed),
            ("new", NEW_DRIVERS, seed + 500),
        ] {
            for (x, style) in rows(count, s, visible) {
                let v: Vec<String> = x.iter().map(|v| format!("{v:.17e}")).collect();
                text += &format!("{seed},{set},{},{}\n", style.index(), v.join(","));
            }
        }
    }
    std::fs::write(&draws, text).expect("write draws");
    let status = Command::new(&python)
        .arg(workspace_root().join("scripts/pyref/fcm_ceiling_ref.py"))
        .arg(&draws)
        .arg("2.0")
        .arg(&out)
        .status()
        .expect("python runs");
    assert!(status.success(), "fcm_ceiling_ref.py failed: {status}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("output")).expect("json");
    let theirs: Vec<f64> = json["new_accuracy"]
        .as_array()
        .expect("array")
        .iter()
        .map(|v| v.as_f64().expect("number"))
        .collect();
    assert_eq!(theirs.len(), seeds.len());
    let ours: Vec<f64> = seeds
        .iter()
        .map(|&s| score(s, 2.0, visible).new_accuracy)
        .collect();
    // Each side starts FCM from its own random memberships; on 28 points FCM nearly always
    // reaches the same optimum, so the populations agree one by one but for a rare local one.
    let differ = ours
        .iter()
        .zip(&theirs)
        .filter(|(a, b)| (*a - *b).abs() > 1e-9)
        .count();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    eprintln!(
        "new drivers: ours {:.4}, scikit-fuzzy {:.4}, {differ} of {} populations differ",
        mean(&ours),
        mean(&theirs),
        seeds.len()
    );
    assert!(differ <= 5, "{differ} populations differ");
    assert!((mean(&ours) - mean(&theirs)).abs() < 0.005);
}
