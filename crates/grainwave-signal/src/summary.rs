//! `summary.json` of `grainwave tof` and the folder it sits in: the counts, the speed
//! statistics, the fits, the skipped files, the pressure context and the configuration of
//! one analysed set, and the writer of `results.csv`, `skipped.csv` and `summary.json`.
//!
//! The CLI (`grainwave tof`, batch and `--watch`) and the Python bindings
//! (`grainwave.signal.tof_batch`) build the summary here, so both give the same numbers.
//! The layout is documented in `docs/tof.md` ("Outputs").
use crate::batch::{self, FitSummary, Skipped};
use crate::config::TofConfig;
use crate::error::Result;
use crate::pressure::Context;
use crate::results;
use crate::tof::RecordResult;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// How many files and records a summary counts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Counts {
    /// record files found (before every N-th)
    pub files: usize,
    /// records analysed (before the selection)
    pub analysed: usize,
    /// files that could not be analysed
    pub skipped: usize,
    /// records kept by `[select]`
    pub selected: usize,
    /// selected records without an excluding flag, with amplitude and speed
    pub usable_for_fits: usize,
    /// number of selected records carrying each flag
    pub flagged: BTreeMap<String, usize>,
}

/// Statistics of the usable speeds [m/s].
///
/// Mean x̄ = Σxᵢ/n; standard deviation with Bessel's correction,
/// s = √(Σ(xᵢ − x̄)²/(n − 1)) (0 for n = 1); median of the sorted speeds (mean of the two
/// middle ones for even n).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedStats {
    /// number of speeds
    pub n: usize,
    /// mean [m/s]
    pub mean_m_per_s: f64,
    /// median [m/s]
    pub median_m_per_s: f64,
    /// sample standard deviation [m/s]
    pub std_m_per_s: f64,
    /// smallest [m/s]
    pub min_m_per_s: f64,
    /// largest [m/s]
    pub max_m_per_s: f64,
}

/// The run around a result set: what the summary says besides the results themselves.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    /// `batch` or `watch`
    pub mode: &'static str,
    /// the inputs as given (files, folders, globs; the watched folder)
    pub inputs: Vec<String>,
    /// the configuration file read, if any
    pub config_file: Option<String>,
    /// record files found (before every N-th)
    pub files: usize,
    /// records analysed (before the selection)
    pub analysed: usize,
}

/// `summary.json` of `grainwave tof` (keys in this order).
#[derive(Debug, Clone, Serialize)]
pub struct Summary<'a> {
    /// always `tof`
    pub command: &'static str,
    /// `batch` or `watch`
    pub mode: &'static str,
    /// the inputs as given
    pub inputs: Vec<String>,
    /// the configuration file read, if any
    pub config_file: Option<String>,
    /// counts of files, records and flags
    pub counts: Counts,
    /// unit of the amplitudes (that of the fits)
    pub amplitude_unit: String,
    /// statistics of the usable speeds; `None` without any
    pub speed: Option<SpeedStats>,
    /// fits and bins
    pub fits: &'a FitSummary,
    /// the files that could not be analysed
    pub skipped: &'a [Skipped],
    /// the pressure context (channels, unit, phases), if a log or phase table was given
    pub pressure: Option<serde_json::Value>,
    /// the configuration used
    pub config: &'a TofConfig,
    /// wall time of the run [s]
    pub elapsed_s: f64,
    /// who made it, when, from which build
    pub provenance: grainwave_io::provenance::Provenance,
}

/// [`SpeedStats`] of the results usable for fits (no flag in `exclude`); `None` when no
/// usable result has a speed.
pub fn speed_stats(results: &[RecordResult], exclude: &[String]) -> Option<SpeedStats> {
    let mut v: Vec<f64> = results
        .iter()
        .filter(|r| r.usable(exclude))
        .filter_map(|r| r.speed_m_per_s)
        .collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    let mean = v.iter().sum::<f64>() / n as f64;
    let var = if n > 1 {
        v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    Some(SpeedStats {
        n,
        mean_m_per_s: mean,
        median_m_per_s: if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        },
        std_m_per_s: var.sqrt(),
        min_m_per_s: v[0],
        max_m_per_s: v[n - 1],
    })
}

/// The `pressure` entry of the summary: calibrated channels, their unit, the attached
/// channel, where the phases came from and the phases.
pub fn pressure_json(ctx: Option<&Context>) -> Option<serde_json::Value> {
    let c = ctx?;
    Some(serde_json::json!({
        "channels": c.calibrated.names,
        "unit": c.calibrated.unit,
        "attached_channel": c.calibrated.names.get(c.attach_channel),
        "phase_source": c.phase_source,
        "phases": c.phases,
    }))
}

/// Number of results carrying each flag.
pub fn flag_counts(results: &[RecordResult]) -> BTreeMap<String, usize> {
    let mut flagged = BTreeMap::new();
    for r in results {
        for f in &r.flags {
            *flagged.entry(f.name().to_string()).or_insert(0) += 1;
        }
    }
    flagged
}

/// The summary of `results` (selected), `skipped` and their `fits` (from
/// [`batch::fit_results`]) under `cfg`, with the pressure context `ctx`; `elapsed_s` is
/// the run's wall time.
pub fn build<'a>(
    results: &[RecordResult],
    skipped: &'a [Skipped],
    fits: &'a FitSummary,
    cfg: &'a TofConfig,
    ctx: Option<&Context>,
    info: &RunInfo,
    elapsed_s: f64,
) -> Summary<'a> {
    Summary {
        command: "tof",
        mode: info.mode,
        inputs: info.inputs.clone(),
        config_file: info.config_file.clone(),
        counts: Counts {
            files: info.files,
            analysed: info.analysed,
            skipped: skipped.len(),
            selected: results.len(),
            usable_for_fits: fits.n_points,
            flagged: flag_counts(results),
        },
        amplitude_unit: fits.amplitude_unit.clone(),
        speed: speed_stats(results, &cfg.fit.exclude_flags),
        fits,
        skipped,
        pressure: pressure_json(ctx),
        config: cfg,
        elapsed_s,
        provenance: grainwave_io::provenance::Provenance::current(),
    }
}

/// Writes `results.csv` and `skipped.csv` into `dir`, each atomically: the one writer of
/// both files (batch runs and every pass of `--watch`).
pub fn write_tables(dir: &Path, results: &[RecordResult], skipped: &[Skipped]) -> Result<()> {
    results::write(&dir.join("results.csv"), results)?;
    results::write_skipped(&dir.join("skipped.csv"), skipped)
}

/// Fits `results` and writes `summary.json` into `dir` (atomically); returns the fits.
/// `started` is when the run began (for `elapsed_s`).
pub fn write_summary(
    dir: &Path,
    results: &[RecordResult],
    skipped: &[Skipped],
    cfg: &TofConfig,
    ctx: Option<&Context>,
    info: &RunInfo,
    started: std::time::Instant,
) -> Result<FitSummary> {
    let fits = batch::fit_results(results, cfg);
    let summary = build(
        results,
        skipped,
        &fits,
        cfg,
        ctx,
        info,
        started.elapsed().as_secs_f64(),
    );
    grainwave_io::json::write_pretty(&dir.join("summary.json"), &summary)?;
    Ok(fits)
}

/// Writes `results.csv`, `skipped.csv` and `summary.json` of a result set into `dir` (the
/// tables of a `grainwave tof` folder, without the plots); returns the fits.
pub fn write_folder(
    dir: &Path,
    results: &[RecordResult],
    skipped: &[Skipped],
    cfg: &TofConfig,
    ctx: Option<&Context>,
    info: &RunInfo,
    started: std::time::Instant,
) -> Result<FitSummary> {
    write_tables(dir, results, skipped)?;
    write_summary(dir, results, skipped, cfg, ctx, info, started)
}
