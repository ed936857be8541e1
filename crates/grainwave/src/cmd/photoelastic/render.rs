//! `grainwave photoelastic render`: a force-network folder as a polariscope movie.

use super::{OpticsArgs, arg_err, finish, non_negative};
use clap::{Args as ClapArgs, ValueEnum};
use grainwave_io::outdir::OutDir;
use grainwave_io::provenance::Provenance;
use grainwave_photoelastic::g2::{G2Variant, particle_g2};
use grainwave_photoelastic::image::{Image, PixelGrid};
use grainwave_photoelastic::movie::{
    FrameSink, MovieOptions, PngSequence, cine_sink, movie_timing, render_movie,
};
use grainwave_photoelastic::network::Network;
use grainwave_photoelastic::plots::intensity_trace_figure;
use grainwave_photoelastic::render::RenderOptions;
use grainwave_photoelastic::scene::{bounds, disks_of_frame, fit_grid};
use miette::IntoDiagnostic;
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum MovieFormat {
    /// PNG sequence frames/frame_NNNNN.png with frames/frames.csv
    Png,
    /// Phantom CINE, 8-bit (movie.cine)
    Cine,
}

/// Arguments of `grainwave photoelastic render`.
#[derive(ClapArgs, Debug)]
#[command(allow_negative_numbers = true)]
pub struct RenderArgs {
    /// The force-network folder (frames.csv, particles_NNNNN.csv, contacts_NNNNN.csv).
    #[arg(long)]
    pub network: PathBuf,
    #[command(flatten)]
    pub optics: OpticsArgs,
    /// Image width [px].
    #[arg(long, default_value_t = 512, value_parser = crate::cmd::flags::count)]
    pub width: usize,
    /// Image height [px] (default: from the aspect ratio of the view).
    #[arg(long, value_parser = crate::cmd::flags::count)]
    pub height: Option<usize>,
    /// The view x0,x1,y0,y1 [m] (default: the first frame's particles plus --margin).
    #[arg(long, value_delimiter = ',', value_name = "X0,X1,Y0,Y1", value_parser = crate::cmd::flags::finite)]
    pub view: Option<Vec<f64>>,
    /// Relative margin around the particles.
    #[arg(long, default_value_t = 0.02, value_parser = crate::cmd::flags::non_negative)]
    pub margin: f64,
    /// Frames to render, as positions START..END in frames.csv (END exclusive).
    #[arg(long)]
    pub frames: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = MovieFormat::Png)]
    pub format: MovieFormat,
    /// Frame rate of the movie [Hz] (default: from the median spacing of the frame times).
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub frame_rate: Option<f64>,
    /// PNG bit depth (8 or 16).
    #[arg(long, default_value_t = 8, value_parser = crate::cmd::flags::bit_depth)]
    pub bit_depth: u8,
    /// Sub-samples per pixel axis.
    #[arg(long, default_value_t = 1, value_parser = crate::cmd::flags::count)]
    pub supersample: usize,
    /// Gaussian noise σ per frame, in units of I₀.
    #[arg(long, default_value_t = 0.0, value_parser = crate::cmd::flags::non_negative)]
    pub noise: f64,
    /// Noise seed (frame k uses seed + k).
    #[arg(long, default_value_t = 1, value_parser = crate::cmd::flags::natural_u64)]
    pub seed: u64,
    /// Also write g2.csv: G² and the summed contact force of every particle in every frame.
    #[arg(long)]
    pub g2: bool,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
}

fn parse_range(s: &str, n: usize) -> miette::Result<(usize, usize)> {
    let bad = || arg_err("--frames", s, "is not a range START..END", "e.g. --frames 0..100");
    let (a, b) = s.split_once("..").ok_or_else(bad)?;
    let a = if a.is_empty() {
        0
    } else {
        a.trim().parse().map_err(|_| bad())?
    };
    let b = if b.is_empty() {
        n
    } else {
        b.trim().parse().map_err(|_| bad())?
    };
    Ok((a, b))
}

/// A sink that also measures per-particle G² on each frame.
struct G2Sink<'a> {
    inner: &'a mut dyn FrameSink,
    /// (frame, time, particle id, G² or None, pixels, Σ|F|)
    rows: Vec<(u64, f64, i64, Option<f64>, usize, f64)>,
    grid: PixelGrid,
    network: &'a Network,
    i0: f64,
    frame_pos: std::collections::HashMap<u64, usize>,
}

impl FrameSink for G2Sink<'_> {
    fn push(&mut self, image: &Image, index: u64, time_s: f64) -> grainwave_photoelastic::Result<()> {
        self.inner.push(image, index, time_s)?;
        let k = self.frame_pos[&index];
        let frame = self.network.load(k)?;
        let (disks, _) = disks_of_frame(&frame)?;
        let gray = image.to_gray();
        for (p, d) in frame.particles.iter().zip(&disks) {
            let total: f64 = d.disk.contacts.iter().map(|c| c.magnitude()).sum();
            match particle_g2(
                &gray,
                &self.grid,
                d.centre_m,
                p.radius_m,
                0.96,
                G2Variant::Daniels4,
                self.i0,
            ) {
                Ok(g) => self
                    .rows
                    .push((index, time_s, p.id, Some(g.mean), g.pixels, total)),
                Err(_) => self.rows.push((index, time_s, p.id, None, 0, total)),
            }
        }
        Ok(())
    }
    fn finish(self: Box<Self>) -> grainwave_photoelastic::Result<Vec<PathBuf>> {
        Ok(vec![])
    }
}

pub(super) fn run_render(a: RenderArgs) -> miette::Result<()> {
    let optics = a.optics.optics()?;
    let net = Network::open(&a.network)?;
    let frames = match &a.frames {
        Some(s) => parse_range(s, net.frames.len())?,
        None => (0, net.frames.len()),
    };
    for (flag, v) in [("--width", Some(a.width)), ("--height", a.height)] {
        if let Some(v) = v
            && !(1..=8192).contains(&v)
        {
            return Err(arg_err(flag, v, "must be 1..=8192 pixels", "e.g. --width 512"));
        }
    }
    let grid = match &a.view {
        Some(v) => {
            if v.len() != 4 || !(v[1] > v[0] && v[3] > v[2]) {
                return Err(arg_err(
                    "--view",
                    format!("{v:?}"),
                    "needs x0 < x1 and y0 < y1",
                    "e.g. --view 0,0.1,0,0.05",
                ));
            }
            fit_grid((v[0], v[1], v[2], v[3]), 0.0, a.width, a.height)?
        }
        None => {
            let first = net.load(frames.0.min(net.frames.len() - 1))?;
            let b = bounds(&first.particles).ok_or_else(|| {
                arg_err(
                    "--network",
                    a.network.display(),
                    "the first frame has no particles",
                    "give --view",
                )
            })?;
            fit_grid(b, a.margin, a.width, a.height)?
        }
    };
    non_negative("--noise", a.noise)?;
    let (first, end) = (frames.0, frames.1.min(net.frames.len()));
    if first >= end {
        return Err(arg_err(
            "--frames",
            format!("{}..{}", frames.0, frames.1),
            &format!("selects no frame (the network lists {})", net.frames.len()),
            "give positions within frames.csv, e.g. --frames 0..10",
        ));
    }
    let timing = movie_timing(&net, (first, end));
    let rate = match a.frame_rate {
        Some(r) => Some(super::positive("--frame-rate", r)?),
        None => timing.map(|t| t.0),
    };
    let trigger = match (a.frame_rate, timing) {
        (None, Some(t)) => t.1,
        _ => (-net.frames[first].time_s * rate.unwrap_or(1.0)).round() as i64,
    };
    let uniform = timing.map(|t| t.2);
    if matches!(a.format, MovieFormat::Cine) {
        if rate.is_none() {
            return Err(arg_err(
                "--frame-rate",
                "missing",
                "a CINE file needs a frame rate, and the frame times do not give one (one frame, or equal times)",
                "give --frame-rate HZ",
            ));
        }
        if uniform == Some(false) {
            eprintln!(
                "warning: the frame times are not evenly spaced; the CINE file assumes a constant rate of {:.6e} Hz",
                rate.unwrap_or(0.0)
            );
        }
    }
    let out = OutDir::create(&a.out, a.overwrite)?;
    let result = (|| -> miette::Result<serde_json::Value> {
        let opts = MovieOptions {
            render: RenderOptions {
                supersample: a.supersample,
            },
            noise: a.noise,
            seed: a.seed,
            frames,
        };
        let mut sink: Box<dyn FrameSink> = match a.format {
            MovieFormat::Png => Box::new(PngSequence::new(&out.file("frames"), a.bit_depth, optics.i0)?),
            MovieFormat::Cine => cine_sink(
                &out.file("movie.cine"),
                &grid,
                rate.unwrap_or(1.0),
                trigger,
                optics.i0,
                Some(end - first),
            )?,
        };
        let total = frames.1.min(net.frames.len()).saturating_sub(frames.0) as u64;
        let bar = indicatif::ProgressBar::new(total);
        bar.set_style(
            indicatif::ProgressStyle::with_template("rendering {bar:40} {pos}/{len} frames {eta}")
                .into_diagnostic()?,
        );
        let mut progress = |done: usize, _total: usize| bar.set_position(done as u64);
        let (reports, g2_rows) = if a.g2 {
            let frame_pos = net.frames.iter().enumerate().map(|(k, f)| (f.index, k)).collect();
            let mut g = G2Sink {
                inner: sink.as_mut(),
                rows: Vec::new(),
                grid,
                network: &net,
                i0: optics.i0,
                frame_pos,
            };
            let r = render_movie(&net, &optics, &grid, &opts, &mut g, &mut progress)?;
            (r, Some(g.rows))
        } else {
            (
                render_movie(&net, &optics, &grid, &opts, sink.as_mut(), &mut progress)?,
                None,
            )
        };
        bar.finish_and_clear();
        let files = sink.finish()?;
        let t: Vec<f64> = reports.iter().map(|r| r.time_s).collect();
        let m: Vec<f64> = reports.iter().map(|r| r.mean_intensity).collect();
        intensity_trace_figure(&t, &m).save(out.path(), "intensity")?;
        if let Some(rows) = g2_rows {
            grainwave_io::atomic::write_with(&out.file("g2.csv"), |w| {
                writeln!(w, "frame,time_s,particle_id,g2,g2_pixels,force_sum_n")?;
                for (f, t, id, g, n, tot) in &rows {
                    let g = g.map(|v| format!("{v:e}")).unwrap_or_default();
                    writeln!(w, "{f},{t:e},{id},{g},{n},{tot:e}")?;
                }
                Ok(())
            })?;
            let (fx, gy): (Vec<f64>, Vec<f64>) = rows.iter().filter_map(|r| r.3.map(|g| (r.5, g))).unzip();
            let mut fig = grainwave_io::plot::Figure::new();
            let ax = fig.axes();
            ax.title("G² per particle and frame against the summed contact force")
                .x_label("Σ|F| on the particle [N]")
                .y_label("mean G² [1/px²]");
            ax.scatter(&fx, &gy).alpha(0.5);
            fig.save(out.path(), "g2_vs_force")?;
        }
        Ok(json!({
            "command": "photoelastic render",
            "provenance": Provenance::current(),
            "network": a.network,
            "optics": optics,
            "camera": grid,
            "render": opts,
            "format": format!("{:?}", a.format).to_lowercase(),
            "frame_rate_hz": rate,
            "frame_times_uniform": uniform,
            "trigger_frame": trigger,
            "frames_rendered": reports.len(),
            "files": files.len(),
            "g2": a.g2.then_some("g2.csv, g2_vs_force.png (G² variant daniels4, mask 0.96 R, intensities / I₀)"),
            "plots": ["intensity.png", "intensity.svg"],
            "frames": reports,
        }))
    })();
    finish(out, result)
}
