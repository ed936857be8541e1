//! Atomic file writes: the content goes to a temporary file in the same folder, which is
//! renamed over the target only once complete. An interrupted write leaves the old file (or
//! none), never a truncated one.
use crate::IoError;
use std::io::{BufWriter, Write};
use std::path::Path;

/// Writes `bytes` to `path` atomically.
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    write_with(path, |w| w.write_all(bytes))
}

/// The permissions a result file is created with: rw for everyone, less the umask (0644 as a
/// rule), as `File::create` gives; temporary files are otherwise created private (0600),
/// which would leave every file written through a temporary unreadable to a lab's group.
pub fn ordinary_permissions() -> std::fs::Permissions {
    use std::os::unix::fs::PermissionsExt;
    std::fs::Permissions::from_mode(0o666)
}

/// Writes to `path` atomically through a buffered writer handed to `fill`.
pub fn write_with<F>(path: &Path, fill: F) -> Result<(), IoError>
where
    F: FnOnce(&mut BufWriter<&mut std::fs::File>) -> std::io::Result<()>,
{
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let tmp = tempfile::Builder::new()
        .prefix(".grainwave-")
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(|e| IoError::write(path, e))?;
    let tmp_path = tmp.path().to_path_buf();
    crate::cleanup::register(&tmp_path);
    let result = fill_and_persist(tmp, path, fill);
    crate::cleanup::unregister(&tmp_path);
    result
}

fn fill_and_persist<F>(mut tmp: tempfile::NamedTempFile, path: &Path, fill: F) -> Result<(), IoError>
where
    F: FnOnce(&mut BufWriter<&mut std::fs::File>) -> std::io::Result<()>,
{
    {
        let mut w = BufWriter::new(tmp.as_file_mut());
        fill(&mut w).map_err(|e| IoError::write(path, e))?;
        w.flush().map_err(|e| IoError::write(path, e))?;
    }
    // temporary files are created private (0600); a result file is an ordinary file
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let perms = std::fs::Permissions::from_mode(0o644);
        std::fs::set_permissions(tmp.path(), perms).map_err(|e| IoError::write(path, e))?;
    }
    tmp.persist(path).map_err(|e| IoError::write(path, e.error))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_file_and_no_temporaries() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write(&p, b"hello").unwrap();
        write(&p, b"world!").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"world!");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1);
    }

    #[test]
    fn failing_fill_leaves_old_content() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write(&p, b"old").unwrap();
        let r = write_with(&p, |w| {
            w.write_all(b"partial")?;
            Err(std::io::Error::other("interrupted"))
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
    }

    #[cfg(unix)]
    #[test]
    fn files_are_readable_by_others() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write(&p, b"x").unwrap();
        assert_eq!(std::fs::metadata(&p).unwrap().permissions().mode() & 0o777, 0o644);
    }

    #[test]
    fn unwritable_folder_names_the_path() {
        let r = write(Path::new("/nonexistent-folder-xyz/a.txt"), b"x");
        let msg = r.unwrap_err().to_string();
        assert!(msg.contains("/nonexistent-folder-xyz/a.txt"), "{msg}");
    }
}
