//! Damping coefficients from a restitution coefficient.
//!
//! Linear dashpot: F = kδ + γδ̇ with γ = c√(m*k). Tsuji-type for the 3/2 law:
//! F = kδ^{3/2} + α√(m*k)δ^{1/4}δ̇. In both, e does not depend on the impact speed, so one
//! dimensionless coefficient per law serves every pair. The total force is clamped at ≥ 0,
//! which changes e; the coefficients are calibrated for the clamped laws (physics.md §1).
use super::PairKind;

/// The dimensionless damping coefficients for one restitution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampingCoefficients {
    /// c in γ = c√(m*k) (linear dashpot)
    pub linear: f64,
    /// α in the Tsuji form
    pub tsuji: f64,
}

impl DampingCoefficients {
    /// Coefficients giving restitution `e` (1 = none) for the clamped (never attractive) laws,
    /// calibrated numerically by `grainwave_theory::restitution`.
    pub fn for_restitution(e: f64) -> Result<Self, crate::DemError> {
        use grainwave_theory::restitution as r;
        let err = |x: grainwave_theory::error::TheoryError| {
            crate::DemError::invalid("contact.restitution", x.to_string())
        };
        Ok(DampingCoefficients {
            linear: r::linear_clamped_damping_ratio(e).map_err(err)?,
            tsuji: r::hertz_clamped_alpha(e).map_err(err)?,
        })
    }

    /// The pair's damping coefficient for effective mass `m_eff` [kg] and stiffness `k`.
    pub fn coefficient(&self, kind: PairKind, m_eff: f64, k: f64) -> f64 {
        let c = match kind {
            PairKind::Linear => self.linear,
            PairKind::Power32 => self.tsuji,
            // elastic only (refused with damping by `ContactLaws::new`)
            PairKind::LineLog => 0.0,
        };
        c * (m_eff * k).sqrt()
    }
}
