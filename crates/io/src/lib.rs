//! Output files that never appear half-written.
//!
//! [`write_atomic`] writes the bytes to a hidden temporary file in the target's directory and
//! renames it over the target (`tempfile::TempPath::persist`). A rename within a
//! directory is atomic on POSIX file systems, so the target is either its old content or the new
//! one, never a prefix of it; on error the temporary file is removed.

mod durability;
mod error;
mod write;

pub use durability::Durability;
pub use error::WriteError;
pub use write::{write_atomic, write_atomic_with};
