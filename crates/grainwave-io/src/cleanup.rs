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
                Ok(m) if m.is_dir() => remove_folder(p),
                Ok(_) => std::fs::remove_file(p).is_ok(),
                Err(_) => false,
            })
            .collect()
    }
}

/// Removes a folder that another thread of the process may still be writing into (a run
/// streaming frames into its staging folder when Ctrl-C arrives): renamed first, so that
/// files created by path afterwards fail instead of refilling it, then removed, retried
/// while a write that had already started lands.
fn remove_folder(path: &Path) -> bool {
    let mut doomed = path.as_os_str().to_owned();
    doomed.push(".removing");
    let doomed = PathBuf::from(doomed);
    let target = if std::fs::rename(path, &doomed).is_ok() {
        doomed
    } else {
        path.to_path_buf()
    };
    for _ in 0..50 {
        if std::fs::remove_dir_all(&target).is_ok() || !target.exists() {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    false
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

    #[test]
    fn a_folder_another_thread_is_writing_into_is_removed_whole() {
        use std::sync::Arc;
        use std::sync::atomic::{AtomicBool, Ordering};
        let reg = Registry::new();
        let root = tempfile::tempdir().unwrap();
        let d = root.path().join(".run.partial-1");
        std::fs::create_dir(&d).unwrap();
        let stop = Arc::new(AtomicBool::new(false));
        let (d2, stop2) = (d.clone(), stop.clone());
        // a run streaming frames into its staging folder when Ctrl-C arrives
        let writer = std::thread::spawn(move || {
            let mut i = 0u64;
            while !stop2.load(Ordering::Relaxed) {
                let _ = std::fs::write(d2.join(format!("frame_{i:06}.vtp")), [0u8; 512]);
                i += 1;
            }
        });
        std::thread::sleep(std::time::Duration::from_millis(30));
        reg.register(&d);
        let removed = reg.remove_all();
        stop.store(true, Ordering::Relaxed);
        writer.join().unwrap();
        assert_eq!(removed, vec![d.clone()]);
        let left: Vec<_> = std::fs::read_dir(root.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert!(left.is_empty(), "{left:?}");
    }
}
