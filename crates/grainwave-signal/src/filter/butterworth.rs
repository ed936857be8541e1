//! Butterworth filter as a [`Filter`]: SciPy-identical design, applied zero-phase
//! (`sosfiltfilt`, odd padding, default pad length) or causally (`sosfilt` from rest).
use super::{Band, Filter, Sos};
use crate::error::Result;

/// A designed Butterworth filter.
#[derive(Debug, Clone)]
pub struct Butterworth {
    sos: Sos,
    order: usize,
    band: Band,
    zero_phase: bool,
}

impl Butterworth {
    /// Designs the filter (`scipy.signal.butter(order, band, fs=fs_hz, output='sos')`).
    pub fn new(order: usize, band: Band, fs_hz: f64, zero_phase: bool) -> Result<Self> {
        Ok(Butterworth {
            sos: Sos::butter(order, band, fs_hz)?,
            order,
            band,
            zero_phase,
        })
    }

    /// The sections.
    pub fn sos(&self) -> &Sos {
        &self.sos
    }
}

impl Filter for Butterworth {
    fn describe(&self) -> String {
        let band = match self.band {
            Band::Lowpass(f) => format!("lowpass at {f} Hz"),
            Band::Highpass(f) => format!("highpass at {f} Hz"),
            Band::Bandpass(a, b) => format!("bandpass {a}-{b} Hz"),
        };
        let mode = if self.zero_phase {
            "zero-phase (forward-backward, odd padding)"
        } else {
            "causal"
        };
        format!("butterworth {band}, order {}, {mode}", self.order)
    }

    fn apply(&self, x: &[f64], offset: f64, out: &mut Vec<f64>, work: &mut Vec<f64>) -> Result<()> {
        if self.zero_phase {
            self.sos.filtfilt_offset_into(x, offset, None, work, out)
        } else {
            out.clear();
            out.extend(x.iter().map(|v| v - offset));
            self.sos.filter_in_place(out, None);
            Ok(())
        }
    }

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
        if self.zero_phase {
            self.sos
                .filtfilt_pair_into(a, offset_a, b, offset_b, work, oa, ob)
        } else {
            self.apply(a, offset_a, oa, &mut work[0])?;
            self.apply(b, offset_b, ob, &mut work[1])
        }
    }
}
