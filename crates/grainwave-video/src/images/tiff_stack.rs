//! [`TiffStack`]: a multi-page TIFF, one frame per page, pages decoded on demand.
use super::decode::{Decoded, TiffDecoder as Dec, decode_tiff_page, tiff_decoder as decoder};
use super::sequence::sequence_meta;
use super::sidecar::{SequenceOptions, SequenceSidecar};
use crate::error::{Result, VideoError};
use crate::frame::{Frame, FrameData, SampleFormat};
use crate::source::{FrameSource, VideoMeta, check_index};
use std::path::Path;

/// A multi-page TIFF movie.
pub struct TiffStack {
    dec: Dec,
    meta: VideoMeta,
    buf: Decoded,
}

impl std::fmt::Debug for TiffStack {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TiffStack").field("meta", &self.meta).finish()
    }
}

impl TiffStack {
    /// Opens the TIFF at `path`, counting its pages (walks the page directories, not the pixels).
    pub fn open(path: &Path, opts: SequenceOptions) -> Result<Self> {
        let mut dec = decoder(path)?;
        let bad = |e: tiff::TiffError| VideoError::image(path, format!("cannot read TIFF: {e}"));
        let (w, h) = dec.dimensions().map_err(bad)?;
        let sample = super::decode::tiff_sample(path, 0, dec.colortype().map_err(bad)?)?;
        let mut pages = 1usize;
        while dec.more_images() {
            dec.next_image()
                .map_err(|e| VideoError::image(path, format!("cannot read TIFF page {pages}: {e}")))?;
            pages += 1;
        }
        let dir = path.parent().unwrap_or(Path::new("."));
        let meta = sequence_meta(
            path,
            "tiff-stack",
            (w as usize, h as usize, sample),
            pages,
            opts,
            SequenceSidecar::read(dir)?,
        )?;
        Ok(TiffStack {
            dec,
            meta,
            buf: Decoded::default(),
        })
    }
}

impl FrameSource for TiffStack {
    fn meta(&self) -> &VideoMeta {
        &self.meta
    }

    fn frame(&mut self, index: usize) -> Result<Frame<'_>> {
        check_index(&self.meta, index)?;
        let path = self.meta.path.clone();
        self.dec
            .seek_to_image(index)
            .map_err(|e| VideoError::image(&path, format!("cannot find TIFF page {index}: {e}")))?;
        decode_tiff_page(&path, index, &mut self.dec, &mut self.buf)?;
        let m = &self.meta;
        if (self.buf.width, self.buf.height, self.buf.sample) != (m.width, m.height, Some(m.sample)) {
            return Err(VideoError::image(
                &path,
                format!(
                    "page {index} is {}×{} {:?}, but page 0 is {}×{} {:?}; all pages must match",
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
