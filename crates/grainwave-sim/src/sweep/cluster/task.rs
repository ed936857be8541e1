//! One variant of a cluster sweep, run by an array task or by hand
//! (`grainwave sweep --variant K DIR`).
//!
//! - A variant whose `runs/KKKK/summary.json` exists is not run again.
//! - The variant's folder is written into a staging folder and renamed into place when
//!   whole ([`grainwave_io::outdir::OutDir`]); a failure writes `failure.txt` instead; a task
//!   killed on the way (SIGTERM at the time limit) leaves neither.
//! - 2-D/3-D variants with `checkpoint_every` write `checkpoints/KKKK.npz` outside that
//!   folder; a rerun resumes from it, and the finished folder takes it as `checkpoint.npz`.
use super::manifest::Manifest;
use super::{CHECKPOINTS_DIR, RUNS_DIR, TASKS_DIR, variant_name};
use crate::RunError;
use crate::chain::Options;
use crate::packing;
use crate::packing::restart::{Every, Resume};
use crate::run::Plan;
use grainwave_io::outdir::OutDir;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Who ran a variant: `tasks/KKKK.json`, written when a task starts it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TaskRecord {
    /// the array job id (`SLURM_ARRAY_JOB_ID`), when run by Slurm
    pub job_id: Option<String>,
    /// the array task id (`SLURM_ARRAY_TASK_ID`)
    pub task_id: Option<String>,
    /// the machine
    pub host: String,
    /// the process id
    pub pid: u32,
    /// the threads it ran on
    pub threads: usize,
    /// start time [s since 1970]
    pub started_unix_s: u64,
}

/// What running a variant did.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// its summary existed already: nothing ran
    AlreadyDone(PathBuf),
    /// it ran and its folder is in place
    Done(PathBuf),
    /// it failed: `failure.txt` holds the error
    Failed(PathBuf, String),
}

/// The machine's name.
pub(crate) fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .or_else(|_| std::env::var("HOSTNAME"))
        .unwrap_or_else(|_| "unknown".to_string())
}

fn now_unix_s() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0)
}

/// Runs variant `k` of the sweep in `dir` on the current rayon pool's threads.
///
/// Errors (`Err`) are about the folder or the manifest; a variant that cannot run (invalid
/// sets, an unstable run) is `Ok(Outcome::Failed)` with its `failure.txt` written.
pub fn run_variant(dir: &Path, k: usize) -> Result<Outcome, RunError> {
    let manifest = Manifest::read(dir)?;
    let file = dir.join(super::manifest::MANIFEST_FILE);
    let Some(v) = manifest.variants.get(k) else {
        return Err(RunError::Sweep {
            path: dir.to_path_buf(),
            message: format!(
                "--variant {k}: the sweep has {} variants (0 to {})",
                manifest.variants.len(),
                manifest.variants.len().saturating_sub(1)
            ),
            help: "`grainwave sweep status DIR` lists them".into(),
        });
    };
    let name = variant_name(k);
    let target = dir.join(RUNS_DIR).join(&name);
    if target.join("summary.json").is_file() {
        return Ok(Outcome::AlreadyDone(target));
    }
    let record = TaskRecord {
        job_id: std::env::var("SLURM_ARRAY_JOB_ID").ok(),
        task_id: std::env::var("SLURM_ARRAY_TASK_ID").ok(),
        host: host_name(),
        pid: std::process::id(),
        threads: rayon::current_num_threads(),
        started_unix_s: now_unix_s(),
    };
    std::fs::create_dir_all(dir.join(TASKS_DIR)).map_err(|e| grainwave_io::IoError::write(dir, e))?;
    grainwave_io::json::write_pretty(&dir.join(TASKS_DIR).join(format!("{name}.json")), &record)?;
    // a failed variant's folder (failure.txt) is replaced by the rerun
    let out = OutDir::create(&target, target.join("failure.txt").is_file())?;
    let checkpoint = dir.join(CHECKPOINTS_DIR).join(format!("{name}.npz"));
    // resolved again when it runs: the sets may name a file that exists now (a state file
    // prepared since: `--resubmit-failed` after the fix runs it) or no longer (a failed
    // variant, not a broken folder)
    let result = match crate::scenario::load_str(
        &manifest.scenario.path,
        &manifest.scenario.text,
        &manifest.all_sets(v),
    ) {
        Err(e) => Err(RunError::from(e).to_string()),
        Ok(loaded) => {
            if v.error.is_none() {
                manifest.check_resolved(&file, v, &loaded)?;
            }
            run_loaded(&manifest, &loaded, out.path(), &checkpoint).map_err(|e| e.to_string())
        }
    };
    match result {
        Ok(()) => Ok(Outcome::Done(out.commit()?)),
        Err(message) => {
            let path = out.fail(&message)?;
            Ok(Outcome::Failed(path, message))
        }
    }
}

/// Runs a loaded variant into the staging folder `dir`.
fn run_loaded(
    manifest: &Manifest,
    loaded: &crate::scenario::Loaded,
    dir: &Path,
    checkpoint: &Path,
) -> Result<(), RunError> {
    let opts = Options {
        force: manifest.force,
    };
    let every = manifest
        .checkpoint_every
        .as_deref()
        .map(Every::parse)
        .transpose()
        .map_err(|m| RunError::Sweep {
            path: PathBuf::from(super::manifest::MANIFEST_FILE),
            message: m,
            help: "checkpoint_every is a number of steps (`5000`) or simulated seconds (`2ms`)".into(),
        })?;
    match Plan::new(loaded, &opts)? {
        Plan::Chain(_) => {
            super::super::run_variant(loaded, &opts, Some(dir))?;
        }
        Plan::Packing2(plan) => run_packing(loaded, &plan, dir, every, checkpoint)?,
        Plan::Packing3(plan) => run_packing(loaded, &plan, dir, every, checkpoint)?,
    }
    Ok(())
}

/// A 2-D/3-D variant with checkpoints in `checkpoint` (resumed from it when it exists).
fn run_packing<const D: usize>(
    loaded: &crate::scenario::Loaded,
    plan: &packing::Plan<D>,
    dir: &Path,
    every: Option<Every>,
    checkpoint: &Path,
) -> Result<(), RunError> {
    let resume = match (every, checkpoint.is_file()) {
        (Some(_), true) => Some(Resume::read(checkpoint)?),
        _ => None,
    };
    if let Some(r) = &resume {
        r.check(plan)?;
    }
    packing::experiment::check(loaded, plan)?;
    if let Some(parent) = checkpoint.parent() {
        std::fs::create_dir_all(parent).map_err(|e| grainwave_io::IoError::write(parent, e))?;
    }
    let control = packing::experiment::Control {
        resume,
        checkpoint_every: every.map(|e| e.steps(plan.dt_s)),
        checkpoint_path: Some(checkpoint.to_path_buf()),
    };
    packing::experiment::run_with(loaded, plan, Some(dir), &control, &mut |_, _| true)?;
    if every.is_some() && checkpoint.is_file() {
        // the finished folder holds its last checkpoint, as `grainwave run` leaves it
        let to = dir.join(packing::restart::CHECKPOINT_FILE);
        std::fs::rename(checkpoint, &to).map_err(|e| grainwave_io::IoError::write(&to, e))?;
    }
    Ok(())
}
