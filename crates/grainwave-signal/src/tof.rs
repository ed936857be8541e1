//! Time of flight of one record: condition both channels, find the first pulses, pick the
//! arrivals, and derive TOF, speed = distance/TOF and the amplitude a_m = √(p₁p₂)
//! (thesis eq. 3.7, peaks converted to m/s² with each sensor's sensitivity), with quality
//! flags.
//!
//! Conditioning of each channel: the noise window (default: the first 80 % of the
//! pre-trigger samples) gives the baseline (its mean, subtracted) and, after filtering, the
//! noise σ; then the Butterworth filter; then the polarity (negated for `negative`, |x| for
//! `absolute`). The search window defaults to the end of the noise window … end of record.
use crate::config::{Baseline, Polarity, TofConfig};
use crate::error::{Result, SignalError};
use crate::filter;
use crate::pick::{self, Pulse, Trace, first_pulse};
use crate::record::SensorRecord;
use serde::Serialize;
use std::path::Path;

pub use crate::flags::Flag;

/// One row of `results.csv`, plus details kept for summaries and plots.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordResult {
    /// the record file
    pub file: String,
    /// absolute start (trigger) time [s since 1970 UTC]
    pub record_start_unix_s: Option<f64>,
    /// simulated records: the trigger's simulated time [s since the start of the run]
    pub record_start_simulated_s: Option<f64>,
    /// arrival at sensor A [s, relative to the trigger]
    pub arrival_a_s: Option<f64>,
    /// arrival at sensor B [s, relative to the trigger]
    pub arrival_b_s: Option<f64>,
    /// time of flight [s]
    pub tof_s: Option<f64>,
    /// sensor separation [m]
    pub distance_m: f64,
    /// speed [m/s]
    pub speed_m_per_s: Option<f64>,
    /// peak of A's first pulse (m/s² with a sensitivity, else the channel unit)
    pub peak_a: Option<f64>,
    /// peak of B's first pulse
    pub peak_b: Option<f64>,
    /// √(peak_a·peak_b)
    pub amplitude_m_per_s2: Option<f64>,
    /// picker name
    pub picker: String,
    /// flight phase at the record's time
    pub phase: Option<String>,
    /// confining pressure at the record's time (calibrated unit)
    pub pressure: Option<f64>,
    /// quality flags
    pub flags: Vec<Flag>,
    /// signal-to-noise ratio of A's first pulse: |peak| / σ of the conditioned trace's
    /// noise window (the ratio `picker.min_snr` is compared with)
    pub snr_a: Option<f64>,
    /// the same for B
    pub snr_b: Option<f64>,
    /// unit of the peaks and the amplitude
    #[serde(skip)]
    pub amplitude_unit: String,
    /// why A or B has no arrival
    #[serde(skip)]
    pub notes: Vec<String>,
}

impl RecordResult {
    /// True when no flag in `exclude` (prefix match, e.g. `saturated`) is set.
    pub fn usable(&self, exclude: &[String]) -> bool {
        !self
            .flags
            .iter()
            .any(|f| exclude.iter().any(|e| f.name().starts_with(e.as_str())))
    }

    /// The (amplitude, speed) point, when both are positive.
    pub fn point(&self) -> Option<(f64, f64)> {
        match (self.amplitude_m_per_s2, self.speed_m_per_s) {
            (Some(a), Some(v)) if a > 0.0 && v > 0.0 => Some((a, v)),
            _ => None,
        }
    }
}

/// One conditioned channel (for plots).
#[derive(Debug, Clone)]
pub struct Channel {
    /// channel name
    pub name: String,
    /// raw samples in the record's unit
    pub raw: Vec<f64>,
    /// conditioned samples (baseline removed, filtered, polarity applied)
    pub conditioned: Vec<f64>,
    /// noise σ of the conditioned samples
    pub noise_sigma: f64,
    /// the first pulse
    pub pulse: Option<Pulse>,
    /// arrival [fractional sample]
    pub arrival: Option<f64>,
}

/// Full analysis of one record.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// the result row
    pub result: RecordResult,
    /// channels A and B
    pub channels: [Channel; 2],
    /// sample times [s, relative to the trigger]
    pub t_s: Vec<f64>,
}

/// Indices of the A and B channels of `rec` for `cfg`.
pub fn channel_pair(rec: &SensorRecord, cfg: &TofConfig, path: &Path) -> Result<[usize; 2]> {
    let names = &cfg.sensors.channels;
    if names.is_empty() {
        if rec.n_channels() < 2 {
            return Err(SignalError::file_help(
                path,
                None,
                format!(
                    "the record has {} channel(s); two sensors are needed",
                    rec.n_channels()
                ),
                "record both sensors, or name two channels in [sensors] channels",
            ));
        }
        return Ok([0, 1]);
    }
    let mut out = [0; 2];
    for (k, n) in names.iter().enumerate() {
        out[k] = rec.channel_index(n).ok_or_else(|| {
            SignalError::file_help(
                path,
                None,
                format!("no channel `{n}` (`sensors.channels`)"),
                format!("the record's channels: {}", rec.channel_names.join(", ")),
            )
        })?;
    }
    if out[0] == out[1] {
        return Err(SignalError::file_help(
            path,
            None,
            format!(
                "`sensors.channels` names the same channel twice (`{}`, `{}` are both `{}`): the time of flight needs two sensors",
                names[0], names[1], rec.channel_names[out[0]]
            ),
            format!(
                "name the near sensor's channel, then the far one's; the record's channels: {}",
                rec.channel_names.join(", ")
            ),
        ));
    }
    Ok(out)
}

/// Sensor separation [m]: the configured distance, else from the record's positions.
pub fn distance(rec: &SensorRecord, cfg: &TofConfig, pair: [usize; 2], path: &Path) -> Result<f64> {
    if let Some(d) = cfg.sensors.distance_m {
        return Ok(d);
    }
    if rec.sensor_positions_m.len() == rec.n_channels() {
        let (a, b) = (rec.sensor_positions_m[pair[0]], rec.sensor_positions_m[pair[1]]);
        let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        if d > 0.0 {
            return Ok(d);
        }
    }
    Err(SignalError::file_help(
        path,
        None,
        "the sensor distance is unknown",
        "set [sensors] distance_m in tof.toml or --distance-m (records from simulations carry sensor_positions_m)",
    ))
}

fn window(rec: &SensorRecord, w: Option<[f64; 2]>) -> Option<std::ops::Range<usize>> {
    let [a, b] = w?;
    let t0 = rec.t_s[0];
    let idx = |t: f64| (((t - t0) / rec.dt_s).round().max(0.0) as usize).min(rec.len());
    Some(idx(a)..idx(b))
}

/// Samples at the channel's extreme in a row (clipping), or over-range marks.
fn saturated(x: &[f64], over_range: usize, plateau: usize) -> bool {
    if over_range > 0 {
        return true;
    }
    let m = crate::record::max_abs(x);
    if m == 0.0 {
        return false;
    }
    let mut run = 0;
    for v in x {
        if v.abs() == m {
            run += 1;
            if run >= plateau {
                return true;
            }
        } else {
            run = 0;
        }
    }
    false
}

/// Middle of the run of raw samples at the channel's extreme near `near` (a clipped peak).
fn clipped_peak(raw: &[f64], over_range: usize, near: usize, cfg: &TofConfig) -> Option<f64> {
    if !saturated(raw, over_range, cfg.picker.saturation_samples) {
        return None;
    }
    let m = raw.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let reach = 200.min(raw.len());
    let (lo, hi) = (near.saturating_sub(reach), (near + reach).min(raw.len()));
    let idx = (lo..hi)
        .filter(|&i| raw[i].abs() == m)
        .min_by_key(|&i| i.abs_diff(near))?;
    let (mut a, mut b) = (idx, idx);
    while a > 0 && raw[a - 1].abs() == m {
        a -= 1;
    }
    while b + 1 < raw.len() && raw[b + 1].abs() == m {
        b += 1;
    }
    (b > a).then(|| (a + b) as f64 / 2.0)
}

/// Reusable buffers of one analysis (conditioned channels and filter scratch).
#[derive(Debug, Default)]
pub struct Scratch {
    out: [Vec<f64>; 2],
    work: [Vec<f64>; 2],
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
}

/// What the core analysis found besides the result row.
struct Found {
    result: RecordResult,
    pulses: [Option<Pulse>; 2],
    arrival: [Option<f64>; 2],
    sigma: [f64; 2],
    pair: [usize; 2],
}

/// Conditions both channels of `pair` into `sc.out`: the baseline (mean of the noise
/// window) subtracted, the filter, then the polarity; returns each channel's noise σ.
fn condition(
    rec: &SensorRecord,
    cfg: &TofConfig,
    path: &Path,
    filt: Option<&dyn filter::Filter>,
    noise: &std::ops::Range<usize>,
    pair: [usize; 2],
    sc: &mut Scratch,
) -> Result<[f64; 2]> {
    // baseline (mean of the noise window), filter, polarity
    let raw = [&rec.channels[pair[0]], &rec.channels[pair[1]]];
    let base = raw.map(|r| {
        if cfg.filter.baseline == Baseline::Pretrigger && noise.end > noise.start {
            r[noise.clone()].iter().sum::<f64>() / noise.len() as f64
        } else {
            0.0
        }
    });
    let [oa, ob] = &mut sc.out;
    match filt {
        Some(f) => f
            .apply_pair(raw[0], base[0], raw[1], base[1], [oa, ob], &mut sc.work)
            .map_err(|e| SignalError::file(path, None, e.to_string()))?,
        None => {
            for (o, (r, b)) in [oa, ob].into_iter().zip(raw.iter().zip(base)) {
                o.clear();
                o.extend(r.iter().map(|v| v - b));
            }
        }
    }
    let mut sigma = [0.0; 2];
    for (k, out) in sc.out.iter_mut().enumerate() {
        match cfg.sensors.polarity {
            Polarity::Positive => {}
            Polarity::Negative => out.iter_mut().for_each(|v| *v = -*v),
            Polarity::Absolute => out.iter_mut().for_each(|v| *v = v.abs()),
        }
        if noise.len() > 1 {
            let w = &out[noise.clone()];
            let m = w.iter().sum::<f64>() / w.len() as f64;
            sigma[k] = (w.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (w.len() - 1) as f64).sqrt();
        }
    }
    Ok(sigma)
}

/// Flags a clipped channel of `pair`; a clipped first pulse gets its peak time from the
/// middle of the clipped run of raw samples.
fn mark_clipped(
    rec: &SensorRecord,
    cfg: &TofConfig,
    pair: [usize; 2],
    pulses: &mut [Option<Pulse>; 2],
) -> Vec<Flag> {
    let mut flags = Vec::new();
    for (k, &ci) in pair.iter().enumerate() {
        if saturated(
            &rec.channels[ci],
            rec.over_range[ci],
            cfg.picker.saturation_samples,
        ) {
            flags.push(if k == 0 {
                Flag::SaturatedA
            } else {
                Flag::SaturatedB
            });
            if let Some(p) = pulses[k].as_mut()
                && let Some(mid) = clipped_peak(&rec.channels[ci], rec.over_range[ci], p.index, cfg)
            {
                p.refined_index = mid;
            }
        }
    }
    flags
}

/// The first pulses' peaks in m/s² (thesis eq. 3.7: heights converted with each sensor's
/// sensitivity), or in the channel unit without a sensitivity; returns them and the unit.
fn peaks(
    rec: &SensorRecord,
    cfg: &TofConfig,
    pair: [usize; 2],
    pulses: &[Option<Pulse>; 2],
) -> ([Option<f64>; 2], String) {
    let sens = &cfg.sensors.sensitivity_v_per_m_s2;
    let mut unit = rec.units[pair[0]].clone();
    let mut peaks = [None, None];
    for k in 0..2 {
        let Some(p) = pulses[k] else { continue };
        let s = match sens.len() {
            0 => None,
            1 => Some(sens[0]),
            _ => Some(sens[k]),
        };
        let u = rec.units[pair[k]].as_str();
        peaks[k] = Some(match (u, s) {
            ("V", Some(s)) => {
                unit = "m/s^2".into();
                p.value / s
            }
            _ => {
                unit = u.to_string();
                p.value
            }
        });
    }
    (peaks, unit)
}

/// The analysis of one record behind [`analyze`] and [`analyze_result`], with the
/// conditioned traces left in `sc.out`.
fn core(rec: &SensorRecord, cfg: &TofConfig, path: &Path, sc: &mut Scratch) -> Result<Found> {
    let pair = channel_pair(rec, cfg, path)?;
    let dist = distance(rec, cfg, pair, path)?;
    let fs = 1.0 / rec.dt_s;
    let filt = filter::build(&cfg.filter.spec(), fs).map_err(|e| {
        SignalError::file_help(
            path,
            None,
            e.to_string(),
            "adjust [filter] for this record's sampling rate, or set kind = \"none\"",
        )
    })?;
    let picker = pick::build(&cfg.picker.spec(), rec.dt_s)
        .map_err(|e| SignalError::file(path, None, e.to_string()))?;
    let n = rec.len();
    let noise = window(rec, cfg.picker.noise_window_s).unwrap_or(0..(rec.n_pretrigger * 4 / 5).min(n));
    let search = window(rec, cfg.picker.search_window_s).unwrap_or(noise.end..n);
    if search.end <= search.start + 2 {
        return Err(SignalError::file_help(
            path,
            None,
            format!(
                "the search window ({} to {} samples) is empty",
                search.start, search.end
            ),
            "check [picker] search_window_s against the record's time axis",
        ));
    }
    let sigma = condition(rec, cfg, path, filt.as_deref(), &noise, pair, sc)?;
    let mut notes = Vec::new();
    let traces: [Trace; 2] = [0, 1].map(|k| Trace {
        x: &sc.out[k],
        dt_s: rec.dt_s,
        t0_s: rec.t_s[0],
        search: search.clone(),
        noise_sigma: sigma[k],
    });
    let mut pulses = [0, 1].map(|k| {
        first_pulse(&traces[k], cfg.picker.first_pulse_fraction, cfg.picker.min_snr)
            .map_err(|m| notes.push(format!("{}: {m}", ["A", "B"][k])))
            .ok()
    });
    let mut flags = mark_clipped(rec, cfg, pair, &mut pulses);
    let (ra, rb) = picker.pick_pair(&traces[0], pulses[0].as_ref(), &traces[1], pulses[1].as_ref());
    let mut arrival = [None, None];
    for (k, r) in [ra, rb].into_iter().enumerate() {
        match r {
            Ok(i) if pulses[k].is_some() && i.is_finite() => arrival[k] = Some(i),
            Ok(_) => {}
            Err(m) => {
                if pulses[k].is_some() {
                    notes.push(format!("{}: {m}", ["A", "B"][k]));
                }
            }
        }
        if arrival[k].is_none() {
            flags.push(if k == 0 {
                Flag::NoArrivalA
            } else {
                Flag::NoArrivalB
            });
        }
    }
    let (peaks, unit) = peaks(rec, cfg, pair, &pulses);
    let t_of = |i: f64| rec.t_s[0] + i * rec.dt_s;
    let ta = arrival[0].map(t_of);
    let tb = arrival[1].map(t_of);
    let tof = match (ta, tb) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    let mut speed = None;
    if let Some(t) = tof {
        if t < 0.0 {
            flags.push(Flag::NegativeTof);
        } else if t == 0.0 {
            flags.push(Flag::ZeroTof);
        } else {
            speed = Some(dist / t);
        }
    }
    let amplitude = match (peaks[0], peaks[1]) {
        (Some(a), Some(b)) if a > 0.0 && b > 0.0 => Some((a * b).sqrt()),
        _ => None,
    };
    let snr = |k: usize| {
        pulses[k]
            .as_ref()
            .map(|p| p.value.abs() / sigma[k])
            .filter(|r| r.is_finite())
    };
    let result = RecordResult {
        file: path.display().to_string(),
        record_start_unix_s: rec.start_unix_s,
        record_start_simulated_s: rec.start_simulated_s,
        arrival_a_s: ta,
        arrival_b_s: tb,
        tof_s: tof,
        distance_m: dist,
        speed_m_per_s: speed,
        peak_a: peaks[0],
        peak_b: peaks[1],
        amplitude_m_per_s2: amplitude,
        picker: picker.name().to_string(),
        phase: None,
        pressure: None,
        flags,
        snr_a: snr(0),
        snr_b: snr(1),
        amplitude_unit: unit,
        notes,
    };
    Ok(Found {
        result,
        pulses,
        arrival,
        sigma,
        pair,
    })
}

/// Analyses one record, keeping the conditioned traces (for plots).
pub fn analyze(rec: &SensorRecord, cfg: &TofConfig, path: &Path) -> Result<Analysis> {
    let mut sc = Scratch::default();
    let f = core(rec, cfg, path, &mut sc)?;
    let [ca, cb] = sc.out;
    let mk = |k: usize, conditioned: Vec<f64>| Channel {
        name: rec.channel_names[f.pair[k]].clone(),
        raw: rec.channels[f.pair[k]].clone(),
        conditioned,
        noise_sigma: f.sigma[k],
        pulse: f.pulses[k],
        arrival: f.arrival[k],
    };
    Ok(Analysis {
        channels: [mk(0, ca), mk(1, cb)],
        result: f.result,
        t_s: rec.t_s.clone(),
    })
}

/// Analyses one record and returns only its result row (reuses per-thread buffers: the
/// fast path for batches).
pub fn analyze_result(rec: &SensorRecord, cfg: &TofConfig, path: &Path) -> Result<RecordResult> {
    SCRATCH.with(|s| core(rec, cfg, path, &mut s.borrow_mut()).map(|f| f.result))
}

/// Reads and analyses one file (result row only).
pub fn analyze_file(path: &Path, cfg: &TofConfig) -> Result<RecordResult> {
    let rec = crate::read::read_record(path, &read_options(cfg))?;
    let r = analyze_result(&rec, cfg, path);
    // the samples' vectors serve the thread's next record (read::pool)
    crate::read::pool::recycle(rec);
    r
}

/// Reads and analyses one file, keeping the traces.
pub fn analyze_file_full(path: &Path, cfg: &TofConfig) -> Result<Analysis> {
    let rec = crate::read::read_record(path, &read_options(cfg))?;
    analyze(&rec, cfg, path)
}

/// Reader options from the configuration.
pub fn read_options(cfg: &TofConfig) -> crate::read::ReadOptions {
    crate::read::ReadOptions {
        default_unit: cfg.sensors.default_unit.clone(),
    }
}

/// Attaching a pressure log to results lives here, above both modules, so that `pressure`
/// needs nothing of `tof` (one-way: `tof` → `config` → `pressure`).
impl crate::pressure::Context {
    /// Fills `pressure` and `phase` of each result from its start time.
    pub fn attach_all(&self, results: &mut [RecordResult]) {
        let cal = (!self.calibrated.values.is_empty()).then_some(&self.calibrated);
        for r in results.iter_mut() {
            if let Some(t) = r.record_start_unix_s {
                let (p, ph) = crate::pressure::attach(cal, self.attach_channel, &self.phases, t);
                r.pressure = p.filter(|v| v.is_finite());
                r.phase = ph;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_names_for_one_channel_are_refused() {
        let rec = SensorRecord::new(
            1e-6,
            0,
            vec!["Channel A".into(), "Channel B".into()],
            vec!["V".into(), "V".into()],
            vec![vec![0.0; 4], vec![0.0; 4]],
        )
        .unwrap();
        let mut cfg = TofConfig::default();
        cfg.sensors.channels = vec!["A".into(), "Channel A".into()];
        let e = channel_pair(&rec, &cfg, Path::new("r.npz"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("r.npz") && e.contains("same channel twice"), "{e}");
        cfg.sensors.channels = vec!["A".into(), "B".into()];
        assert_eq!(channel_pair(&rec, &cfg, Path::new("r.npz")).unwrap(), [0, 1]);
    }
}
