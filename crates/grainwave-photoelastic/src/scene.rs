//! From a force-network [`Frame`] to disks the renderer can draw, and the camera's view.
//!
//! The camera looks along −z onto the x–y plane. Each particle becomes a disk of its radius:
//! disks and cylinders with their thickness, spheres as the disk of their equatorial section
//! with optical thickness 2R ([`Particle::optical_thickness_m`]). Each contact loads particle
//! i with F_i = −fn·n + f_t and particle j (if a particle) with −F_i; wall contacts load i
//! only. Forces and normals are projected onto the x–y plane: the rim angle is the direction
//! of the projected normal (exact for disks and spheres even when they overlap, so the
//! contact point columns are not needed), F_n = −F·n̂ and F_t = F·t̂ with t̂ = ẑ × n̂.
//! A projected normal F_n < 0 (possible only from projecting a 3-D contact) is clamped to 0;
//! contacts whose normal is (nearly) along z are skipped. Both are counted in
//! [`SceneStats`]. Dynamic frames are not in static balance: each particle's field is the
//! quasi-static superposition of its current contact forces.

use crate::contact::RimContact;
use crate::disk::LoadedDisk;
use crate::error::{PhotoelasticError, Result, positive};
use crate::image::Image;
use crate::image::PixelGrid;
use crate::network::{Frame, Particle, Partner};
use crate::optics::Optics;
use crate::render::{PlacedDisk, RenderOptions, render};

/// What the conversion of a frame did.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct SceneStats {
    /// particles drawn
    pub particles: usize,
    /// particles with no (loaded) contact: drawn dark
    pub unloaded_particles: usize,
    /// contact forces applied (a particle–particle contact counts twice)
    pub contact_forces: usize,
    /// contacts skipped because their normal is within 1° of the z axis
    pub skipped_out_of_plane: usize,
    /// projected normal forces clamped from < 0 to 0
    pub clamped_normal: usize,
}

/// The disks of `frame`, with the contact forces on each.
pub fn disks_of_frame(frame: &Frame) -> Result<(Vec<PlacedDisk>, SceneStats)> {
    let mut stats = SceneStats::default();
    let mut loads: Vec<Vec<RimContact>> = vec![Vec::new(); frame.particles.len()];
    let min_xy = 1f64.to_radians().sin();
    for c in &frame.contacts {
        let (nx, ny) = (c.normal[0], c.normal[1]);
        let nxy = nx.hypot(ny);
        if nxy < min_xy {
            stats.skipped_out_of_plane += 1;
            continue;
        }
        let (ux, uy) = (nx / nxy, ny / nxy);
        let f = c.force_on_i();
        // F_n = −F·n̂, F_t = F·t̂ with t̂ = (−n̂_y, n̂_x); the same values hold on j (−F, −n̂, −t̂)
        let mut f_n = -(f[0] * ux + f[1] * uy);
        let f_t = f[0] * (-uy) + f[1] * ux;
        if f_n < 0.0 {
            stats.clamped_normal += 1;
            f_n = 0.0;
        }
        let beta = uy.atan2(ux);
        loads[c.i].push(RimContact::from_components(beta, f_n, f_t)?);
        stats.contact_forces += 1;
        if let Partner::Particle(j) = c.j {
            loads[j].push(RimContact::from_components(
                beta + std::f64::consts::PI,
                f_n,
                f_t,
            )?);
            stats.contact_forces += 1;
        }
    }
    let mut disks = Vec::with_capacity(frame.particles.len());
    for (p, contacts) in frame.particles.iter().zip(loads) {
        if contacts.iter().all(|c| c.magnitude() == 0.0) {
            stats.unloaded_particles += 1;
        }
        let disk = LoadedDisk::new(p.radius_m, p.optical_thickness_m(), contacts)?;
        disks.push(PlacedDisk {
            centre_m: [p.position_m[0], p.position_m[1]],
            disk,
        });
        stats.particles += 1;
    }
    Ok((disks, stats))
}

/// Renders one frame: [`disks_of_frame`] then [`render`]. The entry point for the engine.
pub fn render_frame(
    frame: &Frame,
    optics: &Optics,
    grid: &PixelGrid,
    opts: &RenderOptions,
) -> Result<(Image, SceneStats)> {
    let (disks, stats) = disks_of_frame(frame)?;
    Ok((render(&disks, optics, grid, opts)?, stats))
}

/// The x–y bounding box (x0, x1, y0, y1) [m] of `particles`, or `None` if there are none.
pub fn bounds(particles: &[Particle]) -> Option<(f64, f64, f64, f64)> {
    let mut b: Option<(f64, f64, f64, f64)> = None;
    for p in particles {
        let (x, y, r) = (p.position_m[0], p.position_m[1], p.radius_m);
        b = Some(match b {
            None => (x - r, x + r, y - r, y + r),
            Some((a, bb, c, d)) => (a.min(x - r), bb.max(x + r), c.min(y - r), d.max(y + r)),
        });
    }
    b
}

/// A camera grid covering the box (x0, x1, y0, y1) [m] with a relative `margin` on each side,
/// `width_px` columns wide; the height follows the aspect ratio (at least 1 row), or is
/// `height_px` when given (the view is then centred and the pixel size fits both).
pub fn fit_grid(
    bounds_m: (f64, f64, f64, f64),
    margin: f64,
    width_px: usize,
    height_px: Option<usize>,
) -> Result<PixelGrid> {
    let (x0, x1, y0, y1) = bounds_m;
    if width_px == 0 || height_px == Some(0) {
        return Err(PhotoelasticError::arg(
            "width",
            format!("{width_px} × {height_px:?}"),
            "an image needs at least one pixel",
            "give --width (and --height) ≥ 1",
        ));
    }
    if !(margin.is_finite() && margin >= 0.0) {
        return Err(PhotoelasticError::arg(
            "margin",
            margin,
            "must be ≥ 0",
            "give a relative margin such as 0.02",
        ));
    }
    let (w, h) = ((x1 - x0).max(0.0), (y1 - y0).max(0.0));
    let side = w.max(h);
    positive("view size", side)?;
    let (w, h) = (w + 2.0 * margin * side, h + 2.0 * margin * side);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (pixel, width, height) = match height_px {
        Some(hp) => {
            let p = (w / width_px as f64).max(h / hp as f64);
            (p, width_px, hp)
        }
        None => {
            let p = w / width_px as f64;
            (p, width_px, ((h / p).round() as usize).max(1))
        }
    };
    if height > 65536 {
        return Err(PhotoelasticError::arg(
            "height",
            height,
            "the view is too elongated for this width",
            "give --height, or a view closer to square",
        ));
    }
    PixelGrid::new(
        cx - 0.5 * pixel * width as f64,
        cy + 0.5 * pixel * height as f64,
        pixel,
        width,
        height,
    )
}
