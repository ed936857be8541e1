//! The quasi-static uniaxial stress–strain curve of a packing, and the Rankine–Hugoniot
//! shocks it implies (physics.md §5, continuum form; Gómez, Turner, van Hecke & Vitelli 2012).
//!
//! The packing is strained along one closed axis a by affine steps to compressive engineering
//! strains ε_k = 1 − L_a/L_a⁰ (positions, box and walls rescaled about the cell's lower
//! corner), each followed by a FIRE minimisation; σ_aa(ε_k) is the virial stress. The state is
//! restored afterwards: the step measures the packing, it does not change it.
//!
//! A steady shock that leaves the material behind it at ε_k moves, into material at rest at
//! ε = 0, at U_k = √((σ_aa(ε_k) − σ_aa(0))/(ρ ε_k)) behind a piston at u_p = ε_k U_k (mass:
//! u_p = U ε; momentum: Δσ = ρ U u_p), ρ the mass per cell volume. As ε → 0, U → √(M/ρ), the
//! longitudinal sound speed of the packing.
use super::cell::Cell;
use super::compress::{Deformation, compressed_axes, measure, rescale_to};
use super::contacts::contacts;
use super::fire::{FireOptions, FireReport, minimize};
use crate::{DemError, System};
use serde::Serialize;

/// One measured point of the curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StrainPoint {
    /// compressive engineering strain ε = 1 − L/L⁰ along the axis
    pub strain: f64,
    /// σ_aa along the axis [Pa] (compression positive)
    pub stress_pa: f64,
    /// σ_aa(ε) − σ_aa(0) [Pa]
    pub stress_change_pa: f64,
    /// pressure tr σ/D [Pa]
    pub pressure_pa: f64,
    /// packing fraction
    pub packing_fraction: f64,
    /// mean contacts per particle (every particle)
    pub coordination: f64,
    /// Rankine–Hugoniot piston speed u_p = ε U [m/s] of a shock to this strain (0 at ε = 0)
    pub rh_piston_speed_m_per_s: f64,
    /// Rankine–Hugoniot shock speed U [m/s] into the packing at rest (at ε = 0: the chord
    /// of the first strained point, the sound-speed limit)
    pub rh_shock_speed_m_per_s: f64,
    /// the minimisation at this strain (none at ε = 0)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fire: Option<FireReport>,
}

/// The measured curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrainCurveReport {
    /// the strained axis (0 = x)
    pub axis: usize,
    /// mass per cell volume of the unstrained packing ρ [kg/m³] (2-D: per area × thickness)
    pub density_kg_m3: f64,
    /// longitudinal sound speed √(M/ρ) from the first strained point [m/s]
    pub sound_speed_m_per_s: f64,
    /// the points, ε = 0 first
    pub points: Vec<StrainPoint>,
    /// FIRE steps over all points
    pub fire_steps: u64,
}

fn coordination<const D: usize>(sys: &System<D>) -> f64 {
    2.0 * contacts(sys).len() as f64 / sys.particles.len().max(1) as f64
}

/// Strains `sys` along `axis` to each of `strains` (strictly increasing, in (0, 0.5)),
/// minimising with `fire` at each, and restores the state. Errors name `strains` or the axis.
pub fn strain_curve<const D: usize>(
    sys: &mut System<D>,
    axis: usize,
    strains: &[f64],
    fire: &FireOptions,
) -> Result<StrainCurveReport, DemError> {
    check_strains(strains)?;
    let d = Deformation::Uniaxial(axis);
    let axes = compressed_axes(sys, d)?;
    let saved = sys.clone();
    let density = sys.particles.mass.iter().sum::<f64>() / Cell::of(sys).volume_m3();
    let (phi0, s0) = measure(sys, d);
    let mut points = vec![StrainPoint {
        strain: 0.0,
        stress_pa: s0,
        stress_change_pa: 0.0,
        pressure_pa: super::stats::pressure(sys),
        packing_fraction: phi0,
        coordination: coordination(sys),
        rh_piston_speed_m_per_s: 0.0,
        rh_shock_speed_m_per_s: 0.0,
        fire: None,
    }];
    let mut fire_steps = 0;
    let result = (|| {
        for &e in strains {
            let (phi, _) = measure(sys, d);
            rescale_to(sys, &axes, phi, phi0 / (1.0 - e))?;
            let r = minimize(sys, fire)?;
            fire_steps += r.steps;
            let (phi, s) = measure(sys, d);
            let ds = s - s0;
            let u = if ds > 0.0 {
                (ds / (density * e)).sqrt()
            } else {
                0.0
            };
            points.push(StrainPoint {
                strain: e,
                stress_pa: s,
                stress_change_pa: ds,
                pressure_pa: super::stats::pressure(sys),
                packing_fraction: phi,
                coordination: coordination(sys),
                rh_piston_speed_m_per_s: e * u,
                rh_shock_speed_m_per_s: u,
                fire: Some(r),
            });
        }
        Ok::<(), DemError>(())
    })();
    *sys = saved;
    result?;
    let c0 = points[1].rh_shock_speed_m_per_s;
    points[0].rh_shock_speed_m_per_s = c0;
    Ok(StrainCurveReport {
        axis,
        density_kg_m3: density,
        sound_speed_m_per_s: c0,
        points,
        fire_steps,
    })
}

/// Checks a list of strains: not empty, strictly increasing, each in (0, 0.5).
pub fn check_strains(strains: &[f64]) -> Result<(), DemError> {
    if strains.is_empty() {
        return Err(DemError::invalid(
            "strains",
            "no strains: give at least one in (0, 0.5)",
        ));
    }
    for (k, &e) in strains.iter().enumerate() {
        if !(e.is_finite() && e > 0.0 && e < 0.5) {
            return Err(DemError::invalid(
                "strains",
                format!("entry {k} is {e}; strains lie in (0, 0.5)"),
            ));
        }
        if k > 0 && e <= strains[k - 1] {
            return Err(DemError::invalid(
                "strains",
                format!(
                    "entry {k} ({e}) does not exceed entry {} ({}): strains must increase",
                    k - 1,
                    strains[k - 1]
                ),
            ));
        }
    }
    Ok(())
}

/// `n` strains spaced logarithmically from `first` to `last` (both in (0, 0.5), first < last).
pub fn log_strains(first: f64, last: f64, n: usize) -> Result<Vec<f64>, DemError> {
    if !(first > 0.0 && last > first && last < 0.5 && n >= 2) {
        return Err(DemError::invalid(
            "strains",
            format!("log:{first}:{last}:{n}: need 0 < first < last < 0.5 and at least 2 points"),
        ));
    }
    let (a, b) = (first.ln(), last.ln());
    Ok((0..n)
        .map(|k| (a + (b - a) * k as f64 / (n - 1) as f64).exp())
        .collect())
}
