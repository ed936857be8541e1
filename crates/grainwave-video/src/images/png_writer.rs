//! Writing grayscale PNGs: single images ([`write_png_gray`]) and frame sequences
//! ([`PngSequenceWriter`], with a `sequence.toml` sidecar carrying rate and trigger).
use super::sidecar::{SIDECAR, SequenceSidecar};
use crate::error::{Result, VideoError};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Pixel types for PNG output: `u8` (8-bit) or `u16` (16-bit).
pub trait PngPixel: Copy {
    /// bit depth
    const BITS: u8;
    /// appends big-endian sample bytes
    fn extend_be(px: &[Self], out: &mut Vec<u8>);
}
impl PngPixel for u8 {
    const BITS: u8 = 8;
    fn extend_be(px: &[u8], out: &mut Vec<u8>) {
        out.extend_from_slice(px);
    }
}
impl PngPixel for u16 {
    const BITS: u8 = 16;
    fn extend_be(px: &[u16], out: &mut Vec<u8>) {
        for v in px {
            out.extend_from_slice(&v.to_be_bytes());
        }
    }
}

/// Encodes `px` (`width*height`, top-down) as a grayscale PNG into `w`.
pub fn encode_png_gray<T: PngPixel, W: Write>(
    w: W,
    width: usize,
    height: usize,
    px: &[T],
) -> std::io::Result<()> {
    if px.len() != width * height
        || width == 0
        || height == 0
        || width > u32::MAX as usize
        || height > u32::MAX as usize
    {
        return Err(std::io::Error::other(format!(
            "{} pixels do not make a {width}×{height} image",
            px.len()
        )));
    }
    let mut enc = png::Encoder::new(w, width as u32, height as u32);
    enc.set_color(png::ColorType::Grayscale);
    enc.set_depth(if T::BITS == 8 {
        png::BitDepth::Eight
    } else {
        png::BitDepth::Sixteen
    });
    enc.set_compression(png::Compression::Fast);
    let mut wr = enc.write_header().map_err(std::io::Error::other)?;
    let mut bytes = Vec::with_capacity(px.len() * T::BITS as usize / 8);
    T::extend_be(px, &mut bytes);
    wr.write_image_data(&bytes).map_err(std::io::Error::other)?;
    wr.finish().map_err(std::io::Error::other)
}

/// Writes `px` as a grayscale PNG at `path`, atomically.
pub fn write_png_gray<T: PngPixel>(path: &Path, width: usize, height: usize, px: &[T]) -> Result<()> {
    atomic_write(path, |f| encode_png_gray(f, width, height, px))
}

/// Writes a file through a temporary beside it and a rename.
pub(crate) fn atomic_write(
    path: &Path,
    fill: impl FnOnce(&mut std::io::BufWriter<&mut std::fs::File>) -> std::io::Result<()>,
) -> Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::Builder::new()
        .permissions(grainwave_io::atomic::ordinary_permissions())
        .prefix(".grainwave-")
        .suffix(".partial")
        .tempfile_in(dir)
        .map_err(|e| VideoError::write(path, e))?;
    {
        let mut w = std::io::BufWriter::new(tmp.as_file_mut());
        fill(&mut w).map_err(|e| VideoError::write(path, e))?;
        w.flush().map_err(|e| VideoError::write(path, e))?;
    }
    tmp.persist(path).map_err(|e| VideoError::write(path, e.error))?;
    Ok(())
}

/// Writes frames as `PREFIX_000000.png`, `PREFIX_000001.png`, … into a folder, and on
/// [`finish`](Self::finish) a `sequence.toml` with rate and trigger, so that
/// [`crate::open`] reads the folder back with its timing.
#[derive(Debug)]
pub struct PngSequenceWriter {
    dir: PathBuf,
    prefix: String,
    width: usize,
    height: usize,
    bit_depth: u8,
    sidecar: SequenceSidecar,
    written: usize,
}

impl PngSequenceWriter {
    /// Starts a sequence in folder `dir` (created if missing). `frame_rate_hz` and
    /// `trigger_frame` go into the sidecar.
    pub fn create(
        dir: impl AsRef<Path>,
        width: usize,
        height: usize,
        bit_depth: u8,
        frame_rate_hz: Option<f64>,
        trigger_frame: i64,
    ) -> Result<Self> {
        let dir = dir.as_ref().to_path_buf();
        if width == 0 || height == 0 || width > u32::MAX as usize || height > u32::MAX as usize {
            return Err(VideoError::invalid(format!(
                "PNG frame size {width}×{height}: both must be positive"
            )));
        }
        if bit_depth != 8 && bit_depth != 16 {
            return Err(VideoError::invalid(format!(
                "PNG bit depth {bit_depth}: valid are 8 and 16"
            )));
        }
        if let Some(r) = frame_rate_hz
            && !(r.is_finite() && r > 0.0)
        {
            return Err(VideoError::invalid(format!(
                "frame rate {r} Hz: it must be a positive number"
            )));
        }
        std::fs::create_dir_all(&dir).map_err(|e| VideoError::write(&dir, e))?;
        Ok(PngSequenceWriter {
            dir,
            prefix: "frame".into(),
            width,
            height,
            bit_depth,
            sidecar: SequenceSidecar {
                frame_rate_hz,
                trigger_frame: Some(trigger_frame),
                pixel_pitch_m: None,
                significant_bits: None,
            },
            written: 0,
        })
    }

    /// Uses `prefix` instead of `frame` for the file names.
    pub fn with_prefix(mut self, prefix: &str) -> Self {
        self.prefix = prefix.to_string();
        self
    }

    /// Records the number of significant bits in the sidecar (e.g. 12 for 16-bit files).
    pub fn with_significant_bits(mut self, bits: u32) -> Self {
        self.sidecar.significant_bits = Some(bits);
        self
    }

    /// The path frame `i` is written to.
    pub fn frame_path(&self, i: usize) -> PathBuf {
        self.dir.join(format!("{}_{i:06}.png", self.prefix))
    }

    /// Writes the next frame (`width*height` pixels, top-down); returns its path.
    pub fn write_frame<T: PngPixel>(&mut self, px: &[T]) -> Result<PathBuf> {
        if T::BITS != self.bit_depth {
            return Err(VideoError::invalid(format!(
                "this PNG sequence is {}-bit; pass {} pixels",
                self.bit_depth,
                if self.bit_depth == 8 { "u8" } else { "u16" }
            )));
        }
        if px.len() != self.width * self.height {
            return Err(VideoError::invalid(format!(
                "frame {} has {} pixels; a {}×{} frame needs {}",
                self.written,
                px.len(),
                self.width,
                self.height,
                self.width * self.height
            )));
        }
        let p = self.frame_path(self.written);
        write_png_gray(&p, self.width, self.height, px)?;
        self.written += 1;
        Ok(p)
    }

    /// Frames written so far.
    pub fn frames_written(&self) -> usize {
        self.written
    }

    /// Writes the sidecar; returns the folder.
    pub fn finish(self) -> Result<PathBuf> {
        let text = toml::to_string(&self.sidecar)
            .map_err(|e| VideoError::invalid(format!("cannot write sequence.toml: {e}")))?;
        let p = self.dir.join(SIDECAR);
        atomic_write(&p, |w| w.write_all(text.as_bytes()))?;
        Ok(self.dir)
    }
}
