//! The first pulse of a conditioned trace: the thing whose peak height is the amplitude
//! p₁, p₂ of thesis eq. 3.7 and whose rising edge the fraction picker times.
//!
//! Definition (ours, made explicit): in the search window, let `m` be the largest sample.
//! The detection level is `h = max(first_pulse_fraction·m, min_snr·σ)`, σ the noise
//! standard deviation of the noise window. The first pulse is the first run of consecutive
//! samples ≥ h; its peak is the largest sample of that run (the first, if several are
//! equal, as on a clipped plateau). So a larger second peak later does not steal the
//! pick, and noise wiggles on the top of the pulse do not split it.
use super::Trace;

/// The first pulse found in a trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulse {
    /// first sample ≥ the detection level
    pub start: usize,
    /// sample of the peak
    pub index: usize,
    /// peak value (in the trace's unit, polarity applied)
    pub value: f64,
    /// peak position refined by a least-squares parabola over the top 20 % of the peak
    /// (three-point parabola as a fallback; middle of the plateau when clipped) [samples]
    pub refined_index: f64,
    /// the detection level h
    pub level: f64,
    /// number of consecutive samples at exactly the peak value (> 2 suggests clipping)
    pub plateau: usize,
}

/// Finds the first pulse, or says why there is none.
pub fn first_pulse(tr: &Trace, first_pulse_fraction: f64, min_snr: f64) -> Result<Pulse, String> {
    let (s, e) = (tr.search.start, tr.search.end.min(tr.x.len()));
    if e <= s + 2 {
        return Err("the search window has fewer than 3 samples".into());
    }
    let w = &tr.x[s..e];
    let m = w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if m.is_nan() || m <= 0.0 {
        return Err("no positive excursion in the search window (check the polarity)".into());
    }
    let noise_level = min_snr * tr.noise_sigma;
    if m < noise_level {
        return Err(format!(
            "largest excursion {m:.4e} is below {min_snr} × the noise σ {:.3e}",
            tr.noise_sigma
        ));
    }
    let level = (first_pulse_fraction * m).max(noise_level);
    let start = w.iter().position(|&v| v >= level).ok_or("no pulse")? + s;
    let mut end = start;
    while end < e && tr.x[end] >= level {
        end += 1;
    }
    let mut index = start;
    for i in start..end {
        if tr.x[i] > tr.x[index] {
            index = i;
        }
    }
    let value = tr.x[index];
    let mut plateau = 1;
    while index + plateau < end && tr.x[index + plateau] == value {
        plateau += 1;
    }
    let refined_index = if plateau == 1 && index > 0 && index + 1 < tr.x.len() {
        fit_vertex(tr.x, index, value - 0.2 * value.abs(), 100)
            .unwrap_or_else(|| index as f64 + parabolic_offset(tr.x[index - 1], value, tr.x[index + 1]))
    } else {
        index as f64 + (plateau - 1) as f64 / 2.0
    };
    Ok(Pulse {
        start,
        index,
        value,
        refined_index,
        level,
        plateau,
    })
}

/// Vertex of the least-squares parabola through the contiguous samples ≥ `level` around
/// the maximum at `index` (at most `reach` samples each way, at least one): the peak time of
/// a broad, noisy peak, far steadier than the three-point parabola.
pub fn fit_vertex(x: &[f64], index: usize, level: f64, reach: usize) -> Option<f64> {
    let mut a = index;
    while a > 0 && index - a < reach && x[a - 1] >= level {
        a -= 1;
    }
    let mut b = index;
    while b + 1 < x.len() && b - index < reach && x[b + 1] >= level {
        b += 1;
    }
    let (a, b) = (
        a.min(index.saturating_sub(1)),
        b.max((index + 1).min(x.len() - 1)),
    );
    if b < a + 2 {
        return None;
    }
    // normal equations in u = i − index
    let mut s = [0.0f64; 5];
    let mut t = [0.0f64; 3];
    for (i, &xi) in x.iter().enumerate().take(b + 1).skip(a) {
        let u = i as f64 - index as f64;
        let mut p = 1.0;
        for k in s.iter_mut() {
            *k += p;
            p *= u;
        }
        t[0] += xi;
        t[1] += xi * u;
        t[2] += xi * u * u;
    }
    let m = nalgebra::Matrix3::new(s[0], s[1], s[2], s[1], s[2], s[3], s[2], s[3], s[4]);
    let c = m.lu().solve(&nalgebra::Vector3::new(t[0], t[1], t[2]))?;
    if c[2].is_nan() || c[2] >= 0.0 {
        return None;
    }
    let v = -c[1] / (2.0 * c[2]);
    (v.is_finite() && v >= (a as f64 - index as f64) && v <= (b as f64 - index as f64))
        .then_some(index as f64 + v)
}

/// Vertex offset (in samples, within ±0.5) of the parabola through (−1, ym), (0, y0),
/// (1, yp): `δ = ½(ym − yp)/(ym − 2y0 + yp)`.
pub fn parabolic_offset(ym: f64, y0: f64, yp: f64) -> f64 {
    let den = ym - 2.0 * y0 + yp;
    if den.abs() < f64::MIN_POSITIVE || !den.is_finite() {
        return 0.0;
    }
    (0.5 * (ym - yp) / den).clamp(-0.5, 0.5)
}
