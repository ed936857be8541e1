//! `grainwave.photoelastic`: force-network frames rendered through the polariscope as NumPy
//! images (the library entry point of `grainwave photoelastic render`).
use crate::errors::{self, guard, panicked};
use grainwave_photoelastic::error::PhotoelasticError;
use grainwave_photoelastic::network::Network;
use grainwave_photoelastic::optics::{FringeValue, Light, Optics, Polariscope};
use grainwave_photoelastic::render::RenderOptions;
use grainwave_photoelastic::scene::{bounds, fit_grid, render_frame};
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::exceptions::{PyFileNotFoundError, PyIndexError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// The photoelastic crate's errors.
pub fn photoelastic(e: PhotoelasticError) -> PyErr {
    use miette::Diagnostic;
    match e {
        PhotoelasticError::Io(i) => errors::io(i),
        e => {
            let help = e.help().map(|h| h.to_string());
            let msg = match help {
                Some(h) => format!("{e}\nhelp: {h}"),
                None => e.to_string(),
            };
            PyValueError::new_err(msg)
        }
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
    let optics = Optics {
        fringe,
        polariscope,
        light,
        i0: positive("i0", i0)?,
    };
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
