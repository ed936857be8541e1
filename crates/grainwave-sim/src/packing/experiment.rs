//! One 2-D/3-D run end to end: the plan's system with its sensors, front slabs, ParaView
//! frames and force network, simulated, summarised and written. `grainwave run` and
//! `grainwave sweep` both call [`run`].
use super::restart::{CheckpointWriter, Resume};
use super::summary::{self, PackingSummary};
use super::{Observer, Outcome, Plan, outputs::VtkFrames, waves};
use crate::RunError;
use std::path::Path;

/// Checks what [`run`] would build (sensors, front) without running, so a bad key fails
/// before an output folder exists.
pub fn check<const D: usize>(loaded: &crate::scenario::Loaded, plan: &Plan<D>) -> Result<(), RunError> {
    let sys = super::build(plan)?;
    waves::build_sensors(loaded, &sys)?;
    waves::build_front(loaded, &sys, plan.timescales.contact_time())?;
    super::shock_theory::predict(loaded, &sys)?;
    Ok(())
}

/// Checkpoint/restart of a run ([`run_with`]).
#[derive(Debug, Clone, Default)]
pub struct Control {
    /// continue from this checkpoint (checked with [`Resume::check`] beforehand)
    pub resume: Option<Resume>,
    /// write `checkpoint.npz` into the run folder every so many steps and at the end
    pub checkpoint_every: Option<u64>,
    /// write the checkpoints here instead of into the run folder (a cluster sweep keeps
    /// them outside the variant's unfinished folder, so that a killed task can resume)
    pub checkpoint_path: Option<std::path::PathBuf>,
}

/// Runs `plan` (of `loaded`); with `dir`, writes every output there (frames stream into it
/// during the run); without, only the summary is made. `progress(step, steps)` may return
/// `false` to interrupt.
pub fn run<const D: usize>(
    loaded: &crate::scenario::Loaded,
    plan: &Plan<D>,
    dir: Option<&Path>,
    progress: &mut dyn FnMut(u64, u64) -> bool,
) -> Result<(Outcome<D>, PackingSummary), RunError> {
    run_with(loaded, plan, dir, &Control::default(), progress)
}

/// [`run`] with checkpoints written or a checkpoint resumed (sensors and fronts are placed on
/// the freshly built system, then the checkpoint is restored: their records start at the
/// resume time).
pub fn run_with<const D: usize>(
    loaded: &crate::scenario::Loaded,
    plan: &Plan<D>,
    dir: Option<&Path>,
    control: &Control,
    progress: &mut dyn FnMut(u64, u64) -> bool,
) -> Result<(Outcome<D>, PackingSummary), RunError> {
    run_live(loaded, plan, dir, control, None, progress)
}

/// [`run_with`] with a live page: `live` receives the run's frames and front
/// ([`super::live`]) as it goes.
pub fn run_live<const D: usize>(
    loaded: &crate::scenario::Loaded,
    plan: &Plan<D>,
    dir: Option<&Path>,
    control: &Control,
    live: Option<&mut dyn super::live::LiveSink>,
    progress: &mut dyn FnMut(u64, u64) -> bool,
) -> Result<(Outcome<D>, PackingSummary), RunError> {
    let s = &loaded.scenario.output;
    let every = (plan.steps / s.vtk_frames.max(1) as u64).max(1);
    let mut vtk = match dir {
        Some(d) if s.vtk => Some(VtkFrames::new(d, every)?),
        _ => None,
    };
    let mut sys = super::build(plan)?;
    let sensors = waves::build_sensors(loaded, &sys)?;
    let slabs = waves::build_front(loaded, &sys, plan.timescales.contact_time())?;
    if let Some(r) = &control.resume {
        r.restore(&mut sys)?;
    }
    let mut checkpoints = match (dir, control.checkpoint_every) {
        (Some(d), Some(every)) => {
            let file = control
                .checkpoint_path
                .clone()
                .unwrap_or_else(|| d.join(super::restart::CHECKPOINT_FILE));
            Some(CheckpointWriter::new(plan, &file, every))
        }
        _ => None,
    };
    let network = match dir {
        Some(d) if s.network => Some((d.join("network"), every)),
        _ => None,
    };
    let shock = super::shock_theory::predict(loaded, &sys)?;
    let mut wave_obs = waves::WaveObserver::new(sensors, slabs, network)?;
    let outcome = {
        let mut waves_live = super::live::LiveWaves::new(plan, &sys, &mut wave_obs, live);
        let mut observers: Vec<&mut dyn Observer<D>> = Vec::new();
        if let Some(v) = vtk.as_mut() {
            observers.push(v);
        }
        observers.push(&mut waves_live);
        if let Some(c) = checkpoints.as_mut() {
            observers.push(c);
        }
        super::simulate_system(plan, sys, &mut observers, progress)?
    };
    let mut summary = summary::build(&outcome);
    if control.resume.is_some() || checkpoints.is_some() {
        let resumed = control.resume.as_ref();
        summary.restart = Some(serde_json::json!({
            "resumed_from": resumed.map(|r| r.path.display().to_string()),
            "resumed_at_step": outcome.start_step,
            "resumed_at_time_s": resumed.and_then(|r| r.file.checkpoint.time_s().ok()),
            "records": if resumed.is_some() {
                "energy, wall, sensor and front records and frames start at the resume time"
            } else {
                "from the start"
            },
            "checkpoint": checkpoints.as_ref().map(|c| serde_json::json!({
                "file": super::restart::CHECKPOINT_FILE,
                "every_steps": control.checkpoint_every,
                "written": c.written,
                "at_step": outcome.system.step_count,
            })),
        }));
    }
    let front = wave_obs
        .slabs
        .as_ref()
        .map(|sl| waves::front_summary(loaded, sl, plan.excitation_speed_m_per_s))
        .map(|(f, a)| match &shock {
            Some(p) => (f.with_shock_theory(p), a),
            None => (f, a),
        });
    summary.wave = front.as_ref().map(|f| f.0.clone());
    if let Some(note) = front.as_ref().and_then(|f| f.0.note.clone()) {
        summary.warnings.push(note);
    }
    if let Some(d) = dir {
        let (records, notes) = waves::write_outputs(loaded, &wave_obs, front.as_ref(), d)?;
        summary.records = records;
        summary.warnings.extend(notes);
        super::outputs::write(&outcome, &summary, d)?;
    }
    Ok((outcome, summary))
}
