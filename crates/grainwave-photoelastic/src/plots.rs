//! Figures (via `grainwave_io::plot`): stress maps in the style of thesis Fig. B.2, the G²
//! calibration curve, an inversion's image / fit / residual, and movie intensity traces.
//! Each function returns a [`Figure`]; save it with [`Figure::save`] (PNG and SVG).

use crate::g2cal::G2Calibration;
use crate::image::{Image, PixelGrid};
use crate::render::StressMaps;
use grainwave_io::plot::{Colormap, Figure, Marker};

/// The `q`-quantile (0..1) of the finite values (0 for none).
fn quantile(v: &[f64], q: f64) -> f64 {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if s.is_empty() {
        return 0.0;
    }
    s.sort_by(|a, b| a.total_cmp(b));
    s[((s.len() - 1) as f64 * q).round() as usize]
}

/// Rows flipped (the plot's row 0 is at the bottom), outside cells NaN, scaled by `k`.
fn plot_rows(values: &[f64], inside: &[bool], grid: &PixelGrid, k: f64) -> Vec<f64> {
    let (w, h) = (grid.width, grid.height);
    let mut out = vec![f64::NAN; w * h];
    for r in 0..h {
        for c in 0..w {
            let i = r * w + c;
            if inside[i] {
                out[(h - 1 - r) * w + c] = values[i] * k;
            }
        }
    }
    out
}

/// σ₁, σ₂ and σ₁ − σ₂ [MPa] side by side (thesis Fig. B.2 shows σ₁ and σ₂ of a disk of
/// R = L = 1 mm under 10 N). The stress is singular at the contacts: colour limits are the
/// 99th percentile of |value| over the disk, larger values saturate.
pub fn stress_maps_figure(maps: &StressMaps, title: &str) -> Figure {
    let g = &maps.grid;
    let (x0, y1) = (g.x_left_m * 1e3, g.y_top_m * 1e3);
    let (x1, y0) = (
        x0 + g.width as f64 * g.pixel_m * 1e3,
        y1 - g.height as f64 * g.pixel_m * 1e3,
    );
    let mut fig = Figure::grid(1, 3);
    fig.title(title).size(1800, 560);
    let panels: [(&str, &[f64], Colormap); 3] = [
        ("σ₁ [MPa]", &maps.sigma1, Colormap::Diverging),
        ("σ₂ [MPa]", &maps.sigma2, Colormap::Diverging),
        ("σ₁ − σ₂ [MPa]", &maps.difference, Colormap::Magma),
    ];
    for (k, (label, values, cmap)) in panels.into_iter().enumerate() {
        let inside: Vec<f64> = values
            .iter()
            .zip(&maps.inside)
            .filter(|p| *p.1)
            .map(|p| p.0.abs() * 1e-6)
            .collect();
        let lim = quantile(&inside, 0.99).max(1e-12);
        let data = plot_rows(values, &maps.inside, g, 1e-6);
        let ax = fig.panel(0, k);
        ax.title(label).x_label("x [mm]").y_label("y [mm]").no_grid();
        let hm = ax.heatmap(&data, g.height, g.width);
        hm.extent(x0, x1, y0, y1).colormap(cmap).colorbar(label);
        if matches!(cmap, Colormap::Diverging) {
            hm.limits(-lim, lim);
        } else {
            hm.limits(0.0, lim);
        }
    }
    fig
}

/// G² against force on log–log axes, with the linear range shaded and its line, and the
/// same on linear axes.
pub fn g2_calibration_figure(cal: &G2Calibration) -> Figure {
    let mut fig = Figure::grid(1, 2);
    fig.title(format!(
        "G² calibration: R = {} mm, L = {} mm, pixel {} µm, G² variant {:?}",
        cal.setup.radius_m * 1e3,
        cal.setup.thickness_m * 1e3,
        cal.setup.pixel_m * 1e6,
        cal.setup.variant
    ));
    for (k, log) in [true, false].into_iter().enumerate() {
        let ax = fig.panel(0, k);
        ax.x_label("diametric load F [N]").y_label("mean G² [1/px²]");
        if log {
            ax.x_log().y_log().title("log–log");
        } else {
            ax.title("linear");
        }
        ax.scatter(&cal.forces_n, &cal.g2)
            .label("rendered disks")
            .marker(Marker::Circle)
            .with_line();
        if let Some(l) = cal.linear {
            ax.vspan(l.force_min_n, l.force_max_n).label("linear range");
            let (a, b) = (l.intercept, l.slope_per_n);
            ax.curve(move |f| a + b * f, l.force_min_n, l.force_max_n)
                .label(format!("G² = {a:.3e} + {b:.3e}·F"))
                .dashed();
        }
    }
    fig
}

/// The image, the fitted model and their difference over the disk's bounding box; the
/// difference is shown only inside the fitted region (`mask_fraction`·R), grey outside.
pub fn inversion_figure(
    image: &Image,
    fit: &Image,
    grid: &PixelGrid,
    centre_m: [f64; 2],
    radius_m: f64,
    mask_fraction: f64,
) -> Figure {
    let mut fig = Figure::grid(1, 3);
    fig.size(1800, 560)
        .title("force inversion: image, fit, fit − image");
    let (cx, cy, r) = (centre_m[0], centre_m[1], radius_m);
    let Some((c0, c1, r0, r1)) = grid.pixel_box(cx - r, cx + r, cy - r, cy + r) else {
        return fig;
    };
    let (w, h) = (c1 - c0, r1 - r0);
    let rm2 = (mask_fraction * r).powi(2);
    let crop = |img: &Image, other: Option<&Image>| -> Vec<f64> {
        let mut out = vec![0.0; w * h];
        for rr in 0..h {
            for cc in 0..w {
                let v = match other {
                    None => img.get(c0 + cc, r0 + rr, 0),
                    Some(o) => {
                        let (x, y) = grid.centre((c0 + cc) as f64, (r0 + rr) as f64);
                        if (x - cx).powi(2) + (y - cy).powi(2) <= rm2 {
                            img.get(c0 + cc, r0 + rr, 0) - o.get(c0 + cc, r0 + rr, 0)
                        } else {
                            f64::NAN
                        }
                    }
                };
                out[(h - 1 - rr) * w + cc] = v;
            }
        }
        out
    };
    let ext = |g: &PixelGrid| {
        let (xa, yb) = (
            g.x_left_m + c0 as f64 * g.pixel_m,
            g.y_top_m - r0 as f64 * g.pixel_m,
        );
        (
            xa * 1e3,
            (xa + w as f64 * g.pixel_m) * 1e3,
            (yb - h as f64 * g.pixel_m) * 1e3,
            yb * 1e3,
        )
    };
    let (xa, xb, ya, yb) = ext(grid);
    let residual = crop(fit, Some(image));
    let (img_c, fit_c) = (crop(image, None), crop(fit, None));
    let hi = img_c
        .iter()
        .chain(&fit_c)
        .copied()
        .filter(|v| v.is_finite())
        .fold(1e-12, f64::max);
    let lim = quantile(&residual.iter().map(|v| v.abs()).collect::<Vec<_>>(), 0.99).max(1e-6);
    for (k, (label, data, cmap)) in [
        ("image", img_c, Colormap::Magma),
        ("fit", fit_c, Colormap::Magma),
        ("fit − image", residual, Colormap::Diverging),
    ]
    .into_iter()
    .enumerate()
    {
        let ax = fig.panel(0, k);
        ax.title(label).x_label("x [mm]").y_label("y [mm]").no_grid();
        let hm = ax.heatmap(&data, h, w);
        hm.extent(xa, xb, ya, yb).colormap(cmap).colorbar("intensity");
        if k == 2 {
            hm.limits(-lim, lim);
        } else {
            hm.limits(0.0, hi);
        }
    }
    fig
}

/// Mean frame intensity against time (e.g. a rendered movie).
pub fn intensity_trace_figure(times_s: &[f64], mean: &[f64]) -> Figure {
    let mut fig = Figure::new();
    let t_ms: Vec<f64> = times_s.iter().map(|t| t * 1e3).collect();
    let ax = fig.axes();
    ax.title("rendered movie: mean intensity per frame")
        .x_label("time [ms]")
        .y_label("mean intensity [I₀]");
    ax.scatter(&t_ms, mean).marker(Marker::Circle).with_line();
    fig
}
