//! The contacts of a state: which particles touch, with their branch vectors and forces.
//!
//! Read from the engine's neighbour lists (every touching pair is in them). Forces are the
//! elastic normal force F(δ) of the pair's law (the dashpot part is left out: statistics
//! describe a state at rest) and, with friction, the stored tangential force of the pair.
//! Wall contacts carry their normal force only.
use crate::System;
use crate::contact::NormalLaw;
use crate::contact::mixed::PairLaw;
use crate::simbox::min_image;

/// One contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact<const D: usize> {
    /// first particle (slot)
    pub i: usize,
    /// second particle (slot), or `None` for a wall contact
    pub j: Option<usize>,
    /// the wall of a wall contact
    pub wall: Option<usize>,
    /// unit normal along which the contact pushes particle `i` (from j, or from the wall)
    pub normal: [f64; D],
    /// branch vector [m]: x_i − x_j (minimum image), or from the wall plane to x_i
    pub branch: [f64; D],
    /// overlap δ [m]
    pub overlap_m: f64,
    /// elastic normal force, ≥ 0 [N]
    pub normal_force_n: f64,
    /// tangential force on particle `i` [N] (zero without friction and at walls)
    pub tangential_force_n: [f64; D],
}

impl<const D: usize> Contact<D> {
    /// Force on particle `i` [N].
    pub fn force_on_i(&self) -> [f64; D] {
        std::array::from_fn(|c| self.normal_force_n * self.normal[c] + self.tangential_force_n[c])
    }

    /// Magnitude of the total contact force [N].
    pub fn force_magnitude(&self) -> f64 {
        crate::vector::norm(&self.force_on_i())
    }
}

/// Elastic normal force of a contact of `kind` (or of its own logarithmic line law) at
/// overlap δ [N].
#[inline]
fn elastic_force(law: Option<PairLaw>, k: f64, delta: f64) -> f64 {
    if delta <= 0.0 {
        return 0.0;
    }
    law.map_or(f64::NAN, |l| l.force_energy(k, delta).0)
}

/// Every closed contact (δ > 0) of the system, pairs first, then walls.
pub fn contacts<const D: usize>(sys: &System<D>) -> Vec<Contact<D>> {
    let p = &sys.particles;
    let nl = sys.neighbors();
    let list = &nl.pairs;
    let (l, il) = (
        sys.simbox.periodic_lengths(),
        sys.simbox.inverse_periodic_lengths(),
    );
    let laws = sys.laws();
    let hist = sys.tangential_history();
    let mut out = Vec::new();
    let n = p.len().min(list.start.len().saturating_sub(1));
    for i in 0..n {
        for q in list.start[i] as usize..list.start[i + 1] as usize {
            let j = list.j[q] as usize;
            let d: [f64; D] = std::array::from_fn(|c| min_image(p.pos[c][i] - p.pos[c][j], l[c], il[c]));
            let r = crate::vector::norm(&d);
            let delta = list.radius_sum(q, i, j, &p.radius) - r;
            if !(delta > 0.0) || r == 0.0 {
                continue;
            }
            let law = laws.law_in(&list.kind, q, list.line.get(q).and_then(|c| c.as_ref()));
            let ft = hist.and_then(|h| h.ft.get(q).copied()).unwrap_or([0.0; D]);
            out.push(Contact {
                i,
                j: Some(j),
                wall: None,
                normal: std::array::from_fn(|c| d[c] / r),
                branch: d,
                overlap_m: delta,
                normal_force_n: elastic_force(law, list.stiffness(q, i, j, &p.radius), delta),
                tangential_force_n: ft,
            });
        }
    }
    for (w, (wall, wl)) in sys.walls.iter().zip(&nl.walls).enumerate() {
        for (q, &i) in wl.i.iter().enumerate() {
            let i = i as usize;
            if i >= p.len() {
                continue;
            }
            let dist = wall.distance(&p.position(i));
            let delta = p.radius[i] - dist;
            if !(delta > 0.0) {
                continue;
            }
            let law = laws.law_in(&wl.kind, q, wl.line.get(q).and_then(|c| c.as_ref()));
            let k = wl.k.get(q).copied().unwrap_or(0.0);
            // the wall pushes along −n (n is the wall's outward normal)
            let normal: [f64; D] = std::array::from_fn(|c| -wall.normal[c]);
            out.push(Contact {
                i,
                j: None,
                wall: Some(w),
                normal,
                branch: std::array::from_fn(|c| normal[c] * dist.max(0.0)),
                overlap_m: delta,
                normal_force_n: elastic_force(law, k, delta),
                tangential_force_n: [0.0; D],
            });
        }
    }
    out
}
