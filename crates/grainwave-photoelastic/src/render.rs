//! Rendering loaded disks as the camera sees them through the polariscope.
//!
//! Each pixel is sampled on an s × s sub-grid (`supersample`); a sample inside a disk takes
//! that disk's intensity, outside all disks the background (the polariscope's intensity for
//! unstressed light: dark for crossed polarisers). Where disks overlap (DEM overlaps, or
//! spheres overlapping in projection) a sample belongs to the disk of least power distance
//! |p − c|² − R², which splits a lens along the radical line. Each disk is evaluated only
//! inside its bounding box; the image is split into bands of rows rendered in parallel
//! (rayon), so no two threads write the same pixel.

use crate::disk::{LoadedDisk, PreparedDisk};
use crate::error::{PhotoelasticError, Result};
use crate::image::{Image, PixelGrid};
use crate::optics::{LineKappas, Optics};
use rayon::prelude::*;

/// A disk placed in the object plane.
#[derive(Debug, Clone)]
pub struct PlacedDisk {
    /// centre (x, y) [m]
    pub centre_m: [f64; 2],
    /// the disk and its contact forces
    pub disk: LoadedDisk,
}

/// Rendering options.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RenderOptions {
    /// sub-samples per pixel along each axis (1 = one sample at the pixel centre), 1..=16
    pub supersample: usize,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions { supersample: 1 }
    }
}

struct Part {
    cx: f64,
    cy: f64,
    r2: f64,
    prep: PreparedDisk,
    kappas: LineKappas,
    rows: (usize, usize),
    cols: (usize, usize),
}

/// Renders `disks` through `optics` onto `grid`.
pub fn render(
    disks: &[PlacedDisk],
    optics: &Optics,
    grid: &PixelGrid,
    opts: &RenderOptions,
) -> Result<Image> {
    optics.validate()?;
    let ss = opts.supersample;
    if !(1..=16).contains(&ss) {
        return Err(PhotoelasticError::arg(
            "supersample",
            ss,
            "must be between 1 and 16",
            "give 1 (no anti-aliasing) to 4 (smooth edges)",
        ));
    }
    let nc = optics.channels();
    let mut background = vec![0.0; nc];
    optics.background(&mut background);
    let parts: Vec<Part> = disks
        .iter()
        .filter_map(|d| {
            let r = d.disk.radius_m;
            let (cx, cy) = (d.centre_m[0], d.centre_m[1]);
            let (c0, c1, r0, r1) = grid.pixel_box(cx - r, cx + r, cy - r, cy + r)?;
            Some(Part {
                cx,
                cy,
                r2: r * r,
                prep: d.disk.prepared(),
                kappas: optics.kappas(d.disk.thickness_m),
                rows: (r0, r1),
                cols: (c0, c1),
            })
        })
        .collect();

    // bands of rows, each with the disks that reach into it
    let band_rows = 8usize;
    let nbands = grid.height.div_ceil(band_rows);
    let mut in_band: Vec<Vec<usize>> = vec![Vec::new(); nbands];
    for (i, p) in parts.iter().enumerate() {
        for list in &mut in_band[p.rows.0 / band_rows..=(p.rows.1 - 1) / band_rows] {
            list.push(i);
        }
    }
    let mut img = Image::filled(grid.width, grid.height, nc, 0.0);
    let row_len = grid.width * nc;
    img.data
        .par_chunks_mut(band_rows * row_len)
        .enumerate()
        .for_each(|(band, out)| {
            let row0 = band * band_rows;
            let rows = out.len() / row_len;
            render_band(&parts, &in_band[band], grid, ss, &background, row0, rows, out);
        });
    img.check_finite("rendered image")?;
    Ok(img)
}

/// Renders one disk centred at the origin of `grid`'s coordinates.
pub fn render_disk(
    disk: &LoadedDisk,
    optics: &Optics,
    grid: &PixelGrid,
    opts: &RenderOptions,
) -> Result<Image> {
    render(
        &[PlacedDisk {
            centre_m: [0.0, 0.0],
            disk: disk.clone(),
        }],
        optics,
        grid,
        opts,
    )
}

#[allow(clippy::too_many_arguments)]
fn render_band(
    parts: &[Part],
    list: &[usize],
    grid: &PixelGrid,
    ss: usize,
    background: &[f64],
    row0: usize,
    rows: usize,
    out: &mut [f64],
) {
    let nc = background.len();
    let (w, n_sub) = (grid.width, ss * ss);
    // per-sample owner key (power distance) and value
    let mut key = vec![f64::INFINITY; rows * w * n_sub];
    let mut val = vec![0.0; rows * w * n_sub * nc];
    let mut tmp = vec![0.0; nc];
    let step = 1.0 / ss as f64;
    for &pi in list {
        let p = &parts[pi];
        let (ra, rb) = (p.rows.0.max(row0), p.rows.1.min(row0 + rows));
        for row in ra..rb {
            for col in p.cols.0..p.cols.1 {
                let pix = (row - row0) * w + col;
                for sj in 0..ss {
                    for si in 0..ss {
                        let (x, y) = grid.centre(
                            col as f64 - 0.5 + (si as f64 + 0.5) * step,
                            row as f64 - 0.5 + (sj as f64 + 0.5) * step,
                        );
                        let (dx, dy) = (x - p.cx, y - p.cy);
                        let k = dx * dx + dy * dy - p.r2;
                        let s = pix * n_sub + sj * ss + si;
                        if k < 0.0 && k < key[s] {
                            key[s] = k;
                            let (a, b) = p.prep.deviator(dx, dy);
                            p.kappas.intensity(a, b, &mut tmp);
                            val[s * nc..s * nc + nc].copy_from_slice(&tmp);
                        }
                    }
                }
            }
        }
    }
    let inv = 1.0 / n_sub as f64;
    for pix in 0..rows * w {
        for c in 0..nc {
            let mut acc = 0.0;
            for s in pix * n_sub..(pix + 1) * n_sub {
                acc += if key[s].is_finite() {
                    val[s * nc + c]
                } else {
                    background[c]
                };
            }
            out[pix * nc + c] = acc * inv;
        }
    }
}

/// Stress maps of one disk (centred at the origin) on a grid: for Fig. B.2-style plots.
#[derive(Debug, Clone)]
pub struct StressMaps {
    /// the grid
    pub grid: PixelGrid,
    /// whether each pixel centre lies inside the disk
    pub inside: Vec<bool>,
    /// σ₁ [Pa] (0 outside)
    pub sigma1: Vec<f64>,
    /// σ₂ [Pa] (0 outside)
    pub sigma2: Vec<f64>,
    /// σ₁ − σ₂ [Pa] (0 outside)
    pub difference: Vec<f64>,
}

/// σ₁, σ₂ and σ₁ − σ₂ of `disk` at the pixel centres of `grid`.
pub fn stress_maps(disk: &LoadedDisk, grid: &PixelGrid) -> Result<StressMaps> {
    let n = grid.width * grid.height;
    let mut m = StressMaps {
        grid: *grid,
        inside: vec![false; n],
        sigma1: vec![0.0; n],
        sigma2: vec![0.0; n],
        difference: vec![0.0; n],
    };
    let r2 = disk.radius_m * disk.radius_m;
    for row in 0..grid.height {
        for col in 0..grid.width {
            let (x, y) = grid.centre(col as f64, row as f64);
            if x * x + y * y >= r2 {
                continue;
            }
            let s = disk.stress_at(x, y);
            if !s.is_finite() {
                return Err(PhotoelasticError::NonFinite {
                    what: format!("stress at pixel ({col}, {row})"),
                });
            }
            let i = row * grid.width + col;
            let (s1, s2) = s.principal();
            m.inside[i] = true;
            m.sigma1[i] = s1;
            m.sigma2[i] = s2;
            m.difference[i] = s1 - s2;
        }
    }
    Ok(m)
}
