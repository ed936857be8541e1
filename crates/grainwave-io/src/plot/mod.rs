//! Paper-quality figures written as PNG and SVG.
//!
//! A small declarative API over `plotters`: build a [`Figure`] of one or more panels
//! ([`Axes`]), add data, then [`Figure::save`] writes `stem.png` and `stem.svg` atomically.
//!
//! ```no_run
//! use grainwave_io::plot::{Figure, Marker};
//! let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
//! let v: Vec<f64> = t.iter().map(|t| (6.0 * t).sin()).collect();
//! let mut fig = Figure::new();
//! let ax = fig.axes();
//! ax.x_label("time [ms]").y_label("force [N]");
//! ax.line(&t, &v).label("sensor 1");
//! ax.scatter(&[0.5, 1.0], &[0.2, 0.4]).label("picks").marker(Marker::Diamond);
//! ax.curve(|t| 0.5 * t, 0.0, 2.0).label("theory");
//! fig.save(std::path::Path::new("out"), "trace")?;
//! # Ok::<(), grainwave_io::plot::PlotError>(())
//! ```
//!
//! - Lines, scatter (markers, y error bars), theory curves from closures, reference lines,
//!   shaded spans, text; linear or log axes (decade ticks); automatic or manual ranges.
//! - Heatmaps with a colour bar (viridis, magma, cividis, diverging; linear or log colour).
//! - Histograms (automatic or given bins), overlaid.
//! - Grids of panels, each with its own axes and title, and a figure title.
//!
//! NaN and infinite values are skipped (they break lines); on log axes non-positive values
//! are skipped too. Empty panels draw an empty frame marked "no data". Inconsistent input
//! (x and y of different lengths, heatmap size mismatch, bad ranges) is a [`PlotError`].
//!
//! PNG is drawn at twice the size and downsampled 2×2, which anti-aliases lines and text.
//! SVG text uses `font-family="DejaVu Sans, sans-serif"`; heatmaps and colour bars are
//! embedded as PNG `<image>`s with at most one pixel per cell and per screen pixel, so a
//! 100 × 6000 map stays well under 1 MB. Line series with more than 4 points per pixel
//! column are reduced to the per-column min/max envelope (same picture, smaller files).
//! See `docs/plots.md` for a gallery.

mod axes;
mod canvas;
mod colormap;
#[allow(clippy::all)]
mod colormap_data;
mod decor;
mod encode;
mod figure;
mod geom;
mod look;
mod panel;
mod panel_data;
mod prepare;
mod raster;
mod style;
mod ticks;

pub use axes::{Annotation, Axes, Bins, Heatmap, Histogram, LegendPos, RefLine, Scale, Series, Span};
pub use colormap::Colormap;
pub use figure::{Figure, Saved};
pub use style::{Color, Dash, Marker, PALETTE};

/// A figure could not be drawn or written.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum PlotError {
    /// The data or a setting is not valid.
    #[error("{what}: {message}")]
    #[diagnostic(code(grainwave::plot::invalid))]
    Invalid {
        /// what is wrong (panel, series, axis)
        what: String,
        /// why, and what would be valid
        message: String,
    },
    /// Drawing failed (a plotters or encoder error).
    #[error("drawing failed: {0}")]
    #[diagnostic(code(grainwave::plot::draw))]
    Draw(String),
    /// Writing a file failed.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Io(#[from] crate::IoError),
}

impl PlotError {
    pub(crate) fn invalid(what: impl Into<String>, message: impl Into<String>) -> Self {
        PlotError::Invalid {
            what: what.into(),
            message: message.into(),
        }
    }
}

#[cfg(test)]
mod tests;
