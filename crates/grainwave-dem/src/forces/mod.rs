//! The force loops: pairs from the half list (Newton's third law applied once per pair) and
//! particles against walls. They run on plain arrays; the law is a type parameter, damping
//! and per-pair recording are compile-time switches, so the benchmark path carries no
//! measurement code.
mod chain;
pub mod dense;
pub mod frictional;
pub mod frictional_buffer;
mod frictional_lanes;
pub mod frictional_pairs;
pub mod simd;

pub use chain::{chain_forces, chain_forces_1d};

use crate::contact::LawKernel;
use crate::neighbor::{PairList, WallList};
use crate::simbox::min_image;
use crate::{Particles, Wall};
use frictional::History;

/// Totals gathered by one force evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ForceTotals {
    /// elastic energy stored in all contacts [J]
    pub elastic_energy_j: f64,
    /// power dissipated at this evaluation by the contacts booked as a power (the chain
    /// kernels' dashpots, rolling resistance), Σ (F − F_el)·δ̇ [W]
    pub damping_power_w: f64,
    /// energy the frictional contacts dissipated over the step that ended with this
    /// evaluation, already integrated over it (`forces::frictional`) [J]
    pub dissipated_step_j: f64,
    /// power delivered to the particles by moving walls, Σ F_wall→particle · v_wall [W]
    pub wall_power_w: f64,
    /// largest overlap [m]
    pub max_overlap_m: f64,
    /// a particle centre crossed a wall plane: (particle slot, wall index)
    pub escaped: Option<(usize, usize)>,
}

/// Per-contact recording: overlap and total normal force of each pair (aligned with the
/// pair list) and of each wall candidate (aligned with each wall list).
#[derive(Debug, Clone, Default)]
pub struct ContactRecord {
    /// overlap δ of each pair [m] (negative: gap)
    pub pair_overlap: Vec<f64>,
    /// total normal force of each pair [N] (0 when apart)
    pub pair_force: Vec<f64>,
    /// overlap per wall candidate [m]
    pub wall_overlap: Vec<Vec<f64>>,
    /// normal force per wall candidate [N]
    pub wall_force: Vec<Vec<f64>>,
    /// total tangential force on the first body of each pair [N] (frictional contacts only;
    /// three components, unused ones zero)
    pub pair_tangential: Vec<[f64; 3]>,
    /// total tangential force on the particle of each wall candidate [N] (frictional only)
    pub wall_tangential: Vec<Vec<[f64; 3]>>,
}

/// Energy a dashpot dissipated over the step [J]: −(Δt/2)(G_old + G_new)·v_rel, the
/// trapezoid of its force G with the mid-step relative velocity (velocity Verlet's own sum;
/// see `forces::frictional`).
#[inline(always)]
fn dashpot_step<const D: usize>(g_old: &[f64; D], g_new: &[f64; D], v_rel: &[f64; D], dt: f64) -> f64 {
    -0.5 * dt * (0..D).map(|c| (g_old[c] + g_new[c]) * v_rel[c]).sum::<f64>()
}

/// Adds all pair forces to `p.force` (which the caller zeroed).
///
/// `l`/`il` are the periodic lengths and their inverses (0 on open axes). With `DAMP`,
/// `dash.g` keeps each pair's dashpot force for the trapezoid of its work over the next step
/// of length `dt` [s], booked in `tot.dissipated_step_j`.
#[allow(clippy::too_many_arguments)]
pub fn pair_forces<const D: usize, L: LawKernel, const DAMP: bool, const RECORD: bool>(
    p: &mut Particles<D>,
    list: &PairList,
    l: [f64; D],
    il: [f64; D],
    law: &L,
    dash: &mut History<D>,
    dt: f64,
    rec: &mut ContactRecord,
    tot: &mut ForceTotals,
) {
    let n = p.len();
    if RECORD {
        rec.pair_overlap.resize(list.len(), 0.0);
        rec.pair_force.resize(list.len(), 0.0);
    }
    if DAMP {
        dash.fit(list.len());
    }
    let (pos, vel, force) = (&p.pos, &p.vel, &mut p.force);
    let mut energy = 0.0;
    let mut step_j = 0.0;
    let mut max_ov: f64 = 0.0;
    for i in 0..n {
        let (a, b) = (list.start[i] as usize, list.start[i + 1] as usize);
        if a == b {
            continue;
        }
        let xi: [f64; D] = std::array::from_fn(|c| pos[c][i]);
        let vi: [f64; D] = if DAMP {
            std::array::from_fn(|c| vel[c][i])
        } else {
            [0.0; D]
        };
        let mut fi = [0.0; D];
        for q in a..b {
            let j = list.j[q] as usize;
            let mut d = [0.0; D];
            let mut r2 = 0.0;
            for c in 0..D {
                let dc = min_image(xi[c] - pos[c][j], l[c], il[c]);
                d[c] = dc;
                r2 += dc * dc;
            }
            let rs = list.radius_sum(q, i, j, &p.radius);
            if r2 >= rs * rs {
                if RECORD {
                    rec.pair_overlap[q] = rs - r2.sqrt();
                    rec.pair_force[q] = 0.0;
                }
                if DAMP && dash.g[q] != [0.0; D] {
                    // opened during the step: the first half of the trapezoid
                    let v_rel: [f64; D] = std::array::from_fn(|c| vi[c] - vel[c][j]);
                    step_j += list.share(j) * dashpot_step(&dash.g[q], &[0.0; D], &v_rel, dt);
                    dash.g[q] = [0.0; D];
                }
                continue;
            }
            let r = r2.sqrt();
            let delta = rs - r;
            let inv_r = 1.0 / r;
            let kind = if L::MIXED { list.kind[q] } else { 0 };
            let (fel, u) = law.elastic_in(kind, list.stiffness(q, i, j, &p.radius), delta, &list.line, q);
            let mut f = fel;
            if DAMP {
                // δ̇ = −(v_i − v_j)·n̂ with n̂ = d/r pointing from j to i
                let mut vn = 0.0;
                for c in 0..D {
                    vn += (vi[c] - vel[c][j]) * d[c];
                }
                let ddot = -vn * inv_r;
                let ft = (fel + list.damp[q] * law.damping_scale(kind, delta) * ddot).max(0.0);
                let g_new: [f64; D] = std::array::from_fn(|c| (ft - fel) * d[c] * inv_r);
                let v_rel: [f64; D] = std::array::from_fn(|c| vi[c] - vel[c][j]);
                step_j += list.share(j) * dashpot_step(&dash.g[q], &g_new, &v_rel, dt);
                dash.g[q] = g_new;
                f = ft;
            }
            energy += list.share(j) * u;
            max_ov = max_ov.max(delta);
            if RECORD {
                rec.pair_overlap[q] = delta;
                rec.pair_force[q] = f;
            }
            let s = f * inv_r;
            for c in 0..D {
                let fc = s * d[c];
                fi[c] += fc;
                force[c][j] -= fc;
            }
        }
        for c in 0..D {
            force[c][i] += fi[c];
        }
    }
    tot.elastic_energy_j += energy;
    tot.dissipated_step_j += step_j;
    tot.max_overlap_m = tot.max_overlap_m.max(max_ov);
}

/// Adds wall forces to the particles, sets each wall's `force` (the particles' push on it).
/// With `DAMP`, `dash[w].g` keeps each candidate's dashpot force, as in [`pair_forces`].
#[allow(clippy::too_many_arguments)]
pub fn wall_forces<const D: usize, L: LawKernel, const DAMP: bool, const RECORD: bool>(
    p: &mut Particles<D>,
    walls: &mut [Wall<D>],
    lists: &[WallList],
    law: &L,
    dash: &mut Vec<History<D>>,
    dt: f64,
    rec: &mut ContactRecord,
    tot: &mut ForceTotals,
) {
    if RECORD {
        rec.wall_overlap.resize_with(walls.len(), Vec::new);
        rec.wall_force.resize_with(walls.len(), Vec::new);
    }
    if DAMP {
        dash.resize_with(walls.len(), History::default);
        for (h, list) in dash.iter_mut().zip(lists) {
            h.fit(list.i.len());
        }
    }
    for (w, (wall, list)) in walls.iter_mut().zip(lists).enumerate() {
        let n = wall.normal;
        let vw = wall.velocity;
        let mut fw = [0.0; D];
        let mut kw = 0.0;
        if RECORD {
            rec.wall_overlap[w].resize(list.i.len(), 0.0);
            rec.wall_force[w].resize(list.i.len(), 0.0);
        }
        for (q, &i) in list.i.iter().enumerate() {
            let i = i as usize;
            let mut dist = 0.0;
            for c in 0..D {
                dist += (wall.point[c] - p.pos[c][i]) * n[c];
            }
            if dist < 0.0 && tot.escaped.is_none() {
                tot.escaped = Some((i, w));
            }
            let delta = p.radius[i] - dist;
            if delta <= 0.0 {
                if RECORD {
                    rec.wall_overlap[w][q] = delta;
                    rec.wall_force[w][q] = 0.0;
                }
                if DAMP && dash[w].g[q] != [0.0; D] {
                    let v_rel: [f64; D] = std::array::from_fn(|c| p.vel[c][i] - vw[c]);
                    tot.dissipated_step_j += dashpot_step(&dash[w].g[q], &[0.0; D], &v_rel, dt);
                    dash[w].g[q] = [0.0; D];
                }
                continue;
            }
            let kind = if L::MIXED { list.kind[q] } else { 0 };
            let (fel, u) = law.elastic_in(kind, list.k[q], delta, &list.line, q);
            let mut f = fel;
            if DAMP {
                // δ̇ = (v_p − v_w)·n̂
                let mut ddot = 0.0;
                for c in 0..D {
                    ddot += (p.vel[c][i] - vw[c]) * n[c];
                }
                let ft = (fel + list.damp[q] * law.damping_scale(kind, delta) * ddot).max(0.0);
                // the wall pushes the particle along −n̂
                let g_new: [f64; D] = std::array::from_fn(|c| -(ft - fel) * n[c]);
                let v_rel: [f64; D] = std::array::from_fn(|c| p.vel[c][i] - vw[c]);
                tot.dissipated_step_j += dashpot_step(&dash[w].g[q], &g_new, &v_rel, dt);
                dash[w].g[q] = g_new;
                f = ft;
            }
            tot.elastic_energy_j += u;
            tot.max_overlap_m = tot.max_overlap_m.max(delta);
            kw += law.tangent_stiffness_in(kind, list.k[q], delta, &list.line, q);
            if RECORD {
                rec.wall_overlap[w][q] = delta;
                rec.wall_force[w][q] = f;
            }
            // the wall pushes the particle along −n̂
            let mut pw = 0.0;
            for c in 0..D {
                p.force[c][i] -= f * n[c];
                fw[c] += f * n[c];
                pw -= f * n[c] * vw[c];
            }
            if wall.is_driven() {
                tot.wall_power_w += pw;
            }
        }
        wall.force = fw;
        wall.stiffness = kw;
    }
}
