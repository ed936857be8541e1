//! `grainwave photoelastic disk`: one loaded disk as the camera sees it, with stress maps.

use super::{OpticsArgs, arg_err, finish, non_negative, positive};
use clap::Args as ClapArgs;
use grainwave_io::outdir::OutDir;
use grainwave_io::provenance::Provenance;
use grainwave_photoelastic::image::PixelGrid;
use grainwave_photoelastic::plots::stress_maps_figure;
use grainwave_photoelastic::render::{RenderOptions, render_disk, stress_maps};
use grainwave_photoelastic::{LoadedDisk, RimContact};
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `grainwave photoelastic disk`.
#[derive(ClapArgs, Debug)]
#[command(allow_negative_numbers = true)]
pub struct DiskArgs {
    /// Diametric load P [N] at the top and bottom of the disk (thesis Fig. B.1).
    #[arg(long, value_name = "F", required_unless_present = "contact", value_parser = crate::cmd::flags::non_negative)]
    pub force: Option<f64>,
    /// A contact instead of --force: "ANGLE_DEG,FORCE_N[,ALPHA_DEG]" (rim angle from +x,
    /// magnitude, inclination to the inward normal); repeat for several.
    #[arg(long, value_name = "SPEC", conflicts_with = "force")]
    pub contact: Vec<String>,
    /// Disk radius R [m].
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub radius: f64,
    /// Disk thickness L [m].
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub thickness: f64,
    #[command(flatten)]
    pub optics: OpticsArgs,
    /// Image size in pixels (square).
    #[arg(long, default_value_t = 256, value_parser = crate::cmd::flags::count)]
    pub pixels: usize,
    /// Pixel size [m] (overrides the field of view; then --pixels is the image size).
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub pixel_size: Option<f64>,
    /// Field of view as a multiple of the diameter (without --pixel-size).
    #[arg(long, default_value_t = 1.1, value_parser = crate::cmd::flags::positive)]
    pub field: f64,
    /// Sub-samples per pixel axis (anti-aliasing).
    #[arg(long, default_value_t = 2, value_parser = crate::cmd::flags::count)]
    pub supersample: usize,
    /// Gaussian noise σ added to the image, in units of I₀.
    #[arg(long, default_value_t = 0.0, value_parser = crate::cmd::flags::non_negative)]
    pub noise: f64,
    /// Noise seed.
    #[arg(long, default_value_t = 1, value_parser = crate::cmd::flags::natural_u64)]
    pub seed: u64,
    /// PNG bit depth (8 or 16).
    #[arg(long, default_value_t = 8, value_parser = crate::cmd::flags::bit_depth)]
    pub bit_depth: u8,
    /// Points per side of the stress map CSV.
    #[arg(long, default_value_t = 101, value_parser = crate::cmd::flags::count2)]
    pub map_points: usize,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
}

fn parse_contact(k: usize, spec: &str) -> miette::Result<RimContact> {
    let v: Vec<f64> = spec
        .split(',')
        .map(|s| s.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            arg_err(
                "--contact",
                spec,
                &format!("contact {k} is not numbers"),
                "write ANGLE_DEG,FORCE_N or ANGLE_DEG,FORCE_N,ALPHA_DEG",
            )
        })?;
    if !(v.len() == 2 || v.len() == 3) {
        return Err(arg_err(
            "--contact",
            spec,
            &format!("contact {k} has {} values", v.len()),
            "write ANGLE_DEG,FORCE_N or ANGLE_DEG,FORCE_N,ALPHA_DEG",
        ));
    }
    non_negative("--contact force", v[1])?;
    Ok(RimContact::inclined(
        v[0].to_radians(),
        v[1],
        v.get(2).copied().unwrap_or(0.0).to_radians(),
    )?)
}

pub(super) fn run_disk(a: DiskArgs) -> miette::Result<()> {
    let optics = a.optics.optics()?;
    let r = positive("--radius", a.radius)?;
    let l = positive("--thickness", a.thickness)?;
    let disk = match a.force {
        Some(f) => {
            non_negative("--force", f)?;
            LoadedDisk::diametric(r, l, f)?
        }
        None => {
            let c = a
                .contact
                .iter()
                .enumerate()
                .map(|(k, s)| parse_contact(k, s))
                .collect::<miette::Result<_>>()?;
            LoadedDisk::new(r, l, c)?
        }
    };
    if a.pixels == 0 || a.pixels > 8192 {
        return Err(arg_err(
            "--pixels",
            a.pixels,
            "must be 1..=8192",
            "e.g. --pixels 256",
        ));
    }
    if a.map_points < 2 || a.map_points > 2001 {
        return Err(arg_err(
            "--map-points",
            a.map_points,
            "must be 2..=2001",
            "e.g. 101",
        ));
    }
    let grid = match a.pixel_size {
        Some(p) => PixelGrid::square(0.0, 0.0, positive("--pixel-size", p)? * a.pixels as f64, a.pixels)?,
        None => PixelGrid::square(0.0, 0.0, positive("--field", a.field)? * 2.0 * r, a.pixels)?,
    };
    non_negative("--noise", a.noise)?;
    let rel = disk.imbalance().relative(r);
    if rel > 1e-9 {
        eprintln!(
            "warning: the contact forces are not in balance (relative imbalance {rel:.2e}); \
             the field is their quasi-static superposition, not an exact equilibrium solution"
        );
    }
    let out = OutDir::create(&a.out, a.overwrite)?;
    let result = (|| -> miette::Result<serde_json::Value> {
        let mut img = render_disk(
            &disk,
            &optics,
            &grid,
            &RenderOptions {
                supersample: a.supersample,
            },
        )?;
        img.add_gaussian_noise(a.noise * optics.i0, a.seed)?;
        img.write_png(&out.file("disk.png"), a.bit_depth, optics.i0)?;
        // stress maps on a square grid covering the disk
        let mg = PixelGrid::square(0.0, 0.0, 2.0 * r, a.map_points)?;
        let maps = stress_maps(&disk, &mg)?;
        let fs = optics.fringe.n_per_m;
        grainwave_io::atomic::write_with(&out.file("stress_map.csv"), |w| {
            writeln!(w, "x_m,y_m,sigma1_pa,sigma2_pa,difference_pa,fringe_order")?;
            for row in 0..mg.height {
                for col in 0..mg.width {
                    let i = row * mg.width + col;
                    if maps.inside[i] {
                        let (x, y) = mg.centre(col as f64, row as f64);
                        let d = maps.difference[i];
                        writeln!(
                            w,
                            "{x:e},{y:e},{:e},{:e},{d:e},{:e}",
                            maps.sigma1[i],
                            maps.sigma2[i],
                            d * l / fs
                        )?;
                    }
                }
            }
            Ok(())
        })?;
        let title = match a.force {
            Some(f) => format!(
                "disk R = {} mm, L = {} mm, diametric load {f} N",
                r * 1e3,
                l * 1e3
            ),
            None => format!(
                "disk R = {} mm, L = {} mm, {} contacts",
                r * 1e3,
                l * 1e3,
                disk.contacts.len()
            ),
        };
        stress_maps_figure(&maps, &title).save(out.path(), "stress_maps")?;
        let centre = disk.stress_at(0.0, 0.0);
        let (s1, s2) = centre.principal();
        let mut i_centre = vec![0.0; optics.channels()];
        optics
            .kappas(l)
            .intensity(centre.xx - centre.yy, 2.0 * centre.xy, &mut i_centre);
        let bal = disk.imbalance();
        Ok(json!({
            "command": "photoelastic disk",
            "provenance": Provenance::current(),
            "disk": { "radius_m": r, "thickness_m": l, "contacts": disk.contacts.iter().map(|c| json!({
                "angle_deg": c.angle_rad.to_degrees(), "normal_n": c.normal_n, "tangential_n": c.tangential_n,
                "magnitude_n": c.magnitude(), "alpha_deg": c.alpha().to_degrees()})).collect::<Vec<_>>() },
            "imbalance": bal,
            "balanced": bal.relative(r) < 1e-9,
            "optics": optics,
            "fringe_value_n_per_m": fs,
            "centre": {
                "sigma_xx_pa": centre.xx, "sigma_yy_pa": centre.yy, "sigma_xy_pa": centre.xy,
                "sigma1_pa": s1, "sigma2_pa": s2, "difference_pa": s1 - s2,
                "fringe_order": (s1 - s2) * l / fs,
                "intensity": i_centre,
            },
            "image": { "file": "disk.png", "grid": grid, "supersample": a.supersample, "bit_depth": a.bit_depth,
                       "noise": a.noise, "seed": a.seed, "full_scale": optics.i0 },
            "stress_map": { "file": "stress_map.csv", "points_per_side": a.map_points },
            "plots": ["stress_maps.png", "stress_maps.svg"],
        }))
    })();
    finish(out, result)
}
