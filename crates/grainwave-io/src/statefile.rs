//! Particle state files in CSV: kept for existing callers; the reader and its table now
//! live in [`crate::state`] (with `.npz` and LAMMPS data beside CSV).
pub use crate::state::StateTable;
pub use crate::state::csv::{parse_csv, read_csv};
