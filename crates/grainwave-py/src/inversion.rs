//! `grainwave.photoelastic.invert`: contact forces from one disk's polariscope image
//! (`grainwave photoelastic invert`).
use crate::convert::{arr1, arr2, to_py};
use crate::errors::{guard, panicked};
use crate::photoelastic::{image_to_py, optics_of, photoelastic, positive};
use grainwave_photoelastic::RimContact;
use grainwave_photoelastic::error::PhotoelasticError;
use grainwave_photoelastic::image::{Image, PixelGrid};
use grainwave_photoelastic::inverse::{self, Balance, ContactEstimate, InversionSetup};
use grainwave_photoelastic::render::{PlacedDisk, RenderOptions, render};
use numpy::{AllowTypeChange, PyArrayLikeDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
type ImageArg<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// A NumPy image (h × w, or h × w × c) as a library image.
fn image_of(a: &ImageArg<'_>) -> PyResult<Image> {
    let v = a.as_array();
    let shape = v.shape().to_vec();
    let (height, width, channels) = match shape.as_slice() {
        [h, w] => (*h, *w, 1),
        [h, w, c] if *c == 1 || *c == 3 => (*h, *w, *c),
        s => {
            return Err(PyValueError::new_err(format!(
                "image has shape {s:?}: give a gray (height, width) or RGB (height, width, 3) array"
            )));
        }
    };
    if height == 0 || width == 0 {
        return Err(PyValueError::new_err(format!(
            "image has shape {shape:?}: it has no pixels"
        )));
    }
    let data: Vec<f64> = v.iter().copied().collect();
    if let Some(i) = data.iter().position(|x| !x.is_finite()) {
        let px = i / channels;
        return Err(PyValueError::new_err(format!(
            "image[{}, {}] is {}: the intensities must be finite",
            px / width,
            px % width,
            data[i]
        )));
    }
    Ok(Image {
        width,
        height,
        channels,
        data,
    })
}

/// invert(image, *, centre_px, radius_px, pixel_m, thickness_m, fringe_value,
/// contact_angles_deg=None, contact_points_px=None, rim_tolerance=0.05, wavelength_m=550e-9,
/// polariscope="dark", polariser_angle_deg=0.0, light="mono", i0=1.0, balance="exact",
/// balance_weight=1.0, mask=0.96, supersample=1) -> dict
///
/// The contact forces of one disk from its polariscope image, as `grainwave photoelastic
/// invert` (Levenberg–Marquardt on per-pixel residuals, the contact points given). `image`:
/// float array (h × w gray, or h × w × 3; RGB is averaged to gray unless light="white-rgb"),
/// intensities in the units of `i0`. `centre_px` = (x, y): disk centre in pixels from the
/// top-left corner (pixel (c, r) spans [c, c+1) × [r, r+1)); `radius_px`: disk radius in
/// pixels; `pixel_m`: pixel size [m]; `thickness_m`: disk thickness L [m]. Contacts:
/// `contact_angles_deg`, rim angles [deg] counter-clockwise from the image's +x with y up,
/// or `contact_points_px` = [(x, y), ...] in pixels, each on the rim within
/// `rim_tolerance`·R. Optics as `render_disk`. `balance`: "exact" (constraint), "penalty"
/// (rows weighted by `balance_weight`) or "free". `mask`: fit pixels within this fraction
/// of R. `supersample`: sub-samples per pixel axis of the forward model (match the camera).
/// Returns a dict: `contacts` (arrays angle_deg, normal_n, tangential_n, magnitude_n [N],
/// alpha_deg, and their 1σ sigma_normal_n, sigma_tangential_n, sigma_magnitude_n,
/// sigma_alpha_deg), `rms_residual` (image units), `residual_sigma`, `converged`,
/// `termination`, `evaluations`, `starts`, `pixels`, `rows`, `parameters`, `force_unit_n`
/// (F₁ = πD f_σ/8 [N]), `imbalance` (of the fitted forces), `covariance_n2` (2z × 2z [N²],
/// order F_n,0, F_t,0, F_n,1, …), `well_determined`, and `fit`, the fitted image.
#[pyfunction]
#[pyo3(signature = (image, *, centre_px, radius_px, pixel_m, thickness_m, fringe_value,
    contact_angles_deg = None, contact_points_px = None, rim_tolerance = 0.05,
    wavelength_m = 550e-9, polariscope = "dark", polariser_angle_deg = 0.0, light = "mono",
    i0 = 1.0, balance = "exact", balance_weight = 1.0, mask = 0.96, supersample = 1))]
#[allow(clippy::too_many_arguments)]
pub fn invert<'py>(
    py: Python<'py>,
    image: ImageArg<'py>,
    centre_px: (f64, f64),
    radius_px: f64,
    pixel_m: f64,
    thickness_m: f64,
    fringe_value: f64,
    contact_angles_deg: Option<Vec<f64>>,
    contact_points_px: Option<Vec<(f64, f64)>>,
    rim_tolerance: f64,
    wavelength_m: f64,
    polariscope: &str,
    polariser_angle_deg: f64,
    light: &str,
    i0: f64,
    balance: &str,
    balance_weight: f64,
    mask: f64,
    supersample: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let optics = optics_of(
        fringe_value,
        wavelength_m,
        polariscope,
        polariser_angle_deg,
        light,
        i0,
    )?;
    let mut img = image_of(&image)?;
    if img.channels == 3 && optics.channels() == 1 {
        img = img.to_gray();
    }
    if img.channels == 1 && optics.channels() == 3 {
        return Err(PyValueError::new_err(
            "light = \"white-rgb\" needs an RGB image (height, width, 3); this one is gray",
        ));
    }
    let p = positive("pixel_m", pixel_m)?;
    let rpx = positive("radius_px", radius_px)?;
    let l = positive("thickness_m", thickness_m)?;
    let (cx, cy) = centre_px;
    if !(cx.is_finite() && cy.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "invalid centre_px = ({cx}, {cy}): must be finite (pixels from the top-left corner)"
        )));
    }
    if cx - rpx < -0.5
        || cy - rpx < -0.5
        || cx + rpx > img.width as f64 + 0.5
        || cy + rpx > img.height as f64 + 0.5
    {
        return Err(PyValueError::new_err(format!(
            "centre_px = ({cx}, {cy}) with radius_px = {rpx}: the disk does not lie inside the \
             {} × {} image (check the centre and radius, pixels from the top-left corner)",
            img.width, img.height
        )));
    }
    let balance = match balance {
        "exact" => Balance::Exact,
        "penalty" => Balance::Penalty {
            weight: positive("balance_weight", balance_weight)?,
        },
        "free" => Balance::Free,
        other => {
            return Err(PyValueError::new_err(format!(
                "invalid balance = {other:?}: give \"exact\", \"penalty\" or \"free\""
            )));
        }
    };
    let angles: Vec<f64> = match (contact_angles_deg, contact_points_px) {
        (Some(a), None) => a.iter().map(|d| d.to_radians()).collect(),
        (None, Some(pts)) => {
            let tol = positive("rim_tolerance", rim_tolerance)? * rpx;
            pts.iter()
                .enumerate()
                .map(|(k, &(x, y))| {
                    // image rows run down: y up is −(row)
                    RimContact::at_point(k, (x - cx) * p, (cy - y) * p, rpx * p, tol * p, 0.0, 0.0)
                        .map(|c| c.angle_rad)
                        .map_err(photoelastic)
                })
                .collect::<PyResult<_>>()?
        }
        (Some(_), Some(_)) => {
            return Err(PyValueError::new_err(
                "give either contact_angles_deg or contact_points_px, not both",
            ));
        }
        (None, None) => {
            return Err(PyValueError::new_err(
                "no contacts: give contact_angles_deg = [...] (rim angles [deg]) or contact_points_px = [(x, y), ...]",
            ));
        }
    };
    let grid = PixelGrid::new(0.0, 0.0, p, img.width, img.height).map_err(photoelastic)?;
    let setup = InversionSetup {
        mask_fraction: mask,
        balance,
        supersample,
        ..InversionSetup::new([cx * p, -cy * p], rpx * p, l, angles)
    };
    let result = py.detach(|| {
        crate::errors::catch(|| -> Result<_, PhotoelasticError> {
            let inv = inverse::invert(&img, &grid, &optics, &setup)?;
            let disk = inv.disk(setup.radius_m, l)?;
            let fit = render(
                &[PlacedDisk {
                    centre_m: setup.centre_m,
                    disk,
                }],
                &optics,
                &grid,
                &RenderOptions { supersample },
            )?;
            Ok((inv, fit))
        })
    });
    let (inv, fit) = match result {
        Err(p) => return Err(panicked(p)),
        Ok(Err(e)) => return Err(photoelastic(e)),
        Ok(Ok(r)) => r,
    };
    let fit = image_to_py(py, fit)?;
    guard(|| {
        let d = PyDict::new(py);
        let c = &inv.contacts;
        let cd = PyDict::new(py);
        let col = |f: &dyn Fn(&ContactEstimate) -> f64| arr1(py, c.iter().map(f).collect());
        cd.set_item("angle_deg", col(&|c| c.angle_rad.to_degrees()))?;
        cd.set_item("normal_n", col(&|c| c.normal_n))?;
        cd.set_item("tangential_n", col(&|c| c.tangential_n))?;
        cd.set_item("magnitude_n", col(&|c| c.magnitude_n))?;
        cd.set_item("alpha_deg", col(&|c| c.alpha_rad.to_degrees()))?;
        cd.set_item("sigma_normal_n", col(&|c| c.sigma_normal_n))?;
        cd.set_item("sigma_tangential_n", col(&|c| c.sigma_tangential_n))?;
        cd.set_item("sigma_magnitude_n", col(&|c| c.sigma_magnitude_n))?;
        cd.set_item("sigma_alpha_deg", col(&|c| c.sigma_alpha_rad.to_degrees()))?;
        d.set_item("contacts", cd)?;
        d.set_item("rms_residual", inv.rms_residual)?;
        d.set_item("residual_sigma", inv.residual_sigma)?;
        d.set_item("converged", inv.converged)?;
        d.set_item("termination", &inv.termination)?;
        d.set_item("evaluations", inv.evaluations)?;
        d.set_item("starts", inv.starts)?;
        d.set_item("pixels", inv.pixels)?;
        d.set_item("rows", inv.rows)?;
        d.set_item("parameters", inv.parameters)?;
        d.set_item("force_unit_n", inv.force_unit_n)?;
        d.set_item("imbalance", to_py(py, &inv.imbalance)?)?;
        let n = inv.covariance_n2.len();
        let flat: Vec<f64> = inv.covariance_n2.iter().flatten().copied().collect();
        if flat.len() == n * n {
            d.set_item("covariance_n2", arr2(py, n, n, flat)?)?;
        } else {
            d.set_item("covariance_n2", to_py(py, &inv.covariance_n2)?)?;
        }
        d.set_item("well_determined", inv.well_determined)?;
        d.set_item("fit", fit)?;
        Ok(d)
    })
}
