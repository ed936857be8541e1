//! Share-outs: slabs rebalanced, particles to their owners, contact histories to the owners
//! of both bodies, ghosts chosen anew, and each rank's new local system.
use super::Comm;
use super::decomposed::{Decomposed, body_of, sum_walls, write_state};
use super::pack::{Body, WALL_FLAG, body_words, contact_words, push_contact, read_contact};
use crate::{ContactHandover, ContactState, DemError, SimBox, System, Wall};
use std::collections::{HashMap, HashSet};

/// What the step before a share-out leaves to the next local system.
#[derive(Default)]
pub(super) struct Carry<const D: usize> {
    /// the contacts' states of the old local system
    pub handover: ContactHandover<D>,
    /// the ids of the particles it owned
    pub owned_tags: Vec<u64>,
    /// the walls as they are now
    pub walls: Vec<Wall<D>>,
    /// clock
    pub time: f64,
    /// steps so far
    pub step: u64,
    /// the last evaluation's elastic energy, wall and damping power, and (unless every rank
    /// carries the walls' whole force) the wall forces, summed over the ranks
    pub totals: Vec<f64>,
}

/// Contact states received at a share-out, keyed as [`System::attach_contacts`] takes them.
type States<const D: usize> = (
    HashMap<(u64, u64), ContactState<D>>,
    HashMap<(u32, u64), ContactState<D>>,
);

impl<const D: usize, C: Comm> Decomposed<D, C> {
    /// Shares out the current state anew (see the module docs).
    pub(super) fn redistribute(&mut self) -> Result<(), DemError> {
        let p = &self.sys.particles;
        let owned = self.sys.owned();
        let mine: Vec<Body<D>> = (0..owned).map(|i| body_of(p, i)).collect();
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
        let carry = Carry {
            handover: self.sys.contact_handover(),
            owned_tags: p.tag[..owned].to_vec(),
            walls,
            time: self.sys.time,
            step: self.sys.step_count,
            totals,
        };
        self.share_out(mine, carry)
    }

    /// Routes `mine` (and the contacts of the particles it owned) to their owners under
    /// rebalanced slabs and builds this rank's new local system.
    pub(super) fn share_out(&mut self, mine: Vec<Body<D>>, carry: Carry<D>) -> Result<(), DemError> {
        self.rebalance(&mine);
        // where the local particles (owned and ghosts) go
        let p = &self.sys.particles;
        let axis = self.slabs.axis;
        let owner_of: HashMap<u64, usize> =
            if carry.handover.pairs.is_empty() && carry.handover.walls.is_empty() {
                HashMap::new()
            } else {
                (0..p.len())
                    .map(|i| (p.tag[i], self.slabs.owner(p.pos[axis][i])))
                    .collect()
            };
        let bodies = self.route_bodies(mine);
        let states = self.route_contacts(&carry, &owner_of);
        let local_box = self.local_box();
        let bodies = hilbert_sorted(bodies, &local_box);
        let ghosts = self.pick_ghosts(&bodies);
        let first = self.stats.share_outs == 0;
        let built = self.build_local(&bodies, &ghosts, local_box, carry, &states);
        // a rank whose build fails (say, a particle outside a wall) stops every rank here,
        // before the others wait in the next step's messages
        let mut failed = [if built.is_err() {
            1.0 + self.comm.rank() as f64
        } else {
            0.0
        }];
        self.comm.max(&mut failed);
        let sys = built?;
        if failed[0] > 0.0 {
            return Err(super::decomposed::invalid(format!(
                "rank {} could not build its share of the system at step {} (its own message is on its output); every rank stops",
                failed[0] as usize - 1,
                sys.step_count
            )));
        }
        self.ref_pos = bodies.iter().map(|b| b.pos).collect();
        self.stats.owned = bodies.len();
        self.stats.ghosts = ghosts.len();
        self.stats.share_outs += 1;
        self.last_share_step = sys.step_count;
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

    /// Follows the particles at the open ends of the axis and moves the slab boundaries to
    /// equal counts.
    fn rebalance(&mut self, mine: &[Body<D>]) {
        let axis = self.slabs.axis;
        let finite = self.global_box.lo[axis].is_finite() && self.global_box.hi[axis].is_finite();
        if !(self.slabs.periodic || finite) {
            let mut e = [f64::NEG_INFINITY, f64::NEG_INFINITY];
            for b in mine {
                e[0] = e[0].max(-b.pos[axis]);
                e[1] = e[1].max(b.pos[axis]);
            }
            self.comm.max(&mut e);
            self.slabs.lo = self.global_box.lo[axis].max(-e[0]);
            self.slabs.hi = self.global_box.hi[axis].min(e[1].max(-e[0] + self.slabs.halo));
        }
        let mut counts = vec![0.0; self.slabs.bins()];
        for b in mine {
            counts[self.slabs.bin(b.pos[axis])] += 1.0;
        }
        self.comm.sum(&mut counts);
        self.slabs.balance(&counts);
    }

    /// Sends each particle to its owner; returns those this rank owns now, by id.
    fn route_bodies(&mut self, mine: Vec<Body<D>>) -> Vec<Body<D>> {
        let (size, me, axis) = (self.comm.size(), self.comm.rank(), self.slabs.axis);
        let mut sends = vec![Vec::new(); size];
        for mut b in mine {
            b.pos[axis] = self.slabs.wrap(b.pos[axis]);
            b.push(&mut sends[self.slabs.owner(b.pos[axis])]);
        }
        let got = self.comm.exchange(sends);
        let mut bodies: Vec<Body<D>> = Vec::new();
        for (r, words) in got.iter().enumerate() {
            for rec in words.chunks_exact(body_words(D)) {
                bodies.push(Body::read(rec));
                if r != me && self.stats.share_outs > 0 {
                    self.stats.migrated_in += 1;
                }
            }
        }
        bodies.sort_by_key(|b| b.tag);
        bodies
    }

    /// Sends each contact's state from the owner of its smaller id to the new owners of both
    /// bodies (wall contacts to the particle's owner); returns those received.
    fn route_contacts(&self, carry: &Carry<D>, owner_of: &HashMap<u64, usize>) -> States<D> {
        let mut sends = vec![Vec::new(); self.comm.size()];
        if !self.drop_history {
            let owned: HashSet<u64> = carry.owned_tags.iter().copied().collect();
            for (a, b, s) in &carry.handover.pairs {
                if !owned.contains(a) {
                    continue;
                }
                let (ra, rb) = (owner_of[a], owner_of[b]);
                push_contact(*a, *b, s, &mut sends[ra]);
                if rb != ra {
                    push_contact(*a, *b, s, &mut sends[rb]);
                }
            }
            for (w, t, s) in &carry.handover.walls {
                push_contact(*w as u64 | WALL_FLAG, *t, s, &mut sends[owner_of[t]]);
            }
        }
        let got = self.comm.exchange(sends);
        let mut states: States<D> = Default::default();
        for rec in got.iter().flat_map(|w| w.chunks_exact(contact_words(D))) {
            let (a, b, s) = read_contact::<D>(rec);
            if a & WALL_FLAG != 0 {
                states.1.insert(((a & 0xffff_ffff) as u32, b), s);
            } else {
                states.0.insert((a, b), s);
            }
        }
        states
    }

    /// This rank's box: the global one, its slab plus halo and a skin along the axis (not
    /// periodic there: the images are ghosts).
    fn local_box(&self) -> SimBox<D> {
        let axis = self.slabs.axis;
        let (lo, hi) = self.slabs.local_extent(self.comm.rank(), self.skin);
        let mut b = self.global_box;
        b.lo[axis] = lo;
        b.hi[axis] = hi;
        b.periodic[axis] = false;
        b
    }

    /// Chooses where each owned particle is a ghost (kept for the per-step updates), sends
    /// them, and returns the ghosts received, by sending rank.
    fn pick_ghosts(&mut self, bodies: &[Body<D>]) -> Vec<Body<D>> {
        let (size, me, axis) = (self.comm.size(), self.comm.rank(), self.slabs.axis);
        self.send = vec![Vec::new(); size];
        let mut sends = vec![Vec::new(); size];
        for (k, b) in bodies.iter().enumerate() {
            let (send, slabs) = (&mut self.send, &self.slabs);
            slabs.ghost_targets(me, b.pos[axis], |r, shift| {
                send[r].push((k as u32, shift));
                let mut g = *b;
                g.pos[axis] += shift;
                g.push(&mut sends[r]);
            });
        }
        let got = self.comm.exchange(sends);
        got.iter()
            .flat_map(|w| w.chunks_exact(body_words(D)))
            .map(Body::read)
            .collect()
    }

    /// Builds the local system of `bodies` and `ghosts` and puts the carried state into it.
    fn build_local(
        &mut self,
        bodies: &[Body<D>],
        ghosts: &[Body<D>],
        local_box: SimBox<D>,
        carry: Carry<D>,
        states: &States<D>,
    ) -> Result<System<D>, DemError> {
        let mut b = self.blueprint.clone();
        *b.walls_mut() = carry.walls.clone();
        b.simbox(local_box).skin(self.skin).ghosts(ghosts.len());
        for (k, body) in bodies.iter().chain(ghosts).enumerate() {
            b.add_particle(body.pos, body.vel, body.radius, body.species, Some(body.mass));
            b.set_particle_id(k, body.tag);
            if body.fixed {
                b.fix_particle(k);
            }
        }
        let mut sys = b.build()?;
        sys.time = carry.time;
        sys.step_count = carry.step;
        sys.set_frictional_lanes(self.lanes);
        if self.stats.share_outs == 0 {
            return Ok(sys);
        }
        // the state of the step that just ended, forces included (the build's setup
        // evaluation has the stored springs but not the step's velocities)
        self.stats.contacts_attached += sys.attach_contacts(&states.0, &states.1) as u64;
        for (k, body) in bodies.iter().chain(ghosts).enumerate() {
            write_state(&mut sys.particles, k, body);
        }
        let t = &carry.totals;
        let w = if self.comm.rank() == 0 { 1.0 } else { 0.0 };
        sys.set_last_totals(w * t[0], w * t[1], w * t[2]);
        for (k, (wall, old)) in sys.walls.iter_mut().zip(&carry.walls).enumerate() {
            if self.walls_global {
                // every rank carries the walls' whole force and stiffness
                wall.force = old.force;
                wall.stiffness = old.stiffness;
            } else {
                wall.force = std::array::from_fn(|c| w * t[3 + k * D + c]);
            }
        }
        Ok(sys)
    }
}

/// The bodies along a Hilbert curve through `bx` (partners near in space near in memory).
fn hilbert_sorted<const D: usize>(bodies: Vec<Body<D>>, bx: &SimBox<D>) -> Vec<Body<D>> {
    let mut tmp = crate::Particles::<D>::new();
    for b in &bodies {
        tmp.push(b.pos, b.vel, b.radius, b.mass, b.species);
    }
    let perm = crate::neighbor::order::hilbert_order(&tmp, bx);
    perm.iter().map(|&k| bodies[k as usize]).collect()
}
