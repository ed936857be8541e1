//! Decoding one grayscale image file (PNG or single-page TIFF) into a reusable buffer.
use crate::error::{Result, VideoError};
use crate::frame::SampleFormat;
use std::io::BufReader;
use std::path::Path;

/// Image file kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageKind {
    /// PNG
    Png,
    /// TIFF
    Tiff,
}

impl ImageKind {
    /// From the file extension (case-insensitive).
    pub fn from_path(p: &Path) -> Option<ImageKind> {
        let ext = p.extension()?.to_string_lossy().to_ascii_lowercase();
        match ext.as_str() {
            "png" => Some(ImageKind::Png),
            "tif" | "tiff" => Some(ImageKind::Tiff),
            _ => None,
        }
    }
}

/// A TIFF decoder reading a file.
pub type TiffDecoder = tiff::decoder::Decoder<BufReader<std::fs::File>>;

/// Opens the TIFF at `path` for decoding (pages on demand).
pub fn tiff_decoder(path: &Path) -> Result<TiffDecoder> {
    let f = std::fs::File::open(path).map_err(|e| VideoError::read(path, e))?;
    tiff::decoder::Decoder::new(BufReader::new(f))
        .map_err(|e| VideoError::image(path, format!("not a readable TIFF: {e}")))
}

/// Decodes the first page of the TIFF at `path`.
pub fn decode_single_tiff(path: &Path, out: &mut Decoded) -> Result<()> {
    let mut d = tiff_decoder(path)?;
    decode_tiff_page(path, 0, &mut d, out)
}

/// Decoded pixels.
#[derive(Debug, Default)]
pub struct Decoded {
    /// width [px]
    pub width: usize,
    /// height [px]
    pub height: usize,
    /// 8-bit pixels (when `sample` is U8)
    pub u8: Vec<u8>,
    /// 16-bit pixels (when `sample` is U16)
    pub u16: Vec<u16>,
    /// which buffer holds the pixels
    pub sample: Option<SampleFormat>,
}

/// Header facts of a PNG: (width, height, sample format).
pub fn png_header(path: &Path) -> Result<(usize, usize, SampleFormat)> {
    let f = std::fs::File::open(path).map_err(|e| VideoError::read(path, e))?;
    let mut dec = png::Decoder::new(BufReader::new(f));
    dec.set_transformations(png::Transformations::EXPAND);
    let r = dec
        .read_info()
        .map_err(|e| VideoError::image(path, format!("not a readable PNG: {e}")))?;
    let (w, h) = r.info().size();
    let s = png_sample(path, r.output_color_type())?;
    Ok((w as usize, h as usize, s))
}

fn png_sample(path: &Path, (c, d): (png::ColorType, png::BitDepth)) -> Result<SampleFormat> {
    match (c, d) {
        (png::ColorType::Grayscale, png::BitDepth::Eight) => Ok(SampleFormat::U8),
        (png::ColorType::Grayscale, png::BitDepth::Sixteen) => Ok(SampleFormat::U16),
        (c, d) => Err(VideoError::image(
            path,
            format!(
                "PNG is {c:?} at {d:?} bits; only 8- or 16-bit grayscale images are read (convert colour images to grayscale first)"
            ),
        )),
    }
}

/// Decodes the PNG at `path` into `out`.
pub fn decode_png(path: &Path, out: &mut Decoded) -> Result<()> {
    let f = std::fs::File::open(path).map_err(|e| VideoError::read(path, e))?;
    let mut dec = png::Decoder::new(BufReader::new(f));
    dec.set_transformations(png::Transformations::EXPAND);
    let bad = |e: png::DecodingError| VideoError::image(path, format!("cannot decode PNG: {e}"));
    let mut r = dec.read_info().map_err(bad)?;
    let s = png_sample(path, r.output_color_type())?;
    let size = r
        .output_buffer_size()
        .ok_or_else(|| VideoError::image(path, "PNG is too large to decode"))?;
    let mut buf = vec![0u8; size];
    let info = r.next_frame(&mut buf).map_err(bad)?;
    let (w, h) = (info.width as usize, info.height as usize);
    out.width = w;
    out.height = h;
    out.sample = Some(s);
    match s {
        SampleFormat::U8 => {
            out.u8.clear();
            for y in 0..h {
                out.u8
                    .extend_from_slice(&buf[y * info.line_size..y * info.line_size + w]);
            }
        }
        SampleFormat::U16 => {
            out.u16.clear();
            for y in 0..h {
                let row = &buf[y * info.line_size..y * info.line_size + 2 * w];
                out.u16
                    .extend(row.chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]])));
            }
        }
    }
    Ok(())
}

/// Checks a TIFF page's colour type: gray 8 or 16 bit.
pub fn tiff_sample(path: &Path, page: usize, c: tiff::ColorType) -> Result<SampleFormat> {
    match c {
        tiff::ColorType::Gray(8) => Ok(SampleFormat::U8),
        tiff::ColorType::Gray(16) => Ok(SampleFormat::U16),
        other => Err(VideoError::image(
            path,
            format!(
                "TIFF page {page} is {other:?}; only 8- or 16-bit grayscale pages are read (convert colour images to grayscale first)"
            ),
        )),
    }
}

/// Decodes the current page of `dec` into `out`.
pub fn decode_tiff_page<R: std::io::Read + std::io::Seek>(
    path: &Path,
    page: usize,
    dec: &mut tiff::decoder::Decoder<R>,
    out: &mut Decoded,
) -> Result<()> {
    let bad = |e: tiff::TiffError| VideoError::image(path, format!("cannot decode TIFF page {page}: {e}"));
    let (w, h) = dec.dimensions().map_err(bad)?;
    let s = tiff_sample(path, page, dec.colortype().map_err(bad)?)?;
    let n = w as usize * h as usize;
    out.width = w as usize;
    out.height = h as usize;
    out.sample = Some(s);
    match dec.read_image().map_err(bad)? {
        tiff::decoder::DecodingResult::U8(v) if v.len() >= n => {
            out.u8 = v;
            out.u8.truncate(n);
        }
        tiff::decoder::DecodingResult::U16(v) if v.len() >= n => {
            out.u16 = v;
            out.u16.truncate(n);
        }
        _ => {
            return Err(VideoError::image(
                path,
                format!("TIFF page {page}: unexpected sample layout (expected {n} gray samples)"),
            ));
        }
    }
    Ok(())
}
