//! Many records: expanding inputs (files, folders, globs), every N-th, parallel analysis
//! that carries on past bad files, selection by time and phase, fits and bins.
use crate::config::TofConfig;
use crate::error::{Result, SignalError};
use crate::fit::{self, FitInput, FitResult, binning};
use crate::read::Format;
use crate::tof::{self, RecordResult};
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Expands files, folders (their record files, not recursive) and glob patterns into a
/// sorted, de-duplicated list of record files. Unmatched patterns and missing paths are
/// errors; files with unknown extensions given explicitly are kept (the reader reports them).
pub fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for inp in inputs {
        let s = inp.to_string_lossy();
        if inp.is_dir() {
            let rd = std::fs::read_dir(inp).map_err(|e| grainwave_io::IoError::read(inp, e))?;
            let mut files: Vec<PathBuf> = rd
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && Format::of(p).is_some() && !is_hidden(p))
                .collect();
            files.sort_by(|a, b| natural_cmp(&a.to_string_lossy(), &b.to_string_lossy()));
            out.extend(files);
        } else if inp.exists() {
            out.push(inp.clone());
        } else if s.contains(['*', '?', '[']) {
            let paths = glob::glob(&s).map_err(|e| {
                SignalError::invalid(format!("bad pattern `{s}`: {e}"), Some("e.g. 'data/wave_*.csv'"))
            })?;
            let mut files: Vec<PathBuf> = paths.filter_map(|p| p.ok()).filter(|p| p.is_file()).collect();
            if files.is_empty() {
                return Err(SignalError::invalid(format!("no file matches `{s}`"), None));
            }
            files.sort_by(|a, b| natural_cmp(&a.to_string_lossy(), &b.to_string_lossy()));
            out.extend(files);
        } else {
            return Err(SignalError::file(inp, None, "no such file or folder"));
        }
    }
    let mut seen = std::collections::HashSet::new();
    out.retain(|p| seen.insert(p.clone()));
    Ok(out)
}

/// Names starting with `.` (temporaries being written) are ignored in folders.
pub fn is_hidden(p: &Path) -> bool {
    p.file_name()
        .map(|n| n.to_string_lossy().starts_with('.'))
        .unwrap_or(false)
}

/// Compares strings with digit runs by value (`wave_9` before `wave_10`).
pub fn natural_cmp(a: &str, b: &str) -> std::cmp::Ordering {
    let (mut x, mut y) = (a.chars().peekable(), b.chars().peekable());
    loop {
        match (x.peek().copied(), y.peek().copied()) {
            (None, None) => return std::cmp::Ordering::Equal,
            (None, _) => return std::cmp::Ordering::Less,
            (_, None) => return std::cmp::Ordering::Greater,
            (Some(c), Some(d)) if c.is_ascii_digit() && d.is_ascii_digit() => {
                let mut na = String::new();
                while let Some(c) = x.peek().copied().filter(char::is_ascii_digit) {
                    na.push(c);
                    x.next();
                }
                let mut nb = String::new();
                while let Some(d) = y.peek().copied().filter(char::is_ascii_digit) {
                    nb.push(d);
                    y.next();
                }
                let (ta, tb) = (na.trim_start_matches('0'), nb.trim_start_matches('0'));
                let o = ta
                    .len()
                    .cmp(&tb.len())
                    .then(ta.cmp(tb))
                    .then(na.len().cmp(&nb.len()));
                if o != std::cmp::Ordering::Equal {
                    return o;
                }
            }
            (Some(c), Some(d)) => {
                if c != d {
                    return c.cmp(&d);
                }
                x.next();
                y.next();
            }
        }
    }
}

/// A file that could not be analysed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Skipped {
    /// the file
    pub file: String,
    /// why (names the file and line where known)
    pub reason: String,
}

/// Outcome of analysing many files.
#[derive(Debug, Clone, Default)]
pub struct Batch {
    /// one result per analysed record, in input order
    pub results: Vec<RecordResult>,
    /// files that failed, in input order
    pub skipped: Vec<Skipped>,
}

/// Every `every`-th file (the first, the (N+1)-th, ...).
pub fn every_nth(files: Vec<PathBuf>, every: usize) -> Vec<PathBuf> {
    files
        .into_iter()
        .enumerate()
        .filter(|(i, _)| i % every.max(1) == 0)
        .map(|(_, p)| p)
        .collect()
}

/// Analyses `files` in parallel (on the current rayon pool), keeping the input order.
/// `progress` is called once per file from worker threads.
pub fn analyze_files(files: &[PathBuf], cfg: &TofConfig, progress: &(dyn Fn() + Sync)) -> Batch {
    let outcomes: Vec<std::result::Result<RecordResult, Skipped>> = files
        .par_iter()
        .map(|p| {
            let r = tof::analyze_file(p, cfg).map_err(|e| Skipped {
                file: p.display().to_string(),
                reason: e.to_string(),
            });
            progress();
            r
        })
        .collect();
    let mut b = Batch::default();
    for o in outcomes {
        match o {
            Ok(r) => b.results.push(r),
            Err(s) => b.skipped.push(s),
        }
    }
    b
}

/// Keeps the results inside `[select]` time ranges and phases.
pub fn select(results: Vec<RecordResult>, cfg: &TofConfig) -> Vec<RecordResult> {
    let ranges: Vec<(f64, f64)> = cfg
        .select
        .time_ranges
        .iter()
        .filter_map(|r| Some((r[0].unix_s().ok()?, r[1].unix_s().ok()?)))
        .collect();
    results
        .into_iter()
        .filter(|r| {
            ranges.is_empty()
                || r.record_start_unix_s
                    .or(r.record_start_simulated_s)
                    .is_some_and(|t| ranges.iter().any(|(a, b)| t >= *a && t <= *b))
        })
        .filter(|r| {
            cfg.select.phases.is_empty()
                || r.phase
                    .as_ref()
                    .is_some_and(|p| cfg.select.phases.iter().any(|q| q == p))
        })
        .collect()
}

/// Fits and bins of a result set.
#[derive(Debug, Clone, Serialize)]
pub struct FitSummary {
    /// unit of the amplitudes
    pub amplitude_unit: String,
    /// points that entered the fits and bins
    pub n_points: usize,
    /// successful fits
    pub fits: Vec<FitResult>,
    /// fits that could not be made, with the reason
    pub failed: Vec<(String, String)>,
    /// amplitude bins
    pub bins: Vec<binning::Bin>,
}

/// Fits the configured models to the usable (amplitude, speed) points of `results`.
pub fn fit_results(results: &[RecordResult], cfg: &TofConfig) -> FitSummary {
    let unit = results
        .iter()
        .find(|r| r.amplitude_m_per_s2.is_some())
        .map(|r| r.amplitude_unit.clone())
        .unwrap_or_else(|| "m/s^2".into());
    let pts: Vec<(usize, f64, f64)> = results
        .iter()
        .enumerate()
        .filter(|(_, r)| r.usable(&cfg.fit.exclude_flags))
        .filter_map(|(i, r)| r.point().map(|(a, v)| (i, a, v)))
        .collect();
    let mut fits = Vec::new();
    let mut failed = Vec::new();
    for kind in &cfg.fit.models {
        let range: Box<dyn Fn(f64) -> bool> = match kind {
            fit::FitKind::Constant => {
                let m = cfg.fit.linear_max_amplitude;
                Box::new(move |a| m.is_none_or(|m| a <= m))
            }
            fit::FitKind::PowerLaw | fit::FitKind::PowerLawFixed => {
                let m = cfg.fit.power_law_min_amplitude;
                Box::new(move |a| m.is_none_or(|m| a >= m))
            }
            fit::FitKind::Crossover => Box::new(|_| true),
        };
        let sel: Vec<&(usize, f64, f64)> = pts.iter().filter(|p| range(p.1)).collect();
        let a: Vec<f64> = sel.iter().map(|p| p.1).collect();
        let v: Vec<f64> = sel.iter().map(|p| p.2).collect();
        let idx: Vec<usize> = sel.iter().map(|p| p.0).collect();
        let inp = FitInput {
            a: &a,
            v: &v,
            index: &idx,
            amplitude_unit: unit.clone(),
            confidence: cfg.fit.confidence,
        };
        let name = serde_json::to_value(kind)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        match fit::run(*kind, &inp, cfg.fit.fixed_exponent) {
            Ok(f) if f.params.iter().all(|p| p.value.is_finite()) => fits.push(f),
            Ok(_) => failed.push((name, "the fit produced non-finite parameters".into())),
            Err(e) => failed.push((name, e)),
        }
    }
    let a: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let v: Vec<f64> = pts.iter().map(|p| p.2).collect();
    FitSummary {
        amplitude_unit: unit,
        n_points: pts.len(),
        fits,
        failed,
        bins: binning::bin(&a, &v, cfg.fit.bins, &cfg.fit.bin_edges),
    }
}
