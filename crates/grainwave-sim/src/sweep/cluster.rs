//! Sweeps on a cluster: a folder that a Slurm job array (or anything else) fills one
//! variant at a time, and that [`collect`] turns into the files of a local sweep.
//!
//! ```text
//! DIR/manifest.json        the variants, each with its resolved scenario (manifest)
//! DIR/sweep.sbatch         the job-array script (slurm)
//! DIR/jobs.json            the array jobs submitted
//! DIR/runs/KKKK/           variant K's outputs, placed whole (summary.json or failure.txt)
//! DIR/tasks/KKKK.json      who started variant K (job, host, pid)
//! DIR/checkpoints/KKKK.npz the checkpoint of an unfinished 2-D/3-D variant
//! DIR/logs/J_K.out         the tasks' console output
//! DIR/sweep.csv, plots, summary.json   written by collect
//! ```
//!
//! [`prepare`] writes the folder (or checks that it holds the same sweep), [`submit`] sends
//! the array to Slurm (only the variants not done), [`task::run_variant`] runs one
//! variant, [`status::status`] tells each variant's state.
pub mod manifest;
pub mod slurm;
pub mod status;
pub mod task;

pub use manifest::{Manifest, PlotRecord};
pub use slurm::SlurmOptions;
pub use status::{Collected, State, VariantStatus, collect, status};
pub use task::{Outcome, run_variant};

use crate::RunError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Variant folders.
pub const RUNS_DIR: &str = "runs";
/// Task records.
pub const TASKS_DIR: &str = "tasks";
/// Checkpoints of unfinished variants.
pub const CHECKPOINTS_DIR: &str = "checkpoints";
/// The tasks' console output.
pub const LOGS_DIR: &str = "logs";
/// The submitted jobs.
pub const JOBS_FILE: &str = "jobs.json";

/// Variant `k`'s folder and file stem: `0007`.
pub fn variant_name(k: usize) -> String {
    format!("{k:04}")
}

/// One `sbatch` submission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Job {
    /// the array job id
    pub job_id: String,
    /// the `--array` value
    pub array: String,
    /// when [s since 1970]
    pub submitted_unix_s: u64,
}

/// The jobs in `DIR/jobs.json` (none when it is absent).
pub fn read_jobs(dir: &Path) -> Result<Vec<Job>, RunError> {
    let path = dir.join(JOBS_FILE);
    match std::fs::read_to_string(&path) {
        Ok(t) => serde_json::from_str(&t).map_err(|e| RunError::Sweep {
            path,
            message: format!("not a list of jobs: {e}"),
            help: "grainwave writes jobs.json when it submits; remove it if it was edited, and `sweep status` asks squeue again".into(),
        }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Vec::new()),
        Err(e) => Err(grainwave_io::IoError::read(&path, e).into()),
    }
}

fn bad(path: &Path, message: String, help: &str) -> RunError {
    RunError::Sweep {
        path: path.to_path_buf(),
        message,
        help: help.to_string(),
    }
}

/// What [`prepare`] found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Prepared {
    /// a new sweep folder
    New,
    /// the folder held this sweep already: results kept, settings (script, plot) rewritten
    Existing,
}

/// Writes the sweep folder `dir` for `manifest`: the manifest, the job-array script and the
/// sub-folders. A folder that holds the same sweep keeps its results; one that holds another
/// sweep (or anything else) is refused unless `overwrite` (which replaces only a sweep
/// folder). Returns the absolute folder.
pub fn prepare(
    dir: &Path,
    manifest: &Manifest,
    slurm_opts: &SlurmOptions,
    overwrite: bool,
) -> Result<(PathBuf, Prepared), RunError> {
    let mut kind = Prepared::New;
    if std::fs::symlink_metadata(dir).is_ok() {
        let is_sweep = dir.join(manifest::MANIFEST_FILE).is_file();
        let empty = std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_none());
        if !dir.is_dir() || (!is_sweep && !empty) {
            return Err(bad(
                dir,
                "exists and is not a sweep folder (no manifest.json)".into(),
                "choose another --out",
            ));
        }
        if is_sweep {
            let old = Manifest::read(dir)?;
            let why = old.differs_from(manifest).or_else(|| {
                old.variants
                    .iter()
                    .zip(&manifest.variants)
                    .find(|(a, b)| a.resolved.is_some() && b.resolved.is_some() && a.resolved != b.resolved)
                    .map(|(a, _)| {
                        format!(
                            "variant {} resolves differently now (another grainwave version?)",
                            a.index
                        )
                    })
            });
            match (why, overwrite) {
                (Some(_), true) => {
                    std::fs::remove_dir_all(dir).map_err(|e| grainwave_io::IoError::write(dir, e))?;
                }
                (Some(why), false) => {
                    return Err(bad(
                        dir,
                        format!("holds a different sweep: {why}"),
                        "give this sweep its own --out folder (or --overwrite to replace that sweep and its results)",
                    ));
                }
                (None, true) => {
                    std::fs::remove_dir_all(dir).map_err(|e| grainwave_io::IoError::write(dir, e))?;
                }
                (None, false) => kind = Prepared::Existing,
            }
        }
    }
    for sub in ["", RUNS_DIR, TASKS_DIR, CHECKPOINTS_DIR, LOGS_DIR] {
        let d = dir.join(sub);
        std::fs::create_dir_all(&d).map_err(|e| grainwave_io::IoError::write(&d, e))?;
    }
    let abs = std::fs::canonicalize(dir).map_err(|e| grainwave_io::IoError::read(dir, e))?;
    let mut kept = manifest.clone();
    if kind == Prepared::Existing {
        // a variant that failed to resolve and resolves now keeps the manifest's record
        // consistent with the folder: keep the first manifest's variants
        kept.variants = Manifest::read(&abs)?.variants;
    }
    kept.write(&abs)?;
    let name = Path::new(&manifest.scenario.path)
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "sweep".into());
    let script = slurm::script(&abs, &name, manifest.variants.len(), slurm_opts);
    let script_path = abs.join(slurm::SCRIPT_FILE);
    grainwave_io::atomic::write(&script_path, script.as_bytes())?;
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&script_path, std::fs::Permissions::from_mode(0o755));
    }
    Ok((abs, kind))
}

/// What [`submit`] did.
#[derive(Debug, Clone, PartialEq)]
pub enum Submitted {
    /// a job array was submitted
    Job {
        /// the job id sbatch printed
        job_id: String,
        /// the variants it holds
        variants: Vec<usize>,
    },
    /// nothing to send: every variant is done, running or queued
    Nothing,
    /// the sweep was submitted before and `resubmit_failed` was not asked for
    AlreadySubmitted {
        /// the jobs submitted before
        jobs: Vec<String>,
    },
}

/// Submits the variants of `dir` that are not done: all of them the first time; later only
/// with `resubmit_failed`, and then the failed, interrupted and missing ones (not those
/// running or queued).
pub fn submit(dir: &Path, resubmit_failed: bool, max_parallel: Option<usize>) -> Result<Submitted, RunError> {
    let jobs = read_jobs(dir)?;
    if !jobs.is_empty() && !resubmit_failed {
        return Ok(Submitted::AlreadySubmitted {
            jobs: jobs.into_iter().map(|j| j.job_id).collect(),
        });
    }
    let (_, states, asked_queue) = status(dir)?;
    if !jobs.is_empty() && !asked_queue {
        return Err(bad(
            dir,
            "squeue did not answer, so queued variants cannot be told from missing ones".into(),
            "run this where Slurm is (squeue on the PATH)",
        ));
    }
    let todo: Vec<usize> = states
        .iter()
        .filter(|s| match s.state {
            State::Failed | State::Interrupted => true,
            // not queued: never submitted, or lost (a cancelled job)
            State::Pending => s.job_id.is_none(),
            State::Done | State::Running => false,
        })
        .map(|s| s.index)
        .collect();
    if todo.is_empty() {
        return Ok(Submitted::Nothing);
    }
    let spec = slurm::array_spec(&todo, max_parallel);
    let job_id = slurm::submit(dir, &spec)?;
    let mut all = jobs;
    all.push(Job {
        job_id: job_id.clone(),
        array: spec,
        submitted_unix_s: std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_secs())
            .unwrap_or(0),
    });
    grainwave_io::json::write_pretty(&dir.join(JOBS_FILE), &all)?;
    Ok(Submitted::Job {
        job_id,
        variants: todo,
    })
}
