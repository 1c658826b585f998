//! The one error of an atomic write.

use std::path::PathBuf;

/// An atomic write failed. Names the target file (not the temporary one, whose name is random).
/// Displays as `cannot write PATH` whatever the step, with the OS error as its
/// [`source`](std::error::Error::source) (so `anyhow`'s `{:#}` prints `cannot write PATH: OS
/// error`); [`WriteError::action`] says which step failed, for callers that report it.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}", path.display())]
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
