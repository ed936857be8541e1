//! Rendering a force-network folder frame by frame as a polariscope movie.
//!
//! The camera (pixel grid) is fixed for the whole movie. Frames go to a [`FrameSink`]: a PNG
//! sequence ([`PngSequence`]) or a Phantom CINE file ([`cine_sink`], 8-bit, written by
//! `grainwave-video`'s CINE writer, readable by `grainwave video` and Phantom's PCC).

use crate::error::{PhotoelasticError, Result};
use crate::image::{Image, PixelGrid};
use crate::network::Network;
use crate::optics::Optics;
use crate::render::RenderOptions;
use crate::scene::{SceneStats, render_frame};
use grainwave_video::cine::{CineWriter, CineWriterOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Where rendered frames go.
pub trait FrameSink {
    /// Accepts the next frame (`index` and `time_s` from the network's frame list).
    fn push(&mut self, image: &Image, index: u64, time_s: f64) -> Result<()>;
    /// Finishes writing; returns the files written.
    fn finish(self: Box<Self>) -> Result<Vec<PathBuf>>;
}

/// A PNG sequence `frame_NNNNN.png` plus `frames.csv` (`frame,time_s,file`) in a folder.
#[derive(Debug)]
pub struct PngSequence {
    dir: PathBuf,
    bit_depth: u8,
    full_scale: f64,
    rows: Vec<(u64, f64, String)>,
}

impl PngSequence {
    /// Writes into `dir` (created if missing); `full_scale` maps to white, `bit_depth` 8 or 16.
    pub fn new(dir: &Path, bit_depth: u8, full_scale: f64) -> Result<Self> {
        std::fs::create_dir_all(dir).map_err(|e| grainwave_io::IoError::write(dir, e))?;
        if bit_depth != 8 && bit_depth != 16 {
            return Err(PhotoelasticError::arg(
                "bit depth",
                bit_depth,
                "PNG frames are 8 or 16 bit",
                "give 8 or 16",
            ));
        }
        Ok(PngSequence {
            dir: dir.to_path_buf(),
            bit_depth,
            full_scale,
            rows: Vec::new(),
        })
    }
}

impl FrameSink for PngSequence {
    fn push(&mut self, image: &Image, index: u64, time_s: f64) -> Result<()> {
        let name = format!("frame_{index:05}.png");
        image.write_png(&self.dir.join(&name), self.bit_depth, self.full_scale)?;
        self.rows.push((index, time_s, name));
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<Vec<PathBuf>> {
        let list = self.dir.join("frames.csv");
        grainwave_io::atomic::write_with(&list, |w| {
            writeln!(w, "frame,time_s,file")?;
            for (i, t, f) in &self.rows {
                writeln!(w, "{i},{t:e},{f}")?;
            }
            Ok(())
        })?;
        let mut files: Vec<PathBuf> = self.rows.iter().map(|r| self.dir.join(&r.2)).collect();
        files.push(list);
        Ok(files)
    }
}

/// A Phantom CINE file, 8-bit monochrome, written with `grainwave-video`'s [`CineWriter`].
/// Colour images are stored as their channel mean.
pub struct CineSink {
    writer: Option<CineWriter>,
    path: PathBuf,
    full_scale: f64,
}

impl std::fmt::Debug for CineSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CineSink").field("path", &self.path).finish()
    }
}

/// The CINE output at `path`: frames of `grid`'s size, 8-bit, `full_scale` mapping to 255,
/// saved at `frame_rate_hz`; `trigger_frame` is the frame index at time 0 (may lie outside
/// the movie); `frame_count`, when known, lets the writer stream frames straight into place.
/// The object-plane pixel size is stored as the pixel pitch (a camera at magnification 1) and
/// in the description. This is the one place CINE output is created.
pub fn cine_sink(
    path: &Path,
    grid: &PixelGrid,
    frame_rate_hz: f64,
    trigger_frame: i64,
    full_scale: f64,
    frame_count: Option<usize>,
) -> Result<Box<dyn FrameSink>> {
    crate::error::positive("frame rate", frame_rate_hz)?;
    crate::error::positive("full scale", full_scale)?;
    let opts = CineWriterOptions {
        pixel_pitch_m: Some(grid.pixel_m),
        description: format!(
            "grainwave photoelastic render: polariscope images of a simulation; object-plane pixel size {:e} m, view x = {:e} m, y_top = {:e} m",
            grid.pixel_m, grid.x_left_m, grid.y_top_m
        ),
        frame_count,
        ..CineWriterOptions::default()
    };
    let writer = CineWriter::create_with(
        path,
        grid.width,
        grid.height,
        8,
        frame_rate_hz,
        trigger_frame,
        opts,
    )?;
    Ok(Box::new(CineSink {
        writer: Some(writer),
        path: path.to_path_buf(),
        full_scale,
    }))
}

impl FrameSink for CineSink {
    fn push(&mut self, image: &Image, _index: u64, _time_s: f64) -> Result<()> {
        image.check_finite(&self.path.display().to_string())?;
        let gray = image.to_gray();
        let w = self.writer.as_mut().ok_or_else(|| {
            PhotoelasticError::arg(
                "CINE",
                self.path.display(),
                "the file is already finished",
                "create a new sink",
            )
        })?;
        w.write_frame(&gray.to_u8(self.full_scale))?;
        Ok(())
    }

    fn finish(mut self: Box<Self>) -> Result<Vec<PathBuf>> {
        let w = self.writer.take().ok_or_else(|| {
            PhotoelasticError::arg(
                "CINE",
                self.path.display(),
                "the file is already finished",
                "create a new sink",
            )
        })?;
        Ok(vec![w.finish()?])
    }
}

/// What was rendered for one frame.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct FrameReport {
    /// frame index
    pub index: u64,
    /// simulation time [s]
    pub time_s: f64,
    /// conversion statistics
    pub stats: SceneStats,
    /// mean intensity of the frame (channel mean)
    pub mean_intensity: f64,
}

/// Options of a movie beyond the optics and the camera.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct MovieOptions {
    /// per-pixel rendering options
    pub render: RenderOptions,
    /// Gaussian noise added to each frame (σ in units of I₀), 0 for none
    pub noise: f64,
    /// seed of the noise (frame k uses seed + k)
    pub seed: u64,
    /// first and one-past-last position in the frame list to render
    pub frames: (usize, usize),
}

/// Renders frames `opts.frames` of `network` through `optics` onto `grid` into `sink`;
/// `progress(done, total)` is called after each frame.
pub fn render_movie(
    network: &Network,
    optics: &Optics,
    grid: &PixelGrid,
    opts: &MovieOptions,
    sink: &mut dyn FrameSink,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Vec<FrameReport>> {
    let (a, b) = (opts.frames.0, opts.frames.1.min(network.frames.len()));
    if a >= b {
        return Err(PhotoelasticError::arg(
            "frames",
            format!("{}..{}", opts.frames.0, opts.frames.1),
            format!("selects no frame (the network has {})", network.frames.len()),
            "give a range of frame positions within the list, e.g. 0..10",
        ));
    }
    let mut reports = Vec::with_capacity(b - a);
    for k in a..b {
        let frame = network.load(k)?;
        let (mut img, stats) = render_frame(&frame, optics, grid, &opts.render)?;
        img.add_gaussian_noise(opts.noise * optics.i0, opts.seed.wrapping_add(k as u64))?;
        let mean = img.data.iter().sum::<f64>() / img.data.len() as f64;
        sink.push(&img, frame.index, frame.time_s)?;
        reports.push(FrameReport {
            index: frame.index,
            time_s: frame.time_s,
            stats,
            mean_intensity: mean,
        });
        progress(k + 1 - a, b - a);
    }
    Ok(reports)
}

/// Timing of the frames at positions `a..b` of the list as a movie with a constant rate:
/// (frame rate [Hz] from the median spacing, the index within the movie of the frame at t = 0
/// (the CINE trigger), whether the spacing is uniform to 1e-6). `None` for fewer than two
/// frames or non-increasing times.
pub fn movie_timing(network: &Network, frames: (usize, usize)) -> Option<(f64, i64, bool)> {
    let list = network.frames.get(frames.0..frames.1.min(network.frames.len()))?;
    let mut dt: Vec<f64> = list.windows(2).map(|w| w[1].time_s - w[0].time_s).collect();
    if dt.is_empty() {
        return None;
    }
    dt.sort_by(|a, b| a.total_cmp(b));
    let m = dt[dt.len() / 2];
    if !m.is_finite() || m <= 0.0 {
        return None;
    }
    let uniform = dt.iter().all(|d| (d - m).abs() <= 1e-6 * m);
    let trigger = (-list[0].time_s / m).round();
    Some((
        1.0 / m,
        trigger.clamp(i64::MIN as f64, i64::MAX as f64) as i64,
        uniform,
    ))
}
