//! `simulate --controller personalized`: the feel columns, the tracking metrics, the plots, the
//! MPC tracker flag, and `compare`'s bad input.

mod common;

use common::{path_str, simulate_return, steerfeel, tmp_dir};
use steerfeel_core::Style;
use steerfeel_demo::run_plots::{write_run_plots, FeelTarget};
use steerfeel_sim::controller::PersonalizedController;
use steerfeel_sim::scenario::ScenarioKind;

#[test]
fn personalized_run_logs_feel_signals_metrics_and_plots() {
    let dir = tmp_dir("personalized");
    let csv = dir.join("rtc.csv");
    let metrics = dir.join("m.json");
    let plots = dir.join("plots");
    let o = simulate_return(&[
        "--controller",
        "personalized",
        "--style",
        "aggressive",
        "--out",
        path_str(&csv),
        "--metrics",
        path_str(&metrics),
        "--plot",
        path_str(&plots),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    for col in [
        "time_s",
        "target_intensity_mps2",
        "intended_torque_nm",
        "target_steering_wheel_angle_rad",
    ] {
        assert!(
            header.split(',').any(|c| c == col),
            "missing {col} in {header}"
        );
    }
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&metrics).unwrap()).unwrap();
    assert!(m["ay_tracking_rms_mps2"].as_f64().unwrap().is_finite());
    assert!(m["returnability_pct"].as_f64().is_some());
    for f in ["feel.svg", "tracking.svg"] {
        let svg = std::fs::read_to_string(plots.join(f)).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{f}"
        );
        assert!(
            svg.contains("<path") || svg.contains("<polyline"),
            "{f} has no curve"
        );
    }
}

#[test]
fn style_and_tracker_need_the_personalized_controller() {
    let dir = tmp_dir("baseline-style");
    let csv = dir.join("x.csv");
    let o = simulate_return(&["--style", "aggressive", "--out", path_str(&csv)]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--controller personalized"));
    assert!(!csv.exists());
}

#[test]
fn compare_refuses_an_impossible_friction() {
    let o = steerfeel(&["compare", "--mu", "0"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--mu"));
}

#[test]
fn a_calibration_file_drives_the_controller_and_a_bad_one_is_refused() {
    use steerfeel_sim::controller::personalized::core_vehicle_parameters;
    let dir = tmp_dir("calibration");
    let plant = steerfeel_sim::plant::PlantConfig {
        vehicle: steerfeel_sim::vehicle::VehicleParams::paper(),
        eps: steerfeel_sim::eps::EpsParams::default(),
        road: steerfeel_sim::vehicle::RoadSurface::DRY,
    };
    let cal = steerfeel_core::Calibration::for_vehicle(&core_vehicle_parameters(&plant));
    let good = dir.join("cal.toml");
    std::fs::write(&good, toml::to_string(&cal).unwrap()).unwrap();
    let run = |extra: &[&str], out: &std::path::Path| {
        let mut args = vec!["--controller", "personalized", "--out", path_str(out)];
        args.extend_from_slice(extra);
        simulate_return(&args)
    };
    // The file holding the vehicle's own calibration gives the very same run.
    let a = dir.join("a.csv");
    let b = dir.join("b.csv");
    let plots_a = dir.join("plots-a");
    let o = run(&["--plot", plots_a.to_str().unwrap()], &a);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("calibration: default for vehicle `paper`"),
        "{err}"
    );
    let o = run(&["--calibration", good.to_str().unwrap()], &b);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&format!("calibration: {}", good.display())),
        "{err}"
    );
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    // A lighter normal map changes the run.
    let mut light = cal;
    for g in light.feel.normal.gradient_nm_per_mps2.iter_mut() {
        *g *= 0.5;
    }
    let lighter = dir.join("light.toml");
    std::fs::write(&lighter, toml::to_string(&light).unwrap()).unwrap();
    let c = dir.join("c.csv");
    let plots_c = dir.join("plots-c");
    let light_args = [
        "--calibration",
        lighter.to_str().unwrap(),
        "--plot",
        plots_c.to_str().unwrap(),
    ];
    assert!(run(&light_args, &c).status.success());
    assert_ne!(std::fs::read(&a).unwrap(), std::fs::read(&c).unwrap());
    // The plot's target map is the calibration the run used, not the vehicle's default: the same
    // run in process, drawn with the file's calibration, is the CLI's plot byte for byte.
    let feel = |d: &std::path::Path| std::fs::read(d.join("feel.svg")).unwrap();
    let style = steerfeel_sim::driver::style_params::StyleParams::typical(Style::Normal);
    let ctx = steerfeel_sim::runner::driver_context(&plant.vehicle);
    let scenario =
        steerfeel_sim::scenario::standard_scenario(ScenarioKind::Return, &ctx, &style, None)
            .unwrap();
    let spec = steerfeel_sim::runner::RunSpec {
        scenario,
        plant: plant.clone(),
        style,
        seed: 1,
        log_rate_hz: 100.0,
        sensors: steerfeel_sim::sensors::SensorConfig::default(),
    };
    let mut ctrl = PersonalizedController::new(&light, Style::Normal).unwrap();
    let trace = steerfeel_sim::runner::run_scenario(&spec, &mut ctrl)
        .unwrap()
        .trace;
    for (calibration, same) in [(&light, true), (&cal, false)] {
        let d = dir.join(format!("plots-in-process-{same}"));
        let target = FeelTarget {
            calibration,
            style: Style::Normal,
        };
        write_run_plots(&d, &spec, &trace, Some(target)).unwrap();
        assert_eq!(feel(&d) == feel(&plots_c), same);
    }
    // A negative gradient is named, and nothing is written.
    let mut bad = cal;
    bad.feel.normal.gradient_nm_per_mps2[3] = -1.0;
    let bad_path = dir.join("bad.toml");
    std::fs::write(&bad_path, toml::to_string(&bad).unwrap()).unwrap();
    let d = dir.join("d.csv");
    let o = run(&["--calibration", bad_path.to_str().unwrap()], &d);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("feel.normal.gradient_nm_per_mps2") && err.contains("bad.toml"),
        "{err}"
    );
    assert!(!d.exists());
    // A missing field is named too.
    let text = toml::to_string(&cal)
        .unwrap()
        .replace("blend_time_s", "blend_time_typo_s");
    let typo = dir.join("typo.toml");
    std::fs::write(&typo, text).unwrap();
    let o = run(&["--calibration", typo.to_str().unwrap()], &d);
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("blend_time_s"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
