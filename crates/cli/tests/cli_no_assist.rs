//! `simulate --controller none`: the motor is off, as in an EPS failure. The path-following driver
//! still completes the 60 km/h double lane change on a dry road, steering harder: its peak
//! torsion-bar torque is at least 1.5x what it needs with the baseline assist.

mod common;

use common::{path_str, stderr, steerfeel, tmp_dir};

fn dlc_metrics(dir: &std::path::Path, controller: &str) -> serde_json::Value {
    let (csv, json) = (
        dir.join(format!("{controller}.csv")),
        dir.join(format!("{controller}.json")),
    );
    let o = steerfeel(&[
        "simulate",
        "--scenario",
        "dlc",
        "--controller",
        controller,
        "--out",
        path_str(&csv),
        "--metrics",
        path_str(&json),
    ]);
    assert!(o.status.success(), "{controller}: {}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        !text.contains("NaN") && !text.contains("inf"),
        "{controller}: non-finite cells"
    );
    serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap()
}

#[test]
fn without_assist_the_driver_completes_the_lane_change_and_steers_harder() {
    let dir = tmp_dir("no-assist");
    let baseline = dlc_metrics(&dir, "baseline");
    let none = dlc_metrics(&dir, "none");
    assert_eq!(none["cones_hit"].as_u64(), Some(0), "{none}");
    let (b, n) = (
        baseline["max_torque_nm"].as_f64().unwrap(),
        none["max_torque_nm"].as_f64().unwrap(),
    );
    assert!(
        n >= 1.5 * b,
        "peak driver torque {n:.2} Nm unassisted vs {b:.2} Nm assisted"
    );
    // The personalized-only flags are refused with it.
    let o = steerfeel(&[
        "simulate",
        "--scenario",
        "dlc",
        "--controller",
        "none",
        "--style",
        "normal",
        "--out",
        path_str(&dir.join("x.csv")),
    ]);
    assert!(
        !o.status.success() && stderr(&o).contains("--style"),
        "{}",
        stderr(&o)
    );
}
