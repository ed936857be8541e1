//! [`ImageSequence`]: one frame per PNG or TIFF file, decoded on demand; and resolving a
//! folder or glob pattern into an ordered file list.
use super::decode::{self, Decoded, ImageKind};
use super::sidecar::{SequenceOptions, SequenceSidecar};
use crate::error::{Result, VideoError};
use crate::frame::{Frame, FrameData, SampleFormat};
use crate::source::{FrameSource, PixelFormat, TimeSource, VideoMeta, check_index};
use std::path::{Path, PathBuf};

/// Orders names so that `f2.png` comes before `f10.png`.
pub fn natural_cmp(a: &str, b: &str) -> std::cmp::Ordering {
    let (mut x, mut y) = (a.as_bytes(), b.as_bytes());
    loop {
        match (x.first(), y.first()) {
            (None, None) => return std::cmp::Ordering::Equal,
            (None, _) => return std::cmp::Ordering::Less,
            (_, None) => return std::cmp::Ordering::Greater,
            (Some(c), Some(d)) if c.is_ascii_digit() && d.is_ascii_digit() => {
                let nx = x.iter().take_while(|c| c.is_ascii_digit()).count();
                let ny = y.iter().take_while(|c| c.is_ascii_digit()).count();
                let (dx, dy) = (&x[..nx], &y[..ny]);
                let tx = dx.iter().skip_while(|&&c| c == b'0').count();
                let ty = dy.iter().skip_while(|&&c| c == b'0').count();
                let o = tx
                    .cmp(&ty)
                    .then_with(|| dx[nx - tx..].cmp(&dy[ny - ty..]))
                    .then(nx.cmp(&ny));
                if o != std::cmp::Ordering::Equal {
                    return o;
                }
                x = &x[nx..];
                y = &y[ny..];
            }
            (Some(c), Some(d)) => {
                if c != d {
                    return c.cmp(d);
                }
                x = &x[1..];
                y = &y[1..];
            }
        }
    }
}

/// The image files of a sequence: all `.png` or all `.tif/.tiff` files in folder `input`, or
/// the files matching glob `input`, in natural order.
pub fn list_sequence(input: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = if input.is_dir() {
        let rd = std::fs::read_dir(input).map_err(|e| VideoError::read(input, e))?;
        let mut v = Vec::new();
        for e in rd {
            let p = e.map_err(|e| VideoError::read(input, e))?.path();
            if p.is_file() && ImageKind::from_path(&p).is_some() {
                v.push(p);
            }
        }
        v
    } else {
        let pat = input.to_string_lossy();
        let paths =
            glob::glob(&pat).map_err(|e| VideoError::invalid(format!("bad glob pattern `{pat}`: {e}")))?;
        paths.filter_map(|p| p.ok()).filter(|p| p.is_file()).collect()
    };
    if files.is_empty() {
        return Err(VideoError::image(
            input,
            "no image files found: expected .png or .tif/.tiff files in the folder, or a glob pattern that matches some",
        ));
    }
    files.sort_by(|a, b| natural_cmp(&a.to_string_lossy(), &b.to_string_lossy()));
    let kinds: Vec<_> = files.iter().map(|p| ImageKind::from_path(p)).collect();
    if kinds.iter().any(|k| k.is_none()) || kinds.windows(2).any(|w| w[0] != w[1]) {
        return Err(VideoError::image(
            input,
            "the sequence mixes file types or holds files that are neither PNG nor TIFF; keep one type per folder or use a glob such as `frames/*.png`",
        ));
    }
    Ok(files)
}

/// A sequence of single-image PNG or TIFF files.
#[derive(Debug)]
pub struct ImageSequence {
    files: Vec<PathBuf>,
    kind: ImageKind,
    meta: VideoMeta,
    buf: Decoded,
}

/// Folds options, sidecar and the first image into the metadata of a sequence or stack.
pub(crate) fn sequence_meta(
    path: &Path,
    container: &str,
    (width, height, sample): (usize, usize, SampleFormat),
    frame_count: usize,
    opts: SequenceOptions,
    sidecar: Option<SequenceSidecar>,
) -> Result<VideoMeta> {
    opts.validate()?;
    let sc = sidecar.unwrap_or_default();
    let frame_rate_hz = opts.frame_rate_hz.or(sc.frame_rate_hz);
    let trigger = opts.trigger_frame.or(sc.trigger_frame).unwrap_or(0);
    let bits_full = if sample == SampleFormat::U8 { 8 } else { 16 };
    let significant_bits = sc
        .significant_bits
        .filter(|&b| b >= 1 && b <= bits_full)
        .unwrap_or(bits_full);
    Ok(VideoMeta {
        path: path.to_path_buf(),
        container: container.to_string(),
        pixel_format: if sample == SampleFormat::U8 {
            PixelFormat::Mono8
        } else {
            PixelFormat::Mono16
        },
        sample,
        significant_bits,
        width,
        height,
        frame_count,
        frame_rate_hz,
        first_image_no: -trigger,
        exposure_s: None,
        black_level: None,
        white_level: None,
        pixel_pitch_m: opts.pixel_pitch_m.or(sc.pixel_pitch_m),
        time_source: if frame_rate_hz.is_some() {
            TimeSource::FrameRate
        } else {
            TimeSource::Unknown
        },
        linearized: false,
        camera: None,
        warnings: Vec::new(),
    })
}

impl ImageSequence {
    /// Opens the sequence at `input` (folder or glob; see [`list_sequence`]). Reads only the
    /// first image's header; every other image is checked when it is decoded.
    pub fn open(input: &Path, opts: SequenceOptions) -> Result<Self> {
        let files = list_sequence(input)?;
        let dir = if input.is_dir() {
            input.to_path_buf()
        } else {
            files[0].parent().map(Path::to_path_buf).unwrap_or_default()
        };
        Self::from_files(input, files, opts, SequenceSidecar::read(&dir)?)
    }

    /// A sequence of the given files (in this order).
    pub fn from_files(
        name: &Path,
        files: Vec<PathBuf>,
        opts: SequenceOptions,
        sidecar: Option<SequenceSidecar>,
    ) -> Result<Self> {
        let first = files
            .first()
            .ok_or_else(|| VideoError::image(name, "the sequence has no files"))?;
        let kind = ImageKind::from_path(first)
            .ok_or_else(|| VideoError::image(first, "not a .png or .tif/.tiff file"))?;
        let mut buf = Decoded::default();
        let head = match kind {
            ImageKind::Png => decode::png_header(first)?,
            ImageKind::Tiff => {
                decode::decode_single_tiff(first, &mut buf)?;
                (buf.width, buf.height, buf.sample.unwrap_or(SampleFormat::U8))
            }
        };
        let container = match kind {
            ImageKind::Png => "png-sequence",
            ImageKind::Tiff => "tiff-sequence",
        };
        let meta = sequence_meta(name, container, head, files.len(), opts, sidecar)?;
        Ok(ImageSequence {
            files,
            kind,
            meta,
            buf,
        })
    }

    /// The files, in frame order.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }
}

impl FrameSource for ImageSequence {
    fn meta(&self) -> &VideoMeta {
        &self.meta
    }

    fn frame(&mut self, index: usize) -> Result<Frame<'_>> {
        check_index(&self.meta, index)?;
        let p = &self.files[index];
        match self.kind {
            ImageKind::Png => decode::decode_png(p, &mut self.buf)?,
            ImageKind::Tiff => decode::decode_single_tiff(p, &mut self.buf)?,
        }
        let m = &self.meta;
        if (self.buf.width, self.buf.height, self.buf.sample) != (m.width, m.height, Some(m.sample)) {
            return Err(VideoError::image(
                p,
                format!(
                    "image is {}×{} {:?}, but the sequence's first image is {}×{} {:?}; all frames must match",
                    self.buf.width, self.buf.height, self.buf.sample, m.width, m.height, m.sample
                ),
            ));
        }
        let data = match m.sample {
            SampleFormat::U8 => FrameData::U8(&self.buf.u8),
            SampleFormat::U16 => FrameData::U16(&self.buf.u16),
        };
        Ok(Frame::new(m.width, m.height, data, false))
    }
}
