//! # grainwave-theory
//!
//! Closed-form (and carefully numerical) predictions that grainwave puts beside every measured
//! number: binary collisions, damping calibration, Nesterenko solitary waves, precompressed
//! chains, the gap model, Rankine–Hugoniot shocks, line and elliptical contacts, lattice and
//! effective-medium wave speeds, and the automatic timestep. Pure functions on `f64` in SI
//! units. Functions a caller may feed with user input validate their arguments and return
//! [`TheoryError`] (which names the argument and the valid range); hot-path functions
//! (`hertz::force`, `LogLineContact::force_from`, …) document their preconditions instead.
//! The crate never prints. The full table of functions, formulas, validity ranges and
//! references is `docs/theory.md`; `physics.md` below is `../shared/docs/physics.md`.
//!
//! | module | formula | reference |
//! |---|---|---|
//! | [`material`] | 1/R* = 1/R₁ + 1/R₂; 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂; m* = m₁m₂/(m₁+m₂); k = k₁k₂/(k₁+k₂) (∞ = wall) | physics.md §1 |
//! | [`hertz`] | F = kδ^{3/2}, k = (4/3)E*√R*; δ_max = (5m*v²/(4k))^{2/5}; t_c = 2√πΓ(7/5)/Γ(9/10)·δ_max/v = 2.8682657(m*²/(R*E*²v))^{1/5}; U = (2/5)kδ^{5/2} | physics.md §2; Johnson 1985 §4.2 |
//! | [`linear`] | t_c = π/ω, δ_max = v/ω, ω = √(k/m*); dashpot: γ = −2 ln e√(m*k)/√(π²+ln²e), t_c = √(m*/k)√(π²+ln²e) | physics.md §1–2 |
//! | [`restitution`] | clamped laws F = max(0, kδ + c√(m*k)δ̇), F = max(0, kδ^{3/2} + α√(m*k)δ^{1/4}δ̇): c(e) in closed form + root find; α(e) = (√5/2)c(e) exactly (u = δ^{5/4}, dτ = δ^{1/4}dt maps Hertz–Tsuji onto linear) | physics.md §1; Tsuji et al. 1992 |
//! | [`nesterenko`] | A = E√a/(3(1−ν²)); V = C_v ℓ(A/m)^{2/5}v_m^{1/5}, V = C_F ℓA^{1/3}m^{−1/2}F_m^{1/6}; continuum C_v = (16/25)^{1/5}, C_F = 2/√5; discrete 0.907470, 0.905516; width π√10a/2; precompressed V/c₀ = √((4/15)(2y³+4y²+6y+3))/(y+1), y = f_r^{1/3} | physics.md §3–4; Nesterenko 1983, 2001 |
//! | [`chain`] | δ₀ = (F₀/A)^{2/3}, k = (3/2)A^{2/3}F₀^{1/3}, c₀ = ℓ√(k/m), ω = 2√(k/m)\|sin(qℓ/2)\|, f_c = √(k/m)/π | physics.md §4 |
//! | [`gap`] | c = (d + 2R)/(t_c/2 + d/v₀) for d ≥ v₀t_c/2 (thesis eq. 3.1 lacks the 1/2) | physics.md §6 |
//! | [`shock`] | δ_s − δ₀ = u_pℓ/v_s, F(δ_s) − F(δ₀) = mv_su_p/ℓ; v_s/c₀ = [((δ_s/δ₀)^{α−1} − 1)/((α−1)(δ_s/δ₀ − 1))]^{1/2}; v_s = ℓ(A/m)^{2/5}u_p^{1/5}; u* = c₀δ₀/ℓ; continuum U² = Δσ/(ρΔε), Δε = u_p/U | physics.md §5; Gómez et al. 2012; thesis eq. 1.12 |
//! | [`cylinder`] | k = πE*L/4; δ = P'Σcᵢ(2 ln(4Rᵢ/b) − 1), cᵢ = (1−νᵢ²)/(πEᵢ), b = √(4P'R*/(πE*)); inverse by Newton | physics.md §1; Puttock & Thwaite 1969; Johnson 1985 |
//! | [`sphere_cylinder`] | B/A = [E/(1−e²) − K]/(K − E); a³ = 3F(K−E)/(2πE*e²A); δ = 3FK/(2πaE*); F = Cδ^{3/2} | physics.md §1; Johnson 1985 §3.5, §4.2 |
//! | [`lattice`] | chain ℓ√(k/m); hexagonal c_L = ℓ√(9k/(8m)), c_T = ℓ√(3k/(8m)) | physics.md §4 |
//! | [`continuum`] | c_p = √((K + 4G/3)/ρ), c_s = √(G/ρ); K = [Z²φ²μ²p/(18π²(1−ν)²)]^{1/3}, G = 3(5−4ν)/(5(2−ν))K (rough) or (3/5)K (smooth) | physics.md §7; Digby 1981; Walton 1987 |
//! | [`timestep`] | dt = min(t_c(v), 2π/ω_max)/50, ω = √(k_lin/m*) | issue 2 |
//! | [`interp`] | monotone cubic (PCHIP) interpolation of tables | Fritsch & Carlson 1980 |
//!
//! ## Example: theory for the physics.md §3 reference chain
//!
//! ```
//! use grainwave_theory::prelude::*;
//!
//! let (r, e, nu, rho) = (3e-3, 1.4e6, 0.4, 800.0);
//! let m = material::sphere_mass(rho, r)?;
//! let k = hertz::stiffness(
//!     material::effective_modulus(e, nu, e, nu)?,
//!     material::effective_radius(r, r)?,
//! )?;
//! // striker bead 0 hits bead 1 at 1 m/s: t_c = 8.25e-4 s (physics.md §6)
//! let first = hertz::collision(k, material::effective_mass(m, m)?, 1.0)?;
//! assert!((first.contact_time_s - 8.25e-4).abs() < 1e-6);
//! // solitary-wave speed from the measured peak bead velocity
//! let a_force = nesterenko::chain_force_constant(e, nu, 2.0 * r)?;
//! let v = nesterenko::speed_from_velocity(Constants::Discrete, 2.0 * r, a_force, m, 0.68163)?;
//! assert!((v - 14.914).abs() < 1e-3);
//! // damping for a requested restitution, with the never-attractive (clamped) law
//! let alpha = restitution::hertz_clamped_alpha(0.5)?;
//! assert!((restitution::restitution_of_hertz(alpha)? - 0.5).abs() < 1e-9);
//! # Ok::<(), TheoryError>(())
//! ```
#![warn(missing_docs)]
// units are written `[m]`, `[N]`, … in doc comments (docs/developing.md), not links
#![allow(rustdoc::broken_intra_doc_links)]

pub mod chain;
pub mod collision;
pub mod continuum;
pub mod cylinder;
pub mod error;
pub mod gap;
pub mod hertz;
pub mod interp;
pub mod lattice;
pub mod linear;
pub mod material;
pub mod nesterenko;
pub(crate) mod ode;
pub mod power_law;
pub mod restitution;
pub(crate) mod roots;
pub mod shock;
pub mod sphere_cylinder;
pub mod timestep;

pub use collision::Collision;
pub use error::{Result, TheoryError};

/// Everything the engine and the summary need, in one `use`.
pub mod prelude {
    pub use crate::collision::Collision;
    pub use crate::continuum::{EffectiveModuli, Friction};
    pub use crate::cylinder::LogLineContact;
    pub use crate::error::{Result, TheoryError};
    pub use crate::gap::{GapModel, gap_model_speed};
    pub use crate::nesterenko::Constants;
    pub use crate::restitution::DampedCollision;
    pub use crate::shock::{ContinuumShock, Shock, StressStrainCurve};
    pub use crate::sphere_cylinder::EllipticalContact;
    pub use crate::timestep::ContactLaw;
    pub use crate::{
        chain, continuum, cylinder, gap, hertz, lattice, linear, material, nesterenko, restitution, shock,
        sphere_cylinder, timestep,
    };
}
