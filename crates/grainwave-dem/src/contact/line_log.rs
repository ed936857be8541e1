//! Logarithmic line contact between parallel cylinders (disks), the 2-D Hertz law
//! (physics.md §1; Puttock & Thwaite 1969; Johnson 1985 ch. 4–5), model
//! [`super::NormalModel::HertzCylinderLog`]:
//!
//! δ = P'·Σᵢ cᵢ(2 ln(4Rᵢ/b) − 1),  cᵢ = (1 − νᵢ²)/(πEᵢ),  b = √(4P'R*/(πE*)),  P' = P/L,
//!
//! δ the approach of the two axes (the DEM overlap), L the shorter cylinder. A wall is a
//! rigid flat (its term vanishes: a 2-D elastic half-space has no finite displacement).
//! The inverse P(δ) is [`grainwave_theory::cylinder::LogLineContact`] (Newton, exact to
//! ~1e-15); each pair's law is precomputed at every neighbour-list build and kept beside
//! the pair list. Softer than the linearised k = πE*L/4 at low load; elastic only.
//!
//! Registry name `"hertz-cylinder-log"` (spheres keep the Hertz law). The law's per-pair
//! state is its [`LogLineContact`], which implements [`NormalLaw`] (the pair coefficient `k`
//! is then ignored).
use super::law::NormalLaw;
use super::registry::{Entry, LawParams};
use super::{NormalModel, PairKind};
use crate::{DemError, Material, Shape, Species};
use grainwave_theory::collision::Collision;
pub use grainwave_theory::cylinder::LogLineContact;

/// The law of two cylinders of radii `ri`, `rj` [m]; `None` unless both are cylinders.
pub fn pair_law(a: &Species, ri: f64, b: &Species, rj: f64) -> Option<LogLineContact> {
    let (Shape::Cylinder { length_m: la }, Shape::Cylinder { length_m: lb }) = (a.shape, b.shape) else {
        return None;
    };
    let (ma, mb) = (&a.material, &b.material);
    LogLineContact::new(
        ri,
        ma.young_modulus_pa,
        ma.poisson_ratio,
        rj,
        mb.young_modulus_pa,
        mb.poisson_ratio,
        la.min(lb),
    )
    .ok()
}

/// The law of a cylinder of radius `r` [m] against a rigid flat wall; `None` for a sphere.
pub fn wall_law(a: &Species, r: f64) -> Option<LogLineContact> {
    let Shape::Cylinder { length_m } = a.shape else {
        return None;
    };
    let m: &Material = &a.material;
    LogLineContact::cylinder_wall(r, m.young_modulus_pa, m.poisson_ratio, length_m).ok()
}

/// Force [N] and elastic energy [J] of contact `q` of a list whose laws are `line`.
#[inline(always)]
pub fn elastic(line: &[Option<LogLineContact>], q: usize, delta: f64) -> (f64, f64) {
    match line.get(q) {
        Some(Some(c)) => c.force_energy(delta),
        _ => (f64::NAN, f64::NAN),
    }
}

/// dF/dδ [N/m] of contact `q` at overlap δ.
#[inline]
pub fn tangent_stiffness(line: &[Option<LogLineContact>], q: usize, delta: f64) -> f64 {
    match line.get(q) {
        Some(Some(c)) => c.stiffness(delta),
        _ => f64::NAN,
    }
}

/// True for the logarithmic law's kind.
#[inline(always)]
pub(crate) fn is_line_log(kind: u8) -> bool {
    kind == PairKind::LineLog as u8
}

/// A lower bound of the law's elastic collision time [s] at approach speed `v` [m/s] with
/// effective mass `m` [kg], cheap enough for every contact of a packing (the automatic time
/// step): the stiffness grows with δ, so P(δ)/δ ≤ k(δ_max) and, by Sturm comparison,
/// t_c ≥ π√(m/k(δ_max)), with U(δ_max) = ½mv² (bisection). [`LogLineContact::collision`]
/// gives the exact time.
pub fn collision_time_bound(c: &LogLineContact, m: f64, v: f64) -> Option<f64> {
    let d = c.max_overlap(m, v).ok()?;
    let k = c.stiffness(d);
    (k > 0.0 && k.is_finite()).then(|| std::f64::consts::PI * (m / k).sqrt())
}

/// The line law of one pair: its own [`LogLineContact`] (`k` unused).
impl NormalLaw for LogLineContact {
    fn name(&self) -> &'static str {
        "hertz-cylinder-log"
    }
    fn force_energy(&self, _k: f64, delta: f64) -> (f64, f64) {
        if delta > 0.0 {
            LogLineContact::force_energy(self, delta)
        } else {
            (0.0, 0.0)
        }
    }
    fn stiffness(&self, _k: f64, delta: f64) -> f64 {
        LogLineContact::stiffness(self, delta)
    }
    fn overlap_at_force(&self, _k: f64, f: f64) -> f64 {
        if f > 0.0 { self.overlap(f) } else { 0.0 }
    }
    fn dashpot_scale(&self, _delta: f64) -> f64 {
        1.0
    }
    fn damping_alpha(&self, e: f64) -> Result<f64, DemError> {
        if e < 1.0 {
            return Err(DemError::invalid(
                "contact.restitution",
                format!("{e}: the logarithmic line law is elastic only; set restitution = 1"),
            ));
        }
        Ok(0.0)
    }
    fn collision(&self, _k: f64, m: f64, v: f64) -> Option<Collision> {
        LogLineContact::collision(self, m, v).ok()
    }
    fn collision_time_bound(&self, _k: f64, m: f64, v: f64) -> Option<f64> {
        collision_time_bound(self, m, v)
    }
    fn tangential_coefficient(&self, k: f64, g: f64, e_star: f64, _r_star: f64) -> f64 {
        // as the linearised law k = πE*L/4 (k_t constant)
        4.0 * g / e_star * k
    }
}

fn build(_: &LawParams) -> Result<NormalModel, DemError> {
    Ok(NormalModel::HertzCylinderLog)
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "hertz-cylinder-log",
    description: "as \"hertz\", but cylinders touch with the logarithmic line law (elastic only)",
    keys: &[],
    build,
    is: |m| matches!(m, NormalModel::HertzCylinderLog),
};
