//! Filters and pickers of `grainwave-signal` on NumPy arrays: `butter` + `sosfilt` +
//! `sosfiltfilt` (SciPy's semantics), the tof filter `butterworth`, ObsPy's
//! `classic_sta_lta`, `recursive_sta_lta`, `trigger_onset`, `aic_simple`, and every tof
//! picker on a conditioned trace (`pick`, `pick_pair`).
use crate::convert::{arr1, arr2, check_finite, slice_of};
use crate::errors::{self, catch, panicked};
use grainwave_signal::config::TofConfig;
use grainwave_signal::filter::{self, Band, FilterKind, FilterSpec, Sos};
use grainwave_signal::pick::{self as gpick, Pulse, Trace, first_pulse, sta_lta, trigger};
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike1, PyArrayLike2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::Path;

type Arr1<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;
type Arr2<'py> = PyArrayLike2<'py, f64, AllowTypeChange>;

/// The band of `btype` at `cutoff_hz` (a number, or `[low, high]` for band-pass).
fn band(btype: &str, cutoff: &Bound<'_, PyAny>) -> PyResult<Band> {
    let two = || -> PyResult<(f64, f64)> {
        let v: Vec<f64> = cutoff
            .extract()
            .map_err(|_| errors::value("a band-pass needs cutoff_hz = (low, high) in Hz"))?;
        match v.as_slice() {
            [a, b] => Ok((*a, *b)),
            _ => Err(errors::value(format!(
                "a band-pass needs two cutoffs (low, high) in Hz, got {}",
                v.len()
            ))),
        }
    };
    let one = || -> PyResult<f64> {
        cutoff
            .extract::<f64>()
            .map_err(|_| errors::value(format!("a {btype} filter needs one cutoff_hz (a number in Hz)")))
    };
    Ok(match btype {
        "lowpass" | "low" => Band::Lowpass(one()?),
        "highpass" | "high" => Band::Highpass(one()?),
        "bandpass" | "band" => {
            let (a, b) = two()?;
            Band::Bandpass(a, b)
        }
        other => {
            return Err(errors::value(format!(
                "btype `{other}`: use \"lowpass\", \"highpass\" or \"bandpass\" (band-stop is not provided)"
            )));
        }
    })
}

fn sos_of(sos: &Arr2<'_>) -> PyResult<Sos> {
    let a = sos.as_array();
    if a.ncols() != 6 || a.nrows() == 0 {
        return Err(errors::value(format!(
            "sos must have shape (n_sections, 6), got {:?}",
            a.shape()
        )));
    }
    let sections: Vec<[f64; 6]> = a
        .rows()
        .into_iter()
        .map(|r| [r[0], r[1], r[2], r[3], r[4], r[5]])
        .collect();
    Sos::new(sections).map_err(errors::signal)
}

/// butter(order, cutoff_hz, fs_hz, btype="lowpass") -> ndarray (n_sections, 6)
///
/// Digital Butterworth filter as second-order sections, exactly
/// `scipy.signal.butter(order, cutoff_hz, btype, fs=fs_hz, output="sos")`. `cutoff_hz` [Hz]
/// is a number, or `(low, high)` for `btype="bandpass"`; `fs_hz` is the sampling rate [Hz].
#[pyfunction]
#[pyo3(signature = (order, cutoff_hz, fs_hz, btype = "lowpass"))]
pub fn butter<'py>(
    py: Python<'py>,
    order: usize,
    cutoff_hz: &Bound<'py, PyAny>,
    fs_hz: f64,
    btype: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let b = band(btype, cutoff_hz)?;
    let sos = Sos::butter(order, b, fs_hz).map_err(errors::signal)?;
    let flat: Vec<f64> = sos.sections().iter().flatten().copied().collect();
    arr2(py, sos.sections().len(), 6, flat)
}

/// sosfilt_zi(sos) -> ndarray (n_sections, 2): the steady-state initial conditions for a unit
/// step, as `scipy.signal.sosfilt_zi`.
#[pyfunction]
pub fn sosfilt_zi<'py>(py: Python<'py>, sos: Arr2<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let s = sos_of(&sos)?;
    let zi = s.zi();
    arr2(py, zi.len(), 2, zi.iter().flatten().copied().collect())
}

/// sosfilt(sos, x, zi=None) -> y, or (y, zf) when zi is given
///
/// Causal filtering by second-order sections (direct form II transposed), as
/// `scipy.signal.sosfilt`; `zi` (n_sections, 2) is the initial state.
#[pyfunction]
#[pyo3(signature = (sos, x, zi = None))]
pub fn sosfilt<'py>(
    py: Python<'py>,
    sos: Arr2<'py>,
    x: Arr1<'py>,
    zi: Option<Arr2<'py>>,
) -> PyResult<Bound<'py, PyAny>> {
    let s = sos_of(&sos)?;
    let mut y = x.as_array().to_vec();
    check_finite(&y, "x")?;
    let z0: Option<Vec<[f64; 2]>> = match &zi {
        None => None,
        Some(z) => {
            let a = z.as_array();
            if a.shape() != [s.sections().len(), 2] {
                return Err(errors::value(format!(
                    "zi must have shape ({}, 2), got {:?}",
                    s.sections().len(),
                    a.shape()
                )));
            }
            Some(a.rows().into_iter().map(|r| [r[0], r[1]]).collect())
        }
    };
    let zf = py.detach(|| s.filter_in_place(&mut y, z0.as_deref()));
    let y = arr1(py, y).into_any();
    if zi.is_some() {
        let zf = arr2(py, zf.len(), 2, zf.iter().flatten().copied().collect())?.into_any();
        return Ok((y, zf).into_pyobject(py)?.into_any());
    }
    Ok(y)
}

/// sosfiltfilt(sos, x, padlen=None) -> y
///
/// Zero-phase forward–backward filtering, exactly `scipy.signal.sosfiltfilt(sos, x,
/// padtype="odd", padlen=padlen)` (SciPy's default pad length when None). `x` must be longer
/// than the pad length.
#[pyfunction]
#[pyo3(signature = (sos, x, padlen = None))]
pub fn sosfiltfilt<'py>(
    py: Python<'py>,
    sos: Arr2<'py>,
    x: Arr1<'py>,
    padlen: Option<usize>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let s = sos_of(&sos)?;
    let v = x.as_array();
    let xs = slice_of(&v);
    check_finite(&xs, "x")?;
    let y = py.detach(|| s.filtfilt(&xs, padlen)).map_err(errors::signal)?;
    Ok(arr1(py, y))
}

/// butterworth(x, fs_hz, cutoff_hz, order=4, btype="lowpass", zero_phase=True) -> y
///
/// The filter `grainwave tof` applies to each channel (`[filter]` of tof.toml): Butterworth
/// of `order` at `cutoff_hz` [Hz] (or `(low, high)` for band-pass) for sampling rate
/// `fs_hz` [Hz], run forward–backward (`sosfiltfilt`) or, with `zero_phase=False`, causally.
#[pyfunction]
#[pyo3(signature = (x, fs_hz, cutoff_hz, order = 4, btype = "lowpass", zero_phase = true))]
pub fn butterworth<'py>(
    py: Python<'py>,
    x: Arr1<'py>,
    fs_hz: f64,
    cutoff_hz: &Bound<'py, PyAny>,
    order: usize,
    btype: &str,
    zero_phase: bool,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (kind, cutoff, bandhz) = match band(btype, cutoff_hz)? {
        Band::Lowpass(f) => (FilterKind::Lowpass, f, [0.0, 0.0]),
        Band::Highpass(f) => (FilterKind::Highpass, f, [0.0, 0.0]),
        Band::Bandpass(a, b) => (FilterKind::Bandpass, 0.0, [a, b]),
    };
    let spec = FilterSpec {
        kind,
        order,
        cutoff_hz: cutoff,
        band_hz: bandhz,
        zero_phase,
    };
    let f = filter::build(&spec, fs_hz)
        .map_err(errors::signal)?
        .ok_or_else(|| errors::value("no filter"))?;
    let v = x.as_array();
    let xs = slice_of(&v);
    check_finite(&xs, "x")?;
    let (mut out, mut work) = (Vec::new(), Vec::new());
    py.detach(|| f.apply(&xs, 0.0, &mut out, &mut work))
        .map_err(errors::signal)?;
    Ok(arr1(py, out))
}

/// classic_sta_lta(a, nsta, nlta) -> cf
///
/// ObsPy's `obspy.signal.trigger.classic_sta_lta`: mean square over the last `nsta` samples
/// divided by that over the last `nlta` (both windows ending at each sample), 0 before
/// sample `nlta − 1`. Windows in samples.
#[pyfunction]
pub fn classic_sta_lta<'py>(
    py: Python<'py>,
    a: Arr1<'py>,
    nsta: usize,
    nlta: usize,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v = a.as_array();
    let xs = slice_of(&v);
    check_finite(&xs, "a")?;
    let cf = py
        .detach(|| sta_lta::classic_sta_lta(&xs, nsta, nlta))
        .map_err(errors::signal)?;
    Ok(arr1(py, cf))
}

/// recursive_sta_lta(a, nsta, nlta) -> cf
///
/// ObsPy's `recursive_sta_lta` (Withers et al. 1998), time constants in samples; the first
/// `nlta` values are 0.
#[pyfunction]
pub fn recursive_sta_lta<'py>(
    py: Python<'py>,
    a: Arr1<'py>,
    nsta: usize,
    nlta: usize,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v = a.as_array();
    let xs = slice_of(&v);
    check_finite(&xs, "a")?;
    let cf = py
        .detach(|| sta_lta::recursive_sta_lta(&xs, nsta, nlta))
        .map_err(errors::signal)?;
    Ok(arr1(py, cf))
}

/// trigger_onset(charfct, thres1, thres2, max_len=9e99, max_len_delete=False) -> ndarray (k, 2)
///
/// ObsPy's `trigger_onset`: `[on, off]` sample pairs where the characteristic function rises
/// to `thres1` and falls below `thres2`. Always an int64 array of shape (k, 2) (ObsPy
/// returns an empty list when nothing triggers).
#[pyfunction]
#[pyo3(signature = (charfct, thres1, thres2, max_len = 9e99, max_len_delete = false))]
pub fn trigger_onset<'py>(
    py: Python<'py>,
    charfct: Arr1<'py>,
    thres1: f64,
    thres2: f64,
    max_len: f64,
    max_len_delete: bool,
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let v = charfct.as_array();
    let xs = slice_of(&v);
    let p = trigger::trigger_onset(&xs, thres1, thres2, max_len, max_len_delete);
    arr2(py, p.len(), 2, p.iter().flatten().copied().collect())
}

/// aic_simple(a) -> aic
///
/// ObsPy's `aic_simple` (Maeda 1985): `AIC[k] = (k+1)·ln var(a[:k+1]) + (N−k−2)·ln var(a[k+1:])`;
/// constant stretches give −inf, as in ObsPy.
#[pyfunction]
pub fn aic_simple<'py>(py: Python<'py>, a: Arr1<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v = a.as_array();
    let xs = slice_of(&v);
    check_finite(&xs, "a")?;
    let r = py.detach(|| gpick::aic::aic_simple(&xs));
    Ok(arr1(py, r))
}

/// The `[picker]` settings from keyword arguments (validated as tof.toml would be).
pub fn picker_config(kind: &str, settings: Option<&Bound<'_, PyDict>>) -> PyResult<TofConfig> {
    let mut table = toml::Table::new();
    table.insert("kind".into(), toml::Value::String(kind.to_string()));
    if let Some(s) = settings {
        let err = |k: &str, m: String| errors::config_key(&format!("picker.{k}"), m, None);
        for (k, v) in crate::convert::dict_to_table(s, "", &err)? {
            table.insert(k, v);
        }
    }
    let mut root = toml::Table::new();
    root.insert("picker".into(), toml::Value::Table(table));
    let text = toml::to_string(&root).map_err(|e| errors::value(e.to_string()))?;
    TofConfig::parse(Path::new("picker settings"), &text).map_err(errors::signal)
}

fn window(
    w: Option<(usize, usize)>,
    n: usize,
    default: std::ops::Range<usize>,
    what: &str,
) -> PyResult<std::ops::Range<usize>> {
    match w {
        None => Ok(default),
        Some((a, b)) if a <= b && b <= n => Ok(a..b),
        Some((a, b)) => Err(errors::value(format!(
            "{what} window ({a}, {b}) is not a range of sample indices within 0..{n}"
        ))),
    }
}

fn noise_sigma(x: &[f64], noise: &std::ops::Range<usize>) -> f64 {
    if noise.len() < 2 {
        return 0.0;
    }
    let w = &x[noise.clone()];
    let m = w.iter().sum::<f64>() / w.len() as f64;
    (w.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (w.len() - 1) as f64).sqrt()
}

/// A first pulse as a dict.
pub fn pulse_dict<'py>(py: Python<'py>, p: &Pulse) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("start", p.start)?;
    d.set_item("index", p.index)?;
    d.set_item("value", p.value)?;
    d.set_item("refined_index", p.refined_index)?;
    d.set_item("level", p.level)?;
    d.set_item("plateau", p.plateau)?;
    Ok(d)
}

fn pick_dict<'py>(
    py: Python<'py>,
    tr: &Trace,
    pulse: &Result<Pulse, String>,
    r: Result<f64, String>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let (idx, reason) = match (&pulse, r) {
        (Err(m), _) => (None, Some(m.clone())),
        (Ok(_), Ok(i)) if i.is_finite() => (Some(i), None),
        (Ok(_), Ok(_)) => (None, Some("the picker found no arrival".to_string())),
        (Ok(_), Err(m)) => (None, Some(m)),
    };
    d.set_item("index", idx)?;
    d.set_item("time_s", idx.map(|i| tr.time_of(i)))?;
    d.set_item("reason", reason)?;
    d.set_item(
        "pulse",
        pulse.as_ref().ok().map(|p| pulse_dict(py, p)).transpose()?,
    )?;
    d.set_item("noise_sigma", tr.noise_sigma)?;
    Ok(d)
}

struct Setup {
    cfg: TofConfig,
    noise: std::ops::Range<usize>,
    search: std::ops::Range<usize>,
    t0_s: f64,
}

fn setup(
    n: usize,
    dt_s: f64,
    kind: &str,
    n_pretrigger: usize,
    noise: Option<(usize, usize)>,
    search: Option<(usize, usize)>,
    settings: Option<&Bound<'_, PyDict>>,
) -> PyResult<Setup> {
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(errors::value(format!(
            "dt_s = {dt_s}: the sample interval must be > 0 s"
        )));
    }
    let cfg = picker_config(kind, settings)?;
    let noise = window(noise, n, 0..(n_pretrigger * 4 / 5).min(n), "noise")?;
    let search = window(search, n, noise.end..n, "search")?;
    if search.len() < 3 {
        return Err(errors::value(format!(
            "the search window {}..{} has fewer than 3 samples",
            search.start, search.end
        )));
    }
    Ok(Setup {
        cfg,
        noise,
        search,
        t0_s: -(n_pretrigger as f64) * dt_s,
    })
}

/// pick(x, dt_s, kind="fraction", *, n_pretrigger=0, noise=None, search=None, **settings) -> dict
///
/// One tof picker (`peak`, `fraction`, `sta_lta`, `recursive_sta_lta`, `aic`) on a
/// conditioned trace `x` (baseline removed, filtered, pulse positive, as `tof()` prepares
/// it). `dt_s`: sample interval [s]; times are `(i − n_pretrigger)·dt_s`. `noise`,
/// `search`: sample index ranges `(start, stop)`; defaults as tof: the first 80 % of the
/// pre-trigger samples, then from there to the end. `settings`: the `[picker]` keys of
/// tof.toml (`fraction`, `first_pulse_fraction`, `min_snr`, `sta_s`, `lta_s`,
/// `threshold_on`, `threshold_off`, ...). Returns `index` (fractional sample, or None),
/// `time_s`, `reason` (why there is no arrival), `pulse` (the first pulse) and
/// `noise_sigma`. For `xcorr` use `pick_pair`.
#[pyfunction]
#[pyo3(signature = (x, dt_s, kind = "fraction", *, n_pretrigger = 0, noise = None, search = None, **settings))]
#[allow(clippy::too_many_arguments)]
pub fn pick<'py>(
    py: Python<'py>,
    x: Arr1<'py>,
    dt_s: f64,
    kind: &str,
    n_pretrigger: usize,
    noise: Option<(usize, usize)>,
    search: Option<(usize, usize)>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    if kind == "xcorr" {
        return Err(errors::value(
            "the xcorr picker correlates two channels: use pick_pair(a, b, dt_s, \"xcorr\")",
        ));
    }
    let v = x.as_array();
    let xs = slice_of(&v);
    check_finite(&xs, "x")?;
    let s = setup(xs.len(), dt_s, kind, n_pretrigger, noise, search, settings)?;
    let picker = gpick::build(&s.cfg.picker.spec(), dt_s).map_err(errors::signal)?;
    let tr = Trace {
        x: &xs,
        dt_s,
        t0_s: s.t0_s,
        search: s.search.clone(),
        noise_sigma: noise_sigma(&xs, &s.noise),
    };
    let (pulse, r) = catch(|| {
        let pulse = first_pulse(&tr, s.cfg.picker.first_pulse_fraction, s.cfg.picker.min_snr);
        let r = picker.pick(&tr, pulse.as_ref().ok());
        (pulse, r)
    })
    .map_err(panicked)?;
    pick_dict(py, &tr, &pulse, r)
}

/// pick_pair(a, b, dt_s, kind="fraction", *, n_pretrigger=0, noise=None, search=None, **settings)
/// -> (dict, dict)
///
/// Like `pick` on two conditioned traces of equal length (the near and far sensor); the only
/// way to run `xcorr`, which times B from A by cross-correlation.
#[pyfunction]
#[pyo3(signature = (a, b, dt_s, kind = "fraction", *, n_pretrigger = 0, noise = None, search = None, **settings))]
#[allow(clippy::too_many_arguments)]
pub fn pick_pair<'py>(
    py: Python<'py>,
    a: Arr1<'py>,
    b: Arr1<'py>,
    dt_s: f64,
    kind: &str,
    n_pretrigger: usize,
    noise: Option<(usize, usize)>,
    search: Option<(usize, usize)>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let (va, vb) = (a.as_array(), b.as_array());
    let (xa, xb) = (slice_of(&va), slice_of(&vb));
    check_finite(&xa, "a")?;
    check_finite(&xb, "b")?;
    if xa.len() != xb.len() {
        return Err(errors::value(format!(
            "a has {} samples and b {}: the traces must have the same length",
            xa.len(),
            xb.len()
        )));
    }
    let s = setup(xa.len(), dt_s, kind, n_pretrigger, noise, search, settings)?;
    let picker = gpick::build(&s.cfg.picker.spec(), dt_s).map_err(errors::signal)?;
    let mk = |x| Trace {
        x,
        dt_s,
        t0_s: s.t0_s,
        search: s.search.clone(),
        noise_sigma: noise_sigma(x, &s.noise),
    };
    let (ta, tb) = (mk(&xa), mk(&xb));
    let (pa, pb, ra, rb) = catch(|| {
        let f = s.cfg.picker.first_pulse_fraction;
        let m = s.cfg.picker.min_snr;
        let (pa, pb) = (first_pulse(&ta, f, m), first_pulse(&tb, f, m));
        let (ra, rb) = picker.pick_pair(&ta, pa.as_ref().ok(), &tb, pb.as_ref().ok());
        (pa, pb, ra, rb)
    })
    .map_err(panicked)?;
    Ok((pick_dict(py, &ta, &pa, ra)?, pick_dict(py, &tb, &pb, rb)?))
}
