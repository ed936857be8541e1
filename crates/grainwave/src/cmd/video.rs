//! `grainwave video`: Phantom CINE files and image sequences — header info, wave fronts in
//! ROIs (Fig. 3.9), difference frames (Fig. 3.13), drop batches (Fig. 3.10–3.12), and
//! synthetic test movies. See `docs/video.md`.
use grainwave_io::outdir::OutDir;
use grainwave_io::provenance::Provenance;
use grainwave_video::batch::Batch;
use grainwave_video::diff::{self, DiffMode, Stretch};
use grainwave_video::front::{BaselineSpec, FrontConfig, PickTime};
use grainwave_video::images::{PngSequenceWriter, SequenceOptions};
use grainwave_video::pick::{PickerConfig, Polarity};
use grainwave_video::roi::{Roi, RoiFile, SumOptions};
use grainwave_video::{OpenOptions, VideoMeta};
use indicatif::{ProgressBar, ProgressStyle};
use miette::{IntoDiagnostic, Result, miette};
use std::path::{Path, PathBuf};

mod difference;
mod front;

/// Arguments of `grainwave video`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    cmd: Sub,
}

#[derive(clap::Subcommand, Debug)]
enum Sub {
    /// Header of a movie: size, frames, bit depth, rate, trigger, duration, camera.
    Info(InfoArgs),
    /// Summed intensity in ROIs, arrival picks (line pairs), time of flight, speed, plots.
    Front(front::FrontArgs),
    /// Difference frames |I(n) − I(n−k)| or |I(n) − I(ref)| as PNGs and an animation.
    Diff(difference::DiffArgs),
    /// Many drop recordings at several heights: speed statistics and power-law fits.
    Batch(BatchArgs),
    /// Write a synthetic movie of a front moving at a known speed (for tests and demos).
    Synth(SynthArgs),
}

/// Options shared by commands that open a movie.
#[derive(clap::Args, Debug, Clone)]
struct OpenArgs {
    /// P10 files: map codes through the LinLUT to linear 12-bit values (default: raw codes)
    #[arg(long)]
    linearize: bool,
    /// image sequences: frame rate [Hz] (CINE files carry their own)
    #[arg(long, value_name = "HZ", value_parser = crate::cmd::flags::positive)]
    frame_rate: Option<f64>,
    /// image sequences: index of the trigger frame (time 0); default 0
    #[arg(long, value_name = "N", value_parser = crate::cmd::flags::int)]
    trigger_frame: Option<i64>,
}

impl OpenArgs {
    fn options(&self) -> OpenOptions {
        OpenOptions {
            linearize_p10: self.linearize,
            sequence: SequenceOptions {
                frame_rate_hz: self.frame_rate,
                trigger_frame: self.trigger_frame,
                pixel_pitch_m: None,
            },
        }
    }
}

/// Output folder options.
#[derive(clap::Args, Debug, Clone)]
struct OutArgs {
    /// output folder (default `runs/<file stem>-<command>/`)
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// replace the output folder if it exists
    #[arg(long)]
    overwrite: bool,
}

#[derive(clap::Args, Debug)]
struct InfoArgs {
    /// CINE file, TIFF, PNG, folder of images or glob pattern
    file: PathBuf,
    /// print JSON instead of text
    #[arg(long)]
    json: bool,
    /// also write `summary.json` into this folder
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// replace the output folder if it exists
    #[arg(long)]
    overwrite: bool,
    #[command(flatten)]
    open: OpenArgs,
}

#[derive(clap::Args, Debug)]
struct BatchArgs {
    /// batch file (TOML) listing series, heights and recordings
    file: PathBuf,
    /// skip the plots
    #[arg(long)]
    no_plots: bool,
    #[command(flatten)]
    out: OutArgs,
}

#[derive(clap::Args, Debug)]
struct SynthArgs {
    /// output: a `.cine` file, or a folder for a 16-bit PNG sequence with `--png`
    output: PathBuf,
    /// write a 16-bit PNG sequence instead of an 8-bit CINE
    #[arg(long)]
    png: bool,
    #[arg(long, default_value_t = 128, value_parser = crate::cmd::flags::count)]
    width: usize,
    #[arg(long, default_value_t = 256, value_parser = crate::cmd::flags::count)]
    height: usize,
    #[arg(long, default_value_t = 200, value_parser = crate::cmd::flags::count)]
    frames: usize,
    /// frame rate [Hz]
    #[arg(long, default_value_t = 40_000.0, value_parser = crate::cmd::flags::positive)]
    rate: f64,
    /// trigger frame index
    #[arg(long, default_value_t = 50, value_parser = crate::cmd::flags::int)]
    trigger: i64,
    /// front speed [px/frame], downwards
    #[arg(long, default_value_t = 2.0, value_parser = crate::cmd::flags::positive)]
    speed: f64,
    /// frame at which the front enters the top row
    #[arg(long, default_value_t = 60.0, value_parser = crate::cmd::flags::finite)]
    start_frame: f64,
    /// frames over which a row brightens
    #[arg(long, default_value_t = 4.0, value_parser = crate::cmd::flags::non_negative)]
    rise: f64,
    /// peak-to-peak noise [gray levels]
    #[arg(long, default_value_t = 6.0, value_parser = crate::cmd::flags::non_negative)]
    noise: f64,
    /// draw a packing of disks that light up
    #[arg(long)]
    disks: bool,
    /// noise seed
    #[arg(long, default_value_t = 1, value_parser = crate::cmd::flags::natural_u64)]
    seed: u64,
}

/// Runs `grainwave video`.
pub fn run(args: Args) -> Result<()> {
    match args.cmd {
        Sub::Info(a) => info(a),
        Sub::Front(a) => front::front(a),
        Sub::Diff(a) => difference::diff_cmd(a),
        Sub::Batch(a) => batch(a),
        Sub::Synth(a) => synth(a),
    }
}

fn progress(len: usize, what: &str) -> ProgressBar {
    let pb = ProgressBar::new(len as u64);
    if let Ok(s) = ProgressStyle::with_template("{msg} {bar:40} {pos}/{len} {eta}") {
        pb.set_style(s);
    }
    pb.set_message(what.to_string());
    pb
}

/// `runs/<stem>-<cmd>` for `file` (a file, folder or glob).
fn default_out(file: &Path, cmd: &str) -> PathBuf {
    let mut p = file.to_path_buf();
    while p.to_string_lossy().contains(['*', '?', '[']) {
        match p.parent() {
            Some(q) => p = q.to_path_buf(),
            None => break,
        }
    }
    let stem = p
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "movie".into());
    PathBuf::from("runs").join(format!("{stem}-{cmd}"))
}

fn parse_range(spec: Option<&str>, n: usize) -> Result<std::ops::Range<usize>> {
    let Some(s) = spec else { return Ok(0..n) };
    let bad = || {
        miette!(
            "--frames `{s}`: expected START:END with 0 <= START < END <= {n} (END exclusive; either may be empty)"
        )
    };
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let a = if a.is_empty() {
        0
    } else {
        a.parse().map_err(|_| bad())?
    };
    let b = if b.is_empty() {
        n
    } else {
        b.parse().map_err(|_| bad())?
    };
    if a >= b || b > n {
        return Err(bad());
    }
    Ok(a..b)
}

/// Runs `body` in the run folder; on error writes `failure.txt` and returns the error.
fn in_outdir(
    out: &OutArgs,
    file: &Path,
    cmd: &str,
    body: impl FnOnce(&OutDir) -> Result<()>,
) -> Result<PathBuf> {
    let target = out.out.clone().unwrap_or_else(|| default_out(file, cmd));
    let dir = OutDir::create(&target, out.overwrite)?;
    match body(&dir) {
        Ok(()) => Ok(dir.commit()?),
        Err(e) => {
            let _ = dir.fail(&format!("{e:?}"));
            Err(e)
        }
    }
}

fn meta_text(m: &VideoMeta) -> String {
    let mut s = String::new();
    let mut line = |k: &str, v: String| s.push_str(&format!("{k:<18} {v}\n"));
    line("file", m.path.display().to_string());
    line("container", m.container.clone());
    line(
        "pixels",
        format!(
            "{} × {} px, {}, {} significant bits{}",
            m.width,
            m.height,
            m.pixel_format.describe(),
            m.significant_bits,
            if m.linearized { " (linearised)" } else { "" }
        ),
    );
    line("frames", m.frame_count.to_string());
    line(
        "frame rate",
        m.frame_rate_hz
            .map(|r| format!("{r} frames/s"))
            .unwrap_or_else(|| "unknown (pass --frame-rate)".into()),
    );
    line(
        "duration",
        m.duration_s()
            .map(|d| format!("{:.6} s", d))
            .unwrap_or_else(|| "unknown".into()),
    );
    line(
        "first image no",
        format!("{} (relative to the trigger)", m.first_image_no),
    );
    line(
        "trigger frame",
        m.trigger_index()
            .map(|i| format!("index {i}"))
            .unwrap_or_else(|| "outside the saved frames".into()),
    );
    line("frame times", format!("{:?}", m.time_source).to_lowercase());
    if let Some(e) = m.exposure_s {
        line("exposure", format!("{:.3} µs", e * 1e6));
    }
    if let (Some(b), Some(w)) = (m.black_level, m.white_level) {
        line("black/white", format!("{b} / {w}"));
    }
    if let Some(p) = m.pixel_pitch_m {
        line("pixel pitch", format!("{:.2} µm (sensor)", p * 1e6));
    }
    if let Some(c) = &m.camera {
        if let Some(v) = c.serial {
            line("camera serial", v.to_string());
        }
        if let Some(v) = c.software_version {
            line("PCC software", format!("{v} (SETUP {} bytes)", c.setup_length));
        }
        if let Some(v) = c.recording_frame_rate_hz {
            line(
                "recording rate",
                format!("{v} frames/s, decimation {}", c.decimation.unwrap_or(1.0)),
            );
        }
        if let Some(v) = &c.description {
            line("description", v.clone());
        }
        if let Some(v) = &c.lens {
            line("lens", v.clone());
        }
    }
    for w in &m.warnings {
        line("warning", w.clone());
    }
    s
}

fn info(a: InfoArgs) -> Result<()> {
    let src = grainwave_video::open(&a.file, a.open.options())?;
    let m = src.meta().clone();
    let t0 = src.frame_time_s(0);
    let t1 = src.frame_time_s(m.frame_count - 1);
    let doc = serde_json::json!({ "meta": m, "first_frame_time_s": t0, "last_frame_time_s": t1, "provenance": Provenance::current() });
    if a.json {
        println!("{}", serde_json::to_string_pretty(&doc).into_diagnostic()?);
    } else {
        print!("{}", meta_text(&m));
        if let (Some(t0), Some(t1)) = (t0, t1) {
            println!("{:<18} {t0:.6} s … {t1:.6} s", "time range");
        }
    }
    if let Some(out) = a.out {
        let dir = OutDir::create(&out, a.overwrite)?;
        grainwave_io::json::write_pretty(&dir.file("summary.json"), &doc)?;
        dir.commit()?;
    }
    Ok(())
}

fn batch(a: BatchArgs) -> Result<()> {
    let b = Batch::read(&a.file)?;
    let path = in_outdir(&a.out, &a.file, "batch", |dir| {
        let pb = progress(b.recordings(), "recordings");
        let r = b.run(&mut |_, d, _| pb.set_position(d as u64));
        pb.finish_and_clear();
        grainwave_video::report::batch_csv(&dir.file("drops.csv"), &dir.file("heights.csv"), &r)?;
        if !a.no_plots {
            grainwave_video::plots::batch(dir.path(), &r, b.histogram_bins)?;
        }
        let failed = r.drops.iter().filter(|d| !d.status.starts_with("ok")).count();
        let summary = serde_json::json!({
            "command": "video batch",
            "input": a.file,
            "g_m_per_s2": b.g_m_per_s2,
            "recordings": b.recordings(),
            "failed": failed,
            "series": r.series,
            "provenance": Provenance::current(),
        });
        grainwave_io::json::write_pretty(&dir.file("summary.json"), &summary)?;
        for s in &r.series {
            match (&s.fit, &s.fit_error) {
                (Some(f), _) => println!(
                    "{}: v = {:.4} · u^({:.4} ± {:.4})  ({} heights{})",
                    s.name,
                    f.prefactor,
                    f.exponent,
                    f.exponent_se,
                    f.n,
                    if f.weighted { ", weighted" } else { "" }
                ),
                (None, Some(e)) => eprintln!("{}: no fit: {e}", s.name),
                _ => {}
            }
        }
        for d in r.drops.iter().filter(|d| !d.status.starts_with("ok")) {
            eprintln!(
                "left out {}: {}",
                d.file
                    .as_ref()
                    .map(|p| p.display().to_string())
                    .unwrap_or_default(),
                d.status
            );
        }
        Ok(())
    })?;
    println!("wrote {}", path.display());
    Ok(())
}

fn synth(a: SynthArgs) -> Result<()> {
    let spec = grainwave_video::synth::SyntheticFront {
        width: a.width,
        height: a.height,
        frames: a.frames,
        frame_rate_hz: a.rate,
        trigger_frame: a.trigger,
        start_frame: a.start_frame,
        speed_px_per_frame: a.speed,
        rise_frames: a.rise,
        noise: a.noise,
        disks: a.disks,
        seed: a.seed,
        ..Default::default()
    };
    if !(a.speed.is_finite() && a.speed > 0.0) {
        return Err(miette!(
            "--speed {}: it must be a positive number of px/frame",
            a.speed
        ));
    }
    if a.png {
        let mut w = PngSequenceWriter::create(&a.output, a.width, a.height, 16, Some(a.rate), a.trigger)?;
        for k in 0..a.frames {
            w.write_frame(&spec.frame_u16(k, 256.0))?;
        }
        w.finish()?;
    } else {
        spec.write_cine(&a.output)?;
    }
    println!(
        "wrote {} ({} frames, front at {} px/frame = {} px/s)",
        a.output.display(),
        a.frames,
        a.speed,
        a.speed * a.rate
    );
    Ok(())
}
