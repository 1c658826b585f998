//! The `steerfeel` binary end to end: vehicle info, simulate, determinism and bad input.

mod common;

use common::{stderr, steerfeel, tmp_dir};
use std::path::Path;
use std::process::Output;

#[test]
fn vehicle_info_json_reports_oversteer_of_the_printed_table() {
    let o = steerfeel(&["vehicle", "info", "--vehicle", "paper-as-printed", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let k = v["understeer_gradient_deg_per_g"].as_f64().unwrap();
    assert!(k < -4.0 && k > -4.4, "{k}");
    let crit = v["critical_speed_kph"].as_f64().unwrap();
    assert!((crit - 68.0).abs() < 1.5, "{crit}");
    assert!(v["characteristic_speed_kph"].is_null());
    let o = steerfeel(&["vehicle", "info", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["critical_speed_kph"].is_null());
    assert!((v["characteristic_speed_kph"].as_f64().unwrap() - 77.0).abs() < 1.5);
    for (key, value) in [
        ("yaw_inertia_kg_m2", 1536.7),
        ("front_cornering_stiffness_n_per_rad", 68_000.0),
        ("rear_cornering_stiffness_n_per_rad", 64_000.0),
        // The default (realistic) plant's tires lag over Pacejka's passenger-car 0.5 m.
        ("front_relaxation_length_m", 0.5),
        ("rear_relaxation_length_m", 0.5),
    ] {
        assert_eq!(v[key].as_f64(), Some(value), "{key} in {v}");
    }
}

#[test]
fn a_bad_vehicle_file_is_refused_with_the_field_named() {
    let d = tmp_dir("badveh");
    let good = steerfeel(&["vehicle", "info", "--json"]);
    assert!(good.status.success());
    let file = d.join("car.toml");
    std::fs::write(
        &file,
        "name = \"x\"\nmass_kg = -1.0\ncg_to_front_axle_m = 1.0\ncg_to_rear_axle_m = 1.5\n\
         front_cornering_stiffness_n_per_rad = 60000.0\nrear_cornering_stiffness_n_per_rad = 60000.0\n\
         yaw_inertia_kg_m2 = 1500.0\nsteering_ratio = 16.0\nwidth_m = 1.8\nlength_m = 4.5\n\
         max_road_wheel_angle_rad = 0.6\n",
    )
    .unwrap();
    let o = steerfeel(&["vehicle", "info", "--vehicle", file.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("mass_kg"), "{}", stderr(&o));
    std::fs::write(&file, "name = \"x\"\nmass_kg = 1500.0\n").unwrap();
    let o = steerfeel(&["vehicle", "info", "--vehicle", file.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("missing field"), "{}", stderr(&o));
}

fn simulate(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["simulate", "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    steerfeel(&args)
}

#[test]
fn the_same_command_gives_byte_identical_csv() {
    let d = tmp_dir("determinism");
    let (a, b) = (d.join("a.csv"), d.join("b.csv"));
    for p in [&a, &b] {
        let o = simulate(p, &["--scenario", "return", "--seed", "3"]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let (x, y) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert!(x.len() > 10_000);
    assert_eq!(x, y);
    let header = String::from_utf8_lossy(&x)
        .lines()
        .next()
        .unwrap()
        .to_string();
    for col in [
        "speed_mps",
        "steering_wheel_angle_rad",
        "steering_wheel_rate_radps",
        "torsion_bar_torque_nm",
        "assist_torque_nm",
        "lateral_accel_mps2",
        "yaw_rate_radps",
        "road_wheel_angle_rad",
        "x_m",
        "y_m",
    ] {
        assert!(header.contains(col), "{col} missing from {header}");
    }
    assert!(header.starts_with("time_s,"));
}

#[test]
fn metrics_json_has_unit_suffixed_keys() {
    let d = tmp_dir("metrics");
    let (csv, json) = (d.join("r.csv"), d.join("r.json"));
    let o = simulate(
        &csv,
        &["--scenario", "return", "--metrics", json.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    for key in [
        "residual_angle_deg_3s",
        "residual_angle_deg_20s",
        "returnability_pct",
        "overshoot_deg",
    ] {
        assert!(v[key].is_number(), "{key} in {v}");
    }
}

#[test]
fn sine_steer_metrics_and_its_flags() {
    let d = tmp_dir("sine");
    let (csv, json) = (d.join("s.csv"), d.join("s.json"));
    let o = simulate(
        &csv,
        &[
            "--scenario",
            "sine-steer",
            "--frequency-hz",
            "2",
            "--amplitude-deg",
            "5",
            "--relaxation-length-m",
            "0",
            "--metrics",
            json.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v["kind"], "sine-steer");
    assert_eq!(v["frequency_hz"].as_f64(), Some(2.0));
    let amplitude = v["steering_wheel_amplitude_deg"].as_f64().unwrap();
    assert!((amplitude - 5.0).abs() < 0.3, "{amplitude}");
    for key in ["yaw_rate_gain_per_s", "lateral_accel_gain_mps2_per_rad"] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key} in {v}");
    }
    for key in ["yaw_rate_phase_deg", "lateral_accel_phase_deg"] {
        let p = v[key].as_f64().unwrap();
        assert!((-180.0..0.0).contains(&p), "{key} = {p}: the response lags");
    }
    // The tire lag adds phase at 2 Hz.
    let lagged = d.join("l.json");
    let o = simulate(
        &csv,
        &[
            "--scenario",
            "sine-steer",
            "--frequency-hz",
            "2",
            "--amplitude-deg",
            "5",
            "--relaxation-length-m",
            "0.5",
            "--metrics",
            lagged.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let w: serde_json::Value = serde_json::from_slice(&std::fs::read(&lagged).unwrap()).unwrap();
    let shift =
        w["yaw_rate_phase_deg"].as_f64().unwrap() - v["yaw_rate_phase_deg"].as_f64().unwrap();
    assert!(shift < -5.0, "phase shift by the lag {shift} deg");
    let out = d.join("x.csv");
    let o = simulate(
        &out,
        &["--scenario", "sine-steer", "--relaxation-length-m", "-1"],
    );
    assert!(!o.status.success());
    assert!(stderr(&o).contains("relaxation"), "{}", stderr(&o));
    let o = simulate(&out, &["--scenario", "dlc", "--frequency-hz", "1"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("sine-steer only"), "{}", stderr(&o));
    let o = simulate(&out, &["--scenario", "sine-steer", "--frequency-hz", "50"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("frequency_hz"), "{}", stderr(&o));
    assert!(!out.exists());
}

#[test]
fn with_stick_slip_friction_the_released_wheel_stops_and_with_smooth_friction_it_creeps() {
    let d = tmp_dir("friction");
    let residuals = |friction: Option<&str>| {
        let (csv, json) = (d.join("f.csv"), d.join("f.json"));
        let mut extra = vec!["--scenario", "return", "--metrics", json.to_str().unwrap()];
        if let Some(f) = friction {
            extra.extend_from_slice(&["--friction", f]);
        }
        let o = simulate(&csv, &extra);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
        let get = |k: &str| v[k].as_f64().unwrap_or(f64::NAN);
        (get("residual_angle_deg_3s"), get("residual_angle_deg_20s"))
    };
    let (s3, s20) = residuals(Some("stick-slip"));
    assert!(
        s20 > 1.0 && (s20 - s3).abs() <= 0.3,
        "stick-slip: {s3} -> {s20} deg"
    );
    // The default plant is the realistic one: stick-slip.
    assert_eq!(residuals(None), (s3, s20));
    let (c3, c20) = residuals(Some("smooth"));
    assert!(c3 - c20 > 0.3, "smooth: {c3} -> {c20} deg");
}

#[test]
fn unknown_scenario_and_flags_fail_cleanly_and_leave_no_output() {
    let d = tmp_dir("bad");
    let out = d.join("x.csv");
    let o = simulate(&out, &["--scenario", "slalom"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("slalom") && e.contains("on-center"), "{e}");
    assert!(!out.exists());
    let o = simulate(&out, &["--scenario", "dlc", "--wheels", "4"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--wheels"), "{}", stderr(&o));
    assert!(!out.exists());
    let o = simulate(&out, &["--scenario", "dlc", "--mu", "nan"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--mu"), "{}", stderr(&o));
    assert!(!out.exists());
    // An unwritable output: nothing half-written, a clear error.
    let o = simulate(&d.join("no/such/dir/x.csv"), &["--scenario", "return"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("cannot write"), "{}", stderr(&o));
}

#[test]
fn a_run_above_the_critical_speed_warns() {
    let d = tmp_dir("crit");
    let o = simulate(
        &d.join("x.csv"),
        &[
            "--scenario",
            "return",
            "--vehicle",
            "paper-as-printed",
            "--speed-kph",
            "80",
        ],
    );
    assert!(stderr(&o).contains("critical speed"), "{}", stderr(&o));
}
