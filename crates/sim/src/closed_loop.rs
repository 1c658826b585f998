//! The closed loop: driver, ECU controller and plant, stepped at a fixed 1 kHz, logged at a lower
//! rate. Deterministic: the same inputs give the same trace, bit for bit.

use crate::controller::{EcuSensors, EpsController, FeelSignals};
use crate::driver::{Driver, DriverObservation};
use crate::metrics::felt_torque::{FeltTorqueMeter, FeltTorqueMetrics};
use crate::metrics::target_feel::{AchievedMotion, FeelErrorParts, TargetFeel};
use crate::plant::{Plant, PlantInput};
pub use crate::scenario::SpeedControl;
use crate::sensors::SensorModel;
use crate::trace::{Sample, Trace};

/// The controller and plant rate.
pub const STEP_S: f64 = 0.001;

/// Gain of the cruise controller (acceleration per speed error).
const CRUISE_GAIN_PER_S: f64 = 2.0;

/// Options of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Length of the run.
    pub duration_s: f64,
    /// Speed control.
    pub speed_control: SpeedControl,
    /// Logging decimation: one sample every this many 1 ms steps.
    pub log_every_steps: usize,
}

/// A closed loop under way.
pub struct ClosedLoop<'a> {
    /// The plant.
    pub plant: Plant,
    controller: &'a mut dyn EpsController,
    driver: &'a mut dyn Driver,
    time_s: f64,
    sensor_model: SensorModel,
    /// What the ECU reads in the next step.
    sensors: EcuSensors,
}

impl<'a> ClosedLoop<'a> {
    /// Couples a plant, a controller and a driver; the ECU reads the plant's exact state.
    pub fn new(
        plant: Plant,
        controller: &'a mut dyn EpsController,
        driver: &'a mut dyn Driver,
    ) -> Self {
        ClosedLoop::with_sensors(plant, controller, driver, SensorModel::ideal())
    }

    /// Couples a plant, a controller and a driver; the ECU reads the plant through `sensor_model`.
    pub fn with_sensors(
        plant: Plant,
        controller: &'a mut dyn EpsController,
        driver: &'a mut dyn Driver,
        mut sensor_model: SensorModel,
    ) -> Self {
        let sensors = sensor_model.read(&sensors_of(&plant));
        ClosedLoop {
            plant,
            controller,
            driver,
            time_s: 0.0,
            sensor_model,
            sensors,
        }
    }

    /// Simulation time.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// One 1 ms step; returns the row that describes the state after it.
    pub fn step(&mut self, speed_control: SpeedControl) -> Sample {
        let obs = observation_of(&self.plant, self.time_s);
        let cmd = self.driver.step(&obs, STEP_S);
        // The ECU reads the sensors sampled at the end of the previous step.
        let given = self.sensors;
        let ecu = self.controller.step(&given);
        let accel = match speed_control {
            SpeedControl::Cruise { speed_mps } => {
                CRUISE_GAIN_PER_S * (speed_mps - self.plant.state().body.vx_mps)
            }
            SpeedControl::Driver => cmd.longitudinal_accel_cmd_mps2,
            SpeedControl::CruiseThenBrake {
                speed_mps,
                brake_at_s,
                decel_mps2,
            } => {
                if self.time_s >= brake_at_s {
                    -decel_mps2
                } else {
                    CRUISE_GAIN_PER_S * (speed_mps - self.plant.state().body.vx_mps)
                }
            }
        };
        let input = PlantInput {
            hand_torque_nm: sanitize(cmd.hand_torque_nm),
            assist_torque_cmd_nm: sanitize(ecu.assist_torque_nm),
            longitudinal_accel_cmd_mps2: sanitize(accel),
        };
        self.plant.step(&input, STEP_S);
        self.time_s += STEP_S;
        self.sensors = self.sensor_model.read(&sensors_of(&self.plant));
        let mut row = sample_of(&self.plant, self.time_s, input.hand_torque_nm, &ecu.signals);
        log_ecu(&mut row, &given, ecu.assist_torque_nm);
        row
    }

    /// Runs for the whole duration and returns the logged trace (the first row is t = 0).
    pub fn run(&mut self, options: &RunOptions) -> Trace {
        self.run_metered(options).0
    }

    /// Runs for the whole duration; returns the logged trace and the felt-torque metrics, which
    /// see every 1 ms step whatever the logging rate.
    pub fn run_metered(&mut self, options: &RunOptions) -> (Trace, FeltTorqueMetrics) {
        let steps = (options.duration_s / STEP_S).round() as usize;
        let every = options.log_every_steps.max(1);
        let mut trace = Vec::with_capacity(steps / every + 2);
        let first = sample_of(&self.plant, self.time_s, 0.0, &FeelSignals::NONE);
        let mut meter = FeltTorqueMeter::new(STEP_S);
        meter.record(
            first.time_s,
            first.torsion_bar_torque_nm,
            first.assist_torque_nm,
        );
        trace.push(first);
        let mut target = self
            .controller
            .target_feel()
            .map(|(calibration, _)| TargetFeel::new(calibration, STEP_S));
        for i in 0..steps {
            let row = self.step(options.speed_control);
            meter.record(row.time_s, row.torsion_bar_torque_nm, row.assist_torque_nm);
            if let (Some(t), Some((_, style))) = (target.as_mut(), self.controller.target_feel()) {
                let prescription = t.prescription(
                    style,
                    &AchievedMotion {
                        steering_wheel_angle_rad: row.steering_wheel_angle_rad,
                        steering_wheel_rate_radps: row.steering_wheel_rate_radps,
                        speed_mps: row.speed_mps,
                        lateral_accel_mps2: row.lateral_accel_mps2,
                    },
                );
                // The error's parts, at the controller's intended torque and target intensity of
                // this step (the same step whose output the plant just took).
                let parts = prescription.and_then(|p| {
                    let target_map_nm =
                        t.map_torque_nm(style, row.speed_mps, row.target_intensity_mps2)?;
                    FeelErrorParts::of(
                        row.torsion_bar_torque_nm,
                        row.intended_torque_nm,
                        target_map_nm,
                        &p,
                    )
                });
                meter.record_feel(
                    row.time_s,
                    row.torsion_bar_torque_nm,
                    prescription.map(|p| p.total_nm()),
                    parts,
                );
            }
            if i == 0 {
                first_computed(&mut trace[0], &row);
            }
            if (i + 1) % every == 0 {
                trace.push(row);
            }
        }
        (trace, meter.metrics())
    }
}

/// The logged row for a plant state.
fn sample_of(plant: &Plant, time_s: f64, hand_torque_nm: f64, signals: &FeelSignals) -> Sample {
    let s = plant.state();
    let o = plant.output();
    Sample {
        time_s,
        speed_mps: s.body.vx_mps,
        steering_wheel_angle_rad: s.steering.steering_wheel_angle_rad,
        steering_wheel_rate_radps: s.steering.steering_wheel_rate_radps,
        torsion_bar_torque_nm: o.torsion_bar_torque_nm,
        hand_torque_nm,
        assist_torque_nm: s.steering.assist_torque_nm,
        lateral_accel_mps2: o.lateral_accel_mps2,
        yaw_rate_radps: s.body.yaw_rate_radps,
        road_wheel_angle_rad: o.road_wheel_angle_rad,
        x_m: s.body.x_m,
        y_m: s.body.y_m,
        yaw_rad: s.body.yaw_rad,
        longitudinal_accel_mps2: o.longitudinal_accel_mps2,
        target_intensity_mps2: signals.target_intensity_mps2,
        intensity_mps2: signals.intensity_mps2,
        intended_torque_nm: signals.intended_torque_nm,
        target_steering_wheel_angle_rad: signals.target_steering_wheel_angle_rad,
        // Overwritten with what the controller was given (`log_ecu`, `first_computed`).
        ecu_torsion_bar_torque_nm: o.torsion_bar_torque_nm,
        ecu_steering_wheel_angle_rad: s.steering.steering_wheel_angle_rad,
        ecu_steering_wheel_rate_radps: s.steering.steering_wheel_rate_radps,
        ecu_column_angle_rad: s.steering.column_angle_rad,
        ecu_speed_mps: s.body.vx_mps,
        ecu_lateral_accel_mps2: o.lateral_accel_mps2,
        ecu_yaw_rate_radps: s.body.yaw_rate_radps,
        assist_command_nm: 0.0,
    }
}

/// The row at t = 0 comes before any step: it takes what the first step computed from the state at
/// t = 0 (the ECU's reading, its command and its feel signals), so every logged cell is finite.
fn first_computed(initial: &mut Sample, first: &Sample) {
    initial.target_intensity_mps2 = first.target_intensity_mps2;
    initial.intensity_mps2 = first.intensity_mps2;
    initial.intended_torque_nm = first.intended_torque_nm;
    initial.target_steering_wheel_angle_rad = first.target_steering_wheel_angle_rad;
    initial.ecu_torsion_bar_torque_nm = first.ecu_torsion_bar_torque_nm;
    initial.ecu_steering_wheel_angle_rad = first.ecu_steering_wheel_angle_rad;
    initial.ecu_steering_wheel_rate_radps = first.ecu_steering_wheel_rate_radps;
    initial.ecu_column_angle_rad = first.ecu_column_angle_rad;
    initial.ecu_speed_mps = first.ecu_speed_mps;
    initial.ecu_lateral_accel_mps2 = first.ecu_lateral_accel_mps2;
    initial.ecu_yaw_rate_radps = first.ecu_yaw_rate_radps;
    initial.assist_command_nm = first.assist_command_nm;
}

/// Logs what the controller was given in a step and what it commanded.
fn log_ecu(row: &mut Sample, given: &EcuSensors, assist_command_nm: f64) {
    row.ecu_torsion_bar_torque_nm = given.torsion_bar_torque_nm;
    row.ecu_steering_wheel_angle_rad = given.steering_wheel_angle_rad;
    row.ecu_steering_wheel_rate_radps = given.steering_wheel_rate_radps;
    row.ecu_column_angle_rad = given.column_angle_rad;
    row.ecu_speed_mps = given.speed_mps;
    row.ecu_lateral_accel_mps2 = given.lateral_accel_mps2;
    row.ecu_yaw_rate_radps = given.yaw_rate_radps;
    row.assist_command_nm = assist_command_nm;
}

/// A plant input must be finite: a driver or controller that returns NaN gets zero instead, and
/// the run goes on (the controller's own tests prove it never returns NaN).
fn sanitize(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

/// The plant's true values of the ECU's signals (what ideal sensors read).
pub fn sensors_of(plant: &Plant) -> EcuSensors {
    let s = plant.state();
    let o = plant.output();
    EcuSensors {
        torsion_bar_torque_nm: o.torsion_bar_torque_nm,
        steering_wheel_angle_rad: s.steering.steering_wheel_angle_rad,
        steering_wheel_rate_radps: s.steering.steering_wheel_rate_radps,
        column_angle_rad: s.steering.column_angle_rad,
        speed_mps: s.body.vx_mps,
        lateral_accel_mps2: o.lateral_accel_mps2,
        yaw_rate_radps: s.body.yaw_rate_radps,
    }
}

/// What the driver perceives.
pub fn observation_of(plant: &Plant, time_s: f64) -> DriverObservation {
    let s = plant.state();
    let o = plant.output();
    DriverObservation {
        time_s,
        x_m: s.body.x_m,
        y_m: s.body.y_m,
        yaw_rad: s.body.yaw_rad,
        speed_mps: s.body.vx_mps,
        lateral_accel_mps2: o.lateral_accel_mps2,
        yaw_rate_radps: s.body.yaw_rate_radps,
        steering_wheel_angle_rad: s.steering.steering_wheel_angle_rad,
        steering_wheel_rate_radps: s.steering.steering_wheel_rate_radps,
        torsion_bar_torque_nm: o.torsion_bar_torque_nm,
    }
}
