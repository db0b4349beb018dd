//! Linear RGB images: PNG (tone-mapped sRGB), PFM and OpenEXR output, and error metrics.

use glam::DVec3;
use std::fmt;
use std::io::Write;
use std::path::Path;

/// A linear RGB image, row-major from the top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width · height` pixels.
    pub pixels: Vec<DVec3>,
}

/// Why an image could not be written or read.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageError(pub String);

impl fmt::Display for ImageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ImageError {}

/// The sRGB transfer function of a linear value in `[0, 1]`.
fn srgb(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

impl Image {
    /// A black image.
    pub fn new(width: u32, height: u32) -> Self {
        Image {
            width,
            height,
            pixels: vec![DVec3::ZERO; width as usize * height as usize],
        }
    }

    /// Pixel `(x, y)`.
    pub fn get(&self, x: u32, y: u32) -> DVec3 {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// The mean over all pixels, per channel.
    pub fn mean(&self) -> DVec3 {
        self.pixels.iter().sum::<DVec3>() / self.pixels.len().max(1) as f64
    }

    /// Root-mean-square error against `reference` over all pixels and channels.
    ///
    /// # Errors
    /// Images of different sizes.
    pub fn rmse(&self, reference: &Image) -> Result<f64, ImageError> {
        self.check_size(reference)?;
        let sum: f64 = self
            .pixels
            .iter()
            .zip(&reference.pixels)
            .map(|(a, b)| (*a - *b).length_squared())
            .sum();
        Ok((sum / (3 * self.pixels.len()) as f64).sqrt())
    }

    /// Relative MSE `mean((a − b)² / (b² + 0.01))` against `reference` (the 0.01 guards black
    /// pixels).
    ///
    /// # Errors
    /// Images of different sizes.
    pub fn relative_mse(&self, reference: &Image) -> Result<f64, ImageError> {
        self.check_size(reference)?;
        let sum: f64 = self
            .pixels
            .iter()
            .zip(&reference.pixels)
            .map(|(a, b)| ((*a - *b) * (*a - *b) / (*b * *b + 0.01)).element_sum())
            .sum();
        Ok(sum / (3 * self.pixels.len()) as f64)
    }

    fn check_size(&self, o: &Image) -> Result<(), ImageError> {
        if (self.width, self.height) == (o.width, o.height) {
            Ok(())
        } else {
            Err(ImageError(format!(
                "the reference is {}×{} but the image is {}×{}",
                o.width, o.height, self.width, self.height
            )))
        }
    }

    /// Writes the image by extension: `.png` (clamped, sRGB), `.pfm` or `.exr` (linear float).
    ///
    /// # Errors
    /// Another extension, or an I/O failure.
    pub fn write(&self, path: &Path) -> Result<(), ImageError> {
        let fail =
            |e: &dyn fmt::Display| ImageError(format!("cannot write {}: {e}", path.display()));
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => {
                let bytes: Vec<u8> = self
                    .pixels
                    .iter()
                    .flat_map(|p| p.to_array().map(|c| (srgb(c) * 255.0 + 0.5) as u8))
                    .collect();
                image::save_buffer(
                    path,
                    &bytes,
                    self.width,
                    self.height,
                    image::ColorType::Rgb8,
                )
                .map_err(|e| fail(&e))
            }
            Some("pfm") => {
                let mut out = Vec::with_capacity(self.pixels.len() * 12 + 32);
                write!(out, "PF\n{} {}\n-1.0\n", self.width, self.height).map_err(|e| fail(&e))?;
                // PFM stores rows bottom to top, little-endian for a negative scale.
                for y in (0..self.height).rev() {
                    for x in 0..self.width {
                        for c in self.get(x, y).to_array() {
                            out.extend_from_slice(&(c as f32).to_le_bytes());
                        }
                    }
                }
                std::fs::write(path, out).map_err(|e| fail(&e))
            }
            Some("exr") => exr::prelude::write_rgb_file(
                path,
                self.width as usize,
                self.height as usize,
                |x, y| {
                    let p = self.pixels[y * self.width as usize + x];
                    (p.x as f32, p.y as f32, p.z as f32)
                },
            )
            .map_err(|e| fail(&e)),
            _ => Err(ImageError(format!(
                "{} must end in .png, .pfm or .exr",
                path.display()
            ))),
        }
    }

    /// Reads a PFM file (color, either byte order).
    ///
    /// # Errors
    /// A missing or malformed file.
    pub fn read_pfm(path: &Path) -> Result<Image, ImageError> {
        let fail = |s: &str| {
            ImageError(format!(
                "{} is not a readable color PFM: {s}",
                path.display()
            ))
        };
        let bytes = std::fs::read(path).map_err(|e| fail(&e.to_string()))?;
        let mut fields = Vec::new();
        let mut pos = 0;
        while fields.len() < 4 && pos < bytes.len() {
            while pos < bytes.len() && bytes[pos].is_ascii_whitespace() {
                pos += 1;
            }
            let start = pos;
            while pos < bytes.len() && !bytes[pos].is_ascii_whitespace() {
                pos += 1;
            }
            fields.push(String::from_utf8_lossy(&bytes[start..pos]).into_owned());
        }
        pos += 1;
        if fields.len() < 4 || fields[0] != "PF" {
            return Err(fail("the header must start with PF"));
        }
        let (w, h, scale): (u32, u32, f64) =
            match (fields[1].parse(), fields[2].parse(), fields[3].parse()) {
                (Ok(w), Ok(h), Ok(s)) => (w, h, s),
                _ => return Err(fail("bad width, height or scale")),
            };
        let n = w as usize * h as usize;
        if bytes.len() < pos + n * 12 {
            return Err(fail("the file is shorter than its header says"));
        }
        let mut img = Image::new(w, h);
        for (k, chunk) in bytes[pos..pos + n * 12].chunks_exact(4).enumerate() {
            let raw: [u8; 4] = chunk.try_into().expect("4 bytes");
            let v = f64::from(if scale < 0.0 {
                f32::from_le_bytes(raw)
            } else {
                f32::from_be_bytes(raw)
            });
            let (pixel, channel) = (k / 3, k % 3);
            let (x, y) = (pixel % w as usize, h as usize - 1 - pixel / w as usize);
            img.pixels[y * w as usize + x][channel] = v;
        }
        Ok(img)
    }

    /// Pixels scaled by an integer factor (nearest neighbour), for figures.
    pub fn upscaled(&self, factor: u32) -> Image {
        let (w, h) = (self.width * factor, self.height * factor);
        let mut out = Image::new(w, h);
        for y in 0..h {
            for x in 0..w {
                out.pixels[(y * w + x) as usize] = self.get(x / factor, y / factor);
            }
        }
        out
    }

    /// Images side by side in rows of `columns`, separated by a `gap` of white.
    pub fn mosaic(images: &[Image], columns: usize, gap: u32) -> Image {
        let (cw, ch) = images
            .iter()
            .fold((0, 0), |(w, h), i| (w.max(i.width), h.max(i.height)));
        let rows = images.len().div_ceil(columns.max(1)) as u32;
        let cols = columns.min(images.len()).max(1) as u32;
        let mut out = Image::new(cols * cw + (cols + 1) * gap, rows * ch + (rows + 1) * gap);
        out.pixels.fill(DVec3::ONE);
        for (k, img) in images.iter().enumerate() {
            let (ox, oy) = (
                gap + (k as u32 % cols) * (cw + gap),
                gap + (k as u32 / cols) * (ch + gap),
            );
            for y in 0..img.height {
                for x in 0..img.width {
                    out.pixels[((oy + y) * out.width + ox + x) as usize] = img.get(x, y);
                }
            }
        }
        out
    }
}
