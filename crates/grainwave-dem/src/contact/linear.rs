//! Linear compressive law, F = kδ (thesis eqs. 2.13–2.19, physics.md §1): registry name
//! `"linear"`. Dashpot γδ̇, γ = c√(m*k) with c calibrated for the clamped law; collision time
//! π√(m*/k); k_t = (4G*/E*)k.
use super::law::{NormalLaw, restitution_err};
use super::registry::{Entry, LawParams};
use super::{LawKernel, LinearStiffness, NormalModel, PairKind};
use crate::DemError;
use grainwave_theory::collision::Collision;

/// Two springs in series: k = k_i k_j/(k_i + k_j) [N/m] (thesis eq. 2.18).
pub fn series(ki: f64, kj: f64) -> f64 {
    ki * kj / (ki + kj)
}

/// The thesis's linearised line contact of cylinders of length `l` [m]: k = πE*L/4 [N/m]
/// (thesis eqs. 2.24–2.25, 3.3).
pub fn line_contact_stiffness(e_star: f64, l: f64) -> f64 {
    std::f64::consts::PI * e_star * l / 4.0
}

/// Kernel of the linear law: F = kδ, U = ½kδ², linear dashpot.
#[derive(Debug, Clone, Copy, Default)]
pub struct LinearKernel;

impl LawKernel for LinearKernel {
    const LANES: bool = true;
    const KIND: u8 = PairKind::Linear as u8;
    #[inline(always)]
    fn elastic(&self, _kind: u8, k: f64, delta: f64) -> (f64, f64) {
        let f = k * delta;
        (f, 0.5 * f * delta)
    }
    #[inline(always)]
    fn damping_scale(&self, _kind: u8, _delta: f64) -> f64 {
        1.0
    }
    #[inline(always)]
    fn tangent_stiffness(&self, _kind: u8, k: f64, delta: f64) -> f64 {
        let _ = delta;
        k
    }
}

impl NormalLaw for LinearKernel {
    fn name(&self) -> &'static str {
        "linear"
    }
    fn force_energy(&self, k: f64, delta: f64) -> (f64, f64) {
        if delta > 0.0 {
            self.elastic(0, k, delta)
        } else {
            (0.0, 0.0)
        }
    }
    fn stiffness(&self, k: f64, _delta: f64) -> f64 {
        k
    }
    fn overlap_at_force(&self, k: f64, f: f64) -> f64 {
        if f > 0.0 { f / k } else { 0.0 }
    }
    fn exponent(&self) -> Option<f64> {
        Some(1.0)
    }
    fn dashpot_scale(&self, _delta: f64) -> f64 {
        1.0
    }
    fn damping_alpha(&self, e: f64) -> Result<f64, DemError> {
        grainwave_theory::restitution::linear_clamped_damping_ratio(e).map_err(restitution_err)
    }
    fn collision(&self, k: f64, m: f64, v: f64) -> Option<Collision> {
        grainwave_theory::linear::collision(k, m, v).ok()
    }
    fn tangential_coefficient(&self, k: f64, g: f64, e_star: f64, _r_star: f64) -> f64 {
        4.0 * g / e_star * k
    }
    fn solitary_speed_from_velocity(&self, k: f64, spacing: f64, mass: f64, _v_m: f64) -> Option<f64> {
        // no solitary wave: every long wave travels at the sound speed ℓ√(k/m)
        grainwave_theory::chain::sound_speed(spacing, k, mass).ok()
    }
}

fn build(p: &LawParams) -> Result<NormalModel, DemError> {
    Ok(NormalModel::Linear(match p.stiffness {
        None => LinearStiffness::Material,
        Some(k) => LinearStiffness::Pair(k),
    }))
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "linear",
    description: "linear springs F = kδ (a pair stiffness in N/m, or k = πE*L/4 from the material for cylinders)",
    keys: &["contact.stiffness"],
    build,
    is: |m| matches!(m, NormalModel::Linear(_)),
};
