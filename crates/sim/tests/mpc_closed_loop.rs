//! The MPC-tracked personalized controller in the real closed loop: an injected solver failure
//! falls back to the PID with the status set and the run finishes, the MPC's output never
//! leaves the calibration's torque and torque-rate limits, and it gives the PID's feel.

use steerfeel_core::{Calibration, Style};
use steerfeel_mpc::{FallbackReason, MpcStatus};
use steerfeel_sim::compare::{compare_one, Tracker, COMPARE_SCENARIOS};
use steerfeel_sim::controller::personalized::core_vehicle_parameters;
use steerfeel_sim::controller::{EcuSensors, EpsController, PersonalizedMpcController};
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{driver_context, run_scenario, RunSpec};
use steerfeel_sim::scenario::{standard_scenario, ScenarioKind};
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

fn plant(mu: f64) -> PlantConfig {
    PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface { mu },
    }
}

#[test]
fn injected_solver_failure_falls_back_and_the_run_finishes() {
    let p = plant(1.0);
    let mut c = PersonalizedMpcController::for_plant(&p, Style::Normal).unwrap();
    // A few ordinary steps, then every solve of the next 300 fails inside clarabel.
    let sensors = EcuSensors {
        speed_mps: 100.0 / 3.6,
        torsion_bar_torque_nm: 0.5,
        ..EcuSensors::default()
    };
    for _ in 0..5 {
        c.step(&sensors);
    }
    c.tracker_mut().inject_solver_faults(300);
    let out = c.step(&sensors);
    assert!(out.assist_torque_nm.is_finite());
    assert_eq!(
        c.last_mpc_output().unwrap().status,
        MpcStatus::Fallback(FallbackReason::IterationLimit),
        "an iteration-capped solve must be reported as a fallback"
    );

    // In a whole closed-loop run the remaining injected failures fall back and the run completes.
    let driver = StyleParams::typical(Style::Normal);
    let scenario = standard_scenario(
        ScenarioKind::OnCenter,
        &driver_context(&p.vehicle),
        &driver,
        None,
    )
    .unwrap();
    let duration_s = scenario.duration_s;
    let spec = RunSpec {
        scenario,
        plant: p,
        style: driver,
        seed: 1,
        log_rate_hz: 100.0,
        sensors: steerfeel_sim::sensors::SensorConfig::default(),
    };
    let result = run_scenario(&spec, &mut c).unwrap();
    let last = result.trace.last().unwrap();
    assert!(
        last.time_s >= duration_s - 0.02,
        "run stopped at {}",
        last.time_s
    );
    assert!(c.counts().fallback >= 300, "fallbacks {:?}", c.counts());
    assert!(result
        .trace
        .iter()
        .all(|s| s.assist_torque_nm.is_finite() && s.torsion_bar_torque_nm.is_finite()));
}

#[test]
fn mpc_output_stays_within_torque_and_rate_limits() {
    let cal = Calibration::for_vehicle(&core_vehicle_parameters(&plant(1.0)));
    let max_nm = cal.limits.max_assist_nm;
    let max_rate = cal.limits.max_rate_nm_per_s;
    for mu in [1.0, 0.3] {
        for kind in COMPARE_SCENARIOS {
            let (row, trace) =
                compare_one(&plant(mu), Style::Aggressive, kind, Tracker::Mpc).unwrap();
            assert!(
                row.max_assist_nm <= max_nm + 1e-9,
                "{kind:?} mu {mu}: assist {} over {max_nm}",
                row.max_assist_nm
            );
            // The plant's motor lag filters the command; the logged assist is the motor's torque,
            // so its rate is bounded by the command's.
            assert!(
                row.max_assist_rate_nm_per_s <= max_rate * 1.001,
                "{kind:?} mu {mu}: rate {} over {max_rate}",
                row.max_assist_rate_nm_per_s
            );
            assert!(trace.iter().all(|s| s.assist_torque_nm.is_finite()));
        }
    }
}

/// The "same feel" bounds, per style: on the on-center weave the MPC's lateral-acceleration
/// tracking within 0.02 (nrmse) of the PID's and its torque gradient at 0 g within 10 % of the
/// PID's, with no MPC fallback and no core fault in either run; in the double lane change (path
/// follower) the tracking within 0.02 too. The PID run is the independent reference: the same
/// core, feel map, driver and plant with the Table-2 position loop.
#[test]
fn mpc_has_the_pid_feel_for_every_style() {
    let p = plant(1.0);
    for style in Style::ALL {
        let name = style.name();
        for kind in [ScenarioKind::OnCenter, ScenarioKind::Dlc] {
            let (pid, _) = compare_one(&p, style, kind, Tracker::Pid).unwrap();
            let (mpc, _) = compare_one(&p, style, kind, Tracker::Mpc).unwrap();
            let (pid_nrmse, mpc_nrmse) = (
                pid.ay_tracking_nrmse.unwrap(),
                mpc.ay_tracking_nrmse.unwrap(),
            );
            assert!(
                (mpc_nrmse - pid_nrmse).abs() <= 0.02,
                "{name} {kind:?}: nrmse mpc {mpc_nrmse:.4} vs pid {pid_nrmse:.4}"
            );
            assert_eq!(mpc.mpc_fallback_steps, 0, "{name} {kind:?}: MPC fell back");
            if kind != ScenarioKind::OnCenter {
                continue;
            }
            let (pid_grad, mpc_grad) = (
                pid.torque_gradient_0g_nm_per_g.unwrap(),
                mpc.torque_gradient_0g_nm_per_g.unwrap(),
            );
            assert!(
                pid_grad > 1.0 && (mpc_grad / pid_grad - 1.0).abs() <= 0.10,
                "{name}: gradient mpc {mpc_grad:.2} vs pid {pid_grad:.2} Nm/g"
            );
            assert_eq!(
                (pid.core_fault_steps, mpc.core_fault_steps),
                (0, 0),
                "{name}: core faults on center"
            );
        }
    }
}
