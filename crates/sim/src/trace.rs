//! One logged sample of a closed-loop run, and the trace of a whole run.

/// One logged row. The CSV writer turns each field into a column named like the field.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sample {
    /// Simulation time.
    pub time_s: f64,
    /// Longitudinal speed.
    pub speed_mps: f64,
    /// Steering-wheel angle, positive left.
    pub steering_wheel_angle_rad: f64,
    /// Steering-wheel rate.
    pub steering_wheel_rate_radps: f64,
    /// Torsion-bar torque, the measured steering-wheel torque, positive left.
    pub torsion_bar_torque_nm: f64,
    /// Torque the driver's hands apply to the rim.
    pub hand_torque_nm: f64,
    /// Assist torque at the column (motor torque times worm ratio), as achieved.
    pub assist_torque_nm: f64,
    /// Lateral acceleration at the CG, positive left.
    pub lateral_accel_mps2: f64,
    /// Yaw rate, positive left.
    pub yaw_rate_radps: f64,
    /// Mean front road-wheel angle.
    pub road_wheel_angle_rad: f64,
    /// World X of the CG.
    pub x_m: f64,
    /// World Y of the CG.
    pub y_m: f64,
    /// Heading.
    pub yaw_rad: f64,
    /// Longitudinal acceleration of the CG in the body frame, from the forces on the body
    /// (positive forward; braking is negative).
    pub longitudinal_accel_mps2: f64,
    /// Personalized controller: target steering motion intensity (NaN for other controllers).
    pub target_intensity_mps2: f64,
    /// Personalized controller: actual steering motion intensity (NaN for other controllers).
    pub intensity_mps2: f64,
    /// Personalized controller: intended torque (NaN for other controllers).
    pub intended_torque_nm: f64,
    /// Personalized controller: target steering-wheel angle (NaN for other controllers).
    pub target_steering_wheel_angle_rad: f64,
    /// What the controller was given as `torsion_bar_torque_nm` in the step that ended here (NaN at t = 0).
    pub ecu_torsion_bar_torque_nm: f64,
    /// What the controller was given as `steering_wheel_angle_rad` (NaN at t = 0).
    pub ecu_steering_wheel_angle_rad: f64,
    /// What the controller was given as `steering_wheel_rate_radps` (NaN at t = 0).
    pub ecu_steering_wheel_rate_radps: f64,
    /// What the controller was given as `column_angle_rad`, the motor position sensor's column
    /// angle (NaN at t = 0).
    pub ecu_column_angle_rad: f64,
    /// What the controller was given as `speed_mps` (NaN at t = 0).
    pub ecu_speed_mps: f64,
    /// What the controller was given as `lateral_accel_mps2` (NaN at t = 0).
    pub ecu_lateral_accel_mps2: f64,
    /// What the controller was given as `yaw_rate_radps` (NaN at t = 0).
    pub ecu_yaw_rate_radps: f64,
    /// The controller's assist command in that step, before the motor lag and saturation that
    /// make `assist_torque_nm` (NaN at t = 0).
    pub assist_command_nm: f64,
}

/// A whole run, at the logging rate.
pub type Trace = Vec<Sample>;

/// The ECU columns every CSV ends with: the controller's inputs as it was given them, and its
/// command.
const ECU_COLUMNS: [&str; 8] = [
    "ecu_torsion_bar_torque_nm",
    "ecu_steering_wheel_angle_rad",
    "ecu_steering_wheel_rate_radps",
    "ecu_column_angle_rad",
    "ecu_speed_mps",
    "ecu_lateral_accel_mps2",
    "ecu_yaw_rate_radps",
    "assist_command_nm",
];

/// Which columns a CSV of a trace carries (the ECU columns always come last).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CsvColumns {
    /// The plant and driver columns only (conventional controllers).
    Plant,
    /// Plus the personalized controller's feel signals.
    WithFeelSignals,
}

const PLANT_COLUMNS: [&str; 14] = [
    "time_s",
    "speed_mps",
    "steering_wheel_angle_rad",
    "steering_wheel_rate_radps",
    "torsion_bar_torque_nm",
    "hand_torque_nm",
    "assist_torque_nm",
    "lateral_accel_mps2",
    "yaw_rate_radps",
    "road_wheel_angle_rad",
    "x_m",
    "y_m",
    "yaw_rad",
    "longitudinal_accel_mps2",
];
const FEEL_COLUMNS: [&str; 4] = [
    "target_intensity_mps2",
    "intensity_mps2",
    "intended_torque_nm",
    "target_steering_wheel_angle_rad",
];

impl Sample {
    fn plant_values(&self) -> [f64; 14] {
        [
            self.time_s,
            self.speed_mps,
            self.steering_wheel_angle_rad,
            self.steering_wheel_rate_radps,
            self.torsion_bar_torque_nm,
            self.hand_torque_nm,
            self.assist_torque_nm,
            self.lateral_accel_mps2,
            self.yaw_rate_radps,
            self.road_wheel_angle_rad,
            self.x_m,
            self.y_m,
            self.yaw_rad,
            self.longitudinal_accel_mps2,
        ]
    }

    fn feel_values(&self) -> [f64; 4] {
        [
            self.target_intensity_mps2,
            self.intensity_mps2,
            self.intended_torque_nm,
            self.target_steering_wheel_angle_rad,
        ]
    }

    fn ecu_values(&self) -> [f64; 8] {
        [
            self.ecu_torsion_bar_torque_nm,
            self.ecu_steering_wheel_angle_rad,
            self.ecu_steering_wheel_rate_radps,
            self.ecu_column_angle_rad,
            self.ecu_speed_mps,
            self.ecu_lateral_accel_mps2,
            self.ecu_yaw_rate_radps,
            self.assist_command_nm,
        ]
    }
}

/// Renders a trace as CSV text: one header row, `time_s` first, the plant and feel columns with
/// six decimals, then the ECU columns with full round-trip precision (shortest `f64` text that
/// parses back to the same bits), so a 1 kHz log replays the controller exactly. Deterministic.
pub fn trace_to_csv(trace: &[Sample], columns: CsvColumns) -> String {
    use std::fmt::Write;
    let mut header: Vec<&str> = PLANT_COLUMNS.to_vec();
    if columns == CsvColumns::WithFeelSignals {
        header.extend(FEEL_COLUMNS);
    }
    header.extend(ECU_COLUMNS);
    let mut out = String::with_capacity(trace.len() * 300 + 512);
    out.push_str(&header.join(","));
    out.push('\n');
    for row in trace {
        let mut first = true;
        let feel = row.feel_values();
        let extra: &[f64] = if columns == CsvColumns::WithFeelSignals {
            &feel
        } else {
            &[]
        };
        for v in row.plant_values().iter().chain(extra) {
            if !first {
                out.push(',');
            }
            first = false;
            // Writing to a String cannot fail.
            let _ = write!(out, "{v:.6}");
        }
        for v in row.ecu_values() {
            let _ = write!(out, ",{v}");
        }
        out.push('\n');
    }
    out
}

/// The online recognizer's view of a trace: the seven signals it watches, sample by sample, as
/// the ECU measured them (the `ecu_` fields: noise, resolution, bias, bus rate and latency; with
/// ideal sensors they equal the state), which is what the recognizer on an ECU reads.
pub fn recognizer_inputs(trace: &[Sample]) -> Vec<steerfeel_core::recognizer::RecognizerInput> {
    trace
        .iter()
        .map(|s| steerfeel_core::recognizer::RecognizerInput {
            time_s: s.time_s,
            speed_mps: s.ecu_speed_mps,
            steering_wheel_angle_rad: s.ecu_steering_wheel_angle_rad,
            steering_wheel_rate_radps: s.ecu_steering_wheel_rate_radps,
            torsion_bar_torque_nm: s.ecu_torsion_bar_torque_nm,
            lateral_accel_mps2: s.ecu_lateral_accel_mps2,
            yaw_rate_radps: s.ecu_yaw_rate_radps,
        })
        .collect()
}
