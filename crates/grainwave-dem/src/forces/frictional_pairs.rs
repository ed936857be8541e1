//! The frictional pair loop ([`super::frictional`]'s contact mechanics) on a team of threads,
//! with the same numbers on any number of threads.
//!
//! The pairs are cut into chunks of [`CHUNK`] particles' segments of the half list (fixed,
//! not per thread). Each chunk sums its energies, dissipation and power on its own, and the
//! chunk sums are added in chunk order, on one thread as on many.
//!
//! - One thread: each pair's force and torques go straight onto its two bodies, pair by pair
//!   in list order (no buffer).
//! - Several threads: the chunks run in parallel (phase A), each writing its pairs' history
//!   and record entries, which belong to it alone. A particle all of whose pairs lie in its
//!   own chunk (*clean*: no pair of an earlier chunk has it as partner) gets its forces
//!   straight from its chunk's loop, in list order, as on one thread. The others (*dirty*,
//!   near the chunk's boundary) have their pairs' actions written to a buffer, and phase B
//!   gathers them per dirty particle in parallel: first the pairs whose partner it is (their
//!   first body has a lower index, so their segments come before its own), then its own
//!   segment, in list order. That is the order in which the one-thread loop adds the same
//!   terms, so every force and torque is the same to the bit. The clean/dirty split, the
//!   buffer slots and the dirty particles' incoming pairs are redone when the neighbour list
//!   is rebuilt.
//!
//! The buffer and its maps: [`super::frictional_buffer`].
use super::frictional::{
    Friction, History, cross, damped_normal, omega_cross, omega_of, rolling_torque, step_dissipation,
    stored_energy, tangential,
};
use super::frictional_buffer::{DIRECT, FrictionWorkspace, PairOut, Sums, gather};
use super::frictional_lanes::{chunk_on_lanes, lanes_fit};
use super::{ContactRecord, ForceTotals};
use crate::Particles;
use crate::contact::LawKernel;
use crate::contact::tangential::VelocityArm;
use crate::neighbor::PairList;
use crate::particles::Rotation;
use crate::simbox::min_image;
use crate::team::{Disjoint, Team};

/// Particles per chunk of the pair loop (fixed, so that sums do not depend on the team).
pub const CHUNK: usize = 4096;

/// What a contact reads: positions, velocities, radii and spins of the particles.
pub(super) struct Bodies<'a, const D: usize> {
    pub(super) pos: &'a [Vec<f64>; D],
    pub(super) vel: &'a [Vec<f64>; D],
    pub(super) radius: &'a [f64],
    pub(super) omega: &'a [Vec<f64>; 3],
}

/// Overlap, normal force and tangential force of a chunk's pairs (when recording).
type RecordSlots<'a> = (&'a mut [f64], &'a mut [f64], &'a mut [[f64; 3]]);

/// The contact record's per-pair arrays, shared by the chunks.
type SharedRecord = (Disjoint<f64>, Disjoint<f64>, Disjoint<[f64; 3]>);

/// A chunk's writable share of the history (and record), indexed from `q0`.
pub(super) struct Slots<'a, const D: usize> {
    pub(super) q0: usize,
    pub(super) ft: &'a mut [[f64; D]],
    pub(super) a: &'a mut [f64],
    pub(super) g: &'a mut [[f64; D]],
    /// overlap, normal force and tangential force per pair, when recording
    pub(super) rec: Option<RecordSlots<'a>>,
}

/// Separation of pair (i, j) under the minimum image, and its square: d = x_i − x_j [m].
#[inline(always)]
pub(super) fn separation<const D: usize>(
    pos: &[Vec<f64>; D],
    i: usize,
    j: usize,
    l: &[f64; D],
    il: &[f64; D],
) -> ([f64; D], f64) {
    let mut d = [0.0; D];
    let mut r2 = 0.0;
    for c in 0..D {
        let dc = min_image(pos[c][i] - pos[c][j], l[c], il[c]);
        d[c] = dc;
        r2 += dc * dc;
    }
    (d, r2)
}

/// Everything one touching contact reads, gathered from the particles, the list and the
/// history (one value per lane in [`super::frictional_lanes`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct PairIn<const D: usize> {
    /// x_i − x_j and its square [m, m²]
    pub(super) d: [f64; D],
    pub(super) r2: f64,
    /// sum of radii, stiffness coefficient, tangential coefficient, damping coefficient
    pub(super) rs: f64,
    pub(super) k: f64,
    pub(super) kt: f64,
    pub(super) damp: f64,
    /// the two radii [m]
    pub(super) ri: f64,
    pub(super) rj: f64,
    /// velocities and spins of the two bodies
    pub(super) vi: [f64; D],
    pub(super) vj: [f64; D],
    pub(super) wi: [f64; 3],
    pub(super) wj: [f64; 3],
    /// the history: spring force, contact measure, non-conservative force
    pub(super) ft: [f64; D],
    pub(super) a: f64,
    pub(super) g: [f64; D],
}

/// What one touching contact gives: its action, its new history, its energies.
#[derive(Debug, Clone, Copy)]
pub(super) struct PairMath<const D: usize> {
    pub(super) out: PairOut<D>,
    pub(super) ft: [f64; D],
    pub(super) a: f64,
    pub(super) g: [f64; D],
    /// elastic energy, normal and tangential [J]
    pub(super) energy: f64,
    /// energy dissipated over the step [J]
    pub(super) step_j: f64,
    /// overlap [m], total normal force [N], total tangential force [N]
    pub(super) delta: f64,
    pub(super) fnt: f64,
    pub(super) ftan: [f64; D],
}

/// The mechanics of one touching contact (r² < r_s²): the normal law, the tangential
/// history, torques ([`super::frictional`]'s module docs); no rolling resistance. One
/// function for the pair-by-pair loop and the lanes, so both give the same bits.
/// `kind`/`kind_t`: the law tags of the normal and tangential calls; `line`, `q`: the
/// list's line laws and the pair's index (read by the mixed kernel only).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn contact_math<const D: usize, L: LawKernel, const DAMP: bool>(
    p: &PairIn<D>,
    kind: u8,
    kind_t: u8,
    line: &[Option<crate::contact::line_log::LogLineContact>],
    q: usize,
    law: &L,
    fr: &Friction,
) -> PairMath<D> {
    let r = p.r2.sqrt();
    let delta = p.rs - r;
    let nn: [f64; D] = std::array::from_fn(|c| p.d[c] / r);
    let (fel, u) = law.elastic_in(kind, p.k, delta, line, q);
    let (ri, rj) = (p.ri - 0.5 * delta, p.rj - 0.5 * delta);
    let (wi, wj) = (p.wi, p.wj);
    let w_sum = [
        ri * wi[0] + rj * wj[0],
        ri * wi[1] + rj * wj[1],
        ri * wi[2] + rj * wj[2],
    ];
    let wxn = omega_cross(w_sum, &nn);
    let v_rel: [f64; D] = std::array::from_fn(|c| p.vi[c] - p.vj[c] - wxn[c]);
    // the velocity the spring and dashpot see (LAMMPS: the full radii)
    let v_spring = match fr.arm {
        VelocityArm::ContactPoint => v_rel,
        VelocityArm::Radius => {
            let (ai, aj) = (p.ri, p.rj);
            let w = [0, 1, 2].map(|c| ai * wi[c] + aj * wj[c]);
            let wxn = omega_cross(w, &nn);
            std::array::from_fn(|c| p.vi[c] - p.vj[c] - wxn[c])
        }
    };
    let (fnt, damp_t) = damped_normal::<D, L, DAMP>(law, kind, fel, p.damp, delta, &v_rel, &nn);
    let (mut ft, mut a) = (p.ft, p.a);
    let (ftan, ut, ut_old) = tangential(
        law, &mut ft, &mut a, &nn, &v_spring, kind_t, p.kt, delta, fnt, damp_t, fr,
    );
    let g: [f64; D] = std::array::from_fn(|c| ftan[c] + (fnt - fel) * nn[c]);
    let step_j = step_dissipation(&p.g, &g, &v_rel, ut, ut_old, fr.dt);
    let f: [f64; D] = std::array::from_fn(|c| fnt * nn[c] + ftan[c]);
    let tq = cross(&nn, &ftan);
    let ti = [-ri * tq[0], -ri * tq[1], -ri * tq[2]];
    let tj = [-rj * tq[0], -rj * tq[1], -rj * tq[2]];
    PairMath {
        out: PairOut { f, ti, tj },
        ft,
        a,
        g,
        energy: u + ut,
        step_j,
        delta,
        fnt,
        ftan,
    }
}

/// A pair found apart (r² ≥ r_s²): a contact that opened during the step releases its
/// spring's energy (G did the first half of the trapezoid's work), and its history is
/// cleared.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn apart<const D: usize, L: LawKernel>(
    q: usize,
    i: usize,
    j: usize,
    d: &[f64; D],
    r2: f64,
    rs: f64,
    b: &Bodies<D>,
    list: &PairList,
    law: &L,
    fr: &Friction,
    s: &mut Slots<D>,
    sums: &mut Sums,
) {
    let (vel, radius, rot) = (b.vel, b.radius, b.omega);
    let k = q - s.q0;
    if s.a[k] == 0.0 && s.rec.is_none() {
        // apart at the last evaluation too (or never touched): the history is clear
        // (a contact's measure a is > 0 while it touches, and is cleared with it)
        debug_assert!(s.ft[k] == [0.0; D] && s.g[k] == [0.0; D]);
        return;
    }
    if s.a[k] > 0.0 {
        let kind = if L::MIXED { list.kind[q] } else { L::KIND };
        let kt = list.kt.get(q).copied().unwrap_or(0.0);
        let u_old = stored_energy(law, &s.ft[k], s.a[k], kind, kt);
        let r = r2.sqrt();
        let nn: [f64; D] = std::array::from_fn(|c| d[c] / r);
        let (wi, wj) = (omega_of(rot, i), omega_of(rot, j));
        let w_sum: [f64; 3] = std::array::from_fn(|c| radius[i] * wi[c] + radius[j] * wj[c]);
        let wxn = omega_cross(w_sum, &nn);
        let v_rel: [f64; D] = std::array::from_fn(|c| vel[c][i] - vel[c][j] - wxn[c]);
        sums.step_j += list.share(j) * step_dissipation(&s.g[k], &[0.0; D], &v_rel, 0.0, u_old, fr.dt);
    }
    s.ft[k] = [0.0; D];
    s.a[k] = 0.0;
    s.g[k] = [0.0; D];
    if let Some((ov, f, t)) = s.rec.as_mut() {
        ov[k] = rs - r2.sqrt();
        f[k] = 0.0;
        t[k] = [0.0; 3];
    }
}

/// Books a touching contact's result: its history, the chunk's sums, the record.
#[inline(always)]
pub(super) fn book<const D: usize>(k: usize, m: &PairMath<D>, share: f64, s: &mut Slots<D>, sums: &mut Sums) {
    s.ft[k] = m.ft;
    s.a[k] = m.a;
    s.g[k] = m.g;
    sums.step_j += share * m.step_j;
    sums.energy += share * m.energy;
    sums.max_ov = sums.max_ov.max(m.delta);
    if let Some((ov, f, t)) = s.rec.as_mut() {
        ov[k] = m.delta;
        f[k] = m.fnt;
        t[k] = std::array::from_fn(|c| if c < D { m.ftan[c] } else { 0.0 });
    }
}

/// One pair `q` = (i, j): the normal law, the tangential history, torques and rolling
/// resistance ([`super::frictional`]'s module docs). Returns its action if it touches.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn pair_contact<const D: usize, L: LawKernel, const DAMP: bool>(
    q: usize,
    i: usize,
    j: usize,
    b: &Bodies<D>,
    list: &PairList,
    l: &[f64; D],
    il: &[f64; D],
    law: &L,
    fr: &Friction,
    s: &mut Slots<D>,
    sums: &mut Sums,
) -> Option<PairOut<D>> {
    let (pos, vel, radius, rot) = (b.pos, b.vel, b.radius, b.omega);
    let k = q - s.q0;
    let (d, r2) = separation(pos, i, j, l, il);
    let rs = list.radius_sum(q, i, j, radius);
    if r2 >= rs * rs {
        apart(q, i, j, &d, r2, rs, b, list, law, fr, s, sums);
        return None;
    }
    let kind = if L::MIXED { list.kind[q] } else { 0 };
    let kind_t = if L::MIXED { kind } else { L::KIND };
    let (wi, wj) = (omega_of(rot, i), omega_of(rot, j));
    let input = PairIn {
        d,
        r2,
        rs,
        k: list.stiffness(q, i, j, radius),
        kt: list.kt.get(q).copied().unwrap_or(0.0),
        damp: if DAMP { list.damp[q] } else { 0.0 },
        ri: radius[i],
        rj: radius[j],
        vi: std::array::from_fn(|c| vel[c][i]),
        vj: std::array::from_fn(|c| vel[c][j]),
        wi,
        wj,
        ft: s.ft[k],
        a: s.a[k],
        g: s.g[k],
    };
    let m = contact_math::<D, L, DAMP>(&input, kind, kind_t, &list.line, q, law, fr);
    book(k, &m, list.share(j), s, sums);
    let PairOut { f, mut ti, mut tj } = m.out;
    if let Some(roll) = &fr.rolling {
        let r_star = radius[i] * radius[j] / (radius[i] + radius[j]);
        let w_rel = [wi[0] - wj[0], wi[1] - wj[1], wi[2] - wj[2]];
        let tr = rolling_torque(roll, w_rel, r_star, m.fnt);
        for c in 0..3 {
            ti[c] += tr[c];
            tj[c] -= tr[c];
            sums.dpow -= list.share(j) * tr[c] * w_rel[c];
        }
    }
    Some(PairOut { f, ti, tj })
}

/// The shared state of one evaluation's chunks (module docs).
struct Chunks<'a, const D: usize, L> {
    n: usize,
    b: Bodies<'a, D>,
    list: &'a PairList,
    l: [f64; D],
    il: [f64; D],
    law: &'a L,
    fr: &'a Friction,
    ft: Disjoint<[f64; D]>,
    a: Disjoint<f64>,
    g: Disjoint<[f64; D]>,
    rec: Option<SharedRecord>,
    sums: Disjoint<Sums>,
    /// the touching contacts on lanes ([`super::frictional_lanes`])
    lanes: bool,
}

impl<const D: usize, L: LawKernel> Chunks<'_, D, L> {
    /// The pairs of chunk `k`: the segments of its particles.
    fn pairs(&self, k: usize) -> (usize, usize) {
        let (a, e) = (k * CHUNK, ((k + 1) * CHUNK).min(self.n));
        (self.list.start[a] as usize, self.list.start[e] as usize)
    }

    /// Evaluates chunk `k`'s pairs in list order, hands each contact to `act(q, i, j, out)`
    /// and stores the chunk's sums. Called at most once per chunk and evaluation.
    fn chunk<const DAMP: bool, F: FnMut(usize, usize, usize, PairOut<D>)>(&self, k: usize, mut act: F) {
        let (a, e) = (k * CHUNK, ((k + 1) * CHUNK).min(self.n));
        let (q0, q1) = self.pairs(k);
        let list = self.list;
        // SAFETY: chunk k alone owns the pairs q0..q1 and sum k (one call per chunk)
        let mut s = unsafe {
            Slots {
                q0,
                ft: self.ft.range(q0, q1),
                a: self.a.range(q0, q1),
                g: self.g.range(q0, q1),
                rec: self
                    .rec
                    .as_ref()
                    .map(|(o, f, t)| (o.range(q0, q1), f.range(q0, q1), t.range(q0, q1))),
            }
        };
        let mut sum = Sums::default();
        if self.lanes {
            let n = chunk_on_lanes::<D, L, DAMP, F>(
                a, e, &self.b, list, self.l, self.il, self.law, self.fr, &mut s, &mut sum, act,
            );
            sum.lane_contacts = n;
            // SAFETY: as above
            unsafe { self.sums.range(k, k + 1)[0] = sum };
            return;
        }
        for i in a..e {
            for q in list.start[i] as usize..list.start[i + 1] as usize {
                let j = list.j[q] as usize;
                let o = pair_contact::<D, L, DAMP>(
                    q, i, j, &self.b, list, &self.l, &self.il, self.law, self.fr, &mut s, &mut sum,
                );
                if let Some(o) = o {
                    act(q, i, j, o);
                }
            }
        }
        // SAFETY: as above
        unsafe { self.sums.range(k, k + 1)[0] = sum };
    }
}

/// Pair forces with friction and rotation on `team` (module docs); the caller zeroed forces
/// and torques. `build` is the neighbour list's build count.
#[allow(clippy::too_many_arguments)]
pub fn pair_forces_frictional<const D: usize, L: LawKernel, const DAMP: bool, const RECORD: bool>(
    team: &Team,
    p: &mut Particles<D>,
    list: &PairList,
    build: u64,
    hist: &mut History<D>,
    ws: &mut FrictionWorkspace<D>,
    l: [f64; D],
    il: [f64; D],
    law: &L,
    fr: &Friction,
    rec: &mut ContactRecord,
    tot: &mut ForceTotals,
) {
    let n = p.len();
    hist.fit(list.len());
    if RECORD {
        rec.pair_overlap.resize(list.len(), 0.0);
        rec.pair_force.resize(list.len(), 0.0);
        rec.pair_tangential.resize(list.len(), [0.0; 3]);
    }
    let Particles {
        pos,
        vel,
        force,
        radius,
        rot,
        ..
    } = p;
    let rot = rot.as_mut().expect("rotation is enabled with friction");
    let chunks = n.div_ceil(CHUNK);
    ws.sums.clear();
    ws.sums.resize(chunks, Sums::default());
    let threaded = team.threads() > 1 && chunks > 1;
    if threaded {
        ws.plan(list, n, build);
    }
    let Rotation { omega, torque, .. } = rot;
    let lanes = fr.lanes
        && (D == 2 || D == 3)
        && L::LANES
        && !L::MIXED
        && !RECORD
        && fr.rolling.is_none()
        && lanes_fit::<D>(list, DAMP, omega, n);
    let run = Chunks {
        lanes,
        n,
        b: Bodies {
            pos,
            vel,
            radius,
            omega,
        },
        list,
        l,
        il,
        law,
        fr,
        ft: Disjoint::new(&mut hist.ft),
        a: Disjoint::new(&mut hist.a),
        g: Disjoint::new(&mut hist.g),
        rec: RECORD.then(|| {
            (
                Disjoint::new(&mut rec.pair_overlap),
                Disjoint::new(&mut rec.pair_force),
                Disjoint::new(&mut rec.pair_tangential),
            )
        }),
        sums: Disjoint::new(&mut ws.sums),
    };
    if threaded {
        let fs: [Disjoint<f64>; D] = force.each_mut().map(|v| Disjoint::new(v));
        let ts: [Disjoint<f64>; 3] = torque.each_mut().map(|v| Disjoint::new(v));
        let (out, on) = (Disjoint::new(&mut ws.out), Disjoint::new(&mut ws.on));
        let (clean, slot, chunk_slot) = (&ws.clean, &ws.slot, &ws.chunk_slot);
        let comps = Rotation::components(D);
        team.for_each(chunks, |k| {
            let (a, e) = (k * CHUNK, ((k + 1) * CHUNK).min(n));
            let (s0, s1) = (chunk_slot[k] as usize, chunk_slot[k + 1] as usize);
            // SAFETY: chunk k alone owns particles a..e (a clean particle's forces come from
            // its own chunk only) and the slots of its pairs
            let (f, t, o, on) = unsafe {
                (
                    fs.each_ref().map(|d| d.range(a, e)),
                    ts.each_ref()
                        .map(|d| if d.is_empty() { &mut [][..] } else { d.range(a, e) }),
                    out.range(s0, s1),
                    on.range(s0, s1),
                )
            };
            on.fill(false);
            run.chunk::<DAMP, _>(k, |q, i, j, po| {
                let sq = slot[q];
                if sq != DIRECT {
                    o[sq as usize - s0] = po;
                    on[sq as usize - s0] = true;
                }
                if clean[i] {
                    for c in 0..D {
                        f[c][i - a] += po.f[c];
                    }
                    for &c in comps {
                        t[c][i - a] += po.ti[c];
                    }
                }
                // a clean partner is in this chunk (no earlier chunk's pair reaches it)
                if clean[j] {
                    for c in 0..D {
                        f[c][j - a] -= po.f[c];
                    }
                    for &c in comps {
                        t[c][j - a] += po.tj[c];
                    }
                }
            });
        });
        gather(team, list, ws, force, torque);
    } else {
        for k in 0..chunks {
            run.chunk::<DAMP, _>(k, |_, i, j, o| {
                for c in 0..D {
                    force[c][i] += o.f[c];
                    force[c][j] -= o.f[c];
                }
                for &c in Rotation::components(D) {
                    torque[c][i] += o.ti[c];
                    torque[c][j] += o.tj[c];
                }
            });
        }
    }
    let mut s = Sums::default();
    for c in &ws.sums {
        s.energy += c.energy;
        s.dpow += c.dpow;
        s.step_j += c.step_j;
        s.max_ov = s.max_ov.max(c.max_ov);
        s.lane_contacts += c.lane_contacts;
    }
    ws.lane_contacts += s.lane_contacts;
    tot.elastic_energy_j += s.energy;
    tot.damping_power_w += s.dpow;
    tot.dissipated_step_j += s.step_j;
    tot.max_overlap_m = tot.max_overlap_m.max(s.max_ov);
}
