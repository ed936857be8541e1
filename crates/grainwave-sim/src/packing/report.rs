//! The summary's `prepare` object: what `grainwave prepare` reports (seed, generated
//! particles, each step's report, statistics of the state), for a run that prepares its
//! packing (`[prepare]`) or starts from a state file that `grainwave prepare` wrote with its
//! report folder beside it.
use crate::RunError;
use crate::scenario::{Loaded, prepare};
use grainwave_dem::SystemBuilder;
use grainwave_dem::prepare::stats;
use serde_json::{Value, json};
use std::path::Path;

/// The report of a `[prepare]` section: its seed and steps, and the statistics (packing
/// fraction, coordination with and without rattlers, pressure, stress, distributions) of the
/// state the run starts from.
pub fn prepared<const D: usize>(
    loaded: &Loaded,
    builder: &SystemBuilder<D>,
    report: Option<&prepare::PrepareReport>,
    generated: Option<&str>,
    source: &str,
    wall_time_s: f64,
) -> Result<Value, RunError> {
    let sys = builder.clone().build()?;
    let st = stats::stats(&sys);
    Ok(json!({
        "origin": "[prepare]",
        "seed": prepare::seed(loaded),
        "generated": report.and_then(|r| r.generated.clone()).or(generated.map(String::from)),
        "source": source,
        "steps": report.map(|r| json!(r.steps)).unwrap_or_else(|| json!([])),
        "stats": st,
        "threads": rayon::current_num_threads(),
        "wall_time_s": wall_time_s,
    }))
}

/// The report `grainwave prepare` wrote beside the `[particles] file` (its default report
/// folder: the state file's path without the extension), when that `summary.json` lists the
/// file among its states and is not older than it.
pub fn from_state_file(loaded: &Loaded) -> Option<Value> {
    let file = loaded.scenario.particles.as_ref()?.file.as_ref()?;
    let state = loaded.base_dir().join(file);
    let summary = state.with_extension("").join("summary.json");
    let v: Value = serde_json::from_slice(&std::fs::read(&summary).ok()?).ok()?;
    if v.get("kind")?.as_str()? != "prepare" {
        return None;
    }
    let name = state.file_name()?;
    let listed = v.get("states")?.as_array()?.iter().any(|s| {
        s.get("path")
            .and_then(|p| p.as_str())
            .and_then(|p| Path::new(p).file_name().map(|n| n == name))
            .unwrap_or(false)
    });
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let fresh = match (modified(&state), modified(&summary)) {
        (Some(s), Some(r)) => r >= s,
        _ => false,
    };
    if !(listed && fresh) {
        return None;
    }
    Some(json!({
        "origin": "report",
        "report": summary.display().to_string(),
        "scenario": v.get("scenario"),
        "seed": v.get("seed"),
        "source": v.get("source"),
        "steps": v.get("steps"),
        "stats": v.get("stats"),
        "threads": v.get("threads"),
        "wall_time_s": v.get("wall_time_s"),
    }))
}
