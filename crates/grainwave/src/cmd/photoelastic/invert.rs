//! `grainwave photoelastic invert`: contact forces of one disk from its image.

use super::{OpticsArgs, arg_err, finish, positive};
use clap::{Args as ClapArgs, ValueEnum};
use grainwave_io::outdir::OutDir;
use grainwave_io::provenance::Provenance;
use grainwave_photoelastic::RimContact;
use grainwave_photoelastic::image::{Image, PixelGrid};
use grainwave_photoelastic::inverse::{Balance, InversionSetup, invert};
use grainwave_photoelastic::plots::inversion_figure;
use grainwave_photoelastic::render::{PlacedDisk, RenderOptions, render};
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq)]
pub enum BalanceKind {
    /// exact constraint (fit in the null space of the balance equations)
    Exact,
    /// penalty rows weighted by --balance-weight
    Penalty,
    /// no balance
    Free,
}

/// Arguments of `grainwave photoelastic invert`.
#[derive(ClapArgs, Debug)]
#[command(allow_negative_numbers = true)]
pub struct InvertArgs {
    /// The image (8- or 16-bit PNG; RGB is averaged to gray unless --light white-rgb).
    #[arg(long)]
    pub image: PathBuf,
    /// Disk centre X,Y in pixels from the image's top-left corner (pixel (c, r) spans
    /// [c, c+1) × [r, r+1)).
    #[arg(long, value_delimiter = ',', value_name = "X,Y", required = true, value_parser = crate::cmd::flags::finite)]
    pub centre_px: Vec<f64>,
    /// Disk radius in pixels.
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub radius_px: f64,
    /// Pixel size [m].
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub pixel_size: f64,
    /// Disk thickness L [m].
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub thickness: f64,
    /// Rim angles of the contacts [degrees], counter-clockwise from the image's +x (right),
    /// with y up (the image's rows run down).
    #[arg(long, value_delimiter = ',', required_unless_present = "contact_points_px", value_parser = crate::cmd::flags::finite)]
    pub contacts: Vec<f64>,
    /// Contact points instead of --contacts: X1,Y1,X2,Y2,… in pixels (as --centre-px); each
    /// must lie on the rim within --rim-tolerance.
    #[arg(long, value_delimiter = ',', conflicts_with = "contacts", value_parser = crate::cmd::flags::finite)]
    pub contact_points_px: Vec<f64>,
    /// How far a contact point may lie from the rim, as a fraction of the radius.
    #[arg(long, default_value_t = 0.05, value_parser = crate::cmd::flags::positive)]
    pub rim_tolerance: f64,
    #[command(flatten)]
    pub optics: OpticsArgs,
    /// How force balance enters.
    #[arg(long, value_enum, default_value_t = BalanceKind::Exact)]
    pub balance: BalanceKind,
    /// Weight of the penalty rows (--balance penalty).
    #[arg(long, default_value_t = 1.0, value_parser = crate::cmd::flags::positive)]
    pub balance_weight: f64,
    /// Fit pixels within this fraction of the radius.
    #[arg(long, default_value_t = 0.96, value_parser = crate::cmd::flags::fraction)]
    pub mask: f64,
    /// Sub-samples per pixel axis of the forward model.
    #[arg(long, default_value_t = 1, value_parser = crate::cmd::flags::count)]
    pub supersample: usize,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
}

pub(super) fn run_invert(a: InvertArgs) -> miette::Result<()> {
    let optics = a.optics.optics()?;
    let mut img = Image::read_png(&a.image)?;
    if img.channels == 3 && optics.channels() == 1 {
        img = img.to_gray();
    }
    let p = positive("--pixel-size", a.pixel_size)?;
    let rpx = positive("--radius-px", a.radius_px)?;
    let l = positive("--thickness", a.thickness)?;
    if a.centre_px.len() != 2 {
        return Err(arg_err(
            "--centre-px",
            format!("{} values", a.centre_px.len()),
            "needs X,Y",
            "e.g. --centre-px 60.5,61",
        ));
    }
    let (cx, cy) = (a.centre_px[0], a.centre_px[1]);
    if !(cx.is_finite() && cy.is_finite()) {
        return Err(arg_err(
            "--centre-px",
            format!("{cx},{cy}"),
            "must be finite",
            "give X,Y in pixels",
        ));
    }
    if cx - rpx < -0.5
        || cy - rpx < -0.5
        || cx + rpx > img.width as f64 + 0.5
        || cy + rpx > img.height as f64 + 0.5
    {
        return Err(arg_err(
            "--centre-px",
            format!("{cx},{cy} with radius {rpx} px"),
            &format!(
                "the disk does not lie inside the {} × {} image",
                img.width, img.height
            ),
            "check the centre and radius (pixels from the top-left corner)",
        ));
    }
    let grid = PixelGrid::new(0.0, 0.0, p, img.width, img.height)?;
    let balance = match a.balance {
        BalanceKind::Exact => Balance::Exact,
        BalanceKind::Penalty => Balance::Penalty {
            weight: positive("--balance-weight", a.balance_weight)?,
        },
        BalanceKind::Free => Balance::Free,
    };
    let angles: Vec<f64> = if a.contact_points_px.is_empty() {
        a.contacts.iter().map(|d| d.to_radians()).collect()
    } else {
        let v = &a.contact_points_px;
        if !v.len().is_multiple_of(2) {
            return Err(arg_err(
                "--contact-points-px",
                format!("{} values", v.len()),
                "needs X,Y pairs",
                "write X1,Y1,X2,Y2,… in pixels",
            ));
        }
        let tol = positive("--rim-tolerance", a.rim_tolerance)? * rpx;
        v.chunks(2)
            .enumerate()
            .map(|(k, xy)| {
                // image rows run down: y up is −(row)
                let c =
                    RimContact::at_point(k, (xy[0] - cx) * p, (cy - xy[1]) * p, rpx * p, tol * p, 0.0, 0.0)?;
                Ok(c.angle_rad)
            })
            .collect::<miette::Result<_>>()?
    };
    let setup = InversionSetup {
        mask_fraction: a.mask,
        balance,
        supersample: a.supersample,
        ..InversionSetup::new([cx * p, -cy * p], rpx * p, l, angles)
    };
    let out = OutDir::create(&a.out, a.overwrite)?;
    let result = (|| -> miette::Result<serde_json::Value> {
        let inv = invert(&img, &grid, &optics, &setup)?;
        // the fitted image and the residual (|fit − image|, full scale 0.25 I₀), inside the mask
        let disk = inv.disk(setup.radius_m, l)?;
        let fit = render(
            &[PlacedDisk {
                centre_m: setup.centre_m,
                disk,
            }],
            &optics,
            &grid,
            &RenderOptions {
                supersample: a.supersample,
            },
        )?;
        fit.write_png(&out.file("fit.png"), 8, optics.i0)?;
        inversion_figure(
            &img.to_gray(),
            &fit.to_gray(),
            &grid,
            setup.centre_m,
            setup.radius_m,
            setup.mask_fraction,
        )
        .save(out.path(), "inversion")?;
        let mut res = fit.clone();
        for (r, v) in res.data.iter_mut().zip(&img.data) {
            *r = (*r - v).abs();
        }
        res.write_png(&out.file("residual.png"), 8, 0.25 * optics.i0)?;
        grainwave_io::atomic::write_with(&out.file("forces.csv"), |w| {
            writeln!(
                w,
                "contact,angle_deg,normal_n,tangential_n,magnitude_n,alpha_deg,sigma_normal_n,sigma_tangential_n,sigma_magnitude_n,sigma_alpha_deg"
            )?;
            for (k, c) in inv.contacts.iter().enumerate() {
                writeln!(
                    w,
                    "{k},{},{:e},{:e},{:e},{},{:e},{:e},{:e},{}",
                    c.angle_rad.to_degrees(),
                    c.normal_n,
                    c.tangential_n,
                    c.magnitude_n,
                    c.alpha_rad.to_degrees(),
                    c.sigma_normal_n,
                    c.sigma_tangential_n,
                    c.sigma_magnitude_n,
                    c.sigma_alpha_rad.to_degrees()
                )?;
            }
            Ok(())
        })?;
        Ok(json!({
            "command": "photoelastic invert",
            "provenance": Provenance::current(),
            "image": a.image,
            "setup": setup,
            "optics": optics,
            "result": inv,
            "files": ["forces.csv", "fit.png", "residual.png", "inversion.png", "inversion.svg"],
        }))
    })();
    let converged = result
        .as_ref()
        .ok()
        .and_then(|v| v["result"]["converged"].as_bool());
    finish(out, result)?;
    if converged == Some(false) {
        eprintln!("warning: the fit did not report convergence; see summary.json");
    }
    Ok(())
}
