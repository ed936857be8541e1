//! `grainwave.Run`: a finished simulation, its summary and its records as NumPy arrays.
use crate::convert::{arr1, arr1_opt, arr2, to_py};
use crate::errors::{self, catch, guard, panicked};
use crate::progress::Reporter;
use grainwave_dem::System;
use grainwave_dem::measure::{Body, WallSeries};
use grainwave_io::outdir::OutDir;
use grainwave_sim::RunError;
use grainwave_sim::chain::{self, Options, summary::Summary};
use grainwave_sim::packing::{self, summary::PackingSummary};
use grainwave_sim::run::Plan;
use grainwave_sim::scenario::Loaded;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;

/// What a run produced, by dimension.
pub enum Kind {
    /// a 1-D chain
    Chain(Box<chain::Outcome>, Box<Summary>),
    /// a 2-D packing
    P2(Box<packing::Outcome<2>>, Box<PackingSummary>),
    /// a 3-D packing
    P3(Box<packing::Outcome<3>>, Box<PackingSummary>),
}

/// A finished run: `summary` (the `summary.json` of `grainwave run`, as a dict), the time
/// series, arrivals, contacts, wall forces and energies as NumPy arrays, and `write()` for
/// the run folder. Units are SI and in the names (`_s`, `_m`, `_n`, `_j`, `_m_per_s`).
/// Missing values (a bead the wave never reached) are NaN.
#[pyclass(module = "grainwave", name = "Run", frozen)]
pub struct PyRun {
    kind: Kind,
    path: Option<PathBuf>,
}

/// How [`execute`] runs: the progress callback, the run folder, the live page.
pub struct Execute<'a, 'py> {
    /// None, a bool or a callable `f(step, steps)`
    pub progress: Option<&'a Bound<'py, PyAny>>,
    /// the run folder to write
    pub out: Option<PathBuf>,
    /// replace it
    pub overwrite: bool,
    /// a loopback HOST:PORT for the live page (2-D/3-D)
    pub serve: Option<String>,
}

/// Runs `loaded` (any dimension) with a reporter, without the GIL; writes `out` if given.
pub fn execute(py: Python<'_>, loaded: Loaded, opts: Options, run: Execute<'_, '_>) -> PyResult<PyRun> {
    let Execute {
        progress,
        out,
        overwrite,
        serve,
    } = run;
    if serve.is_some() && loaded.scenario.simulation.dimension == 1 {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "serve= shows a 2-D/3-D run live; a chain (simulation.dimension = 1) runs in seconds",
        ));
    }
    let dash = match &serve {
        None => None,
        Some(text) => {
            let addr = grainwave_dashboard::parse_address(text, false)
                .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
            let d = grainwave_dashboard::Dashboard::start(addr, grainwave_dashboard::Page::Run)
                .map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))?;
            eprintln!("dashboard: {}", d.url());
            Some(d)
        }
    };
    let plan = guard(|| Plan::new(&loaded, &opts).map_err(errors::run))?;
    match plan {
        Plan::Chain(plan) => execute_chain(py, &loaded, *plan, progress, out, overwrite),
        Plan::Packing2(plan) => {
            execute_packing::<2>(py, &loaded, *plan, progress, (out, overwrite), dash, |o, s| {
                Kind::P2(Box::new(o), Box::new(s))
            })
        }
        Plan::Packing3(plan) => {
            execute_packing::<3>(py, &loaded, *plan, progress, (out, overwrite), dash, |o, s| {
                Kind::P3(Box::new(o), Box::new(s))
            })
        }
    }
}

/// Hands a run's live events to the dashboard's hub.
struct HubSink(std::sync::Arc<grainwave_dashboard::Hub>);

impl packing::live::LiveSink for HubSink {
    fn append(&mut self, kind: &str, data: serde_json::Value) {
        self.0.append(kind, &data);
    }
    fn set(&mut self, kind: &str, data: serde_json::Value) {
        self.0.set(kind, &data);
    }
}

/// The end of a run that failed or was stopped: the stored Python exception (Ctrl-C, a
/// callback's) wins; a stopped run leaves no folder, a failed one writes `failure.txt`.
fn failed(e: RunError, rep: &mut Reporter, outdir: Option<OutDir>, name: &str) -> PyErr {
    if let Some(pyerr) = rep.error.take() {
        if let Some(d) = outdir {
            let _ = std::fs::remove_dir_all(d.path());
        }
        return pyerr;
    }
    if let Some(d) = outdir {
        use miette::Diagnostic;
        let help = e.help().map(|h| format!("\nhelp: {h}")).unwrap_or_default();
        let _ = d.fail(&format!("grainwave run {name} (from Python) failed:\n{e}{help}"));
    }
    errors::run(e)
}

fn execute_chain(
    py: Python<'_>,
    loaded: &Loaded,
    plan: chain::Plan,
    progress: Option<&Bound<'_, PyAny>>,
    out: Option<PathBuf>,
    overwrite: bool,
) -> PyResult<PyRun> {
    let mut rep = Reporter::new(py, progress, plan.steps, "steps")?;
    let outdir = out
        .as_ref()
        .map(|p| OutDir::create(p, overwrite))
        .transpose()
        .map_err(errors::io)?;
    let result = py.detach(|| catch(|| chain::simulate(&plan, &mut |s, n| rep.tick(s, n))));
    rep.finish();
    let outcome = match result {
        Err(p) => return Err(panicked(p)),
        Ok(Err(e)) => return Err(failed(e, &mut rep, outdir, &loaded.name)),
        Ok(Ok(o)) => o,
    };
    let summary = chain::summary::build(&outcome);
    let path = match outdir {
        None => None,
        Some(d) => Some(py.detach(|| write_folder(d, |dir| chain::outputs::write(&outcome, &summary, dir)))?),
    };
    Ok(PyRun {
        kind: Kind::Chain(Box::new(outcome), Box::new(summary)),
        path,
    })
}

fn execute_packing<const D: usize>(
    py: Python<'_>,
    loaded: &Loaded,
    plan: packing::Plan<D>,
    progress: Option<&Bound<'_, PyAny>>,
    (out, overwrite): (Option<PathBuf>, bool),
    dash: Option<grainwave_dashboard::Dashboard>,
    wrap: impl FnOnce(packing::Outcome<D>, PackingSummary) -> Kind,
) -> PyResult<PyRun> {
    let mut rep = Reporter::new(py, progress, plan.steps, "steps")?;
    let outdir = out
        .as_ref()
        .map(|p| OutDir::create(p, overwrite))
        .transpose()
        .map_err(errors::io)?;
    // the experiment of `grainwave run`: sensors, front slabs, ParaView frames, force
    // network and every output file (streamed into the staging folder of `outdir`)
    let dir = outdir.as_ref().map(|d| d.path().to_path_buf());
    let mut sink = dash.as_ref().map(|d| HubSink(d.hub()));
    let result = py.detach(|| {
        catch(|| {
            packing::experiment::run_live::<D>(
                loaded,
                &plan,
                dir.as_deref(),
                &packing::experiment::Control::default(),
                sink.as_mut().map(|s| s as &mut dyn packing::live::LiveSink),
                &mut |s, n| rep.tick(s, n),
            )
        })
    });
    rep.finish();
    let tell = |done: Result<(&PackingSummary, Option<&std::path::Path>), String>| {
        if let Some(d) = &dash {
            let (ev, files) = packing::live::done_event(done);
            for (name, path) in files {
                d.allow_download(&name, path);
            }
            d.hub().set("done", &ev);
        }
    };
    let (outcome, summary) = match result {
        Err(p) => {
            if let Some(d) = outdir {
                let _ = d.fail(&format!(
                    "grainwave run {} (from Python) panicked: {p}",
                    loaded.name
                ));
            }
            tell(Err(format!("panicked: {p}")));
            return Err(panicked(p));
        }
        Ok(Err(e)) => {
            tell(Err(e.to_string()));
            return Err(failed(e, &mut rep, outdir, &loaded.name));
        }
        Ok(Ok(r)) => r,
    };
    let path = match outdir {
        None => None,
        Some(d) => Some(d.commit().map_err(errors::io)?),
    };
    tell(Ok((&summary, path.as_deref())));
    // the pages are told `end` and keep what they show
    drop(dash);
    Ok(PyRun {
        kind: wrap(outcome, summary),
        path,
    })
}

/// Writes a run folder through `OutDir`: whole or, on failure, with `failure.txt`.
fn write_folder(
    d: OutDir,
    write: impl FnOnce(&std::path::Path) -> Result<Vec<PathBuf>, RunError>,
) -> PyResult<PathBuf> {
    match catch(|| write(d.path())) {
        Ok(Ok(_)) => d.commit().map_err(errors::io),
        Ok(Err(e)) => {
            let _ = d.fail(&format!("writing the outputs failed: {e}"));
            Err(errors::run(e))
        }
        Err(p) => {
            let _ = d.fail(&format!("writing the outputs failed: {p}"));
            Err(panicked(p))
        }
    }
}

fn walls_dict<'py>(py: Python<'py>, w: &WallSeries, names: Vec<String>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let nt = w.time_s.len();
    let nw = w.normal_force_n.len();
    d.set_item("t_s", arr1(py, w.time_s.clone()))?;
    d.set_item("names", PyList::new(py, names)?)?;
    let flat = |v: &Vec<Vec<f64>>| -> Vec<f64> {
        (0..nt)
            .flat_map(|k| (0..nw).map(move |j| (k, j)))
            .map(|(k, j)| v[j].get(k).copied().unwrap_or(f64::NAN))
            .collect()
    };
    d.set_item("force_n", arr2(py, nt, nw, flat(&w.normal_force_n))?)?;
    d.set_item("displacement_m", arr2(py, nt, nw, flat(&w.displacement_m))?)?;
    Ok(d)
}

fn state_dict<'py, const D: usize>(py: Python<'py>, sys: &System<D>) -> PyResult<Bound<'py, PyDict>> {
    let p = &sys.particles;
    let n = p.radius.len();
    let inter =
        |a: &[Vec<f64>; D]| -> Vec<f64> { (0..n).flat_map(|i| (0..D).map(move |k| a[k][i])).collect() };
    let d = PyDict::new(py);
    d.set_item("t_s", sys.time)?;
    d.set_item("position_m", arr2(py, n, D, inter(&p.pos))?)?;
    d.set_item("velocity_m_per_s", arr2(py, n, D, inter(&p.vel))?)?;
    d.set_item("force_n", arr2(py, n, D, inter(&p.force))?)?;
    d.set_item("radius_m", arr1(py, p.radius.clone()))?;
    d.set_item("mass_kg", arr1(py, p.mass.clone()))?;
    d.set_item("species", p.species.clone().into_pyarray(py))?;
    d.set_item("id", p.tag.clone().into_pyarray(py))?;
    if let Some(r) = &p.rot {
        let comps = grainwave_dem::particles::Rotation::components(D);
        let w: Vec<f64> = (0..n)
            .flat_map(|i| comps.iter().map(move |&k| r.omega[k][i]))
            .collect();
        d.set_item("angular_velocity_rad_per_s", arr2(py, n, comps.len(), w)?)?;
    }
    Ok(d)
}

impl PyRun {
    fn chain(&self, what: &str) -> PyResult<(&chain::Outcome, &Summary)> {
        match &self.kind {
            Kind::Chain(o, s) => Ok((o, s)),
            _ => Err(errors::value(format!(
                "`{what}` is measured for 1-D chains; this run is {}-D (see `summary`, `energy`, `walls`, `state`)",
                self.dim()
            ))),
        }
    }

    fn dim(&self) -> usize {
        match &self.kind {
            Kind::Chain(..) => 1,
            Kind::P2(..) => 2,
            Kind::P3(..) => 3,
        }
    }
}

#[pymethods]
impl PyRun {
    /// The run's summary (the `summary.json` of `grainwave run`) as a dict.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match &self.kind {
            Kind::Chain(_, s) => to_py(py, s.as_ref()),
            Kind::P2(_, s) | Kind::P3(_, s) => to_py(py, s.as_ref()),
        }
    }

    /// 1, 2 or 3.
    #[getter]
    fn dimension(&self) -> usize {
        self.dim()
    }

    /// The run folder written by `run(out=...)` or `write()`, else None.
    #[getter]
    fn path(&self) -> Option<String> {
        self.path.as_ref().map(|p| p.display().to_string())
    }

    /// 2-D/3-D runs with `run(out=...)`: the sensor records written (`[[sensors]]`), as
    /// paths in the run folder (`records/record_<rate>Hz.npz`, and `.csv` unless
    /// `record.csv = false`); load them with `grainwave.signal.read_record`. Empty for
    /// chains, runs without sensors, and runs without `out`.
    #[getter]
    fn records(&self) -> Vec<String> {
        let (Some(dir), Kind::P2(_, s) | Kind::P3(_, s)) = (&self.path, &self.kind) else {
            return Vec::new();
        };
        s.records
            .iter()
            .map(|r| dir.join(r).display().to_string())
            .collect()
    }

    /// Chains: the sampled time series, with the keys of `timeseries.npz`: `t_s` (frames,),
    /// `x_m`, `v_m_per_s`, `f_n` (frames × beads: position [m], velocity [m/s], force on
    /// each bead [N]), `x0_m`, `radius_m`, `mass_kg` (beads,), and the energies `energy_t_s`,
    /// `kinetic_j`, `elastic_j`, `work_in_j`, `dissipated_j`.
    #[getter]
    fn timeseries<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (o, _) = self.chain("timeseries")?;
        let (frames, n) = (o.series.frames(), o.series.n);
        let d = PyDict::new(py);
        d.set_item("t_s", arr1(py, o.series.time_s.clone()))?;
        d.set_item("x_m", arr2(py, frames, n, o.series.pos.clone())?)?;
        d.set_item("v_m_per_s", arr2(py, frames, n, o.series.vel.clone())?)?;
        d.set_item("f_n", arr2(py, frames, n, o.series.force.clone())?)?;
        d.set_item("x0_m", arr1(py, o.layout.x0.clone()))?;
        d.set_item("radius_m", arr1(py, o.plan.spec.radii.clone()))?;
        d.set_item("mass_kg", arr1(py, o.layout.masses.clone()))?;
        let e = &o.energy_series;
        d.set_item("energy_t_s", arr1(py, e.time_s.clone()))?;
        d.set_item("kinetic_j", arr1(py, e.kinetic_j.clone()))?;
        d.set_item("elastic_j", arr1(py, e.elastic_j.clone()))?;
        d.set_item("work_in_j", arr1(py, e.work_in_j.clone()))?;
        d.set_item("dissipated_j", arr1(py, e.dissipated_j.clone()))?;
        Ok(d)
    }

    /// Chains: sample times [s] (frames,).
    #[getter]
    fn t_s<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(arr1(py, self.chain("t_s")?.0.series.time_s.clone()))
    }

    /// Chains: bead positions [m] (frames × beads).
    #[getter]
    fn x_m<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (o, _) = self.chain("x_m")?;
        Ok(arr2(py, o.series.frames(), o.series.n, o.series.pos.clone())?.into_any())
    }

    /// Chains: bead velocities [m/s] (frames × beads).
    #[getter]
    fn v_m_per_s<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (o, _) = self.chain("v_m_per_s")?;
        Ok(arr2(py, o.series.frames(), o.series.n, o.series.vel.clone())?.into_any())
    }

    /// Chains: total force on each bead [N] (frames × beads).
    #[getter]
    fn f_n<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (o, _) = self.chain("f_n")?;
        Ok(arr2(py, o.series.frames(), o.series.n, o.series.force.clone())?.into_any())
    }

    /// Chains: per bead (the columns of `arrivals.csv`): `index`, `x0_m` (initial position),
    /// `arrival_s` (threshold crossing), `peak_s` (first velocity peak), `peak_velocity_m_per_s`,
    /// `peak_contact_force_n` (largest force of contact i–i+1), `max_velocity_m_per_s`,
    /// `front_s` (crossing of `measure.front_level`). NaN where there is none.
    #[getter]
    fn arrivals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (o, _) = self.chain("arrivals")?;
        let n = o.plan.spec.count();
        let forces = chain::summary::contact_peak_forces(o);
        let mut f = vec![None; n];
        for (i, v) in forces.into_iter().enumerate().take(n) {
            f[i] = v;
        }
        let a = &o.arrivals;
        let d = PyDict::new(py);
        d.set_item("index", (0..n as i64).collect::<Vec<i64>>().into_pyarray(py))?;
        d.set_item("x0_m", arr1(py, o.layout.x0.clone()))?;
        d.set_item("arrival_s", arr1_opt(py, &a.arrival_s))?;
        d.set_item("peak_s", arr1_opt(py, &a.peak_s))?;
        d.set_item("peak_velocity_m_per_s", arr1_opt(py, &a.peak_velocity))?;
        d.set_item("peak_contact_force_n", arr1_opt(py, &f))?;
        d.set_item("max_velocity_m_per_s", arr1(py, a.max_velocity.clone()))?;
        d.set_item("front_s", arr1_opt(py, &a.level_s))?;
        Ok(d)
    }

    /// Chains: every contact event (the rows of `contacts.csv`): `body_a`, `body_b` (bead
    /// index, or -1 for a wall), `wall_a`, `wall_b` (the wall's name, or ""), `touch_s`,
    /// `release_s` (NaN if still closed), `duration_s`, `max_overlap_m`, `max_force_n`,
    /// `initial` (closed at the start).
    #[getter]
    fn contacts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (o, _) = self.chain("contacts")?;
        let ev = &o.events.events;
        let idx = |b: Body| match b {
            Body::Particle(i) => i as i64,
            Body::Wall(_) => -1,
        };
        let wall = |b: Body| match b {
            Body::Wall(w) => o.system.walls.get(w).map(|w| w.name.clone()).unwrap_or_default(),
            Body::Particle(_) => String::new(),
        };
        let d = PyDict::new(py);
        d.set_item(
            "body_a",
            ev.iter().map(|e| idx(e.a)).collect::<Vec<_>>().into_pyarray(py),
        )?;
        d.set_item(
            "body_b",
            ev.iter().map(|e| idx(e.b)).collect::<Vec<_>>().into_pyarray(py),
        )?;
        d.set_item("wall_a", PyList::new(py, ev.iter().map(|e| wall(e.a)))?)?;
        d.set_item("wall_b", PyList::new(py, ev.iter().map(|e| wall(e.b)))?)?;
        d.set_item("touch_s", arr1(py, ev.iter().map(|e| e.touch_s).collect()))?;
        d.set_item(
            "release_s",
            arr1_opt(py, &ev.iter().map(|e| e.release_s).collect::<Vec<_>>()),
        )?;
        d.set_item(
            "duration_s",
            arr1_opt(py, &ev.iter().map(|e| e.duration_s()).collect::<Vec<_>>()),
        )?;
        d.set_item(
            "max_overlap_m",
            arr1(py, ev.iter().map(|e| e.max_overlap_m).collect()),
        )?;
        d.set_item(
            "max_force_n",
            arr1(py, ev.iter().map(|e| e.max_force_n).collect()),
        )?;
        d.set_item(
            "initial",
            ev.iter()
                .map(|e| e.initial)
                .collect::<Vec<bool>>()
                .into_pyarray(py),
        )?;
        Ok(d)
    }

    /// Wall records: `t_s` (samples,), `names`, `force_n` (samples × walls: the normal push
    /// of the particles [N]), `displacement_m` (samples × walls, along the outward normal).
    #[getter]
    fn walls<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let names = |walls: Vec<String>| walls;
        match &self.kind {
            Kind::Chain(o, _) => walls_dict(
                py,
                &o.walls,
                names(o.system.walls.iter().map(|w| w.name.clone()).collect()),
            ),
            Kind::P2(o, _) => walls_dict(
                py,
                &o.walls,
                o.system.walls.iter().map(|w| w.name.clone()).collect(),
            ),
            Kind::P3(o, _) => walls_dict(
                py,
                &o.walls,
                o.system.walls.iter().map(|w| w.name.clone()).collect(),
            ),
        }
    }

    /// Energies at the sample times: `t_s`, `kinetic_j`, `elastic_j`, `work_in_j` (by moving
    /// walls), `dissipated_j` (and for 2-D/3-D `gravity_j`, the particles' potential
    /// −Σ m g·r; `wall_j`, the free walls' kinetic and potential energy; `total_j`, the sum
    /// of all four; `rotational_j`, the rotational part of `kinetic_j`, ½ Σ I ω²) [J].
    #[getter]
    fn energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        match &self.kind {
            Kind::Chain(o, _) => {
                let e = &o.energy_series;
                d.set_item("t_s", arr1(py, e.time_s.clone()))?;
                d.set_item("kinetic_j", arr1(py, e.kinetic_j.clone()))?;
                d.set_item("elastic_j", arr1(py, e.elastic_j.clone()))?;
                d.set_item("work_in_j", arr1(py, e.work_in_j.clone()))?;
                d.set_item("dissipated_j", arr1(py, e.dissipated_j.clone()))?;
            }
            Kind::P2(o, _) => packing_energy(py, &o.energy_series, &d)?,
            Kind::P3(o, _) => packing_energy(py, &o.energy_series, &d)?,
        }
        Ok(d)
    }

    /// The final state: `t_s`, `position_m`, `velocity_m_per_s`, `force_n` (particles ×
    /// dimension), `radius_m`, `mass_kg`, `species`, `id` (particles,), and
    /// `angular_velocity_rad_per_s` when particles rotate.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        match &self.kind {
            Kind::Chain(o, _) => state_dict(py, &o.system),
            Kind::P2(o, _) => state_dict(py, &o.system),
            Kind::P3(o, _) => state_dict(py, &o.system),
        }
    }

    /// The resolved scenario (`scenario.resolved.toml`): rerunning it reproduces this run.
    #[getter]
    fn resolved_toml(&self) -> String {
        match &self.kind {
            Kind::Chain(o, _) => chain::outputs::resolved_scenario(o),
            Kind::P2(o, _) => packing::outputs::resolved_scenario(o.as_ref()),
            Kind::P3(o, _) => packing::outputs::resolved_scenario(o.as_ref()),
        }
    }

    /// write(out, overwrite=False) -> str
    ///
    /// Writes the run folder of `grainwave run` (summary.json, resolved scenario, CSV
    /// tables, timeseries.npz, plots) into `out`; it appears whole. 2-D/3-D runs: the
    /// ParaView frames are streamed during the run, so only `run(out=...)` writes them.
    #[pyo3(signature = (out, overwrite = false))]
    fn write(&self, py: Python<'_>, out: &Bound<'_, PyAny>, overwrite: bool) -> PyResult<String> {
        let s: String = py.import("os")?.call_method1("fspath", (out,))?.extract()?;
        let target = PathBuf::from(s);
        let d = OutDir::create(&target, overwrite).map_err(errors::io)?;
        let p = py.detach(|| {
            write_folder(d, |dir| match &self.kind {
                Kind::Chain(o, s) => chain::outputs::write(o, s, dir),
                Kind::P2(o, s) => packing::outputs::write(o, s, dir),
                Kind::P3(o, s) => packing::outputs::write(o, s, dir),
            })
        })?;
        Ok(p.display().to_string())
    }

    fn __repr__(&self) -> String {
        match &self.kind {
            Kind::Chain(_, s) => format!(
                "Run({:?}, wave speed {} m/s)",
                s.description,
                s.wave
                    .speed_m_per_s
                    .map_or("not measured".into(), |v| format!("{v:.6}"))
            ),
            Kind::P2(_, s) | Kind::P3(_, s) => format!("Run({:?}, {} steps)", s.description, s.steps),
        }
    }
}

fn packing_energy(py: Python<'_>, e: &packing::EnergySeries, d: &Bound<'_, PyDict>) -> PyResult<()> {
    d.set_item("t_s", arr1(py, e.time_s.clone()))?;
    d.set_item("kinetic_j", arr1(py, e.kinetic_j.clone()))?;
    d.set_item("rotational_j", arr1(py, e.rotational_j.clone()))?;
    d.set_item("elastic_j", arr1(py, e.elastic_j.clone()))?;
    d.set_item("gravity_j", arr1(py, e.gravity_j.clone()))?;
    d.set_item("wall_j", arr1(py, e.wall_j.clone()))?;
    d.set_item("total_j", arr1(py, e.total_j.clone()))?;
    d.set_item("work_in_j", arr1(py, e.work_in_j.clone()))?;
    d.set_item("dissipated_j", arr1(py, e.dissipated_j.clone()))?;
    Ok(())
}
