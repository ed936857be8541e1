//! The tables of `grainwave pressure`, built from a loaded [`Context`]: `pressure.csv`
//! (time, calibrated channels, gravity, phase), `phases.csv` (each phase with the mean of
//! each channel over it), the per-channel statistics of `summary.json` and the gravity
//! series of the plot. The CLI only writes what these return, so Python and other tools
//! get the same numbers.
use super::{Context, Phase, interpolate, phases::gravity_scale};
use crate::results::num;
use crate::time::format_iso;
use serde_json::{Value, json};

/// Rounds to a microsecond (durations from differences of absolute times, which carry
/// the rounding of the clock's seconds since 1970).
pub fn round_us(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// The phase that holds time `t_unix_s` (start inclusive, end exclusive), if any.
pub fn phase_at(phases: &[Phase], t_unix_s: f64) -> Option<&Phase> {
    phases
        .iter()
        .find(|p| t_unix_s >= p.start_unix_s && t_unix_s < p.end_unix_s)
}

/// `pressure.csv`: `time,t_s`, one column per calibrated channel (`name [unit]`), the
/// gravity column of the log when `gravity` names one, and `phase`. `t_s` counts from the
/// first sample, rounded to a microsecond; non-finite values are empty cells.
pub fn pressure_csv(ctx: &Context, gravity: Option<usize>) -> String {
    let cal = &ctx.calibrated;
    let t0 = cal.t_unix_s.first().copied().unwrap_or(0.0);
    let mut text = String::from("time,t_s");
    for n in &cal.names {
        text.push_str(&format!(",{n} [{}]", cal.unit));
    }
    if let Some(g) = gravity {
        text.push_str(&format!(",{} [{}]", ctx.log.names[g], ctx.log.units[g]));
    }
    text.push_str(",phase\n");
    for (i, &t) in cal.t_unix_s.iter().enumerate() {
        text.push_str(&format_iso(t));
        text.push(',');
        text.push_str(&num(round_us(t - t0)));
        for v in &cal.values {
            push_cell(&mut text, Some(v[i]));
        }
        if let Some(g) = gravity {
            push_cell(&mut text, Some(ctx.log.values[g][i]));
        }
        text.push(',');
        if let Some(p) = phase_at(&ctx.phases, t) {
            text.push_str(&p.label);
        }
        text.push('\n');
    }
    text
}

/// A comma and the value, or only the comma when the value is missing or not finite.
fn push_cell(text: &mut String, v: Option<f64>) {
    text.push(',');
    if let Some(v) = v.filter(|v| v.is_finite()) {
        text.push_str(&num(v));
    }
}

/// The mean of each calibrated channel over the samples in `phase` (`start <= t < end`,
/// finite values only); `None` for a channel with no such sample.
pub fn phase_means(ctx: &Context, phase: &Phase) -> Vec<Option<f64>> {
    let cal = &ctx.calibrated;
    cal.values
        .iter()
        .map(|v| {
            let sel: Vec<f64> = cal
                .t_unix_s
                .iter()
                .zip(v)
                .filter(|(t, x)| **t >= phase.start_unix_s && **t < phase.end_unix_s && x.is_finite())
                .map(|(_, x)| *x)
                .collect();
            (!sel.is_empty()).then(|| sel.iter().sum::<f64>() / sel.len() as f64)
        })
        .collect()
}

/// `phases.csv` (`start,end,duration_s,phase,parabola`, then `mean NAME [unit]` per
/// channel) and the same rows as JSON for `summary.json` (`mean_pressure` a list).
pub fn phases_table(ctx: &Context) -> (String, Vec<Value>) {
    let cal = &ctx.calibrated;
    let mut text = String::from("start,end,duration_s,phase,parabola");
    for n in &cal.names {
        text.push_str(&format!(",mean {n} [{}]", cal.unit));
    }
    text.push('\n');
    let mut rows = Vec::with_capacity(ctx.phases.len());
    for p in &ctx.phases {
        let duration_s = round_us(p.end_unix_s - p.start_unix_s);
        text.push_str(&format!(
            "{},{},{},{},{}",
            format_iso(p.start_unix_s),
            format_iso(p.end_unix_s),
            num(duration_s),
            p.label,
            p.parabola.map(|k| k.to_string()).unwrap_or_default()
        ));
        let means = phase_means(ctx, p);
        for m in &means {
            push_cell(&mut text, *m);
        }
        text.push('\n');
        rows.push(json!({
            "start": format_iso(p.start_unix_s),
            "end": format_iso(p.end_unix_s),
            "duration_s": duration_s,
            "phase": p.label,
            "parabola": p.parabola,
            "mean_pressure": means,
        }));
    }
    (text, rows)
}

/// Per calibrated channel: finite sample count, mean, minimum, maximum (over every sample
/// of the log) and the value at the first sample's time, as `summary.json` lists them.
pub fn channel_stats(ctx: &Context) -> Vec<Value> {
    let cal = &ctx.calibrated;
    let t0 = cal.t_unix_s.first().copied().unwrap_or(0.0);
    cal.names
        .iter()
        .zip(&cal.values)
        .map(|(n, v)| {
            let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
            let mean = (!f.is_empty()).then(|| f.iter().sum::<f64>() / f.len() as f64);
            json!({
                "channel": n,
                "samples": f.len(),
                "mean": mean,
                "min": f.iter().copied().reduce(f64::min),
                "max": f.iter().copied().reduce(f64::max),
                "at_start": interpolate(&cal.t_unix_s, v, t0),
            })
        })
        .collect()
}

/// The gravity column `g` as (times on the oscilloscope's clock, level in g): the log's
/// times plus `clock_offset_s`, the values scaled by [`gravity_scale`] of the column's unit.
pub fn gravity_series(ctx: &Context, g: usize, clock_offset_s: f64) -> (Vec<f64>, Vec<f64>) {
    let scale = gravity_scale(&ctx.log.units[g]);
    (
        ctx.log.t_unix_s.iter().map(|t| t + clock_offset_s).collect(),
        ctx.log.values[g].iter().map(|v| v * scale).collect(),
    )
}

/// How many phases carry each of the labels `0g`, `1g`, `1.8g`, in that order.
pub fn phase_counts(ctx: &Context) -> [usize; 3] {
    ["0g", "1g", "1.8g"].map(|l| ctx.phases.iter().filter(|p| p.label == l).count())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pressure::{Calibrated, PressureLog};

    fn phase(start: f64, end: f64, label: &str) -> Phase {
        Phase {
            start_unix_s: start,
            end_unix_s: end,
            label: label.into(),
            parabola: Some(1),
        }
    }

    /// Four samples at 10 Hz, one channel with a gap, a gravity column in m/s², two phases.
    fn context() -> Context {
        let t = vec![100.0, 100.1, 100.2, 100.3];
        Context {
            log: PressureLog {
                t_unix_s: t.clone(),
                names: vec!["A".into(), "acc".into()],
                units: vec!["mV".into(), "m/s²".into()],
                values: vec![vec![1.0, 2.0, 3.0, 4.0], vec![9.80665, 0.0, 0.0, 9.80665]],
                absolute_times: true,
            },
            calibrated: Calibrated {
                t_unix_s: t,
                names: vec!["A".into()],
                unit: "kPa".into(),
                values: vec![vec![10.0, f64::NAN, 30.0, 40.0]],
            },
            phases: vec![phase(100.0, 100.15, "1g"), phase(100.15, 100.35, "0g")],
            attach_channel: 0,
            phase_source: "gravity".into(),
        }
    }

    #[test]
    fn phase_means_skip_gaps_and_respect_half_open_phases() {
        let ctx = context();
        // phase 1 holds t = 100.0 and 100.1 (NaN skipped); phase 2 holds 100.2 and 100.3
        assert_eq!(phase_means(&ctx, &ctx.phases[0]), vec![Some(10.0)]);
        assert_eq!(phase_means(&ctx, &ctx.phases[1]), vec![Some(35.0)]);
        assert_eq!(phase_means(&ctx, &phase(200.0, 201.0, "1g")), vec![None]);
        assert_eq!(phase_counts(&ctx), [1, 1, 0]);
    }

    #[test]
    fn pressure_csv_has_empty_cells_for_gaps_and_labels_each_sample() {
        let text = pressure_csv(&context(), Some(1));
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "time,t_s,A [kPa],acc [m/s²],phase");
        assert_eq!(lines.len(), 5);
        assert!(lines[2].ends_with(",0.1,,0,1g"), "{}", lines[2]);
        assert!(lines[4].ends_with(",0.3,40,9.80665,0g"), "{}", lines[4]);
    }

    #[test]
    fn phases_table_and_stats_agree_with_the_samples() {
        let ctx = context();
        let (text, rows) = phases_table(&ctx);
        assert_eq!(
            text.lines().next(),
            Some("start,end,duration_s,phase,parabola,mean A [kPa]")
        );
        assert!(text.lines().nth(1).unwrap().ends_with(",0.15,1g,1,10"));
        assert_eq!(rows[1]["mean_pressure"][0], 35.0);
        assert_eq!(rows[1]["duration_s"], 0.2);
        let stats = channel_stats(&ctx);
        assert_eq!(stats[0]["samples"], 3);
        assert_eq!(stats[0]["min"], 10.0);
        assert_eq!(stats[0]["max"], 40.0);
        assert_eq!(stats[0]["at_start"], 10.0);
        let (tg, g) = gravity_series(&ctx, 1, 2.0);
        assert_eq!(tg[0], 102.0);
        assert!((g[0] - 1.0).abs() < 1e-15 && g[1] == 0.0);
    }
}
