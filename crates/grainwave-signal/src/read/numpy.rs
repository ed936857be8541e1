//! NumPy inputs.
//!
//! - `.npz` with `channel_names`: a sensor record ([`crate::record`]).
//! - `.npz` with PicoScope variable names (`A`, `B`, ..., `Tstart`, `Tinterval` or `T`, in
//!   seconds): read like a PicoScope `.mat`.
//! - `.npy`: a 2-D float array whose first row (or first column) is the time relative to
//!   the trigger [s] and whose other rows (columns) are channels: shape (1+k, n) or
//!   (n, 1+k) with 1+k ≤ 17 < n. Channels are named `channel 1`, ... and take the default
//!   unit. A 1-D `.npy` has no time axis and is refused.
use crate::error::{Result, SignalError};
use crate::record::SensorRecord;
use grainwave_io::npy::NpyArray;
use std::collections::BTreeMap;
use std::path::Path;

/// Reads an `.npz`.
pub fn read_npz(path: &Path, bytes: &[u8], default_unit: &str) -> Result<SensorRecord> {
    let m = npz_arrays(bytes).map_err(|e| SignalError::file(path, None, e))?;
    if m.contains_key("channel_names") {
        return SensorRecord::from_npz_arrays(path, m);
    }
    if m.contains_key("Tinterval") || m.contains_key("T") {
        let mut vars = BTreeMap::new();
        for (k, a) in &m {
            if let Some(v) = a.to_f64() {
                vars.insert(k.clone(), v);
            }
        }
        return super::picoscope_mat::from_picoscope_vars(path, &vars, default_unit);
    }
    Err(SignalError::file_help(
        path,
        None,
        format!(
            "not a sensor record: arrays {}",
            m.keys().cloned().collect::<Vec<_>>().join(", ")
        ),
        "a sensor record NPZ holds channel_names, units, t_s, channel_0.., dt_s, n_pretrigger (docs/formats.md)",
    ))
}

/// The arrays of an `.npz`: the samples of a sensor record (`t_s`, `channel_K`: 1-D numeric)
/// decoded from the archive's bytes straight into this thread's reused vectors
/// ([`super::pool`]), every other member decoded as it is.
fn npz_arrays(bytes: &[u8]) -> std::result::Result<BTreeMap<String, NpyArray>, String> {
    let mut out = BTreeMap::new();
    super::pool::with_scratch(|scratch| {
        grainwave_io::npz::visit_members(bytes, scratch, |key, member| {
            let samples = key == "t_s"
                || key
                    .strip_prefix("channel_")
                    .is_some_and(|k| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()));
            if samples
                && let Ok(view) = grainwave_io::npy::parse_view(member)
                && let [n] = view.shape()[..]
            {
                let mut v = super::pool::vec(n);
                if view.values_into(1.0, &mut v).is_some()
                    && let Some(a) = NpyArray::from_f64(&[n], v)
                {
                    out.insert(key.to_string(), a);
                    return Ok(());
                }
            }
            let a = grainwave_io::npy::parse(member).map_err(|m| format!("member `{key}`: {m}"))?;
            out.insert(key.to_string(), a);
            Ok(())
        })
    })?;
    Ok(out)
}

/// Reads an `.npy` holding time and channels (decoded straight from the file's bytes into
/// this thread's reused vectors, [`super::pool`]).
pub fn read_npy(path: &Path, bytes: &[u8], default_unit: &str) -> Result<SensorRecord> {
    let a = grainwave_io::npy::parse_view(bytes).map_err(|e| SignalError::file(path, None, e))?;
    let help = "store a (1+k, n) array whose first row is the time [s], or write a sensor record NPZ";
    if !a.is_numeric() {
        return Err(SignalError::file_help(
            path,
            None,
            "the array is not numeric",
            help,
        ));
    }
    let (rows, cols) = match a.shape() {
        [r, c] => (*r, *c),
        s => {
            return Err(SignalError::file_help(
                path,
                None,
                format!("array of shape {s:?} has no time axis"),
                help,
            ));
        }
    };
    let (series, n, row_major) = if rows <= 17 && cols > rows {
        (rows, cols, true)
    } else if cols <= 17 && rows > cols {
        (cols, rows, false)
    } else {
        return Err(SignalError::file_help(
            path,
            None,
            format!("cannot tell time from channels in shape ({rows}, {cols})"),
            help,
        ));
    };
    if series < 2 {
        return Err(SignalError::file_help(
            path,
            None,
            "only a time axis, no channel",
            help,
        ));
    }
    let series_of = |s: usize, scale: f64| -> Vec<f64> {
        let mut v = super::pool::vec(n);
        a.lane_into(if row_major { 0 } else { 1 }, s, scale, &mut v)
            .expect("a lane of a checked 2-D numeric array");
        v
    };
    let t: Vec<f64> = series_of(0, 1.0);
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SignalError::file_help(
            path,
            None,
            "the time row does not increase",
            help,
        ));
    }
    let unit = super::units::normalize(default_unit);
    let channels: Vec<Vec<f64>> = (1..series).map(|s| series_of(s, unit.factor)).collect();
    let k = channels.len();
    let rec = SensorRecord {
        n_pretrigger: ((-t[0] / dt).round().max(0.0) as usize).min(n),
        t_s: t,
        channels,
        channel_names: (1..=k).map(|i| format!("channel {i}")).collect(),
        units: vec![unit.unit; k],
        dt_s: dt,
        sensor_positions_m: vec![],
        start_unix_s: None,
        start_simulated_s: None,
        over_range: vec![0; k],
    };
    rec.validate().map_err(|m| SignalError::file(path, None, m))?;
    rec.check_time_axis()
        .map_err(|m| SignalError::file(path, None, m))?;
    Ok(rec)
}
