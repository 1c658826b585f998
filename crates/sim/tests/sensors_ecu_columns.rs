//! The sensor model seen from the log: a realistic run's `ecu_` columns differ from the true
//! signals by the configured quantization, noise, bias, bus rate and latency, and an ideal run's
//! are the true signals. Both are read back from the CSV the simulator writes.

use steerfeel_core::Style;
use steerfeel_sim::controller::BaselineController;
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunSpec};
use steerfeel_sim::scenario::{standard_scenario, ScenarioKind};
use steerfeel_sim::sensors::{ChassisSignalConfig, SensorConfig};
use steerfeel_sim::trace::{trace_to_csv, CsvColumns};
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

/// The columns of a CSV by name.
struct Log {
    headers: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Log {
    fn parse(text: &str) -> Log {
        let mut rdr = csv::Reader::from_reader(text.as_bytes());
        let headers = rdr.headers().unwrap().iter().map(str::to_string).collect();
        let rows = rdr
            .records()
            .map(|r| r.unwrap().iter().map(|c| c.parse().unwrap()).collect())
            .collect();
        Log { headers, rows }
    }

    fn col(&self, name: &str) -> Vec<f64> {
        let i = self.headers.iter().position(|h| h == name).unwrap();
        self.rows.iter().map(|r| r[i]).collect()
    }
}

/// A baseline on-center run (the robot weaves at 100 km/h) logged at 1 kHz, as CSV text.
fn on_center_csv(sensors: SensorConfig, seed: u64) -> String {
    let vehicle = VehicleParams::paper();
    let style = StyleParams::typical(Style::Normal);
    let scenario = standard_scenario(
        ScenarioKind::OnCenter,
        &driver_context(&vehicle),
        &style,
        None,
    )
    .unwrap();
    let spec = RunSpec {
        scenario,
        plant: PlantConfig {
            vehicle,
            eps: EpsParams::default(),
            road: RoadSurface { mu: 1.0 },
        },
        style,
        seed,
        log_rate_hz: 1000.0,
        sensors,
    };
    let result = run_scenario(&spec, &mut BaselineController::default()).unwrap();
    trace_to_csv(&result.trace, CsvColumns::Plant)
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// RMS of white noise `noise` plus rounding to `step` (uniform, step^2 / 12).
fn expected_rms(noise: f64, step: f64) -> f64 {
    (noise * noise + step * step / 12.0).sqrt()
}

fn assert_multiples(name: &str, values: &[f64], step: f64) {
    for (m, v) in values.iter().enumerate().skip(1) {
        let k = v / step;
        assert!(
            (k - k.round()).abs() < 1e-6,
            "{name} row {m}: {v} is not a multiple of {step}"
        );
    }
}

/// Row `m` (time m ms) logs what the controller was given in the step that ended there: the
/// reading taken at (m - 1) ms. A bus signal's reading at j ms carries the frame measured at the
/// latest multiple of the period `s` with `s + latency <= j` (the first frame before that).
fn frame_step(row: usize, c: &ChassisSignalConfig) -> usize {
    let (period, latency) = (c.bus_period_ms as usize, c.latency_ms as usize);
    let j = row - 1;
    if j < latency {
        0
    } else {
        (j - latency) / period * period
    }
}

#[test]
fn realistic_ecu_columns_are_quantized_to_the_configured_steps() {
    let cfg = SensorConfig::realistic();
    let log = Log::parse(&on_center_csv(cfg, 1));
    assert_multiples(
        "yaw rate",
        &log.col("ecu_yaw_rate_radps"),
        cfg.yaw_rate.resolution,
    );
    assert_multiples(
        "angle",
        &log.col("ecu_steering_wheel_angle_rad"),
        cfg.angle.angle_resolution_rad,
    );
    assert_multiples(
        "rate",
        &log.col("ecu_steering_wheel_rate_radps"),
        cfg.angle.rate_resolution_radps,
    );
    assert_multiples(
        "torque",
        &log.col("ecu_torsion_bar_torque_nm"),
        cfg.torque.resolution_nm,
    );
    // The weave moves the yaw rate over many quanta, so the check above is not vacuous.
    let yaw = log.col("ecu_yaw_rate_radps");
    let levels: std::collections::BTreeSet<i64> = yaw[1..]
        .iter()
        .map(|v| (v / cfg.yaw_rate.resolution).round() as i64)
        .collect();
    assert!(levels.len() > 10, "{} yaw-rate levels", levels.len());
}

#[test]
fn realistic_noise_and_bias_match_the_configured_figures() {
    let cfg = SensorConfig::realistic();
    let log = Log::parse(&on_center_csv(cfg, 1));
    // Lateral acceleration: one residual per frame, against the truth when the frame was measured.
    let (ecu, truth) = (
        log.col("ecu_lateral_accel_mps2"),
        log.col("lateral_accel_mps2"),
    );
    let c = cfg.lateral_accel;
    let residuals: Vec<f64> = (1..log.rows.len())
        .filter(|&m| m - 1 == frame_step(m, &c) + c.latency_ms as usize)
        .map(|m| ecu[m] - truth[frame_step(m, &c)] - c.bias)
        .collect();
    assert!(residuals.len() > 1000, "{} frames", residuals.len());
    let (got, want) = (rms(&residuals), expected_rms(c.noise_rms, c.resolution));
    assert!(
        (got / want - 1.0).abs() < 0.2,
        "a_y noise {got} vs {want} m/s^2"
    );
    let mean = residuals.iter().sum::<f64>() / residuals.len() as f64;
    assert!(mean.abs() < 0.01, "a_y bias off by {mean} m/s^2");
    // Torsion-bar torque: read every millisecond, no delay.
    let (ecu, truth) = (
        log.col("ecu_torsion_bar_torque_nm"),
        log.col("torsion_bar_torque_nm"),
    );
    let residuals: Vec<f64> = (1..log.rows.len()).map(|m| ecu[m] - truth[m - 1]).collect();
    let (got, want) = (
        rms(&residuals),
        expected_rms(cfg.torque.noise_rms_nm, cfg.torque.resolution_nm),
    );
    assert!(
        (got / want - 1.0).abs() < 0.2,
        "torque noise {got} vs {want} Nm"
    );
    // Yaw rate: quantization and bias only.
    let (ecu, truth) = (log.col("ecu_yaw_rate_radps"), log.col("yaw_rate_radps"));
    let c = cfg.yaw_rate;
    let residuals: Vec<f64> = (1..log.rows.len())
        .map(|m| ecu[m] - truth[frame_step(m, &c)] - c.bias)
        .collect();
    let worst = residuals.iter().fold(0.0_f64, |a, r| a.max(r.abs()));
    assert!(
        worst <= 0.5 * c.resolution + 1e-6,
        "yaw residual {worst} rad/s"
    );
}

#[test]
fn chassis_signals_change_only_when_a_bus_frame_arrives() {
    let cfg = SensorConfig::realistic();
    let log = Log::parse(&on_center_csv(cfg, 1));
    for (name, c, min_changes) in [
        ("ecu_speed_mps", cfg.speed, 0),
        ("ecu_yaw_rate_radps", cfg.yaw_rate, 10),
        ("ecu_lateral_accel_mps2", cfg.lateral_accel, 1000),
    ] {
        let v = log.col(name);
        let mut changes = 0;
        for m in 2..v.len() {
            if v[m] != v[m - 1] {
                changes += 1;
                let arrival = (m - 1) as i64 - i64::from(c.latency_ms);
                assert!(
                    arrival >= 0 && arrival % i64::from(c.bus_period_ms) == 0,
                    "{name} changed at row {m}, between frames"
                );
            }
        }
        assert!(changes >= min_changes, "{name}: {changes} changes");
    }
}

#[test]
fn ideal_ecu_columns_are_the_true_signals_of_the_previous_millisecond() {
    let log = Log::parse(&on_center_csv(SensorConfig::ideal(), 1));
    for name in [
        "torsion_bar_torque_nm",
        "steering_wheel_angle_rad",
        "steering_wheel_rate_radps",
        "speed_mps",
        "lateral_accel_mps2",
        "yaw_rate_radps",
    ] {
        let (ecu, truth) = (log.col(&format!("ecu_{name}")), log.col(name));
        // Row 0 is before any step: it carries the true signals of that row.
        assert!((ecu[0] - truth[0]).abs() <= 5.1e-7, "{name}: row 0");
        for m in 1..ecu.len() {
            // The truth columns carry six decimals.
            assert!((ecu[m] - truth[m - 1]).abs() <= 5.1e-7, "{name} row {m}");
        }
    }
}

#[test]
fn sensor_noise_is_seeded() {
    let cfg = SensorConfig::realistic();
    assert_eq!(on_center_csv(cfg, 3), on_center_csv(cfg, 3));
    let a = Log::parse(&on_center_csv(cfg, 3)).col("ecu_lateral_accel_mps2");
    let b = Log::parse(&on_center_csv(cfg, 4)).col("ecu_lateral_accel_mps2");
    assert_ne!(a[1000..2000], b[1000..2000]);
}
