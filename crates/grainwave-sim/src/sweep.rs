//! Sweeps: a grid of scenario variants (`--set KEY=V1,V2,...`, several keys form a
//! Cartesian grid), run in parallel over cores. A failed variant is a row with its error.
use crate::RunError;
use crate::chain::{self, Options};
use crate::scenario;
use grainwave_io::atomic;
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;

pub mod cluster;
mod outputs;

/// One swept key and its values (TOML value texts).
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// dotted key
    pub key: String,
    /// values as TOML text
    pub values: Vec<String>,
}

/// Splits on commas outside brackets, braces and quotes.
pub fn split_top_level(s: &str) -> Vec<String> {
    let (mut out, mut cur, mut depth, mut quote) = (Vec::new(), String::new(), 0i32, None::<char>);
    for ch in s.chars() {
        match (quote, ch) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(ch),
            (None, '[' | '{') => depth += 1,
            (None, ']' | '}') => depth -= 1,
            (None, ',') if depth == 0 => {
                out.push(std::mem::take(&mut cur).trim().to_string());
                continue;
            }
            _ => {}
        }
        cur.push(ch);
    }
    out.push(cur.trim().to_string());
    out
}

/// Parses `KEY=V1,V2,...`, `KEY=lin:A:B:N` or `KEY=log:A:B:N`.
pub fn parse_axis(raw: &str) -> Result<Axis, String> {
    let (key, rest) = raw
        .split_once('=')
        .ok_or_else(|| format!("--set {raw}: expected KEY=V1,V2,... or KEY=lin:A:B:N"))?;
    let key = key.trim().to_string();
    let rest = rest.trim();
    let range = |kind: &str, spec: &str| -> Result<Vec<String>, String> {
        let p: Vec<&str> = spec.split(':').collect();
        let bad = || format!("--set {raw}: {kind}:A:B:N needs numbers A, B and a count N ≥ 2");
        if p.len() != 3 {
            return Err(bad());
        }
        let (a, b): (f64, f64) = (p[0].parse().map_err(|_| bad())?, p[1].parse().map_err(|_| bad())?);
        let n: usize = p[2].parse().map_err(|_| bad())?;
        if n < 2 || !a.is_finite() || !b.is_finite() {
            return Err(bad());
        }
        if kind == "log" && (a <= 0.0 || b <= 0.0) {
            return Err(format!("--set {raw}: log ranges need A, B > 0"));
        }
        Ok((0..n)
            .map(|i| {
                let t = i as f64 / (n - 1) as f64;
                let v = if kind == "log" {
                    a * (b / a).powf(t)
                } else {
                    a + (b - a) * t
                };
                // 12 significant digits: 1e-4, not 1.0000000000000005e-4
                let v: f64 = format!("{v:.11e}").parse().unwrap_or(v);
                format!("{v:e}")
            })
            .collect())
    };
    let values = if let Some(spec) = rest.strip_prefix("lin:") {
        range("lin", spec)?
    } else if let Some(spec) = rest.strip_prefix("log:") {
        range("log", spec)?
    } else {
        split_top_level(rest)
    };
    if values.iter().any(|v| v.is_empty()) {
        return Err(format!("--set {raw}: an empty value"));
    }
    Ok(Axis { key, values })
}

/// The Cartesian grid of `KEY=VALUE` sets.
pub fn grid(axes: &[Axis]) -> Vec<Vec<String>> {
    let mut out = vec![Vec::new()];
    for a in axes {
        out = out
            .into_iter()
            .flat_map(|prefix| {
                a.values
                    .iter()
                    .map(move |v| [prefix.clone(), vec![format!("{}={v}", a.key)]].concat())
            })
            .collect();
    }
    out
}

/// One variant's result.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// variant number
    pub index: usize,
    /// the `KEY=VALUE` of each swept key
    pub sets: Vec<String>,
    /// "ok"; "incomplete" when it ran but its summary says so (the wave was not
    /// measured: `error` holds the summary's `wave.note`); "failed" when it did not run
    pub status: &'static str,
    /// the error, if it failed
    pub error: Option<String>,
    /// the summary (as in its `summary.json`), if it ran
    #[serde(skip)]
    pub summary: Option<serde_json::Value>,
    /// arrival time of each bead [s], if it ran
    #[serde(skip)]
    pub arrivals: Vec<Option<f64>>,
}

impl Row {
    /// The number at a dotted summary path (`wave.speed_m_per_s`), if the variant ran and
    /// has it.
    pub fn number(&self, path: &str) -> Option<f64> {
        self.value(path)?.as_f64()
    }

    /// The text at a dotted summary path.
    pub fn text(&self, path: &str) -> Option<String> {
        self.value(path)?.as_str().map(str::to_string)
    }

    fn value(&self, path: &str) -> Option<&serde_json::Value> {
        path.split('.').try_fold(self.summary.as_ref()?, |v, k| v.get(k))
    }
}

/// The file of each bead's arrival time in a chain variant's folder (`index,arrival_s`;
/// empty where the wave did not arrive), read back by `sweep collect` for `sweep_arrivals`.
pub const ARRIVALS_FILE: &str = "arrivals.csv";

/// Runs one variant; writes its folder into `dir` when given; returns its summary and, for
/// a chain, each bead's arrival time.
pub(crate) fn run_variant(
    loaded: &scenario::Loaded,
    opts: &Options,
    dir: Option<&Path>,
) -> Result<(serde_json::Value, Vec<Option<f64>>), RunError> {
    let json = |s: &dyn erased::Json| s.to_value();
    if let Some(d) = dir {
        std::fs::create_dir_all(d).map_err(|e| grainwave_io::IoError::write(d, e))?;
    }
    match crate::run::Plan::new(loaded, opts)? {
        crate::run::Plan::Packing2(plan) => {
            let (_, summary) = crate::packing::experiment::run(loaded, &plan, dir, &mut |_, _| true)?;
            Ok((json(&summary), Vec::new()))
        }
        crate::run::Plan::Packing3(plan) => {
            let (_, summary) = crate::packing::experiment::run(loaded, &plan, dir, &mut |_, _| true)?;
            Ok((json(&summary), Vec::new()))
        }
        crate::run::Plan::Chain(plan) => {
            let outcome = chain::simulate(&plan, &mut |_, _| true)?;
            let summary = chain::summary::build(&outcome);
            if let Some(d) = dir {
                grainwave_io::json::write_pretty(&d.join("summary.json"), &summary)?;
                atomic::write(
                    &d.join("scenario.resolved.toml"),
                    chain::outputs::resolved_scenario(&outcome).as_bytes(),
                )?;
                let mut csv = String::from("index,arrival_s\n");
                for (i, a) in outcome.arrivals.arrival_s.iter().enumerate() {
                    // shortest round-trip digits: collected sweeps plot the same numbers
                    csv.push_str(&format!(
                        "{i},{}\n",
                        a.map(chain::outputs::num).unwrap_or_default()
                    ));
                }
                atomic::write(&d.join(ARRIVALS_FILE), csv.as_bytes())?;
            }
            Ok((json(&summary), outcome.arrivals.arrival_s.clone()))
        }
    }
}

mod erased {
    /// A serialisable summary turned into JSON.
    pub trait Json {
        fn to_value(&self) -> serde_json::Value;
    }
    impl<T: serde::Serialize> Json for T {
        fn to_value(&self) -> serde_json::Value {
            serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
        }
    }
}

/// Runs every variant of `scenario_path` with `base_sets` plus the grid; variant folders
/// go under `runs_dir` when given (chains: summary and resolved scenario; packings: every
/// output of `grainwave run`, sensor records included).
pub fn run(
    scenario_path: &Path,
    base_sets: &[String],
    axes: &[Axis],
    opts: &Options,
    runs_dir: Option<&Path>,
    done: &(dyn Fn() + Sync),
) -> Vec<Row> {
    let variants = grid(axes);
    // variants in parallel, each on one thread (a single variant may use the pool's threads)
    let alone = variants.len() <= 1;
    variants
        .into_par_iter()
        .enumerate()
        .map(|(index, sets)| {
            let all: Vec<String> = base_sets.iter().cloned().chain(sets.iter().cloned()).collect();
            let one = || {
                scenario::load(scenario_path, &all)
                    .map_err(RunError::from)
                    .and_then(|loaded| {
                        let d = runs_dir.map(|dir| dir.join(format!("{index:04}")));
                        run_variant(&loaded, opts, d.as_deref())
                    })
            };
            let result = if alone {
                one()
            } else {
                grainwave_dem::team::one_thread(one)
            };
            done();
            match result {
                Ok((s, arrivals)) => {
                    let (status, error) = status_of(&s);
                    Row {
                        index,
                        sets,
                        status,
                        error,
                        summary: Some(s),
                        arrivals,
                    }
                }
                Err(e) => Row {
                    index,
                    sets,
                    status: "failed",
                    error: Some(format!("{e}")),
                    summary: None,
                    arrivals: Vec::new(),
                },
            }
        })
        .collect()
}

/// The status of a variant that ran, from its summary: "ok", or "incomplete" with the
/// reason (`wave.note`) when the summary's `status` is "incomplete".
pub fn status_of(summary: &serde_json::Value) -> (&'static str, Option<String>) {
    match summary.get("status").and_then(|s| s.as_str()) {
        Some("incomplete") => {
            let why = summary
                .pointer("/wave/note")
                .and_then(|n| n.as_str())
                .unwrap_or("the wave was not measured");
            ("incomplete", Some(why.to_string()))
        }
        _ => ("ok", None),
    }
}

pub use outputs::{PowerLaw, Scale, SpeedPlot, write};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_split_on_top_level_commas_and_ranges_expand() {
        assert_eq!(split_top_level("[20,80],[10,50]"), vec!["[20,80]", "[10,50]"]);
        assert_eq!(
            split_top_level("0.1, 0.2 ,\"a,b\""),
            vec!["0.1", "0.2", "\"a,b\""]
        );
        let a = parse_axis("striker.velocity=log:0.01:1:3").unwrap();
        let v: Vec<f64> = a.values.iter().map(|s| s.parse().unwrap()).collect();
        assert!((v[0] - 0.01).abs() < 1e-15 && (v[1] - 0.1).abs() < 1e-14 && (v[2] - 1.0).abs() < 1e-14);
        assert_eq!(parse_axis("chain.gap=lin:0:1e-3:3").unwrap().values.len(), 3);
        assert!(parse_axis("x=lin:0:1").is_err());
        assert!(parse_axis("x=log:0:1:3").is_err());
        let g = grid(&[parse_axis("a=1,2").unwrap(), parse_axis("b=x,y,z").unwrap()]);
        assert_eq!(g.len(), 6);
        assert_eq!(g[4], vec!["a=2", "b=y"]);
    }
}
