//! The vehicle: parameters and presets, tires, and the single-track body dynamics.

pub mod body;
pub mod combined_slip;
pub mod params;
pub mod tire;
pub mod tire_force_model;

pub use body::{BodyState, RoadSurface};
pub use combined_slip::CombinedSlip;
pub use params::{
    default_relaxation_length_m, VehicleError, VehicleParams, GRAVITY_MPS2,
    PUBLISHED_RELAXATION_LENGTH_M,
};
pub use tire_force_model::{TireForceModel, UnknownTireForceModel};
