//! What an interrupted command must not leave behind: the staging folders of run folders
//! being written ([`crate::outdir::OutDir`]) and the temporary files of atomic writes
//! ([`crate::atomic`]). Each registers itself while it exists; the CLI's Ctrl-C handler
//! calls [`remove_all`] before it exits, so an interrupted command leaves no partial
//! folder and no temporary file.
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// Paths to remove on interruption.
#[derive(Debug, Default)]
struct Registry(Mutex<Vec<PathBuf>>);

impl Registry {
    const fn new() -> Self {
        Registry(Mutex::new(Vec::new()))
    }

    fn paths(&self) -> MutexGuard<'_, Vec<PathBuf>> {
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn register(&self, path: &Path) {
        self.paths().push(path.to_path_buf());
    }

    fn unregister(&self, path: &Path) {
        let mut p = self.paths();
        if let Some(i) = p.iter().rposition(|q| q == path) {
            p.swap_remove(i);
        }
    }

    fn remove_all(&self) -> Vec<PathBuf> {
        let paths = std::mem::take(&mut *self.paths());
        paths
            .into_iter()
            .filter(|p| match std::fs::symlink_metadata(p) {
                Ok(m) if m.is_dir() => std::fs::remove_dir_all(p).is_ok(),
                Ok(_) => std::fs::remove_file(p).is_ok(),
                Err(_) => false,
            })
            .collect()
    }
}

static PENDING: Registry = Registry::new();

/// Marks `path` (a file or a folder) for removal if the process is interrupted.
pub(crate) fn register(path: &Path) {
    PENDING.register(path);
}

/// `path` was completed (renamed into place) or removed: forget it.
pub(crate) fn unregister(path: &Path) {
    PENDING.unregister(path);
}

/// Removes every registered file and folder and returns those that existed. Called on
/// interruption (Ctrl-C, SIGTERM), from the handler's thread, just before the process exits.
pub fn remove_all() -> Vec<PathBuf> {
    PENDING.remove_all()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remove_all_removes_registered_files_and_folders_only() {
        let reg = Registry::new();
        let root = tempfile::tempdir().unwrap();
        let (f, d, keep) = (
            root.path().join("f.tmp"),
            root.path().join("d"),
            root.path().join("k"),
        );
        std::fs::write(&f, "x").unwrap();
        std::fs::create_dir_all(d.join("sub")).unwrap();
        std::fs::write(&keep, "x").unwrap();
        reg.register(&f);
        reg.register(&d);
        reg.register(&keep);
        reg.unregister(&keep);
        let removed = reg.remove_all();
        assert_eq!(removed.len(), 2, "{removed:?}");
        assert!(!f.exists() && !d.exists() && keep.exists());
        assert!(reg.remove_all().is_empty());
    }
}
