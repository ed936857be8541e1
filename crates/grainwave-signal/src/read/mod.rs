//! Readers: every supported file becomes a [`SensorRecord`].
//!
//! | extension | reader |
//! |---|---|
//! | `.csv`, `.txt` | [`picoscope_csv`]: PicoScope text exports and the CSV sensor-record variant |
//! | `.mat` | [`picoscope_mat`]: PicoScope MATLAB v4 exports |
//! | `.npz` | [`numpy`]: sensor records (and PicoScope-named arrays) |
//! | `.npy` | [`numpy`]: time + channels array |
//!
//! A format is one file; it is registered in [`Format`] and in the table [`FORMATS`]
//! (extensions, description), which the extension lookup and help texts read.
pub mod numpy;
pub mod picoscope_csv;
pub mod picoscope_mat;
pub mod pool;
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

/// One registered record format.
#[derive(Debug, Clone, Copy)]
pub struct FormatEntry {
    /// the format
    pub format: Format,
    /// file extensions (lower case, without the dot)
    pub extensions: &'static [&'static str],
    /// what it is, for help texts (empty: the extension says it)
    pub description: &'static str,
}

/// Every record format (extension → reader), in the order documented.
pub const FORMATS: [FormatEntry; 4] = [
    FormatEntry {
        format: Format::PicoscopeText,
        extensions: &["csv", "txt"],
        description: "PicoScope text",
    },
    FormatEntry {
        format: Format::PicoscopeMat,
        extensions: &["mat"],
        description: "PicoScope MATLAB v4",
    },
    FormatEntry {
        format: Format::Npz,
        extensions: &["npz"],
        description: "sensor record",
    },
    FormatEntry {
        format: Format::Npy,
        extensions: &["npy"],
        description: "",
    },
];

impl Format {
    /// Extensions recognised when scanning folders (from [`FORMATS`]).
    pub fn extensions() -> impl Iterator<Item = &'static str> {
        FORMATS.iter().flat_map(|e| e.extensions.iter().copied())
    }

    /// The extensions as `.csv/.txt/...` for help texts.
    pub fn extensions_text() -> String {
        Format::extensions()
            .map(|e| format!(".{e}"))
            .collect::<Vec<_>>()
            .join("/")
    }

    /// The formats with their descriptions for help texts: `.csv/.txt (PicoScope text), ...`.
    pub fn supported_text() -> String {
        FORMATS
            .iter()
            .map(|e| {
                let exts: Vec<String> = e.extensions.iter().map(|x| format!(".{x}")).collect();
                match e.description {
                    "" => exts.join("/"),
                    d => format!("{} ({d})", exts.join("/")),
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The format of `path`, from its extension (case-insensitive).
    pub fn of(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        FORMATS
            .iter()
            .find(|e| e.extensions.contains(&ext.as_str()))
            .map(|e| e.format)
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
            format!("supported: {}", Format::supported_text()),
        )
    })?;
    // the file's bytes in this thread's reused buffer (pool module docs)
    let mut rec = pool::with_file(path, |bytes| read_bytes(path, bytes, format, opts))
        .map_err(|e| grainwave_io::IoError::read(path, e))??;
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

#[cfg(test)]
mod registry_tests {
    use super::*;

    #[test]
    fn every_extension_maps_to_its_format_and_the_help_texts_list_them_all() {
        for e in &FORMATS {
            for x in e.extensions {
                assert_eq!(
                    Format::of(Path::new(&format!("a.{}", x.to_uppercase()))),
                    Some(e.format)
                );
            }
        }
        assert_eq!(Format::extensions_text(), ".csv/.txt/.mat/.npz/.npy");
        assert_eq!(
            Format::supported_text(),
            ".csv/.txt (PicoScope text), .mat (PicoScope MATLAB v4), .npz (sensor record), .npy"
        );
    }
}
