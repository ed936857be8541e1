//! Sweeps: a grid of scenario variants (`--set KEY=V1,V2,...`, several keys form a
//! Cartesian grid), run in parallel over cores. A failed variant is a row with its error.
use crate::RunError;
use crate::chain::{self, Options};
use crate::scenario;
use grainwave_dem::measure::fit;
use grainwave_io::atomic;
use grainwave_io::plot::{Color, Figure, Marker};
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};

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

/// Runs one variant; writes its folder into `dir` when given; returns its summary and, for
/// a chain, each bead's arrival time.
fn run_variant(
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

/// The value of a swept key in a row, as a number if it is one.
fn axis_value(row: &Row, key: &str) -> Option<f64> {
    let v = row.sets.iter().find_map(|s| s.strip_prefix(&format!("{key}=")))?;
    v.trim().parse::<f64>().ok()
}

/// Plot scale of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// log–log with a fitted power law
    Log,
    /// linear axes
    Linear,
}

/// How `sweep_speed` is drawn.
#[derive(Debug, Clone)]
pub struct SpeedPlot {
    /// log–log with a fitted power law, or linear
    pub scale: Scale,
    /// a numeric summary key (`excitation_speed_m_per_s`) for the x axis instead of the
    /// first swept key
    pub against: Option<String>,
    /// power-law exponents drawn as reference lines through the data (log scale)
    pub reference_slopes: Vec<f64>,
    /// fit the power law (and place the reference lines) only over points with x ≥ this
    /// (e.g. the non-linear regime above a crossover)
    pub fit_min: Option<f64>,
}

/// The unit of a summary key from its suffix (`m_per_s` → m/s).
fn summary_unit(suffix: &str) -> Option<&'static str> {
    Some(match suffix {
        "s" => "m/s",
        "n" => "N",
        "m" => "m",
        "j" => "J",
        "pa" => "Pa",
        _ => return None,
    })
}

/// A series' legend label from `KEY=VALUE`: a file's stem for a path, else the whole.
fn group_label(g: &str) -> String {
    let v = g.split_once('=').map_or(g, |(_, v)| v);
    if v.contains('/')
        || v.contains('\\')
        || v.rsplit_once('.')
            .is_some_and(|(_, e)| e.chars().all(|c| c.is_ascii_alphabetic()) && !e.is_empty())
    {
        Path::new(v)
            .file_stem()
            .map_or(g.to_string(), |s| s.to_string_lossy().to_string())
    } else {
        g.to_string()
    }
}

/// `0.2` → "1/5", otherwise the decimal.
fn slope_label(e: f64) -> String {
    (1..=12)
        .find(|&q| (e * q as f64 - (e * q as f64).round()).abs() < 1e-9 && (e * q as f64).round() != 0.0)
        .map(|q| format!("{}/{q}", (e * q as f64).round()))
        .unwrap_or_else(|| format!("{e}"))
}

/// The fitted power law of speed against the first swept key.
#[derive(Debug, Clone, Serialize)]
pub struct PowerLaw {
    /// the series (`KEY=VALUE` of the second swept key), when there are several
    #[serde(skip_serializing_if = "Option::is_none")]
    pub group: Option<String>,
    /// the smallest x fitted, when limited
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fit_min: Option<f64>,
    /// the swept key
    pub key: String,
    /// exponent b in V = a·x^b
    pub exponent: f64,
    /// its standard error
    pub exponent_stderr: f64,
    /// prefactor a
    pub prefactor: f64,
    /// number of points
    pub points: usize,
}

fn csv_cell(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Writes `sweep.csv`, `summary.json` and the speed plot into `dir`.
pub fn write(rows: &[Row], axes: &[Axis], plot: &SpeedPlot, dir: &Path) -> Result<Vec<PathBuf>, RunError> {
    let scale = plot.scale;
    use chain::outputs::num;
    // chains and packings share these keys; a key a summary lacks stays empty
    let cols: [&str; 15] = [
        "wave.speed_m_per_s",
        "wave.speed_stderr_m_per_s",
        "wave.arrival_speed_m_per_s",
        "wave.peak_velocity_m_per_s",
        "wave.peak_force_n",
        "wave.peak_amplitude",
        "wave.decay_length_m",
        "wave.theory_speed_m_per_s",
        "wave.relative_difference",
        "excitation_speed_m_per_s",
        "energy.max_relative_drift",
        "energy.dissipated_j",
        "contacts.first_duration_s",
        "theory.contact_time_s",
        "timestep_s",
    ];
    let mut header: Vec<String> = vec!["index".into()];
    header.extend(axes.iter().map(|a| a.key.clone()));
    header.extend(["status".into(), "error".into(), "wave.theory".into()]);
    header.extend(cols.iter().map(|c| c.to_string()));
    let mut text = header.join(",") + "\n";
    for r in rows {
        let mut cells = vec![r.index.to_string()];
        for a in axes {
            let v = r
                .sets
                .iter()
                .find_map(|s| s.strip_prefix(&format!("{}=", a.key)))
                .unwrap_or("");
            cells.push(csv_cell(v));
        }
        cells.push(r.status.into());
        cells.push(csv_cell(r.error.as_deref().unwrap_or("")));
        cells.push(r.text("wave.theory").unwrap_or_default());
        for c in &cols {
            cells.push(r.number(c).map(num).unwrap_or_default());
        }
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    let mut files = vec![dir.join("sweep.csv")];
    atomic::write(&files[0], text.as_bytes())?;

    // speed against the first key, one series per value of the second
    let mut fits = Vec::new();
    if let Some(first) = axes.first() {
        let groups: Vec<Option<String>> = match axes.get(1) {
            Some(a2) => a2
                .values
                .iter()
                .map(|v| Some(format!("{}={v}", a2.key)))
                .collect(),
            None => vec![None],
        };
        let mut fig = Figure::new();
        let ax = fig.axes();
        let x_key = plot.against.clone().unwrap_or_else(|| first.key.clone());
        let x_of = |r: &Row| match &plot.against {
            Some(path) => r.number(path),
            None => axis_value(r, &first.key),
        };
        let unit = match &plot.against {
            Some(path) => path.rsplit('_').next().and_then(summary_unit).unwrap_or("—"),
            None => crate::scenario::keys::KEYS
                .iter()
                .find(|k| k.key == first.key)
                .map_or("—", |k| k.unit),
        };
        // a summary key reads as words: wave.piston_speed_m_per_s → "piston speed"
        let x_name = match &plot.against {
            Some(path) => {
                let last = path.rsplit('.').next().unwrap_or(path);
                let stem = ["_m_per_s", "_n", "_m", "_j", "_pa", "_s"]
                    .iter()
                    .find_map(|u| last.strip_suffix(u))
                    .unwrap_or(last);
                stem.replace('_', " ")
            }
            None => x_key.clone(),
        };
        let xlabel = if unit == "—" {
            x_name.clone()
        } else {
            format!("{x_name} [{unit}]")
        };
        ax.title(format!("Wave speed against {x_name}"))
            .x_label(xlabel)
            .y_label("wave speed [m/s]");
        if scale == Scale::Log {
            ax.x_log().y_log();
        }
        for (gi, g) in groups.iter().enumerate() {
            let sel: Vec<&Row> = rows
                .iter()
                .filter(|r| g.as_ref().is_none_or(|g| r.sets.contains(g)))
                .collect();
            let pts: Vec<(f64, f64, Option<f64>)> = sel
                .iter()
                .filter_map(|r| {
                    Some((
                        x_of(r)?,
                        r.number("wave.speed_m_per_s")?,
                        r.number("wave.theory_speed_m_per_s"),
                    ))
                })
                .collect();
            if pts.is_empty() {
                continue;
            }
            let (x, y): (Vec<f64>, Vec<f64>) = pts.iter().map(|p| (p.0, p.1)).unzip();
            let label = g
                .as_deref()
                .map(group_label)
                .unwrap_or_else(|| "simulation".into());
            ax.scatter(&x, &y)
                .label(label.clone())
                .marker(Marker::cycle(gi))
                .color(Color::cycle(gi));
            // each theory as its own dashed line, broken where it does not apply
            let mut names: Vec<String> = Vec::new();
            for r in &sel {
                if let Some(n) = r.text("wave.theory")
                    && !names.contains(&n)
                {
                    names.push(n);
                }
            }
            for (ti, name) in names.into_iter().enumerate() {
                // each theory its own marker; alone, also its own colour (a group keeps its colour)
                let (marker, colour) = if groups.len() > 1 {
                    (Marker::cycle(groups.len() + ti), Color::cycle(gi))
                } else {
                    (Marker::cycle(1 + ti), Color::cycle(1 + ti))
                };
                let mut pts_t: Vec<(f64, f64)> = sel
                    .iter()
                    .filter_map(|r| {
                        let x = x_of(r)?;
                        Some((
                            x,
                            if r.text("wave.theory").as_deref() == Some(&name) {
                                r.number("wave.theory_speed_m_per_s")?
                            } else {
                                f64::NAN
                            },
                        ))
                    })
                    .collect();
                pts_t.sort_by(|a, b| a.0.total_cmp(&b.0));
                let (tx, ty): (Vec<f64>, Vec<f64>) = pts_t.into_iter().unzip();
                let what = name.replace('_', " ");
                ax.scatter(&tx, &ty)
                    .label(match g {
                        Some(_) => format!("{label}: {what}"),
                        None => format!("theory: {what}"),
                    })
                    .marker(marker)
                    .color(colour)
                    .with_line()
                    .dashed();
            }
            let (x, y): (Vec<f64>, Vec<f64>) = x
                .iter()
                .zip(&y)
                .filter(|(xv, _)| plot.fit_min.is_none_or(|m| **xv >= m))
                .map(|(a, b)| (*a, *b))
                .unzip();
            if scale == Scale::Log
                && let Some(f) = fit::power_law(&x, &y)
            {
                let a = f.intercept.exp();
                let b = f.slope;
                let (x0, x1) = (
                    x.iter().copied().fold(f64::INFINITY, f64::min),
                    x.iter().copied().fold(0.0, f64::max),
                );
                ax.curve(move |v| a * v.powf(b), x0, x1)
                    .label(match g {
                        Some(_) if groups.len() > 1 => {
                            format!("{label}: fit exponent {b:.3} ± {:.3}", f.slope_stderr)
                        }
                        _ => format!("fit: exponent {b:.4} ± {:.4}", f.slope_stderr),
                    })
                    .color(Color::cycle(gi))
                    .dash(grainwave_io::plot::Dash::Dotted);
                // reference slopes through the fit's geometric centre
                let (lx, ly) = (
                    x.iter().map(|v| v.ln()).sum::<f64>() / x.len() as f64,
                    y.iter().map(|v| v.ln()).sum::<f64>() / y.len() as f64,
                );
                if gi == 0 {
                    for (k, &e) in plot.reference_slopes.iter().enumerate() {
                        let c = ly - e * lx;
                        ax.curve(move |v| (c + e * v.ln()).exp(), x0, x1)
                            .label(format!("reference slope {}", slope_label(e)))
                            .dashed()
                            .color(Color::cycle(k + groups.len().max(3) + 3));
                    }
                }
                fits.push(PowerLaw {
                    group: g.clone(),
                    fit_min: plot.fit_min,
                    key: x_key.clone(),
                    exponent: b,
                    exponent_stderr: f.slope_stderr,
                    prefactor: a,
                    points: f.n,
                });
            }
        }
        let saved = fig.save(dir, "sweep_speed")?;
        files.push(saved.png);
        files.push(saved.svg);
    }
    // arrival time against bead index, one line per variant (thesis Fig. 3.3)
    let ran: Vec<&Row> = rows.iter().filter(|r| !r.arrivals.is_empty()).collect();
    if !ran.is_empty() && ran.len() <= 16 {
        let mut fig = Figure::new();
        let ax = fig.axes();
        ax.title("Wave arrival per variant")
            .x_label("bead index")
            .y_label("arrival time [ms]");
        for (k, r) in ran.iter().enumerate() {
            let idx: Vec<f64> = (0..r.arrivals.len()).map(|i| i as f64).collect();
            let t: Vec<f64> = r
                .arrivals
                .iter()
                .map(|t| t.map_or(f64::NAN, |t| t * 1e3))
                .collect();
            ax.scatter(&idx, &t)
                .label(r.sets.join(" "))
                .marker(Marker::cycle(k))
                .marker_size(2.5)
                .with_line();
        }
        let saved = fig.save(dir, "sweep_arrivals")?;
        files.push(saved.png);
        files.push(saved.svg);
    }
    #[derive(Serialize)]
    struct SweepSummary<'a> {
        status: &'static str,
        variants: usize,
        failed: usize,
        keys: Vec<&'a str>,
        power_laws: Vec<PowerLaw>,
        rows: &'a [Row],
        provenance: grainwave_io::provenance::Provenance,
    }
    let summary = SweepSummary {
        status: "ok",
        variants: rows.len(),
        failed: rows.iter().filter(|r| r.status != "ok").count(),
        keys: axes.iter().map(|a| a.key.as_str()).collect(),
        power_laws: fits,
        rows,
        provenance: grainwave_io::provenance::Provenance::current(),
    };
    let p = dir.join("summary.json");
    grainwave_io::json::write_pretty(&p, &summary)?;
    files.push(p);
    Ok(files)
}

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
