//! `grainwave photoelastic`: disk stresses and polariscope images, simulation frames rendered
//! as polariscope movies, G² calibration, and contact forces from an image.
//!
//! Subcommands: `disk`, `render`, `invert`, `g2cal`. See docs/photoelastic.md.

use clap::{Args as ClapArgs, Subcommand, ValueEnum};
use grainwave_io::outdir::OutDir;
use grainwave_photoelastic::{FringeValue, Light, Optics, PhotoelasticError, Polariscope};

mod disk;
mod g2cal;
mod invert;
mod render;

pub use disk::DiskArgs;
pub use g2cal::G2calArgs;
pub use invert::InvertArgs;
pub use render::RenderArgs;

/// Arguments of `grainwave photoelastic`.
#[derive(ClapArgs, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub command: Sub,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Sub {
    /// Render one loaded disk as the camera sees it, with σ₁, σ₂ and σ₁ − σ₂ maps.
    Disk(Box<DiskArgs>),
    /// Render a force-network folder (simulation frames) as a polariscope movie.
    Render(Box<RenderArgs>),
    /// Fit the contact forces of one disk to a polariscope image (Levenberg–Marquardt).
    Invert(Box<InvertArgs>),
    /// Calibrate G² against force on rendered, diametrically loaded disks.
    G2cal(Box<G2calArgs>),
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum PolariscopeKind {
    /// circular, dark field: I = I₀ sin²(α/2)
    Dark,
    /// circular, bright field: I = I₀ cos²(α/2)
    Bright,
    /// plane, crossed: I = I₀ sin²(2θ) sin²(α/2)
    Plane,
    /// plane, parallel polariser and analyser
    PlaneParallel,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum LightKind {
    /// monochromatic at --wavelength
    Mono,
    /// gray mean of nine lines 440–650 nm
    WhiteGray,
    /// RGB, three lines per channel
    WhiteRgb,
}

/// The material and the polariscope (shared by all subcommands).
#[derive(ClapArgs, Debug, Clone)]
pub struct OpticsArgs {
    /// Material fringe value f_σ = λ/C [N/m per fringe] at --wavelength.
    #[arg(long, value_name = "F_SIGMA", conflicts_with = "strain_optic", value_parser = crate::cmd::flags::positive)]
    pub fringe_value: Option<f64>,
    /// Strain-optic coefficient K (with --young, --poisson): f_σ = λE/(n·K(1+ν)).
    #[arg(long, value_name = "K", requires_all = ["young", "poisson"], value_parser = crate::cmd::flags::positive)]
    pub strain_optic: Option<f64>,
    /// Young's modulus E [Pa] (with --strain-optic).
    #[arg(long, value_name = "E", value_parser = crate::cmd::flags::positive)]
    pub young: Option<f64>,
    /// Poisson's ratio ν (with --strain-optic).
    #[arg(long, value_name = "NU", value_parser = crate::cmd::flags::poisson_ratio)]
    pub poisson: Option<f64>,
    /// Passes n of the light through the material for --strain-optic: 2 is physics.md §7's
    /// f_σ = λE/(2K(1+ν)) (reflection convention), 1 a single transmission pass.
    #[arg(long, default_value_t = 2, value_parser = crate::cmd::flags::count_u32)]
    pub passes: u32,
    /// Wavelength λ [m] of the light (and of --fringe-value).
    #[arg(long, value_name = "LAMBDA", default_value_t = 550e-9, value_parser = crate::cmd::flags::positive)]
    pub wavelength: f64,
    /// Polariscope arrangement.
    #[arg(long, value_enum, default_value_t = PolariscopeKind::Dark)]
    pub polariscope: PolariscopeKind,
    /// Polariser axis angle from +x [degrees] (plane polariscopes).
    #[arg(long, default_value_t = 0.0, value_parser = crate::cmd::flags::finite)]
    pub polariser_angle: f64,
    /// Light: monochromatic, or white as gray or RGB (f_σ scales with λ).
    #[arg(long, value_enum, default_value_t = LightKind::Mono)]
    pub light: LightKind,
    /// Incoming intensity I₀ (1 = white in the images).
    #[arg(long, default_value_t = 1.0, value_parser = crate::cmd::flags::positive)]
    pub i0: f64,
}

pub(super) fn arg_err(flag: &str, value: impl std::fmt::Display, why: &str, help: &str) -> miette::Report {
    PhotoelasticError::arg(flag, value, why, help).into()
}

pub(super) fn positive(flag: &str, v: f64) -> miette::Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(arg_err(
            flag,
            v,
            "must be a finite number > 0",
            "give a positive value in SI units",
        ))
    }
}

pub(super) fn non_negative(flag: &str, v: f64) -> miette::Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(arg_err(
            flag,
            v,
            "must be a finite number ≥ 0",
            "give a non-negative value in SI units",
        ))
    }
}

impl OpticsArgs {
    pub(super) fn optics(&self) -> miette::Result<Optics> {
        let lambda = positive("--wavelength", self.wavelength)?;
        let fringe = match (self.fringe_value, self.strain_optic) {
            (Some(f), None) => {
                positive("--fringe-value", f)?;
                FringeValue::new(f, lambda)?
            }
            (None, Some(k)) => {
                let k = positive("--strain-optic", k)?;
                let e = positive("--young", self.young.unwrap_or(f64::NAN))?;
                let nu = self.poisson.unwrap_or(f64::NAN);
                FringeValue::from_strain_optic(k, e, nu, lambda, self.passes)?
            }
            _ => {
                return Err(arg_err(
                    "--fringe-value",
                    "missing",
                    "the material's optical sensitivity is needed",
                    "give --fringe-value F_SIGMA [N/m], or --strain-optic K --young E --poisson NU",
                ));
            }
        };
        let pol = self.polariser_angle;
        if !pol.is_finite() {
            return Err(arg_err(
                "--polariser-angle",
                pol,
                "must be finite",
                "give degrees",
            ));
        }
        let polariscope = match self.polariscope {
            PolariscopeKind::Dark => Polariscope::DarkCircular,
            PolariscopeKind::Bright => Polariscope::BrightCircular,
            PolariscopeKind::Plane => Polariscope::CrossedPlane {
                polariser_rad: pol.to_radians(),
            },
            PolariscopeKind::PlaneParallel => Polariscope::ParallelPlane {
                polariser_rad: pol.to_radians(),
            },
        };
        let light = match self.light {
            LightKind::Mono => Light::monochromatic(lambda)?,
            LightKind::WhiteGray => Light::white_gray(),
            LightKind::WhiteRgb => Light::white_rgb(),
        };
        Ok(Optics {
            fringe,
            polariscope,
            light,
            i0: positive("--i0", self.i0)?,
        })
    }
}

pub(super) fn finish(out: OutDir, result: miette::Result<serde_json::Value>) -> miette::Result<()> {
    match result {
        Ok(summary) => {
            grainwave_io::json::write_pretty(&out.file("summary.json"), &summary)?;
            let path = out.commit()?;
            eprintln!("wrote {}", path.display());
            Ok(())
        }
        Err(e) => {
            let _ = out.fail(&format!("{e:?}"));
            Err(e)
        }
    }
}

/// Runs `grainwave photoelastic`.
pub fn run(args: Args) -> miette::Result<()> {
    match args.command {
        Sub::Disk(a) => disk::run_disk(*a),
        Sub::Render(a) => render::run_render(*a),
        Sub::Invert(a) => invert::run_invert(*a),
        Sub::G2cal(a) => g2cal::run_g2cal(*a),
    }
}
