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
use serde::{Deserialize, Serialize};

/// How a restitution coefficient e becomes the dashpot's dimensionless coefficient.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DampingRule {
    /// calibrated per law so that a binary collision with the clamped law rebounds with e
    /// exactly (grainwave's default; module docs)
    #[default]
    Calibrated,
    /// LAMMPS's `pair granular … damping tsuji`: the same dashpot form for every law (γ =
    /// α√(m*k_n) with k_n the current normal stiffness), α from LAMMPS's polynomial fit
    /// [`lammps_tsuji_alpha`]; the rebound then differs from e. A sliding contact's spring
    /// then also keeps the dashpot's share (spring = cap + γ_t v_t, so that spring + dashpot
    /// is the cap, as LAMMPS and Luding 2008), where the calibrated rule sets the spring to the
    /// cap. For decks that must match LAMMPS (with `limit_damping`: grainwave's normal force
    /// is never attractive).
    LammpsTsuji,
}

impl DampingRule {
    /// The key's name (`contact.damping_rule`, `--damping-rule`).
    pub fn name(self) -> &'static str {
        match self {
            DampingRule::Calibrated => "calibrated",
            DampingRule::LammpsTsuji => "lammps_tsuji",
        }
    }

    /// Parses a name; the error names what is valid.
    pub fn parse(s: &str) -> Result<Self, crate::DemError> {
        match s {
            "calibrated" => Ok(DampingRule::Calibrated),
            "lammps_tsuji" => Ok(DampingRule::LammpsTsuji),
            _ => Err(crate::DemError::invalid(
                "contact.damping_rule",
                format!(
                    "\"{s}\"; valid: \"calibrated\" (the rebound has restitution e, default) or \"lammps_tsuji\" (LAMMPS's damping tsuji α(e))"
                ),
            )),
        }
    }
}

/// LAMMPS's Tsuji prefactor for restitution e, α(e) = 1.2728 − 4.2783e + 11.087e² −
/// 22.348e³ + 27.467e⁴ − 18.022e⁵ + 4.8218e⁶ (LAMMPS `pair granular` docs, "damping tsuji";
/// Tsuji, Tanaka & Ishida, Powder Technol. 71 (1992) 239, fitted for the unclamped Hertz
/// dashpot α√(m*k_n)). Evaluated in LAMMPS's order of operations (`GranSubModDampingTsuji`, 2021:
/// `pair_granular.cpp` `init_one`).
pub fn lammps_tsuji_alpha(e: f64) -> f64 {
    // the powers as LAMMPS's `square`, `cube` and `powint` (binary exponentiation) form them
    let (e2, e3) = (e * e, e * e * e);
    let e4 = e2 * e2;
    let (e5, e6) = (e * e4, e2 * e4);
    1.2728 - 4.2783 * e + 11.087 * e2 - 22.348 * e3 + 27.467 * e4 - 18.022 * e5 + 4.8218 * e6
}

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

    /// The coefficients of `rule` for restitution `e` and `model`: calibrated
    /// ([`DampingCoefficients::for_model`]) or LAMMPS's α(e) for every law.
    pub fn for_rule(model: &NormalModel, e: f64, rule: DampingRule) -> Result<Self, crate::DemError> {
        match rule {
            DampingRule::Calibrated => Self::for_model(model, e),
            DampingRule::LammpsTsuji => {
                let a = if e < 1.0 { lammps_tsuji_alpha(e) } else { 0.0 };
                Ok(DampingCoefficients {
                    linear: a,
                    tsuji: a,
                    power_law: a,
                })
            }
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use grainwave_theory::restitution::{restitution_of_hertz, restitution_of_hertz_unclamped};

    /// LAMMPS's α(e) does not rebound with e: a binary Hertz collision with it rebounds
    /// faster, clamped (grainwave's law, LAMMPS's `limit_damping`) or not. Golden values for
    /// e = 0.8 from LAMMPS itself (`bench/in.collision`: separation speeds 0.171547539702454
    /// and 0.170676564419942 m/s of 0.2), against grainwave_theory's integration of the same
    /// law; the calibrated rule rebounds with e.
    #[test]
    fn lammps_alpha_rebounds_as_in_lammps_not_with_e() {
        for e in [0.3, 0.5, 0.7, 0.8, 0.9] {
            let a = lammps_tsuji_alpha(e);
            let free = restitution_of_hertz_unclamped(a).unwrap();
            let clamped = restitution_of_hertz(a).unwrap();
            println!("e {e}: alpha {a:.6}, unclamped rebound {free:.6}, clamped {clamped:.6}");
            assert!(e < free && free < clamped, "e {e}: rebounds {free}, {clamped}");
            if e == 0.8 {
                assert!((clamped - 0.171547539702454 / 0.2).abs() < 1e-5, "{clamped}");
                assert!((free - 0.170676564419942 / 0.2).abs() < 1e-5, "{free}");
            }
        }
        // the fit is not zero at e = 1 (3e-4); grainwave treats e = 1 as elastic
        assert!((lammps_tsuji_alpha(1.0) - 3e-4).abs() < 1e-9);
        let c = DampingCoefficients::for_rule(&NormalModel::Hertz, 1.0, DampingRule::LammpsTsuji).unwrap();
        assert_eq!(c.tsuji, 0.0);
        let c = DampingCoefficients::for_rule(&NormalModel::Hertz, 0.8, DampingRule::LammpsTsuji).unwrap();
        assert_eq!(
            (c.tsuji, c.linear),
            (lammps_tsuji_alpha(0.8), lammps_tsuji_alpha(0.8))
        );
        let cal = DampingCoefficients::for_rule(&NormalModel::Hertz, 0.8, DampingRule::Calibrated).unwrap();
        assert_eq!(cal, DampingCoefficients::for_restitution(0.8).unwrap());
        assert!((restitution_of_hertz(cal.tsuji).unwrap() - 0.8).abs() < 1e-6);
        assert!(
            DampingRule::parse("lammps")
                .unwrap_err()
                .to_string()
                .contains("lammps_tsuji")
        );
        assert_eq!(DampingRule::parse("lammps_tsuji").unwrap().name(), "lammps_tsuji");
    }
}
