//! Measurements taken while a system runs: they read the state after each step and never
//! change it. Event times are interpolated within the step (linear for crossings,
//! a parabola through three samples for peaks), so they resolve much better than one step.

pub mod arrivals;
pub mod energy;
pub mod events;
pub mod fit;
pub mod interp;
pub mod network;
pub mod sensors;
pub mod slabs;
pub mod timeseries;

pub use arrivals::Arrivals;
pub use energy::EnergyMonitor;
pub use events::{Body, ContactEvent, ContactEvents};
pub use network::{Contact, contacts, virial_stress};
pub use sensors::{Sensor, SensorKind};
pub use slabs::{SlabQuantity, SlabSpec, Slabs};
pub use timeseries::{TimeSeries, WallSeries};
