//! The power-law contact F = kδⁿ, U = kδ^{n+1}/(n+1) (registry name `"power-law"`,
//! [`NormalModel::PowerLaw`]): n = 1 is the linear law, n = 3/2 Hertz, n = 2 a cone. The
//! closed forms are `grainwave_theory::power_law`.
//!
//! - **Stiffness.** `k` [N/mⁿ] is the pair coefficient between two identical particles (as
//!   [`super::LinearStiffness::Pair`]), used for every particle pair. Each particle is a
//!   half-contact of 2ⁿk (two in series: δ = 2(F/(2ⁿk))^{1/n} = (F/k)^{1/n}), so against a
//!   rigid wall k_wall = 2ⁿk: n = 1 gives the linear law's 2k, n = 3/2 gives 2√2·k, which is
//!   Hertz's own ratio: on a rigid flat (4/3)(E/(1−ν²))√R, between two spheres
//!   (4/3)(E/(2(1−ν²)))√(R/2), ratio 2·√2 (tests/power_law.rs checks it on the Hertz law).
//! - **Damping.** The dashpot γδ^{(n−1)/2}δ̇ with γ = α√(m*k) gives a restitution that does
//!   not depend on the impact speed, for any n. Dimensional argument: with δ = δ_max·x,
//!   δ_max ∝ (m*v²/k)^{1/(n+1)} and t = (δ_max/v)τ, m*δ̈ = kδⁿ scales as m*v²/δ_max and so
//!   does γδ^{(n−1)/2}δ̇ = α√(m*k)δ_max^{(n−1)/2}v·(…) (since kδ_max^{n+1} ∝ m*v²), so v drops
//!   out and e = e(α, n). The clamped (never attractive) law maps exactly onto the linear one
//!   (u = δ^{(n+1)/2}, dτ = δ^{(n−1)/2}dt), hence α = √((n+1)/2)·c(e) with c the clamped
//!   linear calibration: n = 1 gives the linear c, n = 3/2 the Tsuji (√5/2)c
//!   (`grainwave_theory::power_law::clamped_alpha`, checked there by integrating the ODE).
//! - **Collision time** 2(δ_max/v)·√π·Γ(1+1/(n+1))/Γ(1/2+1/(n+1)),
//!   δ_max = ((n+1)m*v²/(2k))^{1/(n+1)}.
//! - **Tangential** k_t = (4G*/E*)·dF/dδ = (4G*/E*)·nk·δ^{n−1} (the ratio the linear and Hertz
//!   laws keep).
//! - **Solitary waves**: Nesterenko's long-wave speed for general n
//!   (`grainwave_theory::power_law::speed_from_velocity`).
use super::law::{NormalLaw, restitution_err};
use super::registry::{Entry, LawParams};
use super::{LawKernel, NormalModel, PairKind};
use crate::DemError;
use grainwave_theory::collision::Collision;
use grainwave_theory::power_law as th;

/// The accepted exponents: 1 ≤ n ≤ 4 (n = 1 linear up to strongly stiffening contacts;
/// beyond, a collision's force rises so abruptly that fixed steps resolve it poorly).
pub const EXPONENT_RANGE: (f64, f64) = (1.0, 4.0);

/// The power law F = kδⁿ of exponent `n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerLaw {
    /// exponent n ≥ 1
    pub n: f64,
}

impl PowerLaw {
    /// The law; an error names `contact.exponent`.
    pub fn new(n: f64) -> Result<Self, DemError> {
        if !(n.is_finite() && n >= EXPONENT_RANGE.0 && n <= EXPONENT_RANGE.1) {
            return Err(DemError::invalid(
                "contact.exponent",
                format!(
                    "{n}; the power law F = kδⁿ takes an exponent in [{}, {}] (1 linear, 1.5 Hertz, 2 cone)",
                    EXPONENT_RANGE.0, EXPONENT_RANGE.1
                ),
            ));
        }
        Ok(PowerLaw { n })
    }

    /// Checks the pair stiffness; an error names `contact.stiffness`.
    pub fn check_stiffness(&self, k: f64) -> Result<f64, DemError> {
        if k.is_finite() && k > 0.0 {
            Ok(k)
        } else {
            Err(DemError::invalid(
                "contact.stiffness",
                format!(
                    "{k} N/m^{}; the power law needs a finite pair stiffness > 0 (N/mⁿ between two identical particles)",
                    self.n
                ),
            ))
        }
    }

    /// Stiffness of a particle against a rigid wall, 2ⁿk, from the pair stiffness `k`.
    pub fn wall_stiffness(&self, k: f64) -> f64 {
        2f64.powf(self.n) * k
    }
}

impl LawKernel for PowerLaw {
    const KIND: u8 = PairKind::PowerLaw as u8;
    #[inline(always)]
    fn elastic(&self, _kind: u8, k: f64, delta: f64) -> (f64, f64) {
        let f = k * delta.powf(self.n);
        (f, f * delta / (self.n + 1.0))
    }
    #[inline(always)]
    fn damping_scale(&self, _kind: u8, delta: f64) -> f64 {
        delta.powf(0.5 * (self.n - 1.0))
    }
    #[inline(always)]
    fn tangent_stiffness(&self, _kind: u8, k: f64, delta: f64) -> f64 {
        self.n * k * delta.powf(self.n - 1.0)
    }
    #[inline(always)]
    fn tangential_measure(&self, _kind: u8, delta: f64) -> f64 {
        if self.n == 1.0 {
            delta
        } else {
            delta.powf(self.n - 1.0)
        }
    }
    #[inline(always)]
    fn tangential_scales(&self, _kind: u8) -> bool {
        self.n != 1.0
    }
}

impl NormalLaw for PowerLaw {
    fn name(&self) -> &'static str {
        "power-law"
    }
    fn force_energy(&self, k: f64, delta: f64) -> (f64, f64) {
        th::force_energy(k, self.n, delta)
    }
    fn stiffness(&self, k: f64, delta: f64) -> f64 {
        th::tangent_stiffness(k, self.n, delta)
    }
    fn overlap_at_force(&self, k: f64, f: f64) -> f64 {
        if f > 0.0 { (f / k).powf(1.0 / self.n) } else { 0.0 }
    }
    fn exponent(&self) -> Option<f64> {
        Some(self.n)
    }
    fn dashpot_scale(&self, delta: f64) -> f64 {
        delta.powf(0.5 * (self.n - 1.0))
    }
    fn damping_alpha(&self, e: f64) -> Result<f64, DemError> {
        th::clamped_alpha(self.n, e).map_err(restitution_err)
    }
    fn collision(&self, k: f64, m: f64, v: f64) -> Option<Collision> {
        th::collision(k, self.n, m, v).ok()
    }
    fn tangential_coefficient(&self, k: f64, g: f64, e_star: f64, _r_star: f64) -> f64 {
        4.0 * g / e_star * self.n * k
    }
    fn solitary_speed_from_velocity(&self, k: f64, spacing: f64, mass: f64, v_m: f64) -> Option<f64> {
        th::speed_from_velocity(self.n, spacing, k, mass, v_m).ok()
    }
    fn solitary_speed_from_force(&self, k: f64, spacing: f64, mass: f64, f_m: f64) -> Option<f64> {
        th::speed_from_force(self.n, spacing, k, mass, f_m).ok()
    }
}

fn build(p: &LawParams) -> Result<NormalModel, DemError> {
    let law = PowerLaw::new(p.exponent.ok_or_else(|| {
        DemError::invalid(
            "contact.exponent",
            "model \"power-law\" needs an exponent n of F = kδⁿ (1 ≤ n ≤ 4), e.g. exponent = 2.0",
        )
    })?)?;
    let k = p.stiffness.ok_or_else(|| {
        DemError::invalid(
            "contact.stiffness",
            "model \"power-law\" needs a pair stiffness k in N/mⁿ, e.g. stiffness = 1.0e6",
        )
    })?;
    Ok(NormalModel::PowerLaw {
        exponent: law.n,
        stiffness_n_per_m_pow: law.check_stiffness(k)?,
    })
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "power-law",
    description: "F = kδⁿ with a pair stiffness k [N/mⁿ] and exponent 1 ≤ n ≤ 4 (1 linear, 1.5 Hertz, 2 cone)",
    keys: &["contact.stiffness", "contact.exponent"],
    build,
    is: |m| matches!(m, NormalModel::PowerLaw { .. }),
};
