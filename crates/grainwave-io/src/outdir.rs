//! Run folders that appear whole.
//!
//! Files are written into a hidden staging folder beside the target; [`OutDir::commit`]
//! renames it into place (replacing an old folder only when overwriting was asked for).
//! [`OutDir::fail`] writes `failure.txt` instead of a summary and moves the folder into
//! place, so a failed run is never mistaken for a finished one. A folder dropped without
//! either (an error on the way, or Ctrl-C through [`crate::cleanup`]) is removed.
//!
//! `--overwrite` replaces only what grainwave wrote: a folder holding `summary.json` or
//! `failure.txt` at its top, or an empty folder; never a file or another folder.
use crate::IoError;
use std::path::{Path, PathBuf};

/// A run folder being written.
#[derive(Debug)]
pub struct OutDir {
    target: PathBuf,
    staging: PathBuf,
    overwrite: bool,
    /// moved into place (committed or failed)
    placed: bool,
}

/// Why `target` may not be replaced by `--overwrite`, if it may not: it is a file, or a
/// folder without `summary.json` or `failure.txt` (not a folder grainwave wrote).
pub fn not_replaceable(target: &Path) -> Option<String> {
    let meta = std::fs::symlink_metadata(target).ok()?;
    if !meta.is_dir() {
        return Some("it is a file, not a folder grainwave wrote".to_string());
    }
    let ours = ["summary.json", "failure.txt"]
        .iter()
        .any(|f| target.join(f).is_file());
    let empty = std::fs::read_dir(target).is_ok_and(|mut d| d.next().is_none());
    (!ours && !empty)
        .then(|| "it is a folder without summary.json or failure.txt, so not one grainwave wrote".to_string())
}

impl OutDir {
    /// Starts a run folder at `target`. Fails if `target` exists and `overwrite` is false,
    /// or if the parent folder cannot be written.
    pub fn create(target: &Path, overwrite: bool) -> Result<Self, IoError> {
        if std::fs::symlink_metadata(target).is_ok() {
            if !overwrite {
                return Err(IoError::Exists {
                    path: target.to_path_buf(),
                });
            }
            if let Some(why) = not_replaceable(target) {
                return Err(IoError::NotReplaceable {
                    path: target.to_path_buf(),
                    why,
                });
            }
        }
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(|e| IoError::write(&parent, e))?;
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_else(|| "out".to_string());
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            std::fs::remove_dir_all(&staging).map_err(|e| IoError::write(&staging, e))?;
        }
        std::fs::create_dir(&staging).map_err(|e| IoError::write(&staging, e))?;
        crate::cleanup::register(&staging);
        Ok(OutDir {
            target: target.to_path_buf(),
            staging,
            overwrite,
            placed: false,
        })
    }

    /// The folder to write into now (the staging folder).
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// A file inside the folder being written.
    pub fn file(&self, name: &str) -> PathBuf {
        self.staging.join(name)
    }

    /// Where the folder will be once committed.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Moves the finished folder into place and returns its final path.
    pub fn commit(self) -> Result<PathBuf, IoError> {
        self.move_into_place()
    }

    /// Writes `failure.txt` with `message`, moves the folder into place and returns its path.
    pub fn fail(self, message: &str) -> Result<PathBuf, IoError> {
        let summary = self.file("summary.json");
        if summary.exists() {
            std::fs::remove_file(&summary).map_err(|e| IoError::write(&summary, e))?;
        }
        crate::atomic::write(&self.file("failure.txt"), format!("{message}\n").as_bytes())?;
        self.move_into_place()
    }

    fn move_into_place(mut self) -> Result<PathBuf, IoError> {
        if std::fs::symlink_metadata(&self.target).is_ok() {
            if !self.overwrite {
                return Err(IoError::Exists {
                    path: self.target.clone(),
                });
            }
            // checked again: the target may have appeared while the command ran
            if let Some(why) = not_replaceable(&self.target) {
                return Err(IoError::NotReplaceable {
                    path: self.target.clone(),
                    why,
                });
            }
            std::fs::remove_dir_all(&self.target).map_err(|e| IoError::write(&self.target, e))?;
        }
        std::fs::rename(&self.staging, &self.target).map_err(|e| IoError::write(&self.target, e))?;
        self.placed = true;
        crate::cleanup::unregister(&self.staging);
        Ok(self.target.clone())
    }
}

impl Drop for OutDir {
    /// A folder neither committed nor failed (an error returned on the way) is removed.
    fn drop(&mut self) {
        if !self.placed {
            let _ = std::fs::remove_dir_all(&self.staging);
            crate::cleanup::unregister(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commit_moves_into_place_and_refuses_existing() {
        let root = tempfile::tempdir().unwrap();
        let t = root.path().join("run");
        let d = OutDir::create(&t, false).unwrap();
        std::fs::write(d.file("summary.json"), "{}").unwrap();
        assert!(!t.exists());
        d.commit().unwrap();
        assert!(t.join("summary.json").exists());
        assert!(matches!(OutDir::create(&t, false), Err(IoError::Exists { .. })));
        let d = OutDir::create(&t, true).unwrap();
        std::fs::write(d.file("other.txt"), "x").unwrap();
        d.commit().unwrap();
        assert!(t.join("other.txt").exists());
        assert!(!t.join("summary.json").exists());
    }

    #[test]
    fn overwrite_replaces_only_folders_grainwave_wrote() {
        let root = tempfile::tempdir().unwrap();
        let file = root.path().join("notes.txt");
        std::fs::write(&file, "a user's file").unwrap();
        let e = OutDir::create(&file, true).unwrap_err();
        assert!(matches!(e, IoError::NotReplaceable { .. }), "{e}");
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "a user's file");
        let theirs = root.path().join("photos");
        std::fs::create_dir(&theirs).unwrap();
        std::fs::write(theirs.join("a.png"), "x").unwrap();
        assert!(matches!(
            OutDir::create(&theirs, true),
            Err(IoError::NotReplaceable { .. })
        ));
        assert!(theirs.join("a.png").exists());
        // an empty folder, and a folder with a summary, are replaced
        let empty = root.path().join("empty");
        std::fs::create_dir(&empty).unwrap();
        OutDir::create(&empty, true).unwrap().commit().unwrap();
        let ours = root.path().join("ours");
        std::fs::create_dir(&ours).unwrap();
        std::fs::write(ours.join("summary.json"), "{}").unwrap();
        std::fs::write(ours.join("old.csv"), "x").unwrap();
        OutDir::create(&ours, true).unwrap().commit().unwrap();
        assert!(!ours.join("old.csv").exists());
        // no staging folder is left anywhere
        let left: Vec<_> = std::fs::read_dir(root.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .filter(|n| n.contains("partial"))
            .collect();
        assert!(left.is_empty(), "{left:?}");
    }

    #[test]
    fn a_dropped_folder_leaves_nothing() {
        let root = tempfile::tempdir().unwrap();
        let d = OutDir::create(&root.path().join("run"), false).unwrap();
        std::fs::write(d.file("half.csv"), "x").unwrap();
        let staging = d.path().to_path_buf();
        drop(d);
        assert!(!staging.exists());
        assert_eq!(std::fs::read_dir(root.path()).unwrap().count(), 0);
    }

    #[test]
    fn fail_writes_failure_and_no_summary() {
        let root = tempfile::tempdir().unwrap();
        let t = root.path().join("run");
        let d = OutDir::create(&t, false).unwrap();
        std::fs::write(d.file("summary.json"), "{}").unwrap();
        d.fail("unstable at step 12").unwrap();
        assert!(!t.join("summary.json").exists());
        let msg = std::fs::read_to_string(t.join("failure.txt")).unwrap();
        assert!(msg.contains("step 12"));
    }
}
