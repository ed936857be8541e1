//! Readers: every supported file becomes a [`SensorRecord`].
//!
//! | extension | reader |
//! |---|---|
//! | `.csv`, `.txt` | [`picoscope_csv`]: PicoScope text exports and the CSV sensor-record variant |
//! | `.mat` | [`picoscope_mat`]: PicoScope MATLAB v4 exports |
//! | `.npz` | [`numpy`]: sensor records (and PicoScope-named arrays) |
//! | `.npy` | [`numpy`]: time + channels array |
//!
//! A format is one file; it is registered in [`Format`] (extension → reader).
pub mod numpy;
pub mod picoscope_csv;
pub mod picoscope_mat;
pub mod text;
pub mod units;

use crate::error::{Result, SignalError};
use crate::record::SensorRecord;
use std::path::Path;

/// The record formats, by file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// PicoScope CSV / tab-delimited text (also the CSV sensor-record variant)
    PicoscopeText,
    /// PicoScope MATLAB v4
    PicoscopeMat,
    /// NumPy archive
    Npz,
    /// NumPy array
    Npy,
}

impl Format {
    /// Extensions recognised when scanning folders.
    pub const EXTENSIONS: [&'static str; 5] = ["csv", "txt", "mat", "npz", "npy"];

    /// The format of `path`, from its extension (case-insensitive).
    pub fn of(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "csv" | "txt" => Format::PicoscopeText,
            "mat" => Format::PicoscopeMat,
            "npz" => Format::Npz,
            "npy" => Format::Npy,
            _ => return None,
        })
    }
}

/// Options for reading.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadOptions {
    /// unit given to channels whose file carries none (`.mat`, `.npy`), e.g. `V` or `mV`
    pub default_unit: String,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            default_unit: "V".into(),
        }
    }
}

/// Reads a record. When the file carries no start time (neither an absolute one nor a
/// simulated one), `start_unix_s` is the file's modification time.
pub fn read_record(path: &Path, opts: &ReadOptions) -> Result<SensorRecord> {
    let format = Format::of(path).ok_or_else(|| {
        SignalError::file_help(
            path,
            None,
            "unknown record format",
            "supported: .csv/.txt (PicoScope text), .mat (PicoScope MATLAB v4), .npz (sensor record), .npy",
        )
    })?;
    let bytes = std::fs::read(path).map_err(|e| grainwave_io::IoError::read(path, e))?;
    let mut rec = read_bytes(path, &bytes, format, opts)?;
    if rec.start_unix_s.is_none() && rec.start_simulated_s.is_none() {
        rec.start_unix_s = modified_unix_s(path);
    }
    Ok(rec)
}

/// Parses already-loaded bytes of `path` in `format`.
pub fn read_bytes(path: &Path, bytes: &[u8], format: Format, opts: &ReadOptions) -> Result<SensorRecord> {
    match format {
        Format::PicoscopeText => picoscope_csv::read(path, bytes, &opts.default_unit),
        Format::PicoscopeMat => picoscope_mat::read(path, bytes, &opts.default_unit),
        Format::Npz => numpy::read_npz(path, bytes, &opts.default_unit),
        Format::Npy => numpy::read_npy(path, bytes, &opts.default_unit),
    }
}

/// A file's modification time in seconds since 1970, if available.
pub fn modified_unix_s(path: &Path) -> Option<f64> {
    std::fs::metadata(path)
        .ok()?
        .modified()
        .ok()?
        .duration_since(std::time::UNIX_EPOCH)
        .ok()
        .map(|d| d.as_secs_f64())
}
