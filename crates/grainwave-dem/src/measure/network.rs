//! The force network: every closed contact with its geometry and force, and the virial
//! (Love–Weber) stress it carries.
//!
//! Conventions: for a contact between particles i and j, the normal n̂ and the branch vector
//! b = x_j − x_i point from i to j; the contact point lies R_i − δ/2 from x_i along n̂;
//! `fn_n` ≥ 0 is the normal force magnitude and `ft` the tangential force on i. For a wall
//! contact j = −1 − w, n̂ is the wall's outward normal and b = 2(R_i − δ/2)n̂ (to the mirror
//! image of i). Stress is compressive-positive: σ = (1/V) Σ_c f_c ⊗ b_c with f_c the force
//! that i exerts on j (the wall), parallel to b for a repulsive normal force.
use crate::System;
use crate::simbox::min_image;

/// One closed contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// id of the first particle
    pub i: u32,
    /// id of the second particle, or −1 − w for wall w
    pub j: i64,
    /// contact point [m]
    pub point: [f64; 3],
    /// unit normal from i to j
    pub normal: [f64; 3],
    /// normal force magnitude [N] (≥ 0)
    pub fn_n: f64,
    /// tangential force on i [N]
    pub ft: [f64; 3],
    /// branch vector from i's centre to j's centre (or i's mirror image in the wall) [m]
    pub branch: [f64; 3],
    /// overlap [m]
    pub overlap: f64,
    /// radii [m]
    pub ri: f64,
    /// radius of j (0 for walls) [m]
    pub rj: f64,
    /// thickness (cylinder length; 0 for spheres) of i [m]
    pub li: f64,
    /// thickness of j [m]
    pub lj: f64,
}

impl Contact {
    /// The force i exerts on j [N]: −(force on i) = fn·n̂ − ft.
    pub fn force_on_j(&self) -> [f64; 3] {
        std::array::from_fn(|c| self.fn_n * self.normal[c] - self.ft[c])
    }
}

fn thickness<const D: usize>(sys: &System<D>, i: usize) -> f64 {
    match sys.species[sys.particles.species[i] as usize].shape {
        crate::Shape::Cylinder { length_m } => length_m,
        crate::Shape::Sphere => 0.0,
    }
}

/// All closed contacts of the last force evaluation. The system must record contacts
/// (`SystemBuilder::record_contacts(true)`); without a record the list is empty.
pub fn contacts<const D: usize>(sys: &System<D>) -> Vec<Contact> {
    let Some(rec) = sys.contact_record() else {
        return Vec::new();
    };
    let p = &sys.particles;
    let lift = |v: [f64; D]| -> [f64; 3] { std::array::from_fn(|c| if c < D { v[c] } else { 0.0 }) };
    let (l, il) = (
        sys.simbox.periodic_lengths(),
        sys.simbox.inverse_periodic_lengths(),
    );
    let list = &sys.neighbors().pairs;
    let mut out = Vec::new();
    for i in 0..p.len() {
        for q in list.start[i] as usize..list.start[i + 1] as usize {
            let delta = rec.pair_overlap[q];
            if !(delta > 0.0) {
                continue;
            }
            let j = list.j[q] as usize;
            let b: [f64; D] = std::array::from_fn(|c| min_image(p.pos[c][j] - p.pos[c][i], l[c], il[c]));
            let r = b.iter().map(|x| x * x).sum::<f64>().sqrt();
            let n: [f64; D] = std::array::from_fn(|c| b[c] / r);
            let ri = p.radius[i];
            let point: [f64; D] = std::array::from_fn(|c| p.pos[c][i] + (ri - 0.5 * delta) * n[c]);
            out.push(Contact {
                i: p.id[i],
                j: p.id[j] as i64,
                point: lift(point),
                normal: lift(n),
                fn_n: rec.pair_force[q],
                ft: rec.pair_tangential.get(q).copied().unwrap_or([0.0; 3]),
                branch: lift(b),
                overlap: delta,
                ri,
                rj: p.radius[j],
                li: thickness(sys, i),
                lj: thickness(sys, j),
            });
        }
    }
    for (w, (wall, wl)) in sys.walls.iter().zip(&sys.neighbors().walls).enumerate() {
        for (q, &i) in wl.i.iter().enumerate() {
            let delta = rec
                .wall_overlap
                .get(w)
                .and_then(|o| o.get(q))
                .copied()
                .unwrap_or(0.0);
            if !(delta > 0.0) {
                continue;
            }
            let i = i as usize;
            let n = wall.normal;
            let ri = p.radius[i];
            let point: [f64; D] = std::array::from_fn(|c| p.pos[c][i] + (ri - 0.5 * delta) * n[c]);
            let b: [f64; D] = std::array::from_fn(|c| 2.0 * (ri - 0.5 * delta) * n[c]);
            out.push(Contact {
                i: p.id[i],
                j: -1 - w as i64,
                point: lift(point),
                normal: lift(n),
                fn_n: rec.wall_force[w][q],
                ft: rec
                    .wall_tangential
                    .get(w)
                    .and_then(|t| t.get(q))
                    .copied()
                    .unwrap_or([0.0; 3]),
                branch: lift(b),
                overlap: delta,
                ri,
                rj: 0.0,
                li: thickness(sys, i),
                lj: 0.0,
            });
        }
    }
    out
}

/// Virial stress σ = (1/V) Σ_c f_c ⊗ ℓ_c over `contacts` (compressive positive) [Pa]: for
/// particle pairs ℓ is the branch vector; for walls ℓ runs from the centre to the contact
/// point (the wall is no particle of the volume). `volume` [m³].
pub fn virial_stress(contacts: &[Contact], volume: f64) -> [[f64; 3]; 3] {
    let mut s = [[0.0; 3]; 3];
    for c in contacts {
        let f = c.force_on_j();
        let l: [f64; 3] = if c.j < 0 {
            std::array::from_fn(|k| 0.5 * c.branch[k])
        } else {
            c.branch
        };
        for a in 0..3 {
            for b in 0..3 {
                s[a][b] += f[a] * l[b] / volume;
            }
        }
    }
    s
}

/// Pressure p = tr(σ)/D for a D-dimensional stress [Pa].
pub fn pressure(sigma: &[[f64; 3]; 3], d: usize) -> f64 {
    (0..d).map(|k| sigma[k][k]).sum::<f64>() / d as f64
}
