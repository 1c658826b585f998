//! `steerfeel-fmu`: the steerfeel controller as an FMI 2.0 Co-Simulation FMU, model identifier
//! `steerfeel_controller`.
//!
//! The crate's shared library (`libsteerfeel_controller.so`) is the FMU's binary: it exports every
//! common and Co-Simulation function of FMI 2.0 ([`fmi2`]). [`export::build_fmu`] packs it with
//! `modelDescription.xml` ([`model_description`]) and the baked calibration
//! ([`resources::FmuResources`]) into a `.fmu`; `steerfeel export fmu` calls it. See docs/fmu.md.

pub mod export;
pub mod fmi2;
pub mod model_description;
pub mod resources;
pub mod variables;
