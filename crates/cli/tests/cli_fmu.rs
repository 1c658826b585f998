//! `steerfeel export fmu` checked with FMPy (the Python reference venv): `fmpy validate` passes
//! for every style; FMPy's co-simulation replay of a native 1 kHz run's `ecu_` columns gives the
//! run's `assist_command_nm` to 1e-9 Nm (on-center and lane change, each style); 5 ms
//! communication steps hold the inputs; NaN inputs fault with a finite, ramp-limited command;
//! instances coexist and reset; calibration parameters take effect and bad ones are refused by
//! name; a bad calibration file is refused by name with no file left.

mod common;

use common::{path_str, stderr, steerfeel, tmp_dir, workspace};
use std::path::{Path, PathBuf};
use std::process::Command;
use steerfeel_core::Style;
use steerfeel_ffi::{calibration_for_vehicle, Controller, SteerfeelInput};
use steerfeel_testkit::{require_or_skip, Tool};

const ECU_INPUTS: [&str; 7] = [
    "torsion_bar_torque_nm",
    "steering_wheel_angle_rad",
    "steering_wheel_rate_radps",
    "column_angle_rad",
    "speed_mps",
    "lateral_accel_mps2",
    "yaw_rate_radps",
];

fn python(test: &str) -> Option<PathBuf> {
    let py = require_or_skip(Tool::PyrefPython, test)?;
    let ok = Command::new(&py)
        .args(["-c", "import fmpy"])
        .status()
        .is_ok_and(|s| s.success());
    if !ok && std::env::var("CI").as_deref() == Ok("true") {
        panic!(
            "fmpy missing from the Python reference venv under CI=true: run scripts/setup-pyref.sh"
        );
    }
    ok.then_some(py).or_else(|| {
        eprintln!("skipped: {test}: fmpy not installed; run scripts/setup-pyref.sh");
        None
    })
}

fn export(dir: &Path, style: &str, extra: &[&str]) -> PathBuf {
    let out = dir.join(format!("{style}.fmu"));
    let mut args = vec!["export", "fmu", "--out", path_str(&out), "--style", style];
    args.extend_from_slice(extra);
    let o = steerfeel(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    out
}

fn driver() -> PathBuf {
    workspace().join("crates/cli/tests/fmu_driver.py")
}

/// Runs the FMPy driver and returns its result lines (those starting with `R `, without it; the
/// others are the FMU's log).
fn run_driver(py: &Path, args: &[&str]) -> String {
    let o = Command::new(py).arg(driver()).args(args).output().unwrap();
    assert!(
        o.status.success(),
        "fmu_driver.py {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout)
        .unwrap()
        .lines()
        .filter_map(|l| l.strip_prefix("R "))
        .collect::<Vec<_>>()
        .join("\n")
}

/// (assist command, status, fault input) per communication step.
fn parse_replay(text: &str) -> Vec<(f64, i32, i32)> {
    text.lines()
        .map(|l| {
            let c: Vec<&str> = l.split_whitespace().collect();
            (
                c[0].parse().unwrap(),
                c[1].parse().unwrap(),
                c[2].parse().unwrap(),
            )
        })
        .collect()
}

/// A 1 kHz `simulate` run's rows 1.. (row 0 is before any step): the six `ecu_` inputs and
/// `assist_command_nm`.
fn native_run(dir: &Path, scenario: &str, style: &str) -> Vec<([f64; 7], f64)> {
    let csv = dir.join(format!("{scenario}-{style}.csv"));
    let o = steerfeel(&[
        "simulate",
        "--scenario",
        scenario,
        "--controller",
        "personalized",
        "--style",
        style,
        "--log-rate-hz",
        "1000",
        "--out",
        path_str(&csv),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let ins: Vec<usize> = ECU_INPUTS
        .iter()
        .map(|n| col(&format!("ecu_{n}")))
        .collect();
    let cmd = col("assist_command_nm");
    lines
        .skip(1)
        .map(|l| {
            let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (std::array::from_fn(|i| c[ins[i]]), c[cmd])
        })
        .collect()
}

fn write_inputs(path: &Path, rows: &[[f64; 7]]) {
    let mut text = ECU_INPUTS.join(",") + "\n";
    for r in rows {
        text += &r.map(|v| format!("{v:?}")).join(",");
        text.push('\n');
    }
    std::fs::write(path, text).unwrap();
}

fn input(r: &[f64; 7], style: Style) -> SteerfeelInput {
    SteerfeelInput {
        torsion_bar_torque_nm: r[0],
        steering_wheel_angle_rad: r[1],
        steering_wheel_rate_radps: r[2],
        column_angle_rad: r[3],
        speed_mps: r[4],
        lateral_accel_mps2: r[5],
        yaw_rate_radps: r[6],
        style: style as u32,
    }
}

#[test]
fn fmpy_validates_the_fmu_of_every_style_and_catches_a_broken_one() {
    let Some(py) = python("fmpy_validates_the_fmu_of_every_style_and_catches_a_broken_one") else {
        return;
    };
    let dir = tmp_dir("fmu-validate");
    let validate = |fmu: &Path| {
        Command::new(&py)
            .args(["-m", "fmpy.command_line", "validate"])
            .arg(fmu)
            .output()
            .unwrap()
    };
    for style in ["aggressive", "normal", "conservative"] {
        let fmu = export(&dir, style, &[]);
        let o = validate(&fmu);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success() && text.contains("No problems found"),
            "{style}: {text}"
        );
    }
    // The check can fail: an output left out of the model structure is a problem (the first
    // output's 1-based variable index follows the inputs).
    let broken = dir.join("broken.fmu");
    let script = format!(
        "import zipfile\nsrc=zipfile.ZipFile({:?})\ndst=zipfile.ZipFile({:?},'w')\n\
         for i in src.infolist():\n    d=src.read(i.filename)\n    \
         if i.filename=='modelDescription.xml': d=d.replace(b'<Unknown index=\"{}\" dependencies=\"\"/>',b'')\n    \
         dst.writestr(i,d)\ndst.close()\n",
        path_str(&dir.join("normal.fmu")),
        path_str(&broken),
        ECU_INPUTS.len() + 1,
    );
    assert!(Command::new(&py)
        .args(["-c", &script])
        .status()
        .unwrap()
        .success());
    let o = validate(&broken);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        !text.contains("No problems found"),
        "broken FMU passed: {text}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn fmpy_replays_native_runs_to_1e_9_nm_for_every_style() {
    let Some(py) = python("fmpy_replays_native_runs_to_1e_9_nm_for_every_style") else {
        return;
    };
    let dir = tmp_dir("fmu-replay");
    for style in ["aggressive", "normal", "conservative"] {
        let fmu = export(&dir, style, &[]);
        for scenario in ["on-center", "dlc"] {
            let run = native_run(&dir, scenario, style);
            let inputs = dir.join("inputs.csv");
            write_inputs(&inputs, &run.iter().map(|(i, _)| *i).collect::<Vec<_>>());
            // Step by step through FMPy's FMI 2.0 API, and through FMPy's own master.
            for mode in ["replay", "simulate"] {
                let mut args = vec![mode, path_str(&fmu), path_str(&inputs)];
                if mode == "replay" {
                    args.push("1");
                }
                let fmu_out = parse_replay(&run_driver(&py, &args));
                assert_eq!(fmu_out.len(), run.len(), "{mode}");
                let worst = run
                    .iter()
                    .zip(&fmu_out)
                    .map(|((_, native), (a, _, _))| (native - a).abs())
                    .fold(0.0, f64::max);
                let peak = run.iter().map(|(_, c)| c.abs()).fold(0.0, f64::max);
                eprintln!(
                    "{mode} {scenario} {style}: {} steps, peak {peak:.3} Nm, FMU vs native {worst:e} Nm",
                    run.len()
                );
                assert!(peak > 0.5, "{scenario} {style}: the run assisted");
                assert!(
                    worst <= 1e-9,
                    "{mode} {scenario} {style}: FMU off the native command by {worst} Nm"
                );
            }
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn five_ms_steps_hold_inputs_nan_faults_ramp_and_instances_reset() {
    let Some(py) = python("five_ms_steps_hold_inputs_nan_faults_ramp_and_instances_reset") else {
        return;
    };
    let dir = tmp_dir("fmu-steps");
    let fmu = export(&dir, "aggressive", &[]);
    let run = native_run(&dir, "dlc", "aggressive");
    let cal = calibration_for_vehicle("paper").unwrap();

    // 5 ms communication steps on every fifth row, held: the Rust API stepped 5 times per row.
    let held: Vec<[f64; 7]> = run.iter().step_by(5).map(|(i, _)| *i).collect();
    let inputs = dir.join("held.csv");
    write_inputs(&inputs, &held);
    let fmu_out = parse_replay(&run_driver(
        &py,
        &["replay", path_str(&fmu), path_str(&inputs), "5"],
    ));
    let mut rust = Controller::new(&cal, Style::Aggressive).unwrap();
    let mut worst = 0.0_f64;
    for (r, (a, _, _)) in held.iter().zip(&fmu_out) {
        let mut last = 0.0;
        for _ in 0..5 {
            last = rust
                .step(&input(r, Style::Aggressive))
                .unwrap()
                .assist_command_nm;
        }
        worst = worst.max((last - a).abs());
    }
    assert_eq!(fmu_out.len(), held.len());
    assert!(
        worst <= 1e-9,
        "5 ms steps off the held native steps by {worst} Nm"
    );

    // NaN torsion-bar torque from the step of the largest native assist in 1-4 s on (so the ramp
    // starts from a clearly non-zero command): fault status, finite command ramping to zero.
    let fault_at = (1000..4000)
        .max_by(|&a, &b| run[a].1.abs().total_cmp(&run[b].1.abs()))
        .unwrap_or(3000);
    let end = fault_at + 2000;
    let mut rows: Vec<[f64; 7]> = run.iter().take(end).map(|(i, _)| *i).collect();
    for r in rows.iter_mut().skip(fault_at) {
        r[0] = f64::NAN;
    }
    let nan = dir.join("nan.csv");
    write_inputs(&nan, &rows);
    let out = parse_replay(&run_driver(
        &py,
        &["replay", path_str(&fmu), path_str(&nan), "1"],
    ));
    let ramp_per_step = cal.limits.fault_ramp_nm_per_s * 1e-3;
    assert!(
        out[fault_at - 1].0.abs() > 0.1,
        "assisting before the fault ({} Nm)",
        out[fault_at - 1].0
    );
    for k in fault_at..end {
        let (a, status, fault_input) = out[k];
        assert!(a.is_finite(), "step {k}");
        assert_eq!(
            (status, fault_input),
            (2, 1),
            "step {k}: fault on torsion_bar_torque_nm"
        );
        assert!(
            (a - out[k - 1].0).abs() <= ramp_per_step + 1e-12,
            "step {k}: not rate-limited"
        );
    }
    assert!(
        out[end - 1].0.abs() < 1e-9,
        "ramped to zero ({} Nm)",
        out[end - 1].0
    );

    // Two instances in one process, one of them reset and rerun: identical commands.
    let twins: Vec<f64> = run_driver(&py, &["twins", path_str(&fmu), path_str(&inputs)])
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(
        twins[1] > 0.5 && twins[0] == 0.0,
        "twins differ by {} Nm (peak {})",
        twins[0],
        twins[1]
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn calibration_parameters_take_effect_and_bad_values_are_refused_by_name() {
    let Some(py) = python("calibration_parameters_take_effect_and_bad_values_are_refused_by_name")
    else {
        return;
    };
    let dir = tmp_dir("fmu-param");
    let fmu = export(&dir, "normal", &[]);
    let run = native_run(&dir, "dlc", "normal");
    let inputs = dir.join("inputs.csv");
    write_inputs(&inputs, &run.iter().map(|(i, _)| *i).collect::<Vec<_>>());
    let peak = |text: &str| {
        parse_replay(text)
            .iter()
            .map(|r| r.0.abs())
            .fold(0.0, f64::max)
    };
    let native_peak = run.iter().map(|(_, c)| c.abs()).fold(0.0, f64::max);
    assert!(native_peak > 2.0, "native peak {native_peak} Nm");
    let capped = run_driver(
        &py,
        &[
            "param",
            path_str(&fmu),
            path_str(&inputs),
            "limits.max_assist_nm",
            "2",
        ],
    );
    let capped_peak = peak(&capped);
    assert!(
        capped_peak <= 2.0 + 1e-12 && capped_peak > 1.9,
        "limits.max_assist_nm = 2 caps the command: peak {capped_peak} Nm"
    );
    // A value the calibration refuses: fmi2ExitInitializationMode fails and the log names it.
    let o = Command::new(&py)
        .arg(driver())
        .args([
            "param",
            path_str(&fmu),
            path_str(&inputs),
            "feel.blend_time_s",
            "0",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(text.lines().any(|l| l.starts_with("E ")), "refused: {text}");
    assert!(
        text.contains("feel.blend_time_s"),
        "the log names the field: {text}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn export_refuses_a_bad_calibration_by_field_and_leaves_no_file() {
    let dir = tmp_dir("fmu-bad-cal");
    let cal = dir.join("cal.toml");
    let o = steerfeel(&["vehicle", "calibration", "--out", path_str(&cal)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&cal).unwrap();
    let bad = text.replacen("max_assist_nm = ", "max_assist_nm = -", 1);
    assert_ne!(bad, text);
    std::fs::write(&cal, bad).unwrap();
    let out = dir.join("bad.fmu");
    let o = steerfeel(&[
        "export",
        "fmu",
        "--out",
        path_str(&out),
        "--calibration",
        path_str(&cal),
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("limits.max_assist_nm"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists(), "no file is left");
    // The good file exports.
    std::fs::write(&cal, text).unwrap();
    let o = steerfeel(&[
        "export",
        "fmu",
        "--out",
        path_str(&out),
        "--calibration",
        path_str(&cal),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.exists());
    std::fs::remove_dir_all(&dir).ok();
}
