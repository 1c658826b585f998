//! The FMU's variables and their value references: the six controller inputs, the outputs a
//! calibrator reads, the style and the tunable calibration scalars.

use steerfeel_core::Calibration;
use steerfeel_ffi::SteerfeelOutput;

/// The real inputs, value references 0..7, in `SteerfeelInput` order: the simulator's `ecu_`
/// columns without the prefix, with their units and descriptions.
pub const INPUTS: [(&str, &str, &str); 7] = [
    (
        "torsion_bar_torque_nm",
        "Nm",
        "Torsion-bar torque, positive = the driver turns left",
    ),
    (
        "steering_wheel_angle_rad",
        "rad",
        "Steering-wheel angle, positive = left",
    ),
    ("steering_wheel_rate_radps", "rad/s", "Steering-wheel rate"),
    (
        "column_angle_rad",
        "rad",
        "Column angle from the assist motor's position sensor, referred to the steering wheel",
    ),
    ("speed_mps", "m/s", "Vehicle speed"),
    (
        "lateral_accel_mps2",
        "m/s2",
        "Lateral acceleration, positive = left",
    ),
    ("yaw_rate_radps", "rad/s", "Yaw rate, positive = left"),
];
/// Value reference of the first input.
pub const INPUT_VR: u32 = 0;

/// The real outputs, value references 10.., with units and descriptions.
pub const REAL_OUTPUTS: [(&str, &str, &str); 6] = [
    (
        "assist_command_nm",
        "Nm",
        "Assist torque command at the column, after the output limiter",
    ),
    (
        "unlimited_assist_command_nm",
        "Nm",
        "Assist command before the output limiter",
    ),
    (
        "intended_torque_nm",
        "Nm",
        "Driver's intended torque (hand torque - simulated hysteresis)",
    ),
    (
        "target_intensity_mps2",
        "m/s2",
        "Target steering motion intensity from the feel map",
    ),
    (
        "intensity_mps2",
        "m/s2",
        "Measured steering motion intensity",
    ),
    (
        "target_steering_wheel_angle_rad",
        "rad",
        "Target steering-wheel angle",
    ),
];
/// Value reference of the first real output.
pub const REAL_OUTPUT_VR: u32 = 10;

/// The real outputs' values, in [`REAL_OUTPUTS`] order.
pub fn real_outputs(o: &SteerfeelOutput) -> [f64; 6] {
    [
        o.assist_command_nm,
        o.unlimited_assist_command_nm,
        o.intended_torque_nm,
        o.target_intensity_mps2,
        o.intensity_mps2,
        o.target_steering_wheel_angle_rad,
    ]
}

/// Integer output: the step's status, 0 ok, 1 limited, 2 fault, 3 recovering.
pub const STATUS_VR: u32 = 20;
/// Integer output: the faulted input, 0 none, 1..6 the inputs in order, 7 internal.
pub const FAULT_INPUT_VR: u32 = 21;
/// Enumeration output: the style with the largest blend weight.
pub const ACTIVE_STYLE_VR: u32 = 22;
/// Enumeration parameter (tunable): the requested style; the controller starts fully on the value
/// it has at `fmi2ExitInitializationMode`, later changes blend over `feel.blend_time_s`.
pub const STYLE_VR: u32 = 30;

/// One tunable calibration scalar.
pub struct Parameter {
    /// Its dotted TOML path, the variable's name.
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Smallest value the model description declares (validation may refuse it: see `note`).
    pub min: f64,
    /// Largest, if the calibration has one.
    pub max: Option<f64>,
    /// Description.
    pub description: &'static str,
    /// The field in a calibration.
    pub field: fn(&mut Calibration) -> &mut f64,
}

/// Value reference of the first calibration parameter.
pub const PARAMETER_VR: u32 = 100;

/// The calibration scalars exposed as parameters (variability fixed: set before
/// `fmi2ExitInitializationMode`), value references 100.. in this order. Their start values are the
/// calibration baked into the FMU; the controller's own validation has the last word at
/// `fmi2ExitInitializationMode` (a strictly positive field refuses 0, though `min` is 0).
pub const PARAMETERS: [Parameter; 14] = [
    Parameter {
        name: "limits.max_assist_nm",
        unit: "Nm",
        min: 0.0,
        max: None,
        description: "Largest |assist command| (> 0)",
        field: |c| &mut c.limits.max_assist_nm,
    },
    Parameter {
        name: "limits.max_rate_nm_per_s",
        unit: "Nm/s",
        min: 0.0,
        max: None,
        description: "Largest |d assist/dt| (> 0)",
        field: |c| &mut c.limits.max_rate_nm_per_s,
    },
    Parameter {
        name: "limits.fault_ramp_nm_per_s",
        unit: "Nm/s",
        min: 0.0,
        max: None,
        description:
            "Ramp to zero on a fault and back after (> 0, at most limits.max_rate_nm_per_s)",
        field: |c| &mut c.limits.fault_ramp_nm_per_s,
    },
    Parameter {
        name: "feel.blend_time_s",
        unit: "s",
        min: 0.0,
        max: None,
        description: "Time to blend from one style's feel map to another (> 0)",
        field: |c| &mut c.feel.blend_time_s,
    },
    Parameter {
        name: "feel.virtual_damping_ratio",
        unit: "1",
        min: 0.0,
        max: None,
        description: "Damping ratio of the virtual steering wheel (> 0)",
        field: |c| &mut c.feel.virtual_damping_ratio,
    },
    Parameter {
        name: "hysteresis.acceleration_filter_s",
        unit: "s",
        min: 0.0,
        max: None,
        description: "Time constant of the wheel acceleration estimate (> 0)",
        field: |c| &mut c.hysteresis.acceleration_filter_s,
    },
    Parameter {
        name: "return_to_center.release_torque_nm",
        unit: "Nm",
        min: 0.0,
        max: None,
        description: "Torque below which the driver counts as letting go (> 0)",
        field: |c| &mut c.return_to_center.release_torque_nm,
    },
    Parameter {
        name: "return_to_center.active_return_torque_nm",
        unit: "Nm",
        min: 0.0,
        max: None,
        description: "Largest active return torque (> 0)",
        field: |c| &mut c.return_to_center.active_return_torque_nm,
    },
    Parameter {
        name: "vehicle_loop.kp",
        unit: "1",
        min: 0.0,
        max: None,
        description: "Vehicle-motion loop proportional gain",
        field: |c| &mut c.vehicle_loop.kp,
    },
    Parameter {
        name: "vehicle_loop.ki_per_s",
        unit: "1/s",
        min: 0.0,
        max: None,
        description: "Vehicle-motion loop integral gain",
        field: |c| &mut c.vehicle_loop.ki_per_s,
    },
    Parameter {
        name: "vehicle_loop.kd_s",
        unit: "s",
        min: 0.0,
        max: None,
        description: "Vehicle-motion loop derivative gain",
        field: |c| &mut c.vehicle_loop.kd_s,
    },
    Parameter {
        name: "position_loop.torque_cancellation_lead_s",
        unit: "s",
        min: 0.0,
        max: Some(0.1),
        description: "Lead of the torsion-bar torque cancellation",
        field: |c| &mut c.position_loop.torque_cancellation_lead_s,
    },
    Parameter {
        name: "position_loop.reference_rate_limit_radps",
        unit: "rad/s",
        min: 0.0,
        max: None,
        description: "Rate limit of the position reference (> 0)",
        field: |c| &mut c.position_loop.reference_rate_limit_radps,
    },
    Parameter {
        name: "input_limits.recovery_time_s",
        unit: "s",
        min: 0.0,
        max: None,
        description: "Time inputs must stay valid before control resumes after a fault",
        field: |c| &mut c.input_limits.recovery_time_s,
    },
];

/// The parameters' values in `calibration`, in [`PARAMETERS`] order.
pub fn parameter_values(calibration: &Calibration) -> [f64; PARAMETERS.len()] {
    let mut c = *calibration;
    PARAMETERS.map(|p| *(p.field)(&mut c))
}

/// `calibration` with the parameters set to `values`.
pub fn with_parameters(calibration: &Calibration, values: &[f64; PARAMETERS.len()]) -> Calibration {
    let mut c = *calibration;
    for (p, v) in PARAMETERS.iter().zip(values) {
        *(p.field)(&mut c) = *v;
    }
    c
}

/// The units the variables use, with their SI base-unit exponents (kg, m, s, rad).
pub const UNITS: [(&str, [i32; 4]); 9] = [
    ("Nm", [1, 2, -2, 0]),
    ("Nm/s", [1, 2, -3, 0]),
    ("s", [0, 0, 1, 0]),
    ("1/s", [0, 0, -1, 0]),
    ("1", [0, 0, 0, 0]),
    ("rad", [0, 0, 0, 1]),
    ("rad/s", [0, 0, -1, 1]),
    ("m/s", [0, 1, -1, 0]),
    ("m/s2", [0, 1, -2, 0]),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_are_distinct_fields_and_round_trip() {
        let cal = Calibration::default();
        let values = parameter_values(&cal);
        assert_eq!(with_parameters(&cal, &values), cal);
        // Each parameter writes its own field only.
        for i in 0..PARAMETERS.len() {
            let mut v = values;
            v[i] += 1.0;
            let changed = parameter_values(&with_parameters(&cal, &v));
            for j in 0..PARAMETERS.len() {
                assert_eq!(
                    changed[j] != values[j],
                    i == j,
                    "{} vs {}",
                    PARAMETERS[i].name,
                    PARAMETERS[j].name
                );
            }
        }
        // Every unit a variable uses is defined.
        let units: Vec<&str> = UNITS.iter().map(|(u, _)| *u).collect();
        for u in INPUTS
            .iter()
            .map(|v| v.1)
            .chain(REAL_OUTPUTS.iter().map(|v| v.1))
            .chain(PARAMETERS.iter().map(|p| p.unit))
        {
            assert!(units.contains(&u), "unit {u}");
        }
    }
}
