//! `grainwave.signal.Record`: a triggered multi-channel sensor record
//! (`grainwave_signal::record::SensorRecord`), from NumPy arrays or any file the tof reader
//! reads (PicoScope CSV/TXT/MAT, NPZ sensor records, NPY).
use crate::convert::{arr1, arr2};
use crate::errors::{self, guard};
use grainwave_signal::read::{ReadOptions, read_record as read_file};
use grainwave_signal::record::SensorRecord;
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArrayLike2};
use pyo3::prelude::*;
use pyo3::types::PyList;
use std::path::PathBuf;

/// A triggered record of several channels sampled at `dt_s`: what `grainwave tof` analyses
/// and what simulated sensors write. Times are `t_s = (i − n_pretrigger)·dt_s` [s] relative
/// to the trigger; each channel is in its `units` entry (`V`, `m/s^2`, ...).
#[pyclass(module = "grainwave.signal", name = "Record", frozen)]
pub struct PyRecord {
    /// the record
    pub rec: SensorRecord,
    /// the file it came from, if any
    pub path: Option<PathBuf>,
}

fn path_of(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    let s: String = py.import("os")?.call_method1("fspath", (obj,))?.extract()?;
    Ok(PathBuf::from(s))
}

/// read_record(path, default_unit="V") -> Record
///
/// Reads a record file: PicoScope `.csv`/`.txt` (any locale) or `.mat` (v4), an `.npz`
/// sensor record, or an `.npy` array (first row or column = time [s]). `default_unit` is
/// given to channels whose file carries no unit (`.mat`, `.npy`).
#[pyfunction]
#[pyo3(signature = (path, default_unit = "V"))]
pub fn read_record(py: Python<'_>, path: &Bound<'_, PyAny>, default_unit: &str) -> PyResult<PyRecord> {
    let p = path_of(py, path)?;
    if !p.exists() {
        return Err(errors::not_found(&p, "record file"));
    }
    let opts = ReadOptions {
        default_unit: default_unit.to_string(),
    };
    let rec = guard(|| py.detach(|| read_file(&p, &opts)).map_err(errors::signal))?;
    Ok(PyRecord { rec, path: Some(p) })
}

#[pymethods]
impl PyRecord {
    /// Record(channels, dt_s, n_pretrigger=0, names=None, units=None, sensor_positions_m=None,
    /// start_unix_s=None)
    ///
    /// `channels`: array (channels × samples) or a list of equally long 1-D arrays;
    /// `dt_s`: sample interval [s]; `n_pretrigger`: samples before the trigger; `names`:
    /// channel names (default `A`, `B`, ...); `units`: one per channel (default `V`);
    /// `sensor_positions_m`: (channels × 3) positions [m] (gives the sensor distance);
    /// `start_unix_s`: absolute trigger time [s since 1970 UTC].
    #[new]
    #[pyo3(signature = (channels, dt_s, n_pretrigger = 0, names = None, units = None, sensor_positions_m = None, start_unix_s = None))]
    fn new(
        channels: PyArrayLike2<'_, f64, AllowTypeChange>,
        dt_s: f64,
        n_pretrigger: usize,
        names: Option<Vec<String>>,
        units: Option<Vec<String>>,
        sensor_positions_m: Option<Vec<[f64; 3]>>,
        start_unix_s: Option<f64>,
    ) -> PyResult<Self> {
        let a = channels.as_array();
        let k = a.nrows();
        let chans: Vec<Vec<f64>> = a.rows().into_iter().map(|r| r.to_vec()).collect();
        let names = names.unwrap_or_else(|| {
            (0..k)
                .map(|i| {
                    if i < 26 {
                        ((b'A' + i as u8) as char).to_string()
                    } else {
                        format!("ch{i}")
                    }
                })
                .collect()
        });
        let units = units.unwrap_or_else(|| vec!["V".into(); k]);
        let mut rec = SensorRecord::new(dt_s, n_pretrigger, names, units, chans).map_err(errors::signal)?;
        if let Some(p) = sensor_positions_m {
            rec.sensor_positions_m = p;
        }
        if let Some(t) = start_unix_s {
            if !t.is_finite() {
                return Err(errors::value("start_unix_s must be a finite number of seconds"));
            }
            rec.start_unix_s = Some(t);
        }
        rec.validate().map_err(errors::value)?;
        Ok(PyRecord { rec, path: None })
    }

    /// Sample times relative to the trigger [s].
    #[getter]
    fn t_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, self.rec.t_s.clone())
    }

    /// The samples, channels × samples, each in its unit.
    #[getter]
    fn channels<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (k, n) = (self.rec.n_channels(), self.rec.len());
        let flat: Vec<f64> = self.rec.channels.iter().flatten().copied().collect();
        Ok(arr2(py, k, n, flat)?.into_any())
    }

    /// Channel names.
    #[getter]
    fn channel_names(&self) -> Vec<String> {
        self.rec.channel_names.clone()
    }

    /// Unit of each channel.
    #[getter]
    fn units(&self) -> Vec<String> {
        self.rec.units.clone()
    }

    /// Sample interval [s].
    #[getter]
    fn dt_s(&self) -> f64 {
        self.rec.dt_s
    }

    /// Sampling rate [Hz].
    #[getter]
    fn fs_hz(&self) -> f64 {
        1.0 / self.rec.dt_s
    }

    /// Samples before the trigger.
    #[getter]
    fn n_pretrigger(&self) -> usize {
        self.rec.n_pretrigger
    }

    /// Sensor positions [m] (channels × 3), or None.
    #[getter]
    fn sensor_positions_m<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        if self.rec.sensor_positions_m.is_empty() {
            return Ok(None);
        }
        let flat: Vec<f64> = self.rec.sensor_positions_m.iter().flatten().copied().collect();
        Ok(Some(
            arr2(py, self.rec.sensor_positions_m.len(), 3, flat)?.into_any(),
        ))
    }

    /// Absolute trigger time [s since 1970 UTC], or None.
    #[getter]
    fn start_unix_s(&self) -> Option<f64> {
        self.rec.start_unix_s
    }

    /// Samples per channel that the instrument marked over-range.
    #[getter]
    fn over_range<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        self.rec
            .over_range
            .iter()
            .map(|&c| c as u64)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// The file it was read from, or None.
    #[getter]
    fn path(&self) -> Option<String> {
        self.path.as_ref().map(|p| p.display().to_string())
    }

    /// Number of samples.
    fn __len__(&self) -> usize {
        self.rec.len()
    }

    /// record["A"] or record[0]: one channel's samples.
    fn __getitem__<'py>(
        &self,
        py: Python<'py>,
        key: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let i = if let Ok(name) = key.extract::<String>() {
            self.rec.channel_index(&name).ok_or_else(|| {
                pyo3::exceptions::PyKeyError::new_err(format!(
                    "no channel `{name}`; the channels are {}",
                    self.rec.channel_names.join(", ")
                ))
            })?
        } else {
            let k = self.rec.n_channels() as i64;
            let i: i64 = key.extract()?;
            let j = if i < 0 { i + k } else { i };
            if !(0..k).contains(&j) {
                return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                    "channel {i} of {k}"
                )));
            }
            j as usize
        };
        Ok(arr1(py, self.rec.channels[i].clone()))
    }

    /// write_npz(path, compressed=True): the NPZ sensor-record layout (docs/formats.md),
    /// written atomically.
    #[pyo3(signature = (path, compressed = true))]
    fn write_npz(&self, py: Python<'_>, path: &Bound<'_, PyAny>, compressed: bool) -> PyResult<()> {
        let p = path_of(py, path)?;
        guard(|| {
            py.detach(|| self.rec.write_npz(&p, compressed))
                .map_err(errors::signal)
        })
    }

    /// write_csv(path): the PicoScope-style CSV layout, written atomically.
    fn write_csv(&self, py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<()> {
        let p = path_of(py, path)?;
        guard(|| py.detach(|| self.rec.write_csv(&p)).map_err(errors::signal))
    }

    fn __repr__(&self) -> String {
        format!(
            "Record({} channels [{}], {} samples at {:.6e} s, {} before the trigger)",
            self.rec.n_channels(),
            self.rec.channel_names.join(", "),
            self.rec.len(),
            self.rec.dt_s,
            self.rec.n_pretrigger
        )
    }

    /// Channel names, as a list (for `dict(zip(rec.keys(), rec.channels))`).
    fn keys<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, &self.rec.channel_names)
    }
}
