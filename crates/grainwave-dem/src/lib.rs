//! grainwave-dem: the discrete element engine.
//!
//! A [`System`] holds particles in structure-of-arrays storage ([`Particles`]), plane
//! [`walls`], a table of [`contact`] laws per species pair and a half [`neighbor`] list with a
//! Verlet skin. [`System::step`] advances it with the chosen [`Integrator`]; the [`measure`]
//! modules record energies, contact events, arrivals and time series without touching the
//! hot loops. The dimension `D` (1, 2 or 3) is a const generic, so every loop is compiled
//! for its dimension.
//!
//! Conventions: SI units; walls are planes given by a point and an *outward* unit normal
//! (thesis Appendix D: a point `P` is inside when `(A − P)·n > 0`); overlap
//! `δ = (R_i + R_j) − |r_i − r_j|`; contact forces are compressive only.
#![warn(missing_docs)]
// Component loops `for c in 0..D` index several arrays at once; `!(x > 0.0)` is the
// deliberate NaN-rejecting form of range checks.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod chain;
pub mod contact;
pub mod domain;
pub mod error;
pub mod forces;
pub mod gravity;
pub mod integrator;
pub mod material;
pub mod measure;
pub mod neighbor;
pub mod particles;
pub mod prepare;
pub mod simbox;
pub mod species;
pub mod system;
pub mod team;
pub mod vector;
pub mod walls;

pub use contact::{ContactLaws, NormalModel};
pub use error::DemError;
pub use gravity::Gravity;
pub use integrator::Integrator;
pub use material::Material;
pub use particles::Particles;
pub use simbox::SimBox;
pub use species::{Shape, Species};
pub use system::{
    CHECKPOINT_FORMAT, Checkpoint, CheckpointArray, ContactHandover, ContactState, ContactTimescales, System,
    SystemBuilder,
};
pub use walls::{Servo, Wall, WallMotion};
