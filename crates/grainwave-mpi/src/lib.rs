//! Decomposed runs of grainwave's engine ([`grainwave_dem::domain`]) on MPI ranks.
//!
//! - [`MpiComm`] (feature `mpi`): the [`grainwave_dem::domain::Comm`] transport over
//!   `MPI_COMM_WORLD` (rsmpi; Open MPI or MPICH).
//! - [`scenario`]: the reference check of a decomposition, a frictional box of spheres
//!   with walls and a piston, and the comparison of two end states.
//! - The binary `grainwave-mpi-check` runs that scenario under `mpirun` (the tests start
//!   it on 2 and 3 ranks).
#[cfg(feature = "mpi")]
mod mpi_comm;
pub mod scenario;

#[cfg(feature = "mpi")]
pub use mpi_comm::MpiComm;
