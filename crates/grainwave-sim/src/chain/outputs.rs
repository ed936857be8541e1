//! The run folder: summary, resolved scenario, per-bead and per-contact tables, wall forces,
//! time series (NumPy and, for small runs, CSV) and plots.
use super::Outcome;
use super::summary::{Summary, contact_peak_forces};
use crate::RunError;
use crate::scenario::values::AutoOr;
use grainwave_dem::measure::Body;
use grainwave_io::npz::NpzWriter;
use grainwave_io::{IoError, atomic};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Formats a number for CSV: [`grainwave_io::csv::format_f64`], the one CSV number
/// formatter; a non-finite value (and None) is an empty cell.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    grainwave_io::csv::format_f64(v)
}

fn opt(v: Option<f64>) -> String {
    v.map(num).unwrap_or_default()
}

/// The scenario with every automatic choice written out, so that it reproduces the run.
pub fn resolved_scenario(o: &Outcome) -> String {
    let mut s = o.plan.loaded.scenario.clone();
    s.simulation.timestep = AutoOr::Value(o.plan.dt_s);
    s.simulation.duration = AutoOr::Value(o.plan.duration_s);
    s.measure.window = AutoOr::Value([o.plan.window.0, o.plan.window.1]);
    let mut out = format!(
        "# Resolved scenario of {} (grainwave {}): defaults, --set overrides and automatic\n# choices written out; `grainwave run` on this file reproduces the run.\n",
        o.plan.loaded.name,
        env!("CARGO_PKG_VERSION")
    );
    for ov in &o.plan.loaded.overrides {
        out.push_str(&format!("# --set {}\n", ov.raw));
    }
    if o.plan.dt_auto {
        out.push_str("# simulation.timestep was \"auto\"\n");
    }
    out.push('\n');
    out.push_str(&s.to_toml());
    out
}

fn write_csv(path: &Path, header: &str, rows: impl Iterator<Item = String>) -> Result<(), IoError> {
    atomic::write_with(path, |w| {
        writeln!(w, "{header}")?;
        for r in rows {
            writeln!(w, "{r}")?;
        }
        Ok(())
    })
}

/// ParaView frames `vtk/frame_NNNNNN.vtp` (points with radius, velocity and force) and the
/// collection `vtk/frame.pvd`, at most `output.vtk_frames` frames evenly spaced.
fn write_vtk(o: &Outcome, dir: &Path) -> Result<PathBuf, RunError> {
    let vdir = dir.join("vtk");
    std::fs::create_dir_all(&vdir).map_err(|e| IoError::write(&vdir, e))?;
    let (frames, n) = (o.series.frames(), o.series.n);
    let want = o.plan.loaded.scenario.output.vtk_frames.clamp(1, frames);
    let mut series = grainwave_io::vtk::Series::new(&vdir, "frame");
    let radius = &o.plan.spec.radii;
    let ids: Vec<i64> = (0..n as i64).collect();
    let mut last = usize::MAX;
    for j in 0..want {
        let k = if want == 1 {
            0
        } else {
            j * (frames - 1) / (want - 1)
        };
        if k == last {
            continue;
        }
        last = k;
        let pts: Vec<[f64; 3]> = (0..n).map(|i| [o.series.pos[k * n + i], 0.0, 0.0]).collect();
        let vel: Vec<[f64; 3]> = (0..n).map(|i| [o.series.vel[k * n + i], 0.0, 0.0]).collect();
        let force: Vec<[f64; 3]> = (0..n).map(|i| [o.series.force[k * n + i], 0.0, 0.0]).collect();
        let data = grainwave_io::vtk::PolyData::new(&pts)
            .point_scalar("radius", radius)
            .point_vector("velocity", &vel)
            .point_vector("force", &force)
            .point_i64("id", &ids);
        series.frame(o.series.time_s[k], &data)?;
    }
    Ok(series.finish()?)
}

/// Writes every output into `dir` and returns the files written.
pub fn write(o: &Outcome, s: &Summary, dir: &Path) -> Result<Vec<PathBuf>, RunError> {
    let mut files = Vec::new();
    let f = |name: &str| dir.join(name);
    grainwave_io::json::write_pretty(&f("summary.json"), s)?;
    files.push(f("summary.json"));
    atomic::write(&f("scenario.resolved.toml"), resolved_scenario(o).as_bytes())?;
    files.push(f("scenario.resolved.toml"));

    let n = o.plan.spec.count();
    let forces = contact_peak_forces(o);
    write_csv(
        &f("arrivals.csv"),
        "index,x0_m,arrival_s,peak_s,peak_velocity_m_per_s,peak_contact_force_n",
        (0..n).map(|i| {
            format!(
                "{i},{},{},{},{},{}",
                num(o.layout.x0[i]),
                opt(o.arrivals.arrival_s[i]),
                opt(o.arrivals.peak_s[i]),
                opt(o.arrivals.peak_velocity[i]),
                opt(forces.get(i).copied().flatten())
            )
        }),
    )?;
    files.push(f("arrivals.csv"));

    let body = |b: Body| match b {
        Body::Particle(i) => format!("{i}"),
        Body::Wall(w) => format!("wall:{}", o.system.walls[w].name),
    };
    write_csv(
        &f("contacts.csv"),
        "body_a,body_b,touch_s,release_s,duration_s,max_overlap_m,max_force_n,initial",
        o.events.events.iter().map(|e| {
            format!(
                "{},{},{},{},{},{},{},{}",
                body(e.a),
                body(e.b),
                num(e.touch_s),
                opt(e.release_s),
                opt(e.duration_s()),
                num(e.max_overlap_m),
                num(e.max_force_n),
                e.initial
            )
        }),
    )?;
    files.push(f("contacts.csv"));

    if !o.walls.normal_force_n.is_empty() {
        let names: Vec<String> = o.system.walls.iter().map(|w| w.name.clone()).collect();
        let header = std::iter::once("time_s".to_string())
            .chain(
                names
                    .iter()
                    .flat_map(|w| [format!("{w}_force_n"), format!("{w}_position_m")]),
            )
            .collect::<Vec<_>>()
            .join(",");
        write_csv(
            &f("walls.csv"),
            &header,
            (0..o.walls.time_s.len()).map(|k| {
                std::iter::once(num(o.walls.time_s[k]))
                    .chain((0..names.len()).flat_map(|w| {
                        [
                            num(o.walls.normal_force_n[w][k]),
                            num(o.walls.displacement_m[w][k]),
                        ]
                    }))
                    .collect::<Vec<_>>()
                    .join(",")
            }),
        )?;
        files.push(f("walls.csv"));
    }

    // time series for NumPy: np.load("timeseries.npz")["v_m_per_s"][frame, bead]
    let frames = o.series.frames();
    let mut npz = NpzWriter::new(&f("timeseries.npz"))?;
    npz.add_f64("t_s", &[frames], &o.series.time_s)?;
    npz.add_f64("x_m", &[frames, n], &o.series.pos)?;
    npz.add_f64("v_m_per_s", &[frames, n], &o.series.vel)?;
    npz.add_f64("f_n", &[frames, n], &o.series.force)?;
    npz.add_f64("x0_m", &[n], &o.layout.x0)?;
    npz.add_f64("radius_m", &[n], &o.plan.spec.radii)?;
    npz.add_f64("mass_kg", &[n], &o.layout.masses)?;
    let e = &o.energy_series;
    npz.add_f64("energy_t_s", &[e.time_s.len()], &e.time_s)?;
    npz.add_f64("kinetic_j", &[e.time_s.len()], &e.kinetic_j)?;
    npz.add_f64("elastic_j", &[e.time_s.len()], &e.elastic_j)?;
    npz.add_f64("work_in_j", &[e.time_s.len()], &e.work_in_j)?;
    npz.add_f64("dissipated_j", &[e.time_s.len()], &e.dissipated_j)?;
    if !o.walls.normal_force_n.is_empty() {
        let nw = o.walls.normal_force_n.len();
        let nt = o.walls.time_s.len();
        npz.add_f64("wall_t_s", &[nt], &o.walls.time_s)?;
        let flat: Vec<f64> = (0..nt)
            .flat_map(|k| (0..nw).map(move |w| (k, w)))
            .map(|(k, w)| o.walls.normal_force_n[w][k])
            .collect();
        npz.add_f64("wall_force_n", &[nt, nw], &flat)?;
        npz.add_strings(
            "wall_names",
            &o.system.walls.iter().map(|w| w.name.clone()).collect::<Vec<_>>(),
        )?;
    }
    files.push(npz.finish()?);

    let csv = match o.plan.loaded.scenario.output.csv {
        AutoOr::Value(b) => b,
        AutoOr::Auto => n * frames <= 200_000,
    };
    if csv {
        write_csv(
            &f("timeseries.csv"),
            "time_s,index,x_m,v_m_per_s,f_n",
            (0..frames)
                .flat_map(|k| (0..n).map(move |i| (k, i)))
                .map(|(k, i)| {
                    let p = k * n + i;
                    format!(
                        "{},{i},{},{},{}",
                        num(o.series.time_s[k]),
                        num(o.series.pos[p]),
                        num(o.series.vel[p]),
                        num(o.series.force[p])
                    )
                }),
        )?;
        files.push(f("timeseries.csv"));
    }

    if o.plan.loaded.scenario.output.vtk && frames > 0 {
        files.push(write_vtk(o, dir)?);
    }

    if o.plan.loaded.scenario.output.plots {
        for stem in super::plots::write_all(o, s, dir)? {
            files.push(f(&format!("{stem}.png")));
            files.push(f(&format!("{stem}.svg")));
        }
    }
    Ok(files)
}
