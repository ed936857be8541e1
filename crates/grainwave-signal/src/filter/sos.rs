//! Second-order sections: Butterworth design (`scipy.signal.butter(..., output='sos')`),
//! causal filtering (`sosfilt`) and zero-phase forward–backward filtering
//! (`sosfiltfilt`, default odd padding). Semantics: `../shared/reference/analysis-anchors.md` §4.
use super::zpk;
use crate::error::{Result, SignalError};

/// Which band a Butterworth filter passes. Frequencies in Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Band {
    /// passes below the cutoff [Hz]
    Lowpass(f64),
    /// passes above the cutoff [Hz]
    Highpass(f64),
    /// passes between the two cutoffs [Hz]
    Bandpass(f64, f64),
}

/// A cascade of biquads `[b0, b1, b2, 1, a1, a2]` (a0 normalised to 1).
#[derive(Debug, Clone, PartialEq)]
pub struct Sos {
    sections: Vec<[f64; 6]>,
}

impl Sos {
    /// Sections as given (each `[b0, b1, b2, a0, a1, a2]`; normalised so that a0 = 1).
    pub fn new(sections: Vec<[f64; 6]>) -> Result<Self> {
        if sections.is_empty() {
            return Err(SignalError::invalid("a filter needs at least one section", None));
        }
        let mut s = sections;
        for (i, sec) in s.iter_mut().enumerate() {
            let a0 = sec[3];
            if !(a0.is_finite() && a0 != 0.0) || sec.iter().any(|v| !v.is_finite()) {
                return Err(SignalError::invalid(
                    format!("section {i} is not valid (a0 = {a0}, coefficients must be finite)"),
                    None,
                ));
            }
            for v in sec.iter_mut() {
                *v /= a0;
            }
        }
        Ok(Sos { sections: s })
    }

    /// Digital Butterworth filter of `order` for `band` at sampling rate `fs_hz`, exactly as
    /// `scipy.signal.butter(order, Wn, btype, fs=fs_hz, output='sos')`: analog prototype,
    /// pre-warped `4·tan(πWn/2)`, frequency transform, bilinear transform, `zpk2sos`.
    pub fn butter(order: usize, band: Band, fs_hz: f64) -> Result<Self> {
        if order == 0 || order > 24 {
            return Err(SignalError::invalid(
                format!("filter order {order} is not valid"),
                Some("use an order between 1 and 24 (4 is typical)"),
            ));
        }
        if !(fs_hz.is_finite() && fs_hz > 0.0) {
            return Err(SignalError::invalid(
                format!("sampling rate {fs_hz} Hz is not valid"),
                None,
            ));
        }
        let nyq = fs_hz / 2.0;
        let check = |f: f64| -> Result<f64> {
            let wn = f / nyq;
            if !(wn > 0.0 && wn < 1.0) {
                return Err(SignalError::invalid(
                    format!(
                        "cutoff {f} Hz is not between 0 and the Nyquist frequency {nyq} Hz (sampling at {fs_hz} Hz)"
                    ),
                    Some("choose a cutoff below half the sampling rate, or no filter"),
                ));
            }
            Ok(wn)
        };
        let warp = |wn: f64| 4.0 * (std::f64::consts::PI * wn / 2.0).tan();
        let proto = zpk::buttap(order);
        let analog = match band {
            Band::Lowpass(f) => zpk::lp2lp(&proto, warp(check(f)?)),
            Band::Highpass(f) => zpk::lp2hp(&proto, warp(check(f)?)),
            Band::Bandpass(lo, hi) => {
                let (w0, w1) = (check(lo)?, check(hi)?);
                if w0 >= w1 {
                    return Err(SignalError::invalid(
                        format!("band-pass [{lo}, {hi}] Hz: the lower edge must be below the upper"),
                        None,
                    ));
                }
                let (a, b) = (warp(w0), warp(w1));
                zpk::lp2bp(&proto, (a * b).sqrt(), b - a)
            }
        };
        let digital = zpk::bilinear(&analog, 2.0);
        let sections = zpk::zpk2sos(&digital).map_err(|m| SignalError::invalid(m, None))?;
        Ok(Sos { sections })
    }

    /// The sections.
    pub fn sections(&self) -> &[[f64; 6]] {
        &self.sections
    }

    /// SciPy's `sosfilt_zi`: the state of each section for a unit step in steady state.
    pub fn zi(&self) -> Vec<[f64; 2]> {
        let mut scale = 1.0;
        self.sections
            .iter()
            .map(|s| {
                let (b0, b1, b2, a1, a2) = (s[0], s[1], s[2], s[4], s[5]);
                // lfilter_zi for a biquad: solve (I − A) zi = b[1:] − a[1:]·b0
                let (r1, r2) = (b1 - a1 * b0, b2 - a2 * b0);
                // I − companion(a)ᵀ = [[1 + a1, −1], [a2, 1]]
                let det = (1.0 + a1) + a2;
                let z0 = (r1 + r2) / det;
                let z1 = r2 - a2 * z0;
                let zi = [scale * z0, scale * z1];
                let sa = 1.0 + a1 + a2;
                scale *= (b0 + b1 + b2) / sa;
                zi
            })
            .collect()
    }

    /// SciPy's default pad length for `sosfiltfilt`: 3·(2·n_sections + 1 − min(#b2 = 0,
    /// #a2 = 0)).
    pub fn default_padlen(&self) -> usize {
        let nb = self.sections.iter().filter(|s| s[2] == 0.0).count();
        let na = self.sections.iter().filter(|s| s[5] == 0.0).count();
        3 * (2 * self.sections.len() + 1 - nb.min(na))
    }

    /// Causal filtering in place (direct form II transposed per section), starting from the
    /// state `zi` (zeros when `None`); returns the final state. Same as `sosfilt`.
    pub fn filter_in_place(&self, x: &mut [f64], zi: Option<&[[f64; 2]]>) -> Vec<[f64; 2]> {
        let mut z: Vec<[f64; 2]> = match zi {
            Some(z) => z.to_vec(),
            None => vec![[0.0; 2]; self.sections.len()],
        };
        // section-major: each section runs over the whole signal (good for the cache and
        // the dependency chain); numerically identical to sample-major.
        for (s, st) in self.sections.iter().zip(z.iter_mut()) {
            let (b0, b1, b2, a1, a2) = (s[0], s[1], s[2], s[4], s[5]);
            let (mut z0, mut z1) = (st[0], st[1]);
            for v in x.iter_mut() {
                let xi = *v;
                let y = b0 * xi + z0;
                z0 = b1 * xi - a1 * y + z1;
                z1 = b2 * xi - a2 * y;
                *v = y;
            }
            *st = [z0, z1];
        }
        z
    }

    /// Zero-phase filtering (SciPy's `sosfiltfilt(sos, x, padtype='odd', padlen)`):
    /// odd extension of `padlen` samples at each end (SciPy's default when `None`), forward
    /// pass from the steady state scaled by the first sample, backward pass likewise, and the
    /// padding cut off. The input must be longer than the pad length.
    pub fn filtfilt(&self, x: &[f64], padlen: Option<usize>) -> Result<Vec<f64>> {
        let mut work = Vec::new();
        let mut out = Vec::new();
        self.filtfilt_into(x, padlen, &mut work, &mut out)?;
        Ok(out)
    }

    /// [`Sos::filtfilt`] with caller-provided buffers (no allocation once they are large
    /// enough); the result is written to `out`.
    pub fn filtfilt_into(
        &self,
        x: &[f64],
        padlen: Option<usize>,
        work: &mut Vec<f64>,
        out: &mut Vec<f64>,
    ) -> Result<()> {
        self.filtfilt_offset_into(x, 0.0, padlen, work, out)
    }

    /// Zero-phase filtering of `x − offset` (the offset, e.g. a baseline, is removed while
    /// building the padded copy, so no separate pass is needed).
    pub fn filtfilt_offset_into(
        &self,
        x: &[f64],
        offset: f64,
        padlen: Option<usize>,
        work: &mut Vec<f64>,
        out: &mut Vec<f64>,
    ) -> Result<()> {
        let n = x.len();
        let edge = padlen.unwrap_or_else(|| self.default_padlen());
        if n <= edge {
            return Err(SignalError::invalid(
                format!(
                    "the signal has {n} samples; zero-phase filtering needs more than the pad length {edge}"
                ),
                Some("use a longer record or a lower filter order"),
            ));
        }
        odd_extend(x, offset, edge, work);
        let zi = self.zi();
        let first = work[0];
        run_forward(&self.sections, &zi, first, work);
        let last = work[work.len() - 1];
        run_backward(&self.sections, &zi, last, work);
        out.clear();
        out.extend_from_slice(&work[edge..edge + n]);
        Ok(())
    }

    /// Zero-phase filtering of two signals of equal length at once (`a − offset_a`,
    /// `b − offset_b`); the two recursions run interleaved, which is about twice as fast
    /// as two calls. Results are identical to [`Sos::filtfilt_offset_into`] on each.
    #[allow(clippy::too_many_arguments)]
    pub fn filtfilt_pair_into(
        &self,
        a: &[f64],
        offset_a: f64,
        b: &[f64],
        offset_b: f64,
        work: &mut [Vec<f64>; 2],
        out_a: &mut Vec<f64>,
        out_b: &mut Vec<f64>,
    ) -> Result<()> {
        let n = a.len();
        let edge = self.default_padlen();
        if b.len() != n || n <= edge {
            self.filtfilt_offset_into(a, offset_a, None, &mut work[0], out_a)?;
            return self.filtfilt_offset_into(b, offset_b, None, &mut work[1], out_b);
        }
        let [wa, wb] = work;
        odd_extend(a, offset_a, edge, wa);
        odd_extend(b, offset_b, edge, wb);
        let zi = self.zi();
        let (fa, fb) = (wa[0], wb[0]);
        run_forward_pair(&self.sections, &zi, fa, fb, wa, wb);
        let (la, lb) = (wa[wa.len() - 1], wb[wb.len() - 1]);
        run_backward_pair(&self.sections, &zi, la, lb, wa, wb);
        out_a.clear();
        out_a.extend_from_slice(&wa[edge..edge + n]);
        out_b.clear();
        out_b.extend_from_slice(&wb[edge..edge + n]);
        Ok(())
    }
}

/// `[2(x₀−c) − (x[edge..1]−c), x − c, 2(x_{n−1}−c) − (x[n−2..n−1−edge]−c)]`.
fn odd_extend(x: &[f64], c: f64, edge: usize, work: &mut Vec<f64>) {
    let n = x.len();
    work.clear();
    work.reserve(n + 2 * edge);
    let (x0, xn) = (x[0] - c, x[n - 1] - c);
    for i in (1..=edge).rev() {
        work.push(2.0 * x0 - (x[i] - c));
    }
    work.extend(x.iter().map(|v| v - c));
    for i in 1..=edge {
        work.push(2.0 * xn - (x[n - 1 - i] - c));
    }
}

/// One biquad step, direct form II transposed (SciPy's `_sosfilt` arithmetic).
#[inline(always)]
fn step(s: &[f64; 6], z: &mut [f64; 2], x: f64) -> f64 {
    let y = s[0] * x + z[0];
    z[0] = s[1] * x - s[4] * y + z[1];
    z[1] = s[2] * x - s[5] * y;
    y
}

/// The same biquad with the output substituted into the state update,
/// `z0' = (b1 − a1·b0)·x + z1 − a1·z0`, `z1' = (b2 − a2·b0)·x − a2·z0`, `y = b0·x + z0`:
/// algebraically identical to [`step`], with one multiply–add instead of two on the
/// recursive path (about twice the speed; results agree to rounding). `c` holds
/// `[b0, b1 − a1·b0, b2 − a2·b0, a1, a2]`.
#[inline(always)]
fn step_fast(c: &[f64; 5], z: &mut [f64; 2], x: f64) -> f64 {
    let y = c[0] * x + z[0];
    let z0 = c[1] * x + z[1] - c[3] * z[0];
    z[1] = c[2] * x - c[4] * z[0];
    z[0] = z0;
    y
}

fn fast_coefficients(secs: &[[f64; 6]]) -> Vec<[f64; 5]> {
    secs.iter()
        .map(|s| [s[0], s[1] - s[4] * s[0], s[2] - s[5] * s[0], s[4], s[5]])
        .collect()
}

fn init(zi: &[[f64; 2]], v: f64) -> Vec<[f64; 2]> {
    zi.iter().map(|z| [z[0] * v, z[1] * v]).collect()
}

/// Cascaded biquads sample by sample with `S` sections held in registers, over `x` in
/// order (`rev` false) or backwards.
#[inline(always)]
fn cascade<const S: usize, const REV: bool>(secs: &[[f64; 5]], z: &mut [[f64; 2]], x: &mut [f64]) {
    let secs: &[[f64; 5]; S] = secs.try_into().expect("section count");
    let mut st: [[f64; 2]; S] = z.try_into().expect("state count");
    let mut body = |v: &mut f64| {
        let mut u = *v;
        for k in 0..S {
            u = step_fast(&secs[k], &mut st[k], u);
        }
        *v = u;
    };
    if REV {
        x.iter_mut().rev().for_each(&mut body);
    } else {
        x.iter_mut().for_each(&mut body);
    }
    z.copy_from_slice(&st);
}

/// Both channels in one SIMD register (`f64x2`, same operation order as [`step_fast`],
/// so results equal the one-channel path bit for bit).
#[inline(always)]
fn cascade_pair<const S: usize, const REV: bool>(
    secs: &[[f64; 5]],
    za: &mut [[f64; 2]],
    zb: &mut [[f64; 2]],
    a: &mut [f64],
    b: &mut [f64],
) {
    use wide::f64x2;
    let secs: &[[f64; 5]; S] = secs.try_into().expect("section count");
    let c: [[f64x2; 5]; S] = secs.map(|s| s.map(f64x2::splat));
    let mut z0: [f64x2; S] = std::array::from_fn(|k| f64x2::new([za[k][0], zb[k][0]]));
    let mut z1: [f64x2; S] = std::array::from_fn(|k| f64x2::new([za[k][1], zb[k][1]]));
    let mut body = |(va, vb): (&mut f64, &mut f64)| {
        let mut u = f64x2::new([*va, *vb]);
        for k in 0..S {
            let c = &c[k];
            let y = c[0] * u + z0[k];
            let n0 = c[1] * u + z1[k] - c[3] * z0[k];
            z1[k] = c[2] * u - c[4] * z0[k];
            z0[k] = n0;
            u = y;
        }
        let [x, y] = u.to_array();
        *va = x;
        *vb = y;
    };
    if REV {
        a.iter_mut().rev().zip(b.iter_mut().rev()).for_each(&mut body);
    } else {
        a.iter_mut().zip(b.iter_mut()).for_each(&mut body);
    }
    for k in 0..S {
        let (p, q) = (z0[k].to_array(), z1[k].to_array());
        za[k] = [p[0], q[0]];
        zb[k] = [p[1], q[1]];
    }
}

macro_rules! dispatch {
    ($f:ident, $rev:expr, $secs:expr, $($arg:expr),*) => {
        match $secs.len() {
            1 => $f::<1, $rev>($secs, $($arg),*),
            2 => $f::<2, $rev>($secs, $($arg),*),
            3 => $f::<3, $rev>($secs, $($arg),*),
            4 => $f::<4, $rev>($secs, $($arg),*),
            5 => $f::<5, $rev>($secs, $($arg),*),
            6 => $f::<6, $rev>($secs, $($arg),*),
            _ => return false,
        }
    };
}

fn run_fast(secs: &[[f64; 6]], z: &mut [[f64; 2]], x: &mut [f64], rev: bool) -> bool {
    let fc = fast_coefficients(secs);
    let secs = &fc[..];
    if rev {
        dispatch!(cascade, true, secs, z, x)
    } else {
        dispatch!(cascade, false, secs, z, x)
    }
    true
}

fn run_forward(secs: &[[f64; 6]], zi: &[[f64; 2]], first: f64, x: &mut [f64]) {
    let mut z = init(zi, first);
    if !run_fast(secs, &mut z, x, false) {
        for v in x.iter_mut() {
            let mut u = *v;
            for (s, st) in secs.iter().zip(z.iter_mut()) {
                u = step(s, st, u);
            }
            *v = u;
        }
    }
}

fn run_backward(secs: &[[f64; 6]], zi: &[[f64; 2]], last: f64, x: &mut [f64]) {
    let mut z = init(zi, last);
    if !run_fast(secs, &mut z, x, true) {
        for v in x.iter_mut().rev() {
            let mut u = *v;
            for (s, st) in secs.iter().zip(z.iter_mut()) {
                u = step(s, st, u);
            }
            *v = u;
        }
    }
}

fn pair_fast(
    secs: &[[f64; 6]],
    za: &mut [[f64; 2]],
    zb: &mut [[f64; 2]],
    a: &mut [f64],
    b: &mut [f64],
    rev: bool,
) -> bool {
    let fc = fast_coefficients(secs);
    let secs = &fc[..];
    if rev {
        dispatch!(cascade_pair, true, secs, za, zb, a, b)
    } else {
        dispatch!(cascade_pair, false, secs, za, zb, a, b)
    }
    true
}

fn run_forward_pair(secs: &[[f64; 6]], zi: &[[f64; 2]], fa: f64, fb: f64, a: &mut [f64], b: &mut [f64]) {
    let (mut za, mut zb) = (init(zi, fa), init(zi, fb));
    if !pair_fast(secs, &mut za, &mut zb, a, b, false) {
        run_forward(secs, zi, fa, a);
        run_forward(secs, zi, fb, b);
    }
}

fn run_backward_pair(secs: &[[f64; 6]], zi: &[[f64; 2]], la: f64, lb: f64, a: &mut [f64], b: &mut [f64]) {
    let (mut za, mut zb) = (init(zi, la), init(zi, lb));
    if !pair_fast(secs, &mut za, &mut zb, a, b, true) {
        run_backward(secs, zi, la, a);
        run_backward(secs, zi, lb, b);
    }
}
