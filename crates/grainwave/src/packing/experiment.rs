//! One 2-D/3-D run end to end: the plan's system with its sensors, front slabs, ParaView
//! frames and force network, simulated, summarised and written. `grainwave run` and
//! `grainwave sweep` both call [`run`].
use super::summary::{self, PackingSummary};
use super::{Observer, Outcome, Plan, outputs::VtkFrames, waves};
use crate::RunError;
use std::path::Path;

/// Checks what [`run`] would build (sensors, front) without running, so a bad key fails
/// before an output folder exists.
pub fn check<const D: usize>(
    loaded: &grainwave_io::scenario::Loaded,
    plan: &Plan<D>,
) -> Result<(), RunError> {
    let sys = super::build(plan)?;
    waves::build_sensors(loaded, &sys)?;
    waves::build_front(loaded, &sys, plan.timescales.contact_time())?;
    super::shock_theory::predict(loaded, &sys)?;
    Ok(())
}

/// Runs `plan` (of `loaded`); with `dir`, writes every output there (frames stream into it
/// during the run); without, only the summary is made. `progress(step, steps)` may return
/// `false` to interrupt.
pub fn run<const D: usize>(
    loaded: &grainwave_io::scenario::Loaded,
    plan: &Plan<D>,
    dir: Option<&Path>,
    progress: &mut dyn FnMut(u64, u64) -> bool,
) -> Result<(Outcome<D>, PackingSummary), RunError> {
    let s = &loaded.scenario.output;
    let every = (plan.steps / s.vtk_frames.max(1) as u64).max(1);
    let mut vtk = match dir {
        Some(d) if s.vtk => Some(VtkFrames::new(d, every)?),
        _ => None,
    };
    let sys = super::build(plan)?;
    let sensors = waves::build_sensors(loaded, &sys)?;
    let slabs = waves::build_front(loaded, &sys, plan.timescales.contact_time())?;
    let network = match dir {
        Some(d) if s.network => Some((d.join("network"), every)),
        _ => None,
    };
    let shock = super::shock_theory::predict(loaded, &sys)?;
    let mut wave_obs = waves::WaveObserver::new(sensors, slabs, network)?;
    let mut observers: Vec<&mut dyn Observer<D>> = Vec::new();
    if let Some(v) = vtk.as_mut() {
        observers.push(v);
    }
    observers.push(&mut wave_obs);
    let outcome = super::simulate_system(plan, sys, &mut observers, progress)?;
    let mut summary = summary::build(&outcome);
    let front = wave_obs
        .slabs
        .as_ref()
        .map(|sl| waves::front_summary(loaded, sl, plan.excitation_speed_m_s))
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
