//! `results.csv` (one row per record, the columns the issue names) and `skipped.csv`:
//! written atomically, read back for `--watch` restarts and for attaching pressure later.
//!
//! Columns: `file, record_start, arrival_a_s, arrival_b_s, tof_s, distance_m,
//! speed_m_per_s, peak_a, peak_b, amplitude_m_per_s2, picker, phase, pressure, flags,
//! record_start_simulated_s, snr_a, snr_b` (the last three added at the end, so that the
//! others keep their places; files written before them are still read). Missing values are empty cells (never NaN); `record_start` is a date, ISO 8601 UTC
//! with microseconds, of real records only; records written by a simulation have none and
//! give the trigger's simulated time [s] in `record_start_simulated_s` instead; `flags` is
//! a `;`-separated list.
use crate::batch::Skipped;
use crate::error::{Result, SignalError};
use crate::tof::{Flag, RecordResult};
use std::path::Path;

/// The header of `results.csv`.
pub const COLUMNS: [&str; 17] = [
    "file",
    "record_start",
    "arrival_a_s",
    "arrival_b_s",
    "tof_s",
    "distance_m",
    "speed_m_per_s",
    "peak_a",
    "peak_b",
    "amplitude_m_per_s2",
    "picker",
    "phase",
    "pressure",
    "flags",
    "record_start_simulated_s",
    "snr_a",
    "snr_b",
];

/// Columns a `results.csv` written by an older grainwave may lack.
const OPTIONAL: [&str; 3] = ["record_start_simulated_s", "snr_a", "snr_b"];

/// A number as text: the workspace's one CSV number formatter,
/// [`grainwave_io::csv::format_f64`] (plain for 1e-4 ≤ |v| < 1e16, exponent form otherwise,
/// shortest round-trip digits; NaN is an empty cell).
pub fn num(v: f64) -> String {
    grainwave_io::csv::format_f64(v)
}

fn opt(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite()).map(num).unwrap_or_default()
}

/// The CSV cells of one result.
pub fn row(r: &RecordResult) -> Vec<String> {
    vec![
        r.file.clone(),
        r.record_start_unix_s
            .map(crate::time::format_iso)
            .unwrap_or_default(),
        opt(r.arrival_a_s),
        opt(r.arrival_b_s),
        opt(r.tof_s),
        num(r.distance_m),
        opt(r.speed_m_per_s),
        opt(r.peak_a),
        opt(r.peak_b),
        opt(r.amplitude_m_per_s2),
        r.picker.clone(),
        r.phase.clone().unwrap_or_default(),
        opt(r.pressure),
        r.flags.iter().map(|f| f.name()).collect::<Vec<_>>().join(";"),
        opt(r.record_start_simulated_s),
        opt(r.snr_a),
        opt(r.snr_b),
    ]
}

fn csv_err(path: &Path, e: csv::Error) -> SignalError {
    let line = e.position().map(|p| p.line() as usize);
    SignalError::file(path, line, e.to_string())
}

/// Writes `results.csv` atomically.
pub fn write(path: &Path, results: &[RecordResult]) -> Result<()> {
    grainwave_io::atomic::write_with(path, |w| {
        let mut c = csv::Writer::from_writer(w);
        c.write_record(COLUMNS).map_err(std::io::Error::other)?;
        for r in results {
            c.write_record(row(r)).map_err(std::io::Error::other)?;
        }
        c.flush()
    })?;
    Ok(())
}

/// Reads a `results.csv` written by [`write`] (extra columns are ignored).
pub fn read(path: &Path) -> Result<Vec<RecordResult>> {
    let mut rd = csv::ReaderBuilder::new()
        .flexible(false)
        .from_path(path)
        .map_err(|e| csv_err(path, e))?;
    let headers = rd.headers().map_err(|e| csv_err(path, e))?.clone();
    let col = |name: &str| -> Result<usize> {
        headers.iter().position(|h| h == name).ok_or_else(|| {
            SignalError::file_help(
                path,
                Some(1),
                format!("no column `{name}`"),
                format!("results.csv columns: {}", COLUMNS.join(", ")),
            )
        })
    };
    // the newer columns may be missing (results.csv written before they existed)
    let idx: Vec<Option<usize>> = COLUMNS
        .iter()
        .map(|c| match col(c) {
            Err(_) if OPTIONAL.contains(c) => Ok(None),
            r => r.map(Some),
        })
        .collect::<Result<_>>()?;
    let mut out = Vec::new();
    for rec in rd.records() {
        let rec = rec.map_err(|e| csv_err(path, e))?;
        let line = rec.position().map(|p| p.line() as usize);
        let get = |k: usize| idx[k].and_then(|i| rec.get(i)).unwrap_or("");
        let f = |k: usize| -> Result<Option<f64>> {
            let s = get(k);
            if s.is_empty() {
                return Ok(None);
            }
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .map(Some)
                .ok_or_else(|| {
                    SignalError::file(
                        path,
                        line,
                        format!("column `{}`: `{s}` is not a number", COLUMNS[k]),
                    )
                })
        };
        let start = match get(1) {
            "" => None,
            s => Some(crate::time::parse_iso(s).map_err(|m| SignalError::file(path, line, m))?),
        };
        let mut flags = Vec::new();
        for s in get(13).split(';').filter(|s| !s.is_empty()) {
            flags.push(
                Flag::parse(s).ok_or_else(|| SignalError::file(path, line, format!("unknown flag `{s}`")))?,
            );
        }
        out.push(RecordResult {
            file: get(0).to_string(),
            record_start_unix_s: start,
            record_start_simulated_s: f(14)?,
            arrival_a_s: f(2)?,
            arrival_b_s: f(3)?,
            tof_s: f(4)?,
            distance_m: f(5)?.unwrap_or(0.0),
            speed_m_per_s: f(6)?,
            peak_a: f(7)?,
            peak_b: f(8)?,
            amplitude_m_per_s2: f(9)?,
            picker: get(10).to_string(),
            phase: Some(get(11).to_string()).filter(|s| !s.is_empty()),
            pressure: f(12)?,
            flags,
            snr_a: f(15)?,
            snr_b: f(16)?,
            amplitude_unit: String::new(),
            notes: vec![],
        });
    }
    Ok(out)
}

/// Writes `skipped.csv` (`file, reason`) atomically.
pub fn write_skipped(path: &Path, skipped: &[Skipped]) -> Result<()> {
    grainwave_io::atomic::write_with(path, |w| {
        let mut c = csv::Writer::from_writer(w);
        c.write_record(["file", "reason"])
            .map_err(std::io::Error::other)?;
        for s in skipped {
            c.write_record([&s.file, &s.reason])
                .map_err(std::io::Error::other)?;
        }
        c.flush()
    })?;
    Ok(())
}

/// Reads `skipped.csv`.
pub fn read_skipped(path: &Path) -> Result<Vec<Skipped>> {
    let mut rd = csv::Reader::from_path(path).map_err(|e| csv_err(path, e))?;
    let mut out = Vec::new();
    for rec in rd.records() {
        let rec = rec.map_err(|e| csv_err(path, e))?;
        out.push(Skipped {
            file: rec.get(0).unwrap_or("").to_string(),
            reason: rec.get(1).unwrap_or("").to_string(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roundtrip() {
        let r = RecordResult {
            file: "data/wave, 1.csv".into(),
            record_start_unix_s: Some(1772359200.25),
            record_start_simulated_s: None,
            arrival_a_s: Some(1.5e-5),
            arrival_b_s: Some(2.5e-4),
            tof_s: Some(2.35e-4),
            distance_m: 0.05,
            speed_m_per_s: Some(212.76595744680853),
            peak_a: Some(120.0),
            peak_b: None,
            amplitude_m_per_s2: None,
            picker: "fraction".into(),
            phase: Some("0g".into()),
            pressure: Some(1.25),
            flags: vec![Flag::SaturatedA, Flag::NoArrivalB],
            snr_a: Some(41.25),
            snr_b: None,
            amplitude_unit: String::new(),
            notes: vec![],
        };
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("results.csv");
        write(&p, std::slice::from_ref(&r)).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.starts_with("file,record_start,arrival_a_s,arrival_b_s,tof_s,distance_m,speed_m_per_s,peak_a,peak_b,amplitude_m_per_s2,picker,phase,pressure,flags,record_start_simulated_s,snr_a,snr_b\n"));
        assert!(text.contains(",41.25,\n"), "{text}");
        assert!(text.contains("2026-03-01T10:00:00.250000Z"));
        assert!(!text.to_lowercase().contains("nan"));
        assert_eq!(read(&p).unwrap(), vec![r.clone()]);
        // a simulated record: no date, the simulated time in its own column
        let sim = RecordResult {
            record_start_unix_s: None,
            record_start_simulated_s: Some(7e-6),
            ..r
        };
        write(&p, std::slice::from_ref(&sim)).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(
            text.contains("\"data/wave, 1.csv\",,")
                && text.contains(",7e-6,41.25,\n")
                && !text.contains("1970"),
            "{text}"
        );
        assert_eq!(read(&p).unwrap(), vec![sim]);
    }
}
