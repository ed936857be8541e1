//! Contact events: every touch and release of a pair or of a particle and a wall, with the
//! duration, the largest overlap and the largest force of each.
use super::interp::{crossing_time, parabolic_peak};
use crate::System;
use wide::f64x4;

/// One of the two bodies of a contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Body {
    /// a particle, by its id
    Particle(u32),
    /// a wall, by its index
    Wall(usize),
}

/// One contact from first touch to release.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactEvent {
    /// first body (the particle with the smaller id for pairs)
    pub a: Body,
    /// second body
    pub b: Body,
    /// first-touch time [s] (0 for contacts present at the start)
    pub touch_s: f64,
    /// release time [s]; `None` while still touching
    pub release_s: Option<f64>,
    /// true when the bodies already touched at t = 0
    pub initial: bool,
    /// largest overlap [m]
    pub max_overlap_m: f64,
    /// largest total normal force [N]
    pub max_force_n: f64,
}

impl ContactEvent {
    /// Duration [s], if released.
    pub fn duration_s(&self) -> Option<f64> {
        self.release_s.map(|r| r - self.touch_s)
    }
}

/// History of one contact in progress (for the parabolic peak refinement).
#[derive(Debug, Clone, Copy)]
struct Active {
    /// pair or candidate index in its list
    q: u32,
    /// event index
    event: u32,
    ov2: f64,
    f1: f64,
    f2: f64,
}

/// The contacts of one list (the pairs, or one wall's candidates): each one's overlap at
/// the previous step, whether it is in contact, and the few in contact in detail.
#[derive(Debug, Clone, Default)]
struct ListTracker {
    ov1: Vec<f64>,
    /// 1.0 in contact, 0.0 apart (a float, for the SIMD scan)
    touching: Vec<f64>,
    active: Vec<Active>,
}

impl ListTracker {
    fn remap(&mut self, map: &[u32]) {
        let old_ov = std::mem::take(&mut self.ov1);
        self.ov1 = map
            .iter()
            .map(|&m| {
                if m == u32::MAX {
                    f64::NEG_INFINITY
                } else {
                    old_ov[m as usize]
                }
            })
            .collect();
        let mut inverse = vec![u32::MAX; old_ov.len()];
        for (new, &old) in map.iter().enumerate() {
            if old != u32::MAX {
                inverse[old as usize] = new as u32;
            }
        }
        self.touching = vec![0.0; map.len()];
        // a contact whose pair left the list has ended (it was beyond the skin)
        self.active.retain_mut(|a| {
            let new = inverse.get(a.q as usize).copied().unwrap_or(u32::MAX);
            a.q = new;
            new != u32::MAX
        });
        for a in &self.active {
            self.touching[a.q as usize] = 1.0;
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn start(
        &mut self,
        events: &mut Vec<ContactEvent>,
        q: usize,
        ov: &[f64],
        force: &[f64],
        (t0, dt): (f64, f64),
        initial: bool,
        bodies: &impl Fn(usize) -> (Body, Body),
    ) {
        self.touching[q] = 1.0;
        let o1 = self.ov1[q];
        let touch = if initial || !o1.is_finite() {
            t0
        } else {
            crossing_time(t0, dt, o1, ov[q], 0.0)
        };
        let (a, b) = bodies(q);
        events.push(ContactEvent {
            a,
            b,
            touch_s: touch,
            release_s: None,
            initial,
            max_overlap_m: ov[q],
            max_force_n: force[q],
        });
        // f1 = NaN marks "touched this step": its history starts next step
        self.active.push(Active {
            q: q as u32,
            event: (events.len() - 1) as u32,
            ov2: o1,
            f1: f64::NAN,
            f2: 0.0,
        });
    }

    /// Reads overlaps and forces of this list; `bodies(q)` names the two bodies of entry q.
    fn observe(
        &mut self,
        events: &mut Vec<ContactEvent>,
        ov: &[f64],
        force: &[f64],
        (t0, dt): (f64, f64),
        initial: bool,
        bodies: impl Fn(usize) -> (Body, Body),
    ) {
        let m = ov.len();
        self.ov1.resize(m, f64::NEG_INFINITY);
        self.touching.resize(m, 0.0);
        // new contacts: four entries per compare
        let m4 = m / 4 * 4;
        let zero = f64x4::ZERO;
        for q0 in (0..m4).step_by(4) {
            let o: [f64; 4] = ov[q0..q0 + 4].try_into().expect("four lanes");
            let t: [f64; 4] = self.touching[q0..q0 + 4].try_into().expect("four lanes");
            let hit = (f64x4::from(o).simd_gt(zero) & f64x4::from(t).simd_eq(zero)).to_bitmask();
            if hit != 0 {
                for lane in 0..4 {
                    if hit & (1 << lane) != 0 {
                        self.start(events, q0 + lane, ov, force, (t0, dt), initial, &bodies);
                    }
                }
            }
        }
        for q in m4..m {
            if ov[q] > 0.0 && self.touching[q] == 0.0 {
                self.start(events, q, ov, force, (t0, dt), initial, &bodies);
            }
        }
        // contacts in progress
        let mut k = 0;
        while k < self.active.len() {
            let a = &mut self.active[k];
            let q = a.q as usize;
            let (o, f) = (ov[q], force[q]);
            let e = &mut events[a.event as usize];
            let o1 = self.ov1[q];
            if a.f1.is_nan() {
                // touched (or, at the start, found closed) last time: the history holds
                // one sample, the one `start` recorded; this is the second, so no vertex yet
                a.f2 = e.max_force_n;
                a.ov2 = o1;
            } else {
                // vertex of the parabola through the last three samples
                if o1 >= a.ov2 && o1 >= o && o1 >= e.max_overlap_m * (1.0 - 1e-12) {
                    let (_, peak) = parabolic_peak(t0, dt, a.ov2, o1, o);
                    e.max_overlap_m = e.max_overlap_m.max(peak);
                }
                if a.f1 >= a.f2 && a.f1 >= f && a.f1 >= e.max_force_n * (1.0 - 1e-12) && o > 0.0 {
                    let (_, peak) = parabolic_peak(t0, dt, a.f2, a.f1, f);
                    e.max_force_n = e.max_force_n.max(peak);
                }
                a.ov2 = o1;
                a.f2 = a.f1;
            }
            e.max_overlap_m = e.max_overlap_m.max(o);
            e.max_force_n = e.max_force_n.max(f);
            if o <= 0.0 {
                e.release_s = Some(crossing_time(t0, dt, o1, o, 0.0));
                self.touching[q] = 0.0;
                self.active.swap_remove(k);
                continue;
            }
            a.f1 = f;
            k += 1;
        }
        self.ov1.copy_from_slice(ov);
    }
}

/// Tracks contact events; call [`ContactEvents::observe`] after every step. The system
/// must record contacts (`SystemBuilder::record_contacts(true)`).
#[derive(Debug, Clone, Default)]
pub struct ContactEvents {
    /// all events so far, in order of first touch
    pub events: Vec<ContactEvent>,
    pairs: ListTracker,
    walls: Vec<ListTracker>,
    t_prev: f64,
}

impl ContactEvents {
    /// Starts tracking at the system's current state; contacts already closed are events
    /// with `initial = true`.
    pub fn new<const D: usize>(sys: &System<D>) -> Self {
        let mut ev = ContactEvents {
            t_prev: sys.time,
            ..Default::default()
        };
        ev.sync(sys, true);
        ev
    }

    /// Events involving the given body.
    pub fn involving(&self, body: Body) -> impl Iterator<Item = &ContactEvent> {
        self.events.iter().filter(move |e| e.a == body || e.b == body)
    }

    /// Reads the last step.
    pub fn observe<const D: usize>(&mut self, sys: &System<D>) {
        if let Some(map) = sys.pair_remap() {
            self.pairs.remap(map);
        }
        if let Some(maps) = sys.wall_remap() {
            for (t, m) in self.walls.iter_mut().zip(maps) {
                t.remap(m);
            }
        }
        self.sync(sys, false);
        self.t_prev = sys.time;
    }

    fn sync<const D: usize>(&mut self, sys: &System<D>, initial: bool) {
        let Some(rec) = sys.contact_record() else { return };
        let clock = (self.t_prev, sys.time - self.t_prev);
        let ids = &sys.particles.id;
        let list = &sys.neighbors().pairs;
        // owner of each pair: found lazily from the row offsets (only when a contact starts)
        let owner = |q: usize| -> usize { list.start.partition_point(|&s| s as usize <= q) - 1 };
        self.pairs.observe(
            &mut self.events,
            &rec.pair_overlap,
            &rec.pair_force,
            clock,
            initial,
            |q| {
                let (i, j) = (owner(q), list.j[q] as usize);
                let (a, b) = if ids[i] < ids[j] {
                    (ids[i], ids[j])
                } else {
                    (ids[j], ids[i])
                };
                (Body::Particle(a), Body::Particle(b))
            },
        );
        let wl = &sys.neighbors().walls;
        self.walls.resize_with(wl.len(), ListTracker::default);
        for (w, list) in wl.iter().enumerate() {
            self.walls[w].observe(
                &mut self.events,
                &rec.wall_overlap[w],
                &rec.wall_force[w],
                clock,
                initial,
                |q| (Body::Particle(ids[list.i[q] as usize]), Body::Wall(w)),
            );
        }
    }
}
