//! The one trait a normal contact law implements: everything about the law that is not the
//! per-pair coefficient table (which [`super::ContactLaws`] builds from the species).
//!
//! A law is a small `Copy` value (a unit struct, or the power law's exponent, or the line
//! law's per-pair state). The force loops are generic over its [`LawKernel`] (monomorphised:
//! no dynamic dispatch in a hot loop); everything else (collision time, time-step bound,
//! damping calibration, tangential stiffness, theory hooks) goes through [`NormalLaw`], called
//! directly, or through [`super::mixed::PairLaw`] where pairs of one system differ in law.
//!
//! To add a law: write its file (a struct implementing [`LawKernel`] and [`NormalLaw`], and an
//! `ENTRY` for the registry), add one line to [`super::registry`], its tests and its docs row.
use crate::DemError;
use grainwave_theory::collision::Collision;

/// Everything about one normal law F(δ) (compressive only: F = 0 for δ ≤ 0). `k` is the pair
/// coefficient of [`super::PairCoeff::k`] (its unit is the law's: N/m, N/m^{3/2}, N/mⁿ).
pub trait NormalLaw: Copy + std::fmt::Debug {
    /// The law's name in scenarios and summaries (the registry entry's name).
    fn name(&self) -> &'static str;
    /// Elastic force F(δ) [N] and energy U(δ) [J]; (0, 0) for δ ≤ 0.
    fn force_energy(&self, k: f64, delta: f64) -> (f64, f64);
    /// Tangent stiffness dF/dδ [N/m] at overlap δ.
    fn stiffness(&self, k: f64, delta: f64) -> f64;
    /// Overlap δ ≥ 0 [m] carrying the elastic force `f` ≥ 0 [N] (the inverse of F).
    fn overlap_at_force(&self, k: f64, f: f64) -> f64;
    /// n when the law is F = kδⁿ (1 linear, 3/2 Hertz); `None` otherwise.
    fn exponent(&self) -> Option<f64> {
        None
    }
    /// The factor s(δ) of the dashpot γ·s(δ)·δ̇ (1 linear, δ^{1/4} Hertz–Tsuji).
    fn dashpot_scale(&self, delta: f64) -> f64;
    /// α of γ = α√(m*k) that gives restitution `e` with the clamped (never attractive) law
    /// (physics.md §1); 0 for e = 1. An error names `contact.restitution`.
    fn damping_alpha(&self, e: f64) -> Result<f64, DemError>;
    /// Elastic binary collision at approach speed `v` [m/s] with reduced mass `m` [kg].
    fn collision(&self, k: f64, m: f64, v: f64) -> Option<Collision>;
    /// A lower bound of the binary collision time [s] cheap enough for every contact of a
    /// packing (the automatic time step); the exact time by default.
    fn collision_time_bound(&self, k: f64, m: f64, v: f64) -> Option<f64> {
        self.collision(k, m, v).map(|c| c.contact_time_s)
    }
    /// The largest time step [s] that resolves a collision at speed `v` with `steps` steps
    /// (physics.md §2: ≥ 50–100 steps per collision for restitution 1 to 1e-4).
    fn time_step_bound(&self, k: f64, m: f64, v: f64, steps: f64) -> Option<f64> {
        self.collision_time_bound(k, m, v).map(|t| t / steps)
    }
    /// Coefficient of the tangential stiffness k_t = coef·a(δ), a from
    /// [`LawKernel::tangential_measure`] (or k_t = coef where a does not scale it):
    /// from the pair coefficient `k`, the effective shear modulus `g` [Pa], the effective
    /// modulus `e_star` [Pa] and radius `r_star` [m]. Every law here keeps
    /// k_t/(dF/dδ) = 4G*/E* (Mindlin's ratio).
    fn tangential_coefficient(&self, k: f64, g: f64, e_star: f64, r_star: f64) -> f64;
    /// Long-wave solitary-wave speed [m/s] of an uncompressed chain of identical beads
    /// (spacing [m], mass [kg], pair coefficient `k`) from the peak bead velocity [m/s];
    /// `None` when the law has no such closed form.
    fn solitary_speed_from_velocity(&self, k: f64, spacing: f64, mass: f64, v_m: f64) -> Option<f64> {
        let _ = (k, spacing, mass, v_m);
        None
    }
    /// As [`NormalLaw::solitary_speed_from_velocity`], from the peak contact force [N].
    fn solitary_speed_from_force(&self, k: f64, spacing: f64, mass: f64, f_m: f64) -> Option<f64> {
        let _ = (k, spacing, mass, f_m);
        None
    }
}

/// The restitution error of the calibrations, naming the key.
pub(crate) fn restitution_err(x: grainwave_theory::error::TheoryError) -> DemError {
    DemError::invalid("contact.restitution", x.to_string())
}

pub use super::LawKernel;
