//! Progress of long work, and Ctrl-C.
//!
//! `progress=None` (the default) shows a bar on stderr in a terminal and nothing in a
//! notebook or a pipe; `True` always reports (a text bar in notebooks); `False` never; a
//! callable is called as `f(done, total)` and stops the work when it returns `False`. The
//! choice is made by `grainwave._progress.resolve`, in Python, where notebooks can be
//! recognised.
//!
//! The work runs without the GIL; every report re-attaches briefly to run pending signal
//! handlers (`Python::check_signals`), so Ctrl-C raises `KeyboardInterrupt` within one
//! report interval and the work stops cleanly (nothing half-written: output folders are
//! only created after the work has finished).
use crate::errors::RunInterrupted;
use indicatif::{ProgressBar, ProgressStyle};
use pyo3::prelude::*;
use pyo3::types::PyBool;

/// What a progress argument resolved to.
pub struct Reporter {
    bar: Option<ProgressBar>,
    callback: Option<Py<PyAny>>,
    /// the exception that stopped the work (KeyboardInterrupt, or the callback's)
    pub error: Option<PyErr>,
}

impl Reporter {
    /// Resolves `progress` (None, bool or callable) for `total` units named `unit`.
    pub fn new(
        py: Python<'_>,
        progress: Option<&Bound<'_, PyAny>>,
        total: u64,
        unit: &str,
    ) -> PyResult<Self> {
        let arg = match progress {
            Some(p) => p.clone(),
            None => py.None().into_bound(py),
        };
        let (bar, callback): (bool, Option<Bound<PyAny>>) = py
            .import("grainwave._progress")?
            .call_method1("resolve", (arg, unit))?
            .extract()?;
        let bar = bar.then(|| {
            let b = ProgressBar::new(total);
            let template = format!("{{spinner}} {{bar:40}} {{pos}}/{{len}} {unit}  {{per_sec}}  eta {{eta}}");
            if let Ok(style) = ProgressStyle::with_template(&template) {
                b.set_style(style);
            }
            b
        });
        Ok(Reporter {
            bar,
            callback: callback.map(Bound::unbind),
            error: None,
        })
    }

    /// A reporter that only watches for Ctrl-C.
    pub fn silent() -> Self {
        Reporter {
            bar: None,
            callback: None,
            error: None,
        }
    }

    /// Reports `done` of `total`; `false` means stop (Ctrl-C, or the callback said so or
    /// raised). Called without the GIL.
    pub fn tick(&mut self, done: u64, total: u64) -> bool {
        if self.error.is_some() {
            return false;
        }
        if let Some(b) = &self.bar {
            b.set_length(total);
            b.set_position(done);
        }
        let callback = &self.callback;
        let r = Python::attach(|py| -> PyResult<bool> {
            py.check_signals()?;
            if let Some(cb) = callback {
                let v = cb.call1(py, (done, total))?;
                if v.bind(py).is_instance_of::<PyBool>() && !v.extract::<bool>(py)? {
                    return Err(RunInterrupted::new_err(format!(
                        "the progress callback returned False at {done} of {total}"
                    )));
                }
            }
            Ok(true)
        });
        match r {
            Ok(go) => go,
            Err(e) => {
                self.error = Some(e);
                false
            }
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
