//! The recognizer drives the feel controller's map in the closed loop: after the first steering
//! event a one-shot recognizer switches the style once, and the map blends over rather than
//! stepping.

use steerfeel_core::recognizer::N_FEATURES;
use steerfeel_core::recognizer::{
    ContinuousConfig, NetworkWeights, RecognizerConfig, RecognizerMode, SegmentationConfig,
    N_COMPONENTS, N_HIDDEN,
};
use steerfeel_core::Style;
use steerfeel_sim::controller::{PersonalizedController, RecognizingController};
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunSpec};
use steerfeel_sim::scenario::{standard_scenario, ScenarioKind};
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

/// A recognizer whose network says "aggressive" for every event (its output bias dominates).
fn always_aggressive(mode: RecognizerMode) -> RecognizerConfig {
    RecognizerConfig {
        mode,
        segmentation: SegmentationConfig::default(),
        continuous: ContinuousConfig::default(),
        normalization: steerfeel_core::recognizer::FeatureNormalization::IDENTITY,
        feature_min: [0.0; N_FEATURES],
        feature_inv_range: [1.0; N_FEATURES],
        projection_mean: [0.0; N_FEATURES],
        projection: [[0.0; N_COMPONENTS]; N_FEATURES],
        network: NetworkWeights {
            hidden_weights: [[0.0; N_COMPONENTS]; N_HIDDEN],
            hidden_bias: [0.0; N_HIDDEN],
            output_weights: [[0.0; N_HIDDEN]; 3],
            output_bias: [6.0, 0.0, 0.0],
        },
    }
}

#[test]
fn first_event_switches_the_map_once_and_the_blend_is_gradual() {
    let plant = PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface::DRY,
    };
    // Release from 90 deg at 35 km/h: one steering event (|angle| from 90 deg down through 9 deg).
    let driver = StyleParams::typical(Style::Normal);
    let scenario = standard_scenario(
        ScenarioKind::Return,
        &driver_context(&plant.vehicle),
        &driver,
        None,
    )
    .unwrap();
    let spec = RunSpec {
        scenario,
        plant: plant.clone(),
        style: driver,
        seed: 1,
        log_rate_hz: 1000.0,
        sensors: steerfeel_sim::sensors::SensorConfig::default(),
    };
    let inner = PersonalizedController::for_plant(&plant, Style::Conservative).unwrap();
    let mut c = RecognizingController::new(inner, always_aggressive(RecognizerMode::Once)).unwrap();
    let run = run_scenario(&spec, &mut c).unwrap();
    let switches = c.switches();
    assert_eq!(switches.len(), 1, "{switches:?}");
    assert_eq!(switches[0].style, Style::Aggressive);
    assert!(switches[0].time_s > 0.1, "switch at {}", switches[0].time_s);
    let rec = c.recognizer_output().unwrap();
    assert_eq!(rec.style, Some(Style::Aggressive));
    assert_eq!(rec.events_used, 1, "the Flag locks after the first event");
    let out = c.controller().last_output().unwrap();
    assert_eq!(out.active_style, Style::Aggressive);
    assert!((out.style_blend_weight - 1.0).abs() < 1e-9);
    // Gradual: the assist never steps by more than the calibration's rate limit.
    let max_step = c
        .controller()
        .config()
        .calibration()
        .limits
        .max_rate_nm_per_s
        * 0.001;
    for w in run.trace.windows(2) {
        let d = (w[1].assist_torque_nm - w[0].assist_torque_nm).abs();
        assert!(d <= max_step * 1.001, "assist step {d} at {}", w[1].time_s);
    }
}

#[test]
fn a_bad_recognizer_config_is_refused_with_the_field_named() {
    let plant = PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface::DRY,
    };
    let inner = PersonalizedController::for_plant(&plant, Style::Normal).unwrap();
    let mut cfg = always_aggressive(RecognizerMode::Continuous);
    cfg.feature_min[3] = f64::NAN;
    let err = RecognizingController::new(inner, cfg).unwrap_err();
    assert!(err.to_string().contains("feature_min"), "{err}");
}
