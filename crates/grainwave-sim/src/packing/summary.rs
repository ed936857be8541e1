//! `summary.json` of a 2-D/3-D run.
use super::Outcome;
use crate::chain::summary::EnergySummary;
use grainwave_dem::WallMotion;
use grainwave_io::provenance::Provenance;
use serde::Serialize;

/// One wall at the end of the run.
#[derive(Debug, Clone, Serialize)]
pub struct WallSummary {
    /// name
    pub name: String,
    /// fixed, velocity, profile, sine, free or servo
    pub kind: &'static str,
    /// normal push of the particles at the end [N]
    pub final_normal_force_n: f64,
    /// mean normal push over the last tenth of the run [N]
    pub late_mean_normal_force_n: f64,
    /// largest normal push over every step of the run, refined within the step by a
    /// parabola through the three steps around the largest [N]
    pub max_normal_force_n: f64,
    /// displacement along the outward normal [m]
    pub displacement_m: f64,
    /// speed along the outward normal at the end [m/s]
    pub speed_m_per_s: f64,
}

/// The whole summary.
#[derive(Debug, Clone, Serialize)]
pub struct PackingSummary {
    /// "ok"
    pub status: &'static str,
    /// grainwave version
    pub version: String,
    /// git commit, if known
    pub git_commit: Option<String>,
    /// what was simulated
    pub description: String,
    /// 2 or 3
    pub dimension: usize,
    /// number of particles
    pub particles: usize,
    /// steps taken
    pub steps: u64,
    /// the time step used [s]
    pub timestep_s: f64,
    /// whether it was chosen automatically
    pub timestep_auto: bool,
    /// shortest collision time at the characteristic speed [s]
    pub contact_time_s: Option<f64>,
    /// the characteristic speed [m/s]
    pub characteristic_speed_m_per_s: f64,
    /// the fastest speed the excitation gives: piston, shaker, struck or dropped body (the
    /// impact speed √(2gh) of a drop), initial velocities [m/s]
    pub excitation_speed_m_per_s: f64,
    /// simulated time [s]
    pub duration_s: f64,
    /// wall-clock time of the integration [s]
    pub wall_seconds: f64,
    /// particles × steps / wall seconds
    pub particle_steps_per_second: f64,
    /// threads the run's loops ran on (`--threads N`, default all cores)
    pub threads: usize,
    /// random seed
    pub seed: u64,
    /// integrator
    pub integrator: &'static str,
    /// normal contact model
    pub contact_model: String,
    /// restitution
    pub restitution: f64,
    /// tangential law
    pub tangential: String,
    /// friction coefficient
    pub friction: f64,
    /// Cundall damping α
    pub numerical_damping: f64,
    /// neighbour-list builds
    pub neighbor_builds: u64,
    /// contacts closed at the end
    pub contacts_closed: usize,
    /// largest overlap at the end divided by the smallest radius
    pub max_overlap_ratio: f64,
    /// largest overlap over every step of the run (refined within the step) divided by the
    /// smallest radius
    pub peak_overlap_ratio: f64,
    /// energies
    pub energy: EnergySummary,
    /// walls
    pub walls: Vec<WallSummary>,
    /// the wave front measured by slabs (`[front]`), with the chains' key names
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wave: Option<super::waves::FrontSummary>,
    /// sensor record files written (relative to the run folder)
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub records: Vec<String>,
    /// the preparation (`[prepare]` or the report beside a prepared state file): seed,
    /// generated particles, every step's report and the statistics of the state the run
    /// starts from (packing fraction, Z with and without rattlers, pressure, ...)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prepare: Option<serde_json::Value>,
    /// checkpoint/restart: the checkpoint resumed from, the checkpoints written
    #[serde(skip_serializing_if = "Option::is_none")]
    pub restart: Option<serde_json::Value>,
    /// warnings
    pub warnings: Vec<String>,
    /// where the result came from
    pub provenance: Provenance,
}

fn kind<const D: usize>(m: &WallMotion<D>) -> &'static str {
    match m {
        WallMotion::Fixed => "fixed",
        WallMotion::Velocity { .. } => "velocity",
        WallMotion::Profile { .. } => "profile",
        WallMotion::Sine { .. } => "sine",
        WallMotion::Free { .. } => "free",
        WallMotion::Servo(_) => "servo",
    }
}

/// Assembles the summary.
pub fn build<const D: usize>(o: &Outcome<D>) -> PackingSummary {
    let sys = &o.system;
    let plan = &o.plan;
    let n = sys.particles.len();
    let prov = Provenance::current();
    let walls = sys
        .walls
        .iter()
        .enumerate()
        .map(|(w, wall)| {
            let f = &o.walls.normal_force_n[w];
            let tail = &f[f.len() - (f.len() / 10).max(1)..];
            WallSummary {
                name: wall.name.clone(),
                kind: kind(&wall.motion),
                final_normal_force_n: wall.normal_force(),
                late_mean_normal_force_n: tail.iter().sum::<f64>() / tail.len() as f64,
                max_normal_force_n: o.walls.max_normal_force(w),
                displacement_m: grainwave_dem::vector::dot(&wall.displacement(), &wall.normal),
                speed_m_per_s: grainwave_dem::vector::dot(&wall.velocity, &wall.normal),
            }
        })
        .collect();
    let names: Vec<&str> = sys.species.iter().map(|s| s.name.as_str()).collect();
    let c = &plan.loaded.scenario.contact;
    let closed = sys
        .contact_record()
        .map(|r| r.pair_overlap.iter().filter(|d| **d > 0.0).count())
        .unwrap_or(0);
    let ledger = sys.ledger();
    PackingSummary {
        status: "ok",
        version: prov.version.clone(),
        git_commit: prov.git_commit.clone(),
        description: format!(
            "{D}-D packing of {n} particles ({}), {} walls; {}",
            names.join(", "),
            sys.walls.len(),
            plan.source
        ),
        dimension: D,
        particles: n,
        steps: sys.step_count,
        timestep_s: plan.dt_s,
        timestep_auto: plan.dt_auto,
        contact_time_s: plan.timescales.contact_time(),
        characteristic_speed_m_per_s: plan.characteristic_speed_m_per_s,
        excitation_speed_m_per_s: plan.excitation_speed_m_per_s,
        duration_s: sys.time,
        wall_seconds: o.wall_seconds,
        particle_steps_per_second: if o.wall_seconds > 0.0 {
            n as f64 * (sys.step_count - o.start_step) as f64 / o.wall_seconds
        } else {
            0.0
        },
        threads: rayon::current_num_threads(),
        seed: plan.loaded.scenario.simulation.seed,
        integrator: plan.integrator.name(),
        contact_model: c.model.name().to_string(),
        restitution: c.restitution,
        tangential: c.tangential.name().to_string(),
        friction: c.friction,
        numerical_damping: sys.numerical_damping,
        neighbor_builds: sys.neighbors().builds,
        contacts_closed: closed,
        max_overlap_ratio: sys.totals().max_overlap_m / sys.particles.min_radius(),
        peak_overlap_ratio: o.peak_overlap.max_or(0.0) / sys.particles.min_radius(),
        energy: EnergySummary {
            initial_j: ledger.initial_j,
            final_j: sys.total_energy(),
            dissipated_j: ledger.dissipated_j,
            work_in_j: ledger.work_in_j,
            max_relative_drift: o.energy.max_relative_drift(sys),
        },
        walls,
        wave: None,
        records: Vec::new(),
        prepare: plan.prepare.clone(),
        restart: None,
        warnings: plan.warnings.clone(),
        provenance: prov,
    }
}
