//! Errors of the photoelastic crate. Each names the argument, file, line or column concerned
//! and says what would be valid.
use std::path::PathBuf;

/// Everything that can go wrong in `grainwave-photoelastic`.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum PhotoelasticError {
    /// A numeric argument is out of its valid range (negative force, zero fringe value, ...).
    #[error("invalid {name} = {value}: {why}")]
    #[diagnostic(code(grainwave::photoelastic::argument), help("{help}"))]
    Argument {
        /// the argument's name (as the user spells it, e.g. `force` or `--fringe-value`)
        name: String,
        /// the offending value, as text
        value: String,
        /// what is wrong
        why: String,
        /// what would be valid
        help: String,
    },
    /// A contact point does not lie on the disk's rim.
    #[error(
        "contact {index} at ({x_m}, {y_m}) m is {distance_m} m from the centre of a disk of radius {radius_m} m: not on the rim"
    )]
    #[diagnostic(
        code(grainwave::photoelastic::off_rim),
        help(
            "contact points must lie on the rim within {tolerance_m} m; give the contact as a rim angle instead"
        )
    )]
    OffRim {
        /// the contact's index (0-based)
        index: usize,
        /// contact point x [m], relative to the disk centre
        x_m: f64,
        /// contact point y [m], relative to the disk centre
        y_m: f64,
        /// its distance from the centre [m]
        distance_m: f64,
        /// the disk radius [m]
        radius_m: f64,
        /// the accepted distance from the rim [m]
        tolerance_m: f64,
    },
    /// An image has no pixels, or none inside the region of interest.
    #[error("empty image: {what}")]
    #[diagnostic(
        code(grainwave::photoelastic::empty_image),
        help("give an image with at least a few pixels inside the disk")
    )]
    EmptyImage {
        /// what was empty
        what: String,
    },
    /// A computation produced NaN or infinity.
    #[error("non-finite result: {what}")]
    #[diagnostic(
        code(grainwave::photoelastic::non_finite),
        help("check the inputs for extreme values (forces, fringe value, radius)")
    )]
    NonFinite {
        /// where the value appeared
        what: String,
    },
    /// A force-network file is malformed.
    #[error("{}{}: {message}", path.display(), line.map(|l| format!(", line {l}")).unwrap_or_default())]
    #[diagnostic(code(grainwave::photoelastic::network), help("{help}"))]
    Network {
        /// the file
        path: PathBuf,
        /// 1-based line number, when known
        line: Option<u64>,
        /// what is wrong
        message: String,
        /// what would be valid
        help: String,
    },
    /// The inversion could not be set up or failed.
    #[error("force inversion: {message}")]
    #[diagnostic(code(grainwave::photoelastic::inversion), help("{help}"))]
    Inversion {
        /// what went wrong
        message: String,
        /// what to try
        help: String,
    },
    /// An image file could not be decoded or encoded.
    #[error("image `{}`: {message}", path.display())]
    #[diagnostic(
        code(grainwave::photoelastic::image),
        help("images are read as 8- or 16-bit PNG (grayscale or RGB)")
    )]
    ImageFile {
        /// the file
        path: PathBuf,
        /// what went wrong
        message: String,
    },
    /// Writing or reading a file failed.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Io(#[from] grainwave_io::IoError),
    /// Writing a movie (CINE) failed.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Video(#[from] grainwave_video::VideoError),
}

impl PhotoelasticError {
    /// An argument error.
    pub fn arg(
        name: impl Into<String>,
        value: impl std::fmt::Display,
        why: impl Into<String>,
        help: impl Into<String>,
    ) -> Self {
        PhotoelasticError::Argument {
            name: name.into(),
            value: value.to_string(),
            why: why.into(),
            help: help.into(),
        }
    }
}

/// Result alias of this crate.
pub type Result<T, E = PhotoelasticError> = std::result::Result<T, E>;

/// Checks that `value` is finite and strictly positive.
pub fn positive(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(PhotoelasticError::arg(
            name,
            value,
            "must be a finite number > 0",
            format!("give {name} as a positive number in SI units"),
        ))
    }
}

/// Checks that `value` is finite and ≥ 0.
pub fn non_negative(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(PhotoelasticError::arg(
            name,
            value,
            "must be a finite number ≥ 0",
            format!("give {name} as a non-negative number in SI units"),
        ))
    }
}

/// Checks that `value` is finite.
pub fn finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(PhotoelasticError::arg(
            name,
            value,
            "must be a finite number",
            format!("give {name} as a finite number"),
        ))
    }
}
