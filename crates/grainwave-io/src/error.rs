//! Errors of the I/O layer. Each names the path and says what would be valid.
use std::path::PathBuf;

/// An I/O failure, with the file it concerns.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum IoError {
    /// Writing a file failed.
    #[error("cannot write `{}`: {source}", path.display())]
    #[diagnostic(
        code(grainwave::io::write),
        help("check that the folder exists and is writable")
    )]
    Write {
        /// the file
        path: PathBuf,
        /// the cause
        #[source]
        source: std::io::Error,
    },
    /// Reading a file failed.
    #[error("cannot read `{}`: {source}", path.display())]
    #[diagnostic(code(grainwave::io::read))]
    Read {
        /// the file
        path: PathBuf,
        /// the cause
        #[source]
        source: std::io::Error,
    },
    /// The output folder exists and overwriting was not asked for.
    #[error("output folder `{}` already exists", path.display())]
    #[diagnostic(
        code(grainwave::io::exists),
        help("pass --overwrite to replace it, or choose another folder with --out")
    )]
    Exists {
        /// the folder
        path: PathBuf,
    },
    /// `--overwrite` was given for something grainwave did not write.
    #[error("will not replace `{}`: {why}", path.display())]
    #[diagnostic(
        code(grainwave::io::not_replaceable),
        help(
            "--overwrite replaces only a folder that grainwave wrote (with summary.json or failure.txt) or an empty one: choose another --out, or move it away yourself"
        )
    )]
    NotReplaceable {
        /// the file or folder
        path: PathBuf,
        /// why it is not grainwave's
        why: String,
    },
    /// A file's content is not what its format requires.
    #[error("`{}`: {message}", path.display())]
    #[diagnostic(code(grainwave::io::format))]
    Format {
        /// the file
        path: PathBuf,
        /// what is wrong, and what would be valid
        message: String,
    },
}

impl IoError {
    /// A write error for `path`.
    pub fn write(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        IoError::Write {
            path: path.into(),
            source,
        }
    }
    /// A read error for `path`.
    pub fn read(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        IoError::Read {
            path: path.into(),
            source,
        }
    }
    /// A format error for `path`.
    pub fn format(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        IoError::Format {
            path: path.into(),
            message: message.into(),
        }
    }
}
