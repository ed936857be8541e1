//! Damping coefficients from a restitution coefficient.
//!
//! Each law owns its dashpot form and calibration ([`super::law::NormalLaw::damping_scale`],
//! [`super::law::NormalLaw::damping_alpha`]): linear F = kδ + γδ̇ with γ = c√(m*k);
//! Tsuji-type for the 3/2 law F = kδ^{3/2} + α√(m*k)δ^{1/4}δ̇; the power law
//! α√(m*k)δ^{(n−1)/2}δ̇. In all, e does not depend on the impact speed, so one dimensionless
//! coefficient per law serves every pair. The total force is clamped at ≥ 0, which changes
//! e; the coefficients are calibrated for the clamped laws (physics.md §1). This table keeps
//! the calibrated coefficients of a system.
use super::law::NormalLaw;
use super::{NormalModel, PairKind, hertz::HertzKernel, linear::LinearKernel, power_law::PowerLaw};

/// The dimensionless damping coefficients for one restitution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampingCoefficients {
    /// c in γ = c√(m*k) (linear dashpot)
    pub linear: f64,
    /// α in the Tsuji form
    pub tsuji: f64,
    /// α of the power law's dashpot α√(m*k)δ^{(n−1)/2}δ̇ (0 unless the model is the power law)
    pub power_law: f64,
}

impl DampingCoefficients {
    /// Coefficients giving restitution `e` (1 = none) for the clamped (never attractive) laws,
    /// calibrated numerically by `grainwave_theory::restitution`.
    pub fn for_restitution(e: f64) -> Result<Self, crate::DemError> {
        Ok(DampingCoefficients {
            linear: LinearKernel.damping_alpha(e)?,
            tsuji: HertzKernel.damping_alpha(e)?,
            power_law: 0.0,
        })
    }

    /// As [`DampingCoefficients::for_restitution`], with the power law's α when `model` is one.
    pub fn for_model(model: &NormalModel, e: f64) -> Result<Self, crate::DemError> {
        let mut d = Self::for_restitution(e)?;
        if let NormalModel::PowerLaw { exponent, .. } = *model {
            d.power_law = PowerLaw::new(exponent)?.damping_alpha(e)?;
        }
        Ok(d)
    }

    /// The pair's damping coefficient for effective mass `m_eff` [kg] and stiffness `k`.
    pub(crate) fn coefficient(&self, kind: PairKind, m_eff: f64, k: f64) -> f64 {
        let c = match kind {
            PairKind::Linear => self.linear,
            PairKind::Power32 => self.tsuji,
            PairKind::PowerLaw => self.power_law,
            // elastic only (refused with damping by `ContactLaws::new`)
            PairKind::LineLog => 0.0,
        };
        c * (m_eff * k).sqrt()
    }
}
