//! Sub-step interpolation of crossings and peaks.

/// Time at which a linear interpolant from `(t0, y0)` to `(t0 + dt, y1)` reaches `level`.
#[inline]
pub fn crossing_time(t0: f64, dt: f64, y0: f64, y1: f64, level: f64) -> f64 {
    let dy = y1 - y0;
    if dy == 0.0 {
        return t0 + dt;
    }
    t0 + dt * ((level - y0) / dy).clamp(0.0, 1.0)
}

/// Vertex of the parabola through `(t1 − dt, y0)`, `(t1, y1)`, `(t1 + dt, y2)` where `y1`
/// is the largest sample: returns `(t_peak, y_peak)`.
#[inline]
pub fn parabolic_peak(t1: f64, dt: f64, y0: f64, y1: f64, y2: f64) -> (f64, f64) {
    let curv = y0 - 2.0 * y1 + y2;
    if curv >= 0.0 || !curv.is_finite() {
        return (t1, y1);
    }
    let off = (0.5 * (y0 - y2) / curv).clamp(-0.5, 0.5);
    (t1 + off * dt, y1 - 0.25 * (y0 - y2) * off)
}

/// The largest value of a series seen at every step, refined within the step by the
/// parabola through the three samples around the discrete maximum ([`parabolic_peak`]):
/// a force peak between two steps is found to O(Δt²) instead of at the sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PeakTracker {
    /// the last sample (t, y)
    last: Option<(f64, f64)>,
    /// the largest sample and its neighbours
    best: Option<Best>,
}

/// The largest sample of a [`PeakTracker`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Best {
    t: f64,
    y: f64,
    before: Option<f64>,
    after: Option<f64>,
    /// the spacing of the samples [s]
    step: f64,
}

impl PeakTracker {
    /// Adds the sample `y` at time `t` (samples one step apart).
    pub fn observe(&mut self, t: f64, y: f64) {
        if let Some(b) = self.best.as_mut()
            && b.after.is_none()
            && self.last.is_some_and(|(tl, _)| tl == b.t)
        {
            b.after = Some(y);
        }
        if self.best.is_none_or(|b| y > b.y) {
            let (before, step) = match self.last {
                Some((tl, yl)) => (Some(yl), t - tl),
                None => (None, 0.0),
            };
            self.best = Some(Best {
                t,
                y,
                before,
                after: None,
                step,
            });
        }
        self.last = Some((t, y));
    }

    /// (time, value) of the peak, `None` before the first sample.
    pub fn peak(&self) -> Option<(f64, f64)> {
        let b = self.best?;
        Some(match (b.before, b.after) {
            (Some(y0), Some(y2)) if b.step > 0.0 => parabolic_peak(b.t, b.step, y0, b.y, y2),
            _ => (b.t, b.y),
        })
    }

    /// The peak value, or `floor` when none is larger (or before the first sample).
    pub fn max_or(&self, floor: f64) -> f64 {
        self.peak().map_or(floor, |p| p.1.max(floor))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabola_recovers_exact_vertex() {
        let f = |t: f64| 3.0 - 2.0 * (t - 0.37).powi(2);
        let (t, y) = parabolic_peak(0.0, 1.0, f(-1.0), f(0.0), f(1.0));
        assert!((t - 0.37).abs() < 1e-12 && (y - 3.0).abs() < 1e-12);
    }

    #[test]
    fn tracker_refines_a_peak_between_samples() {
        let f = |t: f64| 5.0 - 40.0 * (t - 0.213).powi(2);
        let mut p = PeakTracker::default();
        for k in 0..20 {
            p.observe(0.05 * k as f64, f(0.05 * k as f64));
        }
        let (t, y) = p.peak().unwrap();
        assert!((t - 0.213).abs() < 1e-12 && (y - 5.0).abs() < 1e-12, "{t} {y}");
        // a maximum at the last sample is that sample
        let mut q = PeakTracker::default();
        for k in 0..5 {
            q.observe(k as f64, k as f64);
        }
        assert_eq!(q.peak(), Some((4.0, 4.0)));
        assert_eq!(PeakTracker::default().max_or(0.0), 0.0);
    }

    #[test]
    fn crossing_is_linear() {
        assert!((crossing_time(1.0, 0.5, -1.0, 3.0, 0.0) - 1.125).abs() < 1e-15);
    }
}
