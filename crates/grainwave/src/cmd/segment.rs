//! `grainwave segment STREAM`: cut a continuous recording into triggered records the way
//! the oscilloscope did (level and slope on a channel, pre-/post-trigger samples,
//! hold-off). The records go to `OUT/records/` (so `grainwave tof OUT/records` reads
//! them), with `segments.csv` and `summary.json` beside. See `docs/tof.md`.
use grainwave_io::outdir::OutDir;
use grainwave_signal::read::{ReadOptions, read_record};
use grainwave_signal::segment::{Slope, TriggerSpec, segment};
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `grainwave segment`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// continuous recording (any record format: .csv/.txt, .mat, .npz, .npy)
    pub stream: PathBuf,
    /// trigger channel (name, e.g. `A` or `Channel A`)
    #[arg(long)]
    pub trigger: String,
    /// trigger level in the channel's unit (V for voltage channels)
    #[arg(long, value_parser = crate::cmd::flags::finite)]
    pub level: f64,
    /// rising, falling or either
    #[arg(long, default_value = "rising")]
    pub slope: String,
    /// samples before the trigger
    #[arg(long, default_value_t = 5000, value_parser = crate::cmd::flags::index)]
    pub pre: usize,
    /// samples from the trigger on (trigger sample included)
    #[arg(long, default_value_t = 20000, value_parser = crate::cmd::flags::count)]
    pub post: usize,
    /// samples after a record before the next trigger is accepted
    #[arg(long, default_value_t = 0, value_parser = crate::cmd::flags::index)]
    pub holdoff: usize,
    /// record format written: npz (sensor record) or csv (PicoScope layout)
    #[arg(long, default_value = "npz")]
    pub format: String,
    /// unit of channels whose file has none (.mat, .npy)
    #[arg(long, default_value = "V")]
    pub default_unit: String,
    /// output folder (default: <stream stem>-records)
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// replace an existing output folder
    #[arg(long)]
    pub overwrite: bool,
    /// no summary on the console
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Serialize)]
struct Segment {
    index: usize,
    file: String,
    trigger_sample: usize,
    trigger_time_s: f64,
    start: Option<String>,
}

fn bad(flag: &str, msg: String, help: &str) -> miette::Report {
    super::flags::flag_err(flag, msg, help)
}

/// Runs the command.
pub fn run(args: Args) -> miette::Result<()> {
    let slope = match args.slope.as_str() {
        "rising" => Slope::Rising,
        "falling" => Slope::Falling,
        "either" => Slope::Either,
        s => {
            return Err(bad(
                "--slope",
                format!("unknown slope `{s}`"),
                "rising, falling or either",
            ));
        }
    };
    if !args.level.is_finite() {
        return Err(bad(
            "--level",
            format!("{}", args.level),
            "a finite level in the channel's unit",
        ));
    }
    let csv = match args.format.as_str() {
        "npz" => false,
        "csv" => true,
        f => return Err(bad("--format", format!("unknown format `{f}`"), "npz or csv")),
    };
    let stream = read_record(
        &args.stream,
        &ReadOptions {
            default_unit: args.default_unit.clone(),
        },
    )?;
    let channel = stream.channel_index(&args.trigger).ok_or_else(|| {
        bad(
            "--trigger",
            format!("no channel `{}` in {}", args.trigger, args.stream.display()),
            &format!("channels: {}", stream.channel_names.join(", ")),
        )
    })?;
    let spec = TriggerSpec {
        channel,
        level: args.level,
        slope,
        n_pre: args.pre,
        n_post: args.post,
        holdoff: args.holdoff,
    };
    let (records, triggers) = segment(&stream, &spec)?;
    let stem = args
        .stream
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "stream".into());
    let target = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{stem}-records")));
    let out = OutDir::create(&target, args.overwrite)?;
    let mut segs = Vec::new();
    let written = (|| -> miette::Result<()> {
        let rec_dir = out.file("records");
        std::fs::create_dir_all(&rec_dir).map_err(|e| grainwave_io::IoError::write(&rec_dir, e))?;
        for (k, (r, &i)) in records.iter().zip(&triggers.accepted).enumerate() {
            let name = format!("records/{stem}_{:05}.{}", k + 1, if csv { "csv" } else { "npz" });
            let p = out.file(&name);
            if csv {
                r.write_csv(&p)?;
            } else {
                r.write_npz(&p, false)?;
            }
            segs.push(Segment {
                index: k + 1,
                file: name,
                trigger_sample: i,
                trigger_time_s: stream.t_s[i],
                start: r.start_unix_s.map(grainwave_signal::time::format_iso),
            });
        }
        let mut rows = vec!["index,file,trigger_sample,trigger_time_s,start".to_string()];
        for s in &segs {
            rows.push(format!(
                "{},{},{},{},{}",
                s.index,
                s.file,
                s.trigger_sample,
                grainwave_signal::results::num(s.trigger_time_s),
                s.start.clone().unwrap_or_default()
            ));
        }
        grainwave_io::atomic::write(&out.file("segments.csv"), (rows.join("\n") + "\n").as_bytes())?;
        grainwave_io::json::write_pretty(
            &out.file("summary.json"),
            &serde_json::json!({
                "command": "segment",
                "stream": args.stream.display().to_string(),
                "samples": stream.len(),
                "dt_s": stream.dt_s,
                "channels": stream.channel_names,
                "trigger": {
                    "channel": stream.channel_names[channel],
                    "level": args.level,
                    "unit": stream.units[channel],
                    "slope": args.slope,
                    "pre_samples": args.pre,
                    "post_samples": args.post,
                    "holdoff_samples": args.holdoff,
                },
                "records": segs.len(),
                "too_early": triggers.too_early,
                "too_late": triggers.too_late,
                "segments": segs,
                "provenance": grainwave_io::provenance::Provenance::current(),
            }),
        )?;
        Ok(())
    })();
    if let Err(e) = written {
        out.fail(&format!("grainwave segment failed: {e}"))?;
        return Err(e);
    }
    let dir = out.commit()?;
    if !args.quiet {
        println!(
            "{} record(s) of {} samples from {} ({} trigger(s) too early, {} too late) in {}",
            records.len(),
            args.pre + args.post,
            args.stream.display(),
            triggers.too_early,
            triggers.too_late,
            dir.display()
        );
    }
    Ok(())
}
