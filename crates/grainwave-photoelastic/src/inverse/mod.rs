//! Contact forces of one disk from its polariscope image: Levenberg–Marquardt on per-pixel
//! residuals (`levenberg-marquardt`, a MINPACK port), the contact points given.
//!
//! Model: the disk's image is the polariscope intensity of the superposed Flamant fields
//! ([`crate::disk`]). The deviator (a, b) = (σ_xx − σ_yy, 2σ_xy) is linear in the contact
//! forces, so for each pixel (and sub-sample) the unit-force fields of every contact's normal
//! and tangential component are computed once; every residual and the analytic Jacobian are
//! then dot products. Parameters per contact: its normal F_n and tangential F_t component
//! (magnitude |F| and inclination α = atan2(F_t, F_n) are reported, with uncertainties).
//!
//! Residuals: one row per fitted pixel and channel, I_model − I_image (not PeGS's single
//! scalar Σ(…)², which makes LM converge badly). Force balance (ΣF = 0, ΣF_t = 0, linear in
//! the parameters, A·p = 0):
//! - [`Balance::Exact`]: a constraint; the fit runs over the null space of A
//!   (p = N·q, 2z − 3 free parameters for z contacts in general position);
//! - [`Balance::Penalty`]: three extra rows w·√(pixels)·(A·p)/F₁;
//! - [`Balance::Free`]: no balance.
//!
//! F₁ = πD f_σ/8 is the diametric load giving one fringe at the centre, the force unit of
//! the fit. Start: the intensity only sees |σ₁ − σ₂|, which is periodic in the force scale,
//! so the fit starts from the best few minima of a scan of the overall force scale along a
//! balanced, all-normal direction (or from a given initial guess). Uncertainty: the
//! covariance σ̂²(JᵀJ)⁻¹ at the solution, σ̂² = Σr²/(rows − parameters), propagated to
//! (F_n, F_t, |F|, α).

use crate::contact::RimContact;
use crate::disk::{Imbalance, LoadedDisk};
use crate::error::{PhotoelasticError, Result, positive};
use crate::image::{Image, PixelGrid};
use crate::optics::Optics;
use levenberg_marquardt::LevenbergMarquardt;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

mod balance;
mod model;

use balance::{balance_matrix, null_space};
use model::{Model, Problem, unit_fields};

/// How force balance enters the fit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Balance {
    /// no balance condition
    Free,
    /// three residual rows weight·√(pixels)·(ΣF_x, ΣF_y, ΣF_t)/F₁
    Penalty {
        /// weight (1 makes an imbalance of F₁ cost as much as an intensity error of 1 on every pixel)
        weight: f64,
    },
    /// exact constraint: the fit runs in the null space of the balance equations
    Exact,
}

/// What to fit.
#[derive(Debug, Clone, serde::Serialize)]
pub struct InversionSetup {
    /// disk centre in the grid's coordinates [m]
    pub centre_m: [f64; 2],
    /// disk radius [m]
    pub radius_m: f64,
    /// disk thickness [m]
    pub thickness_m: f64,
    /// rim angles of the contacts [rad]
    pub contact_angles_rad: Vec<f64>,
    /// fit pixels within this fraction of R (the rim region is not fitted)
    pub mask_fraction: f64,
    /// force balance
    pub balance: Balance,
    /// sub-samples per pixel axis of the forward model (match the camera/renderer)
    pub supersample: usize,
    /// start from these forces instead of a scale scan
    pub initial: Option<Vec<RimContact>>,
    /// scan range of the force scale, in units of F₁ (default 0.02..30)
    pub scan_range: (f64, f64),
    /// LM patience: at most patience·(parameters + 1) evaluations per start
    pub patience: usize,
}

impl InversionSetup {
    /// Defaults for a disk: 0.96·R mask, exact balance, one sample per pixel, scan 0.02–30 F₁.
    pub fn new(centre_m: [f64; 2], radius_m: f64, thickness_m: f64, contact_angles_rad: Vec<f64>) -> Self {
        InversionSetup {
            centre_m,
            radius_m,
            thickness_m,
            contact_angles_rad,
            mask_fraction: 0.96,
            balance: Balance::Exact,
            supersample: 1,
            initial: None,
            scan_range: (0.02, 30.0),
            patience: 200,
        }
    }
}

/// One fitted contact force, with 1σ uncertainties.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ContactEstimate {
    /// rim angle β [rad]
    pub angle_rad: f64,
    /// normal component F_n [N]
    pub normal_n: f64,
    /// tangential component F_t [N]
    pub tangential_n: f64,
    /// magnitude |F| [N]
    pub magnitude_n: f64,
    /// inclination α = atan2(F_t, F_n) [rad]
    pub alpha_rad: f64,
    /// σ(F_n) [N]
    pub sigma_normal_n: f64,
    /// σ(F_t) [N]
    pub sigma_tangential_n: f64,
    /// σ(|F|) [N]
    pub sigma_magnitude_n: f64,
    /// σ(α) [rad]
    pub sigma_alpha_rad: f64,
}

/// The result of a force inversion.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Inversion {
    /// fitted contact forces
    pub contacts: Vec<ContactEstimate>,
    /// fitted pixels
    pub pixels: usize,
    /// residual rows (pixels × channels, plus balance rows)
    pub rows: usize,
    /// free parameters
    pub parameters: usize,
    /// RMS of the intensity residuals (image units)
    pub rms_residual: f64,
    /// σ̂ = √(Σr²/(rows − parameters))
    pub residual_sigma: f64,
    /// whether LM reported convergence
    pub converged: bool,
    /// LM's termination reason
    pub termination: String,
    /// residual evaluations (all starts)
    pub evaluations: usize,
    /// starts tried
    pub starts: usize,
    /// force unit F₁ = πD f_σ/8 [N]
    pub force_unit_n: f64,
    /// net force and torque of the fitted forces
    pub imbalance: Imbalance,
    /// covariance of (F_n,0, F_t,0, F_n,1, …) [N²]
    pub covariance_n2: Vec<Vec<f64>>,
    /// whether JᵀJ was well conditioned (else the uncertainties are lower bounds)
    pub well_determined: bool,
}

impl Inversion {
    /// The fitted forces as a loaded disk (negative normal components clamped to 0).
    pub fn disk(&self, radius_m: f64, thickness_m: f64) -> Result<LoadedDisk> {
        let c = self
            .contacts
            .iter()
            .map(|e| RimContact::from_components(e.angle_rad, e.normal_n.max(0.0), e.tangential_n))
            .collect::<Result<Vec<_>>>()?;
        LoadedDisk::new(radius_m, thickness_m, c)
    }
}

/// Checks the inputs of [`invert`], naming the offending argument.
fn validate(image: &Image, grid: &PixelGrid, optics: &Optics, setup: &InversionSetup) -> Result<()> {
    optics.validate()?;
    positive("radius", setup.radius_m)?;
    positive("thickness", setup.thickness_m)?;
    let z = setup.contact_angles_rad.len();
    if z == 0 {
        return Err(PhotoelasticError::arg(
            "contacts",
            0,
            "a disk needs at least one contact to be loaded",
            "give the rim angles of the contacts",
        ));
    }
    if let Some(bad) = setup.contact_angles_rad.iter().find(|a| !a.is_finite()) {
        return Err(PhotoelasticError::arg(
            "contact angle",
            bad,
            "must be finite",
            "give rim angles in radians",
        ));
    }
    if image.width != grid.width || image.height != grid.height {
        return Err(PhotoelasticError::arg(
            "image",
            format!("{} × {}", image.width, image.height),
            format!("does not match the pixel grid {} × {}", grid.width, grid.height),
            "use the grid the image was taken with",
        ));
    }
    if image.channels != optics.channels() {
        return Err(PhotoelasticError::arg(
            "image",
            format!("{} channels", image.channels),
            format!("the light model gives {} channel(s)", optics.channels()),
            "convert the image to gray, or choose matching light",
        ));
    }
    if !(setup.mask_fraction > 0.0 && setup.mask_fraction <= 1.0) {
        return Err(PhotoelasticError::arg(
            "mask fraction",
            setup.mask_fraction,
            "must be in (0, 1]",
            "e.g. 0.96",
        ));
    }
    let ss = setup.supersample;
    if !(1..=8).contains(&ss) {
        return Err(PhotoelasticError::arg(
            "supersample",
            ss,
            "must be 1..=8",
            "match the renderer's setting",
        ));
    }
    let (scan_lo, scan_hi) = setup.scan_range;
    if !(scan_lo > 0.0 && scan_hi > scan_lo && scan_hi.is_finite()) {
        return Err(PhotoelasticError::arg(
            "scan range",
            format!("{scan_lo}..{scan_hi}"),
            "needs 0 < low < high",
            "e.g. 0.02..30 (units of F₁)",
        ));
    }

    Ok(())
}

/// Fits the contact forces of the disk described by `setup` to `image` on `grid`.
pub fn invert(image: &Image, grid: &PixelGrid, optics: &Optics, setup: &InversionSetup) -> Result<Inversion> {
    validate(image, grid, optics, setup)?;
    let model = build_model(image, grid, optics, setup)?;
    // a subset of about 2,000 pixels for the scale scan and for screening several starts
    let coarse = model.subset(model.pixels().div_ceil(2000));
    let starts = starting_points(image, grid, optics, setup, &model, &coarse)?;
    let n_starts = starts.len();
    let fit = fit(&model, &coarse, starts, setup.patience)?;
    estimate(&model, setup, fit, n_starts)
}

/// Precomputes the forward model over the fitted pixels: the unit-force fields, the
/// observations, the parameter basis (null space of the balance equations for
/// [`Balance::Exact`], else the identity) and the penalty weight.
fn build_model(image: &Image, grid: &PixelGrid, optics: &Optics, setup: &InversionSetup) -> Result<Model> {
    let z = setup.contact_angles_rad.len();
    let ss = setup.supersample;
    let np = 2 * z;
    let angles = &setup.contact_angles_rad;
    let f1 = PI * 2.0 * setup.radius_m * optics.fringe.n_per_m / 8.0;
    let (cx, cy) = (setup.centre_m[0], setup.centre_m[1]);
    let nc = image.channels;
    let (ga, gb, obs) = unit_fields(image, grid, setup);
    let npix = obs.len() / nc;
    if npix < np + 3 {
        return Err(PhotoelasticError::EmptyImage {
            what: format!(
                "{npix} pixels inside {}·R of the disk at ({cx}, {cy}) m; the fit needs more than {} (pixel size {} m)",
                setup.mask_fraction,
                np + 3,
                grid.pixel_m
            ),
        });
    }
    if let Some(i) = obs.iter().position(|v| !v.is_finite()) {
        return Err(PhotoelasticError::NonFinite {
            what: format!("image value {i} inside the disk"),
        });
    }
    let a = balance_matrix(angles);
    let basis = match setup.balance {
        Balance::Exact => {
            let n = null_space(&a);
            if n.ncols() == 0 {
                return Err(PhotoelasticError::Inversion {
                    message: format!(
                        "{z} contact(s) at these angles cannot be in balance with non-zero forces"
                    ),
                    help: "a disk in balance needs at least two contacts; use balance = free or penalty"
                        .into(),
                });
            }
            n
        }
        _ => DMatrix::identity(np, np),
    };
    let penalty = match setup.balance {
        Balance::Penalty { weight } => positive("balance weight", weight)? * (npix as f64).sqrt(),
        _ => 0.0,
    };
    Ok(Model {
        ga,
        gb,
        obs,
        nsub: ss * ss,
        nc,
        np,
        kappas: optics.kappas(setup.thickness_m),
        basis,
        a,
        penalty,
        f1,
    })
}

/// Least-squares q with basis·q ≈ p/F₁ (basis has orthonormal columns or is I).
fn to_q(model: &Model, p_n: &DVector<f64>) -> DVector<f64> {
    model.basis.transpose() * p_n / model.f1
}

/// The full-model cost Σr² at q.
fn cost_of(model: &Model, q: &DVector<f64>) -> f64 {
    model.eval(q, false).0.norm_squared()
}

/// The starting points of the fit, each with its initial cost on all pixels: the given
/// initial guess, or else the exactly balanced fit (for penalty and free balance, when one
/// exists) followed by the best minima of the force-scale scan.
fn starting_points(
    image: &Image,
    grid: &PixelGrid,
    optics: &Optics,
    setup: &InversionSetup,
    model: &Model,
    coarse: &Model,
) -> Result<Vec<(DVector<f64>, f64)>> {
    let z = setup.contact_angles_rad.len();
    let np = model.np;
    let mut starts: Vec<(DVector<f64>, f64)> = Vec::new();
    if let Some(init) = &setup.initial {
        if init.len() != z {
            return Err(PhotoelasticError::arg(
                "initial",
                format!("{} contacts", init.len()),
                format!("the setup has {z} contacts"),
                "give one initial force per contact",
            ));
        }
        let p = DVector::from_iterator(np, init.iter().flat_map(|c| [c.normal_n, c.tangential_n]));
        let q = to_q(model, &p);
        let c = cost_of(model, &q);
        starts.push((q, c));
    } else {
        // Penalty and Free: start from the exactly balanced fit when one exists
        if setup.balance != Balance::Exact && null_space(&model.a).ncols() > 0 {
            let exact = InversionSetup {
                balance: Balance::Exact,
                ..setup.clone()
            };
            let e = invert(image, grid, optics, &exact)?;
            let p = DVector::from_iterator(np, e.contacts.iter().flat_map(|c| [c.normal_n, c.tangential_n]));
            let q = to_q(model, &p);
            let c = cost_of(model, &q);
            starts.push((q, c));
        }
        scan_starts(setup, model, coarse, &mut starts);
        // a scan start is only worth trying if it begins below the balanced fit's start
        if setup.balance != Balance::Exact && !starts.is_empty() {
            let c0 = starts[0].1;
            let first = starts.remove(0);
            starts.retain(|(_, c)| *c < c0);
            starts.insert(0, first);
        }
    }
    Ok(starts)
}

/// Scans the overall force scale along the balanced all-normal direction (largest normal
/// component 1) on the pixel subset `coarse`, and appends the best minimum and the others
/// within a factor 3 of its cost (at most 4 in all) to `starts`, with their full cost.
fn scan_starts(setup: &InversionSetup, model: &Model, coarse: &Model, starts: &mut Vec<(DVector<f64>, f64)>) {
    let np = model.np;
    let (scan_lo, scan_hi) = setup.scan_range;
    let mut e = DVector::from_iterator(np, (0..np).map(|j| if j % 2 == 0 { 1.0 } else { 0.0 }));
    let proj = &model.basis * (model.basis.transpose() * &e);
    if proj.iter().step_by(2).cloned().fold(f64::MIN, f64::max) > 1e-6 {
        e = proj;
    }
    let m = e.iter().step_by(2).cloned().fold(f64::MIN, f64::max);
    let dir_q = model.basis.transpose() * (&e / m);
    let n_scan = 160;
    let costs: Vec<(f64, f64)> = (0..n_scan)
        .map(|k| {
            let s = scan_lo * (scan_hi / scan_lo).powf(k as f64 / (n_scan - 1) as f64);
            let (rr, _) = coarse.eval(&(&dir_q * s), false);
            (s, rr.norm_squared())
        })
        .collect();
    let mut minima: Vec<(f64, f64)> = (0..n_scan)
        .filter(|&k| {
            let c = costs[k].1;
            (k == 0 || c <= costs[k - 1].1) && (k + 1 == n_scan || c <= costs[k + 1].1)
        })
        .map(|k| costs[k])
        .collect();
    minima.sort_by(|x, y| x.1.total_cmp(&y.1));
    // the best minimum, and others within a factor 3 of its cost (at most 4 in all)
    let best_scan = minima.first().map(|m| m.1).unwrap_or(f64::INFINITY);
    for (s, c) in minima.into_iter().take(4) {
        if c <= 3.0 * best_scan {
            let q = &dir_q * s;
            let full = cost_of(model, &q);
            starts.push((q, full));
        }
    }
}

/// The outcome of the Levenberg–Marquardt runs.
struct Fit {
    /// cost Σr² at the solution (all pixels)
    cost: f64,
    /// the solution in the fit parameters
    q: DVector<f64>,
    /// LM's termination reason
    termination: String,
    /// whether LM reported convergence
    converged: bool,
    /// residual evaluations (all starts)
    evaluations: usize,
}

/// Runs LM: with several starts, each on the pixel subset `coarse`, keeping the best; then
/// refines the chosen start on all pixels.
fn fit(model: &Model, coarse: &Model, mut starts: Vec<(DVector<f64>, f64)>, patience: usize) -> Result<Fit> {
    let lm = LevenbergMarquardt::new().with_patience(patience.max(1));
    let mut evaluations = 0;
    // several starts: run each on the pixel subset, keep the best, then refine on all pixels
    let q_start = if starts.len() > 1 {
        let mut pick: Option<(f64, DVector<f64>)> = None;
        for (q0, _) in starts {
            let (prob, report) = lm.minimize(Problem { model: coarse, q: q0 });
            evaluations += report.number_of_evaluations;
            let c = coarse.eval(&prob.q, false).0.norm_squared();
            if c.is_finite() && pick.as_ref().is_none_or(|b| c < b.0) {
                pick = Some((c, prob.q));
            }
        }
        pick.map(|p| p.1)
    } else {
        starts.pop().map(|s| s.0)
    };
    let mut best: Option<(f64, DVector<f64>, String, bool)> = None;
    if let Some(q0) = q_start {
        let (prob, report) = lm.minimize(Problem { model, q: q0 });
        evaluations += report.number_of_evaluations;
        let cost = model.eval(&prob.q, false).0.norm_squared();
        if cost.is_finite() {
            best = Some((
                cost,
                prob.q.clone(),
                format!("{:?}", report.termination),
                report.termination.was_successful(),
            ));
        }
    }
    let Some((cost, q, termination, converged)) = best else {
        return Err(PhotoelasticError::Inversion {
            message: "every start gave non-finite residuals".into(),
            help: "check the image, the fringe value and the disk geometry".into(),
        });
    };
    Ok(Fit {
        cost,
        q,
        termination,
        converged,
        evaluations,
    })
}

/// The result of the fit: compressive sign choice, the covariance σ̂²(JᵀJ)⁻¹ propagated to
/// the contact forces, the residual RMS and the imbalance.
fn estimate(model: &Model, setup: &InversionSetup, fit: Fit, n_starts: usize) -> Result<Inversion> {
    let Fit {
        cost,
        mut q,
        termination,
        converged,
        evaluations,
    } = fit;
    let np = model.np;
    let nq = model.basis.ncols();
    let f1 = model.f1;
    let npix = model.pixels();
    let nc = model.nc;
    // the image only sees |σ₁ − σ₂|: p and −p look the same; choose compressive contacts
    let p = model.physical(&q);
    let sum_n: f64 = p.iter().step_by(2).sum();
    if sum_n < 0.0 {
        q = -q;
    }
    let p = model.physical(&q);
    let (rr, jac) = model.eval(&q, true);
    let jac = jac.expect("asked for the Jacobian");
    let rows = model.rows();
    let dof = rows.saturating_sub(nq).max(1);
    let sigma2 = cost / dof as f64;
    let jtj = jac.transpose() * &jac;
    let eig = jtj.clone().symmetric_eigen();
    let (emin, emax) = eig
        .eigenvalues
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let well_determined = emin > 1e-12 * emax && emax > 0.0;
    let cov_q = jtj
        .pseudo_inverse(1e-12 * emax.max(1e-300))
        .unwrap_or_else(|_| DMatrix::zeros(nq, nq))
        * sigma2;
    let cov_p = &model.basis * cov_q * model.basis.transpose() * (f1 * f1);
    let contacts = contact_estimates(&setup.contact_angles_rad, &p, &cov_p);
    let bal = &model.a * &p;
    let total: f64 = contacts.iter().map(|c| c.magnitude_n).sum();
    let pix_rows = npix * nc;
    let rms = (rr.rows(0, pix_rows).norm_squared() / pix_rows as f64).sqrt();
    if !rms.is_finite() || contacts.iter().any(|c| !c.magnitude_n.is_finite()) {
        return Err(PhotoelasticError::NonFinite {
            what: "fitted forces".into(),
        });
    }
    Ok(Inversion {
        contacts,
        pixels: npix,
        rows,
        parameters: nq,
        rms_residual: rms,
        residual_sigma: sigma2.sqrt(),
        converged,
        termination,
        evaluations,
        starts: n_starts,
        force_unit_n: f1,
        imbalance: Imbalance {
            fx_n: bal[0],
            fy_n: bal[1],
            torque_nm: bal[2] * setup.radius_m,
            total_n: total,
        },
        covariance_n2: (0..np)
            .map(|i| (0..np).map(|j| cov_p[(i, j)]).collect())
            .collect(),
        well_determined,
    })
}

/// Each contact's (F_n, F_t, |F|, α) with 1σ uncertainties from the physical parameters `p`
/// [N] and their covariance `cov_p` [N²].
fn contact_estimates(angles: &[f64], p: &DVector<f64>, cov_p: &DMatrix<f64>) -> Vec<ContactEstimate> {
    let z = angles.len();
    let mut contacts = Vec::with_capacity(z);
    for k in 0..z {
        let (fnk, ftk) = (p[2 * k], p[2 * k + 1]);
        let (vnn, vtt, vnt) = (
            cov_p[(2 * k, 2 * k)],
            cov_p[(2 * k + 1, 2 * k + 1)],
            cov_p[(2 * k, 2 * k + 1)],
        );
        let mag = fnk.hypot(ftk);
        let (sm, sa) = if mag > 0.0 {
            let (dmn, dmt) = (fnk / mag, ftk / mag);
            let (dan, dat) = (-ftk / (mag * mag), fnk / (mag * mag));
            (
                (dmn * dmn * vnn + dmt * dmt * vtt + 2.0 * dmn * dmt * vnt)
                    .max(0.0)
                    .sqrt(),
                (dan * dan * vnn + dat * dat * vtt + 2.0 * dan * dat * vnt)
                    .max(0.0)
                    .sqrt(),
            )
        } else {
            (vnn.max(0.0).sqrt(), PI)
        };
        contacts.push(ContactEstimate {
            angle_rad: angles[k],
            normal_n: fnk,
            tangential_n: ftk,
            magnitude_n: mag,
            alpha_rad: ftk.atan2(fnk),
            sigma_normal_n: vnn.max(0.0).sqrt(),
            sigma_tangential_n: vtt.max(0.0).sqrt(),
            sigma_magnitude_n: sm,
            sigma_alpha_rad: sa,
        });
    }
    contacts
}
