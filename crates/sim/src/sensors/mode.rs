//! Whether the ECU sees measured signals or the plant's exact state.

/// How the ECU's inputs are made from the plant's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SensorMode {
    /// Measured: noise, resolution, bias, bus rate and latency as configured.
    Realistic,
    /// The plant's exact state, every millisecond (the simulator before the sensor model).
    Ideal,
}

impl Default for SensorMode {
    /// The default plant fidelity's ([`crate::fidelity::PlantFidelity`]).
    fn default() -> Self {
        crate::fidelity::PlantFidelity::default().sensor_mode()
    }
}

impl SensorMode {
    /// The name used on the command line and in logs.
    pub fn name(self) -> &'static str {
        match self {
            SensorMode::Realistic => "realistic",
            SensorMode::Ideal => "ideal",
        }
    }
}
