//! Confining-pressure logs as `grainwave pressure` reads them: `pressure` (a PicoLog CSV,
//! calibrated, with its flight phases, per-phase means and channel statistics, built by the
//! same `grainwave_signal::pressure::outputs` functions as the CLI's files).
use crate::convert::{arr1, json_to_py};
use crate::errors::{self, guard};
use crate::tof::path_of;
use grainwave_signal::pressure::{Context, outputs};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::Path;

/// pressure(log, config=None) -> dict
///
/// Reads a PicoLog pressure log as `grainwave pressure LOG` does: calibration
/// `(input − offset) × gain` per channel, flight phases from the gravity channel
/// (thresholds, smoothing, minimum duration) or from a phase table, and the mean of each
/// channel over each phase. `log`: the CSV; `config`: None (defaults), a tof.toml path or a
/// dict of its keys, of which the `[pressure]` table applies (`{"pressure": {"gain": [250.0],
/// "offset": [0.2], "unit": "kPa", "gravity_channel": "Gravity"}}`, or dotted
/// `{"pressure.gain": [250.0]}`; every key in docs/tof.md). Returns `t_unix_s` (array, s
/// since 1970 UTC, the log's clock plus `pressure.clock_offset_s`), `unit`, `channels` (name → calibrated array, NaN for gaps), `gravity_g`
/// (the gravity channel in g, or None), `phases` (the rows of phases.csv: `start`, `end`,
/// `duration_s`, `phase`, `parabola`, `mean_pressure` one per channel), `phase_source`
/// (`gravity`, `table` or `none`), `channel_stats` (as summary.json's `channels`: samples,
/// mean, min, max, at_start) and `absolute_times_in_file`.
#[pyfunction]
#[pyo3(signature = (log, config = None))]
pub fn pressure<'py>(
    py: Python<'py>,
    log: &Bound<'py, PyAny>,
    config: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let path = path_of(py, log)?;
    if !path.is_file() {
        return Err(errors::not_found(&path, "pressure log"));
    }
    let mut cfg = crate::tof::config(py, config)?.pressure;
    cfg.log = Some(path);
    guard(|| cfg.validate(Path::new("config"), "").map_err(errors::signal))?;
    let ctx = guard(|| Context::load(&cfg).map_err(errors::signal))?
        .ok_or_else(|| errors::value("no pressure log given"))?;
    let gravity = (!cfg.gravity_channel.is_empty())
        .then(|| ctx.log.column(&cfg.gravity_channel))
        .flatten();
    let cal = &ctx.calibrated;
    let d = PyDict::new(py);
    d.set_item("t_unix_s", arr1(py, cal.t_unix_s.clone()))?;
    d.set_item("unit", &cal.unit)?;
    let chans = PyDict::new(py);
    for (n, v) in cal.names.iter().zip(&cal.values) {
        chans.set_item(n, arr1(py, v.clone()))?;
    }
    d.set_item("channels", chans)?;
    match gravity {
        // one value per sample of t_unix_s (same rows of the log)
        Some(g) => d.set_item(
            "gravity_g",
            arr1(py, outputs::gravity_series(&ctx, g, cfg.clock_offset_s).1),
        )?,
        None => d.set_item("gravity_g", py.None())?,
    }
    let (_, rows) = outputs::phases_table(&ctx);
    d.set_item("phases", json_to_py(py, &serde_json::Value::Array(rows))?)?;
    d.set_item("phase_source", &ctx.phase_source)?;
    d.set_item(
        "channel_stats",
        json_to_py(py, &serde_json::Value::Array(outputs::channel_stats(&ctx)))?,
    )?;
    d.set_item("absolute_times_in_file", ctx.log.absolute_times)?;
    Ok(d)
}
