//! grainwave-sim: everything between a scenario's text and a finished run.
//!
//! - [`scenario`]: the scenario schema and keys (parse and check once), the overrides of
//!   `--set`, and the build from a scenario to engine objects (chains, 2-D and 3-D packings).
//! - [`chain`]: plan, simulate and report a 1-D chain scenario (`grainwave run`).
//! - [`packing`]: plan, simulate and report a 2-D or 3-D packing scenario (`grainwave run`).
//! - [`checkpoint`]: checkpoint files (`.npz`) that a run restarts from.
//! - [`system_state`]: an engine system as a state table (CSV, NPZ, LAMMPS data) and back.
//! - [`packing_plots`]: pictures of a prepared packing.
//! - [`memory`]: memory estimates before a run.
//! - [`sweep`]: grids of scenario variants run in parallel (`grainwave sweep`).
//! - [`bench`]: throughput benchmarks (`grainwave bench`).
//! - [`spacetime`]: space–time maps and their 2-D Fourier transform (dispersion maps).
//!
//! The CLI (`grainwave`) and the Python bindings (`grainwave-py`) both call this crate.
#![warn(missing_docs)]
// Errors carry the scenario text for their snippet; they are cold. `!(x > 0.0)` rejects NaN.
#![allow(clippy::result_large_err, clippy::neg_cmp_op_on_partial_ord)]

pub mod bench;
pub mod bench_ranks;
pub mod chain;
pub mod checkpoint;
pub mod error;
pub mod memory;
pub mod packing;
pub mod packing_plots;
pub mod run;
pub mod scenario;
pub mod spacetime;
pub mod step;
pub mod sweep;
pub mod system_state;

pub use error::RunError;
