//! `simulate --sensors`: a 1 kHz log's `ecu_` columns replayed into a fresh controller give back
//! its `assist_command_nm` exactly (so the log is what the ECU saw), for the baseline and the
//! personalized controller; the flag's values and the appended columns.

mod common;

use common::{path_str, stderr, steerfeel, tmp_dir};
use steerfeel_core::Style;
use steerfeel_sim::controller::{
    BaselineController, EcuSensors, EpsController, PersonalizedController,
};
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

const ECU_INPUTS: [&str; 7] = [
    "ecu_torsion_bar_torque_nm",
    "ecu_steering_wheel_angle_rad",
    "ecu_steering_wheel_rate_radps",
    "ecu_column_angle_rad",
    "ecu_speed_mps",
    "ecu_lateral_accel_mps2",
    "ecu_yaw_rate_radps",
];

/// Runs `simulate` at 1 kHz and returns the CSV's header and rows.
fn simulate_1khz(name: &str, args: &[&str]) -> (Vec<String>, Vec<Vec<f64>>) {
    let dir = tmp_dir(name);
    let out = dir.join("run.csv");
    let mut all = vec!["simulate", "--log-rate-hz", "1000", "--out", path_str(&out)];
    all.extend_from_slice(args);
    let o = steerfeel(&all);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Feeds rows 1.. of the log (row 0 is t = 0, before any step) into `controller` and returns the
/// largest difference from the logged command.
fn replay(header: &[String], rows: &[Vec<f64>], controller: &mut dyn EpsController) -> f64 {
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let inputs: Vec<usize> = ECU_INPUTS.iter().map(|n| col(n)).collect();
    let command = col("assist_command_nm");
    let mut worst = 0.0_f64;
    for row in &rows[1..] {
        let sensors = EcuSensors {
            torsion_bar_torque_nm: row[inputs[0]],
            steering_wheel_angle_rad: row[inputs[1]],
            steering_wheel_rate_radps: row[inputs[2]],
            column_angle_rad: row[inputs[3]],
            speed_mps: row[inputs[4]],
            lateral_accel_mps2: row[inputs[5]],
            yaw_rate_radps: row[inputs[6]],
        };
        let got = controller.step(&sensors).assist_torque_nm;
        worst = worst.max((got - row[command]).abs());
    }
    worst
}

fn paper_plant() -> PlantConfig {
    PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface { mu: 1.0 },
    }
}

#[test]
fn replaying_the_ecu_columns_reproduces_the_baseline_command() {
    let (header, rows) = simulate_1khz(
        "replay-base",
        &["--scenario", "dlc", "--sensors", "realistic"],
    );
    assert!(rows.len() > 5000);
    let worst = replay(&header, &rows, &mut BaselineController::default());
    assert!(worst <= 1e-9, "replayed command off by {worst} Nm");
}

#[test]
fn replaying_the_ecu_columns_reproduces_the_personalized_command() {
    for scenario in ["on-center", "dlc"] {
        let (header, rows) = simulate_1khz(
            &format!("replay-pers-{scenario}"),
            &[
                "--scenario",
                scenario,
                "--controller",
                "personalized",
                "--sensors",
                "realistic",
            ],
        );
        let mut c = PersonalizedController::for_plant(&paper_plant(), Style::Normal).unwrap();
        let worst = replay(&header, &rows, &mut c);
        assert!(
            worst <= 1e-9,
            "{scenario}: replayed command off by {worst} Nm"
        );
        // The replay would notice a log rounded to six decimals.
        let mut rounded = rows.clone();
        for row in rounded.iter_mut() {
            for v in row.iter_mut() {
                *v = (*v * 1e6).round() / 1e6;
            }
        }
        let mut c = PersonalizedController::for_plant(&paper_plant(), Style::Normal).unwrap();
        let off = replay(&header, &rounded, &mut c);
        assert!(
            off > 1e-9,
            "{scenario}: rounding must show, off by {off} Nm"
        );
    }
}

#[test]
fn ecu_columns_come_after_the_old_ones_and_the_flag_is_checked() {
    let (header, rows) = simulate_1khz("columns", &["--scenario", "return", "--sensors", "ideal"]);
    let n = header.len();
    let tail: Vec<&str> = header[n - ECU_INPUTS.len() - 1..]
        .iter()
        .map(String::as_str)
        .collect();
    let mut want = ECU_INPUTS.to_vec();
    want.push("assist_command_nm");
    assert_eq!(tail, want);
    assert_eq!(header[12], "yaw_rad", "the plant columns keep their place");
    // Ideal sensors and the achieved assist: the command differs from what the plant delivered
    // (the motor lag), so the two columns are different quantities.
    let (cmd, achieved) = (
        n - 1,
        header.iter().position(|h| h == "assist_torque_nm").unwrap(),
    );
    assert!(rows[1..]
        .iter()
        .any(|r| (r[cmd] - r[achieved]).abs() > 1e-3));
    let o = steerfeel(&[
        "simulate",
        "--scenario",
        "return",
        "--sensors",
        "perfect",
        "--out",
        "x.csv",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("realistic"), "{}", stderr(&o));
}

#[test]
fn the_plant_switch_sets_every_realism_and_a_flag_overrides_its_part() {
    let col = |h: &[String], name: &str| h.iter().position(|c| c == name).unwrap();
    // The ECU reads at the start of each 1 ms step, so a row's `ecu_` value is the state the row
    // before it logged (to the CSV's six decimals).
    let max_gap = |h: &[String], rows: &[Vec<f64>], ecu: &str, truth: &str| {
        let (e, t) = (col(h, ecu), col(h, truth));
        rows.windows(2)
            .skip(1)
            .map(|w| (w[1][e] - w[0][t]).abs())
            .fold(0.0, f64::max)
    };
    let args = ["--scenario", "on-center", "--speed-kph", "60"];
    // Realistic: the ECU's yaw rate is measured (quantized, noisy, biased), not the state; and
    // it is, byte for byte, the run that names no plant.
    let (h, rows) = simulate_1khz(
        "plant-real",
        &[&args[..], &["--plant", "realistic"]].concat(),
    );
    assert!(max_gap(&h, &rows, "ecu_yaw_rate_radps", "yaw_rate_radps") > 1e-3);
    let (_, default) = simulate_1khz("plant-default", &args);
    assert_eq!(rows, default);
    // Ideal: exactly the state.
    let (h, ideal) = simulate_1khz("plant-ideal", &[&args[..], &["--plant", "ideal"]].concat());
    assert!(max_gap(&h, &ideal, "ecu_yaw_rate_radps", "yaw_rate_radps") < 1e-6);
    // `--sensors ideal` overrides the sensors alone: the ECU reads the state, but the plant is
    // still the realistic one (stick-slip, tire lag, combined slip), so the run differs from ideal.
    let (h, mixed) = simulate_1khz(
        "plant-mixed",
        &[&args[..], &["--plant", "realistic", "--sensors", "ideal"]].concat(),
    );
    assert!(max_gap(&h, &mixed, "ecu_yaw_rate_radps", "yaw_rate_radps") < 1e-6);
    let yaw = col(&h, "yaw_rate_radps");
    assert!(mixed
        .iter()
        .zip(&ideal)
        .any(|(m, i)| (m[yaw] - i[yaw]).abs() > 1e-6));
    let o = steerfeel(&[
        "simulate",
        "--scenario",
        "return",
        "--plant",
        "exact",
        "--out",
        "x.csv",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("realistic"), "{}", stderr(&o));
}
