//! Parsing and validating the fixed CINE structures: CINEFILEHEADER, BITMAPINFOHEADER, SETUP,
//! the tagged information blocks and the image offset table (anchors §1.1–§1.5).
//!
//! [`parse`] works on a byte slice (the memory map, or any buffer: the fuzz tests feed it
//! mutated files). Every size and offset is checked with checked arithmetic against the slice
//! length before it is used, so corrupt input gives an error, never a panic or a huge
//! allocation. Nothing proportional to the image count is allocated.
use super::le;
use super::setup::{Setup, off};
use super::time64::Time64;
use crate::error::{Result, VideoError};
use crate::source::PixelFormat;
use std::path::Path;

/// Size of CINEFILEHEADER.
pub const FILE_HEADER_LEN: usize = 44;
/// Size of BITMAPINFOHEADER.
pub const BITMAP_HEADER_LEN: usize = 40;
/// biCompression of unpacked images.
pub const BI_RGB: u32 = 0;
/// biCompression of 10-bit packed images.
pub const BI_PACKED10: u32 = 256;
/// biCompression of 12-bit packed images.
pub const BI_PACKED12L: u32 = 1024;
/// Tagged block: per-image timestamps (TIME64 each).
pub const TAG_TIME_ONLY: u16 = 1002;
/// Tagged block: per-image exposure (u32 each, ×2⁻³² s).
pub const TAG_EXPOSURE_ONLY: u16 = 1003;
/// Largest width or height accepted (no camera comes near it).
pub const MAX_DIM: usize = 1 << 16;

/// The validated header of a CINE file.
#[derive(Clone, Debug)]
pub struct CineHeader {
    /// 0 gray, 1 JPEG, 2 raw Bayer (only 0 is accepted)
    pub compression: u16,
    /// file format version (1)
    pub version: u16,
    /// first image recorded in the camera
    pub first_movie_image: i32,
    /// images recorded in the camera
    pub total_image_count: u32,
    /// image number of the first saved image relative to the trigger (0 = trigger frame)
    pub first_image_no: i32,
    /// images in this file
    pub image_count: usize,
    /// offset of the image offset table
    pub off_image_offsets: usize,
    /// trigger time
    pub trigger_time: Time64,
    /// width [px]
    pub width: usize,
    /// height [px]
    pub height: usize,
    /// biBitCount
    pub bit_count: u16,
    /// biCompression
    pub bi_compression: u32,
    /// biSizeImage
    pub size_image: u32,
    /// biXPelsPerMeter
    pub x_pels_per_meter: i32,
    /// biClrImportant
    pub clr_important: u32,
    /// pixel storage
    pub pixel_format: PixelFormat,
    /// bytes of pixel data per image
    pub frame_bytes: usize,
    /// bits that carry data
    pub real_bpp: u32,
    /// first stored row is the bottom image row
    pub bottom_up: bool,
    /// SETUP fields
    pub setup: Setup,
    /// file offset of the TIME64[image_count] array of block 1002, if present and complete
    pub timestamps_at: Option<usize>,
    /// file offset of the u32[image_count] array of block 1003, if present and complete
    pub exposures_at: Option<usize>,
    /// non-fatal oddities
    pub warnings: Vec<String>,
}

fn need(path: &Path, len: usize, end: Option<usize>, what: &str) -> Result<usize> {
    match end {
        Some(e) if e <= len => Ok(e),
        _ => Err(VideoError::Truncated {
            path: path.to_path_buf(),
            what: what.to_string(),
            needed: end.map(|e| e as u64).unwrap_or(u64::MAX),
            len: len as u64,
        }),
    }
}

fn unsupported(path: &Path, message: String, advice: &str) -> VideoError {
    VideoError::Unsupported {
        path: path.to_path_buf(),
        message,
        advice: advice.to_string(),
    }
}

/// Bytes of one image of `pixels` pixels in `format`.
pub fn image_bytes(format: PixelFormat, pixels: usize) -> Option<usize> {
    match format {
        PixelFormat::Mono8 => Some(pixels),
        PixelFormat::Mono16 => pixels.checked_mul(2),
        PixelFormat::Packed10 => pixels.checked_mul(10).map(|b| b.div_ceil(8)),
        PixelFormat::Packed12 => pixels.checked_mul(12).map(|b| b.div_ceil(8)),
    }
}

/// Parses and validates the header of the CINE file `b` (named `path` in errors).
pub fn parse(b: &[u8], path: &Path) -> Result<CineHeader> {
    let corrupt = |m: String| VideoError::corrupt(path, m);
    let fh = file_header(b, path)?;
    let bi = bitmap_header(b, path, fh.off_image_header)?;
    let (setup, setup_end) = setup_block(b, path, fh.off_setup)?;
    let mut warnings = Vec::new();
    let real_bpp = real_bpp(&bi, &setup, &mut warnings);
    if bi.size_image != 0 && bi.size_image as usize != bi.frame_bytes {
        warnings.push(format!(
            "biSizeImage {} differs from the computed image size {}",
            bi.size_image, bi.frame_bytes
        ));
    }
    // Row order (anchors §1.3): unpacked images are stored bottom-up, P10 top-down; bFlipV
    // and a negative biHeight invert that.
    let mut bottom_up = bi.bi_compression == BI_RGB;
    if setup.flip_v.unwrap_or(0) != 0 {
        bottom_up = !bottom_up;
    }
    if bi.height_raw < 0 {
        bottom_up = !bottom_up;
    }
    if fh.image_count == 0 {
        return Err(corrupt("ImageCount is 0: the file holds no images".into()));
    }
    offset_table(b, path, fh.image_count, fh.off_image_offsets, bi.frame_bytes)?;
    let (timestamps_at, exposures_at) =
        tagged_blocks(b, setup_end, fh.off_image_offsets, fh.image_count, &mut warnings);
    Ok(CineHeader {
        compression: fh.compression,
        version: fh.version,
        first_movie_image: fh.first_movie_image,
        total_image_count: fh.total_image_count,
        first_image_no: fh.first_image_no,
        image_count: fh.image_count,
        off_image_offsets: fh.off_image_offsets,
        trigger_time: fh.trigger_time,
        width: bi.width,
        height: bi.height,
        bit_count: bi.bit_count,
        bi_compression: bi.bi_compression,
        size_image: bi.size_image,
        x_pels_per_meter: bi.x_pels_per_meter,
        clr_important: bi.clr_important,
        pixel_format: bi.pixel_format,
        frame_bytes: bi.frame_bytes,
        real_bpp,
        bottom_up,
        setup,
        timestamps_at,
        exposures_at,
        warnings,
    })
}

/// The fields of CINEFILEHEADER that [`parse`] uses (anchors §1.1).
struct FileHeader {
    compression: u16,
    version: u16,
    first_movie_image: i32,
    total_image_count: u32,
    first_image_no: i32,
    image_count: usize,
    off_image_header: usize,
    off_setup: usize,
    off_image_offsets: usize,
    trigger_time: Time64,
}

/// CINEFILEHEADER (44 bytes at 0): the `CI` mark, the header size, version 1, compression
/// 0 (gray) only; counts and the offsets of the other blocks.
fn file_header(b: &[u8], path: &Path) -> Result<FileHeader> {
    let len = b.len();
    let corrupt = |m: String| VideoError::corrupt(path, m);
    if len < 2 || &b[0..2] != b"CI" {
        let found = String::from_utf8_lossy(&b[..len.min(2)])
            .escape_debug()
            .to_string();
        return Err(VideoError::NotCine {
            path: path.to_path_buf(),
            found,
        });
    }
    need(path, len, Some(FILE_HEADER_LEN), "the CINEFILEHEADER (44 bytes)")?;
    let h16 = |o| le::u16_at(b, o).unwrap_or(0);
    let h32 = |o| le::u32_at(b, o).unwrap_or(0);
    let headersize = h16(2);
    let fh = FileHeader {
        compression: h16(4),
        version: h16(6),
        first_movie_image: le::i32_at(b, 8).unwrap_or(0),
        total_image_count: h32(12),
        first_image_no: le::i32_at(b, 16).unwrap_or(0),
        image_count: h32(20) as usize,
        off_image_header: h32(24) as usize,
        off_setup: h32(28) as usize,
        off_image_offsets: h32(32) as usize,
        trigger_time: Time64(le::u64_at(b, 36).unwrap_or(0)),
    };
    let version = fh.version;
    if (headersize as usize) < FILE_HEADER_LEN {
        return Err(corrupt(format!(
            "CINEFILEHEADER Headersize is {headersize}; it must be at least 44"
        )));
    }
    if version != 1 {
        return Err(unsupported(
            path,
            format!(
                "CINE file version {version} is not supported (only version 1, with 64-bit image offsets)"
            ),
            "re-save the movie as .cine from a current PCC",
        ));
    }
    match fh.compression {
        0 => {}
        1 => {
            return Err(unsupported(
                path,
                "JPEG-compressed CINE (Compression = 1) is not supported".into(),
                "export the movie from PCC as uncompressed monochrome .cine, or as a TIFF/PNG sequence",
            ));
        }
        2 => {
            return Err(unsupported(
                path,
                "raw Bayer colour CINE (Compression = 2, uninterpolated CFA) is not supported; this reader handles monochrome cameras only".into(),
                "record with a monochrome camera, or export grayscale frames from PCC as a TIFF/PNG sequence",
            ));
        }
        c => {
            return Err(corrupt(format!(
                "Compression is {c}; valid values are 0 (gray), 1 (JPEG), 2 (raw Bayer)"
            )));
        }
    }
    Ok(fh)
}

/// The fields of BITMAPINFOHEADER that [`parse`] uses, validated, with the pixel format and
/// the size of one image (anchors §1.2).
struct Bitmap {
    height_raw: i32,
    width: usize,
    height: usize,
    bit_count: u16,
    bi_compression: u32,
    size_image: u32,
    x_pels_per_meter: i32,
    clr_important: u32,
    pixel_format: PixelFormat,
    frame_bytes: usize,
}

/// BITMAPINFOHEADER (40 bytes at OffImageHeader): size, monochrome 8/16-bit, unpacked or
/// 10/12-bit packed, dimensions within [`MAX_DIM`].
fn bitmap_header(b: &[u8], path: &Path, off_image_header: usize) -> Result<Bitmap> {
    let len = b.len();
    let corrupt = |m: String| VideoError::corrupt(path, m);
    let bi_end = need(
        path,
        len,
        off_image_header.checked_add(BITMAP_HEADER_LEN),
        "the BITMAPINFOHEADER (40 bytes at OffImageHeader)",
    )?;
    let bi = &b[off_image_header..bi_end];
    let bi_size = le::u32_at(bi, 0).unwrap_or(0);
    let width_raw = le::i32_at(bi, 4).unwrap_or(0);
    let height_raw = le::i32_at(bi, 8).unwrap_or(0);
    let bit_count = le::u16_at(bi, 14).unwrap_or(0);
    let bi_compression = le::u32_at(bi, 16).unwrap_or(0);
    let size_image = le::u32_at(bi, 20).unwrap_or(0);
    let x_pels_per_meter = le::i32_at(bi, 24).unwrap_or(0);
    let clr_important = le::u32_at(bi, 36).unwrap_or(0);
    if (bi_size as usize) < BITMAP_HEADER_LEN {
        return Err(corrupt(format!(
            "BITMAPINFOHEADER biSize is {bi_size}; it must be at least 40"
        )));
    }
    if width_raw <= 0 || width_raw as usize > MAX_DIM {
        return Err(corrupt(format!(
            "image width is {width_raw}; it must be 1..={MAX_DIM}"
        )));
    }
    let height_abs = height_raw.unsigned_abs() as usize;
    if height_abs == 0 || height_abs > MAX_DIM {
        return Err(corrupt(format!(
            "image height is {height_raw}; it must be 1..={MAX_DIM} (or negative for top-down rows)"
        )));
    }
    let (width, height) = (width_raw as usize, height_abs);
    match bit_count {
        24 | 48 => {
            return Err(unsupported(
                path,
                format!(
                    "colour CINE ({bit_count} bits per pixel, BGR) is not supported; this reader handles monochrome 8/16-bit and packed 10/12-bit"
                ),
                "record with a monochrome camera, or export grayscale frames from PCC as a TIFF/PNG sequence",
            ));
        }
        8 | 16 => {}
        other => {
            return Err(corrupt(format!(
                "biBitCount is {other}; valid values are 8 or 16 (monochrome), 24 or 48 (colour)"
            )));
        }
    }
    let pixel_format = match (bi_compression, bit_count) {
        (BI_RGB, 8) => PixelFormat::Mono8,
        (BI_RGB, _) => PixelFormat::Mono16,
        (BI_PACKED10, _) => PixelFormat::Packed10,
        (BI_PACKED12L, _) => PixelFormat::Packed12,
        (c, _) => {
            return Err(corrupt(format!(
                "biCompression is {c}; valid values are 0 (unpacked), 256 (10-bit packed), 1024 (12-bit packed)"
            )));
        }
    };
    let pixels = width * height; // ≤ 2^32, no overflow on 64-bit
    let frame_bytes =
        image_bytes(pixel_format, pixels).ok_or_else(|| corrupt("image size overflows".into()))?;
    Ok(Bitmap {
        height_raw,
        width,
        height,
        bit_count,
        bi_compression,
        size_image,
        x_pels_per_meter,
        clr_important,
        pixel_format,
        frame_bytes,
    })
}

/// SETUP (at OffSetup): the `ST` mark, its length, monochrome only (no colour, no CFA).
/// Returns the setup and the offset just past it (where the tagged blocks start).
fn setup_block(b: &[u8], path: &Path, off_setup: usize) -> Result<(Setup, usize)> {
    let len = b.len();
    let corrupt = |m: String| VideoError::corrupt(path, m);
    let h16 = |o| le::u16_at(b, o).unwrap_or(0);
    need(
        path,
        len,
        off_setup.checked_add(off::LENGTH + 2),
        "the SETUP header (Mark and Length)",
    )?;
    let mark = &b[off_setup + off::MARK..off_setup + off::MARK + 2];
    if mark != b"ST" {
        return Err(corrupt(format!(
            "SETUP Mark at offset {} is {:?}, not \"ST\"",
            off_setup + off::MARK,
            String::from_utf8_lossy(mark)
        )));
    }
    let setup_len = h16(off_setup + off::LENGTH);
    if (setup_len as usize) < off::LENGTH + 2 {
        return Err(corrupt(format!(
            "SETUP Length is {setup_len}; it must be at least 144"
        )));
    }
    let setup_end = need(
        path,
        len,
        off_setup.checked_add(setup_len as usize),
        "the SETUP block (Length bytes at OffSetup)",
    )?;
    let setup = Setup::parse(&b[off_setup..setup_end], setup_len);
    if setup.enable_color.unwrap_or(0) != 0 {
        return Err(unsupported(
            path,
            "colour CINE (SETUP bEnableColor ≠ 0) is not supported; this reader handles monochrome cameras only".into(),
            "record with a monochrome camera, or export grayscale frames from PCC as a TIFF/PNG sequence",
        ));
    }
    if let Some(cfa) = setup.cfa.filter(|c| c & 0x00FF_FFFF != 0) {
        return Err(unsupported(
            path,
            format!(
                "raw Bayer CINE (SETUP CFA pattern {}) is not supported; this reader handles monochrome (CFA = 0) only",
                cfa & 0x00FF_FFFF
            ),
            "record with a monochrome camera, or export grayscale frames from PCC as a TIFF/PNG sequence",
        ));
    }
    Ok((setup, setup_end))
}

/// Significant bits per pixel: SETUP RealBPP when within the container, else
/// biClrImportant = 2^RealBPP, else the container's bits.
fn real_bpp(bi: &Bitmap, setup: &Setup, warnings: &mut Vec<String>) -> u32 {
    let clr_important = bi.clr_important;
    let container_bits = match bi.pixel_format {
        PixelFormat::Mono8 => 8,
        PixelFormat::Mono16 => 16,
        PixelFormat::Packed10 => 10,
        PixelFormat::Packed12 => 12,
    };
    match setup.real_bpp {
        Some(r) if r >= 1 && r <= container_bits => r,
        Some(r) => {
            warnings.push(format!(
                "SETUP RealBPP {r} is outside 1..={container_bits}; using {container_bits}"
            ));
            container_bits
        }
        None => {
            // biClrImportant = 2^RealBPP in every sample
            if clr_important.is_power_of_two()
                && clr_important.trailing_zeros() <= container_bits
                && clr_important > 1
            {
                clr_important.trailing_zeros()
            } else {
                container_bits
            }
        }
    }
}

/// The image offset table (8 bytes per image at OffImageOffsets): the images fit in the
/// file, and every offset leaves room for its 8-byte header and image.
fn offset_table(
    b: &[u8],
    path: &Path,
    image_count: usize,
    off_image_offsets: usize,
    frame_bytes: usize,
) -> Result<()> {
    let len = b.len();
    let corrupt = |m: String| VideoError::corrupt(path, m);
    let min_images = image_count
        .checked_mul(frame_bytes.saturating_add(8))
        .ok_or_else(|| corrupt(format!("ImageCount {image_count} is absurd")))?;
    if min_images > len {
        return Err(corrupt(format!(
            "ImageCount is {image_count} images of {frame_bytes} bytes ({min_images} bytes with their 8-byte headers), but the file has only {len} bytes: the count is wrong or the file is truncated"
        )));
    }
    let table_end = need(
        path,
        len,
        image_count
            .checked_mul(8)
            .and_then(|t| t.checked_add(off_image_offsets)),
        "the image offset table (8 bytes per image at OffImageOffsets)",
    )?;
    for i in 0..image_count {
        let p = le::i64_at(b, off_image_offsets + 8 * i).unwrap_or(-1);
        let ok = p >= 0
            && (p as u64)
                .checked_add(8 + frame_bytes as u64)
                .is_some_and(|e| e <= len as u64);
        if !ok {
            return Err(corrupt(format!(
                "the offset of image {i} is {p}, which does not leave room for an image of {frame_bytes} bytes before the end of the file ({len} bytes)"
            )));
        }
    }
    let _ = table_end;
    Ok(())
}

/// Tagged blocks between SETUP and the offset table (anchors §1.5): the offsets of the
/// per-image timestamps (1002) and exposures (1003) when they cover every image.
fn tagged_blocks(
    b: &[u8],
    setup_end: usize,
    off_image_offsets: usize,
    image_count: usize,
    warnings: &mut Vec<String>,
) -> (Option<usize>, Option<usize>) {
    let len = b.len();
    let h16 = |o| le::u16_at(b, o).unwrap_or(0);
    let h32 = |o| le::u32_at(b, o).unwrap_or(0);
    let mut timestamps_at = None;
    let mut exposures_at = None;
    let mut pos = setup_end;
    while pos
        .checked_add(8)
        .is_some_and(|e| e <= off_image_offsets && e <= len)
    {
        let size = h32(pos) as usize;
        let ty = h16(pos + 4);
        if size < 8 {
            warnings.push(format!(
                "tagged block at offset {pos} has size {size} (< 8); ignoring the rest of the tagged blocks"
            ));
            break;
        }
        let Some(end) = pos.checked_add(size).filter(|&e| e <= off_image_offsets.min(len)) else {
            warnings.push(format!("tagged block {ty} at offset {pos} (size {size}) runs past the image offset table; ignoring it"));
            break;
        };
        let data = pos + 8;
        let n = size - 8;
        match ty {
            TAG_TIME_ONLY => {
                if n / 8 >= image_count {
                    timestamps_at = Some(data);
                } else {
                    warnings.push(format!(
                        "timestamp block 1002 holds {} entries for {image_count} images; ignoring it",
                        n / 8
                    ));
                }
            }
            TAG_EXPOSURE_ONLY => {
                if n / 4 >= image_count {
                    exposures_at = Some(data);
                } else {
                    warnings.push(format!(
                        "exposure block 1003 holds {} entries for {image_count} images; ignoring it",
                        n / 4
                    ));
                }
            }
            _ => {}
        }
        pos = end;
    }
    (timestamps_at, exposures_at)
}

impl CineHeader {
    /// File offset of image record `i` (validated by [`parse`]).
    pub fn image_offset(&self, b: &[u8], i: usize) -> usize {
        le::i64_at(b, self.off_image_offsets + 8 * i).unwrap_or(0) as usize
    }
    /// Timestamp of image `i` from block 1002.
    pub fn timestamp(&self, b: &[u8], i: usize) -> Option<Time64> {
        let at = self.timestamps_at?;
        le::u64_at(b, at + 8 * i).map(Time64)
    }
    /// Exposure of image `i` from block 1003 [s].
    pub fn exposure_s(&self, b: &[u8], i: usize) -> Option<f64> {
        let at = self.exposures_at?;
        le::u32_at(b, at + 4 * i).map(|v| v as f64 / 4_294_967_296.0)
    }
}
