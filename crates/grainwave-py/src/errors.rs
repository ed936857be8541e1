//! Python exceptions of grainwave and the conversion of every library error into one.
//!
//! | library error | Python exception |
//! |---|---|
//! | scenario keys, values, TOML | `grainwave.ScenarioError` (a `ValueError`; `.key`, `.location`, `.help`) |
//! | `tof.toml` / settings keys | `grainwave.ConfigError` (a `ValueError`; `.key`, `.location`, `.help`) |
//! | bad arguments, bad file contents | `ValueError` |
//! | a missing file | `FileNotFoundError`; an existing output folder `FileExistsError` |
//! | other I/O | `OSError` (`PermissionError` where it is one) |
//! | frame index out of range | `IndexError` |
//! | an unstable run | `grainwave.SimulationError` (a `RuntimeError`) |
//! | a progress callback returned `False` | `grainwave.RunInterrupted` (a `RuntimeError`) |
//! | a panic (a bug) | `RuntimeError`, never a crash of the interpreter |
//!
//! Messages carry the library's text and, on a second line, its help.
use pyo3::exceptions::{
    PyFileExistsError, PyFileNotFoundError, PyIndexError, PyOSError, PyPermissionError, PyRuntimeError,
    PyValueError,
};
use pyo3::prelude::*;

pyo3::create_exception!(
    grainwave,
    ScenarioError,
    PyValueError,
    "A scenario key or value is not valid. `key` is the dotted key path (or None), `location` \
     the file:line:column or the `--set` that caused it, `help` what would be valid."
);
pyo3::create_exception!(
    grainwave,
    ConfigError,
    PyValueError,
    "A setting (a `tof.toml` key or a keyword argument) is not valid. `key` names it, \
     `location` the file and line, `help` what would be valid."
);
pyo3::create_exception!(
    grainwave,
    SimulationError,
    PyRuntimeError,
    "The engine refused the setup or the run went unstable (see the message for the step)."
);
pyo3::create_exception!(
    grainwave,
    RunInterrupted,
    PyRuntimeError,
    "A progress callback returned False: the run stopped and wrote nothing."
);

/// `message` plus `help: …` on its own line.
fn with_help(message: String, help: Option<&str>) -> String {
    match help {
        Some(h) if !h.is_empty() => format!("{message}\nhelp: {h}"),
        _ => message,
    }
}

/// An exception instance of class `E` with the attributes `key`, `location`, `help`.
fn keyed<E: pyo3::PyTypeInfo>(
    message: String,
    key: Option<String>,
    location: Option<String>,
    help: Option<String>,
) -> PyErr {
    Python::attach(|py| {
        let err = PyErr::from_type(py.get_type::<E>(), with_help(message.clone(), help.as_deref()));
        let v = err.value(py);
        // setting attributes on a fresh exception cannot fail in practice; if it does, the
        // exception still carries the whole message
        let _ = v.setattr("key", key);
        let _ = v.setattr("location", location);
        let _ = v.setattr("help", help);
        let _ = v.setattr("message", message);
        err
    })
}

/// A scenario error.
pub fn scenario(e: grainwave_sim::scenario::ScenarioError) -> PyErr {
    let message = e.to_string();
    keyed::<ScenarioError>(message, e.key.clone(), Some(e.location.clone()), e.help.clone())
}

/// A scenario error at `key` without a file location (e.g. a value given from Python).
pub fn scenario_key(key: &str, message: impl Into<String>) -> PyErr {
    keyed::<ScenarioError>(message.into(), Some(key.to_string()), None, None)
}

/// A settings error at `key`.
pub fn config_key(key: &str, message: impl Into<String>, help: Option<&str>) -> PyErr {
    keyed::<ConfigError>(
        message.into(),
        Some(key.to_string()),
        None,
        help.map(str::to_string),
    )
}

/// A `ValueError`.
pub fn value(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// `FileNotFoundError` with `filename` set.
pub fn not_found(path: &std::path::Path, what: &str) -> PyErr {
    PyFileNotFoundError::new_err((
        2i32,
        format!("{what} `{}` does not exist", path.display()),
        path.display().to_string(),
    ))
}

/// An I/O error of kind `kind` about `path`.
fn os(kind: std::io::ErrorKind, message: String, path: &std::path::Path) -> PyErr {
    let p = path.display().to_string();
    match kind {
        std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err((2i32, message, p)),
        std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err((13i32, message, p)),
        std::io::ErrorKind::AlreadyExists => PyFileExistsError::new_err((17i32, message, p)),
        _ => PyOSError::new_err(message),
    }
}

/// The I/O layer's errors.
pub fn io(e: grainwave_io::IoError) -> PyErr {
    use grainwave_io::IoError as E;
    use miette::Diagnostic;
    let help = e.help().map(|h| h.to_string());
    let message = with_help(e.to_string(), help.as_deref());
    match &e {
        E::Read { path, source } | E::Write { path, source } => os(source.kind(), message, path),
        E::Exists { path } => PyFileExistsError::new_err((
            17i32,
            format!(
                "output folder `{}` already exists\nhelp: pass overwrite=True to replace it, or choose another folder",
                path.display()
            ),
            path.display().to_string(),
        )),
        E::Format { .. } | E::NotReplaceable { .. } => PyValueError::new_err(message),
    }
}

/// The engine's errors.
pub fn dem(e: grainwave_dem::DemError) -> PyErr {
    use miette::Diagnostic;
    let help = e.help().map(|h| h.to_string());
    match e {
        grainwave_dem::DemError::Invalid { .. } => PyValueError::new_err(e.to_string()),
        grainwave_dem::DemError::Unstable { .. } | grainwave_dem::DemError::TooFast { .. } => {
            SimulationError::new_err(with_help(e.to_string(), help.as_deref()))
        }
    }
}

/// Errors of a run or sweep.
pub fn run(e: grainwave_sim::RunError) -> PyErr {
    use grainwave_sim::RunError as E;
    use miette::Diagnostic;
    let help = e.help().map(|h| h.to_string());
    match e {
        E::Scenario(s) => scenario(s),
        E::Dem(d) => dem(d),
        E::Io(i) => io(i),
        E::Plot(p) => PyRuntimeError::new_err(format!("drawing a plot failed: {p}")),
        E::Timestep { .. } => keyed::<ScenarioError>(
            e.to_string(),
            Some("simulation.timestep".into()),
            None,
            help.map(|h| h.replace("--force", "force=True")),
        ),
        E::Interrupted { step } => RunInterrupted::new_err(format!("interrupted at step {step}")),
        E::Restart { .. } | E::Sweep { .. } => {
            PyValueError::new_err(with_help(e.to_string(), help.as_deref()))
        }
    }
}

/// The signal crate's errors.
pub fn signal(e: grainwave_signal::SignalError) -> PyErr {
    use grainwave_signal::SignalError as E;
    match e {
        E::Io(i) => io(i),
        E::Plot(p) => PyRuntimeError::new_err(format!("drawing a plot failed: {p}")),
        E::Config {
            at,
            key,
            message,
            help,
        } => keyed::<ConfigError>(
            format!("{at}: `{key}`: {message}"),
            Some(key),
            Some(at.to_string()),
            help,
        ),
        E::File { at, message, help } => {
            PyValueError::new_err(with_help(format!("{at}: {message}"), help.as_deref()))
        }
        E::Invalid { message, help } => PyValueError::new_err(with_help(message, help.as_deref())),
    }
}

/// The video crate's errors.
pub fn video(e: grainwave_video::VideoError) -> PyErr {
    use grainwave_video::VideoError as E;
    use miette::Diagnostic;
    let help = e.help().map(|h| h.to_string());
    let message = with_help(e.to_string(), help.as_deref());
    match &e {
        E::Read { path, source } => os(source.kind(), message, path),
        E::Write { path, source } => os(source.kind(), message, path),
        E::FrameIndex { .. } => PyIndexError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// Runs `f`, turning a panic (a bug in grainwave) into a `RuntimeError` instead of letting it
/// cross into the interpreter.
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => Err(PyRuntimeError::new_err(format!(
            "internal error in grainwave (please report it with the input that caused it): {}",
            panic_text(&p)
        ))),
    }
}

/// Like [`guard`] for code that runs without the GIL: the panic becomes an `Err(message)`.
pub fn catch<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|p| panic_text(&p))
}

/// The `RuntimeError` for a panic message caught by [`catch`].
pub fn panicked(text: String) -> PyErr {
    PyRuntimeError::new_err(format!(
        "internal error in grainwave (please report it with the input that caused it): {text}"
    ))
}

fn panic_text(p: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".into()
    }
}
