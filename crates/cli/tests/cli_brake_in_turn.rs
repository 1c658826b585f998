//! `simulate --scenario brake-in-turn`, `--decel-mps2` and `--tire-forces`, and `vehicle info`'s
//! load-transfer figures, end to end.

mod common;

use common::{stderr, steerfeel, tmp_dir};

fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn brake_in_turn_with_combined_slip_stays_in_the_friction_circle_and_logs_the_deceleration() {
    let d = tmp_dir("bit");
    let (csv, json) = (d.join("b.csv"), d.join("b.json"));
    let o = steerfeel(&[
        "simulate",
        "--scenario",
        "brake-in-turn",
        "--tire-forces",
        "combined",
        "--mu",
        "0.3",
        "--out",
        csv.to_str().unwrap(),
        "--metrics",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v["kind"], "brake-in-turn");
    let g = v["max_combined_accel_g"].as_f64().unwrap();
    assert!(g > 0.2 && g <= 1.03 * 0.3, "{g}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let ax = column(&text, "longitudinal_accel_mps2");
    assert!(ax.iter().all(|a| a.is_finite()));
    // The brakes decelerate the car: on snow by about what the road allows.
    let min = ax.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(min < -2.0 && min > -0.3 * 9.81 * 1.03, "{min}");
    // Static tire forces: the same run leaves the circle (braking bypasses the tires).
    let o = steerfeel(&[
        "simulate",
        "--scenario",
        "brake-in-turn",
        "--tire-forces",
        "static",
        "--mu",
        "0.3",
        "--out",
        csv.to_str().unwrap(),
        "--metrics",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let w: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert!(w["max_combined_accel_g"].as_f64().unwrap() > 1.03 * 0.3);
}

#[test]
fn bad_decel_and_tire_forces_are_refused_by_name() {
    let d = tmp_dir("bitbad");
    let out = d.join("x.csv");
    let run = |extra: &[&str]| {
        let mut args = vec!["simulate", "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        steerfeel(&args)
    };
    let o = run(&["--scenario", "brake-in-turn", "--decel-mps2", "-1"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--decel-mps2"), "{}", stderr(&o));
    let o = run(&["--scenario", "dlc", "--decel-mps2", "3"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("brake-in-turn only"), "{}", stderr(&o));
    let o = run(&["--scenario", "dlc", "--tire-forces", "magic"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("tire-forces"), "{}", stderr(&o));
    assert!(!out.exists());
}

#[test]
fn vehicle_info_json_has_the_load_transfer_figures() {
    let o = steerfeel(&["vehicle", "info", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["cg_height_m"].as_f64(), Some(0.55));
    assert_eq!(v["track_width_m"].as_f64(), Some(1.58));
    // The default plant is the realistic one: load transfer and combined slip.
    assert_eq!(v["tire_force_model"], "combined");
}
