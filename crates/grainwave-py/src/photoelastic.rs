//! `grainwave.photoelastic`: one loaded disk or a force-network frame rendered through the
//! polariscope as a NumPy image (`grainwave photoelastic disk` / `render`), and contact
//! forces inverted from a disk's image (`grainwave photoelastic invert`).
use crate::convert::{arr1, arr2, to_py};
use crate::errors::{self, guard, panicked};
use grainwave_photoelastic::error::PhotoelasticError;
use grainwave_photoelastic::image::{Image, PixelGrid};
use grainwave_photoelastic::inverse::{self, Balance, ContactEstimate, InversionSetup};
use grainwave_photoelastic::network::Network;
use grainwave_photoelastic::optics::{FringeValue, Light, Optics, Polariscope};
use grainwave_photoelastic::render::{PlacedDisk, RenderOptions, render};
use grainwave_photoelastic::scene::{bounds, fit_grid, render_frame};
use grainwave_photoelastic::{LoadedDisk, RimContact};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLikeDyn, PyArrayMethods};
use pyo3::exceptions::{PyFileNotFoundError, PyIndexError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// The photoelastic crate's errors.
pub fn photoelastic(e: PhotoelasticError) -> PyErr {
    match e {
        PhotoelasticError::Io(i) => errors::io(i),
        e => PyValueError::new_err(message(e)),
    }
}

fn positive(name: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(PyValueError::new_err(format!(
            "invalid {name} = {v}: must be a finite number > 0 (SI units)"
        )))
    }
}

/// The polariscope of the Python calls (as `grainwave photoelastic`'s optics options).
fn optics_of(
    fringe_value: f64,
    wavelength_m: f64,
    polariscope: &str,
    polariser_angle_deg: f64,
    light: &str,
    i0: f64,
) -> PyResult<Optics> {
    let lambda = positive("wavelength_m", wavelength_m)?;
    positive("fringe_value", fringe_value)?;
    let fringe = FringeValue::new(fringe_value, lambda).map_err(photoelastic)?;
    if !polariser_angle_deg.is_finite() {
        return Err(PyValueError::new_err(format!(
            "invalid polariser_angle_deg = {polariser_angle_deg}: must be finite (degrees)"
        )));
    }
    let pol = polariser_angle_deg.to_radians();
    let polariscope = match polariscope {
        "dark" => Polariscope::DarkCircular,
        "bright" => Polariscope::BrightCircular,
        "plane" => Polariscope::CrossedPlane { polariser_rad: pol },
        "plane-parallel" => Polariscope::ParallelPlane { polariser_rad: pol },
        other => {
            return Err(PyValueError::new_err(format!(
                "invalid polariscope = {other:?}: give \"dark\", \"bright\", \"plane\" or \"plane-parallel\""
            )));
        }
    };
    let light = match light {
        "mono" => Light::monochromatic(lambda).map_err(photoelastic)?,
        "white-gray" => Light::white_gray(),
        "white-rgb" => Light::white_rgb(),
        other => {
            return Err(PyValueError::new_err(format!(
                "invalid light = {other:?}: give \"mono\", \"white-gray\" or \"white-rgb\""
            )));
        }
    };
    Ok(Optics {
        fringe,
        polariscope,
        light,
        i0: positive("i0", i0)?,
    })
}

/// render_network(network, frame=0, *, fringe_value, wavelength_m=550e-9,
/// polariscope="dark", polariser_angle_deg=0.0, light="mono", i0=1.0, width=512,
/// height=None, view_m=None, margin=0.02, supersample=1) -> (image, info)
///
/// Renders frame `frame` (0-based position in `frames.csv`; negative counts from the end)
/// of a force-network folder (`<run>/network`, written by a 2-D/3-D run with
/// `output.network = true`) as the camera sees it through the polariscope, like
/// `grainwave photoelastic render` (without noise or G²). `fringe_value` is the material
/// fringe value f_σ [N/m per fringe] at `wavelength_m` [m]; `polariscope` is "dark",
/// "bright", "plane" or "plane-parallel" (plane ones with `polariser_angle_deg` from +x);
/// `light` "mono", "white-gray" or "white-rgb"; `i0` the incoming intensity. The view is
/// `view_m` = (x0, x1, y0, y1) [m], else this frame's particles plus `margin` (relative).
/// Returns the image as float64 (height × width, or height × width × 3 for RGB; row 0 at
/// the top, +y up) and a dict: `time_s`, `frame_index`, `pixel_m`, `x_left_m`, `y_top_m`,
/// and the scene counts `particles`, `unloaded_particles`, `contact_forces`,
/// `skipped_out_of_plane`, `clamped_normal`.
#[pyfunction]
#[pyo3(signature = (network, frame = 0, *, fringe_value, wavelength_m = 550e-9, polariscope = "dark",
    polariser_angle_deg = 0.0, light = "mono", i0 = 1.0, width = 512, height = None, view_m = None,
    margin = 0.02, supersample = 1))]
#[allow(clippy::too_many_arguments)]
pub fn render_network<'py>(
    py: Python<'py>,
    network: &Bound<'py, PyAny>,
    frame: i64,
    fringe_value: f64,
    wavelength_m: f64,
    polariscope: &str,
    polariser_angle_deg: f64,
    light: &str,
    i0: f64,
    width: usize,
    height: Option<usize>,
    view_m: Option<(f64, f64, f64, f64)>,
    margin: f64,
    supersample: usize,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
    let dir: String = py.import("os")?.call_method1("fspath", (network,))?.extract()?;
    let dir = PathBuf::from(dir);
    if !dir.exists() {
        return Err(PyFileNotFoundError::new_err((
            2i32,
            format!("no force-network folder `{}`", dir.display()),
            dir.display().to_string(),
        )));
    }
    let optics = optics_of(
        fringe_value,
        wavelength_m,
        polariscope,
        polariser_angle_deg,
        light,
        i0,
    )?;
    let opts = RenderOptions { supersample };
    let net = Network::open(&dir).map_err(photoelastic)?;
    let n = net.frames.len() as i64;
    let k = if frame < 0 { frame + n } else { frame };
    if !(0..n).contains(&k) {
        return Err(PyIndexError::new_err(format!(
            "frame {frame} out of range: {} lists {n} frames (0..{n}, or negative from the end)",
            dir.join("frames.csv").display()
        )));
    }
    let result = py.detach(|| {
        crate::errors::catch(|| -> Result<_, PhotoelasticError> {
            let f = net.load(k as usize)?;
            let grid = match view_m {
                Some(v) => fit_grid(v, 0.0, width, height)?,
                None => {
                    let b = bounds(&f.particles).ok_or_else(|| {
                        PhotoelasticError::arg(
                            "frame",
                            k,
                            "this frame has no particles",
                            "give view_m = (x0, x1, y0, y1)",
                        )
                    })?;
                    fit_grid(b, margin, width, height)?
                }
            };
            let (img, stats) = render_frame(&f, &optics, &grid, &opts)?;
            Ok((f.time_s, f.index, grid, img, stats))
        })
    });
    let (time_s, index, grid, img, stats) = match result {
        Err(p) => return Err(panicked(p)),
        Ok(Err(e)) => return Err(photoelastic(e)),
        Ok(Ok(r)) => r,
    };
    let (h, w, c) = (img.height, img.width, img.channels);
    let arr = img.data.into_pyarray(py);
    let image = if c == 1 {
        arr.reshape([h, w])?.into_any()
    } else {
        arr.reshape([h, w, c])?.into_any()
    };
    let info = guard(|| {
        let d = PyDict::new(py);
        d.set_item("time_s", time_s)?;
        d.set_item("frame_index", index)?;
        d.set_item("pixel_m", grid.pixel_m)?;
        d.set_item("x_left_m", grid.x_left_m)?;
        d.set_item("y_top_m", grid.y_top_m)?;
        d.set_item("particles", stats.particles)?;
        d.set_item("unloaded_particles", stats.unloaded_particles)?;
        d.set_item("contact_forces", stats.contact_forces)?;
        d.set_item("skipped_out_of_plane", stats.skipped_out_of_plane)?;
        d.set_item("clamped_normal", stats.clamped_normal)?;
        Ok(d)
    })?;
    Ok((image, info))
}

/// The contacts of `render_disk` as rim contacts: rows (angle_deg, force_n[, alpha_deg]).
fn contacts_of(rows: &[Vec<f64>]) -> PyResult<Vec<RimContact>> {
    rows.iter()
        .enumerate()
        .map(|(k, v)| {
            if !(v.len() == 2 || v.len() == 3) {
                return Err(PyValueError::new_err(format!(
                    "contacts[{k}] has {} values: give (angle_deg, force_n) or (angle_deg, force_n, alpha_deg)",
                    v.len()
                )));
            }
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "contacts[{k}] contains {x}: angles [deg] and force [N] must be finite"
                )));
            }
            RimContact::inclined(
                v[0].to_radians(),
                v[1],
                v.get(2).copied().unwrap_or(0.0).to_radians(),
            )
            .map_err(|e| PyValueError::new_err(format!("contacts[{k}]: {}", message(e))))
        })
        .collect()
}

/// The library's message with its help line, as the ValueErrors carry it.
fn message(e: PhotoelasticError) -> String {
    use miette::Diagnostic;
    match e.help() {
        Some(h) => format!("{e}\nhelp: {h}"),
        None => e.to_string(),
    }
}

/// A dict of per-contact arrays from rim contacts.
fn contacts_dict<'py>(py: Python<'py>, c: &[RimContact]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&RimContact) -> f64| arr1(py, c.iter().map(f).collect());
    d.set_item("angle_deg", col(&|c| c.angle_rad.to_degrees()))?;
    d.set_item("normal_n", col(&|c| c.normal_n))?;
    d.set_item("tangential_n", col(&|c| c.tangential_n))?;
    d.set_item("magnitude_n", col(&|c| c.magnitude()))?;
    d.set_item("alpha_deg", col(&|c| c.alpha().to_degrees()))?;
    Ok(d)
}

fn image_to_py<'py>(py: Python<'py>, img: Image) -> PyResult<Bound<'py, PyAny>> {
    let (h, w, c) = (img.height, img.width, img.channels);
    let arr = img.data.into_pyarray(py);
    Ok(if c == 1 {
        arr.reshape([h, w])?.into_any()
    } else {
        arr.reshape([h, w, c])?.into_any()
    })
}

/// render_disk(contacts=None, *, radius_m, thickness_m, fringe_value, load_n=None,
/// wavelength_m=550e-9, polariscope="dark", polariser_angle_deg=0.0, light="mono", i0=1.0,
/// pixels=256, pixel_m=None, field=1.1, supersample=2, noise=0.0, seed=1) -> (image, info)
///
/// One loaded disk through the polariscope, as `grainwave photoelastic disk` renders
/// `disk.png` (the float image, before PNG quantisation). The load is either `load_n`, a
/// diametric load P [N] at the top and bottom, or `contacts`: rows
/// (angle_deg, force_n[, alpha_deg]) = rim angle [deg] counter-clockwise from +x, force
/// magnitude [N], inclination to the inward normal [deg] (positive towards the
/// counter-clockwise tangent). `radius_m`, `thickness_m`: disk radius R and thickness L [m].
/// Optics as `render_network`. The image is `pixels` × `pixels`, centred on the disk, of
/// pixel size `pixel_m` [m], else of side `field`·2R. `noise`: Gaussian σ in units of `i0`
/// (seeded by `seed`); give `invert` the same `supersample`. Returns the float64 image (row 0 on top, +y up; h × w × 3 for
/// "white-rgb") and a dict: `pixel_m`, `x_left_m`, `y_top_m`, `centre_px` (x, y: the disk
/// centre in pixels from the top-left corner, the convention of `invert`), `radius_px`,
/// `contacts` (arrays angle_deg, normal_n, tangential_n, magnitude_n, alpha_deg),
/// `imbalance` (fx_n, fy_n, torque_nm, total_n), `balanced`, `fringe_value_n_per_m`,
/// `centre_fringe_order`. Unbalanced contacts give a `UserWarning` (the field is then their
/// quasi-static superposition).
#[pyfunction]
#[pyo3(signature = (contacts = None, *, radius_m, thickness_m, fringe_value, load_n = None,
    wavelength_m = 550e-9, polariscope = "dark", polariser_angle_deg = 0.0, light = "mono",
    i0 = 1.0, pixels = 256, pixel_m = None, field = 1.1, supersample = 2, noise = 0.0, seed = 1))]
#[allow(clippy::too_many_arguments)]
pub fn render_disk<'py>(
    py: Python<'py>,
    contacts: Option<Vec<Vec<f64>>>,
    radius_m: f64,
    thickness_m: f64,
    fringe_value: f64,
    load_n: Option<f64>,
    wavelength_m: f64,
    polariscope: &str,
    polariser_angle_deg: f64,
    light: &str,
    i0: f64,
    pixels: usize,
    pixel_m: Option<f64>,
    field: f64,
    supersample: usize,
    noise: f64,
    seed: u64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
    let optics = optics_of(
        fringe_value,
        wavelength_m,
        polariscope,
        polariser_angle_deg,
        light,
        i0,
    )?;
    let r = positive("radius_m", radius_m)?;
    let l = positive("thickness_m", thickness_m)?;
    let disk = match (load_n, contacts) {
        (Some(p), None) => {
            if !(p.is_finite() && p >= 0.0) {
                return Err(PyValueError::new_err(format!(
                    "invalid load_n = {p}: the diametric load must be a finite force >= 0 [N]"
                )));
            }
            LoadedDisk::diametric(r, l, p).map_err(photoelastic)?
        }
        (None, Some(rows)) => LoadedDisk::new(r, l, contacts_of(&rows)?).map_err(photoelastic)?,
        (Some(_), Some(_)) => {
            return Err(PyValueError::new_err(
                "give either load_n (a diametric load [N]) or contacts, not both",
            ));
        }
        (None, None) => {
            return Err(PyValueError::new_err(
                "no load: give load_n (a diametric load [N]) or contacts = [(angle_deg, force_n[, alpha_deg]), ...]",
            ));
        }
    };
    if pixels == 0 || pixels > 8192 {
        return Err(PyValueError::new_err(format!(
            "invalid pixels = {pixels}: must be 1..=8192, e.g. 256"
        )));
    }
    if !(noise.is_finite() && noise >= 0.0) {
        return Err(PyValueError::new_err(format!(
            "invalid noise = {noise}: must be a finite σ >= 0 (units of i0)"
        )));
    }
    let grid = match pixel_m {
        Some(p) => PixelGrid::square(0.0, 0.0, positive("pixel_m", p)? * pixels as f64, pixels),
        None => PixelGrid::square(0.0, 0.0, positive("field", field)? * 2.0 * r, pixels),
    }
    .map_err(photoelastic)?;
    let bal = disk.imbalance();
    if bal.relative(r) > 1e-9 {
        let msg = std::ffi::CString::new(format!(
            "the contact forces are not in balance (relative imbalance {:.2e}); the field is \
             their quasi-static superposition, not an exact equilibrium solution",
            bal.relative(r)
        ))
        .unwrap_or_default();
        PyErr::warn(py, &py.get_type::<PyUserWarning>(), &msg, 1)?;
    }
    let opts = RenderOptions { supersample };
    let result = py.detach(|| {
        crate::errors::catch(|| -> Result<Image, PhotoelasticError> {
            let mut img = grainwave_photoelastic::render::render_disk(&disk, &optics, &grid, &opts)?;
            img.add_gaussian_noise(noise * optics.i0, seed)?;
            Ok(img)
        })
    });
    let img = match result {
        Err(p) => return Err(panicked(p)),
        Ok(Err(e)) => return Err(photoelastic(e)),
        Ok(Ok(r)) => r,
    };
    let centre = disk.stress_at(0.0, 0.0);
    let (s1, s2) = centre.principal();
    let image = image_to_py(py, img)?;
    let info = guard(|| {
        let d = PyDict::new(py);
        d.set_item("pixel_m", grid.pixel_m)?;
        d.set_item("x_left_m", grid.x_left_m)?;
        d.set_item("y_top_m", grid.y_top_m)?;
        d.set_item(
            "centre_px",
            (-grid.x_left_m / grid.pixel_m, grid.y_top_m / grid.pixel_m),
        )?;
        d.set_item("radius_px", r / grid.pixel_m)?;
        d.set_item("contacts", contacts_dict(py, &disk.contacts)?)?;
        d.set_item("imbalance", to_py(py, &bal)?)?;
        d.set_item("balanced", bal.relative(r) < 1e-9)?;
        d.set_item("fringe_value_n_per_m", optics.fringe.n_per_m)?;
        d.set_item("centre_fringe_order", (s1 - s2) * l / optics.fringe.n_per_m)?;
        Ok(d)
    })?;
    Ok((image, info))
}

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
