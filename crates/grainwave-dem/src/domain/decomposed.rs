//! The decomposed run: a rank's local system, its ghosts, and the share-outs.
use super::Comm;
use super::pack::{Body, update_words};
use super::slabs::Slabs;
use crate::{DemError, SimBox, System, SystemBuilder, WallMotion};

/// Counters of a decomposed run on this rank.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DecompositionStats {
    /// share-outs so far (the first included)
    pub share_outs: u64,
    /// particles that arrived here from another rank at a share-out, so far
    pub migrated_in: u64,
    /// contact states this rank attached at share-outs, so far
    pub contacts_attached: u64,
    /// particles this rank owns now
    pub owned: usize,
    /// ghosts this rank holds now
    pub ghosts: usize,
}

/// One particle of the gathered state ([`Decomposed::gather`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RankState<const D: usize> {
    /// the particle's id
    pub tag: u64,
    /// position [m] (wrapped into the box on periodic axes)
    pub pos: [f64; D],
    /// velocity [m/s]
    pub vel: [f64; D],
    /// angular velocity [rad/s] (zero without rotation)
    pub omega: [f64; 3],
}

/// A system shared out over the ranks of a [`Comm`] (see the [module docs](super)).
pub struct Decomposed<const D: usize, C: Comm> {
    pub(super) comm: C,
    pub(super) blueprint: SystemBuilder<D>,
    pub(super) global_box: SimBox<D>,
    pub(super) slabs: Slabs,
    pub(super) skin: f64,
    pub(super) sys: System<D>,
    /// per destination rank: (owned slot, shift along the axis) of the ghosts it holds
    pub(super) send: Vec<Vec<(u32, f64)>>,
    /// owned positions at the last share-out
    pub(super) ref_pos: Vec<[f64; D]>,
    pub(super) carried: [f64; 2],
    pub(super) initial_j: f64,
    pub(super) every: u64,
    pub(super) last_share_step: u64,
    pub(super) lanes: bool,
    pub(super) drop_history: bool,
    /// free or servo walls: each step sums the walls' forces over the ranks inside the step
    /// (every rank's walls then carry the whole force)
    pub(super) walls_global: bool,
    pub(super) stats: DecompositionStats,
}

pub(super) fn invalid(m: impl Into<String>) -> DemError {
    DemError::invalid("ranks", m)
}

impl<const D: usize, C: Comm> Decomposed<D, C> {
    /// Shares out the system that `builder` would build. Every rank passes the same builder
    /// (each keeps the particles it owns).
    ///
    /// # Errors
    /// As [`SystemBuilder::build`]; also when the box cannot be split over the ranks.
    pub fn new(comm: C, mut builder: SystemBuilder<D>) -> Result<Self, DemError> {
        let all = builder.take_particles();
        let (me, size) = (comm.rank(), comm.size());
        // a disjoint first split (every size-th particle), routed to the owners below
        let mine: Vec<Body<D>> = (me..all.len()).step_by(size).map(|i| body_of(&all, i)).collect();
        let mut d = Self::prepare(comm, builder, &all)?;
        drop(all);
        let walls = d.blueprint.walls().to_vec();
        let carry = super::share_out::Carry {
            walls,
            ..Default::default()
        };
        d.share_out(mine, carry)?;
        d.initial_j = d.total_energy();
        Ok(d)
    }

    /// Continues the undivided system `sys` (e.g. restored from a checkpoint written on any
    /// number of ranks, [`Decomposed::gather_system`]) on the ranks of `comm`; `builder` is
    /// the scenario's (for the laws, species and settings). Every rank passes the same
    /// system. The particles, contact histories, walls, clock, last forces and energy ledger
    /// carry over bit for bit.
    ///
    /// # Errors
    /// As [`Decomposed::new`].
    pub fn resume(comm: C, mut builder: SystemBuilder<D>, sys: System<D>) -> Result<Self, DemError> {
        builder.take_particles();
        let (me, size) = (comm.rank(), comm.size());
        let p = &sys.particles;
        let mine: Vec<Body<D>> = (me..p.len()).step_by(size).map(|i| body_of(p, i)).collect();
        let mut d = Self::prepare(comm, builder, p)?;
        let t = sys.totals();
        let mut totals = vec![t.elastic_energy_j, t.wall_power_w, t.damping_power_w];
        if !d.walls_global {
            totals.extend(sys.walls.iter().flat_map(|w| w.force));
        }
        let carry = super::share_out::Carry {
            handover: sys.contact_handover(),
            owned_tags: mine.iter().map(|b| b.tag).collect(),
            walls: sys.walls.clone(),
            time: sys.time,
            step: sys.step_count,
            totals,
        };
        let ledger = *sys.ledger();
        // the share-out reads where the contacts' bodies are from the system it replaces,
        // and puts the whole carried state (forces included) into the new one
        d.sys = sys;
        d.stats.share_outs = 1;
        d.share_out(mine, carry)?;
        d.stats = DecompositionStats {
            share_outs: 1,
            migrated_in: 0,
            ..d.stats
        };
        d.initial_j = ledger.initial_j;
        if me == 0 {
            d.carried = [ledger.work_in_j, ledger.dissipated_j];
        }
        Ok(d)
    }

    /// A decomposition of `all`'s box over the ranks, before any share-out.
    fn prepare(comm: C, builder: SystemBuilder<D>, all: &crate::Particles<D>) -> Result<Self, DemError> {
        if D < 2 {
            return Err(invalid("a decomposed run needs dimension 2 or 3"));
        }
        let size = comm.size();
        let walls_global = size > 1
            && builder
                .walls()
                .iter()
                .any(|w| w.is_free() || matches!(w.motion, WallMotion::Servo(_)));
        if all.is_empty() {
            return Err(invalid("no particles to share out"));
        }
        let skin = builder.skin_m().unwrap_or(0.2 * all.min_radius());
        let global_box = *builder.simbox_ref();
        let halo = 2.0 * all.max_radius() + skin;
        // the longest axis of the box, or of the particles where the box is open
        let ext = |c: usize| -> (f64, f64) {
            let (lo, hi) = (global_box.lo[c], global_box.hi[c]);
            if lo.is_finite() && hi.is_finite() {
                (lo, hi)
            } else {
                let a = all.pos[c].iter().copied().fold(f64::INFINITY, f64::min);
                let b = all.pos[c].iter().copied().fold(f64::NEG_INFINITY, f64::max);
                (lo.max(a), hi.min(b.max(a + halo)))
            }
        };
        let axis = (0..D)
            .max_by(|&a, &b| {
                let (ea, eb) = (ext(a), ext(b));
                (ea.1 - ea.0).total_cmp(&(eb.1 - eb.0)).then(b.cmp(&a))
            })
            .unwrap_or(0);
        let (lo, hi) = ext(axis);
        let slabs = Slabs::equal(axis, lo, hi, global_box.periodic[axis], halo, size).map_err(invalid)?;
        Ok(Decomposed {
            comm,
            sys: builder.clone().build_empty_like()?,
            blueprint: builder,
            global_box,
            slabs,
            skin,
            send: Vec::new(),
            ref_pos: Vec::new(),
            carried: [0.0; 2],
            initial_j: 0.0,
            every: 0,
            last_share_step: 0,
            lanes: true,
            drop_history: false,
            walls_global,
            stats: DecompositionStats::default(),
        })
    }
}

trait EmptyLike<const D: usize> {
    fn build_empty_like(self) -> Result<System<D>, DemError>;
}

impl<const D: usize> EmptyLike<D> for SystemBuilder<D> {
    /// A placeholder system (one particle far away) until the first share-out.
    fn build_empty_like(mut self) -> Result<System<D>, DemError> {
        let s = self.species().len().saturating_sub(1) as u16;
        self.walls_mut().clear();
        self.simbox(SimBox::open());
        self.dt(if self.dt_s() > 0.0 { self.dt_s() } else { 1.0 });
        self.add_particle([0.0; D], [0.0; D], 1.0, s, Some(1.0));
        self.build()
    }
}

pub(super) fn body_of<const D: usize>(p: &crate::Particles<D>, i: usize) -> Body<D> {
    let (omega, torque) = match p.rot.as_ref() {
        Some(r) => (
            std::array::from_fn(|c| r.omega[c].get(i).copied().unwrap_or(0.0)),
            std::array::from_fn(|c| r.torque[c].get(i).copied().unwrap_or(0.0)),
        ),
        None => ([0.0; 3], [0.0; 3]),
    };
    Body {
        tag: p.tag[i],
        species: p.species[i],
        fixed: p.inv_mass[i] == 0.0,
        radius: p.radius[i],
        mass: p.mass[i],
        pos: std::array::from_fn(|c| p.pos[c][i]),
        vel: std::array::from_fn(|c| p.vel[c][i]),
        force: std::array::from_fn(|c| p.force[c][i]),
        omega,
        torque,
    }
}

impl<const D: usize, C: Comm> Decomposed<D, C> {
    /// This rank's local system: its owned particles, then its ghosts.
    pub fn local(&self) -> &System<D> {
        &self.sys
    }

    /// The transport.
    pub fn comm(&self) -> &C {
        &self.comm
    }

    /// The current slabs.
    pub fn slabs(&self) -> &Slabs {
        &self.slabs
    }

    /// This rank's counters.
    pub fn stats(&self) -> DecompositionStats {
        self.stats
    }

    /// Shares the particles out anew at least every `steps` steps (0: only when a particle
    /// may have moved half a skin): more frequent load balance, and a way to make
    /// particles and contacts cross ranks often (tests).
    pub fn share_out_every(&mut self, steps: u64) {
        self.every = steps;
    }

    /// Evaluate frictional contacts on vector lanes (default) or pair by pair.
    pub fn set_frictional_lanes(&mut self, on: bool) {
        self.lanes = on;
        self.sys.set_frictional_lanes(on);
    }

    /// For tests that must be able to fail: share-outs drop the contacts' history instead
    /// of carrying it (a contact that crosses ranks then restarts from zero).
    pub fn drop_history_at_share_out(&mut self, drop: bool) {
        self.drop_history = drop;
    }

    /// Advances every rank by `steps` time steps.
    ///
    /// # Errors
    /// As [`System::step`]: when any rank's step fails, every rank stops at that step (the
    /// others with a message naming the rank).
    pub fn advance(&mut self, steps: u64) -> Result<(), DemError> {
        for _ in 0..steps {
            self.step()?;
        }
        Ok(())
    }

    /// One time step on every rank, the ghosts' update and, when due, a share-out.
    pub fn step(&mut self) -> Result<(), DemError> {
        let res = if self.walls_global {
            let comm = &self.comm;
            self.sys.step_with_walls(&mut |walls| sum_walls(comm, walls))
        } else {
            self.sys.step()
        };
        // one reduction: did a rank fail, how far may a particle have moved by the next step
        let mut v = [
            if res.is_err() {
                1.0 + self.comm.rank() as f64
            } else {
                0.0
            },
            if res.is_ok() { self.predicted_travel() } else { 0.0 },
        ];
        self.comm.max(&mut v);
        res?;
        if v[0] > 0.0 {
            return Err(invalid(format!(
                "rank {} stopped with an error at step {} (its own message is on its output); every rank stops",
                v[0] as usize - 1,
                self.sys.step_count
            )));
        }
        self.update_ghosts();
        let due = self.every > 0 && self.sys.step_count - self.last_share_step >= self.every;
        if v[1] >= 0.5 * self.skin || due {
            self.redistribute()?;
        }
        Ok(())
    }

    /// The largest distance an owned particle may be from its place at the last share-out
    /// after the next step's drift: |x − x₀| + dt(|v| + dt/2 |F/m + g|) [m].
    fn predicted_travel(&self) -> f64 {
        let p = &self.sys.particles;
        let dt = self.sys.dt;
        let g = self.sys.gravity.at(self.sys.time);
        let (l, il) = (
            self.global_box.periodic_lengths(),
            self.global_box.inverse_periodic_lengths(),
        );
        let mut worst: f64 = 0.0;
        for (i, x0) in self.ref_pos.iter().enumerate() {
            let (mut d2, mut v2, mut a2) = (0.0, 0.0, 0.0);
            for c in 0..D {
                let mut d = p.pos[c][i] - x0[c];
                if c != self.slabs.axis {
                    d = crate::simbox::min_image(d, l[c], il[c]);
                }
                d2 += d * d;
                v2 += p.vel[c][i] * p.vel[c][i];
                let a = p.force[c][i] * p.inv_mass[i] + g[c];
                a2 += a * a;
            }
            worst = worst.max(d2.sqrt() + dt * (v2.sqrt() + 0.5 * dt * a2.sqrt()));
        }
        worst
    }

    /// Sends the owned particles' state to the ranks that hold them as ghosts.
    pub(super) fn update_ghosts(&mut self) {
        let size = self.comm.size();
        let w = update_words(D);
        let axis = self.slabs.axis;
        let sends: Vec<Vec<u64>> = (0..size)
            .map(|r| {
                let mut out = Vec::with_capacity(self.send[r].len() * w);
                for &(k, shift) in &self.send[r] {
                    let mut b = body_of(&self.sys.particles, k as usize);
                    b.pos[axis] += shift;
                    b.push_update(&mut out);
                }
                out
            })
            .collect();
        let got = self.comm.exchange(sends);
        let p = &mut self.sys.particles;
        let mut slot = self.ref_pos.len();
        for words in &got {
            for rec in words.chunks_exact(w) {
                let mut b = Body::<D> {
                    tag: 0,
                    species: 0,
                    fixed: false,
                    radius: 0.0,
                    mass: 0.0,
                    pos: [0.0; D],
                    vel: [0.0; D],
                    force: [0.0; D],
                    omega: [0.0; 3],
                    torque: [0.0; 3],
                };
                b.read_update(rec);
                write_state(p, slot, &b);
                slot += 1;
            }
        }
        debug_assert_eq!(slot, p.len());
    }
}

/// Each wall's force and stiffness summed over the ranks, on every rank.
pub(super) fn sum_walls<const D: usize, C: Comm>(comm: &C, walls: &mut [crate::Wall<D>]) {
    let mut v: Vec<f64> = walls
        .iter()
        .flat_map(|w| w.force.into_iter().chain(std::iter::once(w.stiffness)))
        .collect();
    comm.sum(&mut v);
    for (w, s) in walls.iter_mut().zip(v.chunks_exact(D + 1)) {
        w.force = std::array::from_fn(|c| s[c]);
        w.stiffness = s[D];
    }
}

pub(super) fn write_state<const D: usize>(p: &mut crate::Particles<D>, i: usize, b: &Body<D>) {
    for c in 0..D {
        p.pos[c][i] = b.pos[c];
        p.vel[c][i] = b.vel[c];
        p.force[c][i] = b.force[c];
    }
    if let Some(r) = p.rot.as_mut() {
        for c in 0..3 {
            if let Some(w) = r.omega[c].get_mut(i) {
                *w = b.omega[c];
            }
            if let Some(t) = r.torque[c].get_mut(i) {
                *t = b.torque[c];
            }
        }
    }
}
