//! Time of flight and fits of `grainwave-signal`, as `grainwave tof` runs them:
//! `tof` (one record, with its conditioned traces), `tof_batch` (many files: the same
//! expansion, analysis, pressure attachment, selection and fits as the CLI), `fit` (one
//! model on arrays) and `bin` (amplitude bins).
use crate::convert::{arr1, to_py};
use crate::errors::{self, catch, guard, panicked};
use crate::progress::Reporter;
use crate::record::PyRecord;
use grainwave_io::outdir::OutDir;
use grainwave_signal::batch;
use grainwave_signal::config::TofConfig;
use grainwave_signal::fit::{self as gfit, FitInput, FitKind};
use grainwave_signal::pressure::Context;
use grainwave_signal::summary;
use grainwave_signal::tof::{self as gtof, RecordResult};
use numpy::{AllowTypeChange, PyArrayLike1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::path::{Path, PathBuf};

/// The path of a str or os.PathLike.
pub(crate) fn path_of(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    let s: String = py.import("os")?.call_method1("fspath", (obj,))?.extract()?;
    Ok(PathBuf::from(s))
}

/// The tof configuration from None (defaults), a path to a tof.toml, or a dict of its
/// tables (dotted keys like `"picker.kind"` allowed).
pub fn config(py: Python<'_>, obj: Option<&Bound<'_, PyAny>>) -> PyResult<TofConfig> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(TofConfig::default());
    };
    if let Ok(d) = obj.cast::<PyDict>() {
        let err = |k: &str, m: String| errors::config_key(k, m, Some("every key is listed in docs/tof.md"));
        let table = crate::convert::dict_to_table(d, "", &err)?;
        let text = toml::to_string(&table).map_err(|e| errors::value(e.to_string()))?;
        return guard(|| TofConfig::parse(Path::new("config"), &text).map_err(errors::signal));
    }
    let p = path_of(py, obj)?;
    if !p.exists() {
        return Err(errors::not_found(&p, "configuration file"));
    }
    guard(|| TofConfig::load(&p).map_err(errors::signal))
}

/// A result row as a dict (the columns of results.csv, plus the amplitude unit and notes).
fn result_dict<'py>(py: Python<'py>, r: &RecordResult) -> PyResult<Bound<'py, PyDict>> {
    let d = to_py(py, r)?.cast_into::<PyDict>()?;
    d.set_item("amplitude_unit", &r.amplitude_unit)?;
    d.set_item("notes", PyList::new(py, &r.notes)?)?;
    Ok(d)
}

/// tof(record, config=None) -> dict
///
/// Analyses one record exactly as `grainwave tof` does: baseline, Butterworth filter,
/// polarity, first pulses, the configured picker, time of flight, speed = distance/TOF,
/// amplitude √(p₁p₂), flags. `record`: a `Record` or a path to a record file; `config`:
/// None (defaults), a tof.toml path or a dict of its keys (`{"picker": {"kind": "aic"},
/// "sensors": {"distance_m": 0.05}}`, or dotted `{"picker.kind": "aic"}`). Returns the row
/// of results.csv as a dict (`arrival_a_s`, `arrival_b_s` [s from the trigger], `tof_s`,
/// `distance_m`, `speed_m_per_s`, `peak_a`, `peak_b`, `amplitude_m_per_s2`, `flags`, ...;
/// None where missing) with `amplitude_unit`, `notes`, `t_s` and `channels`: per sensor
/// `name`, `raw`, `conditioned`, `noise_sigma`, `pulse`, `arrival_index`, `arrival_s`.
#[pyfunction]
#[pyo3(signature = (record, config = None))]
pub fn tof<'py>(
    py: Python<'py>,
    record: &Bound<'py, PyAny>,
    config: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = self::config(py, config)?;
    let analysis = if let Ok(r) = record.cast::<PyRecord>() {
        let r = r.get();
        let name = r.path.clone().unwrap_or_else(|| PathBuf::from("<record>"));
        py.detach(|| catch(|| gtof::analyze(&r.rec, &cfg, &name)))
    } else {
        let p = path_of(py, record)?;
        if !p.exists() {
            return Err(errors::not_found(&p, "record file"));
        }
        py.detach(|| catch(|| gtof::analyze_file_full(&p, &cfg)))
    }
    .map_err(panicked)?
    .map_err(errors::signal)?;
    let d = result_dict(py, &analysis.result)?;
    d.set_item("t_s", arr1(py, analysis.t_s.clone()))?;
    let chans = PyList::empty(py);
    for c in &analysis.channels {
        let cd = PyDict::new(py);
        cd.set_item("name", &c.name)?;
        cd.set_item("raw", arr1(py, c.raw.clone()))?;
        cd.set_item("conditioned", arr1(py, c.conditioned.clone()))?;
        cd.set_item("noise_sigma", c.noise_sigma)?;
        cd.set_item(
            "pulse",
            c.pulse
                .as_ref()
                .map(|p| crate::signal::pulse_dict(py, p))
                .transpose()?,
        )?;
        cd.set_item("arrival_index", c.arrival)?;
        let t0 = analysis.t_s.first().copied().unwrap_or(0.0);
        let dt = if analysis.t_s.len() > 1 {
            analysis.t_s[1] - analysis.t_s[0]
        } else {
            0.0
        };
        cd.set_item("arrival_s", c.arrival.map(|i| t0 + i * dt))?;
        chans.append(cd)?;
    }
    d.set_item("channels", chans)?;
    Ok(d)
}

/// tof_batch(inputs, config=None, progress=None, *, out=None, overwrite=False, plots=True) -> dict
///
/// `grainwave tof` on many records, in parallel and without the GIL: `inputs` is a path, a
/// folder (its record files), a glob (`"data/wave_*.csv"`) or a list of them; `config` as
/// for `tof` (its `[select]`, `[pressure]` and `[fit]` apply as in the CLI). Returns
/// `results` (one dict per analysed and selected record, the rows of results.csv),
/// `skipped` (`file`, `reason`), `fits` (the `fits` of summary.json: every model with its
/// parameters, standard errors, intervals, R², residuals; `bins`; `failed`), `files`,
/// `analysed`, `config` and `summary` (summary.json of `grainwave tof` on the same inputs,
/// built by the same library function: `counts`, `speed`, `fits`, `pressure`, ...). With
/// `out` the folder of `grainwave tof --out` is written (results.csv, skipped.csv,
/// summary.json and, with `plots`, the figures); an existing folder is replaced only with
/// `overwrite`. Ctrl-C stops between files.
#[pyfunction]
#[pyo3(signature = (inputs, config = None, progress = None, *, out = None, overwrite = false, plots = true))]
#[allow(clippy::too_many_arguments)]
pub fn tof_batch<'py>(
    py: Python<'py>,
    inputs: &Bound<'py, PyAny>,
    config: Option<&Bound<'py, PyAny>>,
    progress: Option<&Bound<'py, PyAny>>,
    out: Option<&Bound<'py, PyAny>>,
    overwrite: bool,
    plots: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let started = std::time::Instant::now();
    let config_file = match config {
        Some(c) if !c.is_none() && c.cast::<PyDict>().is_err() => Some(path_of(py, c)?.display().to_string()),
        _ => None,
    };
    let out = out.filter(|o| !o.is_none()).map(|o| path_of(py, o)).transpose()?;
    let cfg = self::config(py, config)?;
    let list: Vec<PathBuf> = if inputs.is_instance_of::<PyString>() || inputs.hasattr("__fspath__")? {
        vec![path_of(py, inputs)?]
    } else {
        inputs
            .try_iter()?
            .map(|x| path_of(py, &x?))
            .collect::<PyResult<_>>()?
    };
    let files = guard(|| batch::expand_inputs(&list).map_err(errors::signal))?;
    if files.is_empty() {
        return Err(errors::value(
            "no record files found: give files, folders with .csv/.txt/.mat/.npz/.npy records, or glob patterns",
        ));
    }
    let n_files = files.len();
    let files = batch::every_nth(files, cfg.select.every);
    let mut rep = Reporter::new(py, progress, files.len() as u64, "records")?;
    // chunks of files, so that Ctrl-C is seen between them
    let chunk = 64usize.max(rayon::current_num_threads() * 8);
    let mut all = batch::Batch::default();
    let mut done = 0u64;
    for part in files.chunks(chunk) {
        let b = py
            .detach(|| catch(|| batch::analyze_files(part, &cfg, &|| {})))
            .map_err(panicked)?;
        all.results.extend(b.results);
        all.skipped.extend(b.skipped);
        done += part.len() as u64;
        if !py.detach(|| rep.tick(done, files.len() as u64)) {
            break;
        }
    }
    rep.finish();
    if let Some(e) = rep.error.take() {
        return Err(e);
    }
    let analysed = all.results.len();
    let ctx = guard(|| Context::load(&cfg.pressure).map_err(errors::signal))?;
    if let Some(c) = &ctx {
        c.attach_all(&mut all.results);
    }
    let results = batch::select(all.results, &cfg);
    let info = summary::RunInfo {
        mode: "batch",
        inputs: list.iter().map(|p| p.display().to_string()).collect(),
        config_file,
        files: n_files,
        analysed,
    };
    let fits = match &out {
        Some(target) => write_folder(
            py,
            target,
            overwrite,
            plots,
            &results,
            &all.skipped,
            &cfg,
            ctx.as_ref(),
            &info,
            started,
        )?,
        None => py
            .detach(|| catch(|| batch::fit_results(&results, &cfg)))
            .map_err(panicked)?,
    };
    let sum = summary::build(
        &results,
        &all.skipped,
        &fits,
        &cfg,
        ctx.as_ref(),
        &info,
        started.elapsed().as_secs_f64(),
    );
    let d = PyDict::new(py);
    let rows = PyList::empty(py);
    for r in &results {
        rows.append(result_dict(py, r)?)?;
    }
    d.set_item("results", rows)?;
    d.set_item("skipped", to_py(py, &all.skipped)?)?;
    d.set_item("fits", to_py(py, &fits)?)?;
    d.set_item("files", n_files)?;
    d.set_item("analysed", analysed)?;
    d.set_item("config", to_py(py, &cfg)?)?;
    d.set_item("summary", to_py(py, &sum)?)?;
    Ok(d)
}

/// The folder of `grainwave tof --out` (tables, summary, figures), as the CLI writes it:
/// failure.txt and an error when no record could be analysed. Returns the fits.
#[allow(clippy::too_many_arguments)]
fn write_folder(
    py: Python<'_>,
    target: &Path,
    overwrite: bool,
    plots: bool,
    results: &[RecordResult],
    skipped: &[batch::Skipped],
    cfg: &TofConfig,
    ctx: Option<&Context>,
    info: &summary::RunInfo,
    started: std::time::Instant,
) -> PyResult<batch::FitSummary> {
    let dir = guard(|| OutDir::create(target, overwrite).map_err(errors::io))?;
    let written = py
        .detach(|| {
            catch(
                || -> Result<batch::FitSummary, (String, grainwave_signal::SignalError)> {
                    let fits = summary::write_folder(dir.path(), results, skipped, cfg, ctx, info, started)
                        .map_err(|e| (format!("grainwave tof failed: {e}"), e))?;
                    if info.analysed > 0 && plots {
                        grainwave_signal::plots::tof_figures(dir.path(), results, &fits, cfg, None)
                            .map_err(|e| (format!("plotting failed: {e}"), e))?;
                    }
                    Ok(fits)
                },
            )
        })
        .map_err(panicked)?;
    match written {
        Ok(fits) if info.analysed > 0 => {
            guard(|| dir.commit().map_err(errors::io))?;
            Ok(fits)
        }
        Ok(_) => {
            let msg = format!(
                "no record could be analysed ({} skipped; see skipped.csv)",
                skipped.len()
            );
            guard(|| dir.fail(&msg).map_err(errors::io))?;
            Err(errors::value(msg))
        }
        Err((msg, e)) => {
            guard(|| dir.fail(&msg).map_err(errors::io))?;
            Err(errors::signal(e))
        }
    }
}

fn kind_of(name: &str) -> PyResult<FitKind> {
    Ok(match name {
        "constant" => FitKind::Constant,
        "power_law_fixed" => FitKind::PowerLawFixed,
        "power_law" => FitKind::PowerLaw,
        "crossover" => FitKind::Crossover,
        other => {
            return Err(errors::value(format!(
                "model `{other}`: use constant, power_law_fixed, power_law or crossover"
            )));
        }
    })
}

/// fit(amplitude, speed, model="power_law", *, fixed_exponent=1/6, confidence=0.95,
/// amplitude_unit="m/s^2") -> dict
///
/// Fits speed [m/s] against amplitude with one model of `grainwave tof`: `constant`
/// (v = c), `power_law_fixed` (v = k·a^{fixed_exponent}), `power_law` (v = k·a^b) or
/// `crossover` (v = c₀(1 + a/a*)^{fixed_exponent}). Returns the fit as in summary.json:
/// `params` (name, unit, value, std_error, ci), `r_squared`, `rmse_m_per_s`, `residuals`,
/// `converged`, `message`. Raises ValueError when the model cannot be fitted.
#[pyfunction]
#[pyo3(signature = (amplitude, speed, model = "power_law", *, fixed_exponent = 1.0 / 6.0, confidence = 0.95, amplitude_unit = "m/s^2"))]
pub fn fit<'py>(
    py: Python<'py>,
    amplitude: PyArrayLike1<'py, f64, AllowTypeChange>,
    speed: PyArrayLike1<'py, f64, AllowTypeChange>,
    model: &str,
    fixed_exponent: f64,
    confidence: f64,
    amplitude_unit: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let kind = kind_of(model)?;
    let a = amplitude.as_array().to_vec();
    let v = speed.as_array().to_vec();
    if a.len() != v.len() {
        return Err(errors::value(format!(
            "{} amplitudes and {} speeds: give one speed per amplitude",
            a.len(),
            v.len()
        )));
    }
    crate::convert::check_finite(&a, "amplitude")?;
    crate::convert::check_finite(&v, "speed")?;
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(errors::value(format!(
            "confidence = {confidence}: it must lie in (0, 1)"
        )));
    }
    if !fixed_exponent.is_finite() {
        return Err(errors::value("fixed_exponent must be a finite number"));
    }
    let index: Vec<usize> = (0..a.len()).collect();
    let inp = FitInput {
        a: &a,
        v: &v,
        index: &index,
        amplitude_unit: amplitude_unit.to_string(),
        confidence,
    };
    let r = py
        .detach(|| catch(|| gfit::run(kind, &inp, fixed_exponent)))
        .map_err(panicked)?
        .map_err(|m| errors::value(format!("the {model} fit failed: {m}")))?;
    if r.params.iter().any(|p| !p.value.is_finite()) {
        return Err(errors::value(format!(
            "the {model} fit produced non-finite parameters"
        )));
    }
    to_py(py, &r)
}

/// bin(amplitude, speed, n_bins=8, edges=None) -> list[dict]
///
/// Groups (amplitude, speed) points into `n_bins` logarithmic amplitude bins (or the given
/// `edges`), as `grainwave tof` does for its histograms: per bin `lo`, `hi`, `n`,
/// `amplitude_mean`, `speed_mean`, `speed_std`, `speed_sem` [m/s] and `speeds`.
#[pyfunction]
#[pyo3(signature = (amplitude, speed, n_bins = 8, edges = None))]
pub fn bin<'py>(
    py: Python<'py>,
    amplitude: PyArrayLike1<'py, f64, AllowTypeChange>,
    speed: PyArrayLike1<'py, f64, AllowTypeChange>,
    n_bins: usize,
    edges: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyList>> {
    let a = amplitude.as_array().to_vec();
    let v = speed.as_array().to_vec();
    if a.len() != v.len() {
        return Err(errors::value(format!(
            "{} amplitudes and {} speeds: give one speed per amplitude",
            a.len(),
            v.len()
        )));
    }
    crate::convert::check_finite(&a, "amplitude")?;
    crate::convert::check_finite(&v, "speed")?;
    if n_bins == 0 {
        return Err(errors::value("n_bins must be at least 1"));
    }
    let edges = edges.unwrap_or_default();
    if edges.len() == 1
        || edges
            .windows(2)
            .any(|w| w[0].partial_cmp(&w[1]) != Some(std::cmp::Ordering::Less))
    {
        return Err(errors::value("edges must be at least two increasing amplitudes"));
    }
    let bins = catch(|| gfit::binning::bin(&a, &v, n_bins, &edges)).map_err(panicked)?;
    let out = PyList::empty(py);
    for b in &bins {
        let d = to_py(py, b)?.cast_into::<PyDict>()?;
        d.set_item("speeds", arr1(py, b.speeds.clone()))?;
        out.append(d)?;
    }
    Ok(out)
}

/// picker_names() -> list[str]
///
/// The tof pickers (`[picker] kind` of tof.toml, `--picker`), from grainwave-signal's
/// registry, in the order documented.
#[pyfunction]
pub fn picker_names() -> Vec<&'static str> {
    grainwave_signal::pick::registry::picker_names()
}

/// filter_names() -> list[str]
///
/// The tof filter kinds (`[filter] kind` of tof.toml, `--filter`), from grainwave-signal's
/// registry, in the order documented.
#[pyfunction]
pub fn filter_names() -> Vec<&'static str> {
    grainwave_signal::filter::registry::filter_names()
}
