//! The Verlet halves fused with the dense kernel's records: the first half writes the
//! position records (and the ghosts') as it moves each block, the second takes the forces
//! straight from the force records (after adding the ghosts'), so neither reads the
//! particles' arrays again in a pass of its own.
use super::{DenseWorkspace, Rec4, transpose};
use crate::Particles;
use crate::integrator::kernels;
use crate::team::{Disjoint, Team};

/// Velocity Verlet's first half ([`kernels::kick_drift`]) in blocks on the team, each block
/// writing its position records right after (while its positions are in cache), so that the
/// next [`super::pair_forces_dense`] at the same neighbour-list `build` skips its packing pass.
/// Returns max |v| per component, or `None` (nothing done) when the workspace is not
/// planned for this build, thread count and number of particles: the caller then runs
/// [`kernels::kick_drift_blocks`].
#[allow(clippy::too_many_arguments)]
pub fn kick_drift_pack<const D: usize>(
    team: &Team,
    p: &mut Particles<D>,
    ws: &mut DenseWorkspace,
    build: u64,
    h: f64,
    dt: f64,
    g: [f64; D],
) -> Option<[f64; D]> {
    let n = p.len();
    if ws.planned != Some((build, team.threads())) || ws.slots != n {
        ws.packed = None;
        return None;
    }
    let (size, blocks) = kernels::blocking(n);
    let mut out = [[0.0; D]; kernels::MAX_BLOCKS];
    {
        let o = Disjoint::new(&mut out);
        let xs = p.pos.each_mut().map(|v| Disjoint::new(&mut v[..n]));
        let vs = p.vel.each_mut().map(|v| Disjoint::new(&mut v[..n]));
        let (f, inv_m, radius) = (&p.force, &p.inv_mass[..n], &p.radius[..n]);
        let recs = Disjoint::new(&mut ws.pos);
        let ws = &*ws;
        team.for_each(blocks, |k| {
            let (a, b) = (k * size, ((k + 1) * size).min(n));
            // SAFETY: block k touches only elements a..b, their ghosts and its own result
            let (r, rec) = unsafe { (&mut o.range(k, k + 1)[0], recs.range(a, b)) };
            let x: [&mut [f64]; D] = std::array::from_fn(|c| unsafe { xs[c].range(a, b) });
            for c in 0..D {
                let v = unsafe { vs[c].range(a, b) };
                r[c] = kernels::kick_drift(x[c], v, &f[c][a..b], &inv_m[a..b], h, dt, g[c]);
            }
            transpose::to_records(x.each_ref().map(|s| &**s), &radius[a..b], rec);
            let ghosts = recs.as_mut_ptr().wrapping_add(n);
            unsafe { super::refresh_ghosts(rec, a, ws.ghosts_of_slots(a, b), &ws.ghost_of, ghosts) };
        });
    }
    ws.packed = Some(build);
    Some(std::array::from_fn(|c| {
        out[..blocks].iter().fold(0.0, |m: f64, r| m.max(r[c]))
    }))
}

/// The second Verlet half of [`kernels::kick_energy_blocks`], taking the forces of the last
/// evaluation (made with [`DenseWorkspace::defer_unpack`]) from the records: per block, the
/// ghosts' forces, the records into `p.force`, then v += h(f/m + g) and Σ m v² per
/// [`kernels::GROUP`] into `groups` (blocks start at group boundaries), summed in order:
/// the same numbers as `kick_energy_blocks` after an ordinary evaluation. Returns `None`
/// (nothing done) when no forces are pending.
pub fn unpack_kick_energy<const D: usize>(
    team: &Team,
    p: &mut Particles<D>,
    ws: &mut DenseWorkspace,
    h: f64,
    g: [f64; D],
    groups: &mut Vec<[f64; D]>,
) -> Option<[f64; D]> {
    if !std::mem::take(&mut ws.pending) {
        return None;
    }
    let n = p.len();
    groups.resize(n.div_ceil(kernels::GROUP), [0.0; D]);
    let kick = Kick {
        v: p.vel.each_mut().map(|v| Disjoint::new(&mut v[..n])),
        inv_m: &p.inv_mass[..n],
        m: &p.mass[..n],
        h,
        g,
        groups: Disjoint::new(groups),
    };
    apply_and_unpack(team, ws, &mut p.force, Some(kick), None);
    Some(kernels::sum_groups(groups))
}

/// [`unpack_kick_energy`] fused with the first half of the next step: per group of
/// [`kernels::GROUP`] slots, the forces from the records (not written to `p.force`, which
/// keeps the forces of an older evaluation), the second Verlet half and its Σ m v², then
/// [`kernels::kick_drift`] with the same forces and `g` (the next step's first half when
/// gravity is constant) and the group's position records, as [`kick_drift_pack`] writes
/// them. The same numbers as `unpack_kick_energy` followed by the next step's
/// `kick_drift_pack`, without writing and reading the forces and velocities in between.
/// Returns (Σ m v² at the full step, max |v| after the next half kick) per component, or
/// `None` (nothing done) when no forces are pending.
#[allow(clippy::too_many_arguments)]
pub fn unpack_kick_energy_drift<const D: usize>(
    team: &Team,
    p: &mut Particles<D>,
    ws: &mut DenseWorkspace,
    h: f64,
    dt: f64,
    g: [f64; D],
    groups: &mut Vec<[f64; D]>,
) -> Option<([f64; D], [f64; D])> {
    if !ws.pending {
        return None;
    }
    ws.pending = false;
    let n = p.len();
    groups.resize(n.div_ceil(kernels::GROUP), [0.0; D]);
    ws.block_vmax.clear();
    ws.block_vmax.resize(ws.slots.div_ceil(UNPACK), [0.0; 3]);
    let kick = Kick {
        v: p.vel.each_mut().map(|v| Disjoint::new(&mut v[..n])),
        inv_m: &p.inv_mass[..n],
        m: &p.mass[..n],
        h,
        g,
        groups: Disjoint::new(groups),
    };
    let drift = Drift {
        x: p.pos.each_mut().map(|x| Disjoint::new(&mut x[..n])),
        radius: &p.radius[..n],
        dt,
    };
    apply_and_unpack(team, ws, &mut p.force, Some(kick), Some(drift));
    ws.packed = ws.planned.map(|(build, _)| build);
    ws.joined += 1;
    let vmax = std::array::from_fn(|c| ws.block_vmax.iter().fold(0.0, |m: f64, r| m.max(r[c])));
    Some((kernels::sum_groups(groups), vmax))
}

/// Slots per item of [`apply_and_unpack`] (a multiple of [`kernels::GROUP`]).
const UNPACK: usize = 16 * kernels::GROUP;

/// The next step's first half in [`unpack_kick_energy_drift`] (its position records go
/// into the workspace's, its max |v| per block of [`UNPACK`] slots into `block_vmax`).
pub(super) struct Drift<'a, const D: usize> {
    x: [Disjoint<f64>; D],
    radius: &'a [f64],
    dt: f64,
}

/// The forces summed on the ghosts `route` added to the records `rec` of the slots from `a`
/// on that they stand for, the ghosts' records zeroed (for the next evaluation).
///
/// # Safety
/// `ghosts` must be valid for the records of `route`, which no one else accesses.
#[inline]
unsafe fn add_ghosts(rec: &mut [Rec4], a: usize, route: &[u32], ghost_of: &[u32], ghosts: *mut Rec4) {
    for &g in route {
        // SAFETY: the caller's promise
        let f = unsafe { &mut *ghosts.add(g as usize) };
        // all four lanes (one vector addition; the fourth is 0 + 0)
        let t = &mut rec[ghost_of[g as usize] as usize - a].0;
        for c in 0..4 {
            t[c] += f.0[c];
        }
        *f = Rec4::default();
    }
}

/// What [`apply_and_unpack`] does after unpacking a block: the second Verlet half.
pub(super) struct Kick<'a, const D: usize> {
    v: [Disjoint<f64>; D],
    inv_m: &'a [f64],
    m: &'a [f64],
    h: f64,
    g: [f64; D],
    groups: Disjoint<[f64; D]>,
}

/// Each block of [`UNPACK`] slots on the team (finer than the kernel's chunks: the ghosts
/// make every group independent of the others, and small items let the threads finish
/// together), per group of slots: the forces summed on the ghosts standing for
/// them (in chunk order), then the records into the particles' arrays, zeroing the records
/// (and the ghosts') for the next evaluation; then `kick` on its slots if given. With
/// `drift` (and `kick`) the forces go per group of slots from the records into `kick` and
/// then `drift` instead (the group's ghosts taking its new positions), and the arrays are
/// not written.
pub(super) fn apply_and_unpack<const D: usize>(
    team: &Team,
    ws: &mut DenseWorkspace,
    force: &mut [Vec<f64>; D],
    kick: Option<Kick<'_, D>>,
    drift: Option<Drift<'_, D>>,
) {
    let n = ws.slots;
    let items = n.div_ceil(UNPACK);
    let (route, route_start, ghost_of) = (&ws.route, &ws.route_start, &ws.ghost_of);
    let recs = Disjoint::new(&mut ws.force);
    let pos = Disjoint::new(&mut ws.pos);
    let vmax = Disjoint::new(&mut ws.block_vmax);
    let arrays = force.each_mut().map(|v| Disjoint::new(&mut v[..n]));
    let gr = kernels::GROUP;
    // the ghosts standing for the slots of group g, and their force and position records
    let ghosts = |g: usize| &route[route_start[g]..route_start[g + 1]];
    team.for_each(items, |d| {
        let (ghost_f, ghost_x) = (
            recs.as_mut_ptr().wrapping_add(n),
            pos.as_mut_ptr().wrapping_add(n),
        );
        let (a, b) = (d * UNPACK, ((d + 1) * UNPACK).min(n));
        debug_assert!(a % gr == 0);
        // SAFETY: block d writes only its own slots, the ghosts standing for them, its
        // groups (blocks start at group boundaries) and maximum
        let rec = unsafe { recs.range(a, b) };
        let joined = kick.is_some() && drift.is_some();
        if !joined {
            // per group: the forces of its ghosts (while its records are in cache), then the
            // records into the arrays
            for s in (0..b - a).step_by(gr) {
                let e = (s + gr).min(b - a);
                unsafe { add_ghosts(&mut rec[s..e], a + s, ghosts((a + s) / gr), ghost_of, ghost_f) };
                let dst: [&mut [f64]; D] = std::array::from_fn(|c| unsafe { arrays[c].range(a + s, a + e) });
                transpose::from_records(&mut rec[s..e], dst);
            }
        }
        let Some(k) = &kick else { return };
        let mut v: [&mut [f64]; D] = std::array::from_fn(|c| unsafe { k.v[c].range(a, b) });
        let sums = unsafe { k.groups.range(a / gr, b.div_ceil(gr)) };
        let (inv_m, m) = (&k.inv_m[a..b], &k.m[a..b]);
        let Some(dr) = &drift else {
            let f: [&[f64]; D] = std::array::from_fn(|c| unsafe { &*arrays[c].range(a, b) });
            kernels::kick_energy_groups(v, f, inv_m, m, k.h, k.g, sums);
            return;
        };
        let x: [&mut [f64]; D] = std::array::from_fn(|c| unsafe { dr.x[c].range(a, b) });
        let pos = unsafe { pos.range(a, b) };
        let mut f = [[0.0; kernels::GROUP]; D];
        let mut top = [0.0; 3];
        for (q, s) in (0..b - a).step_by(gr).enumerate() {
            let e = (s + gr).min(b - a);
            let g = (a + s) / gr;
            unsafe { add_ghosts(&mut rec[s..e], a + s, ghosts(g), ghost_of, ghost_f) };
            transpose::from_records(&mut rec[s..e], f.each_mut().map(|c| &mut c[..e - s]));
            let fs = f.each_ref().map(|c| &c[..e - s]);
            let vs = v.each_mut().map(|c| &mut c[s..e]);
            kernels::kick_energy_groups(vs, fs, &inv_m[s..e], &m[s..e], k.h, k.g, &mut sums[q..q + 1]);
            for c in 0..D {
                let vm = kernels::kick_drift(
                    &mut x[c][s..e],
                    &mut v[c][s..e],
                    fs[c],
                    &inv_m[s..e],
                    k.h,
                    dr.dt,
                    k.g[c],
                );
                top[c] = f64::max(top[c], vm);
            }
            transpose::to_records(
                x.each_ref().map(|c| &c[s..e]),
                &dr.radius[a + s..a + e],
                &mut pos[s..e],
            );
            unsafe { super::refresh_ghosts(&pos[s..e], a + s, ghosts(g), ghost_of, ghost_x) };
        }
        unsafe { vmax.range(d, d + 1)[0] = top };
    });
}
