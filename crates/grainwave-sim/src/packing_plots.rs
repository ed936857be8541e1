//! Pictures of a prepared state (PNG + SVG through [`grainwave_io::plot`]):
//!
//! - [`force_distribution`]: P(f/⟨f⟩) on a log axis with the exponential tail e^(−f/⟨f⟩)
//!   for reference (Radjai et al., PRL 77, 274 (1996); Mueth, Jaeger & Nagel, PRE 57 (1998)).
//! - [`packing`]: the particles as outlines and the contact force network, line width by
//!   force class (f < ⟨f⟩, ⟨f⟩ ≤ f < 2⟨f⟩, f ≥ 2⟨f⟩). 3-D states are projected on x–y.
use grainwave_dem::System;
use grainwave_dem::prepare::PackingStats;
use grainwave_dem::prepare::contacts::contacts;
use grainwave_io::plot::{Color, Figure, PlotError, Saved};
use std::path::Path;

/// Writes `<stem>.png/.svg`: the force distribution of `st`.
pub fn force_distribution(st: &PackingStats, dir: &Path, stem: &str) -> Result<Saved, PlotError> {
    let h = &st.force_distribution;
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for (k, &d) in h.density.iter().enumerate() {
        if d > 0.0 {
            x.push(0.5 * (h.edges[k] + h.edges[k + 1]));
            y.push(d);
        }
    }
    let mut fig = Figure::new();
    let ax = fig.axes();
    ax.title(format!(
        "{} contacts, φ = {:.4}, p/E* = {:.2e}",
        st.contacts, st.packing_fraction, st.pressure_over_e_star
    ))
    .x_label("f / ⟨f⟩")
    .y_label("P(f / ⟨f⟩)")
    .y_log();
    ax.scatter(&x, &y).with_line().label("this packing");
    let top = x.last().copied().unwrap_or(1.0).max(1.0);
    ax.curve(|u| (-u).exp(), 0.0, top).label("e^(−f/⟨f⟩)").dashed();
    fig.save(dir, stem)
}

/// Writes `<stem>.png/.svg`: particles and force chains of `sys`.
pub fn packing<const D: usize>(sys: &System<D>, dir: &Path, stem: &str) -> Result<Saved, PlotError> {
    let p = &sys.particles;
    let (mut ox, mut oy) = (Vec::new(), Vec::new());
    let seg = 24;
    for i in 0..p.len() {
        let (cx, cy, r) = (p.pos[0][i], if D > 1 { p.pos[1][i] } else { 0.0 }, p.radius[i]);
        for k in 0..=seg {
            let a = 2.0 * std::f64::consts::PI * k as f64 / seg as f64;
            ox.push(cx + r * a.cos());
            oy.push(cy + r * a.sin());
        }
        ox.push(f64::NAN);
        oy.push(f64::NAN);
    }
    let cs: Vec<_> = contacts(sys).into_iter().filter(|c| c.j.is_some()).collect();
    let mean = if cs.is_empty() {
        1.0
    } else {
        cs.iter().map(|c| c.normal_force_n).sum::<f64>() / cs.len() as f64
    };
    let mut classes: [(Vec<f64>, Vec<f64>); 3] = Default::default();
    for c in &cs {
        let k = match c.normal_force_n / mean {
            f if f < 1.0 => 0,
            f if f < 2.0 => 1,
            _ => 2,
        };
        let (xs, ys) = &mut classes[k];
        let (xi, yi) = (p.pos[0][c.i], if D > 1 { p.pos[1][c.i] } else { 0.0 });
        xs.extend([xi, xi - c.branch[0], f64::NAN]);
        ys.extend([yi, yi - if D > 1 { c.branch[1] } else { 0.0 }, f64::NAN]);
    }
    let mut fig = Figure::new();
    fig.size(900, 900);
    let ax = fig.axes();
    ax.title(format!("{} particles, {} contacts", p.len(), cs.len()))
        .x_label("x [m]")
        .y_label(if D == 3 { "y [m] (projection)" } else { "y [m]" })
        .equal_aspect()
        .no_grid();
    ax.line(&ox, &oy).color(Color::GREY).width(0.5);
    let red = Color::rgb(200, 30, 30);
    for (k, (xs, ys)) in classes.iter().enumerate() {
        if xs.is_empty() {
            continue;
        }
        let label = ["f < ⟨f⟩", "⟨f⟩ ≤ f < 2⟨f⟩", "f ≥ 2⟨f⟩"][k];
        ax.line(xs, ys).color(red).width([0.6, 1.5, 3.0][k]).label(label);
    }
    fig.save(dir, stem)
}
