//! The AIC picker (Maeda 1985), with ObsPy's `aic_simple` (C `aic_simple.c`):
//! for k = 0..N−2, `AIC[k] = (k+1)·ln Var(a[0..=k]) + (N−k−2)·ln Var(a[k+1..])`, population
//! variances, the term of a one-sample block left out, `AIC[N−1] = AIC[N−2]`; N ≤ 2 gives
//! zeros. (vallenae's `aic` is a different formula with the same argmin in practice; we
//! match ObsPy.)
use super::{Picker, Pulse, Trace};

/// ObsPy's `aic_simple`. Constant stretches give −inf (the log of a zero variance).
pub fn aic_simple(a: &[f64]) -> Vec<f64> {
    aic_floored(a, 0.0)
}

/// `aic_simple` with each variance floored at `floor` (0: ObsPy's exactly).
pub fn aic_floored(a: &[f64], floor: f64) -> Vec<f64> {
    let n = a.len();
    if n <= 2 {
        return vec![0.0; n];
    }
    // Welford running variances, forward (var of a[0..=k]) and backward (var of a[k..])
    let welford = |it: &mut dyn Iterator<Item = f64>, out: &mut Vec<f64>| {
        let (mut mean, mut m2, mut cnt) = (0.0f64, 0.0f64, 0.0f64);
        for x in it {
            cnt += 1.0;
            let d = x - mean;
            mean += d / cnt;
            m2 += d * (x - mean);
            out.push(m2 / cnt);
        }
    };
    let mut fwd = Vec::with_capacity(n);
    welford(&mut a.iter().copied(), &mut fwd);
    let mut bwd = Vec::with_capacity(n);
    welford(&mut a.iter().rev().copied(), &mut bwd);
    bwd.reverse();
    let mut out = vec![0.0; n];
    for k in 0..n - 1 {
        let mut v = 0.0;
        if k >= 1 {
            v += (k + 1) as f64 * fwd[k].max(floor).ln();
        }
        if k + 2 < n {
            v += (n - k - 2) as f64 * bwd[k + 1].max(floor).ln();
        }
        out[k] = v;
    }
    out[n - 1] = out[n - 2];
    out
}

/// AIC over the window from the search start to the first pulse's peak; the arrival is the
/// minimum. Variances are floored at `0.01·σ² + (1e-4·peak)²` so that noise-free stretches
/// (simulations; the precursor of a zero-phase filter) do not send the AIC to −inf; on an
/// exactly constant stretch that is still −inf the arrival is the first sample after it.
/// The minimum is refined with a parabola through its neighbours.
#[derive(Debug, Clone, Default)]
pub struct AicPicker;

impl Picker for AicPicker {
    fn name(&self) -> &'static str {
        "aic"
    }

    fn pick(&self, tr: &Trace, pulse: Option<&Pulse>) -> Result<f64, String> {
        let p = pulse.ok_or("no first pulse to bound the AIC window")?;
        let start = tr.search.start;
        let end = (p.index + 1).min(tr.x.len());
        if end < start + 4 {
            return Err("the AIC window (search start to first peak) is shorter than 4 samples".into());
        }
        let floor = 0.01 * tr.noise_sigma.powi(2) + (1e-4 * p.value).powi(2);
        let aic = aic_floored(&tr.x[start..end], floor);
        let last_neg_inf = aic.iter().rposition(|v| *v == f64::NEG_INFINITY);
        if let Some(k) = last_neg_inf {
            return Ok((start + k + 1) as f64);
        }
        let mut best = 0;
        for (k, v) in aic.iter().enumerate() {
            if *v < aic[best] {
                best = k;
            }
        }
        let off = if best > 0 && best + 1 < aic.len() {
            super::pulse::parabolic_offset(aic[best - 1], aic[best], aic[best + 1])
        } else {
            0.0
        };
        Ok((start + best) as f64 + off)
    }
}
