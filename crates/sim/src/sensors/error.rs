//! Why a sensor configuration is refused.

/// A sensor configuration field that is not a finite value in its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SensorConfigError {
    /// A resolution, noise level or delay is negative or not finite.
    #[error("sensor field `{field}` must be finite and >= 0, got {value}")]
    Negative {
        /// The field, as `signal.field`.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A bias is not finite.
    #[error("sensor field `{field}` must be finite, got {value}")]
    NotFinite {
        /// The field, as `signal.field`.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A bus period is zero.
    #[error("sensor field `{field}` must be at least 1 ms, got 0")]
    ZeroPeriod {
        /// The field, as `signal.field`.
        field: &'static str,
    },
}
