//! Hertz-type contacts, F = kδ^{3/2} (physics.md §1, thesis eqs. 2.20–2.23, 2.28–2.29):
//! registry name `"hertz"`. Tsuji dashpot α√(m*k)δ^{1/4}δ̇ (α = (√5/2)c(e), exact for the
//! clamped law); collision time 2√π·Γ(7/5)/Γ(9/10)·δ_max/v; k_t = 8G*√(R*δ).
use super::law::{NormalLaw, restitution_err};
use super::registry::{Entry, LawParams};
use super::{LawKernel, NormalModel, PairKind};
use crate::DemError;
use grainwave_theory::collision::Collision;
use grainwave_theory::nesterenko::{self, Constants};

/// Hertz coefficient k = (4/3)E*√R* [N/m^{3/2}].
pub fn stiffness(e_star: f64, r_star: f64) -> f64 {
    4.0 / 3.0 * e_star * r_star.sqrt()
}

/// Elliptical Hertz contact of a sphere (radius `r_s`) against the side of a cylinder (radius
/// `r_c`, axis normal to the plane of motion): F = Cδ^{3/2} (Johnson 1985 §4.2, physics.md §1).
pub fn sphere_cylinder_stiffness(e_star: f64, r_s: f64, r_c: f64) -> f64 {
    crate::contact::hertz::elliptic::coefficient(e_star, r_s, r_c)
}

/// Kernel of the 3/2-power law: F = kδ^{3/2}, U = (2/5)kδ^{5/2}, Tsuji dashpot ∝ δ^{1/4}.
#[derive(Debug, Clone, Copy, Default)]
pub struct HertzKernel;

impl LawKernel for HertzKernel {
    const LANES: bool = true;
    const KIND: u8 = PairKind::Power32 as u8;
    #[inline(always)]
    fn elastic(&self, _kind: u8, k: f64, delta: f64) -> (f64, f64) {
        let f = k * delta * delta.sqrt();
        (f, 0.4 * f * delta)
    }
    #[inline(always)]
    fn damping_scale(&self, _kind: u8, delta: f64) -> f64 {
        delta.sqrt().sqrt()
    }
    #[inline(always)]
    fn tangent_stiffness(&self, _kind: u8, k: f64, delta: f64) -> f64 {
        1.5 * k * delta.sqrt()
    }
    #[inline(always)]
    fn tangential_measure(&self, _kind: u8, delta: f64) -> f64 {
        delta.sqrt()
    }
    #[inline(always)]
    fn tangential_scales(&self, _kind: u8) -> bool {
        true
    }
}

impl NormalLaw for HertzKernel {
    fn name(&self) -> &'static str {
        "hertz"
    }
    fn force_energy(&self, k: f64, delta: f64) -> (f64, f64) {
        if delta > 0.0 {
            self.elastic(0, k, delta)
        } else {
            (0.0, 0.0)
        }
    }
    fn stiffness(&self, k: f64, delta: f64) -> f64 {
        1.5 * k * delta.max(0.0).sqrt()
    }
    fn overlap_at_force(&self, k: f64, f: f64) -> f64 {
        if f > 0.0 { (f / k).powf(2.0 / 3.0) } else { 0.0 }
    }
    fn exponent(&self) -> Option<f64> {
        Some(1.5)
    }
    fn dashpot_scale(&self, delta: f64) -> f64 {
        delta.sqrt().sqrt()
    }
    fn damping_alpha(&self, e: f64) -> Result<f64, DemError> {
        grainwave_theory::restitution::hertz_clamped_alpha(e).map_err(restitution_err)
    }
    fn collision(&self, k: f64, m: f64, v: f64) -> Option<Collision> {
        grainwave_theory::hertz::collision(k, m, v).ok()
    }
    fn tangential_coefficient(&self, _k: f64, g: f64, _e_star: f64, r_star: f64) -> f64 {
        8.0 * g * r_star.sqrt()
    }
    fn solitary_speed_from_velocity(&self, k: f64, spacing: f64, mass: f64, v_m: f64) -> Option<f64> {
        nesterenko::speed_from_velocity(Constants::Continuum, spacing, k, mass, v_m).ok()
    }
    fn solitary_speed_from_force(&self, k: f64, spacing: f64, mass: f64, f_m: f64) -> Option<f64> {
        nesterenko::speed_from_force(Constants::Continuum, spacing, k, mass, f_m).ok()
    }
}

fn build(_: &LawParams) -> Result<NormalModel, DemError> {
    Ok(NormalModel::Hertz)
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "hertz",
    description: "Hertz F = (4/3)E*√R*·δ^{3/2} from the materials (cylinders: linearised line contact πE*L/4)",
    keys: &[],
    build,
    is: |m| matches!(m, NormalModel::Hertz),
};

pub(crate) mod elliptic {
    /// C in F = Cδ^{3/2} for a sphere–cylinder contact: the elliptical Hertz solution of
    /// `grainwave_theory::sphere_cylinder` (complete elliptic integrals, Johnson 1985 §4.2).
    pub fn coefficient(e_star: f64, r_s: f64, r_c: f64) -> f64 {
        grainwave_theory::sphere_cylinder::EllipticalContact::sphere_cylinder(r_s, r_c, e_star)
            .map(|c| c.stiffness)
            .unwrap_or(f64::NAN)
    }
}
