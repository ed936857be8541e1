//! grainwave-signal: sensor records, filters, pickers, time of flight and fits.
//!
//! - [`record`]: [`record::SensorRecord`], the one in-memory layout of a triggered record,
//!   and its NPZ/CSV writers (the layout the DEM's virtual sensors write).
//! - [`read`]: readers for PicoScope CSV/TXT and MATLAB v4, NumPy NPY/NPZ, sensor records.
//! - [`filter`]: Butterworth design and zero-phase filtering matching SciPy.
//! - [`pick`]: arrival pickers (peak, fraction, STA/LTA, AIC, cross-correlation).
//! - [`tof`]: one record's arrivals, time of flight, speed, amplitude and flags.
//! - [`fit`]: constant, power-law (fixed and free exponent) and crossover fits; binning.
//! - [`batch`]: inputs, parallel analysis of many files, selection, fits of a set.
//! - [`config`]: the `tof.toml` settings, every key documented in `docs/tof.md`.
//! - [`results`]: `results.csv` and `skipped.csv`.
//! - [`summary`]: `summary.json` of `grainwave tof` (counts, speed statistics, fits) and
//!   the writer of a result folder's tables.
//! - [`synth`]: synthetic two-pulse records with a known delay.
//! - [`plots`]: the figures (traces with picks, speed vs amplitude, histograms, pressure).
//! - [`pressure`]: PicoLog logs, calibration, flight phases.
//! - [`segment`]: cutting continuous recordings into triggered records.
//! - [`watch`]: the live `--watch` loop (ledger, complete-file detection).
#![warn(missing_docs)]
pub mod batch;
pub mod config;
mod config_keys;
mod config_validate;
pub mod error;
pub mod filter;
pub mod fit;
pub mod flags;
pub mod live;
pub mod pick;
pub mod plots;
pub mod pressure;
pub mod read;
pub mod record;
pub mod registry;
pub mod results;
pub mod segment;
pub mod summary;
pub mod synth;
pub mod time;
pub mod tof;
pub mod watch;

pub use error::{Result, SignalError};
