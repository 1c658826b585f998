//! `steerfeel-core`: the real-time controller that runs on the EPS ECU at 1 kHz.
//!
//! `#![no_std]`, no allocation. One `step(&config, &mut state, &input) -> output` per millisecond.
//! The personalized steering-feel controller of Guan et al. (Sensors 2025, §3): intended torque and
//! feel maps ([`hysteresis`], [`feel_map`], [`intensity`]), the vehicle-motion loop
//! ([`vehicle_loop`]), return-to-center ([`return_to_center`]) and the steering-position loop
//! ([`position_loop`]), then the pure output [`limiter`]. [`tuning`] holds the off-line frequency-
//! domain analysis and gain design. See the crate README for presets, the intensity definition and
//! the signals.
#![no_std]

#[cfg(test)]
extern crate std;

pub mod calibration;
pub mod config;
pub mod controller;
pub mod error;
pub mod estimate;
pub mod fault;
pub mod feel_map;
pub mod filters;
pub mod grip_limit;
pub mod hysteresis;
pub mod input;
pub mod intensity;
pub mod lateral_observer;
pub mod limiter;
pub mod output;
pub mod position_loop;
pub mod recognizer;
pub mod return_to_center;
pub mod schedule;
pub mod single_track;
pub mod style;
pub mod table;
pub mod tuning;
mod validate;
pub mod vehicle;
pub mod vehicle_loop;

pub use calibration::Calibration;
pub use config::ControllerConfig;
pub use controller::{step, step_with_tracker, ControllerState, Status, StepInput, StepOutput};
pub use error::{CalibrationError, FieldPath};
pub use fault::{FaultKind, InputFault, InputField};
pub use position_loop::{PositionTracker, TrackerInput, TrackerOutput};
pub use single_track::{SingleTrack, GRAVITY_MPS2};
pub use style::Style;
pub use vehicle::VehicleParameters;
