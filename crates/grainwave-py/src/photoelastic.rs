//! `grainwave.photoelastic`: one loaded disk or a force-network frame rendered through the
//! polariscope as a NumPy image (`grainwave photoelastic disk` / `render`), and contact
//! forces inverted from a disk's image (`grainwave photoelastic invert`, in [`crate::inversion`]).
use crate::convert::{arr1, to_py};
use crate::errors::{self, guard, panicked};
use grainwave_photoelastic::error::PhotoelasticError;
use grainwave_photoelastic::image::{Image, PixelGrid};
use grainwave_photoelastic::network::Network;
use grainwave_photoelastic::optics::{FringeValue, Light, Optics, Polariscope};
use grainwave_photoelastic::render::RenderOptions;
use grainwave_photoelastic::scene::{bounds, fit_grid, render_frame};
use grainwave_photoelastic::{LoadedDisk, RimContact};
use numpy::{IntoPyArray, PyArrayMethods};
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

pub(crate) fn positive(name: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(PyValueError::new_err(format!(
            "invalid {name} = {v}: must be a finite number > 0 (SI units)"
        )))
    }
}

/// The polariscope of the Python calls (as `grainwave photoelastic`'s optics options).
pub(crate) fn optics_of(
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

pub(crate) fn image_to_py<'py>(py: Python<'py>, img: Image) -> PyResult<Bound<'py, PyAny>> {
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
