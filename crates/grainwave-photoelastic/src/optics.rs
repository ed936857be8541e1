//! The polariscope: stress-optic law, fringe value, light and the intensity laws
//! (thesis Appendix C; `../shared/docs/physics.md` §7).
//!
//! Stress-optic law: retardation R_t = C·L·(σ₁ − σ₂) with C the stress-optic coefficient
//! [1/Pa] and L the thickness; the material fringe value is f_σ = λ/C [N/m per fringe]; the
//! fringe order is N = R_t/λ = (σ₁ − σ₂)·L/f_σ and the phase α = 2π·R_t/λ = 2πN.
//!
//! Intensities (I₀ the incoming intensity, θ the angle from the polariser axis to the σ₁
//! direction):
//! - circular polariscope, dark field: I = I₀ sin²(α/2) (thesis eq. C.2);
//! - circular, bright field: I = I₀ cos²(α/2);
//! - plane polariscope, crossed: I = I₀ sin²(2θ) sin²(α/2) (thesis eq. C.1);
//! - plane, parallel: I = I₀ (1 − sin²(2θ) sin²(α/2)).
//!
//! Several wavelengths: C is taken as independent of λ (dispersion of the stress-optic
//! coefficient neglected), so f_σ(λ) = f_σ(λ_ref)·λ/λ_ref; each output channel is the
//! weighted mean of the monochromatic intensities of its lines.

use crate::error::{PhotoelasticError, Result, positive};

/// The material fringe value f_σ [N/m per fringe] at the wavelength it was measured at.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FringeValue {
    /// f_σ [N/m per fringe]
    pub n_per_m: f64,
    /// the wavelength λ_ref it belongs to [m]
    pub wavelength_m: f64,
}

impl FringeValue {
    /// f_σ = `n_per_m` (> 0) measured at `wavelength_m` (> 0).
    pub fn new(n_per_m: f64, wavelength_m: f64) -> Result<Self> {
        positive("fringe value", n_per_m)?;
        positive("wavelength", wavelength_m)?;
        Ok(FringeValue {
            n_per_m,
            wavelength_m,
        })
    }

    /// From the stress-optic coefficient C [1/Pa]: f_σ = λ/C.
    pub fn from_stress_optic(c_per_pa: f64, wavelength_m: f64) -> Result<Self> {
        positive("stress-optic coefficient", c_per_pa)?;
        positive("wavelength", wavelength_m)?;
        Self::new(wavelength_m / c_per_pa, wavelength_m)
    }

    /// From a strain-optic coefficient K (dimensionless), Young's modulus E [Pa] and Poisson's
    /// ratio ν: f_σ = λE/(n·K(1+ν)), where n is the number of passes of the light through the
    /// material. `passes = 2` is the formula of physics.md §7 (f_σ = λE/(2K(1+ν)), the
    /// convention of reflection photoelasticity, where the light crosses the coating twice);
    /// `passes = 1` is a single pass, as through a disk in a transmission polariscope.
    pub fn from_strain_optic(
        k: f64,
        young_pa: f64,
        poisson: f64,
        wavelength_m: f64,
        passes: u32,
    ) -> Result<Self> {
        positive("strain-optic coefficient", k)?;
        positive("Young's modulus", young_pa)?;
        positive("wavelength", wavelength_m)?;
        if !(poisson.is_finite() && poisson > -1.0 && poisson <= 0.5) {
            return Err(PhotoelasticError::arg(
                "poisson",
                poisson,
                "Poisson's ratio of an isotropic solid lies in (−1, 0.5]",
                "give ν between −1 and 0.5 (0.5 for an incompressible polymer such as PS-4, thesis Table 2.1)",
            ));
        }
        if passes == 0 {
            return Err(PhotoelasticError::arg(
                "passes",
                passes,
                "the light must cross the material at least once",
                "give 1 (transmission) or 2 (reflection, physics.md §7)",
            ));
        }
        let f = wavelength_m * young_pa / (passes as f64 * k * (1.0 + poisson));
        Self::new(f, wavelength_m)
    }

    /// f_σ at another wavelength, f_σ(λ) = f_σ(λ_ref)·λ/λ_ref [N/m].
    pub fn at(&self, wavelength_m: f64) -> f64 {
        self.n_per_m * wavelength_m / self.wavelength_m
    }

    /// Fringe order N = (σ₁ − σ₂)·L/f_σ at the reference wavelength.
    pub fn fringe_order(&self, delta_sigma_pa: f64, thickness_m: f64) -> f64 {
        delta_sigma_pa * thickness_m / self.n_per_m
    }
}

/// The polariscope arrangement.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Polariscope {
    /// circular, crossed (dark field): I = I₀ sin²(α/2)
    DarkCircular,
    /// circular, bright field: I = I₀ cos²(α/2)
    BrightCircular,
    /// plane, crossed polariser and analyser: I = I₀ sin²(2θ) sin²(α/2)
    CrossedPlane {
        /// polariser axis angle from +x [rad]
        polariser_rad: f64,
    },
    /// plane, parallel polariser and analyser: I = I₀ (1 − sin²(2θ) sin²(α/2))
    ParallelPlane {
        /// polariser axis angle from +x [rad]
        polariser_rad: f64,
    },
}

/// One wavelength of the light, with its weight in one output channel.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpectralLine {
    /// wavelength [m]
    pub wavelength_m: f64,
    /// relative weight within its channel (normalised to sum 1 per channel)
    pub weight: f64,
    /// output channel: 0 for gray, or 0/1/2 for R/G/B
    pub channel: usize,
}

/// The light: one channel (gray) or three (RGB), each a weighted set of wavelengths.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Light {
    /// number of output channels (1 or 3)
    pub channels: usize,
    /// the lines; weights sum to 1 within each channel
    pub lines: Vec<SpectralLine>,
}

impl Light {
    /// Monochromatic light of `wavelength_m`.
    pub fn monochromatic(wavelength_m: f64) -> Result<Self> {
        Self::gray(&[(wavelength_m, 1.0)])
    }

    /// A gray image: the weighted mean over `(wavelength_m, weight)` lines.
    pub fn gray(lines: &[(f64, f64)]) -> Result<Self> {
        let lines = lines
            .iter()
            .map(|&(wavelength_m, weight)| SpectralLine {
                wavelength_m,
                weight,
                channel: 0,
            })
            .collect();
        Self::from_lines(1, lines)
    }

    /// An RGB image: `red`, `green`, `blue` each a set of `(wavelength_m, weight)` lines.
    pub fn rgb(red: &[(f64, f64)], green: &[(f64, f64)], blue: &[(f64, f64)]) -> Result<Self> {
        let mut lines = Vec::new();
        for (channel, set) in [red, green, blue].into_iter().enumerate() {
            lines.extend(set.iter().map(|&(wavelength_m, weight)| SpectralLine {
                wavelength_m,
                weight,
                channel,
            }));
        }
        Self::from_lines(3, lines)
    }

    /// "White" light as a gray average of nine lines from 440 to 650 nm (equal weights).
    pub fn white_gray() -> Self {
        let lines: Vec<(f64, f64)> = WHITE_NM.iter().map(|&nm| (nm * 1e-9, 1.0)).collect();
        Self::gray(&lines).expect("preset is valid")
    }

    /// "White" light as RGB: 610/630/650 nm (R), 520/540/560 nm (G), 440/460/480 nm (B).
    pub fn white_rgb() -> Self {
        let set = |k: usize| -> Vec<(f64, f64)> {
            WHITE_NM[3 * k..3 * k + 3]
                .iter()
                .map(|&nm| (nm * 1e-9, 1.0))
                .collect()
        };
        Self::rgb(&set(2), &set(1), &set(0)).expect("preset is valid")
    }

    fn from_lines(channels: usize, mut lines: Vec<SpectralLine>) -> Result<Self> {
        for l in &lines {
            positive("wavelength", l.wavelength_m)?;
            positive("wavelength weight", l.weight)?;
        }
        for ch in 0..channels {
            let total: f64 = lines.iter().filter(|l| l.channel == ch).map(|l| l.weight).sum();
            if total <= 0.0 {
                return Err(PhotoelasticError::arg(
                    "light",
                    format!("channel {ch}"),
                    "has no wavelength",
                    "give at least one wavelength per channel",
                ));
            }
            for l in lines.iter_mut().filter(|l| l.channel == ch) {
                l.weight /= total;
            }
        }
        Ok(Light { channels, lines })
    }
}

const WHITE_NM: [f64; 9] = [440.0, 460.0, 480.0, 520.0, 540.0, 560.0, 610.0, 630.0, 650.0];

/// Everything the camera needs besides the stress: fringe value, polariscope, light, I₀.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Optics {
    /// the material fringe value
    pub fringe: FringeValue,
    /// the polariscope arrangement
    pub polariscope: Polariscope,
    /// the light
    pub light: Light,
    /// incoming intensity I₀ (image values lie in [0, I₀])
    pub i0: f64,
}

/// Per-line constants for one thickness: κ = πL/f_σ(λ), so sin²(α/2) = sin²(κ·(σ₁ − σ₂)).
#[derive(Debug, Clone)]
pub struct LineKappas {
    kappa: Vec<f64>,
    weight: Vec<f64>,
    channel: Vec<usize>,
    channels: usize,
    i0: f64,
    /// (cos 2φ, sin 2φ) of the polariser for plane polariscopes
    pol: (f64, f64),
    polariscope: Polariscope,
}

impl Optics {
    /// Monochromatic dark-field circular polariscope at the fringe value's wavelength, I₀ = 1.
    pub fn dark_field(fringe: FringeValue) -> Self {
        Optics {
            fringe,
            polariscope: Polariscope::DarkCircular,
            light: Light::monochromatic(fringe.wavelength_m).expect("validated wavelength"),
            i0: 1.0,
        }
    }

    /// Number of image channels (1 gray, 3 RGB).
    pub fn channels(&self) -> usize {
        self.light.channels
    }

    /// Checks I₀ > 0 (the other parts validate on construction).
    pub fn validate(&self) -> Result<()> {
        positive("I0", self.i0)?;
        Ok(())
    }

    /// The per-line constants for material of thickness `thickness_m`.
    pub fn kappas(&self, thickness_m: f64) -> LineKappas {
        let pol = match self.polariscope {
            Polariscope::CrossedPlane { polariser_rad } | Polariscope::ParallelPlane { polariser_rad } => {
                ((2.0 * polariser_rad).cos(), (2.0 * polariser_rad).sin())
            }
            _ => (1.0, 0.0),
        };
        LineKappas {
            kappa: self
                .light
                .lines
                .iter()
                .map(|l| std::f64::consts::PI * thickness_m / self.fringe.at(l.wavelength_m))
                .collect(),
            weight: self.light.lines.iter().map(|l| l.weight).collect(),
            channel: self.light.lines.iter().map(|l| l.channel).collect(),
            channels: self.light.channels,
            i0: self.i0,
            pol,
            polariscope: self.polariscope,
        }
    }

    /// The intensity of unstressed material and of empty background, per channel.
    pub fn background(&self, out: &mut [f64]) {
        self.kappas(1.0).intensity(0.0, 0.0, out);
    }
}

impl LineKappas {
    /// Intensities per channel into `out` (length = channels) for the deviator
    /// a = σ_xx − σ_yy, b = 2σ_xy [Pa].
    #[inline]
    pub fn intensity(&self, a: f64, b: f64, out: &mut [f64]) {
        out[..self.channels].fill(0.0);
        let delta = (a * a + b * b).sqrt();
        let plane = match self.polariscope {
            Polariscope::CrossedPlane { .. } | Polariscope::ParallelPlane { .. } => {
                // sin²(2θ), θ = θ_p − φ: sin 2θ = (b cos 2φ − a sin 2φ)/Δ
                if delta > 0.0 {
                    let u = (b * self.pol.0 - a * self.pol.1) / delta;
                    u * u
                } else {
                    0.0
                }
            }
            _ => 1.0,
        };
        for i in 0..self.kappa.len() {
            let s = (self.kappa[i] * delta).sin();
            let s2 = s * s;
            let v = match self.polariscope {
                Polariscope::DarkCircular => s2,
                Polariscope::BrightCircular => 1.0 - s2,
                Polariscope::CrossedPlane { .. } => plane * s2,
                Polariscope::ParallelPlane { .. } => 1.0 - plane * s2,
            };
            out[self.channel[i]] += self.weight[i] * v;
        }
        for o in out[..self.channels].iter_mut() {
            *o *= self.i0;
        }
    }

    /// Intensity and its derivatives ∂I/∂a, ∂I/∂b per channel (finite at Δ = 0).
    pub fn intensity_with_gradient(
        &self,
        a: f64,
        b: f64,
        i: &mut [f64],
        di_da: &mut [f64],
        di_db: &mut [f64],
    ) {
        let nc = self.channels;
        i[..nc].fill(0.0);
        di_da[..nc].fill(0.0);
        di_db[..nc].fill(0.0);
        let delta = (a * a + b * b).sqrt();
        for l in 0..self.kappa.len() {
            let (k, w, ch) = (self.kappa[l], self.weight[l], self.channel[l]);
            let x = k * delta;
            let (sx, cx) = x.sin_cos();
            let s2 = sx * sx;
            let sin2x = 2.0 * sx * cx;
            match self.polariscope {
                Polariscope::DarkCircular | Polariscope::BrightCircular => {
                    // I = sin²(κΔ); ∂I/∂a = κ·sin(2κΔ)/Δ · a
                    let g = if x < 1e-4 {
                        2.0 * k * (1.0 - (2.0 * x) * (2.0 * x) / 6.0)
                    } else {
                        sin2x / delta
                    };
                    let sign = if matches!(self.polariscope, Polariscope::DarkCircular) {
                        1.0
                    } else {
                        -1.0
                    };
                    let v = if sign > 0.0 { s2 } else { 1.0 - s2 };
                    i[ch] += w * v;
                    di_da[ch] += sign * w * k * g * a;
                    di_db[ch] += sign * w * k * g * b;
                }
                Polariscope::CrossedPlane { .. } | Polariscope::ParallelPlane { .. } => {
                    // I = u²·h(Δ), u = b c − a s, h = sin²(κΔ)/Δ²; hp = h'(Δ)/Δ
                    let (c, s) = self.pol;
                    let u = b * c - a * s;
                    let (h, hp) = if x < 1e-3 {
                        let k2 = k * k;
                        (
                            k2 * (1.0 - x * x / 3.0),
                            k2 * k2 * (-2.0 / 3.0 + 8.0 / 45.0 * x * x),
                        )
                    } else {
                        let d2 = delta * delta;
                        (s2 / d2, (x * sin2x - 2.0 * s2) / (d2 * d2))
                    };
                    let ia = 2.0 * u * (-s) * h + u * u * hp * a;
                    let ib = 2.0 * u * c * h + u * u * hp * b;
                    if matches!(self.polariscope, Polariscope::CrossedPlane { .. }) {
                        i[ch] += w * u * u * h;
                        di_da[ch] += w * ia;
                        di_db[ch] += w * ib;
                    } else {
                        i[ch] += w * (1.0 - u * u * h);
                        di_da[ch] -= w * ia;
                        di_db[ch] -= w * ib;
                    }
                }
            }
        }
        for c in 0..nc {
            i[c] *= self.i0;
            di_da[c] *= self.i0;
            di_db[c] *= self.i0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn optics(p: Polariscope, light: Light) -> Optics {
        Optics {
            fringe: FringeValue::new(5000.0, 550e-9).unwrap(),
            polariscope: p,
            light,
            i0: 2.0,
        }
    }

    #[test]
    fn gradient_matches_finite_differences_for_every_polariscope() {
        let ps = [
            Polariscope::DarkCircular,
            Polariscope::BrightCircular,
            Polariscope::CrossedPlane { polariser_rad: 0.3 },
            Polariscope::ParallelPlane { polariser_rad: -0.7 },
        ];
        for p in ps {
            for light in [Light::monochromatic(550e-9).unwrap(), Light::white_rgb()] {
                let o = optics(p, light);
                let k = o.kappas(2e-3);
                let nc = o.channels();
                for (a, b) in [(1.3e6, -0.4e6), (2e3, 1e3), (1e-3, 2e-3), (-5e6, 7e6)] {
                    let (mut i, mut ia, mut ib) = ([0.0; 3], [0.0; 3], [0.0; 3]);
                    k.intensity_with_gradient(a, b, &mut i, &mut ia, &mut ib);
                    let mut j = [0.0; 3];
                    k.intensity(a, b, &mut j);
                    let h = 1e-6 * a.hypot(b).max(1.0);
                    let (mut p1, mut m1, mut p2, mut m2) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
                    k.intensity(a + h, b, &mut p1);
                    k.intensity(a - h, b, &mut m1);
                    k.intensity(a, b + h, &mut p2);
                    k.intensity(a, b - h, &mut m2);
                    for c in 0..nc {
                        assert!((i[c] - j[c]).abs() < 1e-12);
                        let fa = (p1[c] - m1[c]) / (2.0 * h);
                        let fb = (p2[c] - m2[c]) / (2.0 * h);
                        let scale = fa.abs().max(fb.abs()).max(1e-9);
                        assert!(
                            (ia[c] - fa).abs() < 1e-5 * scale + 1e-12,
                            "{p:?} a={a} {} {fa}",
                            ia[c]
                        );
                        assert!(
                            (ib[c] - fb).abs() < 1e-5 * scale + 1e-12,
                            "{p:?} b={b} {} {fb}",
                            ib[c]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn plane_polariscope_is_dark_along_principal_directions() {
        // σ₁ along x (a > 0, b = 0): crossed plane with the polariser along x is dark.
        let o = optics(
            Polariscope::CrossedPlane { polariser_rad: 0.0 },
            Light::monochromatic(550e-9).unwrap(),
        );
        let mut out = [0.0];
        o.kappas(1e-3).intensity(1e6, 0.0, &mut out);
        assert!(out[0].abs() < 1e-20);
        // at 45° it equals the circular dark-field value
        let o45 = optics(
            Polariscope::CrossedPlane {
                polariser_rad: std::f64::consts::FRAC_PI_4,
            },
            Light::monochromatic(550e-9).unwrap(),
        );
        let dark = optics(Polariscope::DarkCircular, Light::monochromatic(550e-9).unwrap());
        let (mut x, mut y) = ([0.0], [0.0]);
        o45.kappas(1e-3).intensity(1e6, 0.0, &mut x);
        dark.kappas(1e-3).intensity(1e6, 0.0, &mut y);
        assert!((x[0] - y[0]).abs() < 1e-14);
    }

    #[test]
    fn fringe_value_conversions() {
        let f = FringeValue::from_stress_optic(1e-10, 500e-9).unwrap();
        assert!((f.n_per_m - 5000.0).abs() < 1e-9);
        let g = FringeValue::from_strain_optic(0.15, 2.5e9, 0.38, 576e-9, 2).unwrap();
        assert!((g.n_per_m - 576e-9 * 2.5e9 / (2.0 * 0.15 * 1.38)).abs() < 1e-9);
        let g1 = FringeValue::from_strain_optic(0.15, 2.5e9, 0.38, 576e-9, 1).unwrap();
        assert!((g1.n_per_m - 2.0 * g.n_per_m).abs() < 1e-9);
        assert!((f.at(600e-9) - 6000.0).abs() < 1e-9);
        let e = FringeValue::new(0.0, 5e-7).unwrap_err().to_string();
        assert!(e.contains("fringe value"), "{e}");
        assert!(FringeValue::from_strain_optic(0.15, 2.5e9, 0.6, 5e-7, 2).is_err());
    }
}
