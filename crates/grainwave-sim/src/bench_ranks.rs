//! The packing benchmark decomposed over ranks (`grainwave bench packing` under `mpirun`
//! in a build with the `mpi` feature; issue 20): the same system as
//! [`crate::bench::packing`], shared out by [`grainwave_dem::domain::Decomposed`].
use crate::bench::{PackingMeta, PackingOptions, packing_builder, peak_rss_bytes};
use grainwave_dem::domain::{Comm, Decomposed};
use serde::Serialize;

/// Result of a decomposed packing benchmark (on rank 0).
#[derive(Debug, Clone, Serialize)]
pub struct RanksBench {
    /// the state file
    pub file: String,
    /// spheres
    pub particles: usize,
    /// steps run
    pub steps: u64,
    /// ranks
    pub ranks: usize,
    /// rayon threads per rank
    pub threads_per_rank: usize,
    /// time step [s]
    pub timestep_s: f64,
    /// cube side [m]
    pub box_m: f64,
    /// whether the box is periodic
    pub periodic: bool,
    /// friction coefficient μ (0: frictionless)
    pub friction: f64,
    /// normal coefficient of restitution
    pub restitution: f64,
    /// tangential dashpot / normal dashpot
    pub tangential_damping_ratio: f64,
    /// reading the file (rank 0) [s]
    pub load_seconds: f64,
    /// the first share-out: slabs, ghosts, local systems [s]
    pub build_seconds: f64,
    /// wall time of the stepping loop (rank 0, between two barriers) [s]
    pub wall_seconds: f64,
    /// particles × steps / wall seconds
    pub particle_steps_per_second: f64,
    /// the axis cut into slabs (0 = x)
    pub slab_axis: usize,
    /// share-outs during the steps (per rank; the first not counted)
    pub share_outs: u64,
    /// particles that changed rank during the steps
    pub migrated: u64,
    /// particles each rank owns at the end
    pub rank_particles: Vec<usize>,
    /// ghosts each rank holds at the end
    pub rank_ghosts: Vec<usize>,
    /// seconds each rank waited for the others (reductions and messages) during the run
    pub rank_waited_s: Vec<f64>,
    /// translational kinetic energy after the last step [J]
    pub kinetic_energy_j: f64,
    /// rotational kinetic energy after the last step [J]
    pub rotational_energy_j: f64,
    /// elastic energy after the last step [J]
    pub elastic_energy_j: f64,
    /// energy dissipated during the steps [J]
    pub dissipated_energy_j: f64,
    /// |E − E₀ + D| / |E₀| after the last step
    pub relative_energy_error: f64,
    /// peak resident memory of each rank's process [bytes], if known
    pub rank_peak_rss_bytes: Vec<u64>,
}

/// Runs the packing benchmark decomposed over the ranks of `comm`; every rank calls it
/// (each reads the file). Returns the report on rank 0, `None` on the others.
pub fn packing_ranks<C: Comm>(
    path: &std::path::Path,
    opt: &PackingOptions,
    comm: C,
) -> Result<Option<RanksBench>, crate::RunError> {
    let (b, meta) = packing_builder(path, opt)?;
    let PackingMeta {
        file,
        load_seconds,
        periodic,
        box_m,
        ..
    } = meta;
    let t1 = std::time::Instant::now();
    let mut d = Decomposed::new(comm, b)?;
    d.set_frictional_lanes(!opt.pair_by_pair);
    let build_seconds = t1.elapsed().as_secs_f64();
    let n = {
        let mut v = [d.local().owned() as f64];
        d.comm().sum(&mut v);
        v[0] as usize
    };
    let e0 = d.ledger().initial_j;
    let s0 = d.stats();
    let w0 = d.comm().waited_s();
    d.comm().sum(&mut [0.0]);
    let start = std::time::Instant::now();
    d.advance(opt.steps)?;
    d.comm().sum(&mut [0.0]);
    let wall = start.elapsed().as_secs_f64();
    let s = d.stats();
    let sys = d.local();
    let p = &sys.particles;
    let owned = sys.owned();
    let mut ke = 0.0;
    for c in 0..3 {
        for i in 0..owned {
            ke += 0.5 * p.mass[i] * p.vel[c][i] * p.vel[c][i];
        }
    }
    let mut rot = 0.0;
    if let Some(r) = p.rot.as_ref() {
        for c in 0..3 {
            for i in 0..owned {
                rot += 0.5 * r.inertia[i] * r.omega[c][i] * r.omega[c][i];
            }
        }
    }
    let mut sums = [
        ke,
        rot,
        sys.elastic_energy(),
        (s.migrated_in - s0.migrated_in) as f64,
    ];
    d.comm().sum(&mut sums);
    let ledger = d.ledger();
    let err = d.energy_error();
    let mut per_rank = vec![0.0; 4 * d.comm().size()];
    let me = d.comm().rank();
    per_rank[4 * me] = owned as f64;
    per_rank[4 * me + 1] = (p.len() - owned) as f64;
    per_rank[4 * me + 2] = d.comm().waited_s() - w0;
    per_rank[4 * me + 3] = peak_rss_bytes().unwrap_or(0) as f64;
    d.comm().sum(&mut per_rank);
    if me != 0 {
        return Ok(None);
    }
    let col = |k: usize| per_rank.iter().skip(k).step_by(4).copied();
    Ok(Some(RanksBench {
        file,
        particles: n,
        steps: opt.steps,
        ranks: d.comm().size(),
        threads_per_rank: rayon::current_num_threads(),
        timestep_s: opt.timestep_s,
        box_m,
        periodic,
        friction: opt.friction,
        restitution: opt.restitution,
        tangential_damping_ratio: opt.tangential_damping_ratio,
        load_seconds,
        build_seconds,
        wall_seconds: wall,
        particle_steps_per_second: n as f64 * opt.steps as f64 / wall,
        slab_axis: d.slabs().axis,
        share_outs: s.share_outs - s0.share_outs,
        migrated: sums[3] as u64,
        rank_particles: col(0).map(|x| x as usize).collect(),
        rank_ghosts: col(1).map(|x| x as usize).collect(),
        rank_waited_s: col(2).collect(),
        kinetic_energy_j: sums[0],
        rotational_energy_j: sums[1],
        elastic_energy_j: sums[2],
        dissipated_energy_j: ledger.dissipated_j,
        relative_energy_error: err / e0.abs(),
        rank_peak_rss_bytes: col(3).map(|x| x as u64).collect(),
    }))
}
