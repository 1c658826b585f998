//! Column EPS mechanics: parameters and the friction element here, the equations in
//! [`crate::plant`].

pub mod friction;
pub mod params;

pub use friction::{FrictionModel, FrictionParams};
pub use params::EpsParams;
