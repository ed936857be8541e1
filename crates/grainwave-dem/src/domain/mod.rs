//! Domain decomposition: one system shared out over ranks (MPI processes, or any
//! [`Comm`]), each rank owning the particles of one slab of the box.
//!
//! The scheme (Plimpton 1995, *J. Comput. Phys.* 117, 1, as LAMMPS's `comm brick` along
//! one axis):
//!
//! - The box is cut into slabs along its longest axis, one per rank, at quantiles of the
//!   particles' coordinate (equal counts; [`slabs`]). Each rank builds an ordinary
//!   [`crate::System`] of the particles it owns followed by **ghosts**: copies of the
//!   particles within the halo h = 2·r_max + skin of its slab (periodic images shifted by
//!   the box length). Ghosts pair only with owned particles and touch no wall
//!   ([`crate::SystemBuilder::ghosts`]).
//! - Every step, each rank steps its system, then sends the state of the particles it owns
//!   that are ghosts elsewhere (position, velocity, force, angular velocity, torque) to
//!   those ranks, which overwrite their ghosts. A pair of an owned particle and a ghost is
//!   evaluated on both ranks (Newton's third law is not used across ranks), so the forces
//!   on owned particles are complete without a reverse message, and each rank counts half
//!   of such a contact's energy and dissipation.
//! - When a particle could have moved half a skin since the last share-out (or every
//!   `every` steps, or when the counts drift apart), the particles are shared out anew:
//!   slabs recomputed (load balance), particles migrate to their new owners, ghosts are
//!   chosen again and **each contact's tangential history travels keyed by the pair of
//!   particle ids** ([`crate::ContactHandover`], as LAMMPS's `fix neigh/history`), from
//!   the owner of the smaller id to the owners of both particles.
//!
//! Forces on a particle are summed in the order of its rank's pair list, which is not the
//! order of the undivided system's list: trajectories agree to round-off, not bit for bit
//! (granular packings amplify round-off like any many-body system; see
//! `docs/scaling.md`).
mod decomposed;
mod gather;
mod pack;
mod share_out;
pub mod slabs;

pub use decomposed::{Decomposed, DecompositionStats, RankState};

/// What a decomposed run needs from its ranks' transport (MPI in `grainwave-mpi`; one
/// process in [`Solo`]). Every rank calls each method in the same order.
pub trait Comm {
    /// this rank, 0..size
    fn rank(&self) -> usize;
    /// number of ranks
    fn size(&self) -> usize;
    /// element-wise sum over the ranks, in place on every rank
    fn sum(&self, v: &mut [f64]);
    /// element-wise maximum over the ranks, in place on every rank
    fn max(&self, v: &mut [f64]);
    /// all to all: `send[r]` goes to rank r; returns what each rank sent here, by rank
    fn exchange(&self, send: Vec<Vec<u64>>) -> Vec<Vec<u64>>;
    /// seconds this rank has waited in [`Comm`] calls so far (the load-balance report)
    fn waited_s(&self) -> f64 {
        0.0
    }
}

/// A borrowed transport is one too (the caller keeps it, e.g. to wait for every rank's
/// message after an error).
impl<T: Comm + ?Sized> Comm for &T {
    fn rank(&self) -> usize {
        (**self).rank()
    }
    fn size(&self) -> usize {
        (**self).size()
    }
    fn sum(&self, v: &mut [f64]) {
        (**self).sum(v)
    }
    fn max(&self, v: &mut [f64]) {
        (**self).max(v)
    }
    fn exchange(&self, send: Vec<Vec<u64>>) -> Vec<Vec<u64>> {
        (**self).exchange(send)
    }
    fn waited_s(&self) -> f64 {
        (**self).waited_s()
    }
}

/// One process: a single rank (the decomposed run then equals an undivided system but
/// for its periodic images, which become ghosts).
#[derive(Debug, Clone, Copy, Default)]
pub struct Solo;

impl Comm for Solo {
    fn rank(&self) -> usize {
        0
    }
    fn size(&self) -> usize {
        1
    }
    fn sum(&self, _: &mut [f64]) {}
    fn max(&self, _: &mut [f64]) {}
    fn exchange(&self, send: Vec<Vec<u64>>) -> Vec<Vec<u64>> {
        send
    }
}
