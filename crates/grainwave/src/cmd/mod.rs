//! One module per subcommand.
pub mod bench;
pub mod flags;
pub mod photoelastic;
pub mod prepare;
pub mod pressure;
pub mod ranks;
pub mod run;
pub mod segment;
pub mod serve;
pub mod sweep;
pub mod tof;
pub mod version;
pub mod video;
