//! The decomposed run: a rank's local system, its ghosts, and the share-outs.
use super::Comm;
use super::pack::{Body, body_words, contact_words, push_contact, read_contact, update_words};
use super::slabs::Slabs;
use crate::{ContactState, DemError, SimBox, System, SystemBuilder, WallMotion};
use std::collections::HashMap;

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
    comm: C,
    blueprint: SystemBuilder<D>,
    global_box: SimBox<D>,
    slabs: Slabs,
    skin: f64,
    sys: System<D>,
    /// per destination rank: (owned slot, shift along the axis) of the ghosts it holds
    send: Vec<Vec<(u32, f64)>>,
    /// owned positions at the last share-out
    ref_pos: Vec<[f64; D]>,
    carried: [f64; 2],
    initial_j: f64,
    every: u64,
    last_share_step: u64,
    lanes: bool,
    drop_history: bool,
    /// free or servo walls: each step sums the walls' forces over the ranks inside the step
    /// (every rank's walls then carry the whole force)
    walls_global: bool,
    stats: DecompositionStats,
}

fn invalid(m: impl Into<String>) -> DemError {
    DemError::invalid("ranks", m)
}

impl<const D: usize, C: Comm> Decomposed<D, C> {
    /// Shares out the system that `builder` would build. Every rank passes the same builder
    /// (each keeps the particles it owns).
    ///
    /// # Errors
    /// As [`SystemBuilder::build`]; also when the box cannot be split over the ranks.
    pub fn new(comm: C, mut builder: SystemBuilder<D>) -> Result<Self, DemError> {
        if D < 2 {
            return Err(invalid("a decomposed run needs dimension 2 or 3"));
        }
        let size = comm.size();
        let walls_global = size > 1
            && builder
                .walls()
                .iter()
                .any(|w| w.is_free() || matches!(w.motion, WallMotion::Servo(_)));
        let all = builder.take_particles();
        let n = all.len();
        if n == 0 {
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
        let me = comm.rank();
        // a disjoint first split (every size-th particle), routed to the owners below
        let mine: Vec<Body<D>> = (me..n).step_by(size).map(|i| body_of(&all, i)).collect();
        drop(all);
        let mut d = Decomposed {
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
        };
        let walls = d.blueprint.walls().to_vec();
        d.share_out(
            mine,
            Default::default(),
            Default::default(),
            walls,
            0.0,
            0,
            Vec::new(),
        )?;
        d.initial_j = d.total_energy();
        Ok(d)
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

fn body_of<const D: usize>(p: &crate::Particles<D>, i: usize) -> Body<D> {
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
    fn update_ghosts(&mut self) {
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

    /// Shares out the current state anew (see the module docs).
    fn redistribute(&mut self) -> Result<(), DemError> {
        let p = &self.sys.particles;
        let owned = self.sys.owned();
        let mine: Vec<Body<D>> = (0..owned).map(|i| body_of(p, i)).collect();
        let handover = self.sys.contact_handover();
        let walls = self.sys.walls.clone();
        let t = self.sys.totals();
        // the last evaluation's totals and wall forces, summed: rank 0 takes them over
        let mut totals = vec![t.elastic_energy_j, t.wall_power_w, t.damping_power_w];
        if !self.walls_global {
            totals.extend(walls.iter().flat_map(|w| w.force));
        }
        self.comm.sum(&mut totals);
        let ledger = self.sys.ledger();
        self.carried[0] += ledger.work_in_j;
        self.carried[1] += ledger.dissipated_j;
        let (time, step) = (self.sys.time, self.sys.step_count);
        self.share_out(mine, handover, p.tag[..owned].to_vec(), walls, time, step, totals)
    }

    /// Routes `mine` (and the contacts of the particles `owned_tags`) to their owners under
    /// rebalanced slabs and builds this rank's new local system.
    #[allow(clippy::too_many_arguments)]
    fn share_out(
        &mut self,
        mine: Vec<Body<D>>,
        handover: crate::ContactHandover<D>,
        owned_tags: Vec<u64>,
        walls: Vec<crate::Wall<D>>,
        time: f64,
        step: u64,
        totals: Vec<f64>,
    ) -> Result<(), DemError> {
        let size = self.comm.size();
        let me = self.comm.rank();
        let axis = self.slabs.axis;
        // the open ends of the axis follow the particles
        let finite = self.global_box.lo[axis].is_finite() && self.global_box.hi[axis].is_finite();
        if !(self.slabs.periodic || finite) {
            let mut e = [f64::NEG_INFINITY, f64::NEG_INFINITY];
            for b in &mine {
                e[0] = e[0].max(-b.pos[axis]);
                e[1] = e[1].max(b.pos[axis]);
            }
            self.comm.max(&mut e);
            self.slabs.lo = self.global_box.lo[axis].max(-e[0]);
            self.slabs.hi = self.global_box.hi[axis].min(e[1].max(-e[0] + self.slabs.halo));
        }
        // load balance: equal counts per slab
        let mut counts = vec![0.0; self.slabs.bins()];
        for b in &mine {
            counts[self.slabs.bin(b.pos[axis])] += 1.0;
        }
        self.comm.sum(&mut counts);
        self.slabs.balance(&counts);
        // where the local particles (owned and ghosts) go
        let p = &self.sys.particles;
        let owner_of: HashMap<u64, usize> = if handover.pairs.is_empty() && handover.walls.is_empty() {
            HashMap::new()
        } else {
            (0..p.len())
                .map(|i| (p.tag[i], self.slabs.owner(p.pos[axis][i])))
                .collect()
        };
        let owned_set: std::collections::HashSet<u64> = owned_tags.iter().copied().collect();
        // 1. the particles to their new owners
        let bw = body_words(D);
        let mut sends = vec![Vec::new(); size];
        for mut b in mine {
            b.pos[axis] = self.slabs.wrap(b.pos[axis]);
            b.push(&mut sends[self.slabs.owner(b.pos[axis])]);
        }
        let got = self.comm.exchange(sends);
        let mut bodies: Vec<Body<D>> = Vec::new();
        for (r, words) in got.iter().enumerate() {
            for rec in words.chunks_exact(bw) {
                bodies.push(Body::read(rec));
                if r != me && self.stats.share_outs > 0 {
                    self.stats.migrated_in += 1;
                }
            }
        }
        bodies.sort_by_key(|b| b.tag);
        // 2. the contacts: from the owner of the smaller id to the owners of both bodies
        let cw = contact_words(D);
        let mut sends = vec![Vec::new(); size];
        if !self.drop_history {
            for (a, b, s) in &handover.pairs {
                if !owned_set.contains(a) {
                    continue;
                }
                let (ra, rb) = (owner_of[a], owner_of[b]);
                push_contact(*a, *b, s, &mut sends[ra]);
                if rb != ra {
                    push_contact(*a, *b, s, &mut sends[rb]);
                }
            }
            for (w, t, s) in &handover.walls {
                // walls: the flag bit 63 tells them from pairs
                push_contact(*w as u64 | 1 << 63, *t, s, &mut sends[owner_of[t]]);
            }
        }
        let got = self.comm.exchange(sends);
        let mut pair_states: HashMap<(u64, u64), ContactState<D>> = HashMap::new();
        let mut wall_states: HashMap<(u32, u64), ContactState<D>> = HashMap::new();
        for words in &got {
            for rec in words.chunks_exact(cw) {
                let (a, b, s) = read_contact::<D>(rec);
                if a >> 63 == 1 {
                    wall_states.insert(((a & 0xffff_ffff) as u32, b), s);
                } else {
                    pair_states.insert((a, b), s);
                }
            }
        }
        // 3. the local order: along a Hilbert curve through the local box
        let (lo_ax, hi_ax) = self.slabs.local_extent(me, self.skin);
        let mut local_box = self.global_box;
        local_box.lo[axis] = lo_ax;
        local_box.hi[axis] = hi_ax;
        local_box.periodic[axis] = false;
        let mut tmp = crate::Particles::<D>::new();
        for b in &bodies {
            tmp.push(b.pos, b.vel, b.radius, b.mass, b.species);
        }
        let perm = crate::neighbor::order::hilbert_order(&tmp, &local_box);
        drop(tmp);
        let bodies: Vec<Body<D>> = perm.iter().map(|&k| bodies[k as usize]).collect();
        // 4. the ghosts
        self.send = vec![Vec::new(); size];
        let mut sends = vec![Vec::new(); size];
        for (k, b) in bodies.iter().enumerate() {
            let x = b.pos[axis];
            let (send, slabs) = (&mut self.send, &self.slabs);
            slabs.ghost_targets(me, x, |r, shift| {
                send[r].push((k as u32, shift));
                let mut g = *b;
                g.pos[axis] += shift;
                g.push(&mut sends[r]);
            });
        }
        let got = self.comm.exchange(sends);
        let mut ghosts: Vec<Body<D>> = Vec::new();
        for words in &got {
            ghosts.extend(words.chunks_exact(bw).map(Body::read));
        }
        // 5. the local system
        let mut b = self.blueprint.clone();
        let walls_then = walls.clone();
        *b.walls_mut() = walls;
        b.simbox(local_box).skin(self.skin).ghosts(ghosts.len());
        for (k, body) in bodies.iter().chain(&ghosts).enumerate() {
            b.add_particle(body.pos, body.vel, body.radius, body.species, Some(body.mass));
            b.set_particle_id(k, body.tag);
            if body.fixed {
                b.fix_particle(k);
            }
        }
        let mut sys = b.build()?;
        sys.time = time;
        sys.step_count = step;
        sys.set_frictional_lanes(self.lanes);
        let first = self.stats.share_outs == 0;
        if !first {
            // the state of the step that just ended, forces included (the build's setup
            // evaluation has the stored springs but not the step's velocities)
            self.stats.contacts_attached += sys.attach_contacts(&pair_states, &wall_states) as u64;
            for (k, body) in bodies.iter().chain(&ghosts).enumerate() {
                write_state(&mut sys.particles, k, body);
            }
            let w = if me == 0 { 1.0 } else { 0.0 };
            sys.set_last_totals(w * totals[0], w * totals[1], w * totals[2]);
            if self.walls_global {
                // every rank carries the walls' whole force and stiffness
                for (wall, old) in sys.walls.iter_mut().zip(&walls_then) {
                    wall.force = old.force;
                    wall.stiffness = old.stiffness;
                }
            } else {
                for (k, wall) in sys.walls.iter_mut().enumerate() {
                    wall.force = std::array::from_fn(|c| w * totals[3 + k * D + c]);
                }
            }
        }
        self.ref_pos = bodies.iter().map(|b| b.pos).collect();
        self.stats.owned = bodies.len();
        self.stats.ghosts = ghosts.len();
        self.stats.share_outs += 1;
        self.last_share_step = step;
        self.sys = sys;
        if first {
            // the build's forces on the ghosts lack their partners beyond the halo: the
            // owners' complete ones
            self.update_ghosts();
            if self.walls_global {
                sum_walls(&self.comm, &mut self.sys.walls);
            }
        }
        Ok(())
    }

    /// Σ over the ranks of [`System::owned_energy`]: the undivided system's total energy [J].
    pub fn total_energy(&self) -> f64 {
        // the free walls' energy once, on rank 0
        let walls = if self.comm.rank() == 0 {
            0.0
        } else {
            self.sys.wall_energy()
        };
        let mut e = [self.sys.owned_energy() - walls];
        self.comm.sum(&mut e);
        e[0]
    }

    /// The energy ledger of the whole run [J]: initial energy, work in, dissipated (summed
    /// over the ranks and over the local systems of every share-out).
    pub fn ledger(&self) -> crate::system::EnergyLedger {
        let l = self.sys.ledger();
        let mut v = [self.carried[0] + l.work_in_j, self.carried[1] + l.dissipated_j];
        self.comm.sum(&mut v);
        crate::system::EnergyLedger {
            initial_j: self.initial_j,
            work_in_j: v[0],
            dissipated_j: v[1],
        }
    }

    /// |E(t) − E(0) − W_in + D| [J] over the whole system.
    pub fn energy_error(&self) -> f64 {
        let e = self.total_energy();
        let l = self.ledger();
        (e - l.initial_j - l.work_in_j + l.dissipated_j).abs()
    }

    /// Each wall's force from all particles, summed over the ranks [N].
    pub fn wall_forces(&self) -> Vec<[f64; D]> {
        let mut v: Vec<f64> = self.sys.walls.iter().flat_map(|w| w.force).collect();
        if !self.walls_global {
            self.comm.sum(&mut v);
        }
        v.chunks_exact(D).map(|c| std::array::from_fn(|k| c[k])).collect()
    }

    /// Every particle's state on rank 0, sorted by id (`None` on the other ranks).
    pub fn gather(&self) -> Option<Vec<RankState<D>>> {
        let w = 1 + 2 * D + 3;
        let p = &self.sys.particles;
        let mut out = Vec::with_capacity(self.sys.owned() * w);
        for i in 0..self.sys.owned() {
            let b = body_of(p, i);
            out.push(b.tag);
            out.extend(b.pos.iter().chain(&b.vel).chain(&b.omega).map(|x| x.to_bits()));
        }
        let mut sends = vec![Vec::new(); self.comm.size()];
        sends[0] = out;
        let got = self.comm.exchange(sends);
        if self.comm.rank() != 0 {
            return None;
        }
        let mut all: Vec<RankState<D>> = got
            .iter()
            .flat_map(|words| words.chunks_exact(w))
            .map(|r| {
                let f = |k: usize| f64::from_bits(r[k]);
                RankState {
                    tag: r[0],
                    pos: std::array::from_fn(|c| self.global_box.wrap(c, f(1 + c))),
                    vel: std::array::from_fn(|c| f(1 + D + c)),
                    omega: std::array::from_fn(|c| f(1 + 2 * D + c)),
                }
            })
            .collect();
        all.sort_by_key(|s| s.tag);
        Some(all)
    }

    /// The contacts' tangential state over all ranks on rank 0, keyed by ids (`None`
    /// elsewhere): each pair once (from the owner of its smaller id).
    pub fn gather_contacts(&self) -> Option<crate::ContactHandover<D>> {
        let h = self.sys.contact_handover();
        let owned: std::collections::HashSet<u64> = self.sys.particles.tag[..self.sys.owned()]
            .iter()
            .copied()
            .collect();
        let mut out = Vec::new();
        for (a, b, s) in &h.pairs {
            if owned.contains(a) {
                push_contact(*a, *b, s, &mut out);
            }
        }
        for (w, t, s) in &h.walls {
            push_contact(*w as u64 | 1 << 63, *t, s, &mut out);
        }
        let mut sends = vec![Vec::new(); self.comm.size()];
        sends[0] = out;
        let got = self.comm.exchange(sends);
        if self.comm.rank() != 0 {
            return None;
        }
        let mut all = crate::ContactHandover::default();
        for rec in got.iter().flat_map(|w| w.chunks_exact(contact_words(D))) {
            let (a, b, s) = read_contact::<D>(rec);
            if a >> 63 == 1 {
                all.walls.push(((a & 0xffff_ffff) as u32, b, s));
            } else {
                all.pairs.push((a, b, s));
            }
        }
        all.pairs.sort_by_key(|x| (x.0, x.1));
        all.walls.sort_by_key(|x| (x.0, x.1));
        Some(all)
    }

    /// Per rank (on rank 0): particles owned, ghosts held, seconds waited in the transport.
    pub fn rank_report(&self) -> Option<Vec<[f64; 3]>> {
        let mine = [
            self.sys.owned() as f64,
            (self.sys.particles.len() - self.sys.owned()) as f64,
            self.comm.waited_s(),
        ];
        let mut sends = vec![Vec::new(); self.comm.size()];
        sends[0] = mine.iter().map(|x| x.to_bits()).collect();
        let got = self.comm.exchange(sends);
        (self.comm.rank() == 0).then(|| {
            got.iter()
                .map(|w| std::array::from_fn(|k| f64::from_bits(w[k])))
                .collect()
        })
    }
}

/// Each wall's force and stiffness summed over the ranks, on every rank.
fn sum_walls<const D: usize, C: Comm>(comm: &C, walls: &mut [crate::Wall<D>]) {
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

fn write_state<const D: usize>(p: &mut crate::Particles<D>, i: usize, b: &Body<D>) {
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
