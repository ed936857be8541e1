//! The forward model of the inversion over the fitted pixels, and the LM problem.

use super::InversionSetup;
use crate::image::{Image, PixelGrid};
use crate::optics::LineKappas;
use levenberg_marquardt::LeastSquaresProblem;
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use std::f64::consts::PI;

/// The precomputed forward model over the fitted pixels.
pub(super) struct Model {
    /// unit-force deviator per sample: ga[s * np + j], gb[s * np + j]
    pub(super) ga: Vec<f64>,
    pub(super) gb: Vec<f64>,
    /// observed values per pixel and channel
    pub(super) obs: Vec<f64>,
    /// samples per pixel
    pub(super) nsub: usize,
    /// channels
    pub(super) nc: usize,
    /// physical parameters (2z)
    pub(super) np: usize,
    pub(super) kappas: LineKappas,
    /// p = basis · q (np × nq), in units of F₁
    pub(super) basis: DMatrix<f64>,
    /// balance rows A (3 × np) and their weight (0: none)
    pub(super) a: DMatrix<f64>,
    pub(super) penalty: f64,
    pub(super) f1: f64,
}

impl Model {
    /// Every `stride`-th pixel (for the coarse scale scan).
    pub(super) fn subset(&self, stride: usize) -> Model {
        let stride = stride.max(1);
        let (np, nc, nsub) = (self.np, self.nc, self.nsub);
        let (mut ga, mut gb, mut obs) = (Vec::new(), Vec::new(), Vec::new());
        let kept = self.pixels().div_ceil(stride);
        for px in (0..self.pixels()).step_by(stride) {
            let s = px * nsub * np..(px + 1) * nsub * np;
            ga.extend_from_slice(&self.ga[s.clone()]);
            gb.extend_from_slice(&self.gb[s]);
            obs.extend_from_slice(&self.obs[px * nc..(px + 1) * nc]);
        }
        Model {
            ga,
            gb,
            obs,
            nsub,
            nc,
            np,
            kappas: self.kappas.clone(),
            basis: self.basis.clone(),
            a: self.a.clone(),
            // the penalty rows scale with √(pixels): keep their weight relative to the pixels
            penalty: self.penalty * (kept as f64 / self.pixels().max(1) as f64).sqrt(),
            f1: self.f1,
        }
    }

    pub(super) fn pixels(&self) -> usize {
        self.obs.len() / self.nc
    }

    pub(super) fn rows(&self) -> usize {
        self.obs.len() + if self.penalty > 0.0 { 3 } else { 0 }
    }

    /// Physical parameters [N] from q.
    pub(super) fn physical(&self, q: &DVector<f64>) -> DVector<f64> {
        &self.basis * q * self.f1
    }

    /// Residuals and optionally the Jacobian w.r.t. q.
    pub(super) fn eval(&self, q: &DVector<f64>, want_jac: bool) -> (DVector<f64>, Option<DMatrix<f64>>) {
        let p = self.physical(q);
        let (np, nc, nsub) = (self.np, self.nc, self.nsub);
        let npix = self.pixels();
        let rows = self.rows();
        let mut r = DVector::zeros(rows);
        let mut jp = if want_jac {
            Some(DMatrix::zeros(rows, np))
        } else {
            None
        };
        let (mut i, mut ia, mut ib) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        let inv = 1.0 / nsub as f64;
        for px in 0..npix {
            let mut acc = [0.0; 3];
            for s in px * nsub..(px + 1) * nsub {
                let ga = &self.ga[s * np..(s + 1) * np];
                let gb = &self.gb[s * np..(s + 1) * np];
                let (mut a, mut b) = (0.0, 0.0);
                for j in 0..np {
                    a += ga[j] * p[j];
                    b += gb[j] * p[j];
                }
                self.kappas
                    .intensity_with_gradient(a, b, &mut i, &mut ia, &mut ib);
                for c in 0..nc {
                    acc[c] += i[c] * inv;
                    if let Some(jm) = jp.as_mut() {
                        let row = px * nc + c;
                        for j in 0..np {
                            jm[(row, j)] += (ia[c] * ga[j] + ib[c] * gb[j]) * inv;
                        }
                    }
                }
            }
            for c in 0..nc {
                r[px * nc + c] = acc[c] - self.obs[px * nc + c];
            }
        }
        if self.penalty > 0.0 {
            let bal = &self.a * &p;
            for k in 0..3 {
                r[npix * nc + k] = self.penalty * bal[k] / self.f1;
            }
            if let Some(jm) = jp.as_mut() {
                for k in 0..3 {
                    for j in 0..np {
                        jm[(npix * nc + k, j)] = self.penalty * self.a[(k, j)] / self.f1;
                    }
                }
            }
        }
        // dI/dq = dI/dp · basis · F₁
        let jq = jp.map(|jm| jm * &self.basis * self.f1);
        (r, jq)
    }
}

pub(super) struct Problem<'a> {
    pub(super) model: &'a Model,
    pub(super) q: DVector<f64>,
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.q.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.q.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let (r, _) = self.model.eval(&self.q, false);
        r.iter().all(|v| v.is_finite()).then_some(r)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let (_, j) = self.model.eval(&self.q, true);
        j.filter(|m| m.iter().all(|v| v.is_finite()))
    }
}

/// Unit-force deviator fields of every contact component at every fitted sample, and the
/// observed values: (ga, gb, obs) with ga[s·2z + j], gb[s·2z + j] the (σ_xx − σ_yy, 2σ_xy) of
/// unit parameter j at sample s, obs[pixel·channels + c].
pub(super) fn unit_fields(
    image: &Image,
    grid: &PixelGrid,
    setup: &InversionSetup,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let angles = &setup.contact_angles_rad;
    let ss = setup.supersample;
    let (cx, cy, r) = (setup.centre_m[0], setup.centre_m[1], setup.radius_m);
    let rm = setup.mask_fraction * r;
    let nc = image.channels;
    let kl = -2.0 / (PI * setup.thickness_m);
    // unit forces: normal −n̂ and tangential t̂, and contact points
    let units: Vec<([f64; 2], [f64; 2], [f64; 2])> = angles
        .iter()
        .map(|&b| {
            let (s, c) = b.sin_cos();
            ([r * c, r * s], [-c, -s], [-s, c])
        })
        .collect();
    let (mut ga, mut gb, mut obs) = (Vec::new(), Vec::new(), Vec::new());
    let step = 1.0 / ss as f64;
    if let Some((c0, c1, r0, r1)) = grid.pixel_box(cx - rm, cx + rm, cy - rm, cy + rm) {
        for row in r0..r1 {
            for col in c0..c1 {
                let (x, y) = grid.centre(col as f64, row as f64);
                if (x - cx).powi(2) + (y - cy).powi(2) > rm * rm {
                    continue;
                }
                for sj in 0..ss {
                    for si in 0..ss {
                        let (x, y) = grid.centre(
                            col as f64 - 0.5 + (si as f64 + 0.5) * step,
                            row as f64 - 0.5 + (sj as f64 + 0.5) * step,
                        );
                        let (px, py) = (x - cx, y - cy);
                        for (pt, en, et) in &units {
                            let (dx, dy) = (px - pt[0], py - pt[1]);
                            let r2 = dx * dx + dy * dy;
                            let geo_a = (dx * dx - dy * dy) / (r2 * r2);
                            let geo_b = 2.0 * dx * dy / (r2 * r2);
                            for e in [en, et] {
                                let s = kl * (e[0] * dx + e[1] * dy);
                                ga.push(s * geo_a);
                                gb.push(s * geo_b);
                            }
                        }
                    }
                }
                for c in 0..nc {
                    obs.push(image.get(col, row, c));
                }
            }
        }
    }
    (ga, gb, obs)
}
