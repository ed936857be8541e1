//! `grainwave.Scenario`: a scenario from a TOML file, TOML text or a dict, with `--set`-style
//! overrides, validated on every change, and its runs.
use crate::convert::{self, py_to_toml, toml_to_py};
use crate::errors::{self, guard};
use crate::run::PyRun;
use grainwave_sim::chain::Options;
use grainwave_sim::packing;
use grainwave_sim::run::Plan;
use grainwave_sim::scenario::{self, Loaded};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::path::PathBuf;

/// A grainwave scenario (the TOML file `grainwave run` takes), with overrides.
///
/// Build it with `Scenario(path)`, `Scenario.load(path)`, `Scenario.from_dict(d)` or
/// `Scenario.from_toml(text)`; change keys with `set(key, value)` (the `--set KEY=VALUE` of
/// the command line); run it with `run()`. Every key, its unit and default is listed in
/// `docs/scenario.md`. Invalid keys or values raise `grainwave.ScenarioError` naming the key.
#[pyclass(module = "grainwave", name = "Scenario", frozen)]
pub struct PyScenario {
    /// file name used in messages (the path, `<dict>` or `<string>`)
    name: String,
    /// the TOML text
    text: String,
    /// the `KEY=VALUE` overrides, in order
    sets: std::sync::Mutex<(Vec<String>, Loaded)>,
}

impl PyScenario {
    fn build(name: String, text: String, sets: Vec<String>) -> PyResult<Self> {
        let loaded = scenario::load_str(&name, &text, &sets).map_err(errors::scenario)?;
        Ok(PyScenario {
            name,
            text,
            sets: std::sync::Mutex::new((sets, loaded)),
        })
    }

    /// The scenario as loaded now.
    pub fn loaded(&self) -> Loaded {
        self.state().1.clone()
    }

    /// The overrides now.
    pub fn set_list(&self) -> Vec<String> {
        self.state().0.clone()
    }

    /// The file name and text.
    pub fn source(&self) -> (&str, &str) {
        (&self.name, &self.text)
    }

    fn state(&self) -> std::sync::MutexGuard<'_, (Vec<String>, Loaded)> {
        // a panic while holding the lock cannot leave the pair inconsistent (it is replaced
        // whole), so a poisoned lock is still usable
        self.sets.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// `KEY=VALUE` from a Python value (rendered as TOML).
pub fn set_string(key: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    let key = key.trim();
    if key.is_empty() || key.split('.').any(|s| s.trim().is_empty()) {
        return Err(errors::scenario_key(
            key,
            format!("`{key}` is not a dotted key path like striker.velocity"),
        ));
    }
    let v = py_to_toml(value, key, &|k, m| {
        errors::scenario_key(k, format!("at `{k}`: {m}"))
    })?;
    Ok(format!("{key}={v}"))
}

/// Overrides from `None`, a dict `{key: value}` or a list of `"KEY=VALUE"` strings.
pub fn sets_from(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let Some(obj) = obj else { return Ok(vec![]) };
    if obj.is_none() {
        return Ok(vec![]);
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return d
            .iter()
            .map(|(k, v)| set_string(&k.extract::<String>()?, &v))
            .collect();
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(vec![obj.extract()?]);
    }
    obj.try_iter()?
        .map(|s| {
            s?.extract::<String>().map_err(|_| {
                errors::value("`set` takes a dict {key: value} or a list of \"KEY=VALUE\" strings")
            })
        })
        .collect()
}

fn path_of(obj: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    let py = obj.py();
    let s: String = py.import("os")?.call_method1("fspath", (obj,))?.extract()?;
    Ok(PathBuf::from(s))
}

#[pymethods]
impl PyScenario {
    /// Scenario(source, set=None)
    ///
    /// `source`: a path to a TOML file (str or os.PathLike) or a dict of keys (nested, or
    /// dotted like `{"striker.velocity": 0.1}`). `set`: overrides, a dict `{key: value}` or a
    /// list of `"KEY=VALUE"` strings, applied in order.
    #[new]
    #[pyo3(signature = (source, set = None))]
    fn new(source: &Bound<'_, PyAny>, set: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        if let Ok(d) = source.cast::<PyDict>() {
            return Self::from_dict(d, None, set);
        }
        Self::load(source, set)
    }

    /// Scenario.load(path, set=None): reads a TOML scenario file. Relative file names inside
    /// it are taken relative to its folder.
    #[staticmethod]
    #[pyo3(signature = (path, set = None))]
    fn load(path: &Bound<'_, PyAny>, set: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let p = path_of(path)?;
        let sets = sets_from(set)?;
        guard(|| {
            if !p.exists() {
                return Err(errors::not_found(&p, "scenario file"));
            }
            if p.is_dir() {
                return Err(errors::value(format!(
                    "`{}` is a folder: give a scenario file such as examples/thesis/hertz_chain.toml",
                    p.display()
                )));
            }
            let text =
                std::fs::read_to_string(&p).map_err(|e| errors::io(grainwave_io::IoError::read(&p, e)))?;
            Self::build(p.display().to_string(), text, sets)
        })
    }

    /// Scenario.from_toml(text, name="<string>", set=None): a scenario from TOML text.
    #[staticmethod]
    #[pyo3(signature = (text, name = None, set = None))]
    fn from_toml(text: String, name: Option<String>, set: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let sets = sets_from(set)?;
        guard(|| Self::build(name.unwrap_or_else(|| "<string>".into()), text, sets))
    }

    /// Scenario.from_dict(d, name="<dict>", set=None): a scenario from a dict shaped like the
    /// TOML file (`{"chain": {"count": 100}, "striker": {"velocity": 1.0}}`; dotted keys
    /// such as `"chain.count"` are expanded).
    #[staticmethod]
    #[pyo3(signature = (d, name = None, set = None))]
    fn from_dict(
        d: &Bound<'_, PyDict>,
        name: Option<String>,
        set: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let table = convert::dict_to_table(d, "", &|k, m| {
            errors::scenario_key(k, if k.is_empty() { m } else { format!("at `{k}`: {m}") })
        })?;
        let text = toml::to_string(&table).map_err(|e| errors::value(format!("cannot write TOML: {e}")))?;
        let sets = sets_from(set)?;
        guard(|| Self::build(name.unwrap_or_else(|| "<dict>".into()), text, sets))
    }

    /// set(key, value) -> Scenario
    ///
    /// Overrides one key, like `grainwave run --set key=value`; `value` may be a number,
    /// string, bool, list or dict. The scenario is validated at once: a bad key or value
    /// raises `grainwave.ScenarioError` and leaves the scenario unchanged. Returns the
    /// scenario, so calls chain: `sc.set("striker.velocity", 0.1).set("chain.count", 50)`.
    fn set<'py>(slf: Bound<'py, Self>, key: &str, value: &Bound<'py, PyAny>) -> PyResult<Bound<'py, Self>> {
        let s = set_string(key, value)?;
        let me = slf.get();
        guard(|| {
            let mut st = me.state();
            let mut sets = st.0.clone();
            sets.push(s);
            let loaded = scenario::load_str(&me.name, &me.text, &sets).map_err(errors::scenario)?;
            *st = (sets, loaded);
            Ok(())
        })?;
        Ok(slf)
    }

    /// update(mapping) -> Scenario
    ///
    /// Overrides several keys at once (`{"chain.count": 40, "measure.window": [10, 30]}`),
    /// validated together, so keys that depend on each other can change in one step. A bad
    /// key or value raises `grainwave.ScenarioError` and leaves the scenario unchanged.
    fn update<'py>(slf: Bound<'py, Self>, mapping: &Bound<'py, PyAny>) -> PyResult<Bound<'py, Self>> {
        let new = sets_from(Some(mapping))?;
        let me = slf.get();
        guard(|| {
            let mut st = me.state();
            let mut sets = st.0.clone();
            sets.extend(new);
            let loaded = scenario::load_str(&me.name, &me.text, &sets).map_err(errors::scenario)?;
            *st = (sets, loaded);
            Ok(())
        })?;
        Ok(slf)
    }

    /// copy() -> Scenario: an independent copy (same file, text and overrides).
    fn copy(&self) -> PyResult<Self> {
        Self::build(self.name.clone(), self.text.clone(), self.set_list())
    }

    /// The overrides applied, as `"KEY=VALUE"` strings.
    #[getter]
    fn sets(&self) -> Vec<String> {
        self.set_list()
    }

    /// The file name (or `<dict>`, `<string>`).
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// The original TOML text (before overrides).
    #[getter]
    fn text(&self) -> String {
        self.text.clone()
    }

    /// 1 (chain), 2 or 3.
    #[getter]
    fn dimension(&self) -> u8 {
        self.state().1.scenario.simulation.dimension
    }

    /// Notes from loading (e.g. an override that replaced [striker] by [piston]).
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.state().1.notes.clone()
    }

    /// to_toml() -> str: the resolved scenario, every default written out.
    fn to_toml(&self) -> String {
        self.state().1.scenario.to_toml()
    }

    /// to_dict() -> dict: the resolved scenario (every default filled in) as nested dicts.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.to_toml();
        let t: toml::Table = text
            .parse()
            .map_err(|e| errors::value(format!("cannot read back the resolved scenario: {e}")))?;
        toml_to_py(py, &toml::Value::Table(t))
    }

    /// sc["striker.velocity"]: a value of the resolved scenario by dotted key.
    fn __getitem__<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let t: toml::Table = self
            .to_toml()
            .parse()
            .map_err(|e| errors::value(format!("cannot read back the resolved scenario: {e}")))?;
        let mut cur = toml::Value::Table(t);
        for seg in key.split('.') {
            let next = match &cur {
                toml::Value::Table(t) => t.get(seg).cloned(),
                toml::Value::Array(a) => seg.parse::<usize>().ok().and_then(|i| a.get(i).cloned()),
                _ => None,
            };
            match next {
                Some(v) => cur = v,
                None => {
                    return Err(pyo3::exceptions::PyKeyError::new_err(format!(
                        "`{key}` is not set in this scenario (keys: docs/scenario.md)"
                    )));
                }
            }
        }
        toml_to_py(py, &cur)
    }

    /// plan(force=False) -> dict: what `run()` would do (time step, steps, duration,
    /// sampling, measurement window, warnings) without running. 1-D chains and 2-D/3-D
    /// packings.
    #[pyo3(signature = (force = false))]
    fn plan<'py>(&self, py: Python<'py>, force: bool) -> PyResult<Bound<'py, PyDict>> {
        let loaded = self.loaded();
        let opts = Options { force };
        let d = PyDict::new(py);
        guard(|| {
            match Plan::new(&loaded, &opts).map_err(errors::run)? {
                Plan::Chain(p) => {
                    d.set_item("dimension", 1)?;
                    d.set_item("timestep_s", p.dt_s)?;
                    d.set_item("timestep_auto", p.dt_auto)?;
                    d.set_item("duration_s", p.duration_s)?;
                    d.set_item("steps", p.steps)?;
                    d.set_item("sample_every", p.sample_every)?;
                    d.set_item("window", (p.window.0, p.window.1))?;
                    d.set_item("contact_time_s", p.timescales.contact_time())?;
                    d.set_item("particles", p.spec.count())?;
                    d.set_item("warnings", PyList::new(py, &p.warnings)?)?;
                }
                Plan::Packing2(p) => packing_plan::<2>(py, &p, &d)?,
                Plan::Packing3(p) => packing_plan::<3>(py, &p, &d)?,
            }
            Ok(())
        })?;
        Ok(d)
    }

    /// run(progress=None, out=None, overwrite=False, force=False, serve=None) -> Run
    ///
    /// Simulates the scenario, releasing the GIL. `progress`: None (a bar in a terminal,
    /// quiet in notebooks), True, False, or a callable `f(step, steps)` that may return
    /// False to stop. Ctrl-C raises KeyboardInterrupt within a fraction of a second and
    /// writes nothing. `out`: also write the run folder of `grainwave run` there (it
    /// appears whole; an unstable run writes `failure.txt` instead of a summary);
    /// `overwrite` replaces an existing folder. `force`: run even when the time step is
    /// larger than a fifth of the contact time. `serve`: a loopback `"HOST:PORT"`
    /// (`"127.0.0.1:8051"`, port 0 for a free one) on which a 2-D/3-D run serves its live
    /// page while it runs (as `grainwave run --serve`; the address is printed to stderr and
    /// the server stops with the run).
    #[pyo3(signature = (progress = None, out = None, overwrite = false, force = false, serve = None))]
    fn run(
        &self,
        py: Python<'_>,
        progress: Option<&Bound<'_, PyAny>>,
        out: Option<&Bound<'_, PyAny>>,
        overwrite: bool,
        force: bool,
        serve: Option<String>,
    ) -> PyResult<PyRun> {
        let out = out.map(path_of).transpose()?;
        if let Some(o) = &out
            && o.exists()
            && !overwrite
        {
            return Err(errors::io(grainwave_io::IoError::Exists { path: o.clone() }));
        }
        let loaded = self.loaded();
        let run = crate::run::Execute {
            progress,
            out,
            overwrite,
            serve,
        };
        crate::run::execute(py, loaded, Options { force }, run)
    }

    fn __repr__(&self) -> String {
        let st = self.state();
        let s = &st.1.scenario;
        let sets = if st.0.is_empty() {
            String::new()
        } else {
            format!(", set={:?}", st.0)
        };
        format!(
            "Scenario({:?}, dimension={}{sets})",
            self.name, s.simulation.dimension
        )
    }
}

fn packing_plan<const D: usize>(py: Python<'_>, p: &packing::Plan<D>, d: &Bound<'_, PyDict>) -> PyResult<()> {
    d.set_item("dimension", D)?;
    d.set_item("timestep_s", p.dt_s)?;
    d.set_item("timestep_auto", p.dt_auto)?;
    d.set_item("duration_s", p.duration_s)?;
    d.set_item("steps", p.steps)?;
    d.set_item("sample_every", p.sample_every)?;
    d.set_item("characteristic_speed_m_per_s", p.characteristic_speed_m_per_s)?;
    d.set_item("source", &p.source)?;
    d.set_item("warnings", PyList::new(py, &p.warnings)?)?;
    Ok(())
}
