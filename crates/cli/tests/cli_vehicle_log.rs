//! `steerfeel vehicle check-log` on the real comma2k19 RAV4 log (MIT License, Copyright (c) 2018
//! comma.ai; data/real/README.md), and its refusals.

mod common;

use common::{path_str as s, stderr, steerfeel, tmp_dir, workspace};

fn real_log_args() -> Vec<String> {
    let log = workspace().join("data/real/comma2k19-rav4-60s.csv");
    let map = workspace().join("crates/style/maps/comma2k19-rav4.toml");
    [
        "vehicle",
        "check-log",
        "--log",
        s(&log),
        "--columns",
        s(&map),
    ]
    .iter()
    .map(|a| a.to_string())
    .collect()
}

#[test]
fn the_real_log_replays_and_fits_an_understeer_gradient() {
    let mut args = real_log_args();
    args.push("--json".into());
    let o = steerfeel(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["replay"]["samples"], 3000);
    assert!(v["replay"]["r_squared"].as_f64().unwrap() > 0.6, "{v}");
    let u = &v["understeer"];
    let preset = u["preset_gradient_rad_per_mps2"].as_f64().unwrap();
    let lo = u["dynamic"]["ci95_low_rad_per_mps2"].as_f64().unwrap();
    let hi = u["dynamic"]["ci95_high_rad_per_mps2"].as_f64().unwrap();
    assert!(lo < preset && preset < hi, "{u}");
    // The text form says the same thing in words.
    let o = steerfeel(
        &real_log_args()
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("dynamic replay") && text.contains("preset inside"),
        "{text}"
    );
}

#[test]
fn a_log_without_a_yaw_rate_or_a_bad_speed_floor_is_refused() {
    let d = tmp_dir("checklog");
    let file = d.join("log.csv");
    std::fs::write(
        &file,
        "time_s,speed_mps,steering_wheel_angle_rad,steering_wheel_rate_radps,torsion_bar_torque_nm,\
         lateral_accel_mps2\n0,10,0,0,0,0\n0.02,10,0,0,0,0\n",
    )
    .unwrap();
    let o = steerfeel(&["vehicle", "check-log", "--log", s(&file)]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("yaw_rate_radps"), "{}", stderr(&o));
    let mut args = real_log_args();
    args.extend(["--min-speed-mps".into(), "0".into()]);
    let o = steerfeel(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--min-speed-mps"), "{}", stderr(&o));
}
