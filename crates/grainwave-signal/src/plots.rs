//! Figures of the analysis (PNG + SVG through `grainwave_io::plot`):
//!
//! - [`traces`]: one record's two channels with the picks marked, full window and a zoom
//!   on the arrivals (thesis Fig. 3.14);
//! - [`speed_amplitude`]: speed against amplitude on log–log axes with the fits and the
//!   bin means (thesis Figs. 3.16–3.17, 3.22);
//! - [`speed_histograms`]: a histogram of the speeds in each amplitude bin (Fig. 3.11);
//! - [`pressure`]: calibrated pressure per sensor with the flight phases shaded
//!   (Figs. 3.18–3.20);
//! - [`tof_figures`]: the figures of a `grainwave tof` folder.
use crate::batch::FitSummary;
use crate::config::TofConfig;
use crate::fit::binning::Bin;
use crate::pressure::{Calibrated, Phase};
use crate::tof::{Analysis, RecordResult};
use grainwave_io::plot::{Bins, Color, Figure, LegendPos, Marker, PlotError};
use std::path::{Path, PathBuf};

/// Three significant digits.
fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let d = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    if v.abs() >= 1e5 || v.abs() < 1e-3 {
        format!("{v:.2e}")
    } else {
        format!("{v:.d$}")
    }
}

fn unit_label(u: &str) -> String {
    match u {
        "m/s^2" => "m/s²".into(),
        other => other.to_string(),
    }
}

/// Traces of one record with picks: full window (top) and zoom on the arrivals (bottom).
pub fn traces(dir: &Path, stem: &str, a: &Analysis, unit: &str) -> Result<(), PlotError> {
    let t_ms: Vec<f64> = a.t_s.iter().map(|t| t * 1e3).collect();
    let mut fig = Figure::grid(2, 1);
    fig.size(1200, 900);
    let name = Path::new(&a.result.file)
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_else(|| a.result.file.clone());
    let mut title = format!("{name}: {} picker", a.result.picker);
    if let Some(v) = a.result.speed_m_per_s {
        title.push_str(&format!(
            ", TOF {:.2} µs, v = {v:.1} m/s",
            a.result.tof_s.unwrap_or(0.0) * 1e6
        ));
    }
    if !a.result.flags.is_empty() {
        let f: Vec<&str> = a.result.flags.iter().map(|f| f.name()).collect();
        title.push_str(&format!(" [{}]", f.join(", ")));
    }
    fig.title(title);
    let arrivals: Vec<f64> = a
        .channels
        .iter()
        .filter_map(|c| c.arrival)
        .map(|i| (a.t_s[0] + i * (a.t_s[1] - a.t_s[0])) * 1e3)
        .collect();
    let dt_ms = (a.t_s[1] - a.t_s[0]) * 1e3;
    for row in 0..2 {
        let ax = fig.panel(row, 0);
        ax.x_label("time after trigger [ms]")
            .y_label(format!("conditioned signal [{}]", unit_label(unit)));
        ax.title(if row == 0 {
            "full record"
        } else {
            "zoom on the arrivals"
        });
        for (k, c) in a.channels.iter().enumerate() {
            ax.line(&t_ms, &c.conditioned)
                .label(format!("{} ({})", c.name, ["A", "B"][k]))
                .color(Color::cycle(k))
                .width(1.2);
        }
        for (k, c) in a.channels.iter().enumerate() {
            if let Some(i) = c.arrival {
                let t = (a.t_s[0] + i * (a.t_s[1] - a.t_s[0])) * 1e3;
                ax.vline(t)
                    .label(format!("arrival {}", ["A", "B"][k]))
                    .color(Color::cycle(k));
            }
            if let Some(p) = c.pulse {
                let t = (a.t_s[0] + p.refined_index * (a.t_s[1] - a.t_s[0])) * 1e3;
                ax.scatter(&[t], &[p.value])
                    .marker(Marker::Diamond)
                    .color(Color::cycle(k))
                    .label(format!("first peak {}", ["A", "B"][k]));
            }
        }
        if row == 1 && !arrivals.is_empty() {
            let lo = arrivals.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = arrivals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let rise = a
                .channels
                .iter()
                .filter_map(|c| c.pulse.map(|p| (p.index - p.start.min(p.index)) as f64 * dt_ms))
                .fold(0.0f64, f64::max)
                .max(20.0 * dt_ms);
            let span = (hi - lo).max(rise);
            ax.x_range(lo - 0.5 * span, hi + 0.5 * span + 3.0 * rise);
        }
        ax.legend(LegendPos::Auto);
    }
    fig.save(dir, stem).map(|_| ())
}

/// Speed against amplitude (log–log) of all records, usable ones filled, flagged ones
/// hollow grey, with the fits and the bin means ± standard deviation.
pub fn speed_amplitude(
    dir: &Path,
    stem: &str,
    results: &[RecordResult],
    fits: &FitSummary,
    exclude: &[String],
) -> Result<(), PlotError> {
    let mut fig = Figure::new();
    let unit = unit_label(&fits.amplitude_unit);
    fig.title("Sound speed against wave amplitude");
    let ax = fig.axes();
    ax.x_log().y_log();
    ax.x_label(format!("amplitude a_m = √(p₁p₂) [{unit}]"))
        .y_label("speed [m/s]");
    let (mut ga, mut gv, mut fa, mut fv) = (vec![], vec![], vec![], vec![]);
    for r in results {
        if let Some((a, v)) = r.point() {
            if r.usable(exclude) {
                ga.push(a);
                gv.push(v);
            } else {
                fa.push(a);
                fv.push(v);
            }
        }
    }
    ax.scatter(&ga, &gv)
        .label(format!("records ({})", ga.len()))
        .marker(Marker::Circle)
        .marker_size(3.0)
        .alpha(0.6);
    if !fa.is_empty() {
        ax.scatter(&fa, &fv)
            .label(format!("flagged ({})", fa.len()))
            .hollow()
            .color(Color::GREY)
            .marker_size(3.0);
    }
    let (ba, bv, be): (Vec<f64>, Vec<f64>, Vec<f64>) = fits
        .bins
        .iter()
        .filter_map(|b| Some((b.amplitude_mean?, b.speed_mean?, b.speed_std.unwrap_or(0.0))))
        .fold((vec![], vec![], vec![]), |mut acc, (a, v, e)| {
            acc.0.push(a);
            acc.1.push(v);
            acc.2.push(e);
            acc
        });
    if !ba.is_empty() {
        ax.scatter(&ba, &bv)
            .y_err(&be)
            .label("bin mean ± s.d.")
            .marker(Marker::Square)
            .color(Color::BLACK);
    }
    for (i, f) in fits.fits.iter().enumerate() {
        let [lo, hi] = f.amplitude_range;
        if !(lo > 0.0 && hi > lo) {
            continue;
        }
        let g = f.clone();
        let label = match f.model.as_str() {
            "constant" => format!("constant: c = {:.1} m/s", f.params[0].value),
            "power_law_fixed" => format!(
                "k·a^{:.3}: k = {:.3}",
                f.fixed_exponent.unwrap_or(1.0 / 6.0),
                f.params[0].value
            ),
            "power_law" => {
                let b = &f.params[1];
                format!("k·a^b: b = {:.3} ± {:.3}", b.value, b.std_error.unwrap_or(0.0))
            }
            "crossover" => format!(
                "c₀(1+a/a*)^(1/6): c₀ = {:.1}, a* = {}",
                f.params[0].value,
                sig(f.params[1].value)
            ),
            m => m.to_string(),
        };
        ax.curve(move |a| g.predict(a), lo, hi)
            .label(format!("{label} (R² {:.3})", f.r_squared))
            .color(Color::cycle(i + 2));
    }
    ax.legend(LegendPos::Auto);
    fig.save(dir, stem).map(|_| ())
}

/// Histograms of the speeds in each non-empty amplitude bin (at most 12 panels).
pub fn speed_histograms(dir: &Path, stem: &str, bins: &[Bin], unit: &str) -> Result<(), PlotError> {
    let used: Vec<&Bin> = bins.iter().filter(|b| b.n > 0).take(12).collect();
    let cols = match used.len() {
        0 | 1 => 1,
        2..=4 => 2,
        5..=9 => 3,
        _ => 4,
    };
    let rows = used.len().max(1).div_ceil(cols);
    let mut fig = Figure::grid(rows, cols);
    fig.title("Speeds per amplitude bin");
    let unit = unit_label(unit);
    if used.is_empty() {
        fig.axes()
            .title("no usable records")
            .x_label("speed [m/s]")
            .y_label("records");
    }
    for (i, b) in used.iter().enumerate() {
        let ax = fig.panel(i / cols, i % cols);
        ax.title(format!("a = {}–{} {unit} (n = {})", sig(b.lo), sig(b.hi), b.n));
        ax.x_label("speed [m/s]").y_label("records");
        let nb = ((b.n as f64).sqrt().ceil() as usize).clamp(3, 30);
        ax.histogram(&b.speeds)
            .bins(Bins::Count(nb))
            .color(Color::cycle(i));
        if let (Some(m), Some(s)) = (b.speed_mean, b.speed_std) {
            ax.vline(m)
                .label(format!("mean {m:.1} ± {s:.1}"))
                .color(Color::BLACK);
        }
    }
    fig.save(dir, stem).map(|_| ())
}

/// Calibrated pressure of every sensor against time with the phases shaded, and the
/// gravity level below it when there is a gravity channel (`(times [s since 1970], g)`).
pub fn pressure(
    dir: &Path,
    stem: &str,
    cal: &Calibrated,
    phases: &[Phase],
    gravity: Option<(&[f64], &[f64])>,
    title: &str,
) -> Result<(), PlotError> {
    let t0 = cal.t_unix_s.first().copied().unwrap_or(0.0);
    let t: Vec<f64> = cal.t_unix_s.iter().map(|x| x - t0).collect();
    let rows = if gravity.is_some() { 2 } else { 1 };
    let mut fig = Figure::grid(rows, 1);
    fig.size(1400, if rows == 2 { 950 } else { 700 });
    fig.title(format!("{title} (t = 0 at {})", crate::time::format_iso(t0)));
    let shade = |ax: &mut grainwave_io::plot::Axes, labels: bool| {
        for p in phases {
            if p.label == "transition" {
                continue;
            }
            let span = ax.vspan(p.start_unix_s - t0, p.end_unix_s - t0);
            if labels {
                span.label(p.label.clone());
            }
            span.alpha(0.18);
            span.color(match p.label.as_str() {
                "0g" => Color::rgb(31, 119, 180),
                "1.8g" => Color::rgb(214, 39, 40),
                "1g" => Color::rgb(44, 160, 44),
                _ => Color::GREY,
            });
        }
    };
    let ax = fig.panel(0, 0);
    ax.x_label("time [s]").y_label(format!(
        "pressure [{}]",
        if cal.unit.is_empty() {
            "input unit"
        } else {
            &cal.unit
        }
    ));
    shade(ax, true);
    for (k, (name, v)) in cal.names.iter().zip(&cal.values).enumerate() {
        ax.line(&t, v).label(name.clone()).color(Color::cycle(k));
    }
    ax.legend(LegendPos::Auto);
    if let Some((tg, g)) = gravity {
        let ax = fig.panel(1, 0);
        ax.x_label("time [s]").y_label("gravity level [g]");
        shade(ax, false);
        let x: Vec<f64> = tg.iter().map(|v| v - t0).collect();
        ax.line(&x, g).label("gravity").color(Color::BLACK);
        ax.legend(LegendPos::Hidden);
    }
    fig.save(dir, stem).map(|_| ())
}

/// The figures of a `grainwave tof` folder: speed against amplitude with the fits
/// ([`speed_amplitude`]), the speed histograms per amplitude bin ([`speed_histograms`]) and
/// the traces ([`traces`]) of `trace_of`, or else of the first result without flags (the
/// first result when all are flagged).
pub fn tof_figures(
    dir: &Path,
    results: &[RecordResult],
    fits: &FitSummary,
    cfg: &TofConfig,
    trace_of: Option<&Path>,
) -> crate::Result<()> {
    speed_amplitude(dir, "speed_vs_amplitude", results, fits, &cfg.fit.exclude_flags)?;
    speed_histograms(dir, "speed_histograms", &fits.bins, &fits.amplitude_unit)?;
    let pick = trace_of.map(Path::to_path_buf).or_else(|| {
        results
            .iter()
            .find(|r| r.flags.is_empty())
            .or_else(|| results.first())
            .map(|r| PathBuf::from(&r.file))
    });
    if let Some(p) = pick {
        let a = crate::tof::analyze_file_full(&p, cfg)?;
        let unit = crate::read::read_record(&p, &crate::tof::read_options(cfg))?.units[0].clone();
        traces(dir, "traces", &a, &unit)?;
    }
    Ok(())
}
