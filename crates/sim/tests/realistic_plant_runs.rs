//! Nothing breaks quietly on the realistic plant (`PlantFidelity::Realistic`: measured sensors,
//! stick-slip friction, tire lag, load transfer and combined slip): every standard scenario, on dry,
//! wet and snowy roads, with the baseline and the personalized controller, runs to its end and writes
//! a CSV whose every cell is finite (an empty cell is a signal that does not exist), with the
//! controller's assist command inside the motor's limit (the plant would clip a larger one; the
//! controller must not ask for it).
//!
//! This is a safety sweep, not a feel test: how the personalized controller feels on this plant is
//! the feel-quality work (docs/plant.md, "Plant fidelity").

use steerfeel_core::Style;
use steerfeel_sim::controller::personalized::PersonalizedController;
use steerfeel_sim::controller::{BaselineController, EpsController};
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::eps::{EpsParams, FrictionParams};
use steerfeel_sim::fidelity::PlantFidelity;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunSpec};
use steerfeel_sim::scenario::{standard_scenario, ScenarioKind};
use steerfeel_sim::sensors::SensorConfig;
use steerfeel_sim::trace::{trace_to_csv, CsvColumns};
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

fn realistic_spec(kind: ScenarioKind, mu: f64) -> RunSpec {
    let fidelity = PlantFidelity::Realistic;
    let vehicle = fidelity.vehicle(&VehicleParams::paper());
    let style = StyleParams::typical(Style::Normal);
    let scenario = standard_scenario(kind, &driver_context(&vehicle), &style, None)
        .unwrap_or_else(|e| panic!("{kind:?}: {e}"));
    let eps = EpsParams {
        friction: FrictionParams {
            model: fidelity.friction_model(),
            ..FrictionParams::default()
        },
        ..EpsParams::default()
    };
    RunSpec {
        scenario,
        plant: PlantConfig {
            vehicle,
            eps,
            road: RoadSurface { mu },
        },
        style,
        seed: 7,
        sensors: SensorConfig::for_mode(fidelity.sensor_mode()),
        log_rate_hz: 100.0,
    }
}

/// Runs and checks one case.
fn check(
    kind: ScenarioKind,
    mu: f64,
    name: &str,
    controller: &mut dyn EpsController,
    columns: CsvColumns,
) {
    let spec = realistic_spec(kind, mu);
    let limit = spec.plant.eps.assist_limit_nm;
    let r =
        run_scenario(&spec, controller).unwrap_or_else(|e| panic!("{kind:?} mu {mu} {name}: {e}"));
    let end = r.trace.last().expect("a trace").time_s;
    assert!(
        end >= spec.scenario.duration_s - 0.02,
        "{kind:?} mu {mu} {name}: stopped at {end} s of {}",
        spec.scenario.duration_s
    );
    let csv = trace_to_csv(&r.trace, columns);
    for (line, row) in csv.lines().enumerate().skip(1) {
        for (col, cell) in row.split(',').enumerate() {
            if cell.is_empty() {
                continue;
            }
            let v: f64 = cell.parse().unwrap_or_else(|_| {
                panic!(
                    "{kind:?} mu {mu} {name}: line {} column {col}: `{cell}`",
                    line + 1
                )
            });
            assert!(
                v.is_finite(),
                "{kind:?} mu {mu} {name}: line {} column {col}: {v}",
                line + 1
            );
        }
    }
    let peak = r
        .trace
        .iter()
        .map(|s| s.assist_torque_nm.abs())
        .fold(0.0, f64::max);
    assert!(
        peak <= limit + 1e-9,
        "{kind:?} mu {mu} {name}: assist {peak} Nm > limit {limit}"
    );
}

fn sweep(kinds: &[ScenarioKind]) {
    for &kind in kinds {
        for mu in [1.0, 0.5, 0.3] {
            check(
                kind,
                mu,
                "baseline",
                &mut BaselineController::default(),
                CsvColumns::Plant,
            );
            let plant = realistic_spec(kind, mu).plant;
            let mut personalized = PersonalizedController::for_plant(&plant, Style::Normal)
                .unwrap_or_else(|e| panic!("calibration: {e}"));
            check(
                kind,
                mu,
                "personalized",
                &mut personalized,
                CsvColumns::WithFeelSignals,
            );
        }
    }
}

#[test]
fn the_short_scenarios_run_safely_on_the_realistic_plant() {
    sweep(&[
        ScenarioKind::Static,
        ScenarioKind::Dlc,
        ScenarioKind::OnCenter,
        ScenarioKind::Return,
        ScenarioKind::SineSteer,
        ScenarioKind::BrakeInTurn,
    ]);
}

#[test]
fn the_recognition_course_runs_safely_on_the_realistic_plant() {
    sweep(&[ScenarioKind::Course]);
}
