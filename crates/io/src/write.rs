//! The writer: temporary file beside the target, then rename.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::Path;

use tempfile::TempPath;

use crate::{Durability, WriteError};

/// Writes `bytes` to `path` atomically and durably ([`Durability::Sync`]). On error nothing is
/// left at `path` that was not there before.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomic_with(path, bytes, Durability::Sync)
}

/// Writes `bytes` to `path` atomically, flushing to the disk first if `durability` asks.
///
/// The temporary file is `.NAME.PID.N.tmp` in `path`'s directory (hidden and named, so a
/// leftover after a crash is harmless and recognisable), created with `create_new` and the
/// permissions `File::create` gives, then renamed over `path` by [`tempfile::TempPath::persist`];
/// on any error the [`tempfile::TempPath`] removes it. The file is created here rather than by
/// `tempfile::Builder` so that an error carries the OS message alone, as `File::create`'s would.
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
    let (mut file, tmp) = create_beside(dir, &name).map_err(fail("write"))?;
    file.write_all(bytes).map_err(fail("write"))?;
    if durability == Durability::Sync {
        file.sync_all().map_err(fail("flush"))?;
    }
    // Closed before the rename, which some platforms refuse on an open file.
    drop(file);
    tmp.persist(path)
        .map_err(|e| fail("rename into place")(e.error))
}

/// Creates a new, unique hidden file in `dir`, owned by the returned [`TempPath`] until
/// persisted.
fn create_beside(dir: &Path, name: &str) -> std::io::Result<(File, TempPath)> {
    let pid = std::process::id();
    let mut n = 0u32;
    loop {
        let candidate = dir.join(format!(".{name}.{pid}.{n}.tmp"));
        match OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&candidate)
        {
            // Owned only once created, so a name taken by someone else is never removed.
            Ok(file) => {
                return match TempPath::try_from_path(&candidate) {
                    Ok(tmp) => Ok((file, tmp)),
                    Err(e) => {
                        let _ = std::fs::remove_file(&candidate);
                        Err(e)
                    }
                }
            }
            // Another thread of this process is writing the same target: take the next name.
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && n < 1000 => n += 1,
            Err(e) => return Err(e),
        }
    }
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
        assert_eq!(e.to_string(), format!("cannot write {}", path.display()));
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
