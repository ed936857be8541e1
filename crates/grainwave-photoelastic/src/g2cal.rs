//! Calibration of G² against force on rendered, diametrically loaded disks (PeGS `joG2cal`:
//! synthetic images over a force range; here with our fringe value, radius, pixel size,
//! polariscope and G² variant).
//!
//! G² grows like F⁴ well below the first fringe (I ∝ N², ∇I ∝ N²), is close to linear over
//! an intermediate range, and saturates once fringes approach the pixel size. The
//! calibration reports the whole curve and its *linear range*: the widest (in log F) run of
//! consecutive sample forces over which the least-squares line G² = a + b·F deviates from
//! every point by at most `tolerance` relative, and over which G² at least doubles (a flat,
//! saturated stretch is straight but measures nothing).

use crate::disk::LoadedDisk;
use crate::error::{PhotoelasticError, Result, positive};
use crate::g2::{G2Variant, particle_g2};
use crate::image::PixelGrid;
use crate::optics::Optics;
use crate::render::{RenderOptions, render_disk};
use rayon::prelude::*;

/// Settings of a calibration.
#[derive(Debug, Clone, serde::Serialize)]
pub struct G2CalibrationSetup {
    /// disk radius [m]
    pub radius_m: f64,
    /// disk thickness [m]
    pub thickness_m: f64,
    /// pixel size [m]
    pub pixel_m: f64,
    /// the forces to render [N], increasing
    pub forces_n: Vec<f64>,
    /// G² variant
    pub variant: G2Variant,
    /// mask radius as a fraction of R
    pub mask_fraction: f64,
    /// rendering options
    pub render: RenderOptions,
    /// relative tolerance of the linear range
    pub tolerance: f64,
}

/// A straight line fitted over part of the curve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LinearRange {
    /// smallest force of the range [N]
    pub force_min_n: f64,
    /// largest force of the range [N]
    pub force_max_n: f64,
    /// number of calibration points in it
    pub points: usize,
    /// slope b of G² = a + b·F [1/(px² N)]
    pub slope_per_n: f64,
    /// intercept a
    pub intercept: f64,
    /// slope of the line through the origin over the same points (pepe's convention)
    pub slope_through_origin_per_n: f64,
    /// largest relative deviation of a point from the line a + b·F
    pub max_relative_deviation: f64,
}

/// The calibration curve and its linear range.
#[derive(Debug, Clone, serde::Serialize)]
pub struct G2Calibration {
    /// the settings
    pub setup: G2CalibrationSetup,
    /// the forces [N]
    pub forces_n: Vec<f64>,
    /// mean G² per force
    pub g2: Vec<f64>,
    /// fringe order at the disk centre per force, N = 8F/(πD f_σ)
    pub centre_fringe_order: Vec<f64>,
    /// the linear range, if at least three consecutive points are linear within tolerance
    pub linear: Option<LinearRange>,
}

impl G2Calibration {
    /// Force [N] from a measured G² by linear interpolation on the curve, while the curve is
    /// increasing; `None` outside the calibrated range.
    pub fn force_from_g2(&self, g2: f64) -> Option<f64> {
        let n = self.g2.len();
        for k in 1..n {
            if self.g2[k] <= self.g2[k - 1] {
                return None; // stopped increasing before reaching g2
            }
            if g2 >= self.g2[k - 1] && g2 <= self.g2[k] {
                let t = (g2 - self.g2[k - 1]) / (self.g2[k] - self.g2[k - 1]);
                return Some(self.forces_n[k - 1] + t * (self.forces_n[k] - self.forces_n[k - 1]));
            }
        }
        None
    }
}

/// Logarithmically spaced forces from `f_min` to `f_max` [N], `n` ≥ 2 points.
pub fn log_forces(f_min: f64, f_max: f64, n: usize) -> Result<Vec<f64>> {
    positive("minimum force", f_min)?;
    positive("maximum force", f_max)?;
    if f_max <= f_min || n < 2 {
        return Err(PhotoelasticError::arg(
            "forces",
            format!("{f_min}..{f_max} N in {n} points"),
            "needs f_max > f_min and at least 2 points",
            "e.g. --force-min 0.01 --force-max 10 --points 40",
        ));
    }
    let r = (f_max / f_min).ln();
    Ok((0..n)
        .map(|k| f_min * (r * k as f64 / (n - 1) as f64).exp())
        .collect())
}

/// Renders a diametric disk at each force and measures its G².
pub fn calibrate(setup: &G2CalibrationSetup, optics: &Optics) -> Result<G2Calibration> {
    positive("radius", setup.radius_m)?;
    positive("thickness", setup.thickness_m)?;
    positive("pixel size", setup.pixel_m)?;
    positive("tolerance", setup.tolerance)?;
    if setup.forces_n.len() < 3 || setup.forces_n.windows(2).any(|w| w[1] <= w[0]) {
        return Err(PhotoelasticError::arg(
            "forces",
            format!("{} values", setup.forces_n.len()),
            "a calibration needs at least 3 increasing forces",
            "give an increasing list of forces",
        ));
    }
    // square grid of whole pixels covering the disk plus two pixels
    let pixels = (2.0 * setup.radius_m / setup.pixel_m).ceil() as usize + 4;
    if pixels > 8192 {
        return Err(PhotoelasticError::arg(
            "pixel size",
            setup.pixel_m,
            format!("gives {pixels} pixels across the disk"),
            "use a pixel size of at least 2R/8000",
        ));
    }
    let side = pixels as f64 * setup.pixel_m;
    let grid = PixelGrid::square(0.0, 0.0, side, pixels)?;
    let g2: Vec<f64> = setup
        .forces_n
        .par_iter()
        .map(|&f| -> Result<f64> {
            let disk = LoadedDisk::diametric(setup.radius_m, setup.thickness_m, f)?;
            let img = render_disk(&disk, optics, &grid, &setup.render)?.to_gray();
            Ok(particle_g2(
                &img,
                &grid,
                [0.0, 0.0],
                setup.radius_m,
                setup.mask_fraction,
                setup.variant,
                optics.i0,
            )?
            .mean)
        })
        .collect::<Result<_>>()?;
    let d = 2.0 * setup.radius_m;
    let centre_fringe_order = setup
        .forces_n
        .iter()
        .map(|f| 8.0 * f / (std::f64::consts::PI * d * optics.fringe.n_per_m))
        .collect();
    let linear = linear_range(&setup.forces_n, &g2, setup.tolerance);
    Ok(G2Calibration {
        setup: setup.clone(),
        forces_n: setup.forces_n.clone(),
        g2,
        centre_fringe_order,
        linear,
    })
}

/// Least-squares line y = a + b·x over the points.
fn fit_line(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let b = sxy / sxx;
    (my - b * mx, b)
}

/// The widest run (in log x) of ≥ 3 consecutive points fitted by a line within `tol`.
pub fn linear_range(x: &[f64], y: &[f64], tol: f64) -> Option<LinearRange> {
    let n = x.len();
    let mut best: Option<(f64, LinearRange)> = None;
    for a in 0..n {
        for b in (a + 2)..n {
            let (xs, ys) = (&x[a..=b], &y[a..=b]);
            // a useful range: positive values that at least double across it
            if ys.iter().any(|&v| v <= 0.0) || y[b] < 2.0 * y[a] {
                continue;
            }
            let (ic, sl) = fit_line(xs, ys);
            let dev = xs
                .iter()
                .zip(ys)
                .map(|(&u, &v)| ((ic + sl * u) - v).abs() / v)
                .fold(0.0, f64::max);
            if dev > tol || sl <= 0.0 {
                continue;
            }
            let width = (x[b] / x[a]).ln();
            if best.as_ref().is_none_or(|(w, _)| width > *w) {
                let sto = xs.iter().zip(ys).map(|(u, v)| u * v).sum::<f64>()
                    / xs.iter().map(|u| u * u).sum::<f64>();
                best = Some((
                    width,
                    LinearRange {
                        force_min_n: x[a],
                        force_max_n: x[b],
                        points: b - a + 1,
                        slope_per_n: sl,
                        intercept: ic,
                        slope_through_origin_per_n: sto,
                        max_relative_deviation: dev,
                    },
                ));
            }
        }
    }
    best.map(|b| b.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_range_finds_the_straight_part() {
        // y = x⁴ below 1, linear 2x − 1 from 1 to 10, constant above
        let x = log_forces(0.1, 100.0, 31).unwrap();
        let y: Vec<f64> = x
            .iter()
            .map(|&v| {
                if v < 1.0 {
                    v.powi(4)
                } else if v <= 10.0 {
                    2.0 * v - 1.0
                } else {
                    19.0
                }
            })
            .collect();
        let l = linear_range(&x, &y, 0.01).unwrap();
        assert!(l.force_min_n >= 0.99 && l.force_min_n < 1.3, "{l:?}");
        assert!(l.force_max_n <= 10.01 && l.force_max_n > 7.0, "{l:?}");
        assert!((l.slope_per_n - 2.0).abs() < 1e-9 && (l.intercept + 1.0).abs() < 1e-9);
    }
}
