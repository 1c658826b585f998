//! The crate's one error type: what can go wrong while building a tracker (never while stepping it).

use thiserror::Error;

/// Errors from building an [`MpcTracker`](crate::MpcTracker) or validating its inputs.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum MpcError {
    /// A field of [`MpcConfig`](crate::MpcConfig) is out of range.
    #[error("invalid MPC config field `{field}`: {reason}")]
    InvalidConfig {
        /// The field's name as spelled in the config.
        field: &'static str,
        /// What the field must satisfy.
        reason: &'static str,
    },
    /// A field of [`SteeringModel`](crate::SteeringModel) is out of range.
    #[error("invalid steering model field `{field}`: {reason}")]
    InvalidModel {
        /// The field's name as spelled in the model.
        field: &'static str,
        /// What the field must satisfy.
        reason: &'static str,
    },
    /// A vehicle parameter of the [`SteeringModel`](crate::SteeringModel) is out of range.
    #[error("invalid steering model: {0}")]
    InvalidVehicle(#[from] steerfeel_core::CalibrationError),
    /// The condensed QP could not be built for some speed bin (a singular Hessian or a
    /// non-finite prediction matrix, from extreme parameters).
    #[error("cannot build the MPC's QP at {speed_mps} m/s: {reason}")]
    Condensation {
        /// The speed bin's centre (m/s).
        speed_mps: f64,
        /// What failed.
        reason: &'static str,
    },
    /// clarabel refused the problem at setup.
    #[error("clarabel rejected the QP at setup: {reason}")]
    SolverSetup {
        /// clarabel's complaint, summarized.
        reason: &'static str,
    },
}
