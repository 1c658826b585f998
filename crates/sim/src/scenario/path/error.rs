//! Why a path could not be built.

use thiserror::Error;

/// Why a path could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PathError {
    /// A number was NaN or infinite.
    #[error("path: `{0}` is not finite")]
    NonFinite(&'static str),
    /// A length or spacing was zero or negative.
    #[error("path: `{0}` must be positive")]
    NonPositive(&'static str),
    /// Fewer than two distinct points.
    #[error("path: needs at least two distinct points")]
    TooFewPoints,
}
