//! The per-pair buffer of the threaded frictional loop ([`super::frictional_pairs`]): which
//! particles are clean (all their pairs in their own chunk) and which dirty, the buffer slots
//! of the pairs that touch a dirty particle, each dirty particle's incoming pairs, and the
//! gather that adds the buffered actions in the one-thread loop's order.
//!
//! The buffer holds 9 f64 per pair touching a dirty particle in 3-D ([`PairOut`]) and 4 bytes
//! per pair for the slot map; it is allocated only on a team of more than one thread.
use super::frictional_pairs::CHUNK;
use crate::neighbor::PairList;
use crate::particles::Rotation;
use crate::team::{Disjoint, Team};

/// Dirty particles per block of the gather.
const GATHER: usize = 512;

/// One contact's action on its two bodies: +f and `ti` on the first, −f and `tj` on the
/// second.
#[derive(Debug, Clone, Copy)]
pub struct PairOut<const D: usize> {
    /// total contact force on the first body [N]
    pub f: [f64; D],
    /// torque on the first body [N·m]
    pub ti: [f64; 3],
    /// torque on the second body [N·m]
    pub tj: [f64; 3],
}

impl<const D: usize> Default for PairOut<D> {
    fn default() -> Self {
        PairOut {
            f: [0.0; D],
            ti: [0.0; 3],
            tj: [0.0; 3],
        }
    }
}

/// Sums of one chunk.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Sums {
    pub(super) energy: f64,
    pub(super) dpow: f64,
    pub(super) step_j: f64,
    pub(super) max_ov: f64,
    /// touching contacts evaluated on lanes
    pub(super) lane_contacts: u64,
}

/// A pair with no buffer slot (both bodies clean).
pub(super) const DIRECT: u32 = u32::MAX;

/// Scratch of the threaded frictional loop, kept between steps (module docs).
#[derive(Debug, Clone, Default)]
pub struct FrictionWorkspace<const D: usize> {
    pub(super) sums: Vec<Sums>,
    /// per particle: every pair it is part of lies in its own chunk
    pub(super) clean: Vec<bool>,
    /// per pair: its slot in `out`, or [`DIRECT`]
    pub(super) slot: Vec<u32>,
    /// `chunk_slot[k]..chunk_slot[k+1]`: the slots of chunk k's pairs
    pub(super) chunk_slot: Vec<u32>,
    /// the actions of the slotted pairs, and whether each touched this evaluation
    pub(super) out: Vec<PairOut<D>>,
    pub(super) on: Vec<bool>,
    /// the dirty particles, ascending, and `dirty_start[m]..dirty_start[m+1]` indexing
    /// `dirty_q`: the slots of the pairs whose partner is `dirty[m]`, in list order (slots
    /// follow the list's order)
    dirty: Vec<u32>,
    dirty_start: Vec<u32>,
    dirty_q: Vec<u32>,
    /// (neighbour build, pairs, particles) the maps were made for
    made_for: Option<(u64, usize, usize)>,
    /// touching contacts evaluated on lanes so far ([`super::frictional_lanes`])
    pub(super) lane_contacts: u64,
}

impl<const D: usize> FrictionWorkspace<D> {
    /// Touching contacts the lanes have evaluated so far (a work count).
    pub fn lane_contacts(&self) -> u64 {
        self.lane_contacts
    }
}

impl<const D: usize> FrictionWorkspace<D> {
    /// Bytes held (capacities).
    pub fn bytes(&self) -> usize {
        self.out.capacity() * std::mem::size_of::<PairOut<D>>()
            + self.sums.capacity() * std::mem::size_of::<Sums>()
            + self.clean.capacity()
            + self.on.capacity()
            + (self.slot.capacity()
                + self.chunk_slot.capacity()
                + self.dirty.capacity()
                + self.dirty_start.capacity()
                + self.dirty_q.capacity())
                * 4
    }

    /// The clean/dirty split, the slots and the dirty particles' incoming pairs for `list`.
    pub(super) fn plan(&mut self, list: &PairList, n: usize, build: u64) {
        let key = (build, list.len(), n);
        if self.made_for == Some(key) {
            return;
        }
        let owner = |i: usize| list.start[i] as usize..list.start[i + 1] as usize;
        self.clean.clear();
        self.clean.resize(n, true);
        for i in 0..n {
            for &j in &list.j[owner(i)] {
                if j as usize / CHUNK != i / CHUNK {
                    self.clean[j as usize] = false;
                }
            }
        }
        self.slot.clear();
        self.slot.resize(list.len(), DIRECT);
        self.chunk_slot.clear();
        let mut next = 0u32;
        for i in 0..n {
            if i % CHUNK == 0 {
                self.chunk_slot.push(next);
            }
            for q in owner(i) {
                if !self.clean[i] || !self.clean[list.j[q] as usize] {
                    self.slot[q] = next;
                    next += 1;
                }
            }
        }
        self.chunk_slot.push(next);
        self.out.clear();
        self.out.resize(next as usize, PairOut::default());
        self.on.clear();
        self.on.resize(next as usize, false);
        // the dirty particles' incoming pairs (a counting sort on the partner)
        let mut index = vec![u32::MAX; n];
        self.dirty.clear();
        for p in (0..n).filter(|&p| !self.clean[p]) {
            index[p] = self.dirty.len() as u32;
            self.dirty.push(p as u32);
        }
        self.dirty_start.clear();
        self.dirty_start.resize(self.dirty.len() + 1, 0);
        for &j in &list.j {
            if let Some(&m) = index.get(j as usize).filter(|m| **m != u32::MAX) {
                self.dirty_start[m as usize + 1] += 1;
            }
        }
        for m in 0..self.dirty.len() {
            self.dirty_start[m + 1] += self.dirty_start[m];
        }
        let mut fill: Vec<u32> = self.dirty_start[..self.dirty.len()].to_vec();
        self.dirty_q.clear();
        self.dirty_q
            .resize(*self.dirty_start.last().unwrap_or(&0) as usize, 0);
        for (q, &j) in list.j.iter().enumerate() {
            let m = index[j as usize];
            if m != u32::MAX {
                // every pair of a dirty particle has a slot, in list order
                self.dirty_q[fill[m as usize] as usize] = self.slot[q];
                fill[m as usize] += 1;
            }
        }
        self.made_for = Some(key);
    }

    /// Pairs with a buffer slot and dirty particles, of the last plan (a work count).
    pub fn buffered(&self) -> (usize, usize) {
        (self.out.len(), self.dirty.len())
    }
}

/// Phase B (module docs): each dirty particle adds its incoming pairs' −f and `tj`, and its
/// own pairs' f and `ti`, in list order.
pub(super) fn gather<const D: usize>(
    team: &Team,
    list: &PairList,
    ws: &FrictionWorkspace<D>,
    force: &mut [Vec<f64>; D],
    torque: &mut [Vec<f64>; 3],
) {
    let fs: [Disjoint<f64>; D] = force.each_mut().map(|v| Disjoint::new(v));
    let ts: [Disjoint<f64>; 3] = torque.each_mut().map(|v| Disjoint::new(v));
    let comps = Rotation::components(D);
    let dirty = &ws.dirty;
    team.for_each(dirty.len().div_ceil(GATHER), |k| {
        for m in k * GATHER..((k + 1) * GATHER).min(dirty.len()) {
            let p = dirty[m] as usize;
            // SAFETY: particle p is dirty[m] for this m alone
            let mut fp: [f64; D] = std::array::from_fn(|c| unsafe { *fs[c].as_mut_ptr().add(p) });
            let mut tp = [0.0; 3];
            for &c in comps {
                tp[c] = unsafe { *ts[c].as_mut_ptr().add(p) };
            }
            // a dirty particle's own pairs all have slots, consecutive ones
            let (q0, q1) = (list.start[p] as usize, list.start[p + 1] as usize);
            let own = if q1 > q0 {
                ws.slot[q0] as usize..ws.slot[q0] as usize + (q1 - q0)
            } else {
                0..0
            };
            let incoming = &ws.dirty_q[ws.dirty_start[m] as usize..ws.dirty_start[m + 1] as usize];
            // incoming pairs before the own segment, the segment, incoming pairs after it
            let split = incoming.partition_point(|&s| (s as usize) < own.start);
            let add_in = |fp: &mut [f64; D], tp: &mut [f64; 3], s: u32| {
                let s = s as usize;
                if ws.on[s] {
                    let o = &ws.out[s];
                    for c in 0..D {
                        fp[c] -= o.f[c];
                    }
                    for &c in comps {
                        tp[c] += o.tj[c];
                    }
                }
            };
            for &s in &incoming[..split] {
                add_in(&mut fp, &mut tp, s);
            }
            for (o, _) in ws.out[own.clone()].iter().zip(&ws.on[own]).filter(|(_, on)| **on) {
                for c in 0..D {
                    fp[c] += o.f[c];
                }
                for &c in comps {
                    tp[c] += o.ti[c];
                }
            }
            for &s in &incoming[split..] {
                add_in(&mut fp, &mut tp, s);
            }
            for c in 0..D {
                unsafe { *fs[c].as_mut_ptr().add(p) = fp[c] };
            }
            for &c in comps {
                unsafe { *ts[c].as_mut_ptr().add(p) = tp[c] };
            }
        }
    });
}
