//! Cross-correlation of the two channels: the delay of B relative to A is the lag that
//! maximises `c(k) = Σ_i a[i]·b[i+k]` (SciPy's `correlate(b, a)` convention: a positive lag
//! means B is later), refined with a parabola through the three values around the maximum
//! (`δ = ½(c₋ − c₊)/(c₋ − 2c₀ + c₊)`). A's arrival is its fraction-of-peak crossing; B's is
//! A's plus the delay.
//!
//! The A window is the first pulse of A (from `pulse.start − (peak − start)` to
//! `peak + 2·(peak − start)`) unless `window` is set. Lags: ±`max_lag` samples when set;
//! otherwise within one window length of the offset between the two first peaks (so a
//! larger later pulse on B is not matched), or the whole search window when B has no
//! pulse. Computed with a real FFT.
use super::{Picker, Pulse, Trace, fraction::rising_crossing, pulse::parabolic_offset};
use realfft::RealFftPlanner;
use std::cell::RefCell;

thread_local! {
    static PLANNER: RefCell<RealFftPlanner<f64>> = RefCell::new(RealFftPlanner::new());
}

/// The cross-correlation picker.
#[derive(Debug, Clone)]
pub struct XcorrPicker {
    /// fraction of A's peak that times A
    pub fraction: f64,
    /// largest lag searched [samples]; 0 = the search window length
    pub max_lag: usize,
    /// A window length [samples]; 0 = the first pulse of A
    pub window: usize,
    /// normalised correlation below which the pick is rejected
    pub min_correlation: f64,
}

/// Result of a cross-correlation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Xcorr {
    /// delay of `b` after `a` [samples, sub-sample]
    pub lag: f64,
    /// normalised correlation at the integer maximum, in [−1, 1]
    pub coefficient: f64,
}

/// Delay of `b` relative to `a` over `a[win]`, lags in [−max_lag, max_lag].
pub fn delay(a: &[f64], b: &[f64], win: std::ops::Range<usize>, max_lag: usize) -> Option<Xcorr> {
    let l = max_lag.max(1) as i64;
    delay_in(a, b, win, -l, l)
}

/// Delay of `b` relative to `a` over `a[win]`, lags in [`lag_min`, `lag_max`] samples.
pub fn delay_in(
    a: &[f64],
    b: &[f64],
    win: std::ops::Range<usize>,
    lag_min: i64,
    lag_max: i64,
) -> Option<Xcorr> {
    let (ws, we) = (win.start, win.end.min(a.len()));
    if we <= ws + 2 || lag_max < lag_min {
        return None;
    }
    let m = we - ws;
    // b segment starts at ws + lag_min; c(k) = Σ_j a[ws+j]·b[ws+j+k]
    let span = (lag_max - lag_min) as usize;
    let nseg = m + span;
    let nfft = (m + nseg).next_power_of_two();
    let mut fa = vec![0.0; nfft];
    fa[..m].copy_from_slice(&a[ws..we]);
    let mut fb = vec![0.0; nfft];
    for (j, v) in fb.iter_mut().enumerate().take(nseg) {
        let i = ws as i64 + lag_min + j as i64;
        if i >= 0 && (i as usize) < b.len() {
            *v = b[i as usize];
        }
    }
    let corr = PLANNER.with(|p| {
        let mut p = p.borrow_mut();
        let fwd = p.plan_fft_forward(nfft);
        let inv = p.plan_fft_inverse(nfft);
        let mut sa = fwd.make_output_vec();
        let mut sb = fwd.make_output_vec();
        fwd.process(&mut fa, &mut sa).ok()?;
        fwd.process(&mut fb, &mut sb).ok()?;
        for (x, y) in sa.iter_mut().zip(&sb) {
            *x = x.conj() * y;
        }
        // the imaginary parts of the DC and Nyquist bins must be zero for the inverse
        if let Some(v) = sa.first_mut() {
            v.im = 0.0;
        }
        if let Some(v) = sa.last_mut() {
            v.im = 0.0;
        }
        let mut out = inv.make_output_vec();
        inv.process(&mut sa, &mut out).ok()?;
        Some(out)
    })?;
    let scale = 1.0 / nfft as f64;
    // c(k) for k = lag_min..=lag_max is corr[k − lag_min]
    let c: Vec<f64> = (0..=span).map(|s| corr[s] * scale).collect();
    let mut best = 0;
    for (s, v) in c.iter().enumerate() {
        if *v > c[best] {
            best = s;
        }
    }
    let delta = if best > 0 && best + 1 < c.len() {
        parabolic_offset(c[best - 1], c[best], c[best + 1])
    } else {
        0.0
    };
    let k = best as i64 + lag_min;
    let ea: f64 = a[ws..we].iter().map(|v| v * v).sum();
    let eb: f64 = (ws as i64 + k..we as i64 + k)
        .filter(|&i| i >= 0 && (i as usize) < b.len())
        .map(|i| b[i as usize] * b[i as usize])
        .sum();
    let coefficient = if ea > 0.0 && eb > 0.0 {
        (c[best] / (ea * eb).sqrt()).clamp(-1.0, 1.0)
    } else {
        0.0
    };
    Some(Xcorr {
        lag: k as f64 + delta,
        coefficient,
    })
}

impl Picker for XcorrPicker {
    fn name(&self) -> &'static str {
        "xcorr"
    }

    fn pick(&self, tr: &Trace, pulse: Option<&Pulse>) -> Result<f64, String> {
        let p = pulse.ok_or("no first pulse")?;
        rising_crossing(tr.x, p.index, self.fraction * p.value, tr.search.start)
            .ok_or_else(|| "the rising edge of the first pulse leaves the search window".into())
    }

    fn pick_pair(
        &self,
        a: &Trace,
        pa: Option<&Pulse>,
        b: &Trace,
        pb: Option<&Pulse>,
    ) -> (Result<f64, String>, Result<f64, String>) {
        let ta = self.pick(a, pa);
        let Some(p) = pa else {
            return (ta, Err("no first pulse on channel A to correlate".into()));
        };
        let peak = p.refined_index.max(p.start as f64);
        let rise = ((peak - p.start as f64).round() as usize).max(2);
        let peak_i = peak.round() as usize;
        let win = if self.window > 0 {
            let s = p.start.saturating_sub(self.window / 4).max(a.search.start);
            s..(s + self.window).min(a.x.len())
        } else {
            p.start.saturating_sub(rise).max(a.search.start)..(peak_i + 2 * rise).min(a.x.len())
        };
        // lags: ±max_lag when set; else around the first pulses' peak offset (± the window
        // length) when B's first pulse is known; else the whole search window
        let (lo, hi) = if self.max_lag > 0 {
            (-(self.max_lag as i64), self.max_lag as i64)
        } else if let Some(q) = pb {
            let d0 = (q.refined_index - p.refined_index).round() as i64;
            let w = (win.end - win.start) as i64;
            (d0 - w, d0 + w)
        } else {
            let l = a.search.end.saturating_sub(a.search.start) as i64;
            (-l, l)
        };
        let tb = match (&ta, delay_in(a.x, b.x, win, lo, hi)) {
            (_, None) => Err("cross-correlation window is empty".into()),
            (_, Some(x)) if x.coefficient < self.min_correlation => Err(format!(
                "weak correlation {:.2} (below {})",
                x.coefficient, self.min_correlation
            )),
            (Ok(t), Some(x)) => Ok(t + x.lag),
            (Err(e), Some(_)) => Err(e.clone()),
        };
        (ta, tb)
    }
}
