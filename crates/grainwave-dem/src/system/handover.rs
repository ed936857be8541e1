//! What one rank of a decomposed run ([`crate::domain`]) hands to the others when the
//! particles are shared out anew, and reads back: the contacts' tangential state keyed by
//! the particles' ids (as LAMMPS's `fix neigh/history` carries it with the atoms), the
//! powers of the last force evaluation, and the energies of the particles it owns.
use super::System;
use std::collections::HashMap;

/// The state a contact carries from step to step: the elastic tangential force F_t on the
/// first body [N], the contact radius (or overlap, for linear contacts) a [m] and the
/// non-conservative force G on the first body [N] (see `forces::frictional::History`).
/// Frictionless damped contacts carry G only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactState<const D: usize> {
    /// elastic tangential force on the first body [N]
    pub ft: [f64; D],
    /// contact radius or overlap at the last step [m] (0: apart)
    pub a: f64,
    /// non-conservative force on the first body at the last step [N]
    pub g: [f64; D],
}

impl<const D: usize> ContactState<D> {
    /// The same contact seen from its other body (forces reversed).
    pub fn flipped(self) -> Self {
        ContactState {
            ft: self.ft.map(|x| -x),
            a: self.a,
            g: self.g.map(|x| -x),
        }
    }

    fn is_clear(&self) -> bool {
        self.a == 0.0 && self.ft == [0.0; D] && self.g == [0.0; D]
    }
}

/// Contact states keyed by ids: pairs by (smaller id, larger id), seen from the body of the
/// smaller id; wall contacts by (wall index, particle id). Only contacts whose state is not
/// clear are listed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactHandover<const D: usize> {
    /// (smaller id, larger id, state seen from the smaller id's body)
    pub pairs: Vec<(u64, u64, ContactState<D>)>,
    /// (wall index, particle id, state)
    pub walls: Vec<(u32, u64, ContactState<D>)>,
}

impl<const D: usize> System<D> {
    /// The particles this system owns: all of them, or those before its ghosts
    /// ([`crate::SystemBuilder::ghosts`]).
    pub fn owned(&self) -> usize {
        self.neighbors
            .owned
            .unwrap_or(self.particles.len())
            .min(self.particles.len())
    }

    /// The contacts' state keyed by particle ids ([`ContactHandover`]): the tangential
    /// history with friction, the dashpot force of frictionless damped contacts.
    pub fn contact_handover(&self) -> ContactHandover<D> {
        let tag = &self.particles.tag;
        let mut out = ContactHandover::default();
        let pl = &self.neighbors.pairs;
        let state = |h: &crate::forces::frictional::History<D>, q: usize| -> Option<ContactState<D>> {
            let s = ContactState {
                ft: h.ft.get(q).copied().unwrap_or([0.0; D]),
                a: h.a.get(q).copied().unwrap_or(0.0),
                g: h.g.get(q).copied().unwrap_or([0.0; D]),
            };
            (!s.is_clear()).then_some(s)
        };
        let (pairs, walls) = match self.history.as_ref() {
            Some(h) => (h, &self.wall_history),
            None => (&self.dashpot, &self.wall_dashpot),
        };
        for i in 0..self.particles.len() {
            for q in pl.start[i] as usize..pl.start[i + 1] as usize {
                let j = pl.j[q] as usize;
                if let Some(s) = state(pairs, q) {
                    let (ti, tj) = (tag[i], tag[j]);
                    out.pairs.push(if ti < tj {
                        (ti, tj, s)
                    } else {
                        (tj, ti, s.flipped())
                    });
                }
            }
        }
        for (w, (list, h)) in self.neighbors.walls.iter().zip(walls).enumerate() {
            for (q, &i) in list.i.iter().enumerate() {
                if let Some(s) = state(h, q) {
                    out.walls.push((w as u32, tag[i as usize], s));
                }
            }
        }
        out
    }

    /// Writes contact states into this system's lists by the particles' ids (the inverse of
    /// [`System::contact_handover`]); contacts not listed stay clear. Returns how many
    /// contacts took a state.
    pub fn attach_contacts(
        &mut self,
        pairs: &HashMap<(u64, u64), ContactState<D>>,
        walls: &HashMap<(u32, u64), ContactState<D>>,
    ) -> usize {
        let tag = &self.particles.tag;
        let pl = &self.neighbors.pairs;
        let frictional = self.history.is_some();
        let (ph, wh) = match self.history.as_mut() {
            Some(h) => (h, &mut self.wall_history),
            None => (&mut self.dashpot, &mut self.wall_dashpot),
        };
        let put = |h: &mut crate::forces::frictional::History<D>, q: usize, s: ContactState<D>| {
            if frictional {
                h.fit(h.ft.len().max(q + 1));
                h.ft[q] = s.ft;
                h.a[q] = s.a;
            } else if h.g.len() <= q {
                h.fit(q + 1);
            }
            h.g[q] = s.g;
        };
        let mut n = 0;
        if !pairs.is_empty() {
            ph.fit(pl.len().max(ph.g.len()));
            for i in 0..self.particles.len() {
                for q in pl.start[i] as usize..pl.start[i + 1] as usize {
                    let (ti, tj) = (tag[i], tag[pl.j[q] as usize]);
                    let s = if ti < tj {
                        pairs.get(&(ti, tj)).copied()
                    } else {
                        pairs.get(&(tj, ti)).map(|s| s.flipped())
                    };
                    if let Some(s) = s {
                        put(ph, q, s);
                        n += 1;
                    }
                }
            }
        }
        if !walls.is_empty() {
            wh.resize_with(self.walls.len(), Default::default);
            for (w, (list, h)) in self.neighbors.walls.iter().zip(wh.iter_mut()).enumerate() {
                h.fit(list.i.len().max(h.g.len()));
                for (q, &i) in list.i.iter().enumerate() {
                    if let Some(s) = walls.get(&(w as u32, tag[i as usize])) {
                        put(h, q, *s);
                        n += 1;
                    }
                }
            }
        }
        n
    }

    /// Sets the totals of the last force evaluation that a rank which has just rebuilt its
    /// system takes over from the step before: the contacts' elastic energy [J], and the
    /// powers that the next step's trapezoids start from, of the driven walls on the
    /// particles and of the dashpots (and rolling resistance) [W]. The energy ledger then
    /// continues as if nothing had happened (only the sums over the ranks matter).
    pub fn set_last_totals(&mut self, elastic_energy_j: f64, wall_power_w: f64, damping_power_w: f64) {
        self.totals.elastic_energy_j = elastic_energy_j;
        self.totals.wall_power_w = wall_power_w;
        self.totals.damping_power_w = damping_power_w;
    }

    /// Sets the energy ledger (a system assembled from the ranks of a decomposed run takes
    /// the run's: [`crate::domain::Decomposed::gather_system`]).
    pub fn set_ledger(&mut self, ledger: super::EnergyLedger) {
        self.ledger = ledger;
    }

    /// This rank's share of the total energy [J]: the kinetic (translational and rotational)
    /// and gravitational energy of the particles it owns, the free walls' energy, and its
    /// share of the contacts' elastic energy (half of each contact with a ghost). Summed over
    /// the ranks: [`System::total_energy`] of the undivided system.
    pub fn owned_energy(&self) -> f64 {
        let p = &self.particles;
        let n = self.owned();
        let mut ke = 0.0;
        for c in 0..D {
            for i in 0..n {
                if p.inv_mass[i] != 0.0 {
                    ke += p.mass[i] * p.vel[c][i] * p.vel[c][i];
                }
            }
        }
        if let Some(r) = p.rot.as_ref() {
            for &c in crate::particles::Rotation::components(D) {
                for i in 0..n {
                    if p.inv_mass[i] != 0.0 {
                        ke += r.inertia[i] * r.omega[c][i] * r.omega[c][i];
                    }
                }
            }
        }
        0.5 * ke + self.totals.elastic_energy_j + self.gravity_energy() + self.wall_energy()
    }
}
