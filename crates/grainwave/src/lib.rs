//! grainwave as a library: everything the `grainwave` command does, callable from Rust.
//!
//! - [`chain`]: plan, simulate and report a 1-D chain scenario (`grainwave run`).
//! - [`memory`]: memory estimates before a run.
//! - [`sweep`]: grids of scenario variants run in parallel (`grainwave sweep`).
//! - [`spacetime`]: space–time maps and their 2-D Fourier transform (dispersion maps).

// Errors carry the scenario text for their snippet; they are cold. `!(x > 0.0)` rejects NaN.
#![allow(clippy::result_large_err, clippy::neg_cmp_op_on_partial_ord)]

pub mod bench;
pub mod chain;
pub mod error;
pub mod memory;
pub mod packing;
pub mod spacetime;
pub mod sweep;

pub use error::RunError;
