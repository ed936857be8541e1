//! Contacts with tangential forces and rotation (2-D and 3-D): the normal law of
//! [`super::pair_forces`] plus the Mindlin force history, Coulomb friction, torques and
//! rolling resistance of [`crate::contact::tangential`].
//!
//! Geometry: n̂ = (x_i − x_j)/r points from j to i; the contact point lies R_i − δ/2 from i.
//! Relative velocity there: v_rel = (v_i − v_j) − (R_i' ω_i + R_j' ω_j) × n̂ (R' = R − δ/2);
//! v_t = v_rel − (v_rel·n̂)n̂. With [`VelocityArm::Radius`] (LAMMPS's `pair granular`) the
//! spring and dashpot see the velocity with the full radii R instead of R', while the power
//! (and so the booked dissipation) keeps the contact-point velocity the torques act through. The tangential force F_t acts on i, −F_t on j; torques
//! τ_i = −R_i' n̂ × F_t and τ_j = −R_j' n̂ × F_t.
//!
//! Dissipation is booked per contact and step to the order of velocity Verlet: the
//! non-conservative force G = F_t + (F_n − F_el)n̂ (tangential plus normal dashpot) does the
//! work W = (Δt/2)(G_n + G_{n+1})·v_rel,n+½ on the bodies over the step (a trapezoid in the
//! force with the mid-step velocity, the same sum Verlet's kinetic energy changes by), so the
//! contact dissipates D = −W − ΔU_t (U_t the tangential spring's energy). Booking the power
//! at the step's end instead (−G_{n+1}·v_rel,n+½ Δt) is a right-point rule, first order in Δt.
use super::{ContactRecord, ForceTotals};
use crate::contact::LawKernel;
use crate::contact::tangential::{Rolling, VelocityArm};
use crate::neighbor::WallList;
use crate::particles::Rotation;
use crate::{Particles, Wall};

/// Tangential force history of one list of contacts: F_t (D components), the contact
/// radius a and the non-conservative force G at the last step, aligned with the list.
#[derive(Debug, Clone, Default)]
pub struct History<const D: usize> {
    /// elastic tangential force on the first body [N]
    pub ft: Vec<[f64; D]>,
    /// contact radius (or overlap, for linear contacts) at the last step [m]
    pub a: Vec<f64>,
    /// non-conservative force on the first body at the last step, G = F_t + (F_n − F_el)n̂
    /// (for the trapezoid of its work over the next step) [N]
    pub g: Vec<[f64; D]>,
}

impl<const D: usize> History<D> {
    /// Sized for `n` contacts (new entries are zero).
    pub fn fit(&mut self, n: usize) {
        self.ft.resize(n, [0.0; D]);
        self.a.resize(n, 0.0);
        self.g.resize(n, [0.0; D]);
    }

    /// Reorders after a neighbour-list rebuild: entry k takes old entry `map[k]` (zero if new).
    pub fn remap(&mut self, map: &[u32]) {
        let (ft, a) = (std::mem::take(&mut self.ft), std::mem::take(&mut self.a));
        let g = std::mem::take(&mut self.g);
        self.ft = map
            .iter()
            .map(|&m| ft.get(m as usize).copied().unwrap_or([0.0; D]))
            .collect();
        self.g = map
            .iter()
            .map(|&m| g.get(m as usize).copied().unwrap_or([0.0; D]))
            .collect();
        self.a = map
            .iter()
            .map(|&m| a.get(m as usize).copied().unwrap_or(0.0))
            .collect();
    }
}

/// Friction settings of one evaluation.
#[derive(Debug, Clone, Copy)]
pub struct Friction {
    /// Coulomb coefficient μ
    pub mu: f64,
    /// tangential dashpot ratio (γ_t = ratio·γ_n)
    pub damping_ratio: f64,
    /// rolling resistance, if any
    pub rolling: Option<Rolling>,
    /// the lever arm of the rotational relative velocity the spring and dashpot see
    pub arm: VelocityArm,
    /// on sliding, the spring takes the cap plus the dashpot's force γ_t v_t (LAMMPS's `pair
    /// granular`, with [`crate::contact::damping::DampingRule::LammpsTsuji`]) instead of the cap
    pub spring_keeps_dashpot: bool,
    /// time step [s] of the spring increment −k_t v_t dt (0 for the force evaluation of a
    /// build or refresh, which reads the springs without advancing them)
    pub dt: f64,
    /// evaluate the touching contacts on lanes where the laws allow it
    /// ([`super::frictional_lanes`]; the same numbers as pair by pair)
    pub lanes: bool,
}

/// ω × n̂ for the rotation components of dimension D (2-D: ω along z).
#[inline(always)]
pub(super) fn omega_cross<const D: usize>(w: [f64; 3], n: &[f64; D]) -> [f64; D] {
    let mut r = [0.0; D];
    if D == 2 {
        r[0] = -w[2] * n[1];
        r[1] = w[2] * n[0];
    } else if D == 3 {
        r[0] = w[1] * n[2] - w[2] * n[1];
        r[1] = w[2] * n[0] - w[0] * n[2];
        r[2] = w[0] * n[1] - w[1] * n[0];
    }
    r
}

/// a × b as a rotation vector (2-D: z only).
#[inline(always)]
pub(super) fn cross<const D: usize>(a: &[f64; D], b: &[f64; D]) -> [f64; 3] {
    if D == 2 {
        [0.0, 0.0, a[0] * b[1] - a[1] * b[0]]
    } else if D == 3 {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    } else {
        [0.0; 3]
    }
}

#[inline(always)]
pub(super) fn omega_of(omega: &[Vec<f64>; 3], i: usize) -> [f64; 3] {
    let get = |c: usize| omega[c].get(i).copied().unwrap_or(0.0);
    [get(0), get(1), get(2)]
}

/// The tangential part of one contact. Returns (total tangential force on body 1, elastic
/// tangential energy now, elastic tangential energy at the last step).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn tangential<const D: usize, L: LawKernel>(
    law: &L,
    hist_ft: &mut [f64; D],
    hist_a: &mut f64,
    n: &[f64; D],
    v_rel: &[f64; D],
    kind: u8,
    kt_coef: f64,
    delta: f64,
    fn_total: f64,
    damp_n: f64,
    fr: &Friction,
) -> ([f64; D], f64, f64) {
    // damp_n: the normal dashpot's coefficient at this overlap (its δ-scale included) [N·s/m]
    let vn: f64 = (0..D).map(|c| v_rel[c] * n[c]).sum();
    let vt: [f64; D] = std::array::from_fn(|c| v_rel[c] - vn * n[c]);
    // k_t = kt·a(δ) where the law scales it (Hertz: a = √δ, the contact radius), else kt
    let scales = law.tangential_scales(kind);
    let stiffness = |a: f64| if scales { kt_coef * a } else { kt_coef };
    let mut ft = *hist_ft;
    let old2: f64 = ft.iter().map(|x| x * x).sum();
    let kt_old = stiffness(*hist_a);
    let u_old = if kt_old > 0.0 { old2 / (2.0 * kt_old) } else { 0.0 };
    // rotate the stored force into the new tangent plane, keeping its magnitude
    let fn_dot: f64 = (0..D).map(|c| ft[c] * n[c]).sum();
    for c in 0..D {
        ft[c] -= fn_dot * n[c];
    }
    let new2: f64 = ft.iter().map(|x| x * x).sum();
    if new2 > 0.0 {
        let s = (old2 / new2).sqrt();
        ft.iter_mut().for_each(|x| *x *= s);
    }
    // stiffness, and rescaling with a shrinking contact radius (Hertz contacts)
    let a = law.tangential_measure(kind, delta);
    let kt = stiffness(a);
    if scales && a < *hist_a && *hist_a > 0.0 {
        let f = a / *hist_a;
        ft.iter_mut().for_each(|x| *x *= f);
    }
    // spring increment, dashpot, then the Coulomb cap on their sum
    let gamma = fr.damping_ratio * damp_n;
    let mut spring: [f64; D] = std::array::from_fn(|c| ft[c] - kt * vt[c] * fr.dt);
    let mut total: [f64; D] = std::array::from_fn(|c| spring[c] - gamma * vt[c]);
    let cap = fr.mu * fn_total;
    let mag2: f64 = total.iter().map(|x| x * x).sum();
    if mag2 > cap * cap {
        let s = if mag2 > 0.0 { cap / mag2.sqrt() } else { 0.0 };
        total.iter_mut().for_each(|x| *x *= s);
        // sliding: the spring holds the capped force itself (|F_s| ≤ μF_n, so its stored
        // energy stays bounded as the contact forms or fades), or, with LAMMPS's rule, the
        // capped force plus the dashpot's share (spring + dashpot = the cap; Luding 2008)
        spring = if fr.spring_keeps_dashpot {
            std::array::from_fn(|c| total[c] + gamma * vt[c])
        } else {
            total
        };
    }
    *hist_ft = spring;
    *hist_a = a;
    let u_new = if kt > 0.0 {
        spring.iter().map(|x| x * x).sum::<f64>() / (2.0 * kt)
    } else {
        0.0
    };
    (total, u_new, u_old)
}

/// Energy one contact dissipated over the step [J]: D = −(Δt/2)(G_old + G_new)·v_rel − ΔU_t
/// (module docs), with v_rel the mid-step relative velocity at the contact point.
#[inline(always)]
pub(super) fn step_dissipation<const D: usize>(
    g_old: &[f64; D],
    g_new: &[f64; D],
    v_rel: &[f64; D],
    u_new: f64,
    u_old: f64,
    dt: f64,
) -> f64 {
    let w: f64 = (0..D).map(|c| (g_old[c] + g_new[c]) * v_rel[c]).sum();
    -0.5 * dt * w - (u_new - u_old)
}

/// The normal force of a contact and its dashpot coefficient γ·s(δ): without damping the
/// elastic force; with it F = max(F_el + γ s(δ) δ̇, 0), δ̇ = −v_rel·n̂ (a dashpot never
/// pulls). The coefficient is the tangential dashpot's too. One rule for pairs and walls.
#[inline(always)]
pub(super) fn damped_normal<const D: usize, L: LawKernel, const DAMP: bool>(
    law: &L,
    kind: u8,
    fel: f64,
    damp: f64,
    delta: f64,
    v_rel: &[f64; D],
    nn: &[f64; D],
) -> (f64, f64) {
    if !DAMP {
        return (fel, 0.0);
    }
    let gamma = damp * law.damping_scale(kind, delta);
    let ddot = -(0..D).map(|c| v_rel[c] * nn[c]).sum::<f64>();
    ((fel + gamma * ddot).max(0.0), gamma)
}

/// Elastic energy of a stored tangential force [J] (released when the contact opens).
#[inline(always)]
pub(super) fn stored_energy<const D: usize, L: LawKernel>(
    law: &L,
    ft: &[f64; D],
    a: f64,
    kind: u8,
    kt_coef: f64,
) -> f64 {
    let kt = if law.tangential_scales(kind) {
        kt_coef * a
    } else {
        kt_coef
    };
    if kt > 0.0 {
        ft.iter().map(|x| x * x).sum::<f64>() / (2.0 * kt)
    } else {
        0.0
    }
}

/// Rolling torque on body 1 (body 2 gets the opposite).
#[inline(always)]
pub(super) fn rolling_torque(r: &Rolling, w_rel: [f64; 3], r_star: f64, fn_total: f64) -> [f64; 3] {
    let mag = (w_rel[0] * w_rel[0] + w_rel[1] * w_rel[1] + w_rel[2] * w_rel[2]).sqrt();
    if mag == 0.0 {
        return [0.0; 3];
    }
    let t = r.coefficient * r_star * fn_total / mag.max(r.omega0);
    [-t * w_rel[0], -t * w_rel[1], -t * w_rel[2]]
}

/// Wall forces with friction; sets each wall's `force`.
#[allow(clippy::too_many_arguments)]
pub fn wall_forces_frictional<const D: usize, L: LawKernel, const DAMP: bool, const RECORD: bool>(
    p: &mut Particles<D>,
    walls: &mut [Wall<D>],
    lists: &[WallList],
    hist: &mut [History<D>],
    law: &L,
    fr: &Friction,
    rec: &mut ContactRecord,
    tot: &mut ForceTotals,
) {
    if RECORD {
        rec.wall_overlap.resize_with(walls.len(), Vec::new);
        rec.wall_force.resize_with(walls.len(), Vec::new);
        rec.wall_tangential.resize_with(walls.len(), Vec::new);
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
    for (w, ((wall, list), h)) in walls.iter_mut().zip(lists).zip(hist.iter_mut()).enumerate() {
        h.fit(list.i.len());
        let nw = wall.normal;
        let vw = wall.velocity;
        let mut fw = [0.0; D];
        let mut kw = 0.0;
        if RECORD {
            rec.wall_overlap[w].resize(list.i.len(), 0.0);
            rec.wall_force[w].resize(list.i.len(), 0.0);
            rec.wall_tangential[w].resize(list.i.len(), [0.0; 3]);
        }
        for (q, &i) in list.i.iter().enumerate() {
            let i = i as usize;
            let mut dist = 0.0;
            for c in 0..D {
                dist += (wall.point[c] - pos[c][i]) * nw[c];
            }
            if dist < 0.0 && tot.escaped.is_none() {
                tot.escaped = Some((i, w));
            }
            let delta = radius[i] - dist;
            // n̂ from the wall to the particle is −n (the outward normal points away)
            let nn: [f64; D] = std::array::from_fn(|c| -nw[c]);
            if delta <= 0.0 {
                if h.a[q] > 0.0 {
                    let kt = list.kt.get(q).copied().unwrap_or(0.0);
                    let u_old = stored_energy(law, &h.ft[q], h.a[q], list.kind[q], kt);
                    let wi = omega_of(&rot.omega, i);
                    let wxn = omega_cross(std::array::from_fn(|k| radius[i] * wi[k]), &nn);
                    let v_rel: [f64; D] = std::array::from_fn(|c| vel[c][i] - vw[c] - wxn[c]);
                    tot.dissipated_step_j += step_dissipation(&h.g[q], &[0.0; D], &v_rel, 0.0, u_old, fr.dt);
                }
                h.ft[q] = [0.0; D];
                h.a[q] = 0.0;
                h.g[q] = [0.0; D];
                if RECORD {
                    rec.wall_overlap[w][q] = delta;
                    rec.wall_force[w][q] = 0.0;
                    rec.wall_tangential[w][q] = [0.0; 3];
                }
                continue;
            }
            let kind = list.kind[q];
            let (fel, u) = law.elastic_in(kind, list.k[q], delta, &list.line, q);
            let ri = radius[i] - 0.5 * delta;
            let wi = omega_of(&rot.omega, i);
            let wxn = omega_cross([ri * wi[0], ri * wi[1], ri * wi[2]], &nn);
            let v_rel: [f64; D] = std::array::from_fn(|c| vel[c][i] - vw[c] - wxn[c]);
            let v_spring = match fr.arm {
                VelocityArm::ContactPoint => v_rel,
                VelocityArm::Radius => {
                    let a = radius[i];
                    let wxn = omega_cross([a * wi[0], a * wi[1], a * wi[2]], &nn);
                    std::array::from_fn(|c| vel[c][i] - vw[c] - wxn[c])
                }
            };
            let damp = if DAMP { list.damp[q] } else { 0.0 };
            let (fnt, gamma) = damped_normal::<D, L, DAMP>(law, kind, fel, damp, delta, &v_rel, &nn);
            let g_old = h.g[q];
            let (ftan, ut, ut_old) = tangential(
                law,
                &mut h.ft[q],
                &mut h.a[q],
                &nn,
                &v_spring,
                kind,
                list.kt.get(q).copied().unwrap_or(0.0),
                delta,
                fnt,
                gamma,
                fr,
            );
            let g_new: [f64; D] = std::array::from_fn(|c| ftan[c] + (fnt - fel) * nn[c]);
            tot.dissipated_step_j += step_dissipation(&g_old, &g_new, &v_rel, ut, ut_old, fr.dt);
            h.g[q] = g_new;
            tot.elastic_energy_j += u + ut;
            tot.max_overlap_m = tot.max_overlap_m.max(delta);
            kw += law.tangent_stiffness_in(kind, list.k[q], delta, &list.line, q);
            if RECORD {
                rec.wall_overlap[w][q] = delta;
                rec.wall_force[w][q] = fnt;
                rec.wall_tangential[w][q] = std::array::from_fn(|c| if c < D { ftan[c] } else { 0.0 });
            }
            let mut pw = 0.0;
            for c in 0..D {
                let fc = fnt * nn[c] + ftan[c];
                force[c][i] += fc;
                fw[c] -= fc;
                pw += fc * vw[c];
            }
            if wall.is_driven() {
                tot.wall_power_w += pw;
            }
            let tq = cross(&nn, &ftan);
            let mut ti = [-ri * tq[0], -ri * tq[1], -ri * tq[2]];
            if let Some(roll) = &fr.rolling {
                let tr = rolling_torque(roll, wi, radius[i], fnt);
                for c in 0..3 {
                    ti[c] += tr[c];
                    tot.damping_power_w -= tr[c] * wi[c];
                }
            }
            for &c in Rotation::components(D) {
                rot.torque[c][i] += ti[c];
            }
        }
        wall.force = fw;
        wall.stiffness = kw;
    }
}
