//! Checkpoint/restart of a 2-D/3-D run: [`CheckpointWriter`] writes `checkpoint.npz` into the
//! run folder every so many steps and at the end; [`Resume`] checks a checkpoint against the
//! scenario and restores it onto the freshly built system, which then continues bit for bit
//! (same thread count). Records (energies, wall series, sensors, fronts, frames) of a
//! resumed run start at the resume time.
use super::{Observer, Plan};
use crate::RunError;
use crate::checkpoint::{self, CheckpointFile};
use crate::scenario::physics;
use grainwave_dem::System;
use std::path::{Path, PathBuf};

/// The checkpoint file name inside a run folder.
pub const CHECKPOINT_FILE: &str = "checkpoint.npz";

/// How often checkpoints are written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Every {
    /// every so many steps
    Steps(u64),
    /// every so many simulated seconds
    Seconds(f64),
}

impl Every {
    /// Parses `--checkpoint-every`: `5000` (steps) or `2e-3s` / `2ms` (simulated time).
    pub fn parse(s: &str) -> Result<Self, String> {
        let t = s.trim();
        let bad = || {
            format!(
                "--checkpoint-every {s}: give a number of steps (`5000`) or simulated seconds (`2e-3s`, `2ms`)"
            )
        };
        let (num, scale) = if let Some(x) = t.strip_suffix("ms") {
            (x, Some(1e-3))
        } else if let Some(x) = t.strip_suffix("us") {
            (x, Some(1e-6))
        } else if let Some(x) = t.strip_suffix('s') {
            (x, Some(1.0))
        } else {
            (t, None)
        };
        match scale {
            None => match num.parse::<u64>() {
                Ok(n) if n > 0 => Ok(Every::Steps(n)),
                _ => Err(bad()),
            },
            Some(k) => match num.trim().parse::<f64>() {
                Ok(x) if x.is_finite() && x > 0.0 => Ok(Every::Seconds(x * k)),
                _ => Err(bad()),
            },
        }
    }

    /// The interval in steps of `dt_s` (at least 1).
    pub fn steps(&self, dt_s: f64) -> u64 {
        match *self {
            Every::Steps(n) => n.max(1),
            Every::Seconds(t) => ((t / dt_s).round() as u64).max(1),
        }
    }
}

/// A checkpoint to continue from.
#[derive(Debug, Clone)]
pub struct Resume {
    /// where it was read from
    pub path: PathBuf,
    /// its contents
    pub file: CheckpointFile,
}

fn refuse(path: &Path, message: impl Into<String>) -> RunError {
    RunError::Restart {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

impl Resume {
    /// Reads `path`; errors name the file and what is wrong with it.
    pub fn read(path: &Path) -> Result<Self, RunError> {
        Ok(Resume {
            path: path.to_path_buf(),
            file: checkpoint::read(path)?,
        })
    }

    /// The step the checkpoint was taken at.
    pub fn step(&self) -> Result<u64, RunError> {
        self.file
            .checkpoint
            .step_count()
            .map_err(|e| refuse(&self.path, e.to_string()))
    }

    /// Checks the checkpoint against the plan before anything runs: the scenario's physics
    /// (naming the first key that differs), the time step, that the duration reaches past
    /// the checkpoint. Returns warnings (another thread count).
    pub fn check<const D: usize>(&self, plan: &Plan<D>) -> Result<Vec<String>, RunError> {
        let now = physics::physics_keys(&plan.loaded.scenario);
        if let Some(diff) = physics::first_difference(&self.file.physics, &now) {
            return Err(refuse(
                &self.path,
                format!(
                    "written for another scenario ({}): {diff}; only [output], [measure], [[sensors]], [record], [front] and simulation.duration may change on resume",
                    self.file.scenario
                ),
            ));
        }
        let cp = &self.file.checkpoint;
        let err = |e: grainwave_dem::DemError| refuse(&self.path, e.to_string());
        let dt = cp.dt_s().map_err(err)?;
        if dt.to_bits() != plan.dt_s.to_bits() {
            return Err(refuse(
                &self.path,
                format!(
                    "its time step is {dt:e} s, the scenario's {:e} s (simulation.timestep)",
                    plan.dt_s
                ),
            ));
        }
        let step = cp.step_count().map_err(err)?;
        if step >= plan.steps {
            return Err(refuse(
                &self.path,
                format!(
                    "it is at step {step} (t = {:e} s), the scenario ends at step {} (simulation.duration = {:e} s): raise simulation.duration to continue",
                    cp.time_s().map_err(err)?,
                    plan.steps,
                    plan.duration_s
                ),
            ));
        }
        let mut warnings = Vec::new();
        let threads = rayon::current_num_threads();
        if threads != self.file.threads {
            warnings.push(format!(
                "the checkpoint was written with {} threads, this run has {threads}: it continues, but not bit for bit (set RAYON_NUM_THREADS={})",
                self.file.threads, self.file.threads
            ));
        }
        Ok(warnings)
    }

    /// Restores the checkpoint onto `sys` (built from the same plan).
    pub fn restore<const D: usize>(&self, sys: &mut System<D>) -> Result<(), RunError> {
        sys.restore(&self.file.checkpoint)
            .map_err(|e| refuse(&self.path, e.to_string()))
    }
}

/// Writes `checkpoint.npz` (atomically) every `every` steps and at the end of the run.
pub struct CheckpointWriter {
    path: PathBuf,
    every: u64,
    physics: Vec<String>,
    scenario: String,
    last: Option<u64>,
    /// checkpoints written
    pub written: u64,
}

impl CheckpointWriter {
    /// Checkpoints of `plan`'s run every `every` steps into `file` (`checkpoint.npz` of the
    /// run folder, as a rule).
    pub fn new<const D: usize>(plan: &Plan<D>, file: &Path, every: u64) -> Self {
        CheckpointWriter {
            path: file.to_path_buf(),
            every: every.max(1),
            physics: physics::physics_keys(&plan.loaded.scenario),
            scenario: plan.loaded.name.clone(),
            last: None,
            written: 0,
        }
    }

    fn write<const D: usize>(&mut self, sys: &System<D>) -> Result<(), RunError> {
        let file = CheckpointFile {
            checkpoint: sys.checkpoint(),
            physics: self.physics.clone(),
            scenario: self.scenario.clone(),
            threads: rayon::current_num_threads(),
            version: env!("CARGO_PKG_VERSION").to_string(),
        };
        checkpoint::write(&self.path, &file)?;
        self.last = Some(sys.step_count);
        self.written += 1;
        Ok(())
    }
}

impl<const D: usize> Observer<D> for CheckpointWriter {
    fn observe(&mut self, sys: &System<D>) -> Result<(), RunError> {
        if self.last.is_none() {
            // the first call is the start (or the resume point): nothing new to save
            self.last = Some(sys.step_count);
            return Ok(());
        }
        if sys.step_count.is_multiple_of(self.every) && self.last != Some(sys.step_count) {
            self.write(sys)?;
        }
        Ok(())
    }

    fn finish(&mut self, sys: &System<D>) -> Result<(), RunError> {
        if self.last != Some(sys.step_count) || self.written == 0 {
            self.write(sys)?;
        }
        Ok(())
    }
}
