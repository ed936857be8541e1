//! A 1-D chain scenario from plan to report: [`plan`] resolves the automatic time step,
//! duration, sampling and window; [`simulate`] runs the engine with every measure on;
//! [`summary::build`] puts theory beside each measured number; [`outputs::write`] writes
//! the run folder.

pub mod outputs;
pub mod plots;
pub mod summary;
pub mod theory;

use crate::RunError;
use crate::scenario::{Loaded, schema::IntegratorName};
use grainwave_dem::chain::{ChainLayout, ChainSpec, Excitation, tangent_stiffness};
use grainwave_dem::measure::{Arrivals, ContactEvents, EnergyMonitor, TimeSeries, WallSeries};
use grainwave_dem::{Integrator, System};

/// Options of a run that are not part of the scenario.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    /// run even when the time step is larger than a fifth of the contact time
    pub force: bool,
}

/// The contacts' time scales of a chain: the engine's own type, so that chains and packings
/// share [`crate::step`]'s rule.
pub type Timescales = grainwave_dem::system::ContactTimescales;

/// Everything decided before the run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// the scenario as loaded
    pub loaded: Loaded,
    /// the engine's chain
    pub spec: ChainSpec,
    /// integrator
    pub integrator: Integrator,
    /// time step [s]
    pub dt_s: f64,
    /// whether the step was chosen automatically
    pub dt_auto: bool,
    /// simulated time [s]
    pub duration_s: f64,
    /// number of steps
    pub steps: u64,
    /// time-series sampling interval [steps]
    pub sample_every: u64,
    /// measurement window [first, end)
    pub window: (usize, usize),
    /// the contacts' time scales
    pub timescales: Timescales,
    /// warnings for the console and the summary
    pub warnings: Vec<String>,
}

/// The most steps a chain run may take.
pub const MAX_CHAIN_STEPS: f64 = 2e9;

/// Resolves the automatic settings and checks the step.
pub fn plan(loaded: &Loaded, opts: &Options) -> Result<Plan, RunError> {
    let s = &loaded.scenario;
    let spec = loaded.chain_spec()?;
    let integrator = match s.simulation.integrator {
        IntegratorName::VelocityVerlet => Integrator::VelocityVerlet,
        IntegratorName::Euler => Integrator::Euler,
    };
    let mut warnings = Vec::new();
    // the layout does not depend on the step
    let (_, layout) = spec.build(1.0, integrator)?;
    let timescales = timescales(&spec, &layout);
    let shortest = timescales.shortest().unwrap_or(f64::INFINITY);
    if !shortest.is_finite() {
        return Err(loaded
            .error_at(
                "simulation.timestep",
                "no contact closes in this chain (nothing to time): give a timestep in s",
            )
            .into());
    }
    // a fast striker or piston shrinks the step rather than passing through the chain
    let step = crate::step::choose(&crate::step::StepRequest {
        requested_s: s.simulation.timestep.value(),
        divisor: s.simulation.timestep_divisor,
        timescales,
        travel_s: spec.travel_step_s(),
        force: opts.force,
    })
    .map_err(|p| crate::step::run_error(loaded, p))?;
    warnings.extend(step.warning);
    let (dt_s, dt_auto) = (step.dt_s, step.auto);
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(loaded
            .error_at(
                "simulation.timestep",
                format!(
                    "the automatic time step came out as {dt_s:e} s (shortest contact time {shortest:e} s): \
                     the excitation speed ({:e} m/s) or the material (material.young_modulus, density) is \
                     outside what the contact law can resolve in f64; give physical values, or a timestep in s",
                    spec.excitation.speed()
                ),
            )
            .into());
    }
    let n = spec.count();
    let duration_s = match s.simulation.duration.value() {
        Some(t) => t,
        None => {
            let v = theory::estimate_speed(&spec, &layout).unwrap_or(f64::NAN);
            let length = layout.x0[n - 1] - layout.x0[0];
            if !(v.is_finite() && v > 0.0) {
                return Err(loaded
                    .error_at(
                        "simulation.duration",
                        "no wave-speed estimate exists for this chain: give a duration in s",
                    )
                    .into());
            }
            1.3 * length / v + 2.0 * shortest
        }
    };
    if let Err(steps_f) = crate::step::step_count(duration_s, dt_s, MAX_CHAIN_STEPS) {
        let travel_limited = step.travel_limited;
        let advice = if travel_limited {
            format!(
                "at {:e} m/s a bead may move at most a hundredth of its radius per step, so the step cannot \
                 be larger (a larger one would let beads pass through each other): lower striker.velocity \
                 or shorten simulation.duration",
                spec.excitation.speed()
            )
        } else {
            let auto = if s.simulation.duration.value().is_none() {
                " (the automatic duration: the theoretical wave crosses the chain slowly)"
            } else {
                ""
            };
            format!(
                "shorten simulation.duration{auto}, enlarge the step (simulation.timestep, or a smaller \
                 simulation.timestep_divisor), or check striker.velocity and the material"
            )
        };
        return Err(loaded
            .error_at(
                "simulation.duration",
                format!(
                    "{duration_s:.4e} s in steps of {dt_s:.4e} s is {steps_f:.3e} steps, more than the 2e9 a run \
                     may take: {advice}"
                ),
            )
            .into());
    }
    let steps = crate::step::step_count(duration_s, dt_s, MAX_CHAIN_STEPS).unwrap_or(1);
    let sample_every = match s.output.interval.value() {
        Some(dt) => ((dt / dt_s).round() as u64).max(1),
        None => (steps / s.output.frames as u64).max(1),
    };
    if let Some(bad) = s
        .output
        .profiles
        .value()
        .and_then(|l| l.into_iter().find(|&i| i >= n))
    {
        return Err(loaded
            .error_at(
                "output.profiles",
                format!(
                    "bead {bad} does not exist: the chain has {n} beads, indices 0 to {}",
                    n - 1
                ),
            )
            .into());
    }
    let frames = steps / sample_every + 1;
    memory_estimate(n, frames)
        .check(
            crate::memory::available_bytes(),
            &format!(
                "lower output.frames (now {frames} samples) or raise output.interval, or lower chain.count ({n})"
            ),
        )
        .map_err(|m| loaded.error_at("output.frames", m))?;
    let window = match s.measure.window.value() {
        Some([a, b]) => (a, b),
        None => {
            if n >= 40 {
                (20, n - 10)
            } else {
                warnings.push(format!(
                    "the chain has {n} beads, fewer than the 30 the default window needs (20 after the impact, 10 \
                     before the end): measuring over the middle half"
                ));
                (n / 4, (3 * n / 4).max(n / 4 + 2).min(n))
            }
        }
    };
    Ok(Plan {
        loaded: loaded.clone(),
        spec,
        integrator,
        dt_s,
        dt_auto,
        duration_s,
        steps,
        sample_every,
        window,
        timescales,
        warnings,
    })
}

/// Peak memory of a chain run of `n` beads sampled at `frames` times, an upper estimate:
/// the engine, the per-bead measures and the outputs, 1 KiB a bead (peak RSS measured with
/// `/usr/bin/time -v`: 252 MB for 200,000 beads and 21 frames, i.e. about 760 B a bead
/// beside the series), and the time series of position, velocity and force (3 × 8 B a
/// bead and frame).
pub fn memory_estimate(n: usize, frames: u64) -> crate::memory::Estimate {
    crate::memory::Estimate::default()
        .with("engine and measures", 1024.0 * n as f64)
        .with("time series", 24.0 * n as f64 * frames as f64)
}

/// Collision and static time scales of a chain.
pub fn timescales(spec: &ChainSpec, layout: &ChainLayout) -> Timescales {
    let v = match spec.excitation {
        Excitation::Striker { velocity_m_per_s, .. } => velocity_m_per_s,
        // beads behind a piston front move at up to about twice its speed
        Excitation::Piston { velocity_m_per_s } => 2.0 * velocity_m_per_s,
    };
    let mut collision = f64::INFINITY;
    let mut period = f64::INFINITY;
    for (i, c) in layout.pair_coeff.iter().enumerate() {
        let (mi, mj) = (layout.masses[i], layout.masses[i + 1]);
        let m_eff = mi * mj / (mi + mj);
        let d0 = layout.static_overlap[i];
        if d0 > 0.0 {
            let k = tangent_stiffness(c, d0);
            period = period.min(2.0 * std::f64::consts::PI * (m_eff / k).sqrt());
        } else if v > 0.0 {
            // the law's collision time (the line law: a cheap lower bound)
            if let Some(tc) = c.collision_time_bound(m_eff, v) {
                collision = collision.min(tc);
            }
        }
    }
    Timescales {
        collision_s: collision.is_finite().then_some(collision),
        static_period_s: period.is_finite().then_some(period),
    }
}

/// Energy samples taken with the time series.
#[derive(Debug, Clone, Default)]
pub struct EnergySeries {
    /// sample times [s]
    pub time_s: Vec<f64>,
    /// kinetic energy [J]
    pub kinetic_j: Vec<f64>,
    /// elastic energy [J]
    pub elastic_j: Vec<f64>,
    /// work done by moving walls [J]
    pub work_in_j: Vec<f64>,
    /// dissipated energy [J]
    pub dissipated_j: Vec<f64>,
}

impl EnergySeries {
    fn sample(&mut self, sys: &System<1>) {
        self.time_s.push(sys.time);
        self.kinetic_j.push(sys.kinetic_energy());
        self.elastic_j.push(sys.elastic_energy());
        self.work_in_j.push(sys.ledger().work_in_j);
        self.dissipated_j.push(sys.ledger().dissipated_j);
    }
}

/// What a finished run measured.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// the plan it ran
    pub plan: Plan,
    /// the final state
    pub system: System<1>,
    /// initial placement
    pub layout: ChainLayout,
    /// arrivals and peaks per bead
    pub arrivals: Arrivals<1>,
    /// contact events
    pub events: ContactEvents,
    /// energy conservation
    pub energy: EnergyMonitor,
    /// energies at the sample times
    pub energy_series: EnergySeries,
    /// every bead's state at the sample times
    pub series: TimeSeries<1>,
    /// wall forces
    pub walls: WallSeries,
    /// velocity of bead 0 at the start [m/s]
    pub striker_initial_velocity: f64,
    /// wall-clock time of the integration [s]
    pub wall_seconds: f64,
}

/// Runs the plan; `progress(step, steps)` is called every few thousand steps and may return
/// `false` to interrupt.
pub fn simulate(plan: &Plan, progress: &mut dyn FnMut(u64, u64) -> bool) -> Result<Outcome, RunError> {
    let (builder, layout) = plan.spec.build(plan.dt_s, plan.integrator)?;
    let mut sys = builder.build()?;
    let direction = [1.0];
    let threshold = plan.loaded.scenario.measure.arrival_threshold * plan.spec.excitation.speed().abs();
    let level = plan.loaded.scenario.measure.front_level * plan.spec.excitation.speed().abs();
    let mut arrivals = Arrivals::new(&sys, direction, threshold).with_front_level(level);
    let mut events = ContactEvents::new(&sys);
    let mut energy = EnergyMonitor::new(&sys);
    let mut series = TimeSeries::new(&sys, plan.sample_every);
    let wall_every = (plan.steps / 200_000).max(1);
    let mut walls = WallSeries::new(&sys, wall_every);
    let mut energy_series = EnergySeries::default();
    energy_series.sample(&sys);
    let striker_initial_velocity = sys.particles.vel[0][0];
    let report_every = (plan.steps / 200).clamp(1, 20_000);
    let start = std::time::Instant::now();
    for step in 1..=plan.steps {
        sys.step()?;
        arrivals.observe(&sys);
        events.observe(&sys);
        energy.observe(&sys);
        series.observe(&sys);
        walls.observe(&sys);
        if step.is_multiple_of(plan.sample_every) {
            energy_series.sample(&sys);
        }
        if step.is_multiple_of(report_every) && !progress(step, plan.steps) {
            return Err(RunError::Interrupted { step });
        }
        if step.is_multiple_of(64) {
            let drift = energy.max_relative_drift(&sys);
            if drift > 0.5 && !sys.laws().is_damped() {
                return Err(grainwave_dem::DemError::Unstable {
                    step,
                    time_s: sys.time,
                    reason: format!(
                        "the energy error reached {:.0} % of the energy scale",
                        100.0 * drift
                    ),
                }
                .into());
            }
        }
    }
    let wall_seconds = start.elapsed().as_secs_f64();
    progress(plan.steps, plan.steps);
    arrivals.finish(&sys);
    Ok(Outcome {
        plan: plan.clone(),
        system: sys,
        layout,
        arrivals,
        events,
        energy,
        energy_series,
        series,
        walls,
        striker_initial_velocity,
        wall_seconds,
    })
}
