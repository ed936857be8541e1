//! The dense pair kernel: the frictional-free, undamped, unrecorded pair forces of 2-D and 3-D
//! packings, four pairs per AVX2 instruction, optionally on several threads.
//!
//! Same physics and the same floating-point operations, in the same order per pair, as
//! [`super::pair_forces`] (no fused multiply-add, IEEE square root and division), so on one
//! thread the AVX2 kernel's forces are bitwise those of the generic loop; the AVX-512 kernel
//! (chosen at run time; `GRAINWAVE_NO_AVX512=1` turns it off) takes 1/r and √δ from refined
//! reciprocal-square-root estimates (within 2 ulp) instead of the divider, so it agrees to
//! round-off (tests/dense.rs holds both to the generic loop). What differs is
//! the data layout:
//!
//! - positions and radii are packed once per evaluation into 32-byte records `[x, y, z, r]`,
//!   so a partner costs one aligned load (transposed four at a time in registers) and the
//!   sum of radii comes from the records instead of the pair list;
//! - forces accumulate in 32-byte records too (one load–subtract–store per partner, in pair
//!   order), then are unpacked into the particles' arrays, which zeroes the records again;
//! - the AVX2 kernel takes each particle's pairs (`j > i`, the half list) four at a time; the
//!   AVX-512 kernel takes flat blocks of eight consecutive pairs of the list, whatever
//!   particles they belong to (the particle of each pair from a per-pair index made by the
//!   plan), so every block has the same shape; in both the contact test is a mask and lanes
//!   without contact carry a zero force: no branch per pair.
//!
//! Threads own contiguous ranges of slots (chunks balanced by pair count; with particles
//! stored along a space-filling curve a chunk is a compact region). A chunk writes the forces
//! of its own slots directly; a pair whose partner lies in a later chunk takes instead the
//! partner's *ghost*, a record of the chunk's own made by the plan (the partner's position
//! copied when it moves, the forces on it summed like a slot's), so that every block of the
//! kernel has the same shape; after the kernel each slot adds the forces of its ghosts (in
//! chunk order) and its records are unpacked. No atomics, no locks, and the result depends
//! only on the chunking, which depends only on the number of threads: bitwise reproducible
//! at a fixed thread count. The loops run on a [`Team`] (chunks and blocks claimed by
//! whichever thread is free).
use super::ForceTotals;
use super::simd::SimdLaw;
use crate::Particles;
use crate::contact::LawKernel;
use crate::integrator::kernels;
use crate::neighbor::PairList;
use crate::team::{Disjoint, Team};

/// True when this build has the AVX2 kernel (x86-64 with AVX2, the default x86-64-v3 build).
pub const AVAILABLE: bool = cfg!(all(target_arch = "x86_64", target_feature = "avx2"));

/// One 32-byte record: `[x, y, z, r]` for positions, `[Fx, Fy, Fz, 0]` for forces.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C, align(32))]
pub struct Rec4(pub [f64; 4]);

/// Smallest chunk worth a thread of its own [particles].
const MIN_CHUNK: usize = 2048;
/// Chunks per thread (a few, so that work stealing evens out a busy core).
const CHUNKS_PER_THREAD: usize = 3;
/// Block of slots for the packing and unpacking passes.
const BLOCK: usize = 8192;

/// What one chunk produced.
#[derive(Debug, Clone, Default)]
struct ChunkOut {
    energy: f64,
    max_overlap: f64,
}

/// Buffers and chunking of the dense kernel, kept between evaluations (no allocation per
/// step: everything is sized when the neighbour list or the thread count changes).
#[derive(Debug, Clone, Default)]
pub struct DenseWorkspace {
    pos: Vec<Rec4>,
    force: Vec<Rec4>,
    /// chunk boundaries (slots), `chunks.len() − 1` chunks
    chunks: Vec<usize>,
    out: Vec<ChunkOut>,
    /// per slot: has a pair across a periodic boundary
    wrap: Vec<bool>,
    /// per pair: its particle `i` (the AVX-512 kernel's flat blocks; empty otherwise)
    pair_i: Vec<u32>,
    /// per slot `i`: how many slots before it have a pair across a periodic boundary
    /// (length n + 1; AVX-512 only): a run of pairs whose particles have none skips the
    /// minimum image
    wrap_before: Vec<u32>,
    /// particles of the plan: the record arrays hold `slots` records, then the ghosts
    slots: usize,
    /// per ghost `g` (records `slots + g`): the slot it stands for in the chunk of a pair
    /// whose partner lies in a later chunk (its position copied there, the forces on it
    /// summed there, then added to the slot's), chunk by chunk
    ghost_of: Vec<u32>,
    /// per pair whose partner lies beyond its chunk, in pair order: the record of its ghost
    /// (`slots + g`); chunk `k`'s are `far[far_start[k]..far_start[k + 1]]`
    far: Vec<u32>,
    far_start: Vec<usize>,
    /// ghosts by the [`kernels::GROUP`] of slots they stand for, ascending (so by chunk):
    /// group `g`'s are `route[route_start[g]..route_start[g + 1]]`
    route: Vec<u32>,
    route_start: Vec<usize>,
    /// every partner `j` of the list is a slot (`j < n`), checked by the plan
    checked: bool,
    /// (neighbour-list build, threads) the chunking was made for
    planned: Option<(u64, usize)>,
    /// the position records hold the current positions, written by [`kick_drift_pack`] at
    /// this neighbour-list build
    packed: Option<u64>,
    /// the next evaluation leaves its forces in the records for [`unpack_kick_energy`]
    defer: bool,
    /// the records hold forces not yet unpacked
    pending: bool,
    /// per block of the joined pass: max |v| per component of [`unpack_kick_energy_drift`]
    block_vmax: Vec<[f64; 3]>,
    /// passes of [`unpack_kick_energy_drift`] so far
    joined: u64,
}

impl DenseWorkspace {
    /// Forgets that the position records are current (the next evaluation packs them).
    pub fn invalidate_records(&mut self) {
        self.packed = None;
    }

    /// Whether the next evaluation leaves its forces in the records, for
    /// [`unpack_kick_energy`] to take straight into the second Verlet half (the caller
    /// promises to call it before anything reads or adds forces).
    pub fn defer_unpack(&mut self, on: bool) {
        self.defer = on;
    }

    /// How many steps so far ended with the next step's first half in the same pass
    /// ([`unpack_kick_energy_drift`]).
    pub fn joined_passes(&self) -> u64 {
        self.joined
    }

    /// Number of chunks of the current plan (1 on one thread).
    pub fn chunk_count(&self) -> usize {
        self.chunks.len().saturating_sub(1)
    }

    /// Number of pairs of the current plan whose partners lie in different chunks (each
    /// takes its partner's ghost).
    pub fn remote_pairs(&self) -> usize {
        self.far.len()
    }

    /// Number of ghost records of the current plan (distinct partners, per chunk, in later
    /// chunks).
    pub fn ghosts(&self) -> usize {
        self.ghost_of.len()
    }

    /// Bytes held by the workspace.
    pub fn bytes(&self) -> usize {
        (self.pos.capacity() + self.force.capacity()) * 32
            + self.wrap.capacity()
            + (self.pair_i.capacity() + self.wrap_before.capacity()) * 4
            + (self.ghost_of.capacity() + self.far.capacity() + self.route.capacity()) * 4
            + (self.far_start.capacity() + self.route_start.capacity()) * 8
    }

    /// Sizes the buffers, cuts the chunks and marks the particles whose pairs may cross a
    /// periodic boundary, once per neighbour-list build (and thread count).
    fn plan<const D: usize>(
        &mut self,
        list: &PairList,
        pos: &[Vec<f64>; D],
        l: &[f64; D],
        skin: f64,
        build: u64,
        threads: usize,
    ) {
        let n = pos[0].len();
        if self.planned == Some((build, threads)) && self.slots == n {
            return;
        }
        self.packed = None;
        // Positions are wrapped only at a rebuild, and until the next one each particle
        // moves less than skin/2 from where it was then (relative to its partner, less than
        // 2·skin between any two evaluations): a pair whose raw separation stays below
        // L/2 − 2·skin on every periodic axis has the minimum image d itself, exactly.
        self.wrap.clear();
        self.wrap.resize(n, false);
        for i in 0..n {
            for &j in &list.j[list.start[i] as usize..list.start[i + 1] as usize] {
                let j = j as usize;
                let crosses =
                    (0..D).any(|c| l[c] > 0.0 && (pos[c][i] - pos[c][j]).abs() + 2.0 * skin >= 0.5 * l[c]);
                if crosses {
                    self.wrap[i] = true;
                    break;
                }
            }
        }
        self.checked = list.j.iter().all(|&j| (j as usize) < n) && list.start.len() == n + 1;
        self.pair_i.clear();
        self.wrap_before.clear();
        if avx512() {
            self.wrap_before.reserve_exact(n + 1);
            let mut count = 0u32;
            for &w in &self.wrap {
                self.wrap_before.push(count);
                count += w as u32;
            }
            self.wrap_before.push(count);
            self.pair_i.reserve_exact(list.len());
            for i in 0..n {
                let m = (list.start[i + 1] - list.start[i]) as usize;
                self.pair_i.extend(std::iter::repeat_n(i as u32, m));
            }
        } else {
            self.pair_i.shrink_to_fit();
            self.wrap_before.shrink_to_fit();
        }
        let want = if threads <= 1 {
            1
        } else {
            (threads * CHUNKS_PER_THREAD).min(n / MIN_CHUNK).max(1)
        };
        // cut where the cumulative cost (pairs + particles) crosses the shares: equal shares
        // per thread (the team's shares of the chunks), and within one the chunks shrink
        // (costs ∝ per, per − 1, …, 1) so that the last ones a thread takes are small and the
        // threads finish together
        let per = want / threads.max(1);
        let graded = per >= 2 && want == per * threads;
        let w = |q: usize| (0..q).map(|k| (per - k) as f64).sum::<f64>();
        let share = |m: usize| {
            if graded {
                ((m / per) as f64 + w(m % per) / w(per)) / threads as f64
            } else {
                m as f64 / want as f64
            }
        };
        self.chunks.clear();
        self.chunks.push(0);
        let total = (list.len() + n) as f64;
        let mut next = 1;
        for i in 0..n {
            let done = (list.start[i + 1] as usize + i + 1) as f64;
            if next < want && done >= total * share(next) {
                // at a group boundary of the kinetic-energy sums (see `unpack_kick_energy`)
                self.chunks.push((i + 1).next_multiple_of(kernels::GROUP).min(n));
                next += 1;
            }
        }
        if *self.chunks.last().unwrap_or(&0) != n {
            self.chunks.push(n);
        }
        self.chunks.dedup();
        let c = self.chunks.len() - 1;
        self.out.resize_with(c, ChunkOut::default);
        self.out.truncate(c);
        self.ghosts_for(list, n);
        let records = n + self.ghost_of.len();
        assert!(
            records <= u32::MAX as usize,
            "too many records for the dense kernel"
        );
        self.slots = n;
        self.pos.clear();
        self.pos.resize(records, Rec4::default());
        self.force.clear();
        self.force.resize(records, Rec4::default());
        self.planned = Some((build, threads));
    }

    /// The ghosts of the chunks: per chunk, its pairs' distinct partners in later chunks
    /// (numbered in pair order of first appearance), the ghost of each such pair, and the
    /// ghosts by destination group.
    fn ghosts_for(&mut self, list: &PairList, n: usize) {
        let c = self.chunks.len() - 1;
        let mut local = vec![u32::MAX; n];
        self.ghost_of.clear();
        self.far.clear();
        self.far_start.clear();
        self.far_start.push(0);
        for k in 0..c {
            let (a, b) = (self.chunks[k], self.chunks[k + 1]);
            let (p0, p1) = (list.start[a] as usize, list.start[b] as usize);
            let g0 = self.ghost_of.len();
            for &j in &list.j[p0..p1] {
                if j as usize >= b {
                    if local[j as usize] == u32::MAX {
                        local[j as usize] = self.ghost_of.len() as u32;
                        self.ghost_of.push(j);
                    }
                    self.far.push(local[j as usize]);
                }
            }
            for &j in &self.ghost_of[g0..] {
                local[j as usize] = u32::MAX;
            }
            self.far_start.push(self.far.len());
        }
        // records of the ghosts come after the slots'
        let base = n as u32;
        self.far.iter_mut().for_each(|g| *g += base);
        self.ghost_of.shrink_to_fit();
        self.far.shrink_to_fit();
        // by destination group without a second copy: count, then fill (ghosts ascending)
        let gr = kernels::GROUP;
        let groups = n.div_ceil(gr);
        self.route_start.clear();
        self.route_start.resize(groups + 1, 0);
        for &j in &self.ghost_of {
            self.route_start[j as usize / gr + 1] += 1;
        }
        for g in 0..groups {
            self.route_start[g + 1] += self.route_start[g];
        }
        let mut fill = self.route_start.clone();
        self.route.clear();
        self.route.resize(self.ghost_of.len(), 0);
        for (g, &j) in self.ghost_of.iter().enumerate() {
            let d = j as usize / gr;
            self.route[fill[d]] = g as u32;
            fill[d] += 1;
        }
    }

    /// The ghosts standing for slots in the groups of slots `a..b`.
    fn ghosts_of_slots(&self, a: usize, b: usize) -> &[u32] {
        let gr = kernels::GROUP;
        &self.route[self.route_start[a / gr]..self.route_start[b.div_ceil(gr)]]
    }
}

/// Copies the position records `recs` of the slots from `a` on into the ghosts `route`
/// standing for them (`ghost_of[g]` is in `recs`), whose records start at `ghosts`.
///
/// # Safety
/// `ghosts` must be valid for writing the records of `route`, which no one else accesses.
unsafe fn refresh_ghosts(recs: &[Rec4], a: usize, route: &[u32], ghost_of: &[u32], ghosts: *mut Rec4) {
    for &g in route {
        let rec = recs[ghost_of[g as usize] as usize - a];
        // SAFETY: the caller's promise
        unsafe { ghosts.add(g as usize).write(rec) };
    }
}

/// Pair forces of the half list `list` into `p.force` (overwritten, not accumulated), with
/// their elastic energy and largest overlap added to `tot`. `l`/`il` are the periodic
/// lengths and their inverses (0 on open axes); `skin` the Verlet skin [m] and `build` the
/// neighbour list's build count (the chunking is redone when it changes). Runs on `team`
/// (one chunk per thread and a few more; one chunk on a team of one).
///
/// # Panics
/// When called in a build without the kernel ([`AVAILABLE`] false) or with `D` not 2 or 3.
#[allow(clippy::too_many_arguments)]
pub fn pair_forces_dense<const D: usize, L: LawKernel + SimdLaw>(
    p: &mut Particles<D>,
    list: &PairList,
    l: [f64; D],
    il: [f64; D],
    _law: &L,
    ws: &mut DenseWorkspace,
    skin: f64,
    build: u64,
    team: &Team,
    tot: &mut ForceTotals,
) {
    assert!(AVAILABLE && (D == 2 || D == 3), "dense kernel unavailable");
    ws.plan(list, &p.pos, &l, skin, build, team.threads());
    if ws.packed.take() != Some(build) {
        pack(team, p, ws);
    }
    let mut l3 = [0.0; 3];
    let mut il3 = [0.0; 3];
    l3[..D].copy_from_slice(&l);
    il3[..D].copy_from_slice(&il);
    let ctx = Ctx {
        pos: &ws.pos,
        slots: ws.slots,
        list,
        l: l3,
        il: il3,
        wrap: &ws.wrap,
        pair_i: &ws.pair_i,
        wrap_before: &ws.wrap_before,
        checked: ws.checked,
        avx512: avx512(),
    };
    let (bounds, far, far_start) = (&ws.chunks, &ws.far, &ws.far_start);
    {
        let force = Disjoint::new(&mut ws.force);
        let out = Disjoint::new(&mut ws.out);
        team.for_each(out.len(), |k| {
            let (a, b) = (bounds[k], bounds[k + 1]);
            // SAFETY: chunk k writes only its own slots' records, its own ghosts' (the
            // plan's `far` of the chunk) and its own output
            let o = unsafe { &mut out.range(k, k + 1)[0] };
            let far = &far[far_start[k]..far_start[k + 1]];
            let (e, m) = unsafe { chunk::<L>(&ctx, a, b, force.as_mut_ptr(), far) };
            o.energy = e;
            o.max_overlap = m;
        });
    }
    let mut energy = 0.0;
    let mut max_ov: f64 = 0.0;
    for o in &ws.out {
        energy += o.energy;
        max_ov = max_ov.max(o.max_overlap);
    }
    if std::mem::take(&mut ws.defer) {
        ws.pending = true;
    } else {
        fused::apply_and_unpack(team, ws, &mut p.force, None, None);
    }
    tot.elastic_energy_j += energy;
    tot.max_overlap_m = tot.max_overlap_m.max(max_ov);
}

/// True when the CPU runs the AVX-512 build of the kernel (detected once).
fn avx512() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        static DETECTED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *DETECTED.get_or_init(|| {
            std::env::var_os("GRAINWAVE_NO_AVX512").is_none()
                && is_x86_feature_detected!("avx512f")
                && is_x86_feature_detected!("avx512vl")
        })
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// `[x, y, z, r]` records from the particles' arrays (and their ghosts'), in blocks on the
/// team.
fn pack<const D: usize>(team: &Team, p: &Particles<D>, ws: &mut DenseWorkspace) {
    let n = ws.slots;
    let recs = Disjoint::new(&mut ws.pos);
    let ws = &*ws;
    team.for_each(n.div_ceil(BLOCK), |k| {
        let (a, b) = (k * BLOCK, ((k + 1) * BLOCK).min(n));
        // SAFETY: block k writes only its own records and the ghosts of its slots
        let blk = unsafe { recs.range(a, b) };
        transpose::to_records(p.pos.each_ref().map(|s| &s[a..b]), &p.radius[a..b], blk);
        let ghosts = recs.as_mut_ptr().wrapping_add(n);
        unsafe { refresh_ghosts(blk, a, ws.ghosts_of_slots(a, b), &ws.ghost_of, ghosts) };
    });
}

struct Ctx<'a> {
    /// position records: the slots', then the ghosts'
    pos: &'a [Rec4],
    /// number of slots
    slots: usize,
    list: &'a PairList,
    l: [f64; 3],
    il: [f64; 3],
    /// per slot: has a pair across a periodic boundary
    wrap: &'a [bool],
    /// per pair: its particle `i` (AVX-512 only)
    pair_i: &'a [u32],
    /// per slot: slots before it with a pair across a periodic boundary (AVX-512 only)
    wrap_before: &'a [u32],
    /// every `j` of the list is below `pos.len()` (checked by the plan)
    checked: bool,
    /// run the AVX-512 build of the kernel
    avx512: bool,
}

/// The pairs of the slots `a..b`, their forces into the records from `force` on (the
/// chunk's slots and, for the partners beyond `b`, the ghosts of `far`, in pair order).
///
/// # Safety
/// `force` must hold every slot's and ghost's record, and no one else may access the chunk's
/// slots and ghosts meanwhile.
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
unsafe fn chunk<L: SimdLaw>(ctx: &Ctx<'_>, a: usize, b: usize, force: *mut Rec4, far: &[u32]) -> (f64, f64) {
    // SAFETY: AVX2 is enabled at compile time (cfg above), AVX-512 checked at run time; the
    // kernel checks its ranges up front (list invariants: `start` ascending, `j[q] < n`).
    unsafe {
        if ctx.avx512 {
            avx512::chunk::<L>(ctx, a, b, force, far)
        } else {
            avx2::chunk::<L>(ctx, a, b, force, far)
        }
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "avx2")))]
unsafe fn chunk<L: SimdLaw>(
    _ctx: &Ctx<'_>,
    _a: usize,
    _b: usize,
    _force: *mut Rec4,
    _far: &[u32],
) -> (f64, f64) {
    unreachable!("the dense kernel needs AVX2")
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
mod avx2;
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
mod avx512;
mod fused;
mod transpose;
pub use fused::{kick_drift_pack, unpack_kick_energy, unpack_kick_energy_drift};
