//! Chains: pairs exactly (i, i + 1). A generic kernel for any dimension, and an explicit
//! SIMD kernel for 1-D chains (no square root or division for |d|, four pairs per
//! instruction, branch-free contact test).
use super::simd::SimdLaw;
use super::{ContactRecord, ForceTotals};
use crate::Particles;
use crate::contact::LawKernel;
use crate::neighbor::PairList;
use wide::f64x4;

/// Pair forces of a chain whose pairs are exactly (i, i + 1) (the neighbour list says so,
/// see [`crate::neighbor::NeighborList::is_chain`]): the same physics as [`pair_forces`], in
/// two branch-free passes over contiguous arrays (pair forces, then their sums per particle)
/// that the compiler vectorises. `s` is scratch of one value per pair.
pub fn chain_forces<const D: usize, L: LawKernel, const DAMP: bool, const RECORD: bool>(
    p: &mut Particles<D>,
    list: &PairList,
    law: &L,
    s: &mut [f64],
    rec: &mut ContactRecord,
    tot: &mut ForceTotals,
) {
    let m = list.len();
    if RECORD {
        rec.pair_overlap.resize(m, 0.0);
        rec.pair_force.resize(m, 0.0);
    }
    let (pos, vel, force) = (&p.pos, &p.vel, &mut p.force);
    let mut energy = 0.0;
    let mut dpow = 0.0;
    let mut max_ov: f64 = 0.0;
    let (rsum, kk) = (&list.rsum[..m], &list.stiffnesses()[..m]);
    let s = &mut s[..m];
    let x: [&[f64]; D] = std::array::from_fn(|c| &pos[c][..m + 1]);
    let v: [&[f64]; D] = std::array::from_fn(|c| &vel[c][..m + 1]);
    for q in 0..m {
        let mut r2 = 0.0;
        let mut vn = 0.0;
        for c in 0..D {
            let d = x[c][q] - x[c][q + 1];
            r2 += d * d;
            if DAMP {
                vn += (v[c][q] - v[c][q + 1]) * d;
            }
        }
        let r = r2.sqrt();
        let delta = rsum[q] - r;
        let touching = delta > 0.0;
        let dp = delta.max(0.0);
        let kind = if L::MIXED { list.kind[q] } else { 0 };
        let (fel, u) = law.elastic_in(kind, kk[q], dp, &list.line, q);
        let inv_r = 1.0 / r;
        let f = if DAMP {
            let ddot = -vn * inv_r;
            let ft = (fel + list.damp[q] * law.damping_scale(kind, dp) * ddot).max(0.0);
            let ft = if touching { ft } else { 0.0 };
            dpow += (ft - fel) * ddot;
            ft
        } else {
            fel
        };
        energy += u;
        max_ov = max_ov.max(delta);
        if RECORD {
            rec.pair_overlap[q] = delta;
            rec.pair_force[q] = f;
        }
        s[q] = f * inv_r;
    }
    let s = &s[..m];
    for c in 0..D {
        let (x, fc) = (&pos[c][..m + 1], &mut force[c][..m + 1]);
        // g = s·(x_q − x_{q+1}) is the force of pair q on its first bead; the second gets −g
        let mut prev = 0.0;
        for q in 0..m {
            let g = s[q] * (x[q] - x[q + 1]);
            fc[q] += g - prev;
            prev = g;
        }
        fc[m] -= prev;
    }
    tot.elastic_energy_j += energy;
    tot.damping_power_w += dpow;
    tot.max_overlap_m = tot.max_overlap_m.max(max_ov);
}

#[inline(always)]
fn load(s: &[f64], i: usize) -> f64x4 {
    let a: [f64; 4] = s[i..i + 4].try_into().expect("four lanes");
    f64x4::from(a)
}

#[inline(always)]
fn store(s: &mut [f64], i: usize, v: f64x4) {
    s[i..i + 4].copy_from_slice(&v.to_array());
}

/// The 1-D chain kernel: positions `x`, velocities `v`, forces `f` (added to) of `m + 1`
/// beads on a line with pairs (q, q + 1); `g` is scratch (one value per pair). Same physics as
/// [`chain_forces`]; four pairs per step with `wide::f64x4`, the last `m mod 4` scalar.
#[allow(clippy::too_many_arguments)]
pub fn chain_forces_1d<L: SimdLaw + LawKernel, const DAMP: bool, const RECORD: bool>(
    x: &[f64],
    v: &[f64],
    f: &mut [f64],
    list: &PairList,
    law: &L,
    g: &mut [f64],
    rec: &mut ContactRecord,
    tot: &mut ForceTotals,
) {
    let m = list.len();
    if RECORD {
        rec.pair_overlap.resize(m, 0.0);
        rec.pair_force.resize(m, 0.0);
    }
    let (x, v, g) = (&x[..m + 1], &v[..m + 1], &mut g[..m]);
    let (rsum, kk) = (&list.rsum[..m], &list.stiffnesses()[..m]);
    let damp: &[f64] = if DAMP { &list.damp[..m] } else { &[] };
    let zero = f64x4::ZERO;
    let (mut e4, mut p4, mut mx4) = (zero, zero, f64x4::splat(f64::NEG_INFINITY));
    let m4 = m / 4 * 4;
    for q in (0..m4).step_by(4) {
        let d = load(x, q) - load(x, q + 1);
        let delta = load(rsum, q) - d.abs();
        let dp = delta.max(zero);
        let (fel, u) = L::elastic4(load(kk, q), dp);
        let ft = if DAMP {
            // δ̇ = −(v_q − v_{q+1})·sign(d)
            let ddot = -(load(v, q) - load(v, q + 1)).flip_signs(d);
            let ft = (fel + load(damp, q) * L::damping_scale4(dp) * ddot).max(zero);
            let ft = delta.simd_gt(zero).select(ft, zero);
            p4 += (ft - fel) * ddot;
            ft
        } else {
            fel
        };
        e4 += u;
        mx4 = mx4.max(delta);
        if RECORD {
            store(&mut rec.pair_overlap, q, delta);
            store(&mut rec.pair_force, q, ft);
        }
        // the pair pushes bead q along sign(d), bead q + 1 the other way
        store(g, q, ft.copysign(d));
    }
    let (mut e, mut p, mut mx) = (
        e4.reduce_add(),
        p4.reduce_add(),
        mx4.to_array().into_iter().fold(0.0, f64::max),
    );
    for q in m4..m {
        let d = x[q] - x[q + 1];
        let delta = rsum[q] - d.abs();
        let dp = delta.max(0.0);
        let (fel, u) = law.elastic(0, kk[q], dp);
        let ft = if DAMP {
            let ddot = -(v[q] - v[q + 1]) * d.signum();
            let ft = (fel + damp[q] * law.damping_scale(0, dp) * ddot).max(0.0);
            let ft = if delta > 0.0 { ft } else { 0.0 };
            p += (ft - fel) * ddot;
            ft
        } else {
            fel
        };
        e += u;
        mx = mx.max(delta);
        if RECORD {
            rec.pair_overlap[q] = delta;
            rec.pair_force[q] = ft;
        }
        g[q] = ft.copysign(d);
    }
    let f = &mut f[..m + 1];
    for q in 0..m {
        f[q] += g[q];
    }
    for q in 0..m {
        f[q + 1] -= g[q];
    }
    tot.elastic_energy_j += e;
    tot.damping_power_w += p;
    tot.max_overlap_m = tot.max_overlap_m.max(mx);
}
