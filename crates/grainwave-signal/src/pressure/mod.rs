//! Confining-pressure logs (PicoLog at 10 Hz) and flight phases.
//!
//! - [`picolog`]: the header-sniffing PicoLog CSV reader.
//! - [`phases`]: flight phases from a gravity channel (thresholds, smoothing, minimum
//!   duration) or from a phase table.
//! - [`PressureLog::calibrated`], [`attach`]: calibration to pressure and the pressure and
//!   phase at a record's time.
//! - [`outputs`]: the tables of `grainwave pressure` (`pressure.csv`, `phases.csv`, the
//!   channel statistics of `summary.json`).
pub mod outputs;
pub mod phases;
pub mod picolog;

pub use phases::Phase;

use crate::config_keys::line_of_key;
use crate::error::{Result, SignalError};
use crate::time::TimeSpec;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A pressure (or any slow) log: absolute times and columns.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureLog {
    /// sample times [s since 1970 UTC]
    pub t_unix_s: Vec<f64>,
    /// column names (without units)
    pub names: Vec<String>,
    /// column units as written
    pub units: Vec<String>,
    /// one series per column; NaN marks a missing cell
    pub values: Vec<Vec<f64>>,
    /// whether the file gave absolute times (false: relative times placed by `start_time`
    /// or the file's modification time)
    pub absolute_times: bool,
}

/// `[pressure]` of `tof.toml` (also read by `grainwave pressure --config`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PressureConfig {
    /// the PicoLog CSV (relative to the config file); empty: none
    pub log: Option<PathBuf>,
    /// pressure-sensor columns; empty: every column except the gravity channel
    pub channels: Vec<String>,
    /// calibration gain per channel (one value for all), pressure unit per input unit
    pub gain: Vec<f64>,
    /// calibration offset per channel (one value for all), input unit, subtracted first
    pub offset: Vec<f64>,
    /// scale applied to raw values before the calibration, e.g. 2.5/4095 for PL1216 counts to V
    pub counts_to_input: f64,
    /// unit after calibration (e.g. `kPa`)
    pub unit: String,
    /// which calibrated channel fills the `pressure` column of results.csv; empty: the first
    pub attach: String,
    /// absolute time of t = 0 for logs with relative times; `None`: file modification time minus the log's duration
    pub start_time: Option<TimeSpec>,
    /// added to the log's times to match the oscilloscope PC's clock [s]
    pub clock_offset_s: f64,
    /// column holding the gravity level (in g, or m/s² which is converted); empty: none
    pub gravity_channel: String,
    /// CSV of phases (start, end, phase); used instead of the gravity channel
    pub phase_table: Option<PathBuf>,
    /// |g| below this is `0g`
    pub zero_g_below: f64,
    /// g above this is `1.8g`
    pub hyper_g_above: f64,
    /// |g − 1| below this is `1g`
    pub one_g_tolerance: f64,
    /// runs shorter than this become `transition` [s]
    pub min_phase_s: f64,
    /// moving-average window of the gravity channel [s]
    pub smoothing_s: f64,
}

impl Default for PressureConfig {
    fn default() -> Self {
        PressureConfig {
            log: None,
            channels: vec![],
            gain: vec![],
            offset: vec![],
            counts_to_input: 1.0,
            unit: String::new(),
            attach: String::new(),
            start_time: None,
            clock_offset_s: 0.0,
            gravity_channel: String::new(),
            phase_table: None,
            zero_g_below: 0.2,
            hyper_g_above: 1.5,
            one_g_tolerance: 0.15,
            min_phase_s: 3.0,
            smoothing_s: 1.0,
        }
    }
}

impl PressureConfig {
    /// Makes relative paths relative to `dir`.
    pub fn resolve_paths(&mut self, dir: &Path) {
        for p in [&mut self.log, &mut self.phase_table].into_iter().flatten() {
            if p.is_relative() && !p.as_os_str().is_empty() {
                *p = dir.join(&*p);
            }
        }
    }

    /// Range checks (`text` gives line numbers).
    pub fn validate(&self, path: &Path, text: &str) -> Result<()> {
        let bad = |key: &str, msg: String, help: &str| {
            Err(SignalError::config(
                path,
                line_of_key(text, key),
                key,
                msg,
                Some(help.into()),
            ))
        };
        if self.gain.iter().any(|g| !(g.is_finite() && *g != 0.0)) {
            return bad(
                "pressure.gain",
                format!("{:?}: a gain must be finite and not zero", self.gain),
                "pressure units per input unit, e.g. [250.0]",
            );
        }
        if self.offset.iter().any(|o| !o.is_finite()) {
            return bad(
                "pressure.offset",
                "offsets must be finite".into(),
                "input units, e.g. [0.02]",
            );
        }
        if !(self.counts_to_input.is_finite() && self.counts_to_input > 0.0) {
            return bad(
                "pressure.counts_to_input",
                format!("{} is not positive", self.counts_to_input),
                "1 for volts, 2.5/4095 for PL1216 counts",
            );
        }
        if !self.clock_offset_s.is_finite() {
            return bad(
                "pressure.clock_offset_s",
                "not finite".into(),
                "seconds, e.g. 0.0",
            );
        }
        if !(self.zero_g_below > 0.0 && self.hyper_g_above > 1.0 && self.one_g_tolerance > 0.0) {
            return bad(
                "pressure.zero_g_below",
                "phase thresholds must be positive (hyper_g_above above 1)".into(),
                "e.g. 0.2, 1.5, 0.15",
            );
        }
        if !(self.min_phase_s >= 0.0 && self.smoothing_s >= 0.0) {
            return bad(
                "pressure.min_phase_s",
                "durations must not be negative".into(),
                "seconds, e.g. 3.0 and 1.0",
            );
        }
        if let Some(t) = &self.start_time {
            t.unix_s().map_err(|m| {
                SignalError::config(
                    path,
                    line_of_key(text, "pressure.start_time"),
                    "pressure.start_time",
                    m,
                    None,
                )
            })?;
        }
        Ok(())
    }
}

/// Calibrated pressure channels of a log.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibrated {
    /// times [s since 1970]
    pub t_unix_s: Vec<f64>,
    /// channel names
    pub names: Vec<String>,
    /// unit after calibration
    pub unit: String,
    /// calibrated series (NaN = missing)
    pub values: Vec<Vec<f64>>,
}

impl PressureLog {
    /// Index of a column by name (exact, case-insensitive, or unique suffix).
    pub fn column(&self, name: &str) -> Option<usize> {
        let low = name.to_lowercase();
        self.names
            .iter()
            .position(|n| n == name)
            .or_else(|| self.names.iter().position(|n| n.to_lowercase() == low))
            .or_else(|| {
                let hits: Vec<usize> = (0..self.names.len())
                    .filter(|&i| self.names[i].to_lowercase().ends_with(&low))
                    .collect();
                (hits.len() == 1).then(|| hits[0])
            })
    }

    /// Applies `pressure = gain·(counts_to_input·raw − offset)` to the pressure channels.
    pub fn calibrated(&self, cfg: &PressureConfig, path: &Path) -> Result<Calibrated> {
        let gravity = (!cfg.gravity_channel.is_empty())
            .then(|| self.column(&cfg.gravity_channel))
            .flatten();
        let idx: Vec<usize> = if cfg.channels.is_empty() {
            (0..self.names.len()).filter(|i| Some(*i) != gravity).collect()
        } else {
            cfg.channels
                .iter()
                .map(|c| {
                    self.column(c).ok_or_else(|| {
                        SignalError::file_help(
                            path,
                            None,
                            format!("no column `{c}` (`pressure.channels`)"),
                            format!("columns: {}", self.names.join(", ")),
                        )
                    })
                })
                .collect::<Result<_>>()?
        };
        if idx.is_empty() {
            return Err(SignalError::file(path, None, "no pressure columns"));
        }
        let pick = |v: &[f64], i: usize, default: f64, key: &str| -> Result<f64> {
            match v.len() {
                0 => Ok(default),
                1 => Ok(v[0]),
                n if n == idx.len() => Ok(v[i]),
                n => Err(SignalError::config(
                    path,
                    None,
                    key,
                    format!("{n} values for {} channels", idx.len()),
                    Some("one value for all channels, or one per channel".into()),
                )),
            }
        };
        let mut values = Vec::new();
        for (k, &c) in idx.iter().enumerate() {
            let g = pick(&cfg.gain, k, 1.0, "pressure.gain")?;
            let o = pick(&cfg.offset, k, 0.0, "pressure.offset")?;
            values.push(
                self.values[c]
                    .iter()
                    .map(|&x| g * (cfg.counts_to_input * x - o))
                    .collect(),
            );
        }
        let unit = if cfg.unit.is_empty() {
            idx.first().map(|&i| self.units[i].clone()).unwrap_or_default()
        } else {
            cfg.unit.clone()
        };
        Ok(Calibrated {
            t_unix_s: self.t_unix_s.iter().map(|t| t + cfg.clock_offset_s).collect(),
            names: idx.iter().map(|&i| self.names[i].clone()).collect(),
            unit,
            values,
        })
    }
}

/// Linear interpolation of `y(t)` at `t`, skipping missing (NaN) samples; `None` outside
/// the log (more than one median sample interval beyond its ends).
pub fn interpolate(t: &[f64], y: &[f64], at: f64) -> Option<f64> {
    let n = t.len();
    if n == 0 || !at.is_finite() {
        return None;
    }
    let step = if n > 1 {
        (t[n - 1] - t[0]) / (n - 1) as f64
    } else {
        0.0
    };
    if at < t[0] - step || at > t[n - 1] + step {
        return None;
    }
    let i = t.partition_point(|&x| x <= at);
    let left = (0..i).rev().find(|&j| y[j].is_finite());
    let right = (i..n).find(|&j| y[j].is_finite());
    match (left, right) {
        (Some(l), Some(r)) if t[r] > t[l] => Some(y[l] + (y[r] - y[l]) * (at - t[l]) / (t[r] - t[l])),
        (Some(l), _) => Some(y[l]),
        (None, Some(r)) => Some(y[r]),
        _ => None,
    }
}

/// The pressure (attach channel) and phase at absolute time `t`.
pub fn attach(
    cal: Option<&Calibrated>,
    attach_channel: usize,
    phases: &[Phase],
    t: f64,
) -> (Option<f64>, Option<String>) {
    let p = cal.and_then(|c| interpolate(&c.t_unix_s, &c.values[attach_channel], t));
    let ph = phases
        .iter()
        .find(|p| t >= p.start_unix_s && t < p.end_unix_s)
        .map(|p| p.label.clone());
    (p, ph)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let y = [0.0, 10.0, f64::NAN, 30.0];
        assert_eq!(interpolate(&t, &y, 0.5), Some(5.0));
        assert_eq!(interpolate(&t, &y, 2.0), Some(20.0));
        assert_eq!(interpolate(&t, &y, 3.5), Some(30.0));
        assert_eq!(interpolate(&t, &y, 5.0), None);
    }
}

/// A loaded pressure log with its calibration and phases, ready to attach to records.
#[derive(Debug, Clone)]
pub struct Context {
    /// the log as read
    pub log: PressureLog,
    /// calibrated pressure channels
    pub calibrated: Calibrated,
    /// flight phases (from the gravity channel or the phase table; empty when neither)
    pub phases: Vec<Phase>,
    /// calibrated channel that fills results' `pressure`
    pub attach_channel: usize,
    /// where the phases came from: `gravity`, `table` or `none`
    pub phase_source: String,
}

impl Context {
    /// Loads the log named by `cfg.log` (with `cfg.phase_table` when given). `None` when
    /// there is no log and no phase table.
    pub fn load(cfg: &PressureConfig) -> Result<Option<Context>> {
        let table = match &cfg.phase_table {
            Some(p) if !p.as_os_str().is_empty() => Some(phases::read_table(p, cfg.clock_offset_s)?),
            _ => None,
        };
        let Some(path) = cfg.log.as_ref().filter(|p| !p.as_os_str().is_empty()) else {
            return Ok(table.map(|t| Context {
                log: PressureLog {
                    t_unix_s: vec![],
                    names: vec![],
                    units: vec![],
                    values: vec![],
                    absolute_times: true,
                },
                calibrated: Calibrated {
                    t_unix_s: vec![],
                    names: vec![],
                    unit: String::new(),
                    values: vec![],
                },
                phases: t,
                attach_channel: 0,
                phase_source: "table".into(),
            }));
        };
        let start = match &cfg.start_time {
            Some(t) => Some(
                t.unix_s()
                    .map_err(|m| SignalError::config(path, None, "pressure.start_time", m, None))?,
            ),
            None => None,
        };
        let log = picolog::read(path, start)?;
        let calibrated = log.calibrated(cfg, path)?;
        let attach_channel = if cfg.attach.is_empty() {
            0
        } else {
            let low = cfg.attach.to_lowercase();
            calibrated
                .names
                .iter()
                .position(|n| n.to_lowercase() == low || n.to_lowercase().ends_with(&low))
                .ok_or_else(|| {
                    SignalError::config(
                        path,
                        None,
                        "pressure.attach",
                        format!("no calibrated channel `{}`", cfg.attach),
                        Some(format!("channels: {}", calibrated.names.join(", "))),
                    )
                })?
        };
        let (phases, phase_source) = match table {
            Some(t) => (t, "table"),
            None if !cfg.gravity_channel.is_empty() => (phases::from_gravity(&log, cfg, path)?, "gravity"),
            None => (vec![], "none"),
        };
        Ok(Some(Context {
            log,
            calibrated,
            phases,
            attach_channel,
            phase_source: phase_source.into(),
        }))
    }
}
