//! Whether a write waits for the disk.

/// Whether [`crate::write_atomic_with`] flushes the file to the disk (`fsync`) before the rename.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Durability {
    /// Rename only: safe against the process being killed, not against power loss.
    Rename,
    /// `fsync`, then rename: also survives power loss. The default.
    #[default]
    Sync,
}
