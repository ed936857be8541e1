//! Filters applied to each channel before picking.
//!
//! - [`zpk`]: zero–pole–gain algebra and SciPy's `zpk2sos`.
//! - [`sos`]: second-order sections, Butterworth design, `sosfilt`, `sosfiltfilt`.
//! - [`butterworth`]: the Butterworth [`Filter`] (zero-phase by default).
//!
//! A filter kind is one file implementing [`Filter`], registered in [`FilterKind`], in the
//! table of [`registry`] (name, description) and in [`build`].
pub mod butterworth;
pub mod registry;
pub mod sos;
pub mod zpk;

pub use sos::{Band, Sos};

use crate::error::Result;

/// A filter of one channel.
pub trait Filter: Send + Sync {
    /// Short description for summaries, e.g. `butterworth lowpass order 4 at 20000 Hz, zero-phase`.
    fn describe(&self) -> String;
    /// Filters `x − offset` into `out`; `work` is scratch space reused between calls.
    fn apply(&self, x: &[f64], offset: f64, out: &mut Vec<f64>, work: &mut Vec<f64>) -> Result<()>;

    /// Filters two channels (`a − offset_a`, `b − offset_b`); filters that can run both
    /// at once (interleaved) override this.
    #[allow(clippy::too_many_arguments)]
    fn apply_pair(
        &self,
        a: &[f64],
        offset_a: f64,
        b: &[f64],
        offset_b: f64,
        out: [&mut Vec<f64>; 2],
        work: &mut [Vec<f64>; 2],
    ) -> Result<()> {
        let [oa, ob] = out;
        self.apply(a, offset_a, oa, &mut work[0])?;
        self.apply(b, offset_b, ob, &mut work[1])
    }
}

/// The registered filter kinds (the `[filter] kind` key).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FilterKind {
    /// no filtering
    None,
    /// Butterworth low-pass at `cutoff_hz`
    Lowpass,
    /// Butterworth high-pass at `cutoff_hz` (removes offsets and drift)
    Highpass,
    /// Butterworth band-pass between `band_hz[0]` and `band_hz[1]`
    Bandpass,
}

/// What to build: kind, order, frequencies [Hz] and whether to run forward–backward.
#[derive(Debug, Clone, PartialEq)]
pub struct FilterSpec {
    /// kind
    pub kind: FilterKind,
    /// Butterworth order (per pass)
    pub order: usize,
    /// cutoff for low-/high-pass [Hz]
    pub cutoff_hz: f64,
    /// band edges for band-pass [Hz]
    pub band_hz: [f64; 2],
    /// forward–backward (`sosfiltfilt`) when true, causal (`sosfilt`) otherwise
    pub zero_phase: bool,
}

/// Builds the filter for sampling rate `fs_hz`; `None` for kind `none`.
pub fn build(spec: &FilterSpec, fs_hz: f64) -> Result<Option<Box<dyn Filter>>> {
    let band = match spec.kind {
        FilterKind::None => return Ok(None),
        FilterKind::Lowpass => Band::Lowpass(spec.cutoff_hz),
        FilterKind::Highpass => Band::Highpass(spec.cutoff_hz),
        FilterKind::Bandpass => Band::Bandpass(spec.band_hz[0], spec.band_hz[1]),
    };
    Ok(Some(Box::new(butterworth::Butterworth::new(
        spec.order,
        band,
        fs_hz,
        spec.zero_phase,
    )?)))
}
