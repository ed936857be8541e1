//! Cluster sweeps from Python (`grainwave_sim::sweep::cluster`): write the folder of
//! `grainwave sweep --slurm` (and submit it), run one variant, tell each variant's state,
//! and collect the finished variants into the files and rows of a local sweep.
use crate::errors;
use crate::scenario::PyScenario;
use crate::sweep::{fixed_and_axes, set_value};
use grainwave_sim::sweep::cluster::{self, Manifest, Outcome, PlotRecord, SlurmOptions, Submitted};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::{Path, PathBuf};

fn fspath(py: Python<'_>, o: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    Ok(PathBuf::from(
        py.import("os")?
            .call_method1("fspath", (o,))?
            .extract::<String>()?,
    ))
}

/// `{key: value}` of `KEY=VALUE` sets.
fn sets_dict<'py>(py: Python<'py>, sets: &[String]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for s in sets {
        if let Some((k, v)) = s.split_once('=') {
            d.set_item(k, set_value(py, v)?)?;
        }
    }
    Ok(d)
}

/// The grainwave binary the tasks run: `binary`, else `$GRAINWAVE_BIN`, else `grainwave` on
/// the PATH.
fn find_binary(binary: Option<PathBuf>) -> PyResult<PathBuf> {
    if let Some(b) = binary {
        return Ok(b);
    }
    if let Some(b) = std::env::var_os("GRAINWAVE_BIN") {
        return Ok(PathBuf::from(b));
    }
    std::env::var_os("PATH")
        .and_then(|p| std::env::split_paths(&p).map(|d| d.join("grainwave")).find(|f| f.is_file()))
        .ok_or_else(|| {
            errors::value(
                "no grainwave binary on the PATH: the array tasks run the CLI; give binary=\"/path/to/grainwave\" (or set GRAINWAVE_BIN)",
            )
        })
}

/// slurm_sweep_write(scenario, axes, out, partition=None, time=None, cpus_per_task=1,
/// max_parallel=None, sbatch_extra=None, checkpoint_every=None, force=False, scale="log",
/// binary=None, submit=False, resubmit_failed=False, overwrite=False) -> dict
///
/// Writes the folder of `grainwave sweep --slurm`; use `grainwave.slurm_sweep`.
#[pyfunction]
#[pyo3(signature = (scenario, axes, out, partition = None, time = None, cpus_per_task = 1, max_parallel = None, sbatch_extra = None, checkpoint_every = None, force = false, scale = "log", binary = None, submit = false, resubmit_failed = false, overwrite = false))]
#[allow(clippy::too_many_arguments)]
pub fn slurm_sweep_write<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    axes: &Bound<'py, PyAny>,
    out: &Bound<'py, PyAny>,
    partition: Option<String>,
    time: Option<String>,
    cpus_per_task: usize,
    max_parallel: Option<usize>,
    sbatch_extra: Option<&Bound<'py, PyAny>>,
    checkpoint_every: Option<String>,
    force: bool,
    scale: &str,
    binary: Option<&Bound<'py, PyAny>>,
    submit: bool,
    resubmit_failed: bool,
    overwrite: bool,
) -> PyResult<Bound<'py, PyDict>> {
    if !matches!(scale, "log" | "linear") {
        return Err(errors::value(format!(
            "scale `{scale}`: use \"log\" or \"linear\""
        )));
    }
    if cpus_per_task == 0 || max_parallel == Some(0) {
        return Err(errors::value("cpus_per_task and max_parallel are counts ≥ 1"));
    }
    if let Some(t) = &time {
        cluster::slurm::check_time(t).map_err(|m| errors::value(m.replace("--time", "time=")))?;
    }
    let out = fspath(py, out)?;
    let (fixed, parsed) = fixed_and_axes(scenario, axes)?;
    let (name, text) = scenario.source();
    let base = grainwave_sim::scenario::load_str(name, text, &fixed).map_err(errors::scenario)?;
    if let Some(e) = &checkpoint_every {
        grainwave_sim::packing::restart::Every::parse(e)
            .map_err(|m| errors::value(m.replace("--checkpoint-every", "checkpoint_every=")))?;
        if base.scenario.simulation.dimension == 1 {
            return Err(errors::value(
                "checkpoint_every applies to 2-D/3-D sweeps; a chain variant runs in seconds and is rerun instead",
            ));
        }
    }
    // a scenario file is named by its absolute path, so that its relative files resolve
    // from any task's folder
    let path = std::fs::canonicalize(name)
        .ok()
        .filter(|p| p.is_file())
        .map_or_else(|| name.to_string(), |p| p.display().to_string());
    let extra = match sbatch_extra {
        Some(f) if !f.is_none() => cluster::slurm::extra_lines(&fspath(py, f)?).map_err(errors::run)?,
        _ => Vec::new(),
    };
    let binary = find_binary(
        binary
            .filter(|b| !b.is_none())
            .map(|b| fspath(py, b))
            .transpose()?,
    )?;
    let manifest = Manifest::create(
        &path,
        text,
        &fixed,
        &parsed,
        force,
        checkpoint_every,
        PlotRecord {
            scale: scale.to_string(),
            ..Default::default()
        },
    );
    let opts = SlurmOptions {
        partition,
        time,
        cpus_per_task,
        max_parallel,
        extra,
        binary,
    };
    let (dir, kind) = py
        .detach(|| cluster::prepare(&out, &manifest, &opts, overwrite))
        .map_err(errors::run)?;
    let d = PyDict::new(py);
    d.set_item("dir", dir.display().to_string())?;
    d.set_item(
        "script",
        dir.join(cluster::slurm::SCRIPT_FILE).display().to_string(),
    )?;
    d.set_item("variants", manifest.variants.len())?;
    d.set_item("existing", kind == cluster::Prepared::Existing)?;
    let invalid = PyList::empty(py);
    for v in manifest.variants.iter().filter(|v| v.error.is_some()) {
        let e = PyDict::new(py);
        e.set_item("index", v.index)?;
        e.set_item("sets", sets_dict(py, &v.sets)?)?;
        e.set_item("error", v.error.clone())?;
        invalid.append(e)?;
    }
    d.set_item("invalid", invalid)?;
    d.set_item("job_id", py.None())?;
    d.set_item("submitted", PyList::empty(py))?;
    if submit || resubmit_failed {
        if !cluster::slurm::on_path("sbatch") {
            return Err(errors::value(format!(
                "submit=True: sbatch is not on the PATH; the sweep is written to {} (manifest.json, sweep.sbatch) but not submitted\nhelp: submit it where Slurm is (sbatch {}), or run it here with grainwave.sweep_variant(dir, k)",
                dir.display(),
                dir.join(cluster::slurm::SCRIPT_FILE).display()
            )));
        }
        match cluster::submit(&dir, resubmit_failed, max_parallel).map_err(errors::run)? {
            Submitted::Job { job_id, variants } => {
                d.set_item("job_id", job_id)?;
                d.set_item("submitted", variants)?;
            }
            Submitted::Nothing => {}
            Submitted::AlreadySubmitted { jobs } => d.set_item("already_submitted", jobs)?,
        }
    }
    Ok(d)
}

/// sweep_variant_run(dir, index, threads=None) -> dict
///
/// Runs variant `index` of a cluster sweep folder (what an array task runs); use
/// `grainwave.sweep_variant`.
#[pyfunction]
#[pyo3(signature = (dir, index, threads = None))]
pub fn sweep_variant_run<'py>(
    py: Python<'py>,
    dir: &Bound<'py, PyAny>,
    index: usize,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let dir = fspath(py, dir)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("cannot start threads: {e}")))?;
    let outcome = py
        .detach(|| errors::catch(|| pool.install(|| cluster::run_variant(&dir, index))))
        .map_err(errors::panicked)?
        .map_err(errors::run)?;
    let d = PyDict::new(py);
    d.set_item("index", index)?;
    let (state, folder, error) = match outcome {
        Outcome::AlreadyDone(p) => ("done already", p, None),
        Outcome::Done(p) => ("done", p, None),
        Outcome::Failed(p, e) => ("failed", p, Some(e)),
    };
    d.set_item("state", state)?;
    d.set_item("folder", folder.display().to_string())?;
    d.set_item("error", error)?;
    Ok(d)
}

fn status_dict<'py>(py: Python<'py>, s: &cluster::VariantStatus) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("index", s.index)?;
    d.set_item("sets", sets_dict(py, &s.sets)?)?;
    d.set_item("state", s.state.as_str())?;
    d.set_item("note", &s.note)?;
    d.set_item("job_id", s.job_id.clone())?;
    d.set_item("folder", s.folder.display().to_string())?;
    Ok(d)
}

/// sweep_status_rows(dir) -> list[dict]
///
/// Each variant's state; use `grainwave.sweep_status`.
#[pyfunction]
pub fn sweep_status_rows<'py>(py: Python<'py>, dir: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyList>> {
    let dir = fspath(py, dir)?;
    let (_, states, _) = py.detach(|| cluster::status(&dir)).map_err(errors::run)?;
    let list = PyList::empty(py);
    for s in &states {
        list.append(status_dict(py, s)?)?;
    }
    Ok(list)
}

/// sweep_collect_rows(dir) -> list[dict]
///
/// Writes sweep.csv, the plots and summary.json of a cluster sweep folder and returns its
/// rows as `grainwave.sweep` does; use `grainwave.sweep_collect`.
#[pyfunction]
pub fn sweep_collect_rows<'py>(py: Python<'py>, dir: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyList>> {
    let dir = fspath(py, dir)?;
    let c = py.detach(|| cluster::collect(&dir)).map_err(errors::run)?;
    let list = PyList::empty(py);
    let out = Path::new(&dir).display().to_string();
    for (r, s) in c.rows.iter().zip(&c.states) {
        let d = PyDict::new(py);
        d.set_item("index", r.index)?;
        d.set_item("sets", sets_dict(py, &r.sets)?)?;
        d.set_item("status", r.status)?;
        d.set_item("error", r.error.clone())?;
        d.set_item("state", s.state.as_str())?;
        match &r.summary {
            Some(v) => d.set_item("summary", crate::convert::json_to_py(py, v)?)?,
            None => d.set_item("summary", py.None())?,
        }
        if r.arrivals.is_empty() {
            d.set_item("arrival_s", py.None())?;
        } else {
            d.set_item("arrival_s", crate::convert::arr1_opt(py, &r.arrivals))?;
        }
        d.set_item("out", &out)?;
        list.append(d)?;
    }
    Ok(list)
}
