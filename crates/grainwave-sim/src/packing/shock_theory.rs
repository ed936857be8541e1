//! Theory beside a piston-driven front in a packing: the Rankine–Hugoniot shock of the
//! packing's own measured uniaxial stress–strain curve (physics.md §5, continuum form;
//! [`grainwave_theory::shock::StressStrainCurve`]), U² = Δσ/(ρΔε), Δε = u_p/U.
use crate::RunError;
use crate::scenario::Loaded;
use grainwave_dem::{System, WallMotion};
use grainwave_io::state::stress_strain::StressStrain;
use grainwave_theory::shock::StressStrainCurve;
use std::path::PathBuf;

/// The prediction for one run.
#[derive(Debug, Clone, PartialEq)]
pub struct ShockPrediction {
    /// the curve file
    pub curve: PathBuf,
    /// piston speed u_p [m/s]
    pub piston_speed_m_per_s: f64,
    /// U [m/s], or why there is none
    pub speed_m_per_s: Result<f64, String>,
    /// ε behind the front
    pub strain_behind: Option<f64>,
    /// σ_aa behind the front [Pa]
    pub stress_behind_pa: Option<f64>,
}

fn curve_path(l: &Loaded) -> Result<Option<PathBuf>, RunError> {
    let Some(name) = l.scenario.front.as_ref().and_then(|f| f.stress_strain.clone()) else {
        return Ok(None);
    };
    let base = l.base_dir();
    if name != "auto" {
        return Ok(Some(base.join(name)));
    }
    let file = l
        .scenario
        .particles
        .as_ref()
        .and_then(|p| p.file.clone())
        .ok_or_else(|| {
            l.error_at(
                "front.stress_strain",
                "\"auto\" looks next to particles.file, and there is none: give the curve's path",
            )
        })?;
    let p = base.join(file);
    Ok(Some(p.with_extension("").join("stress_strain.csv")))
}

/// The piston speed of the front's wall: a velocity wall moving in along its normal.
fn piston_speed<const D: usize>(l: &Loaded, sys: &System<D>) -> Result<f64, RunError> {
    let name = l.scenario.front.as_ref().and_then(|f| f.wall.clone()).ok_or_else(|| {
        l.error_at(
            "front.stress_strain",
            "the Rankine–Hugoniot theory needs the front's source to be a piston: give front.wall (a velocity wall)",
        )
    })?;
    let w = sys
        .walls
        .iter()
        .find(|w| w.name == name)
        .ok_or_else(|| l.error_at("front.wall", format!("no wall named \"{name}\"")))?;
    match &w.motion {
        WallMotion::Velocity { velocity } => {
            let u: f64 = -(0..D).map(|c| velocity[c] * w.normal[c]).sum::<f64>();
            if u > 0.0 {
                Ok(u)
            } else {
                Err(l
                    .error_at(
                        "front.stress_strain",
                        format!("wall \"{name}\" moves out of the packing (u·n = {:e} m/s): a piston moves in", -u),
                    )
                    .into())
            }
        }
        _ => Err(l
            .error_at(
                "front.stress_strain",
                format!("wall \"{name}\" is not a velocity wall: the Rankine–Hugoniot theory is for a piston at constant speed"),
            )
            .into()),
    }
}

/// The prediction for `sys`'s piston, when `[front] stress_strain` is given. A missing or bad
/// curve file is an error naming the key and the file; a piston too fast for the table is a
/// prediction without a speed (the reason in its place).
pub fn predict<const D: usize>(l: &Loaded, sys: &System<D>) -> Result<Option<ShockPrediction>, RunError> {
    let Some(path) = curve_path(l)? else {
        return Ok(None);
    };
    let u_p = piston_speed(l, sys)?;
    let curve = StressStrain::read(&path).map_err(|e| {
        l.error_at(
            "front.stress_strain",
            format!("{e} (write it with a strain_curve step: grainwave prepare … --out state.npz gives state/stress_strain.csv)"),
        )
    })?;
    let table = StressStrainCurve::new(&curve.strain(), &curve.stress_pa())
        .map_err(|e| l.error_at("front.stress_strain", format!("{}: {e}", path.display())))?;
    let shock = table.shock(curve.density_kg_m3, 0.0, u_p);
    Ok(Some(ShockPrediction {
        curve: path,
        piston_speed_m_per_s: u_p,
        speed_m_per_s: shock
            .as_ref()
            .map(|s| s.lab_speed_m_per_s)
            .map_err(|e| e.to_string()),
        strain_behind: shock.as_ref().ok().map(|s| s.strain_behind),
        stress_behind_pa: shock.as_ref().ok().map(|s| s.stress_behind_pa),
    }))
}
