//! The personalized steering-feel controller of `steerfeel-core` behind the simulator's ECU seam,
//! with the built-in PID steering-position loop.
//!
//! The calibration is computed from the plant's own physical parameters
//! ([`core_vehicle_parameters`]), the way a calibration engineer would derive it from the car's
//! data sheet; it can also be given explicitly (a TOML [`Calibration`]).

use crate::controller::{EcuOutput, EcuSensors, EpsController, FeelSignals};
use crate::plant::PlantConfig;
use steerfeel_core::{
    step, step_with_tracker, Calibration, CalibrationError, ControllerConfig, ControllerState,
    InputFault, PositionTracker, Status, StepInput, StepOutput, Style, VehicleParameters,
};

/// The controller period, s (1 kHz).
pub const CONTROL_PERIOD_S: f64 = 0.001;

/// The designer's view of a plant: the vehicle, tire and column parameters the controller's
/// calibration is computed from. Tire twist relaxation and the design friction are the plant's
/// defaults (dry road).
pub fn core_vehicle_parameters(plant: &PlantConfig) -> VehicleParameters {
    let v = &plant.vehicle;
    let e = &plant.eps;
    VehicleParameters {
        mass_kg: v.mass_kg,
        cg_to_front_axle_m: v.cg_to_front_axle_m,
        cg_to_rear_axle_m: v.cg_to_rear_axle_m,
        front_cornering_stiffness_n_per_rad: v.front_cornering_stiffness_n_per_rad,
        rear_cornering_stiffness_n_per_rad: v.rear_cornering_stiffness_n_per_rad,
        yaw_inertia_kg_m2: v.yaw_inertia_kg_m2,
        steering_ratio: v.steering_ratio,
        pneumatic_trail_m: e.pneumatic_trail_m,
        mechanical_trail_m: e.mechanical_trail_m,
        jacking_lever_m_per_rad: e.jacking_lever_m,
        tire_twist_stiffness_nm_per_rad: e.tire_twist_stiffness_nm_per_rad,
        tire_twist_radius_m: e.tire_twist_radius_m,
        tire_twist_relaxation_m: e.tire_twist_relaxation_length_m,
        design_mu: 1.0,
        steering_wheel_inertia_kg_m2: e.steering_wheel_inertia_kg_m2,
        steering_wheel_damping_nm_s_per_rad: e.steering_wheel_damping_nm_s_per_rad,
        torsion_bar_stiffness_nm_per_rad: e.torsion_bar_stiffness_nm_per_rad,
        torsion_bar_damping_nm_s_per_rad: e.torsion_bar_damping_nm_s_per_rad,
        column_inertia_kg_m2: e.column_inertia_kg_m2,
        column_damping_nm_s_per_rad: e.column_damping_nm_s_per_rad,
        motor_lag_s: e.motor_lag_s,
    }
}

/// The core's input from the ECU's sensors.
pub fn step_input(sensors: &EcuSensors, style: Style) -> StepInput {
    StepInput {
        torsion_bar_torque_nm: sensors.torsion_bar_torque_nm,
        steering_wheel_angle_rad: sensors.steering_wheel_angle_rad,
        steering_wheel_rate_radps: sensors.steering_wheel_rate_radps,
        column_angle_rad: sensors.column_angle_rad,
        speed_mps: sensors.speed_mps,
        lateral_accel_mps2: sensors.lateral_accel_mps2,
        yaw_rate_radps: sensors.yaw_rate_radps,
        style,
    }
}

/// The logged feel signals of one core step.
pub fn feel_signals(out: &StepOutput) -> FeelSignals {
    FeelSignals {
        target_intensity_mps2: out.target_intensity_mps2,
        intensity_mps2: out.intensity_mps2,
        intended_torque_nm: out.intended_torque_nm,
        target_steering_wheel_angle_rad: out.target_steering_wheel_angle_rad,
    }
}

/// `steerfeel-core`'s controller with its PID position loop, for one requested style.
#[derive(Debug, Clone)]
pub struct PersonalizedController {
    config: ControllerConfig,
    state: ControllerState,
    style: Style,
    last: Option<StepOutput>,
    steps: u64,
    fault_steps: u64,
    limited_steps: u64,
    first_fault: Option<FirstFault>,
}

/// The first input fault a controller's core reported.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstFault {
    /// What was wrong.
    pub fault: InputFault,
    /// Steps taken before the faulted one (its time is `step * CONTROL_PERIOD_S`).
    pub step: u64,
}

impl PersonalizedController {
    /// A controller on `calibration`, starting fully on `style`'s map.
    pub fn new(calibration: &Calibration, style: Style) -> Result<Self, CalibrationError> {
        let config = ControllerConfig::new(calibration, CONTROL_PERIOD_S)?;
        let state = ControllerState::with_style(&config, style);
        Ok(Self {
            config,
            state,
            style,
            last: None,
            steps: 0,
            fault_steps: 0,
            limited_steps: 0,
            first_fault: None,
        })
    }

    /// A controller calibrated from the plant's own parameters.
    pub fn for_plant(plant: &PlantConfig, style: Style) -> Result<Self, CalibrationError> {
        Self::new(
            &Calibration::for_vehicle(&core_vehicle_parameters(plant)),
            style,
        )
    }

    /// Requests another style; the maps blend over the calibration's blend time.
    pub fn set_style(&mut self, style: Style) {
        self.style = style;
    }

    /// The requested style.
    pub fn style(&self) -> Style {
        self.style
    }

    /// The compiled configuration.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// Everything the last step computed (`None` before the first step).
    pub fn last_output(&self) -> Option<&StepOutput> {
        self.last.as_ref()
    }

    /// One core step with the built-in PID position tracker, without the ECU seam.
    pub fn core_step(&mut self, sensors: &EcuSensors) -> StepOutput {
        let out = step(
            &self.config,
            &mut self.state,
            &step_input(sensors, self.style),
        );
        self.record(out)
    }

    /// One core step with `tracker` in place of the built-in PID (core's tracker seam): the core's
    /// authority ramp, limiter and faults act on its command as on the PID's.
    pub fn core_step_with<T: PositionTracker>(
        &mut self,
        sensors: &EcuSensors,
        tracker: &mut T,
    ) -> StepOutput {
        let out = step_with_tracker(
            &self.config,
            &mut self.state,
            &step_input(sensors, self.style),
            tracker,
        );
        self.record(out)
    }

    fn record(&mut self, out: StepOutput) -> StepOutput {
        match out.status {
            Status::Fault(fault) => {
                self.fault_steps += 1;
                if self.first_fault.is_none() {
                    self.first_fault = Some(FirstFault {
                        fault,
                        step: self.steps,
                    });
                }
            }
            Status::Recovering => self.fault_steps += 1,
            Status::Limited => self.limited_steps += 1,
            Status::Ok => {}
        }
        self.steps += 1;
        self.last = Some(out);
        out
    }

    /// Steps the core spent faulted or recovering (its output ramping to zero).
    pub fn fault_steps(&self) -> u64 {
        self.fault_steps
    }

    /// Steps whose output the core's limiter clipped.
    pub fn limited_steps(&self) -> u64 {
        self.limited_steps
    }

    /// The first input fault, if the core reported one.
    pub fn first_fault(&self) -> Option<FirstFault> {
        self.first_fault
    }
}

impl EpsController for PersonalizedController {
    fn name(&self) -> &str {
        "personalized"
    }

    fn step(&mut self, sensors: &EcuSensors) -> EcuOutput {
        let out = self.core_step(sensors);
        EcuOutput {
            assist_torque_nm: out.assist_torque_nm,
            signals: feel_signals(&out),
        }
    }

    fn target_feel(&self) -> Option<(&Calibration, Style)> {
        Some((self.config.calibration(), self.style))
    }
}
