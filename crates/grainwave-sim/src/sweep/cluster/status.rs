//! `sweep status` (each variant's state, from the folder and, where Slurm is, `squeue`) and
//! `sweep collect` (the rows of the finished variants into the files of a local sweep).
use super::manifest::Manifest;
use super::task::TaskRecord;
use super::{CHECKPOINTS_DIR, RUNS_DIR, TASKS_DIR, read_jobs, slurm, variant_name};
use crate::RunError;
use crate::sweep::{ARRIVALS_FILE, Row, Scale, SpeedPlot};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// A variant's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum State {
    /// its summary is in place
    Done,
    /// it ran and failed (`failure.txt`)
    Failed,
    /// a task is running it (squeue, or its process on this machine)
    Running,
    /// queued, or never started
    Pending,
    /// a task started it and stopped without a summary or failure (killed, e.g. at the
    /// time limit); resubmitting resumes it from its checkpoint when it has one
    Interrupted,
}

impl State {
    /// The lowercase name.
    pub fn as_str(&self) -> &'static str {
        match self {
            State::Done => "done",
            State::Failed => "failed",
            State::Running => "running",
            State::Pending => "pending",
            State::Interrupted => "interrupted",
        }
    }
}

/// One variant's state with what is known about it.
#[derive(Debug, Clone, Serialize)]
pub struct VariantStatus {
    /// position in the grid (the array task id)
    pub index: usize,
    /// `KEY=VALUE` of each swept key
    pub sets: Vec<String>,
    /// the state
    pub state: State,
    /// the error (failed), the job and host (running), "queued in job J", or the checkpoint
    pub note: String,
    /// the array job that ran or holds it, when known
    pub job_id: Option<String>,
    /// its folder (`runs/KKKK`)
    pub folder: PathBuf,
}

/// The state of every variant of the sweep in `dir`, and whether `squeue` was asked.
pub fn status(dir: &Path) -> Result<(Manifest, Vec<VariantStatus>, bool), RunError> {
    let manifest = Manifest::read(dir)?;
    let jobs: Vec<String> = read_jobs(dir)?.into_iter().map(|j| j.job_id).collect();
    let abs = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    let queue = slurm::queue(&abs, &jobs);
    let here = super::task::host_name();
    let rows = manifest
        .variants
        .iter()
        .map(|v| {
            let name = variant_name(v.index);
            let folder = dir.join(RUNS_DIR).join(&name);
            let task: Option<TaskRecord> =
                std::fs::read_to_string(dir.join(TASKS_DIR).join(format!("{name}.json")))
                    .ok()
                    .and_then(|t| serde_json::from_str(&t).ok());
            let queued = queue.as_ref().and_then(|q| q.get(&v.index).cloned());
            let (state, note, job_id) = if folder.join("summary.json").is_file() {
                let note = read_summary(&folder)
                    .ok()
                    .and_then(|s| crate::sweep::status_of(&s).1)
                    .unwrap_or_default();
                (State::Done, note, task.as_ref().and_then(|t| t.job_id.clone()))
            } else if let Some((job, st)) = queued {
                let running = !st.starts_with("PD");
                let state = if running { State::Running } else { State::Pending };
                let note = match (&task, running) {
                    (Some(t), true) => format!("job {job}_{}, on {} ({st})", v.index, t.host),
                    (_, true) => format!("job {job}_{} ({st})", v.index),
                    _ => format!("queued in job {job} ({st})"),
                };
                (state, note, Some(job))
            } else if folder.join("failure.txt").is_file() {
                // (a failed variant queued again is pending above)
                (
                    State::Failed,
                    read_failure(&folder),
                    task.as_ref().and_then(|t| t.job_id.clone()),
                )
            } else if let Some(t) = &task {
                // no queue entry: running by hand here, or stopped
                let alive =
                    t.host == here && Path::new(&format!("/proc/{}", t.pid)).exists() && t.job_id.is_none();
                if alive {
                    (State::Running, format!("process {} on {}", t.pid, t.host), None)
                } else {
                    let cp = dir.join(CHECKPOINTS_DIR).join(format!("{name}.npz"));
                    let note = if cp.is_file() {
                        format!("stopped without a summary; resumes from {}", cp.display())
                    } else {
                        "stopped without a summary; reruns from the start".to_string()
                    };
                    (State::Interrupted, note, t.job_id.clone())
                }
            } else {
                let note = if jobs.is_empty() {
                    "not submitted"
                } else {
                    "not started"
                };
                (State::Pending, note.to_string(), None)
            };
            VariantStatus {
                index: v.index,
                sets: v.sets.clone(),
                state,
                note,
                job_id,
                folder,
            }
        })
        .collect();
    Ok((manifest, rows, queue.is_some()))
}

fn read_summary(folder: &Path) -> Result<serde_json::Value, RunError> {
    let path = folder.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| grainwave_io::IoError::read(&path, e))?;
    serde_json::from_str(&text).map_err(|e| RunError::Sweep {
        path,
        message: format!("not valid JSON: {e}"),
        help: "rerun the variant: remove its folder and `grainwave sweep --variant K DIR`".into(),
    })
}

/// The error in a failed variant's `failure.txt`.
fn read_failure(folder: &Path) -> String {
    std::fs::read_to_string(folder.join("failure.txt"))
        .map(|t| t.trim_end().to_string())
        .unwrap_or_else(|e| format!("failure.txt unreadable: {e}"))
}

/// Each bead's arrival time from a chain variant's `arrivals.csv` (empty for packings).
fn read_arrivals(folder: &Path) -> Vec<Option<f64>> {
    std::fs::read_to_string(folder.join(ARRIVALS_FILE))
        .map(|t| {
            t.lines()
                .skip(1)
                .map(|l| l.split(',').nth(1).and_then(|v| v.trim().parse::<f64>().ok()))
                .collect()
        })
        .unwrap_or_default()
}

/// What `collect` wrote.
#[derive(Debug, Clone)]
pub struct Collected {
    /// one row per variant, as a local sweep makes them
    pub rows: Vec<Row>,
    /// each variant's state
    pub states: Vec<VariantStatus>,
    /// the files written (sweep.csv, plots, summary.json)
    pub files: Vec<PathBuf>,
}

/// Writes `sweep.csv`, the plots and `summary.json` of the sweep in `dir` from its variants'
/// folders: the files `grainwave sweep` writes locally. Variants not finished are rows with
/// their state (`pending`, `running`, `interrupted`) and no numbers.
pub fn collect(dir: &Path) -> Result<Collected, RunError> {
    let (manifest, states, _) = status(dir)?;
    if states
        .iter()
        .all(|s| !matches!(s.state, State::Done | State::Failed))
    {
        return Err(RunError::Sweep {
            path: dir.to_path_buf(),
            message: "no variant has finished yet: nothing to collect".into(),
            help: "`grainwave sweep status DIR` says where each variant is".into(),
        });
    }
    let mut rows = Vec::with_capacity(states.len());
    for s in &states {
        let mut row = Row {
            index: s.index,
            sets: s.sets.clone(),
            status: s.state.as_str(),
            error: None,
            summary: None,
            arrivals: Vec::new(),
        };
        match s.state {
            State::Done => {
                let summary = read_summary(&s.folder)?;
                let (status, error) = crate::sweep::status_of(&summary);
                row.status = status;
                row.error = error;
                row.summary = Some(summary);
                row.arrivals = read_arrivals(&s.folder);
            }
            State::Failed => row.error = Some(s.note.clone()),
            _ => {}
        }
        rows.push(row);
    }
    let plot = SpeedPlot {
        scale: if manifest.plot.scale == "linear" {
            Scale::Linear
        } else {
            Scale::Log
        },
        against: manifest.plot.against.clone(),
        reference_slopes: manifest.plot.reference_slopes.clone(),
        fit_min: manifest.plot.fit_min,
    };
    let files = crate::sweep::write(&rows, &manifest.axes(), &plot, dir)?;
    Ok(Collected { rows, states, files })
}
