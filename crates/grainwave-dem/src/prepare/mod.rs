//! Preparing packings: generate a state, bring it to rest, compress and relax it, and
//! measure it.
//!
//! - Generation: [`lattice`] (chain, square, hexagonal, simple cubic, fcc, with jitter) and
//!   [`mixture`] (random polydisperse or multi-component particles by number, volume or
//!   covered area, placed without overlap).
//! - Protocols on a built [`crate::System`]: [`deposit`] (gravity deposition until at rest),
//!   [`fire`] (FIRE energy minimisation), [`compress`] (to a target pressure or packing
//!   fraction, affine + FIRE or servo walls), [`relax`] (tapping, cyclic compression).
//! - Measures: [`strain_curve`] (the uniaxial stress–strain curve and its Rankine–Hugoniot
//!   shocks), [`cell`] (the region a packing's volume refers to), [`contacts`] (the closed
//!   contacts with forces), [`stats`] (φ, Z, stress, distributions, fabric).
//!
//! Every random choice draws from one [`random::PrepRng`] seeded by the caller, in a fixed
//! order: the same seed gives the same packing.

pub mod cell;
pub mod compress;
pub mod contacts;
pub mod deposit;
pub mod fire;
pub mod lattice;
pub mod mixture;
pub mod radius;
pub mod random;
pub mod relax;
pub mod stats;
pub mod strain_curve;

pub use compress::{CompressOptions, CompressReport, CompressTarget, Deformation, compress};
pub use deposit::{SettleOptions, SettleReport, deposit};
pub use fire::{FireOptions, FireReport, minimize};
pub use lattice::{LatticeKind, LatticeSpec};
pub use mixture::{Amount, Component, MixtureSpec, RadiusDist, RatioBasis};
pub use stats::{PackingStats, stats};
pub use strain_curve::{StrainCurveReport, StrainPoint, strain_curve};
