//! grainwave-photoelastic: disk stresses, the polariscope, rendering and force inversion.
//!
//! - [`brazil`]: the diametrically loaded disk in two independent closed forms (thesis App. B).
//! - [`contact`], [`disk`]: point forces on a disk's rim and their superposed stress field.
//! - [`stress`]: plane stress tensors and principal stresses.
//! - [`optics`]: stress-optic law, fringe value, polariscopes and light (thesis App. C).
//! - [`image`], [`render`]: pixel grids, images, PNG I/O; rendering disks as the camera sees them.
//! - [`network`], [`scene`], [`movie`]: force networks of simulation frames, and polariscope movies.
//! - [`g2`], [`g2cal`]: the G² gradient measure and its calibration against force.
//! - [`inverse`]: contact forces from an image (Levenberg–Marquardt on per-pixel residuals).
//! - [`plots`]: figures (stress maps, G² calibration, inversion fit, movie traces).
//!
//! Conventions: SI units, tension positive, angles counter-clockwise from +x, y up.
#![warn(missing_docs)]

pub mod brazil;
pub mod contact;
pub mod disk;
pub mod error;
pub mod g2;
pub mod g2cal;
pub mod image;
pub mod inverse;
pub mod movie;
pub mod network;
pub mod optics;
pub mod plots;
pub mod render;
pub mod scene;
pub mod stress;

pub use contact::RimContact;
pub use disk::LoadedDisk;
pub use error::{PhotoelasticError, Result};
pub use optics::{FringeValue, Light, Optics, Polariscope};
pub use stress::Stress2;
