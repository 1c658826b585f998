//! Why a plant-variation list was refused.

/// A plant variation that cannot be applied; each names the offending key or item.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantVariationError {
    /// Not a `KEY=FACTOR` item.
    #[error("plant variation `{0}` is not KEY=FACTOR[,KEY=FACTOR...]")]
    Malformed(String),
    /// The key is not one of `VariationKey::ALL`.
    #[error("unknown plant-variation key `{key}`; known keys: {known}")]
    UnknownKey {
        /// The key as given.
        key: String,
        /// The known keys, comma-separated.
        known: String,
    },
    /// The factor is not a finite number > 0.
    #[error("plant-variation factor of `{key}` must be a finite number > 0, got `{value}`")]
    BadFactor {
        /// The key.
        key: &'static str,
        /// The factor as given.
        value: String,
    },
}
