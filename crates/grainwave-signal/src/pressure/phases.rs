//! Flight phases of a parabolic flight: `1g` (level flight), `1.8g` (pull-up and
//! pull-out), `0g` (the parabola) and `transition`, from the gravity level or a table.
//!
//! From a gravity channel (in g; m/s² is divided by 9.80665): centred moving average over
//! `smoothing_s`; each sample is `0g` when |g| < `zero_g_below`, `1.8g` when
//! g > `hyper_g_above`, `1g` when |g − 1| < `one_g_tolerance`, else `transition`; runs
//! shorter than `min_phase_s` become `transition`; equal neighbours merge. Each `0g` run is
//! numbered (`parabola` 1, 2, ...).
use super::{PressureConfig, PressureLog};
use crate::error::{Result, SignalError};
use serde::Serialize;
use std::path::Path;

/// A time interval with a phase label.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Phase {
    /// start [s since 1970 UTC]
    pub start_unix_s: f64,
    /// end [s since 1970 UTC] (exclusive)
    pub end_unix_s: f64,
    /// `0g`, `1g`, `1.8g`, `transition`, or a table's label
    pub label: String,
    /// number of the parabola for `0g` phases (1-based), when detected from gravity
    pub parabola: Option<usize>,
}

/// Factor from a gravity column's unit to g: 1/9.80665 for m/s², else 1 (g assumed).
pub fn gravity_scale(unit: &str) -> f64 {
    let u = crate::read::units::strip(unit);
    match crate::read::units::normalize(u).quantity {
        crate::read::units::Quantity::Acceleration if u != "g" && u != "g0" => 1.0 / 9.80665,
        _ => 1.0,
    }
}

/// Detects phases from the gravity column of `log`.
pub fn from_gravity(log: &PressureLog, cfg: &PressureConfig, path: &Path) -> Result<Vec<Phase>> {
    let c = log.column(&cfg.gravity_channel).ok_or_else(|| {
        SignalError::file_help(
            path,
            None,
            format!(
                "no gravity column `{}` (`pressure.gravity_channel`)",
                cfg.gravity_channel
            ),
            format!("columns: {}", log.names.join(", ")),
        )
    })?;
    let scale = match crate::read::units::normalize(&log.units[c]).quantity {
        crate::read::units::Quantity::Acceleration
            if log.units[c].trim_matches(['(', ')', '[', ']']) != "g" =>
        {
            1.0 / 9.80665
        }
        _ => 1.0,
    };
    let t: Vec<f64> = log.t_unix_s.iter().map(|x| x + cfg.clock_offset_s).collect();
    let g: Vec<f64> = log.values[c].iter().map(|x| x * scale).collect();
    Ok(classify(&t, &g, cfg))
}

/// Classifies a gravity series `g(t)` into phases.
pub fn classify(t: &[f64], g: &[f64], cfg: &PressureConfig) -> Vec<Phase> {
    let n = t.len();
    if n < 2 {
        return vec![];
    }
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    let half = if dt > 0.0 {
        ((cfg.smoothing_s / dt) / 2.0).round() as usize
    } else {
        0
    };
    let mut prefix = vec![0.0; n + 1];
    let mut count = vec![0usize; n + 1];
    for i in 0..n {
        let ok = g[i].is_finite();
        prefix[i + 1] = prefix[i] + if ok { g[i] } else { 0.0 };
        count[i + 1] = count[i] + ok as usize;
    }
    let label = |v: Option<f64>| -> &'static str {
        match v {
            Some(v) if v.abs() < cfg.zero_g_below => "0g",
            Some(v) if v > cfg.hyper_g_above => "1.8g",
            Some(v) if (v - 1.0).abs() < cfg.one_g_tolerance => "1g",
            _ => "transition",
        }
    };
    let labels: Vec<&str> = (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(n));
            let c = count[b] - count[a];
            label((c > 0).then(|| (prefix[b] - prefix[a]) / c as f64))
        })
        .collect();
    // runs
    let mut runs: Vec<(usize, usize, &str)> = vec![];
    for (i, l) in labels.iter().enumerate() {
        match runs.last_mut() {
            Some(r) if r.2 == *l => r.1 = i + 1,
            _ => runs.push((i, i + 1, l)),
        }
    }
    let end_t = |j: usize| if j < n { t[j] } else { t[n - 1] + dt };
    for r in runs.iter_mut() {
        if end_t(r.1) - t[r.0] < cfg.min_phase_s {
            r.2 = "transition";
        }
    }
    let mut merged: Vec<(usize, usize, &str)> = vec![];
    for r in runs {
        match merged.last_mut() {
            Some(m) if m.2 == r.2 => m.1 = r.1,
            _ => merged.push(r),
        }
    }
    let mut parabola = 0;
    merged
        .into_iter()
        .map(|(a, b, l)| {
            let p = (l == "0g").then(|| {
                parabola += 1;
                parabola
            });
            Phase {
                start_unix_s: t[a],
                end_unix_s: end_t(b),
                label: l.to_string(),
                parabola: p,
            }
        })
        .collect()
}

/// Reads a phase table: a CSV with a header naming `start`, `end` (or `from`, `to`) and
/// `phase` (or `label`) columns; times as seconds since 1970 or ISO date-times.
pub fn read_table(path: &Path, clock_offset_s: f64) -> Result<Vec<Phase>> {
    let bytes = std::fs::read(path).map_err(|e| grainwave_io::IoError::read(path, e))?;
    let content = crate::read::text::decode(&bytes);
    let mut lines = content.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let help = "a phase table has a header `start,end,phase` and one row per phase";
    let (hl, h) = lines
        .next()
        .ok_or_else(|| SignalError::file_help(path, None, "the phase table is empty", help))?;
    let delim = crate::read::text::sniff_delimiter(h);
    let mut cells = Vec::new();
    crate::read::text::split(h, delim, &mut cells);
    let find = |alts: &[&str]| {
        cells
            .iter()
            .position(|c| alts.contains(&c.to_lowercase().as_str()))
    };
    let (s, e, p) = match (
        find(&["start", "from", "begin"]),
        find(&["end", "to", "stop"]),
        find(&["phase", "label", "name"]),
    ) {
        (Some(s), Some(e), Some(p)) => (s, e, p),
        _ => {
            return Err(SignalError::file_help(
                path,
                Some(hl + 1),
                format!("header `{h}` lacks start, end or phase"),
                help,
            ));
        }
    };
    let mut out = vec![];
    let mut row = Vec::new();
    for (i, l) in lines {
        crate::read::text::split(l, delim, &mut row);
        let get = |k: usize| row.get(k).map(|c| c.to_string()).unwrap_or_default();
        let time = |txt: String| -> Result<f64> {
            match txt.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => crate::time::parse_iso(&txt).map_err(|m| SignalError::file(path, Some(i + 1), m)),
            }
        };
        let (a, b) = (time(get(s))? + clock_offset_s, time(get(e))? + clock_offset_s);
        if b <= a {
            return Err(SignalError::file(
                path,
                Some(i + 1),
                "the phase ends before it starts",
            ));
        }
        let label = get(p);
        if label.is_empty() {
            return Err(SignalError::file(path, Some(i + 1), "empty phase label"));
        }
        out.push(Phase {
            start_unix_s: a,
            end_unix_s: b,
            label,
            parabola: None,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabola_profile() {
        // 10 Hz: 30 s 1 g, 20 s 1.8 g, 22 s 0 g, 20 s 1.8 g, 30 s 1 g, with 2 s ramps and noise
        let mut t = vec![];
        let mut g = vec![];
        let segs = [(30.0, 1.0), (20.0, 1.8), (22.0, 0.0), (20.0, 1.8), (30.0, 1.0)];
        let mut time = 0.0;
        let mut prev = 1.0;
        for (dur, level) in segs {
            let steps = (dur * 10.0) as usize;
            for k in 0..steps {
                let ramp = ((k as f64) / 20.0).min(1.0);
                let v = prev + (level - prev) * ramp + 0.03 * ((t.len() as f64) * 1.7).sin();
                t.push(time);
                g.push(v);
                time += 0.1;
            }
            prev = level;
        }
        let ph = classify(&t, &g, &PressureConfig::default());
        let labels: Vec<&str> = ph
            .iter()
            .map(|p| p.label.as_str())
            .filter(|l| *l != "transition")
            .collect();
        assert_eq!(labels, vec!["1g", "1.8g", "0g", "1.8g", "1g"], "{ph:?}");
        let zero = ph.iter().find(|p| p.label == "0g").unwrap();
        assert_eq!(zero.parabola, Some(1));
        let dur = zero.end_unix_s - zero.start_unix_s;
        assert!((19.0..23.0).contains(&dur), "0g lasted {dur}");
    }
}
