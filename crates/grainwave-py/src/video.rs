//! `grainwave.video`: Phantom CINE files and image sequences as sequences of NumPy frames
//! (in the spirit of pims), ROI sums and wave fronts (`grainwave-video`).
//!
//! Readers are memory-mapped and not thread-safe, so a `Video` stays on the thread that
//! opened it and keeps the GIL; long ROI sums go in chunks of frames and check for Ctrl-C
//! between them.
use crate::convert::{arr1, arr2, to_py};
use crate::errors::{self, catch, guard, panicked};
use grainwave_video::front::{self, BaselineSpec, FrontConfig, PickTime};
use grainwave_video::pick::{PickerConfig, Polarity};
use grainwave_video::roi::{Roi, RoiSeries, SumOptions, check_unique_names, roi_sums};
use grainwave_video::{Frame, FrameSource, OpenOptions, Row, SampleFormat, VideoMeta};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PySlice, PySliceMethods};
use std::path::PathBuf;

/// A movie opened for reading: a Phantom CINE file (8/16-bit, P10, P12L), a multi-page TIFF,
/// or a folder/glob of PNG or TIFF frames. Index it like a sequence of frames:
/// `video[10]` is a 2-D array (height × width, uint8 or uint16, row 0 at the top),
/// `video[10:20]` and `video[[1, 5, 9]]` are 3-D arrays (frames × height × width),
/// negative indices count from the end, `len(video)` is the frame count.
#[pyclass(module = "grainwave.video", name = "Video", unsendable)]
pub struct PyVideo {
    src: Option<Box<dyn FrameSource>>,
    meta: VideoMeta,
}

fn path_of(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    let s: String = py.import("os")?.call_method1("fspath", (obj,))?.extract()?;
    Ok(PathBuf::from(s))
}

/// open_video(path, *, linearize_p10=False, frame_rate_hz=None, trigger_frame=None,
/// pixel_pitch_m=None) -> Video
///
/// Opens a movie; the kind is found from the file's first bytes. `linearize_p10`: map P10
/// codes to linear 12-bit values (CINE LinLUT). Image sequences carry no timing: give
/// `frame_rate_hz` [Hz] and `trigger_frame` (the frame at time 0), or a `sequence.toml`
/// beside them; `pixel_pitch_m` is the sensor pixel pitch [m].
#[pyfunction]
#[pyo3(signature = (path, *, linearize_p10 = false, frame_rate_hz = None, trigger_frame = None, pixel_pitch_m = None))]
pub fn open_video(
    py: Python<'_>,
    path: &Bound<'_, PyAny>,
    linearize_p10: bool,
    frame_rate_hz: Option<f64>,
    trigger_frame: Option<i64>,
    pixel_pitch_m: Option<f64>,
) -> PyResult<PyVideo> {
    let p = path_of(py, path)?;
    let s = p.to_string_lossy();
    if !p.exists() && !s.contains(['*', '?', '[']) {
        return Err(errors::not_found(&p, "movie"));
    }
    let mut opts = OpenOptions {
        linearize_p10,
        ..Default::default()
    };
    opts.sequence.frame_rate_hz = frame_rate_hz;
    opts.sequence.trigger_frame = trigger_frame;
    opts.sequence.pixel_pitch_m = pixel_pitch_m;
    let src = guard(|| grainwave_video::open(&p, opts).map_err(errors::video))?;
    let meta = src.meta().clone();
    Ok(PyVideo { src: Some(src), meta })
}

/// Copies a frame, top row first, into a 2-D array.
fn frame_array<'py>(py: Python<'py>, f: &Frame<'_>) -> PyResult<Bound<'py, PyAny>> {
    let (w, h) = (f.width(), f.height());
    match f.sample() {
        SampleFormat::U8 => {
            let mut v = Vec::with_capacity(w * h);
            for y in 0..h {
                if let Row::U8(r) = f.row(y) {
                    v.extend_from_slice(r);
                }
            }
            Ok(arr2(py, h, w, v)?.into_any())
        }
        SampleFormat::U16 => {
            let mut v = Vec::with_capacity(w * h);
            for y in 0..h {
                if let Row::U16(r) = f.row(y) {
                    v.extend_from_slice(r);
                }
            }
            Ok(arr2(py, h, w, v)?.into_any())
        }
    }
}

/// Parses ROI specs: `"[NAME=]strip:ROW[:HEIGHT]"`, `"[NAME=]rect:X:Y:W:H"`, `"full"`.
fn rois_of(specs: Vec<String>) -> PyResult<Vec<Roi>> {
    if specs.is_empty() {
        return Err(errors::value(
            "give at least one ROI, e.g. [\"upper=strip:100\", \"lower=strip:400\"]",
        ));
    }
    let rois = specs
        .iter()
        .map(|s| Roi::parse(s))
        .collect::<grainwave_video::Result<Vec<_>>>()
        .map_err(errors::video)?;
    check_unique_names(&rois).map_err(errors::video)?;
    Ok(rois)
}

impl PyVideo {
    fn src(&mut self) -> PyResult<&mut Box<dyn FrameSource>> {
        self.src
            .as_mut()
            .ok_or_else(|| errors::value("the video is closed"))
    }

    fn index(&self, i: i64) -> PyResult<usize> {
        let n = self.meta.frame_count as i64;
        let j = if i < 0 { i + n } else { i };
        if !(0..n).contains(&j) {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "frame {i} does not exist: `{}` has {n} frames (0..={})",
                self.meta.path.display(),
                n - 1
            )));
        }
        Ok(j as usize)
    }

    fn range_of(&self, frames: Option<&Bound<'_, PyAny>>) -> PyResult<std::ops::Range<usize>> {
        let n = self.meta.frame_count;
        let Some(f) = frames.filter(|f| !f.is_none()) else {
            return Ok(0..n);
        };
        if let Ok(s) = f.cast::<PySlice>() {
            let ind = s.indices(n as isize)?;
            if ind.step != 1 {
                return Err(errors::value("frames: a slice with step 1, e.g. slice(40, 120)"));
            }
            return Ok(ind.start as usize..(ind.stop.max(ind.start)) as usize);
        }
        let (a, b): (i64, i64) = f
            .extract()
            .map_err(|_| errors::value("frames: (start, stop) or a slice of frame indices"))?;
        let a = if a < 0 { a + n as i64 } else { a };
        let b = if b < 0 { b + n as i64 } else { b };
        if !(0 <= a && a < b && b <= n as i64) {
            return Err(errors::value(format!(
                "frames ({a}, {b}): a non-empty range within 0..{n}"
            )));
        }
        Ok(a as usize..b as usize)
    }

    /// ROI sums over `range`, in chunks with Ctrl-C checks between them.
    fn sums(&mut self, py: Python<'_>, rois: &[Roi], range: std::ops::Range<usize>) -> PyResult<RoiSeries> {
        let chunk = 256usize;
        let mut series: Option<RoiSeries> = None;
        let mut start = range.start;
        let src = self.src()?;
        while start < range.end {
            let end = (start + chunk).min(range.end);
            let opts = SumOptions {
                range: Some(start..end),
                ..Default::default()
            };
            let part = catch(|| roi_sums(src.as_mut(), rois, &opts, &mut |_, _| {}))
                .map_err(panicked)?
                .map_err(errors::video)?;
            series = Some(match series {
                None => part,
                Some(mut s) => {
                    s.frames.extend(part.frames);
                    for (a, b) in s.sums.iter_mut().zip(part.sums) {
                        a.extend(b);
                    }
                    match (&mut s.times_s, part.times_s) {
                        (Some(a), Some(b)) => a.extend(b),
                        _ => s.times_s = None,
                    }
                    s
                }
            });
            py.check_signals()?;
            start = end;
        }
        series.ok_or_else(|| errors::value("no frames to sum"))
    }
}

fn series_dict<'py>(py: Python<'py>, s: &RoiSeries) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("names", PyList::new(py, s.rois.iter().map(|r| r.name.clone()))?)?;
    d.set_item("rects", to_py(py, &s.rects)?)?;
    d.set_item(
        "frames",
        numpy::IntoPyArray::into_pyarray(s.frames.iter().map(|&f| f as i64).collect::<Vec<_>>(), py),
    )?;
    d.set_item("times_s", s.times_s.clone().map(|t| arr1(py, t)))?;
    let (k, n) = (s.sums.len(), s.frames.len());
    d.set_item(
        "sums",
        arr2(py, k, n, s.sums.iter().flatten().copied().collect::<Vec<u64>>())?,
    )?;
    Ok(d)
}

#[pymethods]
impl PyVideo {
    /// Number of frames.
    fn __len__(&self) -> usize {
        self.meta.frame_count
    }

    /// video[i] -> (height, width) array; video[a:b:s] or video[[i, j, ...]] -> (k, height, width).
    fn __getitem__<'py>(&mut self, py: Python<'py>, key: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        if let Ok(i) = key.extract::<i64>() {
            let i = self.index(i)?;
            return self.get_frame(py, i as i64);
        }
        let idx: Vec<usize> = if let Ok(s) = key.cast::<PySlice>() {
            let ind = s.indices(self.meta.frame_count as isize)?;
            let mut v = Vec::new();
            let mut i = ind.start;
            while (ind.step > 0 && i < ind.stop) || (ind.step < 0 && i > ind.stop) {
                v.push(i as usize);
                i += ind.step;
            }
            v
        } else {
            let list: Vec<i64> = key.extract().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(
                    "frames are indexed by an int, a slice or a list of ints",
                )
            })?;
            list.into_iter().map(|i| self.index(i)).collect::<PyResult<_>>()?
        };
        let (h, w) = (self.meta.height, self.meta.width);
        let frames: Vec<Bound<PyAny>> = idx
            .iter()
            .map(|&i| self.get_frame(py, i as i64))
            .collect::<PyResult<_>>()?;
        let np = py.import("numpy")?;
        if frames.is_empty() {
            let dtype = if self.meta.sample == SampleFormat::U8 {
                "uint8"
            } else {
                "uint16"
            };
            return np.call_method1("empty", ((0usize, h, w), dtype));
        }
        np.call_method1("stack", (PyList::new(py, frames)?,))
    }

    /// get_frame(i) -> (height, width) array of frame i (0-based file order).
    fn get_frame<'py>(&mut self, py: Python<'py>, i: i64) -> PyResult<Bound<'py, PyAny>> {
        let i = self.index(i)?;
        let src = self.src()?;
        let f = catch(|| src.frame(i)).map_err(panicked)?.map_err(errors::video)?;
        frame_array(py, &f)
    }

    fn __iter__(slf: PyRef<'_, Self>) -> PyResult<Py<PyAny>> {
        // iterate through __getitem__ over range(len)
        let py = slf.py();
        let n = slf.meta.frame_count;
        let me: Py<PyAny> = slf.into_pyobject(py)?.into_any().unbind();
        let gen_fn = py.import("grainwave.video")?.getattr("_iterate")?;
        Ok(gen_fn.call1((me, n))?.unbind())
    }

    /// (height, width) of a frame [px].
    #[getter]
    fn frame_shape(&self) -> (usize, usize) {
        (self.meta.height, self.meta.width)
    }

    /// The NumPy dtype of the frames (uint8 or uint16).
    #[getter]
    fn pixel_type<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let name = if self.meta.sample == SampleFormat::U8 {
            "uint8"
        } else {
            "uint16"
        };
        py.import("numpy")?.getattr("dtype")?.call1((name,))
    }

    /// Saved frame rate [Hz] (the rate of the frames in this file), or None if unknown.
    #[getter]
    fn frame_rate(&self) -> Option<f64> {
        self.meta.frame_rate_hz
    }

    /// Time of every frame relative to the trigger [s] (camera timestamps when the file has
    /// them, else image number / frame rate), or None when no frame rate is known.
    #[getter]
    fn times_s<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        let src = self.src.as_ref()?;
        let t: Option<Vec<f64>> = (0..self.meta.frame_count).map(|i| src.frame_time_s(i)).collect();
        t.map(|t| arr1(py, t))
    }

    /// Alias of `times_s` (seconds relative to the trigger).
    #[getter]
    fn timestamps<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.times_s(py)
    }

    /// get_time(i) -> float | None: time of frame i relative to the trigger [s].
    fn get_time(&self, i: i64) -> PyResult<Option<f64>> {
        let i = self.index(i)?;
        Ok(self.src.as_ref().and_then(|s| s.frame_time_s(i)))
    }

    /// Index of the trigger frame (time 0) in this file, or None.
    #[getter]
    fn trigger_index(&self) -> Option<usize> {
        self.meta.trigger_index()
    }

    /// Everything known about the movie (size, pixel format, significant bits, frame rate,
    /// first image number, exposure [s], black/white level, pixel pitch [m], time source,
    /// camera, warnings), as printed by `grainwave video info`.
    #[getter]
    fn meta<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.meta)
    }

    /// The file (or folder / pattern) it was opened from.
    #[getter]
    fn path(&self) -> String {
        self.meta.path.display().to_string()
    }

    /// roi_sums(rois, frames=None) -> dict
    ///
    /// Summed intensity `S_r(t) = Σ I(x, y, t)` of each ROI in each frame (exact integers).
    /// `rois`: specs `"[NAME=]strip:ROW[:HEIGHT]"` (full-width rows, height 10 by default),
    /// `"[NAME=]rect:X:Y:W:H"`, `"full"`; `frames`: `(start, stop)` or a slice (default all).
    /// Returns `names`, `rects` (x0, y0, x1, y1 in px), `frames` (indices), `times_s` (or
    /// None) and `sums` (ROIs × frames, uint64).
    #[pyo3(signature = (rois, frames = None))]
    fn roi_sums<'py>(
        &mut self,
        py: Python<'py>,
        rois: Vec<String>,
        frames: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let rois = rois_of(rois)?;
        let range = self.range_of(frames)?;
        let s = self.sums(py, &rois, range)?;
        series_dict(py, &s)
    }

    /// front(rois, frames=None, *, pixel_scale_m_per_px=None, distances_m=None, pick="start",
    /// k_sigma=5.0, persist=3, window=3, polarity="rise", baseline_frames=None) -> dict
    ///
    /// The wave front of `grainwave video front`: ROI sums (ROIs in the order the wave passes
    /// them), the arrival in each ROI (start/end of the sharp rise at sub-frame resolution,
    /// threshold crossing, midpoint), time of flight and speed between consecutive ROIs
    /// (distance from the ROI centres × `pixel_scale_m_per_px` [m/px], or `distances_m`, one
    /// per pair), and with ≥ 3 ROIs a line fit of position against time. `pick`: which time
    /// is the arrival (start, threshold, mid, end); `k_sigma`, `persist`, `window`: the
    /// picker; `polarity`: "rise" or "fall"; `baseline_frames`: the first N frames as
    /// baseline (default: the pre-trigger frames). Returns `arrivals`, `legs`,
    /// `speed_m_per_s`, `speed_px_per_s`, `position_fit_px`, `baseline_samples`, and `series`
    /// (the ROI sums, as `roi_sums` returns them).
    #[pyo3(signature = (rois, frames = None, *, pixel_scale_m_per_px = None, distances_m = None, pick = "start", k_sigma = 5.0, persist = 3, window = 3, polarity = "rise", baseline_frames = None))]
    #[allow(clippy::too_many_arguments)]
    fn front<'py>(
        &mut self,
        py: Python<'py>,
        rois: Vec<String>,
        frames: Option<&Bound<'py, PyAny>>,
        pixel_scale_m_per_px: Option<f64>,
        distances_m: Option<Vec<f64>>,
        pick: &str,
        k_sigma: f64,
        persist: usize,
        window: usize,
        polarity: &str,
        baseline_frames: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let pick_time: PickTime = pick.parse().map_err(errors::value)?;
        let polarity = match polarity {
            "rise" => Polarity::Rise,
            "fall" => Polarity::Fall,
            p => return Err(errors::value(format!("polarity `{p}`: \"rise\" or \"fall\""))),
        };
        let cfg = FrontConfig {
            picker: PickerConfig {
                k_sigma,
                persist,
                window,
                polarity,
            },
            baseline: baseline_frames.map_or(BaselineSpec::Auto, BaselineSpec::First),
            pick_time,
            pixel_scale_m_per_px,
            distances_m: distances_m.unwrap_or_default(),
        };
        cfg.picker.validate().map_err(errors::value)?;
        let rois = rois_of(rois)?;
        let range = self.range_of(frames)?;
        let s = self.sums(py, &rois, range)?;
        let r = catch(|| front::analyse(&s, &cfg))
            .map_err(panicked)?
            .map_err(errors::video)?;
        let d = to_py(py, &r)?.cast_into::<PyDict>()?;
        d.set_item("series", series_dict(py, &s)?)?;
        Ok(d)
    }

    /// close(): releases the file (the memory map). Further access raises ValueError.
    fn close(&mut self) {
        self.src = None;
    }

    fn __enter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    #[pyo3(signature = (*_args))]
    fn __exit__(&mut self, _args: &Bound<'_, pyo3::types::PyTuple>) {
        self.close();
    }

    fn __repr__(&self) -> String {
        let m = &self.meta;
        format!(
            "Video({:?}, {} frames of {}×{} px, {}, {})",
            m.path.display().to_string(),
            m.frame_count,
            m.width,
            m.height,
            m.pixel_format.describe(),
            m.frame_rate_hz
                .map_or("frame rate unknown".into(), |r| format!("{r} fps"))
        )
    }
}
