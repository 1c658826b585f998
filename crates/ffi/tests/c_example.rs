//! `examples/c/replay.c`, compiled with the system `cc` against the checked-in header and the
//! static (or shared) library, replays the `ecu_` inputs of recorded closed-loop runs and gives the torques
//! of the Rust API on the same inputs, and of the recording itself, to 1e-12 Nm.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use steerfeel_core::Style;
use steerfeel_ffi::{
    calibration_for_vehicle, Controller, SteerfeelControllerStatus, SteerfeelInput,
};
use steerfeel_sim::controller::PersonalizedController;
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunSpec};
use steerfeel_sim::scenario::{standard_scenario, ScenarioKind};
use steerfeel_sim::sensors::SensorConfig;
use steerfeel_sim::trace::Sample;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

const TOLERANCE_NM: f64 = 1e-12;

/// `target/<profile>/deps`, where cargo put this crate's static and shared libraries (beside this
/// test's executable).
fn deps_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent().unwrap().to_path_buf()
}

/// How the example links the library.
#[derive(Debug, Clone, Copy)]
enum Linkage {
    /// `libsteerfeel_ffi.a` and the system libraries Rust's std needs.
    Static,
    /// `libsteerfeel_ffi.so`, found at run time through the rpath.
    Shared,
}

fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("steerfeel-ffi-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Compiles the example into `dir`, warnings as errors.
fn compile_example(dir: &Path, linkage: Linkage) -> PathBuf {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let deps = deps_dir();
    let exe = dir.join("replay");
    let mut cc = Command::new("cc");
    cc.args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-O1", "-I"])
        .arg(crate_dir.join("include"))
        .arg(crate_dir.join("examples/c/replay.c"));
    match linkage {
        Linkage::Static => {
            let lib = deps.join("libsteerfeel_ffi.a");
            assert!(lib.exists(), "{} was not built", lib.display());
            cc.arg(lib)
                .args(["-lpthread", "-ldl", "-lm", "-lrt", "-lutil", "-lgcc_s"]);
        }
        Linkage::Shared => {
            let lib = deps.join("libsteerfeel_ffi.so");
            assert!(lib.exists(), "{} was not built", lib.display());
            cc.arg(lib).arg(format!("-Wl,-rpath,{}", deps.display()));
        }
    }
    let out = cc
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("the system C compiler `cc` runs");
    assert!(
        out.status.success(),
        "cc failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

/// A personalized closed-loop run on the paper car with realistic sensors, logged at 1 kHz.
fn record(kind: ScenarioKind, style: Style) -> Vec<Sample> {
    let vehicle = VehicleParams::paper();
    let driver = StyleParams::typical(style);
    let plant = PlantConfig {
        vehicle: vehicle.clone(),
        eps: EpsParams::default(),
        road: RoadSurface { mu: 1.0 },
    };
    let spec = RunSpec {
        scenario: standard_scenario(kind, &driver_context(&vehicle), &driver, None).unwrap(),
        plant: plant.clone(),
        style: driver,
        seed: 7,
        sensors: SensorConfig::realistic(),
        log_rate_hz: 1000.0,
    };
    let mut c = PersonalizedController::for_plant(&plant, style).unwrap();
    let trace = run_scenario(&spec, &mut c).unwrap().trace;
    // Row 0 is t = 0, before any step.
    trace[1..].to_vec()
}

fn inputs_of(s: &Sample, style: Style) -> SteerfeelInput {
    SteerfeelInput {
        torsion_bar_torque_nm: s.ecu_torsion_bar_torque_nm,
        steering_wheel_angle_rad: s.ecu_steering_wheel_angle_rad,
        steering_wheel_rate_radps: s.ecu_steering_wheel_rate_radps,
        column_angle_rad: s.ecu_column_angle_rad,
        speed_mps: s.ecu_speed_mps,
        lateral_accel_mps2: s.ecu_lateral_accel_mps2,
        yaw_rate_radps: s.ecu_yaw_rate_radps,
        style: style as u32,
    }
}

/// One line the example printed.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Line {
    assist_command_nm: f64,
    call_status: u32,
    controller_status: u32,
}

/// Runs the example on the trace's inputs and returns what it printed per step.
fn run_example(
    exe: &Path,
    dir: &Path,
    calibration: &[&str],
    style: Style,
    trace: &[Sample],
) -> Vec<Line> {
    let mut csv = String::from("torsion_bar_torque_nm,steering_wheel_angle_rad,steering_wheel_rate_radps,column_angle_rad,speed_mps,lateral_accel_mps2,yaw_rate_radps\n");
    for s in trace {
        let i = inputs_of(s, style);
        writeln!(
            csv,
            "{},{},{},{},{},{},{}",
            i.torsion_bar_torque_nm,
            i.steering_wheel_angle_rad,
            i.steering_wheel_rate_radps,
            i.column_angle_rad,
            i.speed_mps,
            i.lateral_accel_mps2,
            i.yaw_rate_radps
        )
        .unwrap();
    }
    let path = dir.join("inputs.csv");
    std::fs::write(&path, csv).unwrap();
    let out = Command::new(exe)
        .args(calibration)
        .arg((style as u32).to_string())
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "replay failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells.len(), 3, "{l}");
            Line {
                assist_command_nm: cells[0].parse().unwrap(),
                call_status: cells[1].parse().unwrap(),
                controller_status: cells[2].parse().unwrap(),
            }
        })
        .collect()
}

#[test]
fn the_c_example_replays_recorded_runs_like_the_rust_api() {
    let dir = scratch_dir("c-example");
    let exe = compile_example(&dir, Linkage::Static);
    let cal = calibration_for_vehicle("paper").unwrap();
    let cal_path = dir.join("paper.toml");
    std::fs::write(&cal_path, toml::to_string(&cal).unwrap()).unwrap();
    let cal_arg = cal_path.to_str().unwrap();
    let cases = [
        (ScenarioKind::Dlc, Style::Aggressive, vec!["paper"]),
        (
            ScenarioKind::Dlc,
            Style::Normal,
            vec!["--calibration", cal_arg],
        ),
        (ScenarioKind::OnCenter, Style::Conservative, vec!["paper"]),
    ];
    for (kind, style, calibration) in cases {
        let trace = record(kind, style);
        assert!(trace.len() > 5000);
        let from_c = run_example(&exe, &dir, &calibration, style, &trace);
        assert_eq!(from_c.len(), trace.len());
        let mut rust = Controller::new(&cal, style).unwrap();
        let (mut worst_rust, mut worst_recorded, mut peak) = (0.0_f64, 0.0_f64, 0.0_f64);
        let mut faulted_steps = 0;
        for (k, (s, line)) in trace.iter().zip(&from_c).enumerate() {
            let r = rust.step(&inputs_of(s, style)).unwrap();
            let c = line.assist_command_nm;
            worst_rust = worst_rust.max((c - r.assist_command_nm).abs());
            worst_recorded = worst_recorded.max((c - s.assist_command_nm).abs());
            peak = peak.max(c.abs());
            assert_eq!(line.controller_status, r.status as u32, "step {k}");
            let faulted = r.status == SteerfeelControllerStatus::Fault;
            assert_eq!(
                line.call_status,
                u32::from(faulted),
                "step {k}: INPUT_FAULT iff faulted"
            );
            faulted_steps += usize::from(faulted);
        }
        let what = format!("{kind:?} {} {calibration:?}", style.name());
        eprintln!(
            "{what}: {} steps, peak {peak:.3} Nm, C vs Rust {worst_rust:e} Nm, C vs recording \
             {worst_recorded:e} Nm, {faulted_steps} input-fault steps",
            trace.len()
        );
        assert!(peak > 0.5, "{what}: the run assisted ({peak} Nm)");
        assert!(
            worst_rust <= TOLERANCE_NM,
            "{what}: C vs Rust API off by {worst_rust} Nm"
        );
        assert!(
            worst_recorded <= TOLERANCE_NM,
            "{what}: C vs the recording off by {worst_recorded} Nm"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_c_example_reports_a_bad_calibration_with_the_field() {
    let dir = scratch_dir("c-bad-cal");
    let exe = compile_example(&dir, Linkage::Shared);
    let mut cal = calibration_for_vehicle("paper").unwrap();
    cal.feel.blend_time_s = f64::NAN;
    let text = toml::to_string(&cal).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(&path, text).unwrap();
    std::fs::write(dir.join("inputs.csv"), "header\n").unwrap();
    let out = Command::new(&exe)
        .args(["--calibration", path.to_str().unwrap(), "1"])
        .arg(dir.join("inputs.csv"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("calibration failed validation") && stderr.contains("feel.blend_time_s"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
