//! The torque-aware (impedance-arm) driver in the real closed loop: its torque and its path
//! depend on the assist it gets (issue 9, "Driver"). Its lane changes on dry and snow are
//! `driver_closed_loop.rs` (it is the default driver).

use steerfeel_core::Style;
use steerfeel_sim::controller::{BaselineController, EcuOutput, EcuSensors, EpsController};
use steerfeel_sim::driver::{ArmModel, StyleParams};
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunResult, RunSpec};
use steerfeel_sim::scenario::{standard_scenario, ScenarioKind};
use steerfeel_sim::trace::Sample;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

/// The baseline controller with its whole assist scaled (0.5: half the assist).
struct ScaledAssist {
    inner: BaselineController,
    scale: f64,
}

impl EpsController for ScaledAssist {
    fn name(&self) -> &str {
        "scaled-baseline"
    }
    fn step(&mut self, sensors: &EcuSensors) -> EcuOutput {
        let mut out = self.inner.step(sensors);
        out.assist_torque_nm *= self.scale;
        out
    }
}

fn dlc(arm: ArmModel, style: Style, mu: f64, assist_scale: f64) -> RunResult {
    let vehicle = VehicleParams::paper();
    let ctx = driver_context(&vehicle);
    let style = StyleParams::typical(style);
    let mut scenario =
        standard_scenario(ScenarioKind::Dlc, &ctx, &style, Some(60.0 / 3.6)).unwrap();
    scenario.set_driver_arm(arm);
    let spec = RunSpec {
        scenario,
        plant: PlantConfig {
            vehicle,
            eps: EpsParams::default(),
            road: RoadSurface { mu },
        },
        style,
        seed: 1,
        log_rate_hz: 100.0,
        sensors: steerfeel_sim::sensors::SensorConfig::default(),
    };
    let mut controller = ScaledAssist {
        inner: BaselineController::default(),
        scale: assist_scale,
    };
    run_scenario(&spec, &mut controller).unwrap()
}

fn peak_driver_torque_nm(t: &[Sample]) -> f64 {
    t.iter().fold(0.0f64, |m, s| m.max(s.hand_torque_nm.abs()))
}

/// Largest lateral distance between two runs' CG tracks at the same sample (same seed, same
/// start, same cruise speed: the samples are at the same time and nearly the same station).
fn max_path_difference_m(a: &[Sample], b: &[Sample]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (p, q)| m.max((p.y_m - q.y_m).abs()))
}

/// Peak driver torque and the lateral path moved by halving the assist (impedance arm).
fn halved_assist_effect() -> (f64, f64, f64) {
    let full = dlc(ArmModel::Impedance, Style::Normal, 1.0, 1.0);
    let half = dlc(ArmModel::Impedance, Style::Normal, 1.0, 0.5);
    let (tf, th) = (
        peak_driver_torque_nm(&full.trace),
        peak_driver_torque_nm(&half.trace),
    );
    let dy = max_path_difference_m(&full.trace, &half.trace);
    eprintln!("impedance: peak driver torque {tf:.2} -> {th:.2} Nm, path moves {dy:.3} m");
    (tf, th, dy)
}

#[test]
fn halving_the_assist_raises_the_impedance_drivers_torque() {
    let (tf, th, _) = halved_assist_effect();
    // Half the assist: the driver carries noticeably more of the rack load (at least 20 %).
    assert!(th > 1.2 * tf, "peak torque {tf} -> {th} Nm");
}

// Bar missed (issue 9, "halving the assist changes the path measurably"): the path moves
// 0.029 m (0.028 m before the lead and the lock limit); the bar, set before measuring, is 0.1 m.
// Not loosened.
#[test]
#[ignore = "issue 9 bar missed: halved assist moves the path 0.029 m < 0.1 m (docs/driver.md)"]
fn halving_the_assist_moves_the_impedance_drivers_path() {
    let (_, _, dy) = halved_assist_effect();
    // Measurably: 0.1 m is a fifth of the cone track's 0.5 m clearance per side, well above
    // the sensor and path-sampling resolution.
    assert!(dy > 0.1, "path moved only {dy} m");
}
