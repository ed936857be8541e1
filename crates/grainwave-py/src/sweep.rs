//! Sweeps: the Cartesian grid of swept keys (`grainwave_sim::sweep::{parse_axis, grid}`), each
//! variant planned, simulated and summarised by the library, in parallel on a thread pool,
//! without the GIL; Ctrl-C stops every variant. `out` writes the folder of
//! `grainwave sweep` (`grainwave_sim::sweep::write`: sweep.csv, plots, summary.json, and each
//! variant's summary and resolved scenario under runs/NNNN/).
use crate::convert::{arr1_opt, py_to_toml, to_py};
use crate::errors::{self, catch, guard};
use crate::progress::Reporter;
use crate::scenario::PyScenario;
use grainwave_io::outdir::OutDir;
use grainwave_sim::chain::{self, Options, summary::Summary};
use grainwave_sim::packing;
use grainwave_sim::run::Plan;
use grainwave_sim::scenario;
use grainwave_sim::sweep::{self, Axis, Row, Scale};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use rayon::prelude::*;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// A chain variant's summary, arrival times [s] and resolved scenario.
type ChainOut = (Summary, Vec<Option<f64>>, String);

/// One variant's outcome.
struct Variant {
    index: usize,
    sets: Vec<String>,
    error: Option<String>,
    chain: Option<ChainOut>,
    packing: Option<serde_json::Value>,
}

impl Variant {
    fn summary_json(&self) -> Option<serde_json::Value> {
        self.chain
            .as_ref()
            .and_then(|c| serde_json::to_value(&c.0).ok())
            .or_else(|| self.packing.clone())
    }
}

/// The row's status and error, as `grainwave sweep` gives them: "failed" with the error,
/// "incomplete" with the summary's `wave.note`, or "ok".
fn status_and_error(v: &Variant) -> (&'static str, Option<String>) {
    match (&v.error, v.summary_json()) {
        (Some(e), _) => ("failed", Some(e.clone())),
        (None, Some(s)) => sweep::status_of(&s),
        (None, None) => ("ok", None),
    }
}

/// `KEY=VALUES` strings from a dict `{key: [values] | "lin:A:B:N" | "log:A:B:N" | "v1,v2"}`
/// or a list of such strings.
pub(crate) fn axis_strings(axes: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
    let bad = |k: &str, m: String| errors::scenario_key(k, format!("at `{k}`: {m}"));
    if let Ok(d) = axes.cast::<PyDict>() {
        let mut out = Vec::new();
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            if v.is_instance_of::<PyString>() {
                out.push(format!("{key}={}", v.extract::<String>()?));
                continue;
            }
            let items: Vec<Bound<PyAny>> = match v.try_iter() {
                Ok(it) => it.collect::<PyResult<_>>()?,
                Err(_) => vec![v.clone()],
            };
            let vals = items
                .iter()
                .map(|x| py_to_toml(x, &key, &bad).map(|t| t.to_string()))
                .collect::<PyResult<Vec<_>>>()?;
            if vals.is_empty() {
                return Err(errors::value(format!("sweep axis `{key}` has no values")));
            }
            out.push(format!("{key}={}", vals.join(",")));
        }
        return Ok(out);
    }
    if axes.is_instance_of::<PyString>() {
        return Ok(vec![axes.extract()?]);
    }
    axes.try_iter()?
        .map(|s| {
            s?.extract::<String>().map_err(|_| {
                errors::value("axes: a dict {key: values} or a list of \"KEY=V1,V2,...\" strings")
            })
        })
        .collect()
}

/// The scenario's own overrides and the single-valued keys of `axes` (fixed for every
/// variant), and the swept axes (two or more values); at least one must be swept.
pub(crate) fn fixed_and_axes(
    scenario: &PyScenario,
    axes: &Bound<'_, PyAny>,
) -> PyResult<(Vec<String>, Vec<Axis>)> {
    let mut fixed = scenario.set_list();
    let mut parsed: Vec<Axis> = Vec::new();
    for raw in axis_strings(axes)? {
        let a = sweep::parse_axis(&raw).map_err(|e| {
            errors::value(format!(
                "{}\nhelp: e.g. {{\"striker.velocity\": [0.01, 0.1, 1]}} or {{\"chain.gap\": \"lin:0:1e-3:5\"}}",
                e.replace("--set ", "")
            ))
        })?;
        if a.values.len() == 1 {
            fixed.push(format!("{}={}", a.key, a.values[0]));
        } else {
            parsed.push(a);
        }
    }
    if parsed.is_empty() {
        return Err(errors::value(
            "no swept key: give at least one key with two or more values, e.g. {\"striker.velocity\": [0.1, 1]}",
        ));
    }
    Ok((fixed, parsed))
}

fn run_variant(
    name: &str,
    text: &str,
    all: &[String],
    opts: &Options,
    cancel: &AtomicBool,
    keep_resolved: bool,
) -> Result<(Option<ChainOut>, Option<serde_json::Value>), String> {
    let loaded = scenario::load_str(name, text, all).map_err(|e| e.to_string())?;
    let go = &mut |_: u64, _: u64| !cancel.load(Ordering::Relaxed);
    match Plan::new(&loaded, opts).map_err(|e| e.to_string())? {
        Plan::Chain(plan) => {
            let o = chain::simulate(&plan, go).map_err(|e| e.to_string())?;
            let s = chain::summary::build(&o);
            let resolved = if keep_resolved {
                chain::outputs::resolved_scenario(&o)
            } else {
                String::new()
            };
            Ok((Some((s, o.arrivals.arrival_s.clone(), resolved)), None))
        }
        Plan::Packing2(plan) => {
            let o = packing::simulate(&plan, &mut [], go).map_err(|e| e.to_string())?;
            let s = packing::summary::build(&o);
            Ok((None, serde_json::to_value(&s).ok()))
        }
        Plan::Packing3(plan) => {
            let o = packing::simulate(&plan, &mut [], go).map_err(|e| e.to_string())?;
            let s = packing::summary::build(&o);
            Ok((None, serde_json::to_value(&s).ok()))
        }
    }
}

/// The value of `key` in a variant's sets, as a Python object (a number when it is one).
pub(crate) fn set_value<'py>(py: Python<'py>, raw: &str) -> PyResult<Bound<'py, PyAny>> {
    let v = grainwave_sim::scenario::overrides::parse_value(raw);
    crate::convert::toml_to_py(py, &v)
}

/// sweep_rows(scenario, axes, progress=None, threads=None, force=False, out=None,
/// overwrite=False, scale="log") -> list[dict]
///
/// Runs the grid; use `grainwave.sweep`, which wraps the rows in a `SweepResult`.
#[pyfunction]
#[pyo3(signature = (scenario, axes, progress = None, threads = None, force = false, out = None, overwrite = false, scale = "log"))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_rows<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    axes: &Bound<'py, PyAny>,
    progress: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
    force: bool,
    out: Option<&Bound<'py, PyAny>>,
    overwrite: bool,
    scale: &str,
) -> PyResult<Bound<'py, PyList>> {
    let scale = match scale {
        "log" => Scale::Log,
        "linear" => Scale::Linear,
        s => return Err(errors::value(format!("scale `{s}`: use \"log\" or \"linear\""))),
    };
    let out: Option<PathBuf> = match out {
        Some(o) if !o.is_none() => Some(PathBuf::from(
            py.import("os")?
                .call_method1("fspath", (o,))?
                .extract::<String>()?,
        )),
        _ => None,
    };
    if let Some(o) = &out
        && o.exists()
        && !overwrite
    {
        return Err(errors::io(grainwave_io::IoError::Exists { path: o.clone() }));
    }
    let (fixed, parsed) = fixed_and_axes(scenario, axes)?;
    let (name, text) = scenario.source();
    let (name, text) = (name.to_string(), text.to_string());
    let base = guard(|| scenario::load_str(&name, &text, &fixed).map_err(errors::scenario))?;
    if out.is_some() && base.scenario.simulation.dimension != 1 {
        return Err(errors::value(
            "out= writes the folder of `grainwave sweep`, which is for 1-D chains; 2-D/3-D sweeps return their summaries only",
        ));
    }
    let variants = sweep::grid(&parsed);
    let total = variants.len();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("cannot start threads: {e}")))?;
    let mut rep = Reporter::new(py, progress, total as u64, "variants")?;
    let cancel = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let opts = Options { force };
    let keep = out.is_some();
    let results: Vec<Variant> = py.detach(|| {
        std::thread::scope(|s| {
            let worker = s.spawn(|| {
                pool.install(|| {
                    variants
                        .par_iter()
                        .enumerate()
                        .map(|(index, sets)| {
                            let all: Vec<String> = fixed.iter().chain(sets.iter()).cloned().collect();
                            let r = if cancel.load(Ordering::Relaxed) {
                                Err("interrupted".to_string())
                            } else {
                                catch(|| {
                                    grainwave_dem::team::one_thread(|| {
                                        run_variant(&name, &text, &all, &opts, &cancel, keep)
                                    })
                                })
                                .unwrap_or_else(|p| Err(format!("internal error in grainwave: {p}")))
                            };
                            done.fetch_add(1, Ordering::Relaxed);
                            let (chain, packing, error) = match r {
                                Ok((c, p)) => (c, p, None),
                                Err(e) => (None, None, Some(e)),
                            };
                            Variant {
                                index,
                                sets: sets.clone(),
                                error,
                                chain,
                                packing,
                            }
                        })
                        .collect::<Vec<_>>()
                })
            });
            while !worker.is_finished() {
                std::thread::sleep(std::time::Duration::from_millis(40));
                if !rep.tick(done.load(Ordering::Relaxed) as u64, total as u64) {
                    cancel.store(true, Ordering::Relaxed);
                }
            }
            rep.tick(done.load(Ordering::Relaxed) as u64, total as u64);
            worker.join().unwrap_or_default()
        })
    });
    rep.finish();
    if let Some(e) = rep.error.take() {
        return Err(e);
    }
    if results.len() != total {
        return Err(errors::panicked("a sweep worker thread failed".into()));
    }
    // the folder of `grainwave sweep`
    let mut written = None;
    if let Some(target) = &out {
        let rows: Vec<Row> = results
            .iter()
            .map(|v| {
                let (status, error) = status_and_error(v);
                Row {
                    index: v.index,
                    sets: v.sets.clone(),
                    status,
                    error,
                    summary: v.summary_json(),
                    arrivals: v.chain.as_ref().map(|c| c.1.clone()).unwrap_or_default(),
                }
            })
            .collect();
        let d = OutDir::create(target, overwrite).map_err(errors::io)?;
        let r = py.detach(|| {
            catch(|| -> Result<(), String> {
                for v in &results {
                    if let Some((s, _, resolved)) = &v.chain {
                        let dir = d.path().join("runs").join(format!("{:04}", v.index));
                        std::fs::create_dir_all(&dir)
                            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
                        grainwave_io::json::write_pretty(&dir.join("summary.json"), s)
                            .map_err(|e| e.to_string())?;
                        grainwave_io::atomic::write(&dir.join("scenario.resolved.toml"), resolved.as_bytes())
                            .map_err(|e| e.to_string())?;
                    }
                }
                sweep::write(
                    &rows,
                    &parsed,
                    &sweep::SpeedPlot {
                        scale,
                        against: None,
                        reference_slopes: Vec::new(),
                        fit_min: None,
                    },
                    d.path(),
                )
                .map_err(|e| e.to_string())?;
                Ok(())
            })
        });
        match r {
            Ok(Ok(())) => written = Some(d.commit().map_err(errors::io)?.display().to_string()),
            Ok(Err(e)) | Err(e) => {
                let _ = d.fail(&format!("writing the sweep failed: {e}"));
                return Err(pyo3::exceptions::PyOSError::new_err(format!(
                    "writing the sweep failed: {e}"
                )));
            }
        }
    }
    let list = PyList::empty(py);
    for v in &results {
        let d = PyDict::new(py);
        d.set_item("index", v.index)?;
        let sets = PyDict::new(py);
        for s in &v.sets {
            if let Some((k, val)) = s.split_once('=') {
                sets.set_item(k, set_value(py, val)?)?;
            }
        }
        d.set_item("sets", sets)?;
        let (status, error) = status_and_error(v);
        d.set_item("status", status)?;
        d.set_item("error", error)?;
        match (&v.chain, &v.packing) {
            (Some((s, arr, _)), _) => {
                d.set_item("summary", to_py(py, s)?)?;
                d.set_item("arrival_s", arr1_opt(py, arr))?;
            }
            (None, Some(p)) => {
                d.set_item("summary", crate::convert::json_to_py(py, p)?)?;
                d.set_item("arrival_s", py.None())?;
            }
            _ => {
                d.set_item("summary", py.None())?;
                d.set_item("arrival_s", py.None())?;
            }
        }
        d.set_item("out", written.clone())?;
        list.append(d)?;
    }
    Ok(list)
}
