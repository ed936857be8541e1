//! What a wave measurement writes: triggered sensor records (npz, PicoScope CSV, plot) and
//! the front's tables and plots.
use crate::RunError;
use crate::chain::outputs::num;
use crate::scenario::Loaded;
use crate::scenario::schema_waves::*;
use grainwave_dem::measure::Sensor;
use grainwave_dem::measure::slabs::{self};
use grainwave_io::plot::{Colormap, Figure};
use grainwave_io::{IoError, atomic};
use std::io::Write;
use std::path::Path;

use super::front::FrontSummary;
use super::waves::WaveObserver;

/// Cuts the sensors with rate `rate` into one triggered record (see `[record]`), or returns
/// `None` when no sensor samples at that rate.
pub fn triggered_record<const D: usize>(
    l: &Loaded,
    sensors: &[(Sensor<D>, f64)],
    rate: f64,
) -> Result<Option<(grainwave_signal::record::SensorRecord, Option<String>)>, RunError> {
    let rs = l.scenario.record.clone().unwrap_or_default();
    let group: Vec<&Sensor<D>> = sensors
        .iter()
        .filter(|(_, r)| *r == rate)
        .map(|(s, _)| s)
        .collect();
    if group.is_empty() {
        return Ok(None);
    }
    let n = group.iter().map(|s| s.values.len()).min().unwrap_or(0);
    let trig_name = rs
        .trigger_channel
        .clone()
        .unwrap_or_else(|| group[0].name.clone());
    let Some(trig) = group.iter().find(|s| s.name == trig_name) else {
        return Err(l
            .error_at(
                "record.trigger_channel",
                format!("no sensor \"{trig_name}\" samples at {rate} Hz"),
            )
            .into());
    };
    let v = &trig.values[..n];
    let v0 = v.first().copied().unwrap_or(0.0);
    let level = match rs.trigger_level.value() {
        Some(x) => x,
        None => 0.01 * v.iter().map(|x| (x - v0).abs()).fold(0.0, f64::max),
    };
    let crossed = |a: f64, b: f64| match rs.slope {
        SlopeName::Rising => a - v0 < level && b - v0 >= level,
        SlopeName::Falling => a - v0 > -level && b - v0 <= -level,
        SlopeName::Either => (a - v0).abs() < level && (b - v0).abs() >= level,
    };
    let k = (1..n).find(|&k| level > 0.0 && crossed(v[k - 1], v[k]));
    let (start, pre, note) = match k {
        Some(k) => {
            let s = k.saturating_sub(rs.pre_samples);
            (s, k - s, None)
        }
        None => (
            0,
            0,
            Some(format!(
                "the record at {rate} Hz never triggered on \"{trig_name}\" (level {level:.3e}): it starts at t = 0"
            )),
        ),
    };
    let end = (start + pre + rs.post_samples).min(n);
    let names: Vec<String> = group.iter().map(|s| s.name.clone()).collect();
    let sensitivity = |name: &str| {
        l.scenario
            .sensors
            .iter()
            .find(|x| x.name == name)
            .and_then(|x| x.sensitivity)
    };
    let units: Vec<String> = group
        .iter()
        .map(|s| {
            if sensitivity(&s.name).is_some() {
                "V".to_string()
            } else {
                s.kind.unit().to_string()
            }
        })
        .collect();
    let channels: Vec<Vec<f64>> = group
        .iter()
        .map(|s| {
            let g = sensitivity(&s.name).unwrap_or(1.0);
            s.values[start..end].iter().map(|v| v * g).collect()
        })
        .collect();
    let mut rec = grainwave_signal::record::SensorRecord::new(1.0 / rate, pre, names, units, channels)
        .map_err(|e| l.error_at("record", e.to_string()))?;
    rec.sensor_positions_m = group.iter().map(|s| s.position).collect();
    // a simulation has no wall clock: the record carries the trigger's simulated time, not
    // a date (results.csv `record_start_simulated_s`)
    rec.start_simulated_s = group[0].time_s.get(start + pre).copied();
    Ok(Some((rec, note)))
}

/// Writes the sensor records (`records/record_<rate>Hz.npz` and `.csv`), the front's
/// tables and plots; returns the record files (relative to `dir`) and warnings.
pub fn write_outputs<const D: usize>(
    l: &Loaded,
    obs: &WaveObserver<D>,
    front: Option<&(FrontSummary, slabs::SlabArrivals)>,
    dir: &Path,
) -> Result<(Vec<String>, Vec<String>), RunError> {
    let mut records = Vec::new();
    let mut notes = Vec::new();
    let mut rates: Vec<f64> = obs.sensors.iter().map(|(_, r)| *r).collect();
    rates.sort_by(f64::total_cmp);
    rates.dedup();
    if !rates.is_empty() {
        let rdir = dir.join("records");
        std::fs::create_dir_all(&rdir).map_err(|e| IoError::write(&rdir, e))?;
        let csv = l.scenario.record.clone().unwrap_or_default().csv;
        for rate in rates {
            if let Some((rec, note)) = triggered_record(l, &obs.sensors, rate)? {
                let stem = format!("record_{}Hz", num(rate));
                rec.write_npz(&rdir.join(format!("{stem}.npz")), true)
                    .map_err(|e| l.error_at("record", e.to_string()))?;
                records.push(format!("records/{stem}.npz"));
                if csv {
                    rec.write_csv(&rdir.join(format!("{stem}.csv")))
                        .map_err(|e| l.error_at("record", e.to_string()))?;
                    records.push(format!("records/{stem}.csv"));
                }
                notes.extend(note);
                if l.scenario.output.plots {
                    plot_record(&rec, rate, &rdir, &stem)?;
                }
            }
        }
    }
    if let (Some((fs, a)), Some(slabs)) = (front, obs.slabs.as_ref()) {
        write_front_tables(fs, a, slabs, dir)?;
        let nt = slabs.time_s.len();
        if l.scenario.output.plots && nt > 1 {
            plot_front(fs, a, slabs, dir)?;
        }
    }
    Ok((records, notes))
}

/// Plots record `rec` (at `rate` Hz) as `rdir/stem.png`/`.svg`: one panel per channel,
/// against the time from the trigger.
fn plot_record(
    rec: &grainwave_signal::record::SensorRecord,
    rate: f64,
    rdir: &Path,
    stem: &str,
) -> Result<(), RunError> {
    let t: Vec<f64> = rec.t_s.iter().map(|t| t * 1e3).collect();
    let mut fig = Figure::grid(rec.channels.len(), 1);
    for (k, ch) in rec.channels.iter().enumerate() {
        let ax = fig.panel(k, 0);
        ax.y_label(format!("{} [{}]", rec.channel_names[k], rec.units[k]));
        if k + 1 == rec.channels.len() {
            ax.x_label("time from trigger [ms]");
        }
        ax.line(&t, ch);
        ax.vline(0.0).label("trigger");
    }
    fig.title(format!("Sensor record at {} Hz", num(rate)));
    fig.save(rdir, stem)?;
    Ok(())
}

/// Writes the front's tables: `front.csv` (one row per slab) and `front.npz` (the slabs'
/// signals in time).
fn write_front_tables<const D: usize>(
    fs: &FrontSummary,
    a: &slabs::SlabArrivals,
    slabs: &slabs::Slabs<D>,
    dir: &Path,
) -> Result<(), RunError> {
    atomic::write_with(&dir.join("front.csv"), |w| {
        writeln!(
            w,
            "slab,distance_m,arrival_s,peak_s,peak_change,max_change,particles"
        )?;
        for k in 0..a.distance_m.len() {
            let o = |v: Option<f64>| v.map(num).unwrap_or_default();
            writeln!(
                w,
                "{k},{},{},{},{},{},{}",
                num(a.distance_m[k]),
                o(a.arrival_s[k]),
                o(a.peak_s[k]),
                o(a.peak_value[k]),
                num(a.max_change[k]),
                slabs.population[k]
            )?;
        }
        Ok(())
    })?;
    let mut npz = grainwave_io::npz::NpzWriter::compressed(&dir.join("front.npz"))?;
    let (ns, nt) = (slabs.signals.len(), slabs.time_s.len());
    npz.add_f64("t_s", &[nt], &slabs.time_s)?;
    npz.add_f64("distance_m", &[ns], &a.distance_m)?;
    let flat: Vec<f64> = slabs.signals.iter().flat_map(|s| s.iter().copied()).collect();
    npz.add_f64("signal", &[ns, nt], &flat)?;
    npz.add_strings("quantity", &[fs.quantity])?;
    npz.finish()?;
    Ok(())
}

/// Plots the front (`front_spacetime`, `front_arrivals`, `front_amplitude`) into `dir`.
fn plot_front<const D: usize>(
    fs: &FrontSummary,
    a: &slabs::SlabArrivals,
    slabs: &slabs::Slabs<D>,
    dir: &Path,
) -> Result<(), RunError> {
    let unit = if fs.quantity == "speed" {
        "mean speed [m/s]"
    } else {
        "σ change [Pa]"
    };
    plot_front_spacetime(a, slabs, unit, dir)?;
    plot_front_arrivals(fs, a, slabs, dir)?;
    let amp: Vec<f64> = a.peak_value.iter().map(|v| v.unwrap_or(f64::NAN)).collect();
    let mut fig = Figure::new();
    let ax = fig.axes();
    ax.title("Front amplitude")
        .x_label("distance from the source [m]")
        .y_label(unit);
    ax.scatter(&a.distance_m, &amp).label("first peak");
    if let Some(lam) = fs.decay_length_m {
        ax.text_axes(0.05, 0.9, format!("e-folding length {lam:.3e} m"));
    }
    fig.save(dir, "front_amplitude")?;
    Ok(())
}

/// `front_spacetime`: each slab's signal change in time, as a heat map with colour bar
/// `unit`.
fn plot_front_spacetime<const D: usize>(
    a: &slabs::SlabArrivals,
    slabs: &slabs::Slabs<D>,
    unit: &str,
    dir: &Path,
) -> Result<(), RunError> {
    let (ns, nt) = (slabs.signals.len(), slabs.time_s.len());
    let mut data = Vec::with_capacity(ns * nt);
    for s in &slabs.signals {
        let s0 = s.first().copied().unwrap_or(0.0);
        data.extend(s.iter().map(|x| x - s0));
    }
    let mut fig = Figure::new();
    let ax = fig.axes();
    ax.title("Front: space–time map")
        .x_label("time [ms]")
        .y_label("distance from the source [m]");
    ax.heatmap(&data, ns, nt)
        .extent(
            slabs.time_s[0] * 1e3,
            slabs.time_s[nt - 1] * 1e3,
            a.distance_m[0],
            a.distance_m[ns - 1],
        )
        .colormap(Colormap::Viridis)
        .colorbar(unit);
    fig.save(dir, "front_spacetime")?;
    Ok(())
}

/// `front_arrivals`: each slab's arrival and first peak against distance, with the fit
/// window and the fitted line.
fn plot_front_arrivals<const D: usize>(
    fs: &FrontSummary,
    a: &slabs::SlabArrivals,
    slabs: &slabs::Slabs<D>,
    dir: &Path,
) -> Result<(), RunError> {
    let (ns, nt) = (slabs.signals.len(), slabs.time_s.len());
    let mut fig = Figure::new();
    let ax = fig.axes();
    ax.title("Front arrival")
        .x_label("distance from the source [m]")
        .y_label("time [ms]");
    let ms = |v: &Vec<Option<f64>>| {
        v.iter()
            .map(|t| t.map_or(f64::NAN, |t| t * 1e3))
            .collect::<Vec<f64>>()
    };
    ax.scatter(&a.distance_m, &ms(&a.arrival_s))
        .label("arrival (threshold)");
    // the peaks are the front only when the fit used them; otherwise (method "arrival",
    // a wall that keeps pushing) far slabs peak on later, reflected waves
    let fitted = match fs.speed_method {
        Some("peak") => "first peak (fitted)",
        _ => "first peak (not fitted: the front is timed by arrivals)",
    };
    ax.scatter(&a.distance_m, &ms(&a.peak_s)).label(fitted);
    if fs.slabs_peak_truncated > 0 {
        // where the record ends within a rise time of the arrival: no real peak
        let t_end = slabs.time_s[nt - 1] * 1e3;
        let (dx, ty): (Vec<f64>, Vec<f64>) = (0..ns)
            .filter(|&k| fs.peak_truncated.get(k).copied().unwrap_or(false))
            .map(|k| (a.distance_m[k], t_end))
            .unzip();
        ax.scatter(&dx, &ty)
            .label("record ends before the peak (not used)")
            .marker(grainwave_io::plot::Marker::Cross);
    }
    let [w0, w1] = fs.window_m;
    if w1 > w0 {
        ax.vspan(w0, w1).label("fit window");
    }
    if let (Some(v), Some((slope, intercept))) = (fs.speed_m_per_s, fs.fit_line) {
        // distance = slope·t + intercept, drawn as t(d) over the fit window
        ax.line(
            &[w0, w1],
            &[(w0 - intercept) / slope * 1e3, (w1 - intercept) / slope * 1e3],
        )
        .label(format!("fit ({}): V = {v:.4} m/s", fs.speed_method.unwrap_or("")))
        .dashed();
    }
    fig.save(dir, "front_arrivals")?;
    Ok(())
}
