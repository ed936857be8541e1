//! [`CineWriter`]: streams monochrome 8- or 16-bit frames into a Phantom CINE file.
//!
//! The layout follows the recipe of anchors §1.6 (what PCC 781 writes): CINEFILEHEADER,
//! BITMAPINFOHEADER, a 10412-byte SETUP (SoftwareVersion 781), tagged blocks 1002 (timestamps)
//! and 1003 (exposures), the int64 image offset table, then each image as
//! `u32 8, u32 ImageSize` followed by its rows bottom-up.
//!
//! Output is atomic: everything goes to a temporary file beside the target, renamed into
//! place by [`CineWriter::finish`]. A writer dropped without `finish` leaves nothing behind.
//! When the frame count is known up front ([`CineWriterOptions::frame_count`]) frames are
//! written straight into their final place; otherwise they are spooled and copied once.
use super::header::{BI_RGB, FILE_HEADER_LEN, TAG_EXPOSURE_ONLY, TAG_TIME_ONLY};
use super::setup::off;
use super::time64::Time64;
use crate::error::{Result, VideoError};
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

/// Pixel types the writer accepts: `u8` for 8-bit files, `u16` for 16-bit files.
pub trait CinePixel: Copy {
    /// bits per stored pixel (8 or 16)
    const BITS: u8;
    /// the value as u16
    fn value(self) -> u16;
    /// appends the little-endian bytes of `row`
    fn extend_le(row: &[Self], out: &mut Vec<u8>);
}

impl CinePixel for u8 {
    const BITS: u8 = 8;
    fn value(self) -> u16 {
        self as u16
    }
    fn extend_le(row: &[u8], out: &mut Vec<u8>) {
        out.extend_from_slice(row);
    }
}

impl CinePixel for u16 {
    const BITS: u8 = 16;
    fn value(self) -> u16 {
        self
    }
    fn extend_le(row: &[u16], out: &mut Vec<u8>) {
        for v in row {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
}

/// Optional settings of a [`CineWriter`].
#[derive(Clone, Debug, Default)]
pub struct CineWriterOptions {
    /// exposure per frame [s]; default `1 / frame_rate`
    pub exposure_s: Option<f64>,
    /// significant bits (RealBPP); default the bit depth (e.g. 12 for a 12-bit render in 16)
    pub real_bpp: Option<u32>,
    /// sensor pixel pitch [m], stored as biXPelsPerMeter
    pub pixel_pitch_m: Option<f64>,
    /// SETUP Description text (at most 4095 bytes are kept)
    pub description: String,
    /// trigger time; default the time of `create`
    pub trigger_time: Option<Time64>,
    /// the number of frames that will be written: lets the writer stream frames straight
    /// into place (no spool copy); `finish` fails if a different number was written
    pub frame_count: Option<usize>,
}

/// A CINE file being written.
pub struct CineWriter {
    target: PathBuf,
    width: usize,
    height: usize,
    bit_depth: u8,
    frame_rate_hz: f64,
    trigger_frame: i64,
    real_bpp: u32,
    exposure_s: f64,
    opts: CineWriterOptions,
    trigger_time: Time64,
    written: usize,
    /// the final temporary (direct mode) or the spool of image records
    out: BufWriter<tempfile::NamedTempFile>,
    direct: bool,
    row: Vec<u8>,
}

impl std::fmt::Debug for CineWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CineWriter")
            .field("target", &self.target)
            .field("written", &self.written)
            .finish()
    }
}

fn invalid(m: String) -> VideoError {
    VideoError::invalid(m)
}

impl CineWriter {
    /// Starts a CINE file at `path`: `width × height` pixels, `bit_depth` 8 or 16, saved at
    /// `frame_rate_hz`; frame index `trigger_frame` (0-based, may lie outside the movie) is the
    /// trigger (time 0).
    pub fn create(
        path: impl AsRef<Path>,
        width: usize,
        height: usize,
        bit_depth: u8,
        frame_rate_hz: f64,
        trigger_frame: i64,
    ) -> Result<Self> {
        Self::create_with(
            path,
            width,
            height,
            bit_depth,
            frame_rate_hz,
            trigger_frame,
            CineWriterOptions::default(),
        )
    }

    /// [`CineWriter::create`] with options.
    pub fn create_with(
        path: impl AsRef<Path>,
        width: usize,
        height: usize,
        bit_depth: u8,
        frame_rate_hz: f64,
        trigger_frame: i64,
        opts: CineWriterOptions,
    ) -> Result<Self> {
        let target = path.as_ref().to_path_buf();
        if !(1..=65535).contains(&width) || !(1..=65535).contains(&height) {
            return Err(invalid(format!(
                "CINE frame size {width}×{height}: width and height must be 1..=65535"
            )));
        }
        if bit_depth != 8 && bit_depth != 16 {
            return Err(invalid(format!("CINE bit depth {bit_depth}: valid are 8 and 16")));
        }
        if (width * height * bit_depth as usize / 8) > u32::MAX as usize {
            return Err(invalid(format!(
                "CINE frame {width}×{height} at {bit_depth} bit exceeds 4 GiB per image"
            )));
        }
        if !(frame_rate_hz.is_finite() && frame_rate_hz > 0.0) {
            return Err(invalid(format!(
                "frame rate {frame_rate_hz} Hz: it must be a positive number"
            )));
        }
        if i32::try_from(-trigger_frame).is_err() {
            return Err(invalid(format!(
                "trigger frame {trigger_frame} is out of range (±2^31)"
            )));
        }
        let real_bpp = opts.real_bpp.unwrap_or(bit_depth as u32);
        if real_bpp == 0 || real_bpp > bit_depth as u32 {
            return Err(invalid(format!(
                "real_bpp {real_bpp}: it must be 1..={bit_depth} for a {bit_depth}-bit file"
            )));
        }
        let exposure_s = opts.exposure_s.unwrap_or(1.0 / frame_rate_hz);
        if !(exposure_s.is_finite() && exposure_s > 0.0 && exposure_s < 1.0) {
            return Err(invalid(format!(
                "exposure {exposure_s} s: it must be positive and below 1 s"
            )));
        }
        if let Some(p) = opts.pixel_pitch_m
            && !(p.is_finite() && p > 0.0)
        {
            return Err(invalid(format!("pixel pitch {p} m: it must be positive")));
        }
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_else(|| "movie.cine".into());
        let tmp = tempfile::Builder::new()
            .permissions(grainwave_io::atomic::ordinary_permissions())
            .prefix(&format!(".{name}."))
            .suffix(".partial")
            .tempfile_in(&dir)
            .map_err(|e| VideoError::write(&target, e))?;
        let trigger_time = opts.trigger_time.unwrap_or_else(|| {
            let now = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .unwrap_or_default();
            Time64::new(
                now.as_secs() as u32,
                ((now.subsec_nanos() as u64) << 32).div_euclid(1_000_000_000) as u32,
            )
        });
        let direct = opts.frame_count.is_some();
        let mut w = CineWriter {
            target,
            width,
            height,
            bit_depth,
            frame_rate_hz,
            trigger_frame,
            real_bpp,
            exposure_s,
            opts,
            trigger_time,
            written: 0,
            out: BufWriter::with_capacity(1 << 20, tmp),
            direct,
            row: Vec::new(),
        };
        if let Some(n) = w.opts.frame_count {
            if n == 0 {
                return Err(invalid(
                    "frame_count 0: a CINE file needs at least one frame".into(),
                ));
            }
            let head = w.headers(n)?;
            w.out
                .write_all(&head)
                .map_err(|e| VideoError::write(&w.target, e))?;
        }
        Ok(w)
    }

    /// Frames written so far.
    pub fn frames_written(&self) -> usize {
        self.written
    }

    fn frame_bytes(&self) -> usize {
        self.width * self.height * self.bit_depth as usize / 8
    }

    /// Appends one frame: `width*height` pixels, row-major, row 0 at the top. `u8` for 8-bit
    /// files, `u16` for 16-bit files (values must fit in `real_bpp` bits).
    pub fn write_frame<T: CinePixel>(&mut self, pixels: &[T]) -> Result<()> {
        if T::BITS != self.bit_depth {
            return Err(invalid(format!(
                "this CINE writer makes {}-bit files; pass {} pixels, not {}-bit ones",
                self.bit_depth,
                if self.bit_depth == 8 { "u8" } else { "u16" },
                T::BITS
            )));
        }
        let n = self.width * self.height;
        if pixels.len() != n {
            return Err(invalid(format!(
                "frame {} has {} pixels; a {}×{} frame needs {n}",
                self.written,
                pixels.len(),
                self.width,
                self.height
            )));
        }
        if self.real_bpp < T::BITS as u32 {
            let max = (1u32 << self.real_bpp) - 1;
            if let Some(p) = pixels.iter().position(|v| v.value() as u32 > max) {
                return Err(invalid(format!(
                    "frame {}: pixel {p} is {}, above {max}, the largest {}-bit value declared by real_bpp",
                    self.written,
                    pixels[p].value(),
                    self.real_bpp
                )));
            }
        }
        if let Some(total) = self.opts.frame_count
            && self.written >= total
        {
            return Err(invalid(format!(
                "the writer was told to expect {total} frames; frame {} is one too many",
                self.written
            )));
        }
        self.row.clear();
        self.row.extend_from_slice(&8u32.to_le_bytes());
        self.row
            .extend_from_slice(&(self.frame_bytes() as u32).to_le_bytes());
        for y in (0..self.height).rev() {
            T::extend_le(&pixels[y * self.width..(y + 1) * self.width], &mut self.row);
        }
        self.out
            .write_all(&self.row)
            .map_err(|e| VideoError::write(&self.target, e))?;
        self.written += 1;
        Ok(())
    }

    /// Completes the file and moves it into place; returns its path.
    pub fn finish(self) -> Result<PathBuf> {
        let n = self.written;
        let target = self.target.clone();
        let werr = |e: std::io::Error| VideoError::write(&target, e);
        if n == 0 {
            return Err(invalid(format!(
                "no frames were written to `{}`; a CINE file needs at least one",
                target.display()
            )));
        }
        if let Some(total) = self.opts.frame_count
            && total != n
        {
            return Err(invalid(format!(
                "the writer was told to expect {total} frames but {n} were written; `{}` was not created",
                target.display()
            )));
        }
        let head = self.headers(n)?;
        let direct = self.direct;
        let spool = self.out.into_inner().map_err(|e| werr(e.into_error()))?;
        let done = if direct {
            spool
        } else {
            let dir = match target.parent() {
                Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                _ => PathBuf::from("."),
            };
            let mut fin = tempfile::Builder::new()
                .permissions(grainwave_io::atomic::ordinary_permissions())
                .prefix(".grainwave-cine-")
                .suffix(".partial")
                .tempfile_in(&dir)
                .map_err(werr)?;
            fin.write_all(&head).map_err(werr)?;
            let mut src = spool.reopen().map_err(werr)?;
            src.rewind().map_err(werr)?;
            std::io::copy(&mut src, fin.as_file_mut()).map_err(werr)?;
            fin
        };
        done.as_file().sync_all().map_err(werr)?;
        done.persist(&target).map_err(|e| werr(e.error))?;
        Ok(target)
    }

    /// Everything before the first image record, for `n` frames.
    fn headers(&self, n: usize) -> Result<Vec<u8>> {
        let nu32 = u32::try_from(n)
            .map_err(|_| invalid(format!("{n} frames: at most 2^32−1 fit in a CINE file")))?;
        let setup_len = off::LENGTH_781;
        let off_setup = FILE_HEADER_LEN + 40;
        let ts_block = 8 + 8 * n;
        let ex_block = 8 + 4 * n;
        let off_table = off_setup + setup_len + ts_block + ex_block;
        let first_image = off_table + 8 * n;
        let off_table_u32 = u32::try_from(off_table)
            .map_err(|_| invalid(format!("{n} frames: too many for the 32-bit header offsets")))?;
        let first_no = -self.trigger_frame as i32;
        let mut h = Vec::with_capacity(first_image);
        // CINEFILEHEADER
        h.extend_from_slice(b"CI");
        h.extend_from_slice(&(FILE_HEADER_LEN as u16).to_le_bytes());
        h.extend_from_slice(&0u16.to_le_bytes()); // Compression: gray
        h.extend_from_slice(&1u16.to_le_bytes()); // Version
        h.extend_from_slice(&first_no.to_le_bytes()); // FirstMovieImage
        h.extend_from_slice(&nu32.to_le_bytes()); // TotalImageCount
        h.extend_from_slice(&first_no.to_le_bytes()); // FirstImageNo
        h.extend_from_slice(&nu32.to_le_bytes()); // ImageCount
        h.extend_from_slice(&(FILE_HEADER_LEN as u32).to_le_bytes()); // OffImageHeader
        h.extend_from_slice(&(off_setup as u32).to_le_bytes()); // OffSetup
        h.extend_from_slice(&off_table_u32.to_le_bytes()); // OffImageOffsets
        h.extend_from_slice(&self.trigger_time.0.to_le_bytes()); // TriggerTime
        // BITMAPINFOHEADER
        let pels = self
            .opts
            .pixel_pitch_m
            .map(|p| (1.0 / p).round().clamp(0.0, i32::MAX as f64) as i32)
            .unwrap_or(0);
        h.extend_from_slice(&40u32.to_le_bytes());
        h.extend_from_slice(&(self.width as i32).to_le_bytes());
        h.extend_from_slice(&(self.height as i32).to_le_bytes());
        h.extend_from_slice(&1u16.to_le_bytes()); // planes
        h.extend_from_slice(&(self.bit_depth as u16).to_le_bytes());
        h.extend_from_slice(&BI_RGB.to_le_bytes());
        h.extend_from_slice(&(self.frame_bytes() as u32).to_le_bytes());
        h.extend_from_slice(&pels.to_le_bytes());
        h.extend_from_slice(&pels.to_le_bytes());
        h.extend_from_slice(&0u32.to_le_bytes()); // biClrUsed
        h.extend_from_slice(&(1u32 << self.real_bpp).to_le_bytes()); // biClrImportant = 2^RealBPP
        // SETUP (sw 781 layout)
        let mut s = vec![0u8; setup_len];
        let put = |s: &mut Vec<u8>, o: usize, b: &[u8]| s[o..o + b.len()].copy_from_slice(b);
        let rate = self.frame_rate_hz;
        let post = (n as i64 - self.trigger_frame - 1).clamp(0, u32::MAX as i64) as u32;
        let shutter_us = (self.exposure_s * 1e6).round();
        put(
            &mut s,
            off::FRAME_RATE_16,
            &(rate.round().min(65535.0) as u16).to_le_bytes(),
        );
        put(
            &mut s,
            off::SHUTTER_16,
            &(shutter_us.min(65535.0) as u16).to_le_bytes(),
        );
        put(
            &mut s,
            off::POST_TRIGGER_16,
            &(post.min(65535) as u16).to_le_bytes(),
        );
        put(&mut s, off::MARK, b"ST");
        put(&mut s, off::LENGTH, &(setup_len as u16).to_le_bytes());
        put(&mut s, off::IM_WIDTH, &(self.width as u16).to_le_bytes());
        put(&mut s, off::IM_HEIGHT, &(self.height as u16).to_le_bytes());
        put(
            &mut s,
            off::FRAME_RATE,
            &(rate.round().min(u32::MAX as f64) as u32).to_le_bytes(),
        );
        put(&mut s, off::SHUTTER, &(shutter_us as u32).to_le_bytes());
        put(&mut s, off::POST_TRIGGER, &post.to_le_bytes());
        put(&mut s, off::SOFTWARE_VERSION, &781u32.to_le_bytes());
        put(&mut s, off::REAL_BPP, &self.real_bpp.to_le_bytes());
        put(&mut s, off::DECIMATION, &1u32.to_le_bytes());
        put(
            &mut s,
            off::SHUTTER_NS,
            &((self.exposure_s * 1e9).round() as u32).to_le_bytes(),
        );
        let desc = truncate_utf8(&self.opts.description, off::DESCRIPTION_LEN - 1);
        put(&mut s, off::DESCRIPTION, desc.as_bytes());
        put(&mut s, off::BLACK_LEVEL, &0i32.to_le_bytes());
        put(
            &mut s,
            off::WHITE_LEVEL,
            &(((1u32 << self.real_bpp) - 1) as i32).to_le_bytes(),
        );
        put(&mut s, off::F_DECIMATION, &1.0f32.to_le_bytes());
        put(&mut s, off::D_FRAME_RATE, &rate.to_le_bytes());
        h.extend_from_slice(&s);
        // 1002: timestamps, 1003: exposures
        h.extend_from_slice(&(ts_block as u32).to_le_bytes());
        h.extend_from_slice(&TAG_TIME_ONLY.to_le_bytes());
        h.extend_from_slice(&1u16.to_le_bytes());
        for i in 0..n {
            let t = self
                .trigger_time
                .add_seconds((i as f64 - self.trigger_frame as f64) / rate);
            h.extend_from_slice(&t.0.to_le_bytes());
        }
        h.extend_from_slice(&(ex_block as u32).to_le_bytes());
        h.extend_from_slice(&TAG_EXPOSURE_ONLY.to_le_bytes());
        h.extend_from_slice(&0u16.to_le_bytes());
        let ex = (self.exposure_s * 4_294_967_296.0).round().min(u32::MAX as f64) as u32;
        for _ in 0..n {
            h.extend_from_slice(&ex.to_le_bytes());
        }
        // image offset table
        let rec = 8 + self.frame_bytes();
        for i in 0..n {
            h.extend_from_slice(&((first_image + i * rec) as i64).to_le_bytes());
        }
        debug_assert_eq!(h.len(), first_image);
        Ok(h)
    }
}

fn truncate_utf8(s: &str, max: usize) -> &str {
    if s.len() <= max {
        return s;
    }
    let mut end = max;
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    &s[..end]
}
