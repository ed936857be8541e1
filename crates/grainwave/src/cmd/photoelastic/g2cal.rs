//! `grainwave photoelastic g2cal`: G² against force on rendered disks.

use super::{OpticsArgs, finish, positive};
use clap::{Args as ClapArgs, ValueEnum};
use grainwave_io::outdir::OutDir;
use grainwave_io::provenance::Provenance;
use grainwave_photoelastic::g2::G2Variant;
use grainwave_photoelastic::g2cal::{G2CalibrationSetup, calibrate, log_forces};
use grainwave_photoelastic::plots::g2_calibration_figure;
use grainwave_photoelastic::render::RenderOptions;
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum VariantKind {
    /// (g₁²/4 + g₂²/4 + g₃²/8 + g₄²/8)/4 ≈ ½|∇I|² (Daniels lab, pepe)
    Daniels4,
    /// g₁²/4 + g₂²/4 ≈ |∇I|² (PeGS, MATLAB gradient)
    Gradient,
}

/// Arguments of `grainwave photoelastic g2cal`.
#[derive(ClapArgs, Debug)]
#[command(allow_negative_numbers = true)]
pub struct G2calArgs {
    /// Disk radius R [m].
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub radius: f64,
    /// Disk thickness L [m].
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub thickness: f64,
    #[command(flatten)]
    pub optics: OpticsArgs,
    /// Pixel size [m].
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub pixel_size: f64,
    /// Smallest force [N].
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub force_min: f64,
    /// Largest force [N].
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub force_max: f64,
    /// Number of forces (log-spaced).
    #[arg(long, default_value_t = 40, value_parser = crate::cmd::flags::count2)]
    pub points: usize,
    /// G² variant.
    #[arg(long, value_enum, default_value_t = VariantKind::Daniels4)]
    pub variant: VariantKind,
    /// Mask radius as a fraction of R.
    #[arg(long, default_value_t = 0.96, value_parser = crate::cmd::flags::fraction)]
    pub mask: f64,
    /// Relative tolerance of the linear range.
    #[arg(long, default_value_t = 0.05, value_parser = crate::cmd::flags::positive)]
    pub tolerance: f64,
    /// Sub-samples per pixel axis.
    #[arg(long, default_value_t = 2, value_parser = crate::cmd::flags::count)]
    pub supersample: usize,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
}

pub(super) fn run_g2cal(a: G2calArgs) -> miette::Result<()> {
    let optics = a.optics.optics()?;
    let forces = log_forces(
        positive("--force-min", a.force_min)?,
        positive("--force-max", a.force_max)?,
        a.points,
    )?;
    let setup = G2CalibrationSetup {
        radius_m: positive("--radius", a.radius)?,
        thickness_m: positive("--thickness", a.thickness)?,
        pixel_m: positive("--pixel-size", a.pixel_size)?,
        forces_n: forces,
        variant: match a.variant {
            VariantKind::Daniels4 => G2Variant::Daniels4,
            VariantKind::Gradient => G2Variant::Gradient,
        },
        mask_fraction: a.mask,
        render: RenderOptions {
            supersample: a.supersample,
        },
        tolerance: positive("--tolerance", a.tolerance)?,
    };
    let out = OutDir::create(&a.out, a.overwrite)?;
    let result = (|| -> miette::Result<serde_json::Value> {
        let cal = calibrate(&setup, &optics)?;
        grainwave_io::atomic::write_with(&out.file("g2_curve.csv"), |w| {
            writeln!(w, "force_n,g2,centre_fringe_order")?;
            for k in 0..cal.forces_n.len() {
                writeln!(
                    w,
                    "{:e},{:e},{:e}",
                    cal.forces_n[k], cal.g2[k], cal.centre_fringe_order[k]
                )?;
            }
            Ok(())
        })?;
        g2_calibration_figure(&cal).save(out.path(), "g2_calibration")?;
        Ok(json!({
            "command": "photoelastic g2cal",
            "provenance": Provenance::current(),
            "optics": optics,
            "setup": setup,
            "linear_range": cal.linear,
            "curve": "g2_curve.csv",
            "g2_units": "1/px², intensities relative to I₀",
            "plots": ["g2_calibration.png", "g2_calibration.svg"],
        }))
    })();
    finish(out, result)
}
