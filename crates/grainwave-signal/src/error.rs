//! Errors of the signal crate. Each names the file (and line or key where there is one)
//! and says what would be valid. They carry no diagnostic code: the message starts with
//! the file, key or flag the user gave, not with an internal name.
use std::path::{Path, PathBuf};

/// Where in a file something went wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct Location {
    /// the file
    pub path: PathBuf,
    /// 1-based line, when the file is text
    pub line: Option<usize>,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(l) => write!(f, "`{}` line {l}", self.path.display()),
            None => write!(f, "`{}`", self.path.display()),
        }
    }
}

/// A failure of reading, configuring or analysing sensor records.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum SignalError {
    /// A record or log file cannot be used.
    #[error("{at}: {message}")]
    File {
        /// file and line
        at: Location,
        /// what is wrong
        message: String,
        /// what would be valid
        #[help]
        help: Option<String>,
    },
    /// A configuration key (in `tof.toml` or on the command line) is not valid.
    #[error("{at}: `{key}`: {message}")]
    Config {
        /// file and line (the file is `command line` for flags)
        at: Location,
        /// dotted key, e.g. `sensors.distance_m`
        key: String,
        /// what is wrong
        message: String,
        /// what would be valid
        #[help]
        help: Option<String>,
    },
    /// An argument of a library function is out of range (filter design, picker settings).
    #[error("{message}")]
    Invalid {
        /// what is wrong
        message: String,
        /// what would be valid
        #[help]
        help: Option<String>,
    },
    /// Reading or writing failed.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Io(#[from] grainwave_io::IoError),
    /// A figure could not be drawn or written.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Plot(#[from] grainwave_io::plot::PlotError),
}

impl SignalError {
    /// A problem with `path` at `line`.
    pub fn file(path: &Path, line: Option<usize>, message: impl Into<String>) -> Self {
        SignalError::File {
            at: Location {
                path: path.to_path_buf(),
                line,
            },
            message: message.into(),
            help: None,
        }
    }

    /// A problem with `path` at `line`, with advice.
    pub fn file_help(
        path: &Path,
        line: Option<usize>,
        message: impl Into<String>,
        help: impl Into<String>,
    ) -> Self {
        SignalError::File {
            at: Location {
                path: path.to_path_buf(),
                line,
            },
            message: message.into(),
            help: Some(help.into()),
        }
    }

    /// A bad configuration key.
    pub fn config(
        path: &Path,
        line: Option<usize>,
        key: impl Into<String>,
        message: impl Into<String>,
        help: Option<String>,
    ) -> Self {
        SignalError::Config {
            at: Location {
                path: path.to_path_buf(),
                line,
            },
            key: key.into(),
            message: message.into(),
            help,
        }
    }

    /// An invalid argument.
    pub fn invalid(message: impl Into<String>, help: Option<&str>) -> Self {
        SignalError::Invalid {
            message: message.into(),
            help: help.map(str::to_string),
        }
    }
}

/// Result with [`SignalError`].
pub type Result<T> = std::result::Result<T, SignalError>;
