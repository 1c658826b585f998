//! What the ECU measures, as opposed to what the plant is: torque-sensor noise and resolution,
//! steering-angle and rate resolution, and the chassis signals (speed, yaw rate, lateral
//! acceleration) with their quantization, noise, bias, bus rate and transport delay. Figures and
//! sources: `docs/plant.md#sensors-sensors`.
//!
//! [`SensorConfig`] is the configuration, [`SensorModel`] the running state; in
//! [`SensorMode::Ideal`] the model passes the plant's state through exactly.

pub mod bus_signal;
pub mod config;
pub mod error;
pub mod mode;
pub mod model;
pub mod quantize;

pub use bus_signal::BusSignal;
pub use config::{AngleSensorConfig, ChassisSignalConfig, SensorConfig, TorqueSensorConfig};
pub use error::SensorConfigError;
pub use mode::SensorMode;
pub use model::SensorModel;
pub use quantize::quantize;
