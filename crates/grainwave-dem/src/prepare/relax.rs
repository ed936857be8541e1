//! Relaxation protocols: tapping and cyclic compression.
//!
//! The thesis relaxed its packings "by tapping … and by cyclic compression by hand. Around
//! 20 load cycles were performed" (§2.3.1), because unrelaxed packings gave inconsistent
//! first experiments.
//!
//! - [`tap`]: each tap gives every free particle the same velocity `speed` against gravity
//!   (the container struck from below: a flight height v²/2|g|), then lets the packing settle
//!   ([`super::deposit::settle`]).
//! - [`cycle_affine`]: each cycle compresses the cell affinely by the volumetric strain
//!   `strain`, minimises (FIRE), returns to the starting cell and minimises again.
//! - [`cycle_walls`]: each cycle drives the named walls as servos to a high force, then
//!   back to a low force ([`super::compress::compress_walls`]).
use super::compress::{Deformation, WallCompressOptions, compress_walls, compressed_axes, measure};
use super::deposit::{SettleOptions, SettleReport, gravity_direction, settle};
use super::fire::{FireOptions, minimize};
use crate::{DemError, System};

/// One tap.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Tap {
    /// the settling after it
    pub settle: SettleReport,
    /// packing fraction after it
    pub packing_fraction: f64,
}

/// Taps the packing `taps` times with the kick `speed_m_per_s` against gravity.
pub fn tap<const D: usize>(
    sys: &mut System<D>,
    taps: usize,
    speed_m_per_s: f64,
    settle_opts: &SettleOptions,
) -> Result<Vec<Tap>, DemError> {
    if !(speed_m_per_s.is_finite() && speed_m_per_s > 0.0) {
        return Err(DemError::invalid(
            "speed",
            format!("{speed_m_per_s} m/s; the tap speed must be > 0"),
        ));
    }
    let Some((g, ghat)) = gravity_direction(sys) else {
        return Err(DemError::invalid(
            "gravity",
            "tapping needs gravity: give [gravity] vector",
        ));
    };
    let mut out = Vec::with_capacity(taps);
    for _ in 0..taps {
        let p = &mut sys.particles;
        for i in 0..p.len() {
            if p.inv_mass[i] == 0.0 {
                continue;
            }
            for c in 0..D {
                p.vel[c][i] -= speed_m_per_s * ghat[c];
            }
        }
        let mut o = *settle_opts;
        // at least the flight there and back
        o.min_time_s = Some(o.min_time_s.unwrap_or(0.0).max(2.0 * speed_m_per_s / g));
        let s = settle(sys, &o)?;
        out.push(Tap {
            settle: s,
            packing_fraction: measure(sys, Deformation::Isotropic).0,
        });
    }
    Ok(out)
}

/// One load cycle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Cycle {
    /// packing fraction at the loaded end
    pub loaded_packing_fraction: f64,
    /// pressure at the loaded end [Pa] (σ_aa for uniaxial cycles, or the wall force for walls [N])
    pub loaded_pressure: f64,
    /// packing fraction after unloading
    pub unloaded_packing_fraction: f64,
    /// pressure after unloading [Pa] (or wall force [N])
    pub unloaded_pressure: f64,
}

/// Cyclic affine compression by the volumetric strain `strain` (ΔV/V), `cycles` times.
pub fn cycle_affine<const D: usize>(
    sys: &mut System<D>,
    cycles: usize,
    strain: f64,
    deformation: Deformation,
    fire: &FireOptions,
) -> Result<Vec<Cycle>, DemError> {
    if !(strain.is_finite() && strain > 0.0 && strain < 0.5) {
        return Err(DemError::invalid(
            "strain",
            format!("{strain}; it must lie in (0, 0.5)"),
        ));
    }
    let axes = compressed_axes(sys, deformation)?;
    let mut out = Vec::with_capacity(cycles);
    for _ in 0..cycles {
        let (phi0, _) = measure(sys, deformation);
        super::compress::rescale_to(sys, &axes, phi0, phi0 / (1.0 - strain))?;
        minimize(sys, fire)?;
        let (phi_l, p_l) = measure(sys, deformation);
        super::compress::rescale_to(sys, &axes, phi_l, phi0)?;
        minimize(sys, fire)?;
        let (phi_u, p_u) = measure(sys, deformation);
        out.push(Cycle {
            loaded_packing_fraction: phi_l,
            loaded_pressure: p_l,
            unloaded_packing_fraction: phi_u,
            unloaded_pressure: p_u,
        });
    }
    Ok(out)
}

/// Cyclic servo-wall loading between `high` and `low` forces [N] per wall, `cycles` times.
pub fn cycle_walls<const D: usize>(
    sys: &mut System<D>,
    cycles: usize,
    high: &WallCompressOptions,
    low_force_n: &[f64],
) -> Result<Vec<Cycle>, DemError> {
    if low_force_n.len() != high.target_force_n.len()
        || low_force_n
            .iter()
            .zip(&high.target_force_n)
            .any(|(l, h)| !(*l > 0.0 && l < h))
    {
        return Err(DemError::invalid(
            "low",
            "the unloaded force must be > 0 and below the loaded one, for every wall",
        ));
    }
    let mut low = high.clone();
    low.target_force_n = low_force_n.to_vec();
    let mut out = Vec::with_capacity(cycles);
    for _ in 0..cycles {
        let a = compress_walls(sys, high)?;
        let b = compress_walls(sys, &low)?;
        out.push(Cycle {
            loaded_packing_fraction: a.packing_fraction,
            loaded_pressure: a.forces_n.iter().sum(),
            unloaded_packing_fraction: b.packing_fraction,
            unloaded_pressure: b.forces_n.iter().sum(),
        });
    }
    Ok(out)
}
