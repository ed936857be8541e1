//! STA/LTA characteristic functions exactly as ObsPy defines them, and the STA/LTA picker.
//!
//! - classic (`obspy.signal.trigger.classic_sta_lta`, C `stalta.c`): for i ≥ nlta−1,
//!   `cf[i] = (Σ_{j<nsta} a[i−j]²/nsta) / (Σ_{j<nlta} a[i−j]²/nlta)`, both windows ending at
//!   sample i; `cf[i] = 0` before.
//! - recursive (`recursive_sta_lta`, C `recstalta.c`, Withers et al. 1998):
//!   `sta ← a²/nsta + (1−1/nsta)·sta`, `lta` likewise, from sample 1 on; `cf = sta/lta`;
//!   `cf[0..nlta] = 0`.
//!
//! Where the long-term average is exactly zero (a silent trace) the ratio is set to 0,
//! where ObsPy would return NaN or inf.
use super::{Picker, Pulse, Trace, trigger::trigger_onset};
use crate::error::{Result, SignalError};

/// Classic STA/LTA with window lengths in samples (`nsta < nlta ≤ a.len()`).
pub fn classic_sta_lta(a: &[f64], nsta: usize, nlta: usize) -> Result<Vec<f64>> {
    classic_floored(a, nsta, nlta, 0.0)
}

/// Classic STA/LTA with the long-term mean square floored at `floor` (0: ObsPy's exactly).
/// The floor keeps silent stretches (noise-free simulations, filter precursors) from
/// giving huge ratios out of nothing.
pub fn classic_floored(a: &[f64], nsta: usize, nlta: usize, floor: f64) -> Result<Vec<f64>> {
    check(a.len(), nsta, nlta)?;
    let n = a.len();
    let mut cf = vec![0.0; n];
    let mut sta = 0.0;
    let mut lta = 0.0;
    for i in 0..n {
        let sq = a[i] * a[i];
        sta += sq;
        lta += sq;
        if i >= nsta {
            sta -= a[i - nsta] * a[i - nsta];
        }
        if i >= nlta {
            lta -= a[i - nlta] * a[i - nlta];
        }
        if i + 1 >= nlta {
            let l = (lta / nlta as f64).max(floor);
            cf[i] = if l > 0.0 { (sta / nsta as f64) / l } else { 0.0 };
        }
    }
    Ok(cf)
}

/// Recursive STA/LTA with time constants in samples.
pub fn recursive_sta_lta(a: &[f64], nsta: usize, nlta: usize) -> Result<Vec<f64>> {
    recursive_floored(a, nsta, nlta, 0.0)
}

/// Recursive STA/LTA with the long-term average floored at `floor` (0: ObsPy's exactly).
pub fn recursive_floored(a: &[f64], nsta: usize, nlta: usize, floor: f64) -> Result<Vec<f64>> {
    if nsta == 0 || nlta == 0 {
        return Err(SignalError::invalid(
            format!("STA/LTA windows must be at least one sample (nsta {nsta}, nlta {nlta})"),
            None,
        ));
    }
    let n = a.len();
    let mut cf = vec![0.0; n];
    let csta = 1.0 / nsta as f64;
    let clta = 1.0 / nlta as f64;
    let (mut sta, mut lta) = (0.0f64, 0.0f64);
    for i in 1..n {
        let sq = a[i] * a[i];
        sta = csta * sq + (1.0 - csta) * sta;
        lta = clta * sq + (1.0 - clta) * lta;
        let l = lta.max(floor);
        cf[i] = if l > 0.0 { sta / l } else { 0.0 };
    }
    for v in cf.iter_mut().take(nlta.min(n)) {
        *v = 0.0;
    }
    Ok(cf)
}

fn check(n: usize, nsta: usize, nlta: usize) -> Result<()> {
    if nsta == 0 || nlta == 0 || nsta > nlta {
        return Err(SignalError::invalid(
            format!("STA/LTA windows must satisfy 1 ≤ nsta ≤ nlta (nsta {nsta}, nlta {nlta})"),
            Some("choose sta_s shorter than lta_s, both at least one sample"),
        ));
    }
    if n < nlta {
        return Err(SignalError::invalid(
            format!("the trace has {n} samples, fewer than the LTA window ({nlta})"),
            Some("use a shorter lta_s"),
        ));
    }
    Ok(())
}

/// Picks the trigger-on (`cf ≥ threshold_on`) of the first pulse: the latest trigger-on at
/// or before the first pulse's peak (so noise triggers earlier in the window are passed
/// over), or the first in the search window when no pulse was found. The long-term mean
/// square is floored at `0.01·σ² + (1e-4·peak)²` (σ the noise, peak the first pulse's).
/// The integer trigger-on is refined to where cf crosses `threshold_on` (linear
/// interpolation from the sample before).
#[derive(Debug, Clone)]
pub struct StaLtaPicker {
    /// recursive (true) or classic (false)
    pub recursive: bool,
    /// short window [samples]
    pub nsta: usize,
    /// long window [samples]
    pub nlta: usize,
    /// trigger-on threshold
    pub threshold_on: f64,
    /// trigger-off threshold
    pub threshold_off: f64,
}

impl Picker for StaLtaPicker {
    fn name(&self) -> &'static str {
        if self.recursive {
            "recursive_sta_lta"
        } else {
            "sta_lta"
        }
    }

    fn pick(&self, tr: &Trace, pulse: Option<&Pulse>) -> std::result::Result<f64, String> {
        let peak = pulse.map(|p| p.value).unwrap_or(0.0);
        let floor = 0.01 * tr.noise_sigma.powi(2) + (1e-4 * peak).powi(2);
        let cf = if self.recursive {
            recursive_floored(tr.x, self.nsta, self.nlta, floor)
        } else {
            classic_floored(tr.x, self.nsta, self.nlta, floor)
        }
        .map_err(|e| e.to_string())?;
        let on = trigger_onset(&cf, self.threshold_on, self.threshold_off, 9e99, false);
        let mut in_window = on
            .iter()
            .map(|p| p[0])
            .filter(|&i| i >= tr.search.start as i64 && (i as usize) < tr.search.end);
        let pick = match pulse {
            Some(p) => in_window.rfind(|&i| i as usize <= p.index),
            None => in_window.min(),
        };
        // sub-sample: where cf crosses threshold_on between the sample before and the on
        pick.map(|i| {
            let i = i as usize;
            if i > 0 && cf[i] > cf[i - 1] && cf[i - 1] < self.threshold_on {
                (i - 1) as f64 + (self.threshold_on - cf[i - 1]) / (cf[i] - cf[i - 1])
            } else {
                i as f64
            }
        })
        .ok_or_else(|| {
            format!(
                "STA/LTA never reached {} before the first peak in the search window",
                self.threshold_on
            )
        })
    }
}
