//! The figures of a chain run (PNG and SVG): velocity profiles (thesis Fig. 3.2), arrival
//! and peak times against bead index (Fig. 3.3), the space–time map, the dispersion map,
//! wall forces and energies.
use super::Outcome;
use super::summary::Summary;
use crate::RunError;
use grainwave_io::plot::{Colormap, Figure};
use std::path::Path;

/// Writes every figure into `dir`; returns the stems written.
pub fn write_all(o: &Outcome, s: &Summary, dir: &Path) -> Result<Vec<String>, RunError> {
    let mut stems = Vec::new();
    profiles(o, dir)?;
    stems.push("velocity_profiles".to_string());
    arrivals(o, s, dir)?;
    stems.push("arrivals".to_string());
    spacetime(o, dir)?;
    stems.push("spacetime".to_string());
    if dispersion(o, s, dir)? {
        stems.push("dispersion".to_string());
    }
    if !o.walls.normal_force_n.is_empty() {
        wall_forces(o, dir)?;
        stems.push("wall_forces".to_string());
    }
    energy(o, dir)?;
    stems.push("energy".to_string());
    Ok(stems)
}

fn ms(t: &[f64]) -> Vec<f64> {
    t.iter().map(|t| t * 1e3).collect()
}

fn profile_beads(o: &Outcome) -> Vec<usize> {
    let n = o.plan.spec.count();
    if let Some(list) = o.plan.loaded.scenario.output.profiles.value() {
        return list.into_iter().filter(|&i| i < n).collect();
    }
    let (a, b) = o.plan.window;
    (0..5).map(|k| a + k * (b - 1 - a) / 4).collect()
}

fn profiles(o: &Outcome, dir: &Path) -> Result<(), RunError> {
    let mut fig = Figure::new();
    let ax = fig.axes();
    ax.title("Velocity profiles")
        .x_label("time [ms]")
        .y_label("velocity [m/s]");
    let t = ms(&o.series.time_s);
    for i in profile_beads(o) {
        ax.line(&t, &o.series.velocity_of(i, 0))
            .label(format!("bead {i}"));
    }
    fig.save(dir, "velocity_profiles")?;
    Ok(())
}

fn arrivals(o: &Outcome, s: &Summary, dir: &Path) -> Result<(), RunError> {
    let n = o.plan.spec.count();
    let idx: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let arr: Vec<f64> = o
        .arrivals
        .arrival_s
        .iter()
        .map(|t| t.map_or(f64::NAN, |t| t * 1e3))
        .collect();
    let pk: Vec<f64> = (0..n)
        .map(|i| {
            if o.arrivals.arrival_s[i].is_some() {
                o.arrivals.peak_s[i].map_or(f64::NAN, |t| t * 1e3)
            } else {
                f64::NAN
            }
        })
        .collect();
    let mut fig = Figure::new();
    let ax = fig.axes();
    ax.title("Wave arrival")
        .x_label("bead index")
        .y_label("time [ms]");
    ax.scatter(&idx, &arr).label("arrival (threshold)");
    ax.scatter(&idx, &pk).label("velocity peak");
    let (a, b) = o.plan.window;
    ax.vspan(a as f64, (b - 1) as f64).label("window");
    if let Some(v) = s.wave.speed_m_per_s {
        // fitted line in index space: t = t_a + (x0_i − x0_a)/V
        let ta = o.arrivals.peak_s[a].unwrap_or(0.0);
        let x0 = o.layout.x0.clone();
        let line: Vec<f64> = (a..b).map(|i| (ta + (x0[i] - x0[a]) / v) * 1e3).collect();
        let li: Vec<f64> = (a..b).map(|i| i as f64).collect();
        ax.line(&li, &line).label(format!("fit: V = {v:.4} m/s")).dashed();
        if let (Some(t), Some(name)) = (s.wave.theory_speed_m_per_s, &s.wave.theory) {
            ax.text_axes(0.55, 0.1, format!("{}: {t:.4} m/s", name.replace('_', " ")));
        }
    }
    fig.save(dir, "arrivals")?;
    Ok(())
}

fn spacetime(o: &Outcome, dir: &Path) -> Result<(), RunError> {
    let (frames, n) = (o.series.frames(), o.series.n);
    // rows = beads, cols = time
    let mut data = vec![0.0; frames * n];
    for k in 0..frames {
        for i in 0..n {
            data[i * frames + k] = o.series.vel[k * n + i];
        }
    }
    let vmax = data.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(1e-300);
    let t = &o.series.time_s;
    let mut fig = Figure::new();
    let ax = fig.axes();
    ax.title("Space–time map")
        .x_label("time [ms]")
        .y_label("bead index");
    ax.heatmap(&data, n, frames)
        .extent(t[0] * 1e3, t[frames - 1] * 1e3, 0.0, (n - 1) as f64)
        .colormap(Colormap::Diverging)
        .limits(-vmax, vmax)
        .colorbar("velocity [m/s]");
    fig.save(dir, "spacetime")?;
    Ok(())
}

fn dispersion(o: &Outcome, s: &Summary, dir: &Path) -> Result<bool, RunError> {
    let (frames, n) = (o.series.frames(), o.series.n);
    let dt = if frames > 1 {
        o.series.time_s[1] - o.series.time_s[0]
    } else {
        return Ok(false);
    };
    let spacing = (o.layout.x0[n - 1] - o.layout.x0[0]) / (n - 1) as f64;
    let Some(map) = crate::spacetime::dispersion_map(&o.series.vel, frames, n, dt, spacing) else {
        return Ok(false);
    };
    // show frequencies up to twice the lattice cut-off (or the 5 % of the band holding the power)
    let fmax_theory = s.theory.cutoff_frequency_hz.map(|f| 2.0 * f);
    let nf = map.f_hz.len();
    let nq = map.q_rad_per_m.len();
    let total: f64 = map.power.iter().sum();
    let mut acc = 0.0;
    let mut f_keep = nf;
    for r in 0..nf {
        acc += map.power[r * nq..(r + 1) * nq].iter().sum::<f64>();
        if acc >= 0.999 * total {
            f_keep = (r + 1).max(2);
            break;
        }
    }
    if let Some(fm) = fmax_theory {
        f_keep = map
            .f_hz
            .iter()
            .position(|f| *f > fm)
            .unwrap_or(nf)
            .max(f_keep.min(nf))
            .min(nf);
    }
    let f_keep = f_keep.clamp(2, nf);
    let floor = map.power.iter().copied().fold(0.0, f64::max) * 1e-8;
    let data: Vec<f64> = (0..f_keep)
        .flat_map(|r| map.power[r * nq..(r + 1) * nq].iter().map(move |p| p.max(floor)))
        .collect();
    let mut fig = Figure::new();
    let ax = fig.axes();
    ax.title("Dispersion map (2-D FFT of the space–time map)")
        .x_label("wavenumber q [rad/m]")
        .y_label("frequency [kHz]");
    ax.heatmap(&data, f_keep, nq)
        .extent(0.0, map.q_rad_per_m[nq - 1], 0.0, map.f_hz[f_keep - 1] * 1e-3)
        .colormap(Colormap::Magma)
        .log_color()
        .colorbar("power [a.u.]");
    if let (Some(k), Some(_)) = (
        s.theory.linear_stiffness_n_per_m.or(linear_k(o)),
        s.theory.cutoff_frequency_hz,
    ) {
        let m = o.layout.masses[1];
        let w0 = (k / m).sqrt();
        let l = spacing;
        ax.curve(
            move |q| w0 / std::f64::consts::PI * (q * l / 2.0).sin().abs() * 1e-3,
            0.0,
            map.q_rad_per_m[nq - 1],
        )
        .label("ω = 2√(k/m)|sin(qℓ/2)|")
        .dashed();
    }
    if let Some(v) = s.wave.speed_m_per_s {
        let qmax = map.q_rad_per_m[nq - 1];
        ax.curve(move |q| v * q / (2.0 * std::f64::consts::PI) * 1e-3, 0.0, qmax)
            .label(format!("ω = Vq, V = {v:.3} m/s (measured)"))
            .dashed();
    }
    fig.save(dir, "dispersion")?;
    Ok(true)
}

fn linear_k(o: &Outcome) -> Option<f64> {
    let c = o.layout.pair_coeff.get(1)?;
    (c.law() == Some(grainwave_dem::contact::PairLaw::Linear)).then_some(c.k)
}

fn wall_forces(o: &Outcome, dir: &Path) -> Result<(), RunError> {
    let mut fig = Figure::new();
    let ax = fig.axes();
    ax.title("Wall forces")
        .x_label("time [ms]")
        .y_label("normal force [N]");
    let t = ms(&o.walls.time_s);
    for (w, f) in o.walls.normal_force_n.iter().enumerate() {
        ax.line(&t, f).label(format!("{} wall", o.system.walls[w].name));
    }
    fig.save(dir, "wall_forces")?;
    Ok(())
}

fn energy(o: &Outcome, dir: &Path) -> Result<(), RunError> {
    let e = &o.energy_series;
    let t = ms(&e.time_s);
    let e0 = o.system.ledger().initial_j;
    let total: Vec<f64> = (0..t.len()).map(|k| e.kinetic_j[k] + e.elastic_j[k]).collect();
    // zero errors (the first sample, exact steps) have no place on a log axis: they are
    // left out (NaN: a gap) rather than clamped to a tiny floor that would stretch the axis
    let err: Vec<f64> = (0..t.len())
        .map(|k| (total[k] - e0 - e.work_in_j[k] + e.dissipated_j[k]).abs())
        .map(|x| if x > 0.0 { x } else { f64::NAN })
        .collect();
    let any_error = err.iter().any(|x| x.is_finite());
    let mut fig = Figure::grid(2, 1);
    {
        let ax = fig.panel(0, 0);
        ax.title("Energy").y_label("energy [J]");
        ax.line(&t, &e.kinetic_j).label("kinetic");
        ax.line(&t, &e.elastic_j).label("elastic");
        ax.line(&t, &total).label("total");
        if e.work_in_j.iter().any(|w| *w != 0.0) {
            ax.line(&t, &e.work_in_j).label("work in");
        }
        if e.dissipated_j.iter().any(|w| *w != 0.0) {
            ax.line(&t, &e.dissipated_j).label("dissipated");
        }
    }
    {
        let ax = fig.panel(1, 0);
        ax.x_label("time [ms]").y_label("|E − E₀ − W + D| [J]");
        if any_error {
            ax.y_log();
            ax.line(&t, &err).label("energy error");
        } else {
            ax.line(&t, &vec![0.0; t.len()]).label("energy error (exactly 0)");
        }
    }
    fig.save(dir, "energy")?;
    Ok(())
}
