//! The writer: temporary file beside the target, then rename.

use std::io::Write;
use std::path::Path;

use crate::{Durability, WriteError};

/// Writes `bytes` to `path` atomically and durably ([`Durability::Sync`]). On error nothing is
/// left at `path` that was not there before.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomic_with(path, bytes, Durability::Sync)
}

/// Writes `bytes` to `path` atomically, flushing to the disk first if `durability` asks.
///
/// The temporary file is `.NAME.XXXXXX.tmp` in `path`'s directory (hidden and named, so a
/// leftover after a crash is harmless and recognisable). It is created with the permissions
/// `File::create` would give (`0o666` less the umask on Unix), so the result does not depend on
/// the file having been written atomically.
pub fn write_atomic_with(
    path: &Path,
    bytes: &[u8],
    durability: Durability,
) -> Result<(), WriteError> {
    let fail = |action: &'static str| {
        move |source: std::io::Error| WriteError {
            action,
            path: path.to_path_buf(),
            source,
        }
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    // Dropping the temporary file on any error below removes it.
    let mut tmp = builder.tempfile_in(dir).map_err(fail("write"))?;
    tmp.write_all(bytes).map_err(fail("write"))?;
    if durability == Durability::Sync {
        tmp.as_file().sync_all().map_err(fail("flush"))?;
    }
    tmp.persist(path)
        .map(drop)
        .map_err(|e| fail("rename into place")(e.error))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        write_atomic(&path, b"one").unwrap();
        write_atomic_with(&path, b"two", Durability::Rename).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "no temporary file is left behind");
    }

    #[test]
    fn a_missing_directory_is_an_error_naming_the_target() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("missing").join("a.txt");
        let e = write_atomic(&path, b"x").unwrap_err();
        assert_eq!(e.action, "write");
        assert_eq!(e.path, path);
        assert!(e
            .to_string()
            .starts_with(&format!("cannot write {}", path.display())));
    }

    #[test]
    fn a_directory_in_the_way_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub");
        std::fs::create_dir(&path).unwrap();
        std::fs::write(path.join("keep"), b"k").unwrap();
        let e = write_atomic(&path, b"x").unwrap_err();
        assert_eq!(e.action, "rename into place");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "only the directory is left");
    }

    #[cfg(unix)]
    #[test]
    fn permissions_are_those_of_file_create() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let plain = dir.path().join("plain");
        std::fs::write(&plain, b"x").unwrap();
        let atomic = dir.path().join("atomic");
        write_atomic(&atomic, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode();
        assert_eq!(mode(&atomic), mode(&plain));
    }
}
