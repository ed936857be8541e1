//! Tangential contact: Mindlin stiffness with the history stored as a force, Coulomb friction.
//!
//! The elastic tangential force is kept per contact as a force vector (LAMMPS
//! `mindlin_rescale/force` rationale, lammps/lammps#2196): each step it is rotated into the
//! new tangent plane (magnitude kept), rescaled by a/a_prev when the contact radius a
//! shrinks (so it vanishes with the contact), incremented by −k_t v_t Δt and capped at μF_n
//! (sliding). Stiffness: k_t = 8G*a with a = √(R*δ) for 3/2-power contacts (Mindlin 1949;
//! 1/G* = (2−ν_i)/G_i + (2−ν_j)/G_j, G = E/(2(1+ν))), and k_t = 4G*/E*·k_n for linear
//! contacts (the same ratio, 2(1−ν)/(2−ν) for like materials).
use crate::{DemError, Material};
use serde::{Deserialize, Serialize};

/// The tangential law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum TangentialModel {
    /// frictionless: normal forces only
    None,
    /// Mindlin stiffness, force history, Coulomb cap
    Mindlin {
        /// friction coefficient μ ≥ 0
        friction: f64,
        /// tangential dashpot: γ_t = ratio × the normal dashpot coefficient (0 = none)
        damping_ratio: f64,
    },
}

impl TangentialModel {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), DemError> {
        if let TangentialModel::Mindlin {
            friction,
            damping_ratio,
        } = *self
        {
            if !(friction.is_finite() && friction >= 0.0) {
                return Err(DemError::invalid(
                    "contact.friction",
                    format!("{friction}; it must be a finite number ≥ 0"),
                ));
            }
            if !(damping_ratio.is_finite() && damping_ratio >= 0.0) {
                return Err(DemError::invalid(
                    "contact.tangential_damping",
                    format!("{damping_ratio}; it must be ≥ 0"),
                ));
            }
        }
        Ok(())
    }

    /// True when contacts carry tangential forces.
    pub fn is_active(&self) -> bool {
        matches!(self, TangentialModel::Mindlin { .. })
    }

    /// The friction coefficient (0 without friction).
    pub fn friction(&self) -> f64 {
        match *self {
            TangentialModel::None => 0.0,
            TangentialModel::Mindlin { friction, .. } => friction,
        }
    }
}

/// The lever arm of the rotational part of the relative velocity at a contact,
/// v_rel = v_i − v_j − (ℓ_i ω_i + ℓ_j ω_j) × n̂. The torque always uses the distance to the
/// contact point, R − δ/2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VelocityArm {
    /// ℓ = R − δ/2, the distance to the contact point, the same arm as the torque's: the
    /// contact force's power is then exactly the kinetic energy it changes (default)
    #[default]
    ContactPoint,
    /// ℓ = R, the full radius, as LAMMPS's `pair granular` (wr = R_iω_i + R_jω_j) while its
    /// torque uses R − δ/2; for decks that must match LAMMPS to the last digits. The energy
    /// ledger stays exact: the dissipation is booked with the contact-point velocity.
    Radius,
}

impl VelocityArm {
    /// The key's name (`contact.velocity_arm`, `--velocity-arm`).
    pub fn name(self) -> &'static str {
        match self {
            VelocityArm::ContactPoint => "contact_point",
            VelocityArm::Radius => "radius",
        }
    }

    /// Parses a name; the error names what is valid.
    pub fn parse(s: &str) -> Result<Self, DemError> {
        match s {
            "contact_point" => Ok(VelocityArm::ContactPoint),
            "radius" => Ok(VelocityArm::Radius),
            _ => Err(DemError::invalid(
                "contact.velocity_arm",
                format!(
                    "\"{s}\"; valid: \"contact_point\" (R − δ/2, default) or \"radius\" (R, as LAMMPS pair granular)"
                ),
            )),
        }
    }
}

/// Shear modulus G = E/(2(1+ν)) [Pa].
pub fn shear_modulus(m: &Material) -> f64 {
    m.young_modulus_pa / (2.0 * (1.0 + m.poisson_ratio))
}

/// Effective shear modulus 1/G* = (2−ν_i)/G_i + (2−ν_j)/G_j [Pa] (`None` = rigid wall).
pub fn effective_shear_modulus(a: &Material, b: Option<&Material>) -> f64 {
    let term = |m: &Material| (2.0 - m.poisson_ratio) / shear_modulus(m);
    1.0 / (term(a) + b.map(term).unwrap_or(0.0))
}

/// Rolling resistance: a torque −μ_r R* F_n ω̂_rel opposing the relative rolling, constant in
/// magnitude (the "constant directional torque" model), regularised linearly below the
/// angular speed `omega0` so it does not chatter at rest.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rolling {
    /// rolling friction coefficient μ_r (dimensionless)
    pub coefficient: f64,
    /// regularisation speed [rad/s]
    pub omega0: f64,
}

impl Rolling {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), DemError> {
        if !(self.coefficient.is_finite() && self.coefficient >= 0.0) {
            return Err(DemError::invalid(
                "contact.rolling",
                format!("{}; it must be ≥ 0", self.coefficient),
            ));
        }
        if !(self.omega0.is_finite() && self.omega0 > 0.0) {
            return Err(DemError::invalid(
                "contact.rolling_omega0",
                format!("{}; it must be > 0", self.omega0),
            ));
        }
        Ok(())
    }
}
