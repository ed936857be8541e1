//! Normal contact laws.
//!
//! The user picks a [`NormalModel`]; [`ContactLaws`] turns it, with the species table and the
//! walls, into per-pair coefficients ([`PairCoeff`]) computed once per neighbour-list build.
//! The force loops then evaluate a [`LawKernel`] on plain arrays. Each law lives in its own
//! file behind one trait, [`law::NormalLaw`] (force and energy, tangent stiffness, damping
//! form and calibration, collision time and time-step bound, tangential coefficient, theory
//! hooks), and is listed once in [`registry`] (name → law, valid names). Systems whose pairs
//! use different laws (cylinder/sphere layers) dispatch per pair in [`mixed`]. A law that needs more than one coefficient per pair (the logarithmic line law,
//! [`line_log`]) keeps each pair's law in [`PairCoeff::line`], stored beside the pair and
//! wall lists, and is evaluated by [`LawKernel::elastic_in`].
//!
//! All laws are compressive only (F = 0 for δ ≤ 0). With damping the total normal force is
//! clamped at ≥ 0 (never attractive), and the damping coefficient is calibrated so that a
//! binary collision with that clamped law has the requested restitution (physics.md §1).

pub mod damping;
pub mod hertz;
pub mod law;
pub mod line_log;
pub mod linear;
pub mod mixed;
pub mod power_law;
pub mod registry;
pub mod tangential;

pub use law::NormalLaw;
pub use mixed::PairLaw;
pub use power_law::PowerLaw;

use crate::{DemError, Material, Shape, Species};
use serde::{Deserialize, Serialize};

/// The normal contact model chosen for a system.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum NormalModel {
    /// Linear compressive springs, F = kδ; each particle is a spring and two are in series
    /// (thesis eqs. 2.14–2.19).
    Linear(LinearStiffness),
    /// Hertz-type elastic contacts: F = (4/3)E*√R* δ^{3/2} between spheres (and against
    /// walls), the thesis's linearised line contact k = πE*L/4 between cylinders, and the
    /// elliptical Hertz contact F = Cδ^{3/2} between a sphere and a cylinder.
    Hertz,
    /// As [`NormalModel::Hertz`], but cylinders touch each other and walls with the
    /// logarithmic line law ([`line_log`]; softer at low load). Elastic only.
    HertzCylinderLog,
    /// The power law F = kδⁿ ([`power_law`]) for every pair, with the pair stiffness k
    /// between two identical particles; a particle against a rigid wall has 2ⁿk.
    PowerLaw {
        /// n, 1 ≤ n ≤ 4 (1 linear, 3/2 Hertz, 2 cone)
        exponent: f64,
        /// k [N/mⁿ]
        stiffness_n_per_m_pow: f64,
    },
}

impl NormalModel {
    /// The law's registry name (`"linear"`, `"hertz"`, `"hertz-cylinder-log"`, `"power-law"`).
    pub fn name(&self) -> &'static str {
        registry::of(self).name
    }
}

/// Where the linear law's stiffness comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum LinearStiffness {
    /// From the material: cylinders in line contact, k = πE*L/4 (thesis eq. 3.3).
    Material,
    /// A pair stiffness k [N/m] between two identical particles. Each particle is then a
    /// spring of 2k, so a particle against a rigid wall has 2k (as the material law gives).
    Pair(f64),
}

/// The law family evaluated for one pair: the contact module's internal tag (stored as a u8
/// per pair in mixed neighbour lists). Outside this module a contact's law is a
/// [`PairLaw`] ([`PairCoeff::law`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub(crate) enum PairKind {
    /// F = kδ, U = ½kδ²; dashpot γ δ̇
    Linear = 0,
    /// F = kδ^{3/2}, U = (2/5)kδ^{5/2}; Tsuji dashpot α√(m*k) δ^{1/4} δ̇
    Power32 = 1,
    /// the logarithmic line law of each pair ([`line_log`]); undamped
    LineLog = 2,
    /// F = kδⁿ with the system's one exponent ([`power_law`]); dashpot ∝ δ^{(n−1)/2}
    PowerLaw = 3,
}

/// Coefficients of one contact, fixed while the pair is in the neighbour list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairCoeff {
    /// law family (see [`PairCoeff::law`])
    pub(crate) kind: PairKind,
    /// stiffness coefficient: N/m (linear) or N/m^{3/2} (power 3/2)
    pub k: f64,
    /// damping coefficient multiplying `scale(δ)·δ̇` [N·s/m or N·s/m^{5/4}]
    pub damp: f64,
    /// tangential stiffness coefficient: k_t = kt·√δ (power 3/2), kt·δ^{n−1} (power law) or kt
    /// (linear, line) [N/m^{3/2} or N/m]
    pub kt: f64,
    /// n of F = kδⁿ: 1 (linear), 3/2 (Hertz), the power law's n; NaN for the line law
    pub exponent: f64,
    /// the pair's logarithmic line law ([`PairKind::LineLog`]; `k` is then the linearised
    /// πE*L/4, for reference only)
    pub line: Option<line_log::LogLineContact>,
}

/// A law evaluated in the force loops.
pub trait LawKernel: Sync {
    /// True when pairs differ in law (the loops then read each pair's kind).
    const MIXED: bool = false;
    /// The contact module's tag (an opaque u8, the per-pair value of mixed lists) of every
    /// pair of a uniform kernel (unused when `MIXED`); only [`mixed::MixedKernel`] reads
    /// the `kind` arguments below.
    const KIND: u8;
    /// True when [`LawKernel::elastic_in`] is [`LawKernel::elastic`] and the law's
    /// functions are straight-line arithmetic: the frictional loop may then evaluate its
    /// contacts on vector lanes (`forces::frictional_lanes`).
    const LANES: bool = false;
    /// Elastic force F(δ) [N] and elastic energy U(δ) [J] for overlap δ > 0 of pair `p`.
    fn elastic(&self, kind: u8, k: f64, delta: f64) -> (f64, f64);
    /// The factor multiplying the damping coefficient: 1 for a linear dashpot, δ^{1/4} for
    /// the Tsuji form.
    fn damping_scale(&self, kind: u8, delta: f64) -> f64;
    /// dF/dδ at overlap δ > 0 [N/m].
    fn tangent_stiffness(&self, kind: u8, k: f64, delta: f64) -> f64;
    /// The contact measure a(δ) of the tangential stiffness (k_t = kt·a where
    /// [`LawKernel::tangential_scales`], else kt): δ by default (only its sign matters), √δ for
    /// Hertz (the contact radius), δ^{n−1} for the power law.
    #[inline(always)]
    fn tangential_measure(&self, kind: u8, delta: f64) -> f64 {
        let _ = kind;
        delta
    }
    /// True when k_t grows with a(δ) (the stored tangential force then shrinks with it).
    #[inline(always)]
    fn tangential_scales(&self, kind: u8) -> bool {
        let _ = kind;
        false
    }
    /// [`LawKernel::elastic`] of contact `q` of a list whose per-pair line laws are `line`
    /// (empty unless some pair is [`PairKind::LineLog`]).
    #[inline(always)]
    fn elastic_in(
        &self,
        kind: u8,
        k: f64,
        delta: f64,
        line: &[Option<line_log::LogLineContact>],
        q: usize,
    ) -> (f64, f64) {
        let _ = (line, q);
        self.elastic(kind, k, delta)
    }
    /// [`LawKernel::tangent_stiffness`] of contact `q` (see [`LawKernel::elastic_in`]).
    #[inline(always)]
    fn tangent_stiffness_in(
        &self,
        kind: u8,
        k: f64,
        delta: f64,
        line: &[Option<line_log::LogLineContact>],
        q: usize,
    ) -> f64 {
        let _ = (line, q);
        self.tangent_stiffness(kind, k, delta)
    }
}

/// The contact laws of a system: model, restitution and the species/wall tables.
#[derive(Debug, Clone)]
pub struct ContactLaws {
    model: NormalModel,
    restitution: f64,
    damping: damping::DampingCoefficients,
    species: Vec<Species>,
    walls: Vec<Option<Material>>,
    uniform: Option<PairKind>,
    power: Option<PowerLaw>,
    tangential: tangential::TangentialModel,
    rolling: Option<tangential::Rolling>,
    velocity_arm: tangential::VelocityArm,
    damping_rule: damping::DampingRule,
}

impl ContactLaws {
    /// Builds the table; errors name the key that makes the combination invalid.
    pub fn new(
        model: NormalModel,
        restitution: f64,
        species: &[Species],
        walls: &[Option<Material>],
    ) -> Result<Self, DemError> {
        if !(restitution.is_finite() && restitution > 0.0 && restitution <= 1.0) {
            return Err(DemError::invalid(
                "contact.restitution",
                format!("{restitution}; it must lie in (0, 1] (1 = elastic)"),
            ));
        }
        for s in species {
            s.validate()?;
        }
        if let NormalModel::Linear(LinearStiffness::Material) = model
            && let Some(s) = species.iter().find(|s| matches!(s.shape, Shape::Sphere))
        {
            return Err(DemError::invalid(
                "contact.stiffness",
                format!(
                    "species `{}` is a sphere: the linear law derives its stiffness from the material only for \
                     cylinders (k = πE*L/4); give a pair stiffness in N/m, e.g. stiffness = 1000.0",
                    s.name
                ),
            ));
        }
        if let NormalModel::Linear(LinearStiffness::Pair(k)) = model
            && !(k.is_finite() && k > 0.0)
        {
            return Err(DemError::invalid(
                "contact.stiffness",
                format!("{k} N/m; it must be a finite number > 0, or \"material\""),
            ));
        }
        let power = match model {
            NormalModel::PowerLaw {
                exponent,
                stiffness_n_per_m_pow: k,
            } => {
                let law = PowerLaw::new(exponent)?;
                law.check_stiffness(k)?;
                Some(law)
            }
            _ => None,
        };
        if model == NormalModel::HertzCylinderLog
            && let Some(s) = species.iter().find(|s| matches!(s.shape, Shape::Cylinder { .. }))
        {
            if restitution < 1.0 {
                return Err(DemError::invalid(
                    "contact.restitution",
                    format!(
                        "{restitution}: the logarithmic line law (model \"hertz-cylinder-log\", species `{}`) is elastic \
                         only (with a fixed dashpot its restitution would depend on the impact speed); set restitution = 1, \
                         or use model = \"hertz\" (the linearised line law k = πE*L/4) for damped disks",
                        s.name
                    ),
                ));
            }
            if walls.iter().any(|w| w.is_some()) {
                return Err(DemError::invalid(
                    "walls.material",
                    "the logarithmic line law (model \"hertz-cylinder-log\") takes walls as rigid flats (a 2-D elastic \
                     half-space has no finite displacement): remove the walls' material, or use model = \"hertz\"",
                ));
            }
            for a in species {
                for b in species {
                    if let (Shape::Cylinder { .. }, Shape::Cylinder { .. }) = (a.shape, b.shape) {
                        let r = 1e-3;
                        if line_log::pair_law(a, r, b, r).is_none() || line_log::wall_law(a, r).is_none() {
                            return Err(DemError::invalid(
                                "contact.model",
                                format!(
                                    "species `{}` and `{}`: no logarithmic line law for these materials",
                                    a.name, b.name
                                ),
                            ));
                        }
                    }
                }
            }
        }
        let mut laws = ContactLaws {
            model,
            restitution,
            damping: damping::DampingCoefficients::for_model(&model, restitution)?,
            species: species.to_vec(),
            walls: walls.to_vec(),
            uniform: None,
            power,
            tangential: tangential::TangentialModel::None,
            rolling: None,
            velocity_arm: tangential::VelocityArm::ContactPoint,
            damping_rule: damping::DampingRule::Calibrated,
        };
        laws.uniform = laws.find_uniform_kind();
        Ok(laws)
    }

    /// Adds tangential forces (and optionally rolling resistance).
    pub fn with_tangential(
        mut self,
        t: tangential::TangentialModel,
        rolling: Option<tangential::Rolling>,
    ) -> Result<Self, DemError> {
        t.validate()?;
        if let Some(r) = &rolling {
            r.validate()?;
        }
        self.tangential = t;
        self.rolling = rolling;
        Ok(self)
    }

    /// Sets how the restitution becomes the dashpot coefficient (default: calibrated).
    pub fn with_damping_rule(mut self, rule: damping::DampingRule) -> Result<Self, crate::DemError> {
        self.damping = damping::DampingCoefficients::for_rule(&self.model, self.restitution, rule)?;
        self.damping_rule = rule;
        Ok(self)
    }

    /// How the restitution became the dashpot's coefficient.
    pub fn damping_rule(&self) -> damping::DampingRule {
        self.damping_rule
    }

    /// Sets the lever arm of the rotational relative velocity (default: the contact point).
    pub fn with_velocity_arm(mut self, arm: tangential::VelocityArm) -> Self {
        self.velocity_arm = arm;
        self
    }

    /// The lever arm of the rotational relative velocity.
    pub fn velocity_arm(&self) -> tangential::VelocityArm {
        self.velocity_arm
    }

    /// The tangential law.
    pub fn tangential(&self) -> tangential::TangentialModel {
        self.tangential
    }

    /// Rolling resistance, if any.
    pub fn rolling(&self) -> Option<tangential::Rolling> {
        self.rolling
    }

    /// True when particles need rotation (tangential forces or rolling resistance).
    pub fn needs_rotation(&self) -> bool {
        self.tangential.is_active() || self.rolling.is_some()
    }

    /// The model.
    pub fn model(&self) -> NormalModel {
        self.model
    }

    /// The requested restitution coefficient.
    pub fn restitution(&self) -> f64 {
        self.restitution
    }

    /// True when contacts dissipate (restitution < 1).
    pub fn is_damped(&self) -> bool {
        self.restitution < 1.0
    }

    /// The calibrated damping coefficients.
    pub fn damping(&self) -> damping::DampingCoefficients {
        self.damping
    }

    /// E* [Pa] when every particle pair is a Hertz contact of two spheres with this one
    /// effective modulus: then each pair's stiffness is [`hertz::stiffness`]`(E*, R*)` from
    /// the radii alone (the neighbour list need not store it).
    pub fn hertz_sphere_modulus(&self) -> Option<f64> {
        let hertz = matches!(self.model, NormalModel::Hertz | NormalModel::HertzCylinderLog);
        if !hertz || !self.species.iter().all(|s| s.shape == Shape::Sphere) {
            return None;
        }
        let first = self.species.first()?;
        let e = first.material.effective_modulus(&first.material);
        let same = self.species.iter().all(|a| {
            self.species
                .iter()
                .all(|b| a.material.effective_modulus(&b.material).to_bits() == e.to_bits())
        });
        same.then_some(e)
    }

    /// The power law of the system, if its model is [`NormalModel::PowerLaw`].
    pub fn power_law(&self) -> Option<PowerLaw> {
        self.power
    }

    /// True when every pair and wall contact uses one law (the force loops then need no
    /// per-pair dispatch).
    pub fn is_uniform(&self) -> bool {
        self.uniform.is_some()
    }

    /// The law of a contact of `kind` whose line law (if any) is `line`; `None` for a line
    /// contact without its law.
    pub(crate) fn law_of(&self, kind: u8, line: Option<&line_log::LogLineContact>) -> Option<PairLaw> {
        PairLaw::of_kind(kind, self.power.map_or(f64::NAN, |p| p.n), line)
    }

    /// The law every contact shares, if all do (the force loops then run its kernel). Never
    /// the line law: its per-pair laws are always dispatched per pair.
    pub fn uniform_law(&self) -> Option<PairLaw> {
        self.law_of(self.uniform? as u8, None)
    }

    /// The law of contact `q` of a list whose per-contact kinds are `kinds` (empty when the
    /// system is uniform) and whose line law (if any) is `line`.
    pub(crate) fn law_in(
        &self,
        kinds: &[u8],
        q: usize,
        line: Option<&line_log::LogLineContact>,
    ) -> Option<PairLaw> {
        let kind = match self.uniform {
            Some(k) => k as u8,
            None => kinds.get(q).copied().unwrap_or(PairKind::Power32 as u8),
        };
        self.law_of(kind, line)
    }

    fn find_uniform_kind(&self) -> Option<PairKind> {
        let mut kinds = Vec::new();
        for a in &self.species {
            for b in &self.species {
                kinds.push(self.kind_of(&a.shape, Some(&b.shape)));
            }
            for _ in &self.walls {
                kinds.push(self.kind_of(&a.shape, None));
            }
        }
        let first = *kinds.first()?;
        (first != PairKind::LineLog && kinds.iter().all(|k| *k == first)).then_some(first)
    }

    fn kind_of(&self, a: &Shape, b: Option<&Shape>) -> PairKind {
        match self.model {
            NormalModel::Linear(_) => PairKind::Linear,
            NormalModel::PowerLaw { .. } => PairKind::PowerLaw,
            NormalModel::Hertz => match (a, b) {
                (Shape::Cylinder { .. }, Some(Shape::Cylinder { .. })) | (Shape::Cylinder { .. }, None) => {
                    PairKind::Linear
                }
                _ => PairKind::Power32,
            },
            NormalModel::HertzCylinderLog => match (a, b) {
                (Shape::Cylinder { .. }, Some(Shape::Cylinder { .. })) | (Shape::Cylinder { .. }, None) => {
                    PairKind::LineLog
                }
                _ => PairKind::Power32,
            },
        }
    }

    /// True when some pair or wall contact uses the logarithmic line law (the lists then keep
    /// each contact's law).
    pub fn has_line_log(&self) -> bool {
        self.model == NormalModel::HertzCylinderLog
            && self
                .species
                .iter()
                .any(|s| matches!(s.shape, Shape::Cylinder { .. }))
    }

    /// Coefficients for particles (species, radius [m], mass [kg]) `i` and `j`.
    pub fn pair(&self, si: u16, ri: f64, mi: f64, sj: u16, rj: f64, mj: f64) -> PairCoeff {
        let (a, b) = (&self.species[si as usize], &self.species[sj as usize]);
        let m_eff = mi * mj / (mi + mj);
        let kind = self.kind_of(&a.shape, Some(&b.shape));
        let k = match kind {
            PairKind::Linear => match self.model {
                NormalModel::Linear(LinearStiffness::Pair(k)) => linear::series(2.0 * k, 2.0 * k),
                _ => {
                    let e_star = a.material.effective_modulus(&b.material);
                    linear::line_contact_stiffness(e_star, line_length(&a.shape, &b.shape))
                }
            },
            PairKind::LineLog => {
                let e_star = a.material.effective_modulus(&b.material);
                linear::line_contact_stiffness(e_star, line_length(&a.shape, &b.shape))
            }
            PairKind::Power32 => {
                let e_star = a.material.effective_modulus(&b.material);
                match (a.shape, b.shape) {
                    (Shape::Sphere, Shape::Sphere) => hertz::stiffness(e_star, ri * rj / (ri + rj)),
                    (Shape::Sphere, Shape::Cylinder { .. }) => {
                        hertz::sphere_cylinder_stiffness(e_star, ri, rj)
                    }
                    (Shape::Cylinder { .. }, Shape::Sphere) => {
                        hertz::sphere_cylinder_stiffness(e_star, rj, ri)
                    }
                    (Shape::Cylinder { .. }, Shape::Cylinder { .. }) => {
                        unreachable!("cylinder pairs are linear")
                    }
                }
            }
            PairKind::PowerLaw => match self.model {
                NormalModel::PowerLaw {
                    stiffness_n_per_m_pow: k,
                    ..
                } => k,
                _ => unreachable!("power-law pairs need the power-law model"),
            },
        };
        let kt = self.tangential_coefficient(kind, k, &a.material, Some(&b.material), ri * rj / (ri + rj));
        PairCoeff {
            kind,
            k,
            damp: self.damping.coefficient(kind, m_eff, k),
            kt,
            exponent: self.exponent_of(kind),
            line: (kind == PairKind::LineLog)
                .then(|| line_log::pair_law(a, ri, b, rj))
                .flatten(),
        }
    }

    /// k_t coefficient: 8G*√R* (power 3/2) or 4G*/E*·k (linear); 0 without friction.
    fn tangential_coefficient(
        &self,
        kind: PairKind,
        k: f64,
        a: &Material,
        b: Option<&Material>,
        r_star: f64,
    ) -> f64 {
        if !self.tangential.is_active() {
            return 0.0;
        }
        let g = tangential::effective_shear_modulus(a, b);
        let e = match b {
            Some(b) => a.effective_modulus(b),
            None => a.plane_strain_modulus(),
        };
        // the line law's k_t is the linearised law's (k = πE*L/4)
        let kind = if kind == PairKind::LineLog {
            PairKind::Linear
        } else {
            kind
        };
        self.law_of(kind as u8, None)
            .map_or(0.0, |l| l.tangential_coefficient(k, g, e, r_star))
    }

    fn exponent_of(&self, kind: PairKind) -> f64 {
        self.law_of(kind as u8, None)
            .and_then(|l| l.exponent())
            .unwrap_or(f64::NAN)
    }

    /// Coefficients for particle (species, radius [m], mass [kg]) against wall `w`.
    pub fn wall(&self, w: usize, si: u16, ri: f64, mi: f64) -> PairCoeff {
        let a = &self.species[si as usize];
        let e_star = match &self.walls[w] {
            Some(m) => a.material.effective_modulus(m),
            None => a.material.plane_strain_modulus(),
        };
        let kind = self.kind_of(&a.shape, None);
        let k = match kind {
            PairKind::Linear => match self.model {
                NormalModel::Linear(LinearStiffness::Pair(k)) => 2.0 * k,
                _ => linear::line_contact_stiffness(e_star, line_length(&a.shape, &a.shape)),
            },
            PairKind::LineLog => linear::line_contact_stiffness(e_star, line_length(&a.shape, &a.shape)),
            PairKind::Power32 => hertz::stiffness(e_star, ri),
            PairKind::PowerLaw => match (self.model, self.power) {
                (
                    NormalModel::PowerLaw {
                        stiffness_n_per_m_pow: k,
                        ..
                    },
                    Some(p),
                ) => p.wall_stiffness(k),
                _ => unreachable!("power-law pairs need the power-law model"),
            },
        };
        let kt = self.tangential_coefficient(kind, k, &a.material, self.walls[w].as_ref(), ri);
        PairCoeff {
            kind,
            k,
            damp: self.damping.coefficient(kind, mi, k),
            kt,
            exponent: self.exponent_of(kind),
            line: (kind == PairKind::LineLog)
                .then(|| line_log::wall_law(a, ri))
                .flatten(),
        }
    }
}

/// Contact length of two cylinders: the shorter one [m] (spheres count as length 0, unused).
fn line_length(a: &Shape, b: &Shape) -> f64 {
    match (a, b) {
        (Shape::Cylinder { length_m: la }, Shape::Cylinder { length_m: lb }) => la.min(*lb),
        (Shape::Cylinder { length_m }, _) | (_, Shape::Cylinder { length_m }) => *length_m,
        _ => 0.0,
    }
}

impl PairCoeff {
    /// The contact's law (`None` for a line contact without its law).
    pub fn law(&self) -> Option<PairLaw> {
        PairLaw::of_kind(self.kind as u8, self.exponent, self.line.as_ref())
    }

    /// Elastic force at overlap δ [m] (0 for δ ≤ 0; NaN without a law).
    pub fn force(&self, delta: f64) -> f64 {
        self.law().map_or(f64::NAN, |l| l.force_energy(self.k, delta).0)
    }

    /// Overlap [m] carrying the elastic force `f` [N] (0 for f ≤ 0).
    pub fn overlap_at_force(&self, f: f64) -> f64 {
        self.law().map_or(f64::NAN, |l| l.overlap_at_force(self.k, f))
    }

    /// dF/dδ at overlap δ [N/m].
    pub fn tangent_stiffness(&self, delta: f64) -> f64 {
        self.law().map_or(f64::NAN, |l| l.stiffness(self.k, delta))
    }

    /// Elastic binary collision at approach speed `v` [m/s], reduced mass `m` [kg].
    pub fn collision(&self, m: f64, v: f64) -> Option<grainwave_theory::collision::Collision> {
        self.law()?.collision(self.k, m, v)
    }

    /// A cheap lower bound of the collision time [s] ([`NormalLaw::collision_time_bound`]).
    pub fn collision_time_bound(&self, m: f64, v: f64) -> Option<f64> {
        self.law()?.collision_time_bound(self.k, m, v)
    }

    /// Long-wave solitary-wave speed [m/s] of an uncompressed chain of identical beads with
    /// this contact, from the peak bead velocity (`None` where the law has no closed form).
    pub fn solitary_speed_from_velocity(&self, spacing: f64, mass: f64, v_m: f64) -> Option<f64> {
        self.law()?
            .solitary_speed_from_velocity(self.k, spacing, mass, v_m)
    }

    /// As [`PairCoeff::solitary_speed_from_velocity`], from the peak contact force [N].
    pub fn solitary_speed_from_force(&self, spacing: f64, mass: f64, f_m: f64) -> Option<f64> {
        self.law()?.solitary_speed_from_force(self.k, spacing, mass, f_m)
    }
}
