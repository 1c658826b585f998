//! Friction circle: braking in a turn (ISO 7975, `--scenario brake-in-turn`) on mu 0.3 and 1.0
//! with load transfer and combined slip. The body's combined acceleration, from the forces on it,
//! stays within 1.03 mu g at every 1 kHz sample: every wheel's force is inside its own friction
//! circle and the wheels' grips sum to at most mu m g (`docs/plant.md`). The static model, whose
//! deceleration bypasses the tires, leaves the circle on snow: the check can fail.

use steerfeel_sim::controller::BaselineController;
use steerfeel_sim::driver::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunResult, RunSpec};
use steerfeel_sim::scenario::brake_in_turn::{
    brake_in_turn, brake_onset_s, lateral_accel_for_mu_mps2, BRAKE_IN_TURN_DECEL_MPS2,
    BRAKE_IN_TURN_SPEED_MPS,
};
use steerfeel_sim::vehicle::{RoadSurface, TireForceModel, VehicleParams, GRAVITY_MPS2};

/// The bar: combined acceleration at most 1.03 mu g.
const CIRCLE_MARGIN: f64 = 1.03;

fn run(model: TireForceModel, mu: f64) -> RunResult {
    let vehicle = VehicleParams {
        tire_force_model: model,
        ..VehicleParams::paper()
    };
    let scenario = brake_in_turn(
        &driver_context(&vehicle),
        BRAKE_IN_TURN_SPEED_MPS,
        lateral_accel_for_mu_mps2(mu),
        BRAKE_IN_TURN_DECEL_MPS2,
    )
    .unwrap();
    let spec = RunSpec {
        scenario,
        plant: PlantConfig {
            vehicle,
            eps: EpsParams::default(),
            road: RoadSurface { mu },
        },
        style: StyleParams::typical(steerfeel_core::Style::Normal),
        seed: 1,
        log_rate_hz: 1000.0,
        sensors: steerfeel_sim::sensors::SensorConfig::default(),
    };
    run_scenario(&spec, &mut BaselineController::default()).unwrap()
}

fn max_combined_g(r: &RunResult) -> f64 {
    r.trace
        .iter()
        .map(|s| s.longitudinal_accel_mps2.hypot(s.lateral_accel_mps2) / GRAVITY_MPS2)
        .fold(0.0, f64::max)
}

#[test]
fn braking_in_a_turn_stays_inside_the_friction_circle_on_snow_and_dry() {
    for mu in [0.3, 1.0] {
        let r = run(TireForceModel::Combined, mu);
        let m = r.metrics.brake_in_turn.unwrap();
        let worst = max_combined_g(&r);
        let onset = brake_onset_s();
        let end_speed = r.trace.last().unwrap().speed_mps;
        eprintln!(
            "combined, mu {mu}: steady turn {:.2} m/s^2 ({:.2} mu g), mean decel {:.2} m/s^2, \
             max combined {:.4} g = {:.4} mu g over the run (metric {:.4} g), end speed {end_speed:.1} m/s, \
             yaw rate {:.3} rad/s at the onset, {:.3} at the end",
            m.steady_lateral_accel_mps2,
            m.steady_lateral_accel_mps2 / (mu * GRAVITY_MPS2),
            m.mean_decel_mps2,
            worst,
            worst / mu,
            m.max_combined_accel_g,
            r.trace.iter().find(|s| s.time_s >= onset).unwrap().yaw_rate_radps,
            r.trace.last().unwrap().yaw_rate_radps,
        );
        for s in &r.trace {
            let g = s.longitudinal_accel_mps2.hypot(s.lateral_accel_mps2) / GRAVITY_MPS2;
            assert!(
                g <= CIRCLE_MARGIN * mu,
                "mu {mu}: {g} g at {} s, beyond 1.03 mu g",
                s.time_s
            );
        }
        // The run is what it claims: a turn well into the grip, then braking that decelerates.
        assert!(m.steady_lateral_accel_mps2 > 0.5 * mu * GRAVITY_MPS2);
        assert!(m.mean_decel_mps2 > 0.5 * BRAKE_IN_TURN_DECEL_MPS2.min(mu * GRAVITY_MPS2));
        assert!(r
            .trace
            .iter()
            .all(|s| s.time_s < onset || s.speed_mps > 5.0));
        // The metric is the analysis window's maximum, inside the whole run's.
        assert!(m.max_combined_accel_g <= worst + 1e-12);
        assert!(m.max_combined_accel_g > 0.9 * worst);
    }
}

#[test]
fn the_static_model_leaves_the_friction_circle_on_snow() {
    let r = run(TireForceModel::Static, 0.3);
    let worst = max_combined_g(&r);
    eprintln!("static, mu 0.3: max combined {worst:.4} g");
    assert!(worst > CIRCLE_MARGIN * 0.3, "{worst} g");
}
