//! A sweep's outputs ([`write`]): `sweep.csv` (one row per variant), the plots
//! `sweep_speed` (wave speed against the first swept key, with theories and a fitted power
//! law) and `sweep_arrivals` (arrival time per bead), and `summary.json`.
use super::{Axis, Row};
use crate::RunError;
use crate::chain;
use grainwave_dem::measure::fit;
use grainwave_io::atomic;
use grainwave_io::plot::{Axes, Color, Figure, Marker};
use serde::Serialize;
use std::path::{Path, PathBuf};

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

/// A CSV cell: quoted (with doubled quotes) when it holds a comma, quote or newline.
fn csv_cell(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Writes `sweep.csv`, `summary.json` and the speed plot into `dir`.
pub fn write(rows: &[Row], axes: &[Axis], plot: &SpeedPlot, dir: &Path) -> Result<Vec<PathBuf>, RunError> {
    let mut files = vec![write_csv(rows, axes, dir)?];
    // speed against the first key, one series per value of the second
    let mut fits = Vec::new();
    if let Some(first) = axes.first() {
        fits = plot_speed(rows, axes, first, plot, dir, &mut files)?;
    }
    plot_arrivals(rows, dir, &mut files)?;
    files.push(write_summary(rows, axes, fits, dir)?);
    Ok(files)
}

/// Writes `sweep.csv`: the index, the swept values, status, error, theory and the numbers
/// of [`CSV_COLUMNS`] of each row; returns its path.
fn write_csv(rows: &[Row], axes: &[Axis], dir: &Path) -> Result<PathBuf, RunError> {
    use chain::outputs::num;
    let mut header: Vec<String> = vec!["index".into()];
    header.extend(axes.iter().map(|a| a.key.clone()));
    header.extend(["status".into(), "error".into(), "wave.theory".into()]);
    header.extend(CSV_COLUMNS.iter().map(|c| c.to_string()));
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
        for c in &CSV_COLUMNS {
            cells.push(r.number(c).map(num).unwrap_or_default());
        }
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    let path = dir.join("sweep.csv");
    atomic::write(&path, text.as_bytes())?;
    Ok(path)
}

/// The summary numbers of `sweep.csv`: chains and packings share these keys; a key a
/// summary lacks stays empty.
const CSV_COLUMNS: [&str; 15] = [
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

/// The x value of a row in the speed plot: the `against` summary number, else the first
/// swept key's value.
fn x_of(plot: &SpeedPlot, first: &Axis, r: &Row) -> Option<f64> {
    match &plot.against {
        Some(path) => r.number(path),
        None => axis_value(r, &first.key),
    }
}

/// The speed plot's x key (for the power laws) and x axis name and label (with its unit).
fn x_axis_labels(plot: &SpeedPlot, first: &Axis) -> (String, String, String) {
    let x_key = plot.against.clone().unwrap_or_else(|| first.key.clone());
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
    (x_key, x_name, xlabel)
}

/// Draws `sweep_speed` (wave speed against `first`, the first swept key, or `plot.against`;
/// one series per value of the second key) into `dir`, pushing its files onto `files`;
/// returns the fitted power laws (log scale).
fn plot_speed(
    rows: &[Row],
    axes: &[Axis],
    first: &Axis,
    plot: &SpeedPlot,
    dir: &Path,
    files: &mut Vec<PathBuf>,
) -> Result<Vec<PowerLaw>, RunError> {
    let mut fits = Vec::new();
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
    let (x_key, x_name, xlabel) = x_axis_labels(plot, first);
    ax.title(format!("Wave speed against {x_name}"))
        .x_label(xlabel)
        .y_label("wave speed [m/s]");
    if plot.scale == Scale::Log {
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
                    x_of(plot, first, r)?,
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
        let series = Series {
            group: g,
            index: gi,
            groups: groups.len(),
            label: &label,
        };
        draw_theories(ax, &sel, plot, first, &series);
        let (x, y): (Vec<f64>, Vec<f64>) = x
            .iter()
            .zip(&y)
            .filter(|(xv, _)| plot.fit_min.is_none_or(|m| **xv >= m))
            .map(|(a, b)| (*a, *b))
            .unzip();
        if plot.scale == Scale::Log
            && let Some(f) = draw_fit(ax, &x, &y, plot, &series)
        {
            fits.push(PowerLaw {
                group: g.clone(),
                fit_min: plot.fit_min,
                key: x_key.clone(),
                exponent: f.slope,
                exponent_stderr: f.slope_stderr,
                prefactor: f.intercept.exp(),
                points: f.n,
            });
        }
    }
    let saved = fig.save(dir, "sweep_speed")?;
    files.push(saved.png);
    files.push(saved.svg);
    Ok(fits)
}

/// One series of the speed plot: the rows of one value of the second swept key.
struct Series<'a> {
    /// `KEY=VALUE` of the second swept key, when there is one
    group: &'a Option<String>,
    /// the series' number (its marker and colour)
    index: usize,
    /// how many series there are
    groups: usize,
    /// its legend label
    label: &'a str,
}

/// Draws each theory of the series' rows `sel` as its own dashed line, broken where it does
/// not apply.
fn draw_theories(ax: &mut Axes, sel: &[&Row], plot: &SpeedPlot, first: &Axis, series: &Series) {
    let (g, gi, label) = (series.group, series.index, series.label);
    let mut names: Vec<String> = Vec::new();
    for r in sel {
        if let Some(n) = r.text("wave.theory")
            && !names.contains(&n)
        {
            names.push(n);
        }
    }
    for (ti, name) in names.into_iter().enumerate() {
        // each theory its own marker; alone, also its own colour (a group keeps its colour)
        let (marker, colour) = if series.groups > 1 {
            (Marker::cycle(series.groups + ti), Color::cycle(gi))
        } else {
            (Marker::cycle(1 + ti), Color::cycle(1 + ti))
        };
        let mut pts_t: Vec<(f64, f64)> = sel
            .iter()
            .filter_map(|r| {
                let x = x_of(plot, first, r)?;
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
}

/// Fits a power law to the series' points (`x`, `y`) and draws it, with the reference slopes
/// through its geometric centre for the first series; returns the fit, if there is one.
fn draw_fit(ax: &mut Axes, x: &[f64], y: &[f64], plot: &SpeedPlot, series: &Series) -> Option<fit::LineFit> {
    let (g, gi, label) = (series.group, series.index, series.label);
    let f = fit::power_law(x, y)?;
    let a = f.intercept.exp();
    let b = f.slope;
    let (x0, x1) = (
        x.iter().copied().fold(f64::INFINITY, f64::min),
        x.iter().copied().fold(0.0, f64::max),
    );
    ax.curve(move |v| a * v.powf(b), x0, x1)
        .label(match g {
            Some(_) if series.groups > 1 => {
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
                .color(Color::cycle(k + series.groups.max(3) + 3));
        }
    }
    Some(f)
}

/// Draws `sweep_arrivals` (arrival time against bead index, one line per variant; thesis
/// Fig. 3.3) into `dir` when 1 to 16 variants have arrivals, pushing its files onto `files`.
fn plot_arrivals(rows: &[Row], dir: &Path, files: &mut Vec<PathBuf>) -> Result<(), RunError> {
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
    Ok(())
}

/// Writes the sweep's `summary.json` (counts, keys, power laws, rows, provenance); returns
/// its path.
fn write_summary(rows: &[Row], axes: &[Axis], fits: Vec<PowerLaw>, dir: &Path) -> Result<PathBuf, RunError> {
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
    Ok(p)
}
