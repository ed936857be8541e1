//! The run folder of a 2-D/3-D run: summary, resolved scenario, final state (a CSV that
//! `[particles] file` reads back), wall forces, energies, ParaView frames and plots.
use super::summary::PackingSummary;
use super::{Observer, Outcome};
use crate::RunError;
use crate::chain::outputs::num;
use crate::scenario::values::AutoOr;
use grainwave_dem::System;
use grainwave_io::plot::Figure;
use grainwave_io::{IoError, atomic};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes ParaView frames (`vtk/frame_NNNNNN.vtp` + `vtk/frame.pvd`) while the run goes.
pub struct VtkFrames {
    series: Option<grainwave_io::vtk::Series>,
    every: u64,
}

impl VtkFrames {
    /// Frames every `every` steps into `dir/vtk/`.
    pub fn new(dir: &Path, every: u64) -> Result<Self, RunError> {
        let vdir = dir.join("vtk");
        std::fs::create_dir_all(&vdir).map_err(|e| IoError::write(&vdir, e))?;
        Ok(VtkFrames {
            series: Some(grainwave_io::vtk::Series::new(&vdir, "frame")),
            every: every.max(1),
        })
    }
}

/// Points, velocities, angular velocities (each lifted to 3-D) and species of one frame.
pub type FrameData = (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<i64>);

/// The points and per-particle data of one frame.
pub fn frame_data<const D: usize>(sys: &System<D>) -> FrameData {
    let p = &sys.particles;
    let n = p.len();
    let lift = |a: &[Vec<f64>; D], i: usize| -> [f64; 3] {
        std::array::from_fn(|c| if c < D { a[c][i] } else { 0.0 })
    };
    let pts = (0..n).map(|i| lift(&p.pos, i)).collect();
    let vel = (0..n).map(|i| lift(&p.vel, i)).collect();
    let omega = (0..n)
        .map(|i| match &p.rot {
            Some(r) => std::array::from_fn(|c| r.omega[c].get(i).copied().unwrap_or(0.0)),
            None => [0.0; 3],
        })
        .collect();
    let species = p.species.iter().map(|&s| s as i64).collect();
    (pts, vel, omega, species)
}

impl<const D: usize> Observer<D> for VtkFrames {
    fn observe(&mut self, sys: &System<D>) -> Result<(), RunError> {
        if !sys.step_count.is_multiple_of(self.every) {
            return Ok(());
        }
        let Some(series) = self.series.as_mut() else {
            return Ok(());
        };
        let (pts, vel, omega, species) = frame_data(sys);
        let ids: Vec<i64> = sys.particles.tag.iter().map(|&i| i as i64).collect();
        let data = grainwave_io::vtk::PolyData::new(&pts)
            .point_scalar("radius", &sys.particles.radius)
            .point_vector("velocity", &vel)
            .point_vector("angular_velocity", &omega)
            .point_i64("species", &species)
            .point_i64("id", &ids);
        series.frame(sys.time, &data)?;
        Ok(())
    }

    fn finish(&mut self, _sys: &System<D>) -> Result<(), RunError> {
        if let Some(s) = self.series.take() {
            s.finish()?;
        }
        Ok(())
    }
}

/// The resolved scenario (automatic step written out).
pub fn resolved_scenario<const D: usize>(o: &Outcome<D>) -> String {
    let mut s = o.plan.loaded.scenario.clone();
    s.simulation.timestep = AutoOr::Value(o.plan.dt_s);
    let mut out = format!(
        "# Resolved scenario of {} (grainwave {}): defaults, --set overrides and automatic\n# choices written out; `grainwave run` on this file reproduces the run.\n",
        o.plan.loaded.name,
        env!("CARGO_PKG_VERSION")
    );
    for ov in &o.plan.loaded.overrides {
        out.push_str(&format!("# --set {}\n", ov.raw));
    }
    out.push('\n');
    // the particle file is resolved against the scenario's folder: make it absolute
    if let Some(p) = s.particles.as_mut()
        && let Some(f) = p.file.as_mut()
        && Path::new(f).is_relative()
    {
        *f = o
            .plan
            .loaded
            .base_dir()
            .join(&*f)
            .canonicalize()
            .unwrap_or_else(|_| o.plan.loaded.base_dir().join(&*f))
            .display()
            .to_string();
    }
    out.push_str(&s.to_toml());
    out
}

/// Writes the particle state as CSV (the layout `[particles] file` reads), in input order
/// with each particle's id, so that reading it back keeps every particle's identity.
pub fn write_state<const D: usize>(sys: &System<D>, path: &Path) -> Result<(), IoError> {
    let p = &sys.particles;
    let axes = ["x", "y", "z"];
    let mut header: Vec<String> = axes[..D].iter().map(|a| a.to_string()).collect();
    header.push("r".into());
    header.extend(axes[..D].iter().map(|a| format!("v{a}")));
    if p.rot.is_some() {
        header.extend(["wx", "wy", "wz"].iter().map(|s| s.to_string()));
    }
    header.extend(["species".to_string(), "fixed".to_string(), "id".to_string()]);
    atomic::write_with(path, |w| {
        writeln!(
            w,
            "# grainwave state at t = {} s ({} particles)",
            sys.time,
            p.len()
        )?;
        writeln!(w, "{}", header.join(","))?;
        for i in p.slots_in_input_order() {
            let mut cells: Vec<String> = (0..D).map(|c| num(p.pos[c][i])).collect();
            cells.push(num(p.radius[i]));
            cells.extend((0..D).map(|c| num(p.vel[c][i])));
            if let Some(r) = &p.rot {
                cells.extend((0..3).map(|c| num(r.omega[c].get(i).copied().unwrap_or(0.0))));
            }
            cells.push(sys.species[p.species[i] as usize].name.clone());
            cells.push(if p.inv_mass[i] == 0.0 {
                "1".into()
            } else {
                "0".into()
            });
            cells.push(p.tag[i].to_string());
            writeln!(w, "{}", cells.join(","))?;
        }
        Ok(())
    })
}

/// Writes every output into `dir` (the VTK frames were streamed already).
pub fn write<const D: usize>(
    o: &Outcome<D>,
    s: &PackingSummary,
    dir: &Path,
) -> Result<Vec<PathBuf>, RunError> {
    let f = |name: &str| dir.join(name);
    let mut files = vec![
        f("summary.json"),
        f("scenario.resolved.toml"),
        f("state_final.csv"),
    ];
    grainwave_io::json::write_pretty(&files[0], s)?;
    atomic::write(&files[1], resolved_scenario(o).as_bytes())?;
    write_state(&o.system, &files[2])?;
    if !o.system.walls.is_empty() {
        let names: Vec<String> = o.system.walls.iter().map(|w| w.name.clone()).collect();
        let header = std::iter::once("time_s".to_string())
            .chain(
                names
                    .iter()
                    .flat_map(|w| [format!("{w}_force_n"), format!("{w}_position_m")]),
            )
            .collect::<Vec<_>>()
            .join(",");
        let ws = &o.walls;
        atomic::write_with(&f("walls.csv"), |w| {
            writeln!(w, "{header}")?;
            for k in 0..ws.time_s.len() {
                let row: Vec<String> = std::iter::once(num(ws.time_s[k]))
                    .chain(
                        (0..names.len())
                            .flat_map(|j| [num(ws.normal_force_n[j][k]), num(ws.displacement_m[j][k])]),
                    )
                    .collect();
                writeln!(w, "{}", row.join(","))?;
            }
            Ok(())
        })?;
        files.push(f("walls.csv"));
    }
    let e = &o.energy_series;
    atomic::write_with(&f("energy.csv"), |w| {
        writeln!(
            w,
            "time_s,kinetic_j,elastic_j,gravity_j,wall_j,total_j,work_in_j,dissipated_j,rotational_j"
        )?;
        for k in 0..e.time_s.len() {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{}",
                num(e.time_s[k]),
                num(e.kinetic_j[k]),
                num(e.elastic_j[k]),
                num(e.gravity_j[k]),
                num(e.wall_j[k]),
                num(e.total_j[k]),
                num(e.work_in_j[k]),
                num(e.dissipated_j[k]),
                num(e.rotational_j[k])
            )?;
        }
        Ok(())
    })?;
    files.push(f("energy.csv"));
    if o.plan.loaded.scenario.output.plots {
        let t: Vec<f64> = e.time_s.iter().map(|t| t * 1e3).collect();
        let mut fig = Figure::new();
        let ax = fig.axes();
        ax.title("Energy").x_label("time [ms]").y_label("energy [J]");
        ax.line(&t, &e.kinetic_j).label("kinetic");
        ax.line(&t, &e.elastic_j).label("elastic");
        if e.gravity_j.iter().any(|x| *x != 0.0) {
            ax.line(&t, &e.gravity_j).label("gravity");
        }
        if e.wall_j.iter().any(|x| *x != 0.0) {
            ax.line(&t, &e.wall_j).label("free walls");
        }
        ax.line(&t, &e.total_j).label("total");
        if e.dissipated_j.iter().any(|x| *x != 0.0) {
            ax.line(&t, &e.dissipated_j).label("dissipated");
        }
        if e.work_in_j.iter().any(|x| *x != 0.0) {
            ax.line(&t, &e.work_in_j).label("work in");
        }
        let saved = fig.save(dir, "energy")?;
        files.extend([saved.png, saved.svg]);
        if !o.system.walls.is_empty() {
            let tw: Vec<f64> = o.walls.time_s.iter().map(|t| t * 1e3).collect();
            let mut fig = Figure::new();
            let ax = fig.axes();
            ax.title("Wall forces")
                .x_label("time [ms]")
                .y_label("normal force [N]");
            for (w, wall) in o.system.walls.iter().enumerate() {
                ax.line(&tw, &o.walls.normal_force_n[w]).label(wall.name.clone());
            }
            let saved = fig.save(dir, "wall_forces")?;
            files.extend([saved.png, saved.svg]);
        }
    }
    Ok(files)
}
