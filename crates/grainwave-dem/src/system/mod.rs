//! A simulated system: state, walls, laws, neighbour lists and clock.
//!
//! - [`builder`]: checks and assembles a system ([`SystemBuilder`]).
//! - [`step`]: the time step (velocity Verlet or forward Euler, with rotation, free and
//!   servo walls, gravity profiles and optional numerical damping).
//! - [`dispatch`]: picks the force loops for the laws (chain, generic, frictional).
//! - `checkpoint` / `restore`: [`Checkpoint`]s that continue a run bit for bit.

mod builder;
mod checkpoint;
mod deform;
mod dispatch;
mod handover;
mod restore;
mod step;
mod timescales;

pub use timescales::ContactTimescales;

pub use builder::SystemBuilder;
pub use checkpoint::{CHECKPOINT_FORMAT, Checkpoint, CheckpointArray};
pub use handover::{ContactHandover, ContactState};

use crate::contact::ContactLaws;
use crate::forces::frictional::History;
use crate::forces::{ContactRecord, ForceTotals};
use crate::neighbor::NeighborList;
use crate::{DemError, Gravity, Integrator, Particles, SimBox, Species, Wall};

/// 2-D and 3-D systems with at least this many particles are stored along a Hilbert curve
/// (partners near in space are near in memory); smaller ones keep the input order.
pub const SPATIAL_ORDER_MIN_PARTICLES: usize = 4096;

/// The largest distance a particle may move in one step, as a fraction of its radius: a
/// step that moves one farther stops the run ([`DemError::TooFast`]). A tenth of a radius is
/// far beyond any resolved contact (at the automatic step t_c/50 a colliding Hertz sphere
/// moves v·t_c/50 ≈ 0.06 δ_max per step, t_c ≈ 2.94 δ_max/v, and δ_max/R is 0.09 for glass
/// spheres at 100 m/s or the thesis's rubber beads at 1 m/s), yet well short of the radius or
/// two over which a particle passes through a neighbour unseen.
pub const MAX_STEP_TRAVEL: f64 = 0.1;

/// The travel per step the automatic step allows the excitation speed, as a fraction of the
/// smallest radius (a tenth of [`MAX_STEP_TRAVEL`], so that faster particles than the
/// excitation still pass the check): see [`travel_step_s`].
pub const AUTO_STEP_TRAVEL: f64 = 0.01;

/// Initial overlaps up to this fraction of the smaller radius of the pair are accepted (soft
/// jammed packings reach a few tenths); larger ones are refused before the run
/// ([`System::check_initial_overlaps`]).
pub const MAX_INITIAL_OVERLAP: f64 = 0.5;

/// The longest step at which a particle at `speed` [m/s] moves [`AUTO_STEP_TRAVEL`] of
/// `r_min` [m] (infinite at rest) [s].
pub fn travel_step_s(r_min: f64, speed: f64) -> f64 {
    if speed.abs() > 0.0 {
        AUTO_STEP_TRAVEL * r_min / speed.abs()
    } else {
        f64::INFINITY
    }
}

/// Energy bookkeeping of a run [J].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EnergyLedger {
    /// total mechanical energy at the start
    pub initial_j: f64,
    /// work done on the particles by driven walls (and by gravity when it varies in time)
    pub work_in_j: f64,
    /// energy dissipated by dashpots, friction and numerical damping so far
    pub dissipated_j: f64,
}

/// A particle system: state, walls, laws, neighbour lists and clock.
#[derive(Debug, Clone)]
pub struct System<const D: usize> {
    /// particle state
    pub particles: Particles<D>,
    /// species table
    pub species: Vec<Species>,
    /// plane walls
    pub walls: Vec<Wall<D>>,
    /// simulation box
    pub simbox: SimBox<D>,
    /// gravitational acceleration [m/s²]
    pub gravity: Gravity<D>,
    /// time step [s]
    pub dt: f64,
    /// integrator
    pub integrator: Integrator,
    /// simulated time [s]
    pub time: f64,
    /// steps taken
    pub step_count: u64,
    /// Cundall's local damping coefficient α (0 = off; preparation runs only)
    pub numerical_damping: f64,
    laws: ContactLaws,
    neighbors: NeighborList<D>,
    record: Option<ContactRecord>,
    history: Option<History<D>>,
    wall_history: Vec<History<D>>,
    /// scratch of the threaded frictional pair loop
    friction_ws: crate::forces::frictional_buffer::FrictionWorkspace<D>,
    /// the frictional loop evaluates touching contacts on vector lanes where it can
    frictional_lanes: bool,
    /// frictionless damped contacts: each pair's dashpot force of the last step (`g` only)
    dashpot: History<D>,
    /// the same per wall candidate
    wall_dashpot: Vec<History<D>>,
    totals: ForceTotals,
    kinetic_j: f64,
    ledger: EnergyLedger,
    fixed: Vec<usize>,
    pair_map: Option<Vec<u32>>,
    wall_maps: Option<Vec<Vec<u32>>>,
    disp_bound: f64,
    wall_bound: f64,
    r_min: f64,
    team: crate::team::TeamSlot,
    /// partial sums of the kinetic energy per group of particles (scratch of the step)
    ke_groups: Vec<[f64; D]>,
    /// max |v| per component of the next step's first half, when the last step did it
    /// ([`System::advance`])
    ahead: Option<[f64; D]>,
    /// true while the forces are evaluated outside a step ([`SystemBuilder::build`],
    /// [`System::refresh`]): the tangential springs are read, not advanced by −k_t v_t dt
    /// (LAMMPS's `historyupdate = 0` during setup), so a build or refresh adds no slip
    pub(super) setup_forces: bool,
}

/// Smallest system whose step runs on several threads [particles].
const PARALLEL_MIN: usize = 4096;

impl<const D: usize> System<D> {
    /// The team for this step: the current rayon pool's thread count for systems of at least
    /// [`PARALLEL_MIN`] particles (one inside [`crate::team::one_thread`]), one otherwise.
    pub(crate) fn team(&mut self) -> std::sync::Arc<crate::team::Team> {
        let threads = crate::team::threads_here();
        let t = if threads > 1 && self.particles.len() >= PARALLEL_MIN {
            threads
        } else {
            1
        };
        self.team.get(t)
    }

    /// Chooses whether the frictional pair loop evaluates its touching contacts on vector
    /// lanes where the laws allow it (on by default; off: pair by pair). Both give the same
    /// numbers to the bit (`forces::frictional_lanes`); the switch is for comparisons and
    /// benchmarks.
    pub fn set_frictional_lanes(&mut self, on: bool) {
        self.frictional_lanes = on;
    }

    /// Touching frictional contacts evaluated on vector lanes so far, over every force
    /// evaluation of this system (a work count: 0 when the pair-by-pair loop ran).
    pub fn frictional_lane_contacts(&self) -> u64 {
        self.friction_ws.lane_contacts()
    }

    /// The contact laws.
    pub fn laws(&self) -> &ContactLaws {
        &self.laws
    }

    /// The neighbour lists.
    pub fn neighbors(&self) -> &NeighborList<D> {
        &self.neighbors
    }

    /// Per-contact overlaps and forces of the last evaluation, if recording.
    pub fn contact_record(&self) -> Option<&ContactRecord> {
        self.record.as_ref()
    }

    /// Tangential force history of the pairs (aligned with the pair list), with friction.
    pub fn tangential_history(&self) -> Option<&History<D>> {
        self.history.as_ref()
    }

    /// When the last step rebuilt the lists: for each new pair, its index in the old list.
    pub fn pair_remap(&self) -> Option<&[u32]> {
        self.pair_map.as_deref()
    }

    /// When the last step rebuilt the lists: per wall, each new candidate's old index.
    pub fn wall_remap(&self) -> Option<&[Vec<u32>]> {
        self.wall_maps.as_deref()
    }

    /// Totals of the last force evaluation.
    pub fn totals(&self) -> &ForceTotals {
        &self.totals
    }

    /// Kinetic energy, translational and rotational [J].
    pub fn kinetic_energy(&self) -> f64 {
        self.kinetic_j
    }

    /// Elastic energy in the contacts (normal and tangential springs) [J].
    pub fn elastic_energy(&self) -> f64 {
        self.totals.elastic_energy_j
    }

    /// Gravitational potential energy −Σ m g·r [J] (0 when g varies in time: its work is
    /// booked in the ledger instead).
    pub fn gravity_energy(&self) -> f64 {
        if self.gravity.is_zero() || self.gravity.is_varying() {
            return 0.0;
        }
        let g = self.gravity.at(self.time);
        let p = &self.particles;
        let mut e = 0.0;
        // a rank's ghosts are counted by their owners
        for i in 0..self.owned() {
            if p.inv_mass[i] == 0.0 {
                continue;
            }
            for c in 0..D {
                e -= p.mass[i] * g[c] * p.pos[c][i];
            }
        }
        e
    }

    /// Kinetic and gravitational energy of the free walls [J].
    pub fn wall_energy(&self) -> f64 {
        let g = if self.gravity.is_varying() {
            [0.0; D]
        } else {
            self.gravity.at(self.time)
        };
        self.walls.iter().map(|w| w.body_energy(&g)).sum()
    }

    /// Kinetic + elastic + gravitational energy, free walls included [J].
    pub fn total_energy(&self) -> f64 {
        self.kinetic_j + self.totals.elastic_energy_j + self.gravity_energy() + self.wall_energy()
    }

    /// The energy ledger.
    pub fn ledger(&self) -> &EnergyLedger {
        &self.ledger
    }

    /// |E(t) − E(0) − W_in + D| [J]: what energy conservation leaves unexplained.
    pub fn energy_error(&self) -> f64 {
        (self.total_energy() - self.ledger.initial_j - self.ledger.work_in_j + self.ledger.dissipated_j).abs()
    }

    fn rebuild_if_needed(&mut self) -> Result<(), DemError> {
        self.pair_map = None;
        self.wall_maps = None;
        // cheap bounds first; the exact displacements only when a bound says "maybe"
        if !NeighborList::<D>::exceeds(self.neighbors.skin, self.disp_bound, self.wall_bound) {
            return Ok(());
        }
        let (max_p, max_w) = self
            .neighbors
            .displacements(&self.particles, &self.walls, &self.simbox);
        if !NeighborList::<D>::exceeds(self.neighbors.skin, max_p, max_w) {
            self.disp_bound = max_p;
            self.wall_bound = max_w;
            return Ok(());
        }
        self.rebuild()
    }

    /// Rebuilds the neighbour lists now (wrapping periodic coordinates into the box) and
    /// carries the per-contact state over.
    ///
    /// The first build (when the system is built) stores 2-D and 3-D systems of at least
    /// [`SPATIAL_ORDER_MIN_PARTICLES`] particles along a Hilbert curve: slots change, and
    /// `particles.id[slot]` (or [`System::slots_by_id`]) maps them to the input order.
    pub fn rebuild(&mut self) -> Result<(), DemError> {
        if self.neighbors.builds == 0 && self.step_count == 0 {
            self.apply_spatial_order();
        }
        self.disp_bound = 0.0;
        self.wall_bound = 0.0;
        for c in 0..D {
            if self.simbox.periodic[c] {
                let b = self.simbox;
                self.particles.pos[c].iter_mut().for_each(|x| *x = b.wrap(c, *x));
            }
        }
        let damped = self.laws.is_damped() && self.history.is_none();
        let want_maps = self.record.is_some() || self.history.is_some() || damped;
        let old = want_maps.then(|| (self.neighbors.pairs.clone(), self.neighbors.walls.clone()));
        self.neighbors
            .build(&self.particles, &self.walls, &self.simbox, &self.laws)?;
        if let Some((old_pairs, old_walls)) = old {
            let map = self.neighbors.pairs.map_from(&old_pairs);
            let wall_maps: Vec<Vec<u32>> = self
                .neighbors
                .walls
                .iter()
                .zip(&old_walls)
                .map(|(new, old)| remap_sorted(&new.i, &old.i))
                .collect();
            if let Some(h) = self.history.as_mut() {
                h.remap(&map);
            }
            for (h, m) in self.wall_history.iter_mut().zip(&wall_maps) {
                h.remap(m);
            }
            if damped {
                self.dashpot.remap(&map);
                for (h, m) in self.wall_dashpot.iter_mut().zip(&wall_maps) {
                    h.remap(m);
                }
            }
            self.pair_map = Some(map);
            self.wall_maps = Some(wall_maps);
        }
        Ok(())
    }

    /// Pairs of the neighbour list that overlap now (δ > 0).
    pub fn contact_count(&self) -> usize {
        let (l, il) = (
            self.simbox.periodic_lengths(),
            self.simbox.inverse_periodic_lengths(),
        );
        let (p, list) = (&self.particles, &self.neighbors.pairs);
        let mut count = 0;
        for i in 0..p.len() {
            for q in list.start[i] as usize..list.start[i + 1] as usize {
                let j = list.j[q] as usize;
                let mut r2 = 0.0;
                for c in 0..D {
                    let d = crate::simbox::min_image(p.pos[c][i] - p.pos[c][j], l[c], il[c]);
                    r2 += d * d;
                }
                let rs = p.radius[i] + p.radius[j];
                count += usize::from(r2 < rs * rs);
            }
        }
        count
    }

    /// Bytes held by the particles, the neighbour lists, the kernels' buffers and the
    /// contact history (capacities, not counting the allocator's own overhead).
    pub fn memory_bytes(&self) -> usize {
        let hist = |h: &History<D>| h.ft.capacity() * 8 * D + h.a.capacity() * 8;
        self.particles.bytes()
            + self.neighbors.bytes()
            + self.history.as_ref().map_or(0, hist)
            + self.wall_history.iter().map(hist).sum::<usize>()
            + self.friction_ws.bytes()
            + self.dashpot.g.capacity() * 8 * D
            + self
                .wall_dashpot
                .iter()
                .map(|h| h.g.capacity() * 8 * D)
                .sum::<usize>()
            + self.fixed.capacity() * 8
    }

    /// For each original particle index (the input order), its slot.
    pub fn slots_by_id(&self) -> Vec<usize> {
        let mut slots = vec![usize::MAX; self.particles.len()];
        for (slot, &id) in self.particles.id.iter().enumerate() {
            if let Some(s) = slots.get_mut(id as usize) {
                *s = slot;
            }
        }
        slots
    }

    /// Sorts the particles along a Hilbert curve (see [`System::rebuild`]); fixed particles
    /// keep being fixed. Only before anything refers to slots: no history, no records yet.
    fn apply_spatial_order(&mut self) {
        let n = self.particles.len();
        // a rank's local system keeps its owned particles first (`crate::domain` orders them)
        if D < 2 || n < SPATIAL_ORDER_MIN_PARTICLES || self.owned() < n {
            return;
        }
        let perm = crate::neighbor::order::hilbert_order(&self.particles, &self.simbox);
        if perm.iter().enumerate().all(|(k, &i)| k == i as usize) {
            return;
        }
        self.particles.reorder(&perm);
        let mut slot_of = vec![0usize; n];
        for (k, &i) in perm.iter().enumerate() {
            slot_of[i as usize] = k;
        }
        for f in &mut self.fixed {
            *f = slot_of[*f];
        }
        self.fixed.sort_unstable();
    }

    fn hold_fixed(&mut self) {
        for &i in &self.fixed {
            for c in 0..D {
                self.particles.vel[c][i] = 0.0;
            }
            if let Some(r) = self.particles.rot.as_mut() {
                for c in 0..3 {
                    if let Some(w) = r.omega[c].get_mut(i) {
                        *w = 0.0;
                    }
                }
            }
        }
    }

    /// After a step's drift with velocities bounded by `vmax` [m/s]: the particle that moved
    /// more than [`MAX_STEP_TRAVEL`] of its radius, if any (exact per particle, looked at
    /// only when the bound says "maybe").
    fn check_travel(&self, vmax: f64) -> Result<(), DemError> {
        let dt = self.dt;
        if !(dt * vmax > MAX_STEP_TRAVEL * self.r_min) {
            return Ok(());
        }
        let p = &self.particles;
        let mut worst: Option<(usize, f64)> = None;
        for i in 0..p.len() {
            let v = (0..D).map(|c| p.vel[c][i] * p.vel[c][i]).sum::<f64>().sqrt();
            let frac = dt * v / p.radius[i];
            if frac > MAX_STEP_TRAVEL && worst.is_none_or(|w| frac > w.1) {
                worst = Some((i, frac));
            }
        }
        match worst {
            None => Ok(()),
            Some((i, frac)) => Err(DemError::TooFast {
                step: self.step_count + 1,
                time_s: (self.step_count + 1) as f64 * dt,
                id: p.tag[i],
                travel_m: frac * p.radius[i],
                speed_m_per_s: frac * p.radius[i] / dt,
                radius_m: p.radius[i],
                fraction: frac,
                limit: MAX_STEP_TRAVEL,
            }),
        }
    }

    /// The largest overlap now, relative to the smaller radius of its pair: (first id, the
    /// other id or the wall's name, overlap [m], the smaller radius [m]).
    pub fn largest_overlap(&self) -> Option<(u64, String, f64, f64)> {
        let (l, il) = (
            self.simbox.periodic_lengths(),
            self.simbox.inverse_periodic_lengths(),
        );
        let (p, list) = (&self.particles, &self.neighbors.pairs);
        // the other body: a particle's id or a wall's index (named only for the largest)
        enum Other {
            Particle(u64),
            Wall(usize),
        }
        let mut best: Option<(u64, Other, f64, f64)> = None;
        let mut see = |a: u64, b: Other, ov: f64, r: f64| {
            if ov > 0.0 && best.as_ref().is_none_or(|x| ov / r > x.2 / x.3) {
                best = Some((a, b, ov, r));
            }
        };
        for i in 0..p.len() {
            for q in list.start[i] as usize..list.start[i + 1] as usize {
                let j = list.j[q] as usize;
                let r2: f64 = (0..D)
                    .map(|c| crate::simbox::min_image(p.pos[c][i] - p.pos[c][j], l[c], il[c]).powi(2))
                    .sum();
                let ov = p.radius[i] + p.radius[j] - r2.sqrt();
                let (a, b) = if p.tag[i] < p.tag[j] { (i, j) } else { (j, i) };
                see(
                    p.tag[a],
                    Other::Particle(p.tag[b]),
                    ov,
                    p.radius[i].min(p.radius[j]),
                );
            }
        }
        for (k, (w, wl)) in self.walls.iter().zip(&self.neighbors.walls).enumerate() {
            for &i in &wl.i {
                let i = i as usize;
                let dist: f64 = (0..D).map(|c| (w.point[c] - p.pos[c][i]) * w.normal[c]).sum();
                see(p.tag[i], Other::Wall(k), p.radius[i] - dist, p.radius[i]);
            }
        }
        best.map(|(a, b, ov, r)| {
            let b = match b {
                Other::Particle(t) => format!("particle {t}"),
                Other::Wall(k) => format!("wall `{}`", self.walls[k].name),
            };
            (a, b, ov, r)
        })
    }

    /// Refuses a state whose largest overlap exceeds [`MAX_INITIAL_OVERLAP`] of the smaller
    /// radius (two particles at one place, a misplaced wall or particle), naming the pair.
    pub fn check_initial_overlaps(&self) -> Result<(), DemError> {
        match self.largest_overlap() {
            Some((a, b, ov, r)) if ov > MAX_INITIAL_OVERLAP * r => Err(DemError::invalid(
                "particles",
                format!(
                    "particle {a} and {b} overlap by {ov:.4e} m, {:.3} of the smaller radius {r:.4e} m, before the run starts; \
                     overlaps up to {MAX_INITIAL_OVERLAP} of a radius are accepted (jammed packings have far smaller \
                     ones): move them apart, or prepare the packing ([prepare], `grainwave prepare`)",
                    ov / r
                ),
            )),
            _ => Ok(()),
        }
    }

    fn check_stability(&self) -> Result<(), DemError> {
        let fail = |reason: String| {
            Err(DemError::Unstable {
                step: self.step_count,
                time_s: self.time,
                reason,
            })
        };
        if !(self.kinetic_j.is_finite() && self.totals.elastic_energy_j.is_finite()) {
            return fail("a position or velocity became NaN or infinite".into());
        }
        if let Some((i, w)) = self.totals.escaped {
            return fail(format!(
                "particle {} passed through wall `{}`",
                self.particles.tag[i], self.walls[w].name
            ));
        }
        if self.totals.max_overlap_m > self.r_min {
            return fail(format!(
                "an overlap reached {:.3e} m, more than the smallest radius {:.3e} m",
                self.totals.max_overlap_m, self.r_min
            ));
        }
        Ok(())
    }
}

fn remap_sorted(new: &[u32], old: &[u32]) -> Vec<u32> {
    let mut out = Vec::with_capacity(new.len());
    let mut b = 0;
    for &i in new {
        while b < old.len() && old[b] < i {
            b += 1;
        }
        out.push(if b < old.len() && old[b] == i {
            b as u32
        } else {
            u32::MAX
        });
    }
    out
}
