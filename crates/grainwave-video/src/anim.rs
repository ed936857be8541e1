//! Animated grayscale output: GIF and APNG, streamed frame by frame, atomic on `finish`.
use crate::error::{Result, VideoError};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

fn temp_beside(target: &Path) -> Result<tempfile::NamedTempFile> {
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    tempfile::Builder::new()
        .permissions(grainwave_io::atomic::ordinary_permissions())
        .prefix(".grainwave-anim-")
        .suffix(".partial")
        .tempfile_in(dir)
        .map_err(|e| VideoError::write(target, e))
}

/// An animated GIF of 8-bit grayscale frames (256-level gray palette), looping forever.
pub struct GifAnimation {
    target: PathBuf,
    tmp: tempfile::NamedTempFile,
    enc: gif::Encoder<BufWriter<File>>,
    width: usize,
    height: usize,
    delay_cs: u16,
}

impl GifAnimation {
    /// Starts `path` for `width × height` frames shown at `fps` frames per second.
    pub fn create(path: &Path, width: usize, height: usize, fps: f64) -> Result<Self> {
        if width == 0 || height == 0 || width > 65535 || height > 65535 {
            return Err(VideoError::invalid(format!(
                "GIF frame size {width}×{height}: both must be 1..=65535"
            )));
        }
        if !(fps.is_finite() && fps > 0.0) {
            return Err(VideoError::invalid(format!(
                "animation rate {fps} fps: it must be positive"
            )));
        }
        let tmp = temp_beside(path)?;
        let f = tmp.reopen().map_err(|e| VideoError::write(path, e))?;
        let palette: Vec<u8> = (0..=255u8).flat_map(|v| [v, v, v]).collect();
        let gerr = |e: gif::EncodingError| VideoError::write(path, std::io::Error::other(e));
        let mut enc =
            gif::Encoder::new(BufWriter::new(f), width as u16, height as u16, &palette).map_err(gerr)?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(gerr)?;
        let delay_cs = (100.0 / fps).round().clamp(2.0, 65535.0) as u16;
        Ok(GifAnimation {
            target: path.to_path_buf(),
            tmp,
            enc,
            width,
            height,
            delay_cs,
        })
    }

    /// Appends a frame (`width*height` gray levels, top-down).
    pub fn add(&mut self, px: &[u8]) -> Result<()> {
        if px.len() != self.width * self.height {
            return Err(VideoError::invalid(format!(
                "GIF frame has {} pixels; expected {}",
                px.len(),
                self.width * self.height
            )));
        }
        let frame = gif::Frame {
            width: self.width as u16,
            height: self.height as u16,
            delay: self.delay_cs,
            buffer: std::borrow::Cow::Borrowed(px),
            ..Default::default()
        };
        self.enc
            .write_frame(&frame)
            .map_err(|e| VideoError::write(&self.target, std::io::Error::other(e)))
    }

    /// Completes the file and moves it into place.
    pub fn finish(self) -> Result<PathBuf> {
        let werr = |e: std::io::Error| VideoError::write(&self.target, e);
        let mut w = self
            .enc
            .into_inner()
            .map_err(|e| werr(std::io::Error::other(e)))?;
        w.flush().map_err(werr)?;
        drop(w);
        self.tmp.persist(&self.target).map_err(|e| werr(e.error))?;
        Ok(self.target)
    }
}

/// An animated PNG (APNG) of 8-bit grayscale frames, looping forever. The frame count must
/// be known up front.
pub struct ApngAnimation {
    target: PathBuf,
    tmp: tempfile::NamedTempFile,
    writer: png::Writer<BufWriter<File>>,
    width: usize,
    height: usize,
}

impl ApngAnimation {
    /// Starts `path` for `frames` frames of `width × height` shown at `fps` frames per second.
    pub fn create(path: &Path, width: usize, height: usize, frames: usize, fps: f64) -> Result<Self> {
        if width == 0 || height == 0 || frames == 0 || frames > u32::MAX as usize {
            return Err(VideoError::invalid(format!(
                "APNG of {frames} frames of {width}×{height}: all must be positive"
            )));
        }
        if !(fps.is_finite() && fps > 0.0) {
            return Err(VideoError::invalid(format!(
                "animation rate {fps} fps: it must be positive"
            )));
        }
        let tmp = temp_beside(path)?;
        let f = tmp.reopen().map_err(|e| VideoError::write(path, e))?;
        let perr = |e: png::EncodingError| VideoError::write(path, std::io::Error::other(e));
        let mut enc = png::Encoder::new(BufWriter::new(f), width as u32, height as u32);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fast);
        enc.set_animated(frames as u32, 0).map_err(perr)?;
        let (num, den) = if fps >= 1.0 {
            (1u16, fps.round().clamp(1.0, 65535.0) as u16)
        } else {
            ((1.0 / fps).round().clamp(1.0, 65535.0) as u16, 1u16)
        };
        enc.set_frame_delay(num, den).map_err(perr)?;
        let writer = enc.write_header().map_err(perr)?;
        Ok(ApngAnimation {
            target: path.to_path_buf(),
            tmp,
            writer,
            width,
            height,
        })
    }

    /// Appends a frame.
    pub fn add(&mut self, px: &[u8]) -> Result<()> {
        if px.len() != self.width * self.height {
            return Err(VideoError::invalid(format!(
                "APNG frame has {} pixels; expected {}",
                px.len(),
                self.width * self.height
            )));
        }
        self.writer
            .write_image_data(px)
            .map_err(|e| VideoError::write(&self.target, std::io::Error::other(e)))
    }

    /// Completes the file (all announced frames must have been added) and moves it into place.
    pub fn finish(self) -> Result<PathBuf> {
        let werr = |e: std::io::Error| VideoError::write(&self.target, e);
        self.writer.finish().map_err(|e| werr(std::io::Error::other(e)))?;
        self.tmp.persist(&self.target).map_err(|e| werr(e.error))?;
        Ok(self.target)
    }
}
