//! Arrival = the peak of the first pulse (the thesis's "peak" time of flight), refined to
//! sub-sample precision by a least-squares parabola over the samples within 20 % of the
//! peak value (the vertex; the three-point parabola when that fails), or the middle of the
//! clipped run for a saturated pulse.
use super::{Picker, Pulse, Trace};

/// The peak picker.
#[derive(Debug, Clone, Default)]
pub struct PeakPicker;

impl Picker for PeakPicker {
    fn name(&self) -> &'static str {
        "peak"
    }

    fn pick(&self, _tr: &Trace, pulse: Option<&Pulse>) -> Result<f64, String> {
        pulse
            .map(|p| p.refined_index)
            .ok_or_else(|| "no first pulse".into())
    }
}
