//! `grainwave pressure LOG`: read a PicoLog pressure log, calibrate it, find the flight
//! phases, plot pressure per sensor with the phases shaded, and attach pressure and phase
//! to the records of a `results.csv`. See `docs/tof.md`.
use grainwave_io::outdir::OutDir;
use grainwave_signal::config::{TimeSpec, TofConfig};
use grainwave_signal::pressure::{Context, outputs};
use grainwave_signal::{plots, results};
use std::path::{Path, PathBuf};

/// Arguments of `grainwave pressure`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// the PicoLog CSV
    pub log: PathBuf,
    /// configuration with a [pressure] section (default: tof.toml beside the log, if present)
    #[arg(long, short)]
    pub config: Option<PathBuf>,
    /// calibration gains (pressure unit per input unit), one for all or one per channel
    #[arg(long, value_delimiter = ',', value_parser = crate::cmd::flags::finite)]
    pub gain: Option<Vec<f64>>,
    /// calibration offsets (input unit), one for all or one per channel
    #[arg(long, value_delimiter = ',', value_parser = crate::cmd::flags::finite)]
    pub offset: Option<Vec<f64>>,
    /// unit after calibration (e.g. kPa)
    #[arg(long)]
    pub unit: Option<String>,
    /// pressure channels (default: all but the gravity channel)
    #[arg(long, value_delimiter = ',')]
    pub channels: Option<Vec<String>>,
    /// column with the gravity level (g) to find the flight phases from
    #[arg(long)]
    pub gravity: Option<String>,
    /// phase table (CSV start,end,phase) instead of the gravity channel
    #[arg(long)]
    pub phases: Option<PathBuf>,
    /// absolute time of t = 0 for logs with relative times (ISO 8601 or seconds since 1970)
    #[arg(long)]
    pub start_time: Option<String>,
    /// seconds added to the log's clock to match the oscilloscope's
    #[arg(long, value_parser = crate::cmd::flags::finite)]
    pub clock_offset_s: Option<f64>,
    /// results.csv of `grainwave tof` to attach pressure and phase to
    #[arg(long)]
    pub results: Option<PathBuf>,
    /// output folder (default: <log stem>-pressure)
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// replace an existing output folder
    #[arg(long)]
    pub overwrite: bool,
    /// write no plot
    #[arg(long)]
    pub no_plots: bool,
    /// no summary on the console
    #[arg(long, short)]
    pub quiet: bool,
}

/// The flag that sets each `[pressure]` key (for errors found after the flags are applied).
const FLAG_OF_KEY: [(&str, &str); 7] = [
    ("pressure.gain", "--gain"),
    ("pressure.offset", "--offset"),
    ("pressure.unit", "--unit"),
    ("pressure.channels", "--channels"),
    ("pressure.gravity_channel", "--gravity"),
    ("pressure.start_time", "--start-time"),
    ("pressure.clock_offset_s", "--clock-offset-s"),
];

/// Runs the command.
pub fn run(args: Args) -> miette::Result<()> {
    let cfg_path = args.config.clone().or_else(|| TofConfig::discover(&args.log));
    let mut cfg = match &cfg_path {
        Some(p) => TofConfig::load(p)?.pressure,
        None => Default::default(),
    };
    cfg.log = Some(args.log.clone());
    if let Some(v) = &args.gain {
        cfg.gain = v.clone();
    }
    if let Some(v) = &args.offset {
        cfg.offset = v.clone();
    }
    if let Some(u) = &args.unit {
        cfg.unit = u.clone();
    }
    if let Some(c) = &args.channels {
        cfg.channels = c.clone();
    }
    if let Some(g) = &args.gravity {
        cfg.gravity_channel = g.clone();
    }
    if let Some(p) = &args.phases {
        cfg.phase_table = Some(p.clone());
    }
    if let Some(s) = &args.start_time {
        cfg.start_time = Some(match s.parse::<f64>() {
            Ok(v) => TimeSpec::Unix(v),
            Err(_) => TimeSpec::Text(s.clone()),
        });
    }
    if let Some(c) = args.clock_offset_s {
        cfg.clock_offset_s = c;
    }
    cfg.validate(Path::new(super::flags::COMMAND_LINE), "")
        .map_err(|e| super::flags::config_to_flag(e, &FLAG_OF_KEY))?;
    let ctx = Context::load(&cfg)?.ok_or_else(|| miette::miette!("no log"))?;
    let cal = &ctx.calibrated;
    let stem = args
        .log
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "log".into());
    let target = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{stem}-pressure")));
    let out = OutDir::create(&target, args.overwrite)?;
    let gravity = (!cfg.gravity_channel.is_empty())
        .then(|| ctx.log.column(&cfg.gravity_channel))
        .flatten();
    let done = (|| -> miette::Result<Option<usize>> {
        let text = outputs::pressure_csv(&ctx, gravity);
        grainwave_io::atomic::write(&out.file("pressure.csv"), text.as_bytes())?;
        let (ph, phase_rows) = outputs::phases_table(&ctx);
        grainwave_io::atomic::write(&out.file("phases.csv"), ph.as_bytes())?;
        // attach to results
        let mut attached = None;
        if let Some(rp) = &args.results {
            let mut rs = results::read(rp)?;
            ctx.attach_all(&mut rs);
            attached = Some(
                rs.iter()
                    .filter(|r| r.pressure.is_some() || r.phase.is_some())
                    .count(),
            );
            results::write(&out.file("results_with_pressure.csv"), &rs)?;
        }
        if !args.no_plots && !cal.t_unix_s.is_empty() {
            let g = gravity.map(|g| outputs::gravity_series(&ctx, g, cfg.clock_offset_s));
            plots::pressure(
                out.path(),
                "pressure",
                cal,
                &ctx.phases,
                g.as_ref().map(|(t, v)| (t.as_slice(), v.as_slice())),
                &format!("Pressure: {}", args.log.display()),
            )?;
        }
        let stats = outputs::channel_stats(&ctx);
        grainwave_io::json::write_pretty(
            &out.file("summary.json"),
            &serde_json::json!({
                "command": "pressure",
                "log": args.log.display().to_string(),
                "config_file": cfg_path.as_ref().map(|p| p.display().to_string()),
                "samples": cal.t_unix_s.len(),
                "start": cal.t_unix_s.first().map(|t| grainwave_signal::time::format_iso(*t)),
                "end": cal.t_unix_s.last().map(|t| grainwave_signal::time::format_iso(*t)),
                "absolute_times_in_file": ctx.log.absolute_times,
                "unit": cal.unit,
                "channels": stats,
                "phase_source": ctx.phase_source,
                "phases": phase_rows,
                "results_attached": attached,
                "config": cfg,
                "provenance": grainwave_io::provenance::Provenance::current(),
            }),
        )?;
        Ok(attached)
    })();
    let attached = match done {
        Ok(a) => a,
        Err(e) => {
            out.fail(&format!("grainwave pressure failed: {e}"))?;
            return Err(e);
        }
    };
    let dir = out.commit()?;
    if !args.quiet {
        let counts = outputs::phase_counts(&ctx);
        println!(
            "{} samples of {} channel(s); phases ({}): {} × 0g, {} × 1g, {} × 1.8g",
            cal.t_unix_s.len(),
            cal.names.len(),
            ctx.phase_source,
            counts[0],
            counts[1],
            counts[2]
        );
        if let Some(n) = attached {
            println!("pressure/phase attached to {n} record(s): results_with_pressure.csv");
        }
        println!("written to {}", dir.display());
    }
    Ok(())
}
