//! A 2-D or 3-D scenario from plan to report: [`plan`] builds the packing and resolves the
//! automatic time step; [`simulate`] runs it with the energy and wall records on and hands
//! every step to [`Observer`]s (VTK frames, sensors, fronts); [`summary::build`] and
//! [`outputs::write`] report it.

pub mod experiment;
pub mod front;
pub mod live;
pub mod network;
pub mod outputs;
pub mod report;
pub mod restart;
pub mod shock_theory;
pub mod summary;
pub mod wave_outputs;
pub mod waves;

use crate::RunError;
use crate::chain::Options;
use crate::scenario::{Loaded, prepare};
use grainwave_dem::measure::interp::PeakTracker;
use grainwave_dem::measure::{EnergyMonitor, WallSeries};
use grainwave_dem::{ContactTimescales, Integrator, System, SystemBuilder};

/// Something that watches a run step by step.
pub trait Observer<const D: usize> {
    /// Called after every step.
    fn observe(&mut self, sys: &System<D>) -> Result<(), RunError>;
    /// Called once at the end.
    fn finish(&mut self, _sys: &System<D>) -> Result<(), RunError> {
        Ok(())
    }
}

/// Everything decided before the run.
#[derive(Debug, Clone)]
pub struct Plan<const D: usize> {
    /// the scenario as loaded
    pub loaded: Loaded,
    /// the system, time step set
    pub builder: SystemBuilder<D>,
    /// integrator
    pub integrator: Integrator,
    /// time step [s]
    pub dt_s: f64,
    /// whether it was chosen automatically
    pub dt_auto: bool,
    /// simulated time [s]
    pub duration_s: f64,
    /// number of steps
    pub steps: u64,
    /// sampling interval of the energy and wall records [steps]
    pub sample_every: u64,
    /// contact time scales at the characteristic speed
    pub timescales: ContactTimescales,
    /// the speed open contacts are timed at [m/s]
    pub characteristic_speed_m_per_s: f64,
    /// the fastest speed the excitation gives (piston, shaker, struck or dropped body,
    /// initial velocities) [m/s]
    pub excitation_speed_m_per_s: f64,
    /// where the particles came from
    pub source: String,
    /// warnings for the console and the summary
    pub warnings: Vec<String>,
    /// the preparation's report (`[prepare]`, or the report `grainwave prepare` wrote beside
    /// the state file of `[particles]`), for the summary's `prepare` object
    pub prepare: Option<serde_json::Value>,
}

/// The most steps a 2-D/3-D run may take.
pub const MAX_PACKING_STEPS: f64 = 4e9;

/// Builds the packing, resolves the automatic step and checks a given one.
pub fn plan<const D: usize>(loaded: &Loaded, opts: &Options) -> Result<Plan<D>, RunError> {
    let s = &loaded.scenario;
    // [[prepare.steps]] run here, before the wave (crate::scenario::prepare)
    let prepare_started = std::time::Instant::now();
    let generated = s.prepare.is_some();
    let (setup, prepared) = prepare::prepared_packing::<D>(loaded, &loaded.base_dir())?;
    let prepare_s = prepare_started.elapsed().as_secs_f64();
    let mut warnings = Vec::new();
    // time the contacts on a provisional build
    let mut probe = setup.builder.clone();
    probe.dt(1.0);
    let sys = probe.build().map_err(|e| crate::scenario::dem_error(loaded, e))?;
    // two particles at one place, or a misplaced one: named now, not as an unstable step 1
    sys.check_initial_overlaps()
        .map_err(|e| crate::scenario::dem_error(loaded, e))?;
    // open contacts close at the excitation speed, or at what gravity gives over the box
    let g = sys.gravity.at(0.0).iter().map(|x| x * x).sum::<f64>().sqrt();
    let height = s
        .simbox
        .as_ref()
        .map(|b| b.size.iter().copied().fold(0.0, f64::max))
        .unwrap_or(0.0);
    let v_char = setup.characteristic_speed_m_per_s.max((2.0 * g * height).sqrt());
    let timescales = sys.contact_timescales(v_char);
    // a fast body shrinks the step rather than tunnelling (crate::step)
    let step = crate::step::choose(&crate::step::StepRequest {
        requested_s: s.simulation.timestep.value(),
        divisor: s.simulation.timestep_divisor,
        timescales,
        travel_s: grainwave_dem::system::travel_step_s(sys.particles.min_radius(), v_char),
        force: opts.force,
    })
    .map_err(|p| crate::step::run_error(loaded, p))?;
    warnings.extend(step.warning);
    let (dt_s, dt_auto) = (step.dt_s, step.auto);
    let duration_s = s.simulation.duration.value().ok_or_else(|| {
        loaded.error_at(
            "simulation.duration",
            "a 2-D/3-D run needs a duration in s (\"auto\" applies to chains)",
        )
    })?;
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(loaded
            .error_at(
                "simulation.timestep",
                format!(
                    "the time step came out as {dt_s:e} s: the excitation speed ({v_char:e} m/s) or the \
                     materials are outside what the contact laws can resolve in f64; give physical values, \
                     or a timestep in s"
                ),
            )
            .into());
    }
    let steps = crate::step::step_count(duration_s, dt_s, MAX_PACKING_STEPS).map_err(|steps_f| {
        RunError::from(loaded.error_at(
            "simulation.duration",
            format!(
                "{duration_s:.4e} s in steps of {dt_s:.4e} s is {steps_f:.3e} steps, more than the 4e9 a run \
                     may take: shorten simulation.duration or enlarge simulation.timestep"
            ),
        ))
    })?;
    // the engine, its neighbour lists and contact histories, and the measures: an upper
    // estimate of 1 KiB a particle (`grainwave bench packing` measures 334–348 B a
    // frictionless sphere, docs/performance.md); frames and records are streamed to disk
    let n = sys.particles.len();
    crate::memory::Estimate::default()
        .with("engine and measures", 1024.0 * n as f64)
        .check(
            crate::memory::available_bytes(),
            &format!("the packing has {n} particles: use a smaller one"),
        )
        .map_err(|m| loaded.error_at("particles", m))?;
    let sample_every = match s.output.interval.value() {
        Some(dt) => ((dt / dt_s).round() as u64).max(1),
        None => (steps / s.output.frames as u64).max(1),
    };
    let mut builder = setup.builder;
    builder.dt(dt_s);
    if waves::measures_waves(loaded) && s.simulation.numerical_damping != 0.0 {
        return Err(loaded
            .error_at(
                "simulation.numerical_damping",
                "numerical (Cundall) damping absorbs waves: a run that measures a wave ([[sensors]], [front]) refuses it",
            )
            .into());
    }
    if waves::needs_contacts(loaded) {
        builder.record_contacts(true);
    }
    let prepare = if generated {
        Some(report::prepared(
            loaded,
            &builder,
            prepared.as_ref(),
            setup.generated.as_deref(),
            &setup.source,
            prepare_s,
        )?)
    } else {
        report::from_state_file(loaded)
    };
    Ok(Plan {
        loaded: loaded.clone(),
        builder,
        integrator: setup.integrator,
        dt_s,
        dt_auto,
        duration_s,
        steps,
        sample_every,
        timescales,
        characteristic_speed_m_per_s: v_char,
        excitation_speed_m_per_s: setup.characteristic_speed_m_per_s,
        source: setup.source,
        warnings,
        prepare,
    })
}

/// Energies at the sample times [J].
#[derive(Debug, Clone, Default)]
pub struct EnergySeries {
    /// sample times [s]
    pub time_s: Vec<f64>,
    /// kinetic energy, translational and rotational
    pub kinetic_j: Vec<f64>,
    /// the rotational part of `kinetic_j`: ½ Σ I ω² (0 without friction)
    pub rotational_j: Vec<f64>,
    /// elastic energy
    pub elastic_j: Vec<f64>,
    /// gravitational potential energy of the particles, −Σ m g·r (0 when g varies in
    /// time: its work is in `work_in_j` instead)
    pub gravity_j: Vec<f64>,
    /// kinetic and gravitational energy of the free walls
    pub wall_j: Vec<f64>,
    /// total energy: kinetic + elastic + gravity + wall
    pub total_j: Vec<f64>,
    /// work in by walls (and varying gravity)
    pub work_in_j: Vec<f64>,
    /// dissipated energy
    pub dissipated_j: Vec<f64>,
}

impl EnergySeries {
    fn sample<const D: usize>(&mut self, sys: &System<D>) {
        self.time_s.push(sys.time);
        self.kinetic_j.push(sys.kinetic_energy());
        self.rotational_j.push(sys.particles.rotational_energy());
        self.elastic_j.push(sys.elastic_energy());
        self.gravity_j.push(sys.gravity_energy());
        self.wall_j.push(sys.wall_energy());
        self.total_j.push(sys.total_energy());
        self.work_in_j.push(sys.ledger().work_in_j);
        self.dissipated_j.push(sys.ledger().dissipated_j);
    }
}

/// What a finished run measured.
#[derive(Debug, Clone)]
pub struct Outcome<const D: usize> {
    /// the plan it ran
    pub plan: Plan<D>,
    /// the final state
    pub system: System<D>,
    /// energy conservation
    pub energy: EnergyMonitor,
    /// energies at the sample times
    pub energy_series: EnergySeries,
    /// wall forces and positions at the sample times (and their peaks over every step)
    pub walls: WallSeries,
    /// the largest overlap over every step [m]
    pub peak_overlap: PeakTracker,
    /// wall-clock time of the integration [s]
    pub wall_seconds: f64,
    /// the step the run started from (0, or a checkpoint's step when resumed)
    pub start_step: u64,
}

/// Builds the plan's system (before the run, e.g. to place sensors on it).
pub fn build<const D: usize>(plan: &Plan<D>) -> Result<System<D>, RunError> {
    Ok(plan.builder.clone().build()?)
}

/// Runs the plan; `observers` see every step; `progress(step, steps)` may return `false` to
/// interrupt.
pub fn simulate<const D: usize>(
    plan: &Plan<D>,
    observers: &mut [&mut dyn Observer<D>],
    progress: &mut dyn FnMut(u64, u64) -> bool,
) -> Result<Outcome<D>, RunError> {
    simulate_system(plan, build(plan)?, observers, progress)
}

/// Runs the plan from an already built system, from its current step (0, or a restored
/// checkpoint's) to the plan's last.
pub fn simulate_system<const D: usize>(
    plan: &Plan<D>,
    mut sys: System<D>,
    observers: &mut [&mut dyn Observer<D>],
    progress: &mut dyn FnMut(u64, u64) -> bool,
) -> Result<Outcome<D>, RunError> {
    let mut energy = EnergyMonitor::new(&sys);
    let mut energy_series = EnergySeries::default();
    energy_series.sample(&sys);
    let mut walls = WallSeries::new(&sys, plan.sample_every);
    let mut peak_overlap = PeakTracker::default();
    peak_overlap.observe(sys.time, sys.totals().max_overlap_m);
    for o in observers.iter_mut() {
        o.observe(&sys)?;
    }
    let report_every = (plan.steps / 200).clamp(1, 20_000);
    let start = std::time::Instant::now();
    let start_step = sys.step_count;
    for step in start_step + 1..=plan.steps {
        sys.step()?;
        energy.observe(&sys);
        walls.observe(&sys);
        peak_overlap.observe(sys.time, sys.totals().max_overlap_m);
        if step.is_multiple_of(plan.sample_every) {
            energy_series.sample(&sys);
        }
        for o in observers.iter_mut() {
            o.observe(&sys)?;
        }
        if step.is_multiple_of(report_every) && !progress(step, plan.steps) {
            return Err(RunError::Interrupted { step });
        }
    }
    let wall_seconds = start.elapsed().as_secs_f64();
    progress(plan.steps, plan.steps);
    for o in observers.iter_mut() {
        o.finish(&sys)?;
    }
    Ok(Outcome {
        plan: plan.clone(),
        system: sys,
        energy,
        energy_series,
        walls,
        peak_overlap,
        wall_seconds,
        start_step,
    })
}
