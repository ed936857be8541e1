//! The native module `grainwave._grainwave` behind the Python package `grainwave`
//! (`python/grainwave/`). It wraps the library crates, never re-implements them:
//!
//! - [`scenario`], [`run`], [`sweep`]: scenarios, runs and sweeps (`grainwave_sim::chain`,
//!   `grainwave_sim::packing`, `grainwave_sim::sweep`).
//! - [`signal`], [`record`], [`tof`]: filters, pickers, records, time of flight and fits
//!   (`grainwave-signal`).
//! - [`video`]: CINE files and image sequences, ROI sums, fronts (`grainwave-video`).
//! - [`errors`]: the Python exceptions; [`progress`]: progress bars, callbacks and Ctrl-C;
//!   [`convert`]: Python ↔ JSON/TOML/NumPy.
//!
//! Long work runs without the GIL (`Python::detach`) and checks for Ctrl-C between
//! reports. Panics never cross into the interpreter: they become `RuntimeError`.
#![warn(missing_docs)]
// pyo3's generated code for fallible methods trips this lint
#![allow(clippy::useless_conversion)]
// library errors carry the scenario text for their snippets; they are cold
#![allow(clippy::result_large_err)]

pub mod convert;
pub mod errors;
pub mod inversion;
pub mod photoelastic;
pub mod pressure;
pub mod progress;
pub mod record;
pub mod run;
pub mod scenario;
pub mod signal;
pub mod sweep;
pub mod sweep_cluster;
pub mod tof;
pub mod video;

use pyo3::prelude::*;

/// grainwave's native module; import `grainwave` instead.
#[pymodule]
mod _grainwave {
    use super::*;

    #[pymodule_export]
    use crate::scenario::PyScenario;

    #[pymodule_export]
    use crate::run::PyRun;

    #[pymodule_export]
    use crate::sweep::sweep_rows;

    #[pymodule_export]
    use crate::sweep_cluster::{slurm_sweep_write, sweep_collect_rows, sweep_status_rows, sweep_variant_run};

    #[pymodule_export]
    use crate::record::{PyRecord, read_record};

    #[pymodule_export]
    use crate::signal::{
        aic_simple, butter, butterworth, classic_sta_lta, pick, pick_pair, recursive_sta_lta, sosfilt,
        sosfilt_zi, sosfiltfilt, trigger_onset,
    };

    #[pymodule_export]
    use crate::pressure::pressure;

    #[pymodule_export]
    use crate::tof::{bin, filter_names, fit, picker_names, tof, tof_batch};

    #[pymodule_export]
    use crate::video::{PyVideo, open_video};

    #[pymodule_export]
    use crate::inversion::invert;

    #[pymodule_export]
    use crate::photoelastic::{render_disk, render_network};

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        let py = m.py();
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
        m.add("ConfigError", py.get_type::<errors::ConfigError>())?;
        m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
        m.add("RunInterrupted", py.get_type::<errors::RunInterrupted>())?;
        Ok(())
    }
}
