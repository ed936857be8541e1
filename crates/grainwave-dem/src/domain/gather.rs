//! What a decomposed run reports: sums over the ranks and states gathered on rank 0.
use super::Comm;
use super::decomposed::{Decomposed, RankState, body_of, write_state};
use super::pack::{Body, WALL_FLAG, body_words, contact_words, push_contact, read_contact};
use crate::{DemError, System};
use std::collections::HashMap;

impl<const D: usize, C: Comm> Decomposed<D, C> {
    /// Σ over the ranks of [`crate::System::owned_energy`]: the undivided system's total energy [J].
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
            push_contact(*w as u64 | WALL_FLAG, *t, s, &mut out);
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
            if a & WALL_FLAG != 0 {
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

    /// The whole system assembled on rank 0 (`None` on the others): every particle with its
    /// state and last forces, every contact's history, the walls, clock, last totals and the
    /// run's energy ledger, bit for bit, in an undivided [`System`] whose
    /// [`System::checkpoint`] continues on any number of ranks ([`Decomposed::resume`]) or on
    /// one process. Every rank calls it.
    ///
    /// # Errors
    /// As [`crate::SystemBuilder::build`] (on rank 0).
    pub fn gather_system(&self) -> Result<Option<System<D>>, DemError> {
        let p = &self.sys.particles;
        let mut out = Vec::with_capacity(self.sys.owned() * body_words(D));
        for i in 0..self.sys.owned() {
            let mut b = body_of(p, i);
            b.pos = std::array::from_fn(|c| self.global_box.wrap(c, b.pos[c]));
            b.push(&mut out);
        }
        let mut sends = vec![Vec::new(); self.comm.size()];
        sends[0] = out;
        let got = self.comm.exchange(sends);
        let contacts = self.gather_contacts();
        let t = self.sys.totals();
        let mut totals = vec![t.elastic_energy_j, t.wall_power_w, t.damping_power_w];
        totals.extend(self.sys.walls.iter().flat_map(|w| w.force));
        let mut sum = totals.clone();
        self.comm.sum(&mut sum);
        let ledger = self.ledger();
        let Some(contacts) = contacts else { return Ok(None) };
        let mut bodies: Vec<Body<D>> = got
            .iter()
            .flat_map(|w| w.chunks_exact(body_words(D)))
            .map(Body::read)
            .collect();
        bodies.sort_by_key(|b| b.tag);
        let mut b = self.blueprint.clone();
        *b.walls_mut() = self.sys.walls.clone();
        b.simbox(self.global_box).skin(self.skin);
        for (k, body) in bodies.iter().enumerate() {
            b.add_particle(body.pos, body.vel, body.radius, body.species, Some(body.mass));
            b.set_particle_id(k, body.tag);
            if body.fixed {
                b.fix_particle(k);
            }
        }
        let mut sys = b.build()?;
        sys.time = self.sys.time;
        sys.step_count = self.sys.step_count;
        sys.set_frictional_lanes(self.lanes);
        let pairs: HashMap<(u64, u64), crate::ContactState<D>> =
            contacts.pairs.iter().map(|(a, b, s)| ((*a, *b), *s)).collect();
        let walls: HashMap<(u32, u64), crate::ContactState<D>> =
            contacts.walls.iter().map(|(w, t, s)| ((*w, *t), *s)).collect();
        sys.attach_contacts(&pairs, &walls);
        // the bodies went in by id; the build may have sorted them along a Hilbert curve
        let slot: HashMap<u64, usize> = (0..sys.particles.len())
            .map(|i| (sys.particles.tag[i], i))
            .collect();
        for body in &bodies {
            write_state(&mut sys.particles, slot[&body.tag], body);
        }
        let tot = if self.walls_global { &totals } else { &sum };
        sys.set_last_totals(sum[0], sum[1], sum[2]);
        for (k, w) in sys.walls.iter_mut().enumerate() {
            w.force = std::array::from_fn(|c| tot[3 + k * D + c]);
        }
        sys.set_ledger(ledger);
        Ok(Some(sys))
    }
}
