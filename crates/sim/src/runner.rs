//! Runs a [`Scenario`] end to end: builds the plant and the driver it describes, closes the loop
//! with a controller, logs the trace and computes the scenario's metrics.

use crate::closed_loop::{ClosedLoop, RunOptions, STEP_S};
use crate::controller::EpsController;
use crate::driver::context::DriverContext;
use crate::driver::style_params::StyleParams;
use crate::metrics::{self, MetricsError, RunMetrics, VehicleFootprint};
use crate::plant::{Plant, PlantConfig};
use crate::scenario::Scenario;
use crate::sensors::{SensorConfig, SensorConfigError, SensorModel};
use crate::trace::Trace;
use crate::vehicle::VehicleParams;
use steerfeel_core::SingleTrack;

/// Default logging rate of a run: 100 Hz keeps a 10-minute course at 60 000 rows.
pub const DEFAULT_LOG_RATE_HZ: f64 = 100.0;

/// Everything a run needs besides the controller.
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// The scenario.
    pub scenario: Scenario,
    /// Vehicle, EPS and road.
    pub plant: PlantConfig,
    /// The driver's latent style (the path-following driver uses it).
    pub style: StyleParams,
    /// Seed of the driver's noise; the sensor noise draws from its own stream of the same seed.
    pub seed: u64,
    /// What the ECU measures of the plant.
    pub sensors: SensorConfig,
    /// Logging rate, at most the 1 kHz step rate.
    pub log_rate_hz: f64,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The logged trace.
    pub trace: Trace,
    /// The scenario's metrics.
    pub metrics: RunMetrics,
}

/// Why a run could not be made.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum RunError {
    /// The logging rate is not in (0, 1000] Hz.
    #[error("log rate must be in (0, 1000] Hz, got {0}")]
    LogRate(f64),
    /// The sensor configuration is invalid.
    #[error("sensors: {0}")]
    Sensors(#[from] SensorConfigError),
    /// The metrics could not be computed.
    #[error("metrics: {0}")]
    Metrics(#[from] MetricsError),
}

/// What a driver model may know of a vehicle.
pub fn driver_context(vehicle: &VehicleParams) -> DriverContext {
    DriverContext {
        wheelbase_m: vehicle.wheelbase_m(),
        steering_ratio: vehicle.steering_ratio,
        understeer_gradient_rad_per_mps2: vehicle.understeer_gradient_rad_per_mps2(),
        vehicle_width_m: vehicle.width_m,
        path_lag: crate::driver::context::PathLag::single_track(
            vehicle.mass_kg,
            vehicle.cg_to_front_axle_m,
            vehicle.cg_to_rear_axle_m,
            vehicle.front_cornering_stiffness_n_per_rad,
            vehicle.rear_cornering_stiffness_n_per_rad,
            vehicle.yaw_inertia_kg_m2,
        ),
        step_s: STEP_S,
    }
}

/// The vehicle's outline for cone checks: overhangs split the length beyond the wheelbase,
/// 55 % in front (a front-engined car).
pub fn footprint(vehicle: &VehicleParams) -> VehicleFootprint {
    let overhang = (vehicle.length_m - vehicle.wheelbase_m()).max(0.2);
    VehicleFootprint::from_axles(
        vehicle.cg_to_front_axle_m,
        vehicle.cg_to_rear_axle_m,
        0.55 * overhang,
        0.45 * overhang,
        vehicle.width_m,
    )
}

/// Runs one scenario with one controller.
pub fn run_scenario(
    spec: &RunSpec,
    controller: &mut dyn EpsController,
) -> Result<RunResult, RunError> {
    if !(spec.log_rate_hz > 0.0 && spec.log_rate_hz <= 1000.0) {
        return Err(RunError::LogRate(spec.log_rate_hz));
    }
    let sc = &spec.scenario;
    let ctx = driver_context(&spec.plant.vehicle);
    let mut driver = sc.build_driver(&ctx, &spec.style, spec.seed);
    let mut plant = Plant::new(
        spec.plant.clone(),
        sc.initial_speed_mps,
        sc.initial_steering_wheel_angle_rad,
    );
    {
        let body = &mut plant.state_mut().body;
        body.x_m = sc.initial_pose.x_m;
        body.y_m = sc.initial_pose.y_m;
        body.yaw_rad = sc.initial_pose.yaw_rad;
    }
    let options = RunOptions {
        duration_s: sc.duration_s,
        speed_control: sc.speed_control,
        log_every_steps: ((1.0 / spec.log_rate_hz) / STEP_S).round().max(1.0) as usize,
    };
    let sensors = SensorModel::new(spec.sensors, spec.seed)?;
    let (trace, felt) =
        ClosedLoop::with_sensors(plant, controller, driver.as_mut(), sensors).run_metered(&options);
    let mut metrics = metrics::compute(sc, &trace, &footprint(&spec.plant.vehicle))?;
    metrics.felt_torque = Some(felt);
    Ok(RunResult { trace, metrics })
}
