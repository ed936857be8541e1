//! Statistics of a packing: packing fraction, coordination with and without rattlers, the
//! virial stress tensor and pressure, overlap and force distributions, fabric tensor and
//! the residual forces that say whether it is in mechanical equilibrium.
//!
//! Definitions (V the cell volume of [`super::cell`], N_c the contacts of
//! [`super::contacts`], F^c the force on particle i, l^c its branch vector):
//! - packing fraction φ = Σ πR²/A (2-D, the covered area) or Σ 4/3πR³/V (3-D);
//! - coordination Z = (2N_pp + N_pw)/N (particle–particle contacts count for both
//!   particles, wall contacts for one); rattlers are removed repeatedly: particles with
//!   fewer than D + 1 contacts (frictionless) or 2 (frictional) and their contacts, then
//!   Z_nr is Z over the rest (fixed particles are never rattlers);
//! - stress σ_ab = (1/V) Σ_c F^c_a l^c_b (Love–Weber; compression positive), pressure
//!   p = tr σ / D, deviatoric q = √(3/2 s:s) in 3-D, √(1/2 s:s)·… as |σ₁ − σ₂|/2 in 2-D;
//!   in 2-D V = A·t (t the layer thickness) so σ is in Pa, and `stress_n_per_m` = σ·t;
//! - E* the contact-averaged pair modulus 1/E* = (1−ν_i²)/E_i + (1−ν_j²)/E_j;
//! - force distribution: histogram of f/⟨f⟩ over particle–particle contacts, f = |F^c|;
//! - fabric R_ab = ⟨n_a n_b⟩ over particle–particle contacts (tr R = 1), anisotropy = the
//!   largest minus the smallest principal value;
//! - residual force |F_i + m_i g| (contact forces of the last evaluation, gravity) over
//!   free particles, largest and relative to ⟨f⟩.
use super::cell::Cell;
use super::contacts::{Contact, contacts};
use crate::System;
use serde::Serialize;

/// A histogram.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Histogram {
    /// bin edges (one more than the bins)
    pub edges: Vec<f64>,
    /// counts per bin
    pub counts: Vec<u64>,
    /// probability density per bin (counts / (total · width))
    pub density: Vec<f64>,
}

impl Histogram {
    /// Equal bins of `width` from 0 to the smallest multiple of `width` above every value.
    pub fn of(values: &[f64], width: f64, max_bins: usize) -> Self {
        if values.is_empty() || !(width > 0.0) {
            return Histogram::default();
        }
        let top = values.iter().copied().fold(0.0, f64::max);
        let mut w = width;
        while (top / w).ceil() as usize > max_bins {
            w *= 2.0;
        }
        let nb = ((top / w).floor() as usize + 1).max(1);
        let edges: Vec<f64> = (0..=nb).map(|k| k as f64 * w).collect();
        let mut counts = vec![0u64; nb];
        for &v in values {
            let k = ((v / w).floor().max(0.0) as usize).min(nb - 1);
            counts[k] += 1;
        }
        let total = values.len() as f64;
        let density = counts.iter().map(|&c| c as f64 / (total * w)).collect();
        Histogram {
            edges,
            counts,
            density,
        }
    }
}

/// Statistics of one state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PackingStats {
    /// spatial dimension
    pub dimension: usize,
    /// number of particles
    pub particles: usize,
    /// particle–particle contacts
    pub contacts: usize,
    /// particle–wall contacts
    pub wall_contacts: usize,
    /// cell lower corner [m]
    pub cell_lo_m: Vec<f64>,
    /// cell upper corner [m]
    pub cell_hi_m: Vec<f64>,
    /// what bounds each side of the cell
    pub cell_bounds: Vec<[super::cell::Bound; 2]>,
    /// layer thickness (2-D) [m]
    pub thickness_m: f64,
    /// cell volume [m³] (2-D: area × thickness)
    pub volume_m3: f64,
    /// packing fraction (area fraction in 2-D)
    pub packing_fraction: f64,
    /// mean coordination number Z, every particle and contact
    pub coordination: f64,
    /// Z without rattlers
    pub coordination_no_rattlers: f64,
    /// rattlers removed
    pub rattlers: usize,
    /// contacts a non-rattler needs: D + 1 frictionless, 2 frictional
    pub rattler_threshold: usize,
    /// isostatic Z of frictionless particles, 2D (D + 1 with friction)
    pub isostatic_coordination: f64,
    /// virial stress tensor σ_ab [Pa] (compression positive), row-major D × D
    pub stress_pa: Vec<Vec<f64>>,
    /// 2-D stress σ·t [N/m] (2-D only)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stress_n_per_m: Option<Vec<Vec<f64>>>,
    /// pressure p = tr σ / D [Pa]
    pub pressure_pa: f64,
    /// deviatoric stress q [Pa]: √(3/2 s:s) in 3-D, (σ₁ − σ₂)/2 in 2-D
    pub deviatoric_stress_pa: f64,
    /// contact-averaged effective modulus E* [Pa]
    pub e_star_pa: f64,
    /// p / E*
    pub pressure_over_e_star: f64,
    /// mean overlap of particle–particle contacts [m]
    pub mean_overlap_m: f64,
    /// largest overlap (walls included) [m]
    pub max_overlap_m: f64,
    /// mean overlap relative to the pair's mean diameter R_i + R_j
    pub mean_relative_overlap: f64,
    /// histogram of δ/⟨δ⟩ (particle–particle contacts)
    pub overlap_distribution: Histogram,
    /// mean contact force ⟨f⟩ [N] (particle–particle)
    pub mean_force_n: f64,
    /// largest contact force [N]
    pub max_force_n: f64,
    /// P(f/⟨f⟩): histogram of the contact forces over their mean (particle–particle)
    pub force_distribution: Histogram,
    /// fabric tensor ⟨n⊗n⟩, row-major D × D
    pub fabric: Vec<Vec<f64>>,
    /// principal values of the fabric tensor, descending
    pub fabric_principal: Vec<f64>,
    /// largest minus smallest principal fabric value
    pub fabric_anisotropy: f64,
    /// largest residual force |F_i + m_i g| over free particles [N]
    pub max_residual_force_n: f64,
    /// max residual / ⟨f⟩ (0 without contacts)
    pub residual_ratio: f64,
    /// kinetic energy [J]
    pub kinetic_energy_j: f64,
    /// elastic energy in the contacts [J]
    pub elastic_energy_j: f64,
    /// mean radius [m]
    pub mean_radius_m: f64,
}

/// Principal values (descending) of a symmetric D × D matrix (D ≤ 3).
pub fn principal_values<const D: usize>(m: &[[f64; D]; D]) -> Vec<f64> {
    let mut ev: Vec<f64> = match D {
        1 => vec![m[0][0]],
        2 => {
            let (a, b, d) = (m[0][0], 0.5 * (m[0][1] + m[1][0]), m[1][1]);
            let mid = 0.5 * (a + d);
            let rad = (0.25 * (a - d) * (a - d) + b * b).sqrt();
            vec![mid + rad, mid - rad]
        }
        _ => {
            // symmetric 3×3: the trigonometric solution of the characteristic cubic
            let s = |i: usize, j: usize| 0.5 * (m[i][j] + m[j][i]);
            let p1 = s(0, 1).powi(2) + s(0, 2).powi(2) + s(1, 2).powi(2);
            let q = (s(0, 0) + s(1, 1) + s(2, 2)) / 3.0;
            if p1 == 0.0 {
                vec![s(0, 0), s(1, 1), s(2, 2)]
            } else {
                let p2 = (s(0, 0) - q).powi(2) + (s(1, 1) - q).powi(2) + (s(2, 2) - q).powi(2) + 2.0 * p1;
                let p = (p2 / 6.0).sqrt();
                let b = |i: usize, j: usize| (s(i, j) - if i == j { q } else { 0.0 }) / p;
                let det = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
                    - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
                    + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
                let r = (det / 2.0).clamp(-1.0, 1.0);
                let phi = r.acos() / 3.0;
                let e1 = q + 2.0 * p * phi.cos();
                let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
                vec![e1, 3.0 * q - e1 - e3, e3]
            }
        }
    };
    ev.sort_by(|a, b| b.total_cmp(a));
    ev
}

/// The rattler flags: particles with fewer than `threshold` contacts, removed repeatedly.
pub fn rattlers<const D: usize>(sys: &System<D>, cs: &[Contact<D>], threshold: usize) -> Vec<bool> {
    let n = sys.particles.len();
    let mut count = vec![0usize; n];
    for c in cs {
        count[c.i] += 1;
        if let Some(j) = c.j {
            count[j] += 1;
        }
    }
    let free: Vec<bool> = sys.particles.inv_mass.iter().map(|&m| m > 0.0).collect();
    let mut rattler = vec![false; n];
    loop {
        let mut changed = false;
        for i in 0..n {
            if !rattler[i] && free[i] && count[i] < threshold {
                rattler[i] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
        count.iter_mut().for_each(|c| *c = 0);
        for c in cs {
            let j_ok = c.j.is_none_or(|j| !rattler[j]);
            if !rattler[c.i] && j_ok {
                count[c.i] += 1;
                if let Some(j) = c.j {
                    count[j] += 1;
                }
            }
        }
    }
    rattler
}

/// The virial stress [Pa] of the contacts in the cell (compression positive).
pub fn stress<const D: usize>(cs: &[Contact<D>], cell: &Cell<D>) -> [[f64; D]; D] {
    let v = cell.volume_m3();
    let mut s = [[0.0; D]; D];
    if !(v > 0.0) {
        return s;
    }
    for c in cs {
        let f = c.force_on_i();
        for a in 0..D {
            for b in 0..D {
                s[a][b] += f[a] * c.branch[b];
            }
        }
    }
    for row in s.iter_mut() {
        for x in row.iter_mut() {
            *x /= v;
        }
    }
    s
}

/// Pressure tr σ / D [Pa] of a system now (cheaper than [`stats`]).
pub fn pressure<const D: usize>(sys: &System<D>) -> f64 {
    let s = stress(&contacts(sys), &Cell::of(sys));
    (0..D).map(|c| s[c][c]).sum::<f64>() / D as f64
}

/// Packing fraction of a system now (area fraction in 2-D).
pub fn packing_fraction<const D: usize>(sys: &System<D>) -> f64 {
    let cell = Cell::of(sys);
    let covered: f64 = sys
        .particles
        .radius
        .iter()
        .map(|&r| super::mixture::covered::<D>(r))
        .sum();
    covered / cell.measure()
}

/// Largest residual force |F_i + m_i g| over free particles [N].
pub fn max_residual_force<const D: usize>(sys: &System<D>) -> f64 {
    let p = &sys.particles;
    let g = sys.gravity.at(sys.time);
    let mut m2: f64 = 0.0;
    for i in 0..p.len() {
        if p.inv_mass[i] == 0.0 {
            continue;
        }
        let mut f2 = 0.0;
        for c in 0..D {
            let f = p.force[c][i] + p.mass[i] * g[c];
            f2 += f * f;
        }
        m2 = m2.max(f2);
    }
    m2.sqrt()
}

/// Every statistic of the state.
pub fn stats<const D: usize>(sys: &System<D>) -> PackingStats {
    let cs = contacts(sys);
    let cell = Cell::of(sys);
    let p = &sys.particles;
    let n = p.len();
    let pairs: Vec<&Contact<D>> = cs.iter().filter(|c| c.j.is_some()).collect();
    let n_wall = cs.len() - pairs.len();
    let frictional = sys.laws().tangential().is_active();
    let threshold = if frictional { 2 } else { D + 1 };
    let rattler = rattlers(sys, &cs, threshold);
    let n_r = rattler.iter().filter(|&&r| r).count();
    let mut kept = 0usize;
    for c in &cs {
        if !rattler[c.i] && c.j.is_none_or(|j| !rattler[j]) {
            kept += if c.j.is_some() { 2 } else { 1 };
        }
    }
    let nn = n - n_r;
    let covered: f64 = p.radius.iter().map(|&r| super::mixture::covered::<D>(r)).sum();
    let measure = cell.measure();
    let s = stress(&cs, &cell);
    let trace: f64 = (0..D).map(|c| s[c][c]).sum();
    let pressure = trace / D as f64;
    let dev = {
        let mut ss = 0.0;
        for a in 0..D {
            for b in 0..D {
                let sab = 0.5 * (s[a][b] + s[b][a]) - if a == b { pressure } else { 0.0 };
                ss += sab * sab;
            }
        }
        if D == 3 {
            (1.5 * ss).sqrt()
        } else {
            (0.5 * ss).sqrt()
        }
    };
    let species = &sys.species;
    let e_pair = |c: &Contact<D>| -> f64 {
        let si = &species[p.species[c.i] as usize].material;
        match c.j {
            Some(j) => si.effective_modulus(&species[p.species[j] as usize].material),
            None => si.plane_strain_modulus(),
        }
    };
    let e_star = if pairs.is_empty() {
        species
            .first()
            .map(|s| s.material.effective_modulus(&s.material))
            .unwrap_or(f64::NAN)
    } else {
        pairs.iter().map(|c| e_pair(c)).sum::<f64>() / pairs.len() as f64
    };
    let forces: Vec<f64> = pairs.iter().map(|c| c.force_magnitude()).collect();
    let mean_f = if forces.is_empty() {
        0.0
    } else {
        forces.iter().sum::<f64>() / forces.len() as f64
    };
    let overlaps: Vec<f64> = pairs.iter().map(|c| c.overlap_m).collect();
    let mean_ov = if overlaps.is_empty() {
        0.0
    } else {
        overlaps.iter().sum::<f64>() / overlaps.len() as f64
    };
    let rel_ov = if pairs.is_empty() {
        0.0
    } else {
        pairs
            .iter()
            .map(|c| c.overlap_m / (p.radius[c.i] + p.radius[c.j.unwrap_or(c.i)]))
            .sum::<f64>()
            / pairs.len() as f64
    };
    let norm_by = |v: &[f64], m: f64| -> Vec<f64> {
        if m > 0.0 {
            v.iter().map(|x| x / m).collect()
        } else {
            Vec::new()
        }
    };
    let mut fabric = [[0.0; D]; D];
    for c in &pairs {
        for a in 0..D {
            for b in 0..D {
                fabric[a][b] += c.normal[a] * c.normal[b];
            }
        }
    }
    if !pairs.is_empty() {
        for row in fabric.iter_mut() {
            for x in row.iter_mut() {
                *x /= pairs.len() as f64;
            }
        }
    }
    let principal = principal_values(&fabric);
    let max_res = max_residual_force(sys);
    let to_rows = |m: &[[f64; D]; D]| -> Vec<Vec<f64>> { m.iter().map(|r| r.to_vec()).collect() };
    PackingStats {
        dimension: D,
        particles: n,
        contacts: pairs.len(),
        wall_contacts: n_wall,
        cell_lo_m: cell.lo.to_vec(),
        cell_hi_m: cell.hi.to_vec(),
        cell_bounds: cell.bounds.to_vec(),
        thickness_m: if D == 2 { cell.thickness_m } else { 0.0 },
        volume_m3: cell.volume_m3(),
        packing_fraction: if measure > 0.0 { covered / measure } else { 0.0 },
        coordination: if n > 0 {
            (2 * pairs.len() + n_wall) as f64 / n as f64
        } else {
            0.0
        },
        coordination_no_rattlers: if nn > 0 { kept as f64 / nn as f64 } else { 0.0 },
        rattlers: n_r,
        rattler_threshold: threshold,
        isostatic_coordination: if frictional {
            D as f64 + 1.0
        } else {
            2.0 * D as f64
        },
        stress_pa: to_rows(&s),
        stress_n_per_m: (D == 2).then(|| {
            s.iter()
                .map(|r| r.iter().map(|x| x * cell.thickness_m).collect())
                .collect()
        }),
        pressure_pa: pressure,
        deviatoric_stress_pa: dev,
        e_star_pa: e_star,
        pressure_over_e_star: pressure / e_star,
        mean_overlap_m: mean_ov,
        max_overlap_m: cs.iter().map(|c| c.overlap_m).fold(0.0, f64::max),
        mean_relative_overlap: rel_ov,
        overlap_distribution: Histogram::of(&norm_by(&overlaps, mean_ov), 0.1, 100),
        mean_force_n: mean_f,
        max_force_n: forces.iter().copied().fold(0.0, f64::max),
        force_distribution: Histogram::of(&norm_by(&forces, mean_f), 0.1, 100),
        fabric: to_rows(&fabric),
        fabric_anisotropy: principal.first().copied().unwrap_or(0.0)
            - principal.last().copied().unwrap_or(0.0),
        fabric_principal: principal,
        max_residual_force_n: max_res,
        residual_ratio: if mean_f > 0.0 { max_res / mean_f } else { 0.0 },
        kinetic_energy_j: p.kinetic_energy() + p.rotational_energy(),
        elastic_energy_j: sys.elastic_energy(),
        mean_radius_m: if n > 0 {
            p.radius.iter().sum::<f64>() / n as f64
        } else {
            0.0
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn principal_values_of_known_matrices() {
        let m = [[2.0, 1.0], [1.0, 2.0]];
        let e = principal_values(&m);
        assert!((e[0] - 3.0).abs() < 1e-12 && (e[1] - 1.0).abs() < 1e-12);
        let m = [[4.0, 1.0, 0.0], [1.0, 4.0, 0.0], [0.0, 0.0, 1.0]];
        let e = principal_values(&m);
        assert!(
            (e[0] - 5.0).abs() < 1e-12 && (e[1] - 3.0).abs() < 1e-12 && (e[2] - 1.0).abs() < 1e-12,
            "{e:?}"
        );
    }

    #[test]
    fn histogram_density_integrates_to_one() {
        let v: Vec<f64> = (0..1000).map(|i| i as f64 / 400.0).collect();
        let h = Histogram::of(&v, 0.1, 100);
        let total: f64 = h
            .density
            .iter()
            .zip(h.edges.windows(2))
            .map(|(d, e)| d * (e[1] - e[0]))
            .sum();
        assert!((total - 1.0).abs() < 1e-12);
        assert_eq!(h.counts.iter().sum::<u64>(), 1000);
    }
}
