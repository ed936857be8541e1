//! G², the mean squared intensity gradient per particle (Howell, Behringer & Veje 1999;
//! Daniels lab `gsquare.m`; `../shared/reference/analysis-anchors.md` §5.2).
//!
//! Intensities are taken relative to I₀ (so G² does not depend on the camera gain) and
//! differences are per pixel. Two variants, which differ by a constant factor:
//!
//! - [`G2Variant::Daniels4`] (default): four central differences
//!   g₁ = I(y, x−1) − I(y, x+1), g₂ = I(y−1, x) − I(y+1, x),
//!   g₃ = I(y−1, x+1) − I(y+1, x−1), g₄ = I(y+1, x+1) − I(y−1, x−1), and per pixel
//!   G² = (g₁²/4 + g₂²/4 + g₃²/8 + g₄²/8)/4 (the /4 applied per pixel, as pepe does;
//!   `gsquare.m` applies it to the sum and divides by an off-by-one pixel count). For a smooth
//!   field this is ½|∇I|² (in 1/px²).
//! - [`G2Variant::Gradient`]: PeGS's MATLAB `gradient`, G² = g₁²/4 + g₂²/4 = |∇I|²:
//!   twice `Daniels4`.
//!
//! The particle mean is over the pixels whose whole 3 × 3 stencil lies within
//! `mask_fraction`·R of the centre (PeGS masks at 0.96 R), so the disk edge does not enter.
//! A calibration constant is only valid for the same variant, mask, pixel size and I₀.

use crate::error::{PhotoelasticError, Result, positive};
use crate::image::{Image, PixelGrid};

/// Which finite-difference form of G².
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum G2Variant {
    /// (g₁²/4 + g₂²/4 + g₃²/8 + g₄²/8)/4 ≈ ½|∇I|²
    #[default]
    Daniels4,
    /// g₁²/4 + g₂²/4 ≈ |∇I|²
    Gradient,
}

impl G2Variant {
    /// Per-pixel G² at interior pixel (`c`, `r`) of channel 0 of `img`, intensities divided
    /// by `i0`.
    #[inline]
    pub fn at(&self, img: &Image, c: usize, r: usize, i0: f64) -> f64 {
        let i = |cc: usize, rr: usize| img.get(cc, rr, 0) / i0;
        let g1 = i(c - 1, r) - i(c + 1, r);
        let g2 = i(c, r - 1) - i(c, r + 1);
        match self {
            G2Variant::Gradient => 0.25 * (g1 * g1 + g2 * g2),
            G2Variant::Daniels4 => {
                let g3 = i(c + 1, r - 1) - i(c - 1, r + 1);
                let g4 = i(c + 1, r + 1) - i(c - 1, r - 1);
                0.25 * (0.25 * g1 * g1 + 0.25 * g2 * g2 + 0.125 * g3 * g3 + 0.125 * g4 * g4)
            }
        }
    }
}

/// The G² of one particle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ParticleG2 {
    /// mean G² over the mask [1/px², intensity relative to I₀]
    pub mean: f64,
    /// pixels in the mask
    pub pixels: usize,
}

/// Mean G² of the particle centred at `centre_m` with `radius_m` in `img` (gray; channel 0
/// of a colour image is used — convert with [`Image::to_gray`] first for a channel mean).
pub fn particle_g2(
    img: &Image,
    grid: &PixelGrid,
    centre_m: [f64; 2],
    radius_m: f64,
    mask_fraction: f64,
    variant: G2Variant,
    i0: f64,
) -> Result<ParticleG2> {
    positive("radius", radius_m)?;
    positive("I0", i0)?;
    if !(mask_fraction > 0.0 && mask_fraction <= 1.0) {
        return Err(PhotoelasticError::arg(
            "mask fraction",
            mask_fraction,
            "must be in (0, 1]",
            "give the masked radius as a fraction of R, e.g. 0.96",
        ));
    }
    if img.width != grid.width || img.height != grid.height {
        return Err(PhotoelasticError::arg(
            "image",
            format!("{} × {}", img.width, img.height),
            format!("does not match the pixel grid {} × {}", grid.width, grid.height),
            "use the grid the image was taken or rendered with",
        ));
    }
    let rm = mask_fraction * radius_m;
    let (cx, cy) = (centre_m[0], centre_m[1]);
    let Some((c0, c1, r0, r1)) = grid.pixel_box(cx - rm, cx + rm, cy - rm, cy + rm) else {
        return Err(PhotoelasticError::EmptyImage {
            what: format!("the particle at ({cx}, {cy}) m lies outside the image"),
        });
    };
    let in_mask = |c: usize, r: usize| {
        let (x, y) = grid.centre(c as f64, r as f64);
        (x - cx).powi(2) + (y - cy).powi(2) <= rm * rm
    };
    let (mut sum, mut n) = (0.0, 0usize);
    for r in r0.max(1)..r1.min(img.height - 1) {
        for c in c0.max(1)..c1.min(img.width - 1) {
            let whole = [
                (c - 1, r - 1),
                (c + 1, r - 1),
                (c - 1, r + 1),
                (c + 1, r + 1),
                (c, r),
            ]
            .iter()
            .all(|&(a, b)| in_mask(a, b));
            if whole {
                sum += variant.at(img, c, r, i0);
                n += 1;
            }
        }
    }
    if n == 0 {
        return Err(PhotoelasticError::EmptyImage {
            what: format!(
                "no pixel inside {mask_fraction}·R of the particle at ({cx}, {cy}) m (pixel size {} m, radius {radius_m} m)",
                grid.pixel_m
            ),
        });
    }
    Ok(ParticleG2 {
        mean: sum / n as f64,
        pixels: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear ramp I = g·x (per pixel) gives |∇I|² = g²: Gradient = g², Daniels4 = g²/2.
    #[test]
    fn variants_on_a_ramp_differ_by_two() {
        let grid = PixelGrid::new(0.0, 40.0, 1.0, 40, 40).unwrap();
        let mut img = Image::filled(40, 40, 1, 0.0);
        let (gx, gy) = (0.01, -0.02);
        for r in 0..40 {
            for c in 0..40 {
                img.set(c, r, 0, 0.3 + gx * c as f64 + gy * r as f64);
            }
        }
        let a = particle_g2(&img, &grid, [20.0, 20.0], 15.0, 1.0, G2Variant::Gradient, 1.0).unwrap();
        let b = particle_g2(&img, &grid, [20.0, 20.0], 15.0, 1.0, G2Variant::Daniels4, 1.0).unwrap();
        let g2 = gx * gx + gy * gy;
        assert!((a.mean - g2).abs() < 1e-14, "{}", a.mean);
        assert!((b.mean - 0.5 * g2).abs() < 1e-14, "{}", b.mean);
        assert_eq!(a.pixels, b.pixels);
        // the mask: whole stencils within 15 px of the centre
        assert!(a.pixels > 550 && a.pixels < 710, "{}", a.pixels);
        assert!(particle_g2(&img, &grid, [500.0, 0.0], 1.0, 1.0, G2Variant::Gradient, 1.0).is_err());
        assert!(particle_g2(&img, &grid, [20.0, 20.0], 15.0, 1.5, G2Variant::Gradient, 1.0).is_err());
    }
}
