//! The events of the live `tof` page (`grainwave tof --watch --serve`): JSON made from the
//! same results, fits and analyses that `results.csv`, `summary.json` and the plots are
//! written from, so that the page shows the files' numbers. The event names and fields are
//! documented in `docs/dashboard.md`.
use crate::batch::FitSummary;
use crate::tof::{Analysis, RecordResult};
use serde_json::{Value, json};

/// A finite number, else null.
fn finite(v: Option<f64>) -> Value {
    v.filter(|x| x.is_finite())
        .map(Value::from)
        .unwrap_or(Value::Null)
}

/// `record`: results row `index` of `r` (the same numbers as `results.csv`), with whether
/// it enters the fits (no flag in `exclude`, amplitude and speed positive).
pub fn record(index: usize, r: &RecordResult, exclude: &[String]) -> Value {
    let (time, kind) = match (r.record_start_unix_s, r.record_start_simulated_s) {
        (Some(t), _) => (Some(t), "unix"),
        (None, Some(t)) => (Some(t), "simulated"),
        _ => (None, "none"),
    };
    json!({
        "index": index,
        "file": r.file,
        "time_s": finite(time),
        "time_kind": kind,
        "time_text": r.record_start_unix_s.map(crate::time::format_iso),
        "arrival_a_s": finite(r.arrival_a_s),
        "arrival_b_s": finite(r.arrival_b_s),
        "tof_s": finite(r.tof_s),
        "distance_m": r.distance_m,
        "speed_m_per_s": finite(r.speed_m_per_s),
        "peak_a": finite(r.peak_a),
        "peak_b": finite(r.peak_b),
        "amplitude": finite(r.amplitude_m_per_s2),
        "snr_a": finite(r.snr_a),
        "snr_b": finite(r.snr_b),
        "snr": finite(match (r.snr_a, r.snr_b) {
            (Some(a), Some(b)) => Some(a.min(b)),
            _ => None,
        }),
        "picker": r.picker,
        "phase": r.phase,
        "pressure": finite(r.pressure),
        "flags": r.flags.iter().map(|f| f.name()).collect::<Vec<_>>(),
        "notes": r.notes,
        "usable": r.usable(exclude) && r.point().is_some(),
    })
}

/// The exponent of a fitted law: `b` of a free power law, the fixed one of
/// `power_law_fixed` and `crossover`, 0 for a constant.
pub fn exponent(f: &crate::fit::FitResult) -> Option<f64> {
    f.params
        .iter()
        .find(|p| p.name == "b")
        .map(|p| p.value)
        .or(f.fixed_exponent)
        .or((f.model == "constant").then_some(0.0))
}

/// `fits`: the fits and bins of `summary.json`, each law with `curve` = 64 log-spaced
/// amplitudes over its range and the model's speeds there ([`crate::fit::FitResult::predict`]).
pub fn fits(f: &FitSummary) -> Value {
    let laws: Vec<Value> = f
        .fits
        .iter()
        .map(|r| {
            let [lo, hi] = r.amplitude_range;
            let n = 64;
            let a: Vec<f64> = if lo > 0.0 && hi > lo {
                (0..n)
                    .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
                    .collect()
            } else {
                vec![lo, hi]
            };
            let v: Vec<Value> = a.iter().map(|&x| finite(Some(r.predict(x)))).collect();
            json!({
                "model": r.model,
                "formula": r.formula,
                "params": r.params,
                "exponent": finite(exponent(r)),
                "r_squared": finite(Some(r.r_squared)),
                "rmse_m_per_s": finite(Some(r.rmse_m_per_s)),
                "n_points": r.n_points,
                "amplitude_range": r.amplitude_range,
                "converged": r.converged,
                "message": r.message,
                "curve": [a, v],
            })
        })
        .collect();
    json!({
        "amplitude_unit": f.amplitude_unit,
        "n_points": f.n_points,
        "fits": laws,
        "failed": f.failed,
        "bins": f.bins,
    })
}

/// Min–max decimation of `v` to at most `2·buckets` points: each bucket keeps its smallest
/// and largest sample in time order, so that a pulse narrower than a bucket still shows.
/// Returns the kept sample indices.
pub fn decimate(v: &[f64], buckets: usize) -> Vec<usize> {
    let n = v.len();
    if n <= 2 * buckets.max(1) {
        return (0..n).collect();
    }
    let mut out = Vec::with_capacity(2 * buckets);
    for b in 0..buckets {
        let (s, e) = (b * n / buckets, ((b + 1) * n / buckets).max(b * n / buckets + 1));
        let (mut lo, mut hi) = (s, s);
        for i in s..e {
            if v[i] < v[lo] {
                lo = i;
            }
            if v[i] > v[hi] {
                hi = i;
            }
        }
        out.push(lo.min(hi));
        if lo != hi {
            out.push(lo.max(hi));
        }
    }
    out
}

/// `last` (and `/api/record/N`): record `index`'s channels A and B, raw and conditioned
/// (filtered, baseline removed, polarity applied), at most about 4,000 points each
/// ([`decimate`] over the union of the channels' extremes), times in µs after the trigger,
/// and the picked arrivals [s].
pub fn waveforms(index: usize, a: &Analysis) -> Value {
    let n = a.t_s.len();
    let mut keep: Vec<usize> = a
        .channels
        .iter()
        .flat_map(|c| {
            decimate(&c.raw, 500)
                .into_iter()
                .chain(decimate(&c.conditioned, 500))
        })
        .collect();
    keep.sort_unstable();
    keep.dedup();
    keep.retain(|&i| i < n);
    let pick = |v: &[f64]| -> Vec<Value> { keep.iter().map(|&i| finite(v.get(i).copied())).collect() };
    json!({
        "index": index,
        "file": a.result.file,
        "t_us": keep.iter().map(|&i| a.t_s[i] * 1e6).collect::<Vec<f64>>(),
        "arrivals_s": [finite(a.result.arrival_a_s), finite(a.result.arrival_b_s)],
        "channels": a.channels.iter().map(|c| json!({
            "name": c.name,
            "raw": pick(&c.raw),
            "filtered": pick(&c.conditioned),
            "noise_sigma": finite(Some(c.noise_sigma)),
        })).collect::<Vec<_>>(),
        "samples": n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_a_one_sample_spike_and_order() {
        let mut v = vec![0.0; 100_000];
        v[54_321] = 7.0;
        v[12_345] = -3.0;
        let k = decimate(&v, 500);
        assert!(k.len() <= 1000);
        assert!(k.contains(&54_321) && k.contains(&12_345));
        assert!(k.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(decimate(&v[..10], 500), (0..10).collect::<Vec<_>>());
    }
}
