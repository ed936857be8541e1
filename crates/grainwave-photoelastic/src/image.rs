//! Images as the camera records them: a pixel grid in metres, intensities in f64, PNG I/O,
//! seeded noise.
//!
//! Pixel (col, row) has its centre at x = x_left + (col + ½)·p, y = y_top − (row + ½)·p
//! (row 0 at the top, y up in metres), p the pixel size.

use crate::error::{PhotoelasticError, Result, finite, positive};
use std::path::Path;

/// Where the camera's pixels lie in the object plane.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PixelGrid {
    /// x of the left edge of column 0 [m]
    pub x_left_m: f64,
    /// y of the top edge of row 0 [m]
    pub y_top_m: f64,
    /// pixel size (square pixels) [m]
    pub pixel_m: f64,
    /// number of columns
    pub width: usize,
    /// number of rows
    pub height: usize,
}

impl PixelGrid {
    /// A grid, checking that it has pixels and a positive pixel size.
    pub fn new(x_left_m: f64, y_top_m: f64, pixel_m: f64, width: usize, height: usize) -> Result<Self> {
        finite("x_left", x_left_m)?;
        finite("y_top", y_top_m)?;
        positive("pixel size", pixel_m)?;
        if width == 0 || height == 0 {
            return Err(PhotoelasticError::EmptyImage {
                what: format!("{width} × {height} pixels"),
            });
        }
        Ok(PixelGrid {
            x_left_m,
            y_top_m,
            pixel_m,
            width,
            height,
        })
    }

    /// A `pixels` × `pixels` grid centred on (`cx_m`, `cy_m`) of side `side_m`.
    pub fn square(cx_m: f64, cy_m: f64, side_m: f64, pixels: usize) -> Result<Self> {
        positive("field of view", side_m)?;
        let p = side_m / pixels.max(1) as f64;
        Self::new(cx_m - 0.5 * side_m, cy_m + 0.5 * side_m, p, pixels, pixels)
    }

    /// Centre of pixel (`col`, `row`) [m]; fractional indices address sub-pixel points.
    #[inline]
    pub fn centre(&self, col: f64, row: f64) -> (f64, f64) {
        (
            self.x_left_m + (col + 0.5) * self.pixel_m,
            self.y_top_m - (row + 0.5) * self.pixel_m,
        )
    }

    /// The column/row range (half-open, clipped to the grid) covering the box
    /// [x0, x1] × [y0, y1] [m]; `None` when it misses the grid.
    pub fn pixel_box(&self, x0: f64, x1: f64, y0: f64, y1: f64) -> Option<(usize, usize, usize, usize)> {
        let c0 = ((x0 - self.x_left_m) / self.pixel_m).floor().max(0.0);
        let c1 = ((x1 - self.x_left_m) / self.pixel_m)
            .ceil()
            .min(self.width as f64);
        let r0 = ((self.y_top_m - y1) / self.pixel_m).floor().max(0.0);
        let r1 = ((self.y_top_m - y0) / self.pixel_m)
            .ceil()
            .min(self.height as f64);
        if !(c0 < c1 && r0 < r1) {
            return None;
        }
        Some((c0 as usize, c1 as usize, r0 as usize, r1 as usize))
    }
}

/// An image: `height` rows of `width` pixels, `channels` (1 gray, 3 RGB) interleaved values.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// columns
    pub width: usize,
    /// rows
    pub height: usize,
    /// values per pixel (1 or 3)
    pub channels: usize,
    /// row-major, channel-interleaved intensities
    pub data: Vec<f64>,
}

impl Image {
    /// An image filled with `value`.
    pub fn filled(width: usize, height: usize, channels: usize, value: f64) -> Self {
        Image {
            width,
            height,
            channels,
            data: vec![value; width * height * channels],
        }
    }

    /// Value at (`col`, `row`, `channel`).
    #[inline]
    pub fn get(&self, col: usize, row: usize, channel: usize) -> f64 {
        self.data[(row * self.width + col) * self.channels + channel]
    }

    /// Sets the value at (`col`, `row`, `channel`).
    #[inline]
    pub fn set(&mut self, col: usize, row: usize, channel: usize, v: f64) {
        self.data[(row * self.width + col) * self.channels + channel] = v;
    }

    /// The channel mean as a one-channel image.
    pub fn to_gray(&self) -> Image {
        if self.channels == 1 {
            return self.clone();
        }
        let nc = self.channels as f64;
        Image {
            width: self.width,
            height: self.height,
            channels: 1,
            data: self
                .data
                .chunks(self.channels)
                .map(|p| p.iter().sum::<f64>() / nc)
                .collect(),
        }
    }

    /// Adds seeded Gaussian noise of standard deviation `sigma` (in intensity units) to every
    /// value (no clipping, so the noise stays unbiased; [`Image::to_u8`] clips).
    pub fn add_gaussian_noise(&mut self, sigma: f64, seed: u64) -> Result<()> {
        use rand::SeedableRng;
        use rand_distr::Distribution;
        if !(sigma.is_finite() && sigma >= 0.0) {
            return Err(PhotoelasticError::arg(
                "noise",
                sigma,
                "must be ≥ 0",
                "give a noise level ≥ 0",
            ));
        }
        if sigma == 0.0 {
            return Ok(());
        }
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
        let normal = rand_distr::Normal::new(0.0, sigma)
            .map_err(|e| PhotoelasticError::arg("noise", sigma, e.to_string(), "give a noise level ≥ 0"))?;
        for v in &mut self.data {
            *v += normal.sample(&mut rng);
        }
        Ok(())
    }

    /// Quantises to 8 bits: `full_scale` maps to 255, values are clipped to [0, 255].
    pub fn to_u8(&self, full_scale: f64) -> Vec<u8> {
        let k = 255.0 / full_scale;
        self.data
            .iter()
            .map(|&v| (v * k).round().clamp(0.0, 255.0) as u8)
            .collect()
    }

    /// Quantises to 16 bits: `full_scale` maps to 65535, values are clipped.
    pub fn to_u16(&self, full_scale: f64) -> Vec<u16> {
        let k = 65535.0 / full_scale;
        self.data
            .iter()
            .map(|&v| (v * k).round().clamp(0.0, 65535.0) as u16)
            .collect()
    }

    /// Checks that every value is finite (never write NaN).
    pub fn check_finite(&self, what: &str) -> Result<()> {
        if let Some(i) = self.data.iter().position(|v| !v.is_finite()) {
            return Err(PhotoelasticError::NonFinite {
                what: format!(
                    "{what}: pixel ({}, {})",
                    (i / self.channels) % self.width,
                    i / self.channels / self.width
                ),
            });
        }
        Ok(())
    }

    /// Writes a PNG (gray or RGB) of `bit_depth` 8 or 16, `full_scale` mapping to white;
    /// atomically.
    pub fn write_png(&self, path: &Path, bit_depth: u8, full_scale: f64) -> Result<()> {
        self.check_finite(&path.display().to_string())?;
        positive("full scale", full_scale)?;
        let colour = match self.channels {
            1 => png::ColorType::Grayscale,
            3 => png::ColorType::Rgb,
            n => {
                return Err(PhotoelasticError::ImageFile {
                    path: path.to_path_buf(),
                    message: format!("{n} channels cannot be written (1 or 3)"),
                });
            }
        };
        let bytes: Vec<u8> = match bit_depth {
            8 => self.to_u8(full_scale),
            16 => self
                .to_u16(full_scale)
                .iter()
                .flat_map(|v| v.to_be_bytes())
                .collect(),
            b => {
                return Err(PhotoelasticError::arg(
                    "bit depth",
                    b,
                    "PNG output is 8 or 16 bit",
                    "give 8 or 16",
                ));
            }
        };
        let (w, h) = (self.width as u32, self.height as u32);
        grainwave_io::atomic::write_with(path, |out| {
            let mut enc = png::Encoder::new(out, w, h);
            enc.set_color(colour);
            enc.set_depth(if bit_depth == 8 {
                png::BitDepth::Eight
            } else {
                png::BitDepth::Sixteen
            });
            let mut wr = enc.write_header().map_err(std::io::Error::other)?;
            wr.write_image_data(&bytes).map_err(std::io::Error::other)?;
            wr.finish().map_err(std::io::Error::other)
        })?;
        Ok(())
    }

    /// Reads an 8- or 16-bit gray, gray+alpha, RGB or RGBA PNG; values scaled to [0, 1]
    /// (255 or 65535 → 1); alpha is dropped.
    pub fn read_png(path: &Path) -> Result<Image> {
        let err = |m: String| PhotoelasticError::ImageFile {
            path: path.to_path_buf(),
            message: m,
        };
        let file = std::fs::File::open(path).map_err(|e| err(e.to_string()))?;
        let mut dec = png::Decoder::new(std::io::BufReader::new(file));
        dec.set_transformations(png::Transformations::EXPAND);
        let mut reader = dec.read_info().map_err(|e| err(e.to_string()))?;
        let size = reader
            .output_buffer_size()
            .ok_or_else(|| err("image too large".to_string()))?;
        let mut buf = vec![0u8; size];
        let info = reader.next_frame(&mut buf).map_err(|e| err(e.to_string()))?;
        let (w, h) = (info.width as usize, info.height as usize);
        if w == 0 || h == 0 {
            return Err(PhotoelasticError::EmptyImage {
                what: path.display().to_string(),
            });
        }
        let (src_ch, keep) = match info.color_type {
            png::ColorType::Grayscale => (1, 1),
            png::ColorType::GrayscaleAlpha => (2, 1),
            png::ColorType::Rgb => (3, 3),
            png::ColorType::Rgba => (4, 3),
            png::ColorType::Indexed => return Err(err("indexed colour not expanded".to_string())),
        };
        let bytes = &buf[..info.buffer_size()];
        let values: Vec<f64> = match info.bit_depth {
            png::BitDepth::Sixteen => bytes
                .chunks_exact(2)
                .map(|b| u16::from_be_bytes([b[0], b[1]]) as f64 / 65535.0)
                .collect(),
            png::BitDepth::Eight => bytes.iter().map(|&b| b as f64 / 255.0).collect(),
            d => return Err(err(format!("bit depth {d:?} not supported (8 or 16)"))),
        };
        let mut data = Vec::with_capacity(w * h * keep);
        for px in values.chunks_exact(src_ch).take(w * h) {
            data.extend_from_slice(&px[..keep]);
        }
        Ok(Image {
            width: w,
            height: h,
            channels: keep,
            data,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trip_8_and_16_bit() {
        let dir = tempfile::tempdir().unwrap();
        let mut img = Image::filled(5, 3, 1, 0.0);
        for (i, v) in img.data.iter_mut().enumerate() {
            *v = i as f64 / 14.0;
        }
        let p = dir.path().join("a.png");
        img.write_png(&p, 16, 1.0).unwrap();
        let back = Image::read_png(&p).unwrap();
        assert_eq!((back.width, back.height, back.channels), (5, 3, 1));
        for (a, b) in img.data.iter().zip(&back.data) {
            assert!((a - b).abs() < 1.0 / 65535.0);
        }
        let rgb = Image::filled(2, 2, 3, 0.5);
        rgb.write_png(&p, 8, 1.0).unwrap();
        let back = Image::read_png(&p).unwrap();
        assert_eq!(back.channels, 3);
        assert!((back.data[0] - 128.0 / 255.0).abs() < 1e-12);
    }

    #[test]
    fn nan_is_refused_and_grid_maps_pixels() {
        let dir = tempfile::tempdir().unwrap();
        let mut img = Image::filled(2, 2, 1, 0.0);
        img.data[3] = f64::NAN;
        let e = img
            .write_png(&dir.path().join("n.png"), 8, 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("pixel (1, 1)"), "{e}");
        assert!(!dir.path().join("n.png").exists());
        let g = PixelGrid::square(0.0, 0.0, 2.0, 4).unwrap();
        assert_eq!(g.centre(0.0, 0.0), (-0.75, 0.75));
        assert_eq!(g.pixel_box(-0.1, 0.1, -0.1, 0.1), Some((1, 3, 1, 3)));
        assert_eq!(g.pixel_box(5.0, 6.0, 0.0, 1.0), None);
        assert!(PixelGrid::new(0.0, 0.0, 1.0, 0, 3).is_err());
    }
}
