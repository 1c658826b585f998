//! The vehicle: parameters and presets, tires, and the single-track body dynamics.

pub mod body;
pub mod params;
pub mod tire;

pub use body::{BodyState, RoadSurface};
pub use params::{
    VehicleError, VehicleParams, DEFAULT_RELAXATION_LENGTH_M, GRAVITY_MPS2,
    PUBLISHED_RELAXATION_LENGTH_M,
};
