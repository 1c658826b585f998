//! The one error of an atomic write.

use std::path::PathBuf;

/// An atomic write failed. Names the target file (not the temporary one, whose name is random).
#[derive(Debug, thiserror::Error)]
#[error("cannot {action} {path}: {source}")]
pub struct WriteError {
    /// What failed: `"write"` (creating or filling the temporary file), `"flush"` (`fsync`) or
    /// `"rename into place"`.
    pub action: &'static str,
    /// The target file.
    pub path: PathBuf,
    /// The OS error.
    #[source]
    pub source: std::io::Error,
}
