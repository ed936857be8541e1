//! Force networks: per-frame particles and contacts, as the DEM engine writes them
//! (`docs/formats.md`, "Force network"), in memory and on disk.
//!
//! - [`types`]: [`Frame`], [`Particle`], [`Contact`], [`Shape`].
//! - [`read`]: [`read::Network`] opens a `network/` folder and loads frames one by one.
//! - [`write`]: writes frames in the same layout (for tests, examples and other producers).

pub mod read;
pub mod types;
pub mod write;

pub use read::Network;
pub use types::{Contact, Frame, Particle, Partner, Shape};
