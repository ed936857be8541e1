//! grainwave-io: everything that touches files.
//!
//! - [`atomic`]: write a file through a temporary and a rename, so a reader never sees it half-written.
//! - [`outdir`]: run folders that appear whole, or with a `failure.txt`, never half-written.
//! - [`cleanup`]: what an interrupted command removes (staging folders, temporaries).
//! - [`provenance`]: version, git commit and host recorded in every summary.
//! - [`json`]: atomic pretty JSON.
//! - [`benchfile`]: the benchmark packing format (spheres in a cube), as in `../shared/bench/packing/`.
//! - [`state`]: particle state files (CSV, `.npz`, LAMMPS data), read and written.
#![warn(missing_docs)]
// `!(x > 0.0)` is the deliberate NaN-rejecting form of range checks.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Errors carry the file text for their snippet; they are cold and boxing them buys nothing.
#![allow(clippy::result_large_err)]

pub mod atomic;
pub mod benchfile;
pub mod cleanup;
pub mod csv;
pub mod error;
pub mod json;
pub mod npy;
pub mod npz;
pub mod outdir;
pub mod plot;
pub mod provenance;
pub mod state;
pub mod statefile;
pub mod vtk;

pub use error::IoError;
