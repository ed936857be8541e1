//! A disk loaded by any number of point forces on its rim: the multi-contact superposition of
//! Flamant point-load fields used by photoelastic force solvers (Puckett; PeGS `StressEngine`),
//! with the uniform term derived for arbitrary inclined forces.
//!
//! For a force F (vector, [N]) applied at the rim point c of a disk of thickness L, the Flamant
//! (Boussinesq) half-plane solution is purely radial from c:
//!
//! σ_rr = −(2/(πL))·(F·d̂)/r,  σ = σ_rr·d̂ d̂ᵀ,  d = p − c, r = |d|,
//!
//! i.e. σ = −(2/(πL))·(F·d)·d dᵀ/r⁴ (no trigonometry). For forces in balance (ΣF = 0 and
//! Σ R·F_t = 0) the sum of the Flamant fields leaves a uniform normal pressure
//! Σ F_n/(2πRL) on the rim (F_n = F cos α the normal components); adding the isotropic tension
//!
//! σ_c = Σ_k F_n,k / (2πRL) · I
//!
//! makes the rim traction-free, so the sum is the exact plane-stress solution. For a diametric
//! pair this is the P/(πRL) of Howell's form. The uniform term is isotropic: it shifts σ₁ and
//! σ₂ equally and does not change σ₁ − σ₂ (adding it to σ_rr before the rotation, as PeGS did
//! before its PR #4, gives wrong fringes for α ≠ 0). For unbalanced loads (e.g. an
//! accelerating particle in a simulation frame) the field is the quasi-static approximation.

use crate::contact::RimContact;
use crate::error::{PhotoelasticError, Result, positive};
use crate::stress::Stress2;
use std::f64::consts::PI;

/// A disk of radius R and thickness L with point forces on its rim.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LoadedDisk {
    /// radius R [m]
    pub radius_m: f64,
    /// thickness L [m] (the optical path length through the disk)
    pub thickness_m: f64,
    /// the contact forces
    pub contacts: Vec<RimContact>,
}

/// Net force and torque of a disk's contact forces: zero when the disk is in static balance.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Imbalance {
    /// Σ F_x [N]
    pub fx_n: f64,
    /// Σ F_y [N]
    pub fy_n: f64,
    /// Σ R·F_t [N m]
    pub torque_nm: f64,
    /// Σ |F| [N], a scale for the above
    pub total_n: f64,
}

impl Imbalance {
    /// The largest of |ΣF_x|, |ΣF_y|, |Στ|/R relative to Σ|F| (0 when all forces are zero).
    pub fn relative(&self, radius_m: f64) -> f64 {
        if self.total_n == 0.0 {
            return 0.0;
        }
        self.fx_n
            .abs()
            .max(self.fy_n.abs())
            .max((self.torque_nm / radius_m).abs())
            / self.total_n
    }
}

impl LoadedDisk {
    /// A disk of `radius_m` and `thickness_m` (both > 0) with `contacts`.
    pub fn new(radius_m: f64, thickness_m: f64, contacts: Vec<RimContact>) -> Result<Self> {
        positive("radius", radius_m)?;
        positive("thickness", thickness_m)?;
        Ok(LoadedDisk {
            radius_m,
            thickness_m,
            contacts,
        })
    }

    /// Two equal and opposite compressive forces `load_n` ≥ 0 at the top and bottom
    /// (β = 90° and 270°): the diametric load of thesis Fig. B.1.
    pub fn diametric(radius_m: f64, thickness_m: f64, load_n: f64) -> Result<Self> {
        let top = RimContact::normal(0.5 * PI, load_n)?;
        let bottom = RimContact::normal(1.5 * PI, load_n)?;
        Self::new(radius_m, thickness_m, vec![top, bottom])
    }

    /// The uniform isotropic tension Σ F_n/(2πRL) [Pa] that makes the rim traction-free.
    pub fn uniform_term(&self) -> f64 {
        let sum: f64 = self.contacts.iter().map(|c| c.normal_n).sum();
        sum / (2.0 * PI * self.radius_m * self.thickness_m)
    }

    /// The stress [Pa] at (`x_m`, `y_m`) relative to the centre: the Flamant fields of all
    /// contacts plus the uniform term. Singular (non-finite) exactly at a loaded contact point.
    pub fn stress_at(&self, x_m: f64, y_m: f64) -> Stress2 {
        let mut s = Stress2::isotropic(self.uniform_term());
        for c in &self.contacts {
            s += flamant(c.force(), c.point(self.radius_m), self.thickness_m, [x_m, y_m]);
        }
        s
    }

    /// Net force and torque of the contacts.
    pub fn imbalance(&self) -> Imbalance {
        let mut b = Imbalance {
            fx_n: 0.0,
            fy_n: 0.0,
            torque_nm: 0.0,
            total_n: 0.0,
        };
        for c in &self.contacts {
            let f = c.force();
            b.fx_n += f[0];
            b.fy_n += f[1];
            b.torque_nm += self.radius_m * c.tangential_n;
            b.total_n += c.magnitude();
        }
        b
    }

    /// Checks that the contacts are in balance to `relative_tolerance` (see
    /// [`Imbalance::relative`]), as the exact solution requires.
    pub fn check_balance(&self, relative_tolerance: f64) -> Result<()> {
        let b = self.imbalance();
        let rel = b.relative(self.radius_m);
        if rel > relative_tolerance {
            return Err(PhotoelasticError::arg(
                "contacts",
                format!(
                    "ΣF = ({:.4e}, {:.4e}) N, Στ = {:.4e} N m",
                    b.fx_n, b.fy_n, b.torque_nm
                ),
                format!("the forces are not in balance (relative imbalance {rel:.3e})"),
                "give contact forces whose sum and torque vanish, or accept the quasi-static approximation",
            ));
        }
        Ok(())
    }

    /// A prepared form for fast evaluation of σ₁ − σ₂ and the principal direction.
    pub fn prepared(&self) -> PreparedDisk {
        PreparedDisk::new(self)
    }
}

/// The Flamant point-load field [Pa] of force `force_n` = (F_x, F_y) [N] applied at
/// `contact_m` on a body of thickness `thickness_m`, evaluated at `p_m`:
/// σ = −(2/(πL))·(F·d)·d dᵀ/|d|⁴ with d = p − c.
pub fn flamant(force_n: [f64; 2], contact_m: [f64; 2], thickness_m: f64, p_m: [f64; 2]) -> Stress2 {
    let dx = p_m[0] - contact_m[0];
    let dy = p_m[1] - contact_m[1];
    let r2 = dx * dx + dy * dy;
    let k = -2.0 / (PI * thickness_m) * (force_n[0] * dx + force_n[1] * dy) / (r2 * r2);
    Stress2::new(k * dx * dx, k * dy * dy, k * dx * dy)
}

/// One contact, pre-scaled for the hot loop.
#[derive(Debug, Clone, Copy)]
struct PreparedContact {
    cx: f64,
    cy: f64,
    /// −2F/(πL) components
    kx: f64,
    ky: f64,
}

/// A [`LoadedDisk`] prepared for evaluating the deviatoric stress at many pixels.
///
/// Only the deviatoric part matters to the polariscope: a = σ_xx − σ_yy and b = 2σ_xy, from
/// which σ₁ − σ₂ = √(a² + b²) and 2θ_p = atan2(b, a). The uniform term drops out.
#[derive(Debug, Clone)]
pub struct PreparedDisk {
    contacts: Vec<PreparedContact>,
    radius_m: f64,
}

impl PreparedDisk {
    fn new(d: &LoadedDisk) -> Self {
        let contacts = d
            .contacts
            .iter()
            .filter(|c| c.normal_n != 0.0 || c.tangential_n != 0.0)
            .map(|c| {
                let f = c.force();
                let p = c.point(d.radius_m);
                let k = -2.0 / (PI * d.thickness_m);
                PreparedContact {
                    cx: p[0],
                    cy: p[1],
                    kx: k * f[0],
                    ky: k * f[1],
                }
            })
            .collect();
        PreparedDisk {
            contacts,
            radius_m: d.radius_m,
        }
    }

    /// The disk radius [m].
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// True when no contact carries a force (the disk is stress-free and dark).
    pub fn is_unloaded(&self) -> bool {
        self.contacts.is_empty()
    }

    /// (a, b) = (σ_xx − σ_yy, 2σ_xy) [Pa] at (`x_m`, `y_m`) relative to the centre.
    #[inline]
    pub fn deviator(&self, x_m: f64, y_m: f64) -> (f64, f64) {
        let (mut a, mut b) = (0.0, 0.0);
        for c in &self.contacts {
            let dx = x_m - c.cx;
            let dy = y_m - c.cy;
            let r2 = dx * dx + dy * dy;
            let s = (c.kx * dx + c.ky * dy) / (r2 * r2);
            a += s * (dx * dx - dy * dy);
            b += s * 2.0 * dx * dy;
        }
        (a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brazil;

    #[test]
    fn diametric_superposition_equals_procopio() {
        let (p, r, l) = (7.0, 2e-3, 3e-3);
        let d = LoadedDisk::diametric(r, l, p).unwrap();
        for (x, y) in [(0.0, 0.0), (0.3e-3, -1.1e-3), (-1.5e-3, 0.7e-3), (1.9e-3, 0.1e-3)] {
            let a = d.stress_at(x, y);
            let b = brazil::procopio(p, r, l, x, y);
            assert!((a - b).norm() <= 1e-10 * b.norm(), "{a:?} vs {b:?}");
            let (da, db) = d.prepared().deviator(x, y);
            assert!((da.hypot(db) - b.difference()).abs() <= 1e-10 * b.norm());
        }
    }

    #[test]
    fn imbalance_detects_unbalanced_loads() {
        let d = LoadedDisk::new(1.0, 1.0, vec![RimContact::normal(0.0, 1.0).unwrap()]).unwrap();
        assert!(d.check_balance(1e-9).is_err());
        let d = LoadedDisk::diametric(1.0, 1.0, 3.0).unwrap();
        assert!(d.check_balance(1e-12).is_ok());
        assert!(LoadedDisk::new(0.0, 1.0, vec![]).is_err());
        assert!(LoadedDisk::new(1.0, -1.0, vec![]).is_err());
    }
}
