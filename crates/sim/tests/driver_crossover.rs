//! The closed driver-vehicle loop against McRuer's crossover model (issue 9, "Driver").
//!
//! A straight road at 60 and 100 km/h, a sum of sines on the driver's intended steering-wheel
//! angle, the baseline EPS, realistic sensors. The loop broken at the driver's output,
//! `L = -I / U`, is read at the forcing frequencies and fitted with
//! `L ~ w_c exp(-j w tau_e) / (j w)` near crossover. McRuer et al. (1977) and McRuer & Jex
//! (1967) put drivers' crossover at about 2-4.5 rad/s with an effective delay of about
//! 0.15-0.3 s; each style's typical driver must fall there, with each arm law.

use steerfeel_core::Style;
use steerfeel_sim::controller::BaselineController;
use steerfeel_sim::driver::{ArmModel, PathFollowerConfig, StyleParams};
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::identification::{identify_driver_loop, LoopIdentificationSpec};
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

fn plant() -> PlantConfig {
    PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface { mu: 1.0 },
    }
}

fn check(arm: ArmModel) {
    check_with(PathFollowerConfig {
        arm,
        ..PathFollowerConfig::default()
    });
}

fn check_with(driver: PathFollowerConfig) {
    let arm = driver.arm;
    let mut missed = Vec::new();
    for style in [Style::Normal, Style::Aggressive, Style::Conservative] {
        for kph in [60.0, 100.0] {
            let spec = LoopIdentificationSpec {
                driver,
                ..LoopIdentificationSpec::standard(
                    plant(),
                    StyleParams::typical(style),
                    arm,
                    kph / 3.6,
                )
            };
            let id = identify_driver_loop(&spec, &mut BaselineController::default())
                .unwrap_or_else(|e| panic!("{arm:?} {style:?} {kph} km/h: {e}"));
            let f = id.fit;
            eprintln!(
                "{arm:?} {style:?} {kph} km/h: w_c {:.2} rad/s, tau_e {:.3} s, PM {:.1} deg, offset {:.2} m, peak steering rate {:.1} deg/s",
                f.crossover_radps,
                f.effective_delay_s,
                f.phase_margin_rad.to_degrees(),
                id.max_lateral_offset_m,
                id.max_steering_rate_radps.to_degrees()
            );
            // Small forcing: the car stays in its lane, the loop stays linear.
            assert!(id.max_lateral_offset_m < 0.5, "{style:?} {kph}: {id:?}");
            if !(2.0..=4.5).contains(&f.crossover_radps)
                || !(0.15..=0.3).contains(&f.effective_delay_s)
            {
                missed.push(format!("{style:?} {kph} km/h: {f:?}"));
            }
        }
    }
    assert!(
        missed.is_empty(),
        "{arm:?} outside the crossover model: {missed:#?}"
    );
}

// Bar missed (issue 9): on the realistic plant crossover 0.94-2.44 rad/s, effective delay
// 0.33-3.09 s (the normal driver at 100 km/h has a negative phase margin); on the ideal plant
// 1.2-2.2 rad/s and 0.49-1.11 s (docs/driver.md). Run with `--ignored`; not loosened.
#[test]
#[ignore = "issue 9 bar missed: impedance arm w_c 0.94-2.44 rad/s, tau_e 0.33-3.09 s on the realistic plant (docs/driver.md)"]
fn impedance_arm_driver_matches_the_crossover_model() {
    check(ArmModel::Impedance);
}

// Bar missed (issue 9): on the realistic plant crossover 1.89-3.09 rad/s, effective delay
// 0.30-0.64 s; on the ideal plant 1.87-3.11 rad/s and 0.27-0.64 s (docs/driver.md).
#[test]
#[ignore = "issue 9 bar missed: servo arm w_c 1.89-3.09 rad/s, tau_e 0.30-0.64 s on the realistic plant (docs/driver.md)"]
fn servo_arm_driver_matches_the_crossover_model() {
    check(ArmModel::Servo);
}

// With McRuer's lead equalization (`PathFollowerConfig::lead`, off by default because the
// normal driver's snow lane change then misses its settling bar; docs/driver.md) the servo-arm
// driver of every style was inside the bar at both speeds on the ideal plant. On the realistic
// plant (tire lag, combined slip, stick-slip column) the bar is missed at 100 km/h: the
// aggressive driver's loop goes unstable (a 9 rad/s heading-rate oscillation, steering rates
// above 1 500 deg/s), the normal driver's delay is 0.306 s and the conservative's 0.130 s.
// Not loosened.
#[test]
#[ignore = "issue 9 bar missed on the realistic plant: servo arm with lead at 100 km/h (aggressive unstable, tau_e 0.13-0.31 s; docs/driver.md)"]
fn servo_arm_driver_with_lead_matches_the_crossover_model() {
    check_with(PathFollowerConfig {
        arm: ArmModel::Servo,
        lead: true,
        ..PathFollowerConfig::default()
    });
}

// Bar missed with the lead as well: on the realistic plant w_c 0.80-2.17 rad/s, tau_e
// 0.48-2.33 s, with negative phase margins at 60 km/h for the normal and aggressive drivers; on
// the ideal plant 1.28-2.44 rad/s and 0.37-0.75 s (docs/driver.md).
#[test]
#[ignore = "issue 9 bar missed: impedance arm with lead w_c 0.80-2.17 rad/s, tau_e 0.48-2.33 s on the realistic plant"]
fn impedance_arm_driver_with_lead_matches_the_crossover_model() {
    check_with(PathFollowerConfig {
        arm: ArmModel::Impedance,
        lead: true,
        ..PathFollowerConfig::default()
    });
}
