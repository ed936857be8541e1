//! Arrival-time pickers.
//!
//! Each picker is one file implementing [`Picker`] and is registered in [`PickerKind`] and
//! in the table of [`registry`] (name, description, constructor used by [`build`]). All work on a conditioned [`Trace`] (baseline removed, filtered, polarity
//! applied so that the pulse is positive) and return a fractional sample index.
//!
//! | kind | file | definition |
//! |---|---|---|
//! | `peak` | [`peak`] | peak of the first pulse, parabolic sub-sample |
//! | `fraction` | [`fraction`] | first crossing of f·peak on the rising edge, linear interpolation |
//! | `sta_lta` / `recursive_sta_lta` | [`sta_lta`] | ObsPy's classic / recursive STA/LTA + `trigger_onset` |
//! | `aic` | [`aic`] | ObsPy's `aic_simple` minimum between search start and first peak |
//! | `xcorr` | [`xcorr`] | cross-correlation of the two channels, parabolic sub-sample lag |
pub mod aic;
pub mod fraction;
pub mod peak;
pub mod pulse;
pub mod registry;
pub mod sta_lta;
pub mod trigger;
pub mod xcorr;

pub use pulse::{Pulse, first_pulse};

use crate::error::Result;
use std::ops::Range;

/// A conditioned channel, ready for picking.
#[derive(Debug, Clone)]
pub struct Trace<'a> {
    /// samples (baseline removed, filtered, polarity applied)
    pub x: &'a [f64],
    /// sample interval [s]
    pub dt_s: f64,
    /// time of sample 0 relative to the trigger [s]
    pub t0_s: f64,
    /// samples searched for the arrival
    pub search: Range<usize>,
    /// noise standard deviation (noise window) in the trace's unit
    pub noise_sigma: f64,
}

impl Trace<'_> {
    /// Time [s, relative to the trigger] of a fractional sample index.
    pub fn time_of(&self, index: f64) -> f64 {
        self.t0_s + index * self.dt_s
    }
}

/// An arrival-time picker.
pub trait Picker: Send + Sync {
    /// Registry name (`fraction`, `peak`, ...).
    fn name(&self) -> &'static str;
    /// Arrival on one trace as a fractional sample index, or why there is none.
    fn pick(&self, trace: &Trace, pulse: Option<&Pulse>) -> std::result::Result<f64, String>;
    /// Arrivals on both traces; pickers that use both channels (cross-correlation)
    /// override this.
    fn pick_pair(
        &self,
        a: &Trace,
        pa: Option<&Pulse>,
        b: &Trace,
        pb: Option<&Pulse>,
    ) -> (std::result::Result<f64, String>, std::result::Result<f64, String>) {
        (self.pick(a, pa), self.pick(b, pb))
    }
}

/// The registered pickers (the `[picker] kind` key).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PickerKind {
    /// peak of the first pulse
    Peak,
    /// fraction of the first peak on its rising edge
    Fraction,
    /// classic STA/LTA
    StaLta,
    /// recursive STA/LTA
    RecursiveStaLta,
    /// Akaike information criterion (Maeda)
    Aic,
    /// cross-correlation of the two channels
    Xcorr,
}

impl PickerKind {
    /// All kinds, in the order documented (those of the [`registry`]).
    pub const ALL: [PickerKind; registry::PICKERS.len()] = {
        let mut all = [PickerKind::Peak; registry::PICKERS.len()];
        let mut i = 0;
        while i < all.len() {
            all[i] = registry::PICKERS[i].kind;
            i += 1;
        }
        all
    };

    /// All kinds, in the order documented (the [`registry`]).
    pub fn all() -> impl Iterator<Item = PickerKind> {
        registry::PICKERS.iter().map(|e| e.kind)
    }

    /// The registry name.
    pub fn name(self) -> &'static str {
        registry::entry(self).name
    }
}

/// Picker settings in physical units (seconds); converted to samples by [`build`].
#[derive(Debug, Clone, PartialEq)]
pub struct PickerSpec {
    /// which picker
    pub kind: PickerKind,
    /// fraction of the peak (fraction, xcorr)
    pub fraction: f64,
    /// STA window [s]
    pub sta_s: f64,
    /// LTA window [s]
    pub lta_s: f64,
    /// STA/LTA trigger-on threshold
    pub threshold_on: f64,
    /// STA/LTA trigger-off threshold
    pub threshold_off: f64,
    /// largest cross-correlation lag [s]; 0 = search window
    pub xcorr_max_lag_s: f64,
    /// cross-correlation window [s]; 0 = first pulse of A
    pub xcorr_window_s: f64,
    /// smallest accepted normalised correlation
    pub xcorr_min_correlation: f64,
}

/// Builds the picker for sample interval `dt_s` (the constructor of its [`registry`] entry).
pub fn build(spec: &PickerSpec, dt_s: f64) -> Result<Box<dyn Picker>> {
    (registry::entry(spec.kind).build)(spec, dt_s)
}
