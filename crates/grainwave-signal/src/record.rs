//! The sensor record: one triggered acquisition of several channels, the single in-memory
//! layout every reader produces and that simulations (the DEM's virtual sensors) write.
//!
//! On disk (`docs/formats.md`, "Sensor records") it is an NPZ archive with
//!
//! | key | dtype, shape | meaning |
//! |---|---|---|
//! | `format` | `<U`, (1,) | `grainwave.sensor_record.v1` |
//! | `t_s` | f8, (n,) | sample times relative to the trigger [s] |
//! | `channel_0` … `channel_{k−1}` | f8, (n,) | one array per channel, in `units[i]` |
//! | `channel_names` | `<U`, (k,) | channel names |
//! | `units` | `<U`, (k,) | unit of each channel (`V`, `m/s^2`, `m/s`, `N`, …) |
//! | `dt_s` | f8, () | sample interval [s] |
//! | `n_pretrigger` | i8, () | samples before the trigger (`t_s[n_pretrigger] ≈ 0`) |
//! | `sensor_positions_m` | f8, (k, 3) | sensor positions [m] (optional) |
//! | `start_unix_s` | f8, () | absolute time of the trigger, seconds since 1970 UTC (optional) |
//! | `over_range_samples` | i8, (k,) | samples marked over-range by the instrument (optional) |
//!
//! or a CSV in the PicoScope export layout (name row, unit row, blank line, data with time
//! in ms); that variant keeps names, units, times and samples, and carries the start time as
//! the file's modification time.
use crate::error::{Result, SignalError};
use grainwave_io::npy::NpyArray;
use grainwave_io::npz::NpzWriter;
use std::collections::BTreeMap;
use std::path::Path;

/// The `format` string of NPZ sensor records.
pub const FORMAT: &str = "grainwave.sensor_record.v1";

/// One triggered record of several channels, sampled uniformly.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorRecord {
    /// sample times relative to the trigger [s], length n
    pub t_s: Vec<f64>,
    /// one series per channel, each of length n, in `units[i]`
    pub channels: Vec<Vec<f64>>,
    /// channel names (e.g. `Channel A`, `sensor 1`)
    pub channel_names: Vec<String>,
    /// unit of each channel after normalisation (`V`, `m/s^2`, ...)
    pub units: Vec<String>,
    /// sample interval [s], from the file
    pub dt_s: f64,
    /// number of samples before the trigger
    pub n_pretrigger: usize,
    /// sensor positions [m], one per channel, or empty when unknown
    pub sensor_positions_m: Vec<[f64; 3]>,
    /// absolute time of the trigger [s since 1970-01-01 UTC], when known
    pub start_unix_s: Option<f64>,
    /// records written by a simulation: the trigger's simulated time [s since the start of
    /// the run]. A simulation has no wall clock, so such records leave `start_unix_s` empty
    /// (NPZ key `start_simulated_s`; docs/formats.md)
    pub start_simulated_s: Option<f64>,
    /// per channel, the number of samples the instrument marked over-range (`∞` in
    /// PicoScope CSV); these samples hold the channel's largest finite magnitude
    pub over_range: Vec<usize>,
}

impl SensorRecord {
    /// A record with times `t_s = (i − n_pretrigger)·dt_s`. Names and units must match the
    /// channels; every channel must have the same length and finite values.
    pub fn new(
        dt_s: f64,
        n_pretrigger: usize,
        channel_names: Vec<String>,
        units: Vec<String>,
        channels: Vec<Vec<f64>>,
    ) -> Result<Self> {
        let n = channels.first().map(Vec::len).unwrap_or(0);
        let t_s = (0..n).map(|i| (i as f64 - n_pretrigger as f64) * dt_s).collect();
        let k = channels.len();
        let r = SensorRecord {
            t_s,
            channels,
            channel_names,
            units,
            dt_s,
            n_pretrigger,
            sensor_positions_m: vec![],
            start_unix_s: None,
            start_simulated_s: None,
            over_range: vec![0; k],
        };
        r.validate().map_err(|m| SignalError::invalid(m, None))?;
        Ok(r)
    }

    /// Number of samples per channel.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// Number of channels.
    pub fn n_channels(&self) -> usize {
        self.channels.len()
    }

    /// Checks the invariants; the message says which one fails.
    pub fn validate(&self) -> std::result::Result<(), String> {
        let n = self.t_s.len();
        let k = self.channels.len();
        if k == 0 {
            return Err("the record has no channels".into());
        }
        if n < 2 {
            return Err(format!("the record has {n} samples; at least 2 are needed"));
        }
        if self.channel_names.len() != k || self.units.len() != k {
            return Err(format!(
                "{k} channels but {} names and {} units",
                self.channel_names.len(),
                self.units.len()
            ));
        }
        for (i, c) in self.channels.iter().enumerate() {
            if c.len() != n {
                return Err(format!(
                    "channel `{}` has {} samples, the time axis {n}",
                    self.channel_names[i],
                    c.len()
                ));
            }
            if let Some(j) = first_non_finite(c) {
                return Err(format!(
                    "channel `{}` sample {j} is not a finite number",
                    self.channel_names[i]
                ));
            }
        }
        if !(self.dt_s.is_finite() && self.dt_s > 0.0) {
            return Err(format!("sample interval {} s is not positive", self.dt_s));
        }
        if self.n_pretrigger > n {
            return Err(format!(
                "n_pretrigger {} exceeds the {n} samples",
                self.n_pretrigger
            ));
        }
        if !self.sensor_positions_m.is_empty() && self.sensor_positions_m.len() != k {
            return Err(format!(
                "{} sensor positions for {k} channels",
                self.sensor_positions_m.len()
            ));
        }
        if self.over_range.len() != k {
            return Err("over_range must have one entry per channel".into());
        }
        if first_non_finite(&self.t_s).is_some() {
            return Err("the time axis has non-finite values".into());
        }
        Ok(())
    }

    /// Index of the channel called `name`: exact match first, then case-insensitive, then a
    /// unique channel whose name ends with `name` (so `A` finds `Channel A` or `Kanal A`).
    pub fn channel_index(&self, name: &str) -> Option<usize> {
        if let Some(i) = self.channel_names.iter().position(|n| n == name) {
            return Some(i);
        }
        let low = name.to_lowercase();
        if let Some(i) = self.channel_names.iter().position(|n| n.to_lowercase() == low) {
            return Some(i);
        }
        let hits: Vec<usize> = (0..self.channel_names.len())
            .filter(|&i| {
                let n = self.channel_names[i].to_lowercase();
                n.ends_with(&format!(" {low}")) || n.ends_with(&format!("_{low}"))
            })
            .collect();
        (hits.len() == 1).then(|| hits[0])
    }

    /// Writes the NPZ layout (uncompressed when `compressed` is false), atomically.
    pub fn write_npz(&self, path: &Path, compressed: bool) -> Result<()> {
        self.validate()
            .map_err(|m| SignalError::file(path, None, format!("cannot write record: {m}")))?;
        let mut w = if compressed {
            NpzWriter::compressed(path)?
        } else {
            NpzWriter::new(path)?
        };
        let n = self.len();
        w.add_strings("format", &[FORMAT])?;
        w.add_f64("t_s", &[n], &self.t_s)?;
        for (i, c) in self.channels.iter().enumerate() {
            w.add_f64(&format!("channel_{i}"), &[n], c)?;
        }
        w.add_strings("channel_names", &self.channel_names)?;
        w.add_strings("units", &self.units)?;
        w.add_scalar_f64("dt_s", self.dt_s)?;
        w.add_scalar_i64("n_pretrigger", self.n_pretrigger as i64)?;
        if !self.sensor_positions_m.is_empty() {
            let flat: Vec<f64> = self.sensor_positions_m.iter().flatten().copied().collect();
            w.add_f64("sensor_positions_m", &[self.n_channels(), 3], &flat)?;
        }
        if let Some(t) = self.start_unix_s {
            w.add_scalar_f64("start_unix_s", t)?;
        }
        if let Some(t) = self.start_simulated_s {
            w.add_scalar_f64("start_simulated_s", t)?;
        }
        if self.over_range.iter().any(|&c| c > 0) {
            let v: Vec<i64> = self.over_range.iter().map(|&c| c as i64).collect();
            w.add("over_range_samples", &[v.len()], &v)?;
        }
        w.finish()?;
        Ok(())
    }

    /// Reads the NPZ layout from already-loaded arrays of `path` (for messages), taking
    /// the arrays (no copies).
    pub fn from_npz_arrays(path: &Path, mut m: BTreeMap<String, NpyArray>) -> Result<Self> {
        let err = |msg: String| {
            SignalError::file_help(
                path,
                None,
                msg,
                "a sensor record NPZ holds t_s, channel_0.., channel_names, units, dt_s, n_pretrigger (docs/formats.md)",
            )
        };
        let names: Vec<String> = m
            .get("channel_names")
            .ok_or_else(|| err("missing array `channel_names`".into()))?
            .as_strings()
            .ok_or_else(|| err("`channel_names` is not a string array".into()))?
            .to_vec();
        let units: Vec<String> = match m.get("units") {
            Some(u) => u
                .as_strings()
                .ok_or_else(|| err("`units` is not a string array".into()))?
                .to_vec(),
            None => vec![String::new(); names.len()],
        };
        let k = names.len();
        let mut channels = Vec::with_capacity(k);
        if let Some(stack) = m.get("channels") {
            // alternative: one (k, n) array
            if stack.shape.len() != 2 || stack.shape[0] != k {
                return Err(err(format!(
                    "`channels` has shape {:?}; ({k}, n) expected for {k} names",
                    stack.shape
                )));
            }
            let v = stack
                .to_f64()
                .ok_or_else(|| err("`channels` is not numeric".into()))?;
            let n = stack.shape[1];
            for i in 0..k {
                channels.push(v[i * n..(i + 1) * n].to_vec());
            }
        } else {
            for i in 0..k {
                let key = format!("channel_{i}");
                let a = m
                    .remove(&key)
                    .ok_or_else(|| err(format!("missing array `{key}`")))?;
                channels.push(
                    a.into_f64()
                        .ok_or_else(|| err(format!("`{key}` is not numeric")))?,
                );
            }
        }
        let dt_s = m
            .get("dt_s")
            .ok_or_else(|| err("missing array `dt_s`".into()))?
            .scalar()
            .ok_or_else(|| err("`dt_s` is not a number".into()))?;
        let t_s = match m.remove("t_s") {
            Some(t) => t.into_f64().ok_or_else(|| err("`t_s` is not numeric".into()))?,
            None => vec![],
        };
        let n = channels.first().map(Vec::len).unwrap_or(0);
        let n_pre = match m.get("n_pretrigger").and_then(|a| a.scalar()) {
            Some(v) if v >= 0.0 && v.fract() == 0.0 => v as usize,
            Some(v) => return Err(err(format!("`n_pretrigger` = {v} is not a count"))),
            None if !t_s.is_empty() => t_s.iter().filter(|&&t| t < -0.5 * dt_s).count(),
            None => 0,
        };
        let t_s = if t_s.is_empty() {
            (0..n).map(|i| (i as f64 - n_pre as f64) * dt_s).collect()
        } else {
            t_s
        };
        let mut positions = vec![];
        if let Some(p) = m.get("sensor_positions_m") {
            let v = p
                .to_f64()
                .ok_or_else(|| err("`sensor_positions_m` is not numeric".into()))?;
            let cols = match p.shape.as_slice() {
                [r] if *r == k => 1,
                [r, c] if *r == k && (1..=3).contains(c) => *c,
                s => {
                    return Err(err(format!(
                        "`sensor_positions_m` has shape {s:?}; ({k},) or ({k}, 3) expected"
                    )));
                }
            };
            for i in 0..k {
                let mut q = [0.0; 3];
                q[..cols].copy_from_slice(&v[i * cols..(i + 1) * cols]);
                positions.push(q);
            }
        }
        let start_unix_s = m.get("start_unix_s").and_then(|a| a.scalar());
        let start_simulated_s = m.get("start_simulated_s").and_then(|a| a.scalar());
        let over_range = match m.get("over_range_samples").and_then(|a| a.to_f64()) {
            Some(v) if v.len() == k => v.iter().map(|&c| c.max(0.0) as usize).collect(),
            _ => vec![0; k],
        };
        let r = SensorRecord {
            t_s,
            channels,
            channel_names: names,
            units,
            dt_s,
            n_pretrigger: n_pre,
            sensor_positions_m: positions,
            start_unix_s,
            start_simulated_s,
            over_range,
        };
        r.validate().map_err(err)?;
        r.check_time_axis().map_err(err)?;
        Ok(r)
    }

    /// Checks that `t_s` is uniform with step `dt_s` and that `t_s[n_pretrigger] ≈ 0`.
    pub fn check_time_axis(&self) -> std::result::Result<(), String> {
        let dt = self.dt_s;
        let t0 = self.t_s[0];
        let off = |i: usize, t: f64| (t - (t0 + i as f64 * dt)).abs() > 0.01 * dt + 1e-9 * t.abs();
        // blocks tested without an early exit inside (vectorised), the sample found in the
        // first failing block
        for (b, block) in self.t_s.chunks(BLOCK).enumerate() {
            let i0 = b * BLOCK;
            if block
                .iter()
                .enumerate()
                .fold(false, |bad, (k, &t)| bad | off(i0 + k, t))
            {
                let (k, &t) = block
                    .iter()
                    .enumerate()
                    .find(|&(k, &t)| off(i0 + k, t))
                    .expect("a sample of the failing block");
                let (i, expect) = (i0 + k, t0 + (i0 + k) as f64 * dt);
                return Err(format!(
                    "t_s is not uniform with dt_s = {dt} s: sample {i} is at {t} s, {expect} s expected"
                ));
            }
        }
        if self.n_pretrigger < self.len() {
            let tt = self.t_s[self.n_pretrigger];
            if tt.abs() > 0.51 * dt {
                return Err(format!(
                    "t_s[n_pretrigger = {}] = {tt} s; the trigger sample should be at 0 s",
                    self.n_pretrigger
                ));
            }
        }
        Ok(())
    }

    /// Writes the CSV variant (PicoScope layout: `Time,<names>` / `(ms),(<units>)` / blank
    /// line / rows), atomically; the file's modification time is set to `start_unix_s`.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        self.validate()
            .map_err(|m| SignalError::file(path, None, format!("cannot write record: {m}")))?;
        grainwave_io::atomic::write_with(path, |w| {
            use std::io::Write;
            write!(w, "Time")?;
            for n in &self.channel_names {
                write!(w, ",{}", n.replace(',', " "))?;
            }
            write!(w, "\n(ms)")?;
            for u in &self.units {
                write!(w, ",({u})")?;
            }
            writeln!(w, "\n")?;
            for i in 0..self.len() {
                write!(w, "{}", self.t_s[i] * 1e3)?;
                for c in &self.channels {
                    write!(w, ",{}", c[i])?;
                }
                writeln!(w)?;
            }
            Ok(())
        })?;
        if let Some(t) = self.start_unix_s.filter(|t| *t >= 0.0) {
            let when = std::time::UNIX_EPOCH + std::time::Duration::from_secs_f64(t);
            if let Ok(f) = std::fs::File::options().write(true).open(path) {
                let _ = f.set_modified(when);
            }
        }
        Ok(())
    }
}

/// Samples per block of the scans of [`first_non_finite`] and the time-axis check.
const BLOCK: usize = 256;

/// Index of the first NaN or infinite sample (scanned in blocks without an early exit inside,
/// which vectorises; the index is found in the first failing block).
pub fn first_non_finite(v: &[f64]) -> Option<usize> {
    v.chunks(BLOCK).enumerate().find_map(|(b, c)| {
        let ok = c.iter().fold(true, |ok, x| ok & x.is_finite());
        (!ok).then(|| {
            b * BLOCK
                + c.iter()
                    .position(|x| !x.is_finite())
                    .expect("a non-finite sample")
        })
    })
}

/// The largest |x| of finite samples (0 for none): four running maxima, the same value as
/// one (a maximum does not depend on the order), which vectorises.
pub fn max_abs(x: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    for c in x.chunks_exact(4) {
        for k in 0..4 {
            let a = c[k].abs();
            acc[k] = if a > acc[k] { a } else { acc[k] };
        }
    }
    let rest = x.chunks_exact(4).remainder().iter().map(|v| v.abs());
    rest.chain(acc).fold(0.0f64, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec() -> SensorRecord {
        let mut r = SensorRecord::new(
            1e-6,
            2,
            vec!["Channel A".into(), "Channel B".into()],
            vec!["V".into(), "m/s^2".into()],
            vec![vec![0.0, 0.1, 0.5, 1.0, 0.2], vec![0.0, 0.0, 0.1, 0.4, 1.5]],
        )
        .unwrap();
        r.sensor_positions_m = vec![[0.0, 0.0, 0.01], [0.0, 0.0, 0.06]];
        r.start_unix_s = Some(1.7e9 + 0.25);
        r
    }

    #[test]
    fn npz_roundtrip_keeps_everything() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.npz");
        let r = rec();
        r.write_npz(&p, false).unwrap();
        let m = grainwave_io::npz::read(&p).unwrap();
        assert_eq!(m["format"].as_strings().unwrap()[0], FORMAT);
        let back = SensorRecord::from_npz_arrays(&p, m).unwrap();
        assert_eq!(back, r);
    }

    #[test]
    fn simulated_records_keep_simulated_time_and_get_no_date() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sim.npz");
        let mut r = rec();
        r.start_unix_s = None;
        r.start_simulated_s = Some(7e-6);
        r.write_npz(&p, false).unwrap();
        let back = crate::read::read_record(&p, &Default::default()).unwrap();
        assert_eq!(back.start_simulated_s, Some(7e-6));
        // no date: not the file's modification time, not 1970 + 7 µs
        assert_eq!(back.start_unix_s, None);
    }

    #[test]
    fn channel_lookup() {
        let r = rec();
        assert_eq!(r.channel_index("Channel B"), Some(1));
        assert_eq!(r.channel_index("channel a"), Some(0));
        assert_eq!(r.channel_index("B"), Some(1));
        assert_eq!(r.channel_index("C"), None);
    }

    #[test]
    fn invalid_records_are_rejected() {
        assert!(
            SensorRecord::new(
                1e-6,
                0,
                vec!["a".into()],
                vec!["V".into()],
                vec![vec![1.0, f64::NAN]]
            )
            .is_err()
        );
        assert!(SensorRecord::new(0.0, 0, vec!["a".into()], vec!["V".into()], vec![vec![1.0, 2.0]]).is_err());
        assert!(SensorRecord::new(1e-6, 0, vec![], vec!["V".into()], vec![vec![1.0, 2.0]]).is_err());
    }
}
