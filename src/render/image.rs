//! Linear RGB images: PNG (tone-mapped sRGB), PFM and OpenEXR output, and error metrics.

use crate::io::{InputError, OutputError, read_input, write_atomic};
use glam::DVec3;
use std::path::{Path, PathBuf};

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

/// Why an image could not be written, read or compared.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ImageError {
    /// The file name does not end in a known image format.
    #[error("{} must end in {allowed}", path.display())]
    Extension {
        /// The file.
        path: PathBuf,
        /// The endings accepted.
        allowed: &'static str,
    },
    /// Two images of different sizes.
    #[error("the reference is {}×{} but the image is {}×{}", reference.0, reference.1, image.0, image.1)]
    SizeMismatch {
        /// The reference's width and height.
        reference: (u32, u32),
        /// The image's width and height.
        image: (u32, u32),
    },
    /// A file that is not a readable image of the expected format.
    #[error("{} is not a readable color PFM: {reason}", path.display())]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The encoder failed.
    #[error("cannot encode {}: {reason}", path.display())]
    Unwritable {
        /// The file.
        path: PathBuf,
        /// The encoder's reason.
        reason: String,
    },
    /// The file could not be written.
    #[error(transparent)]
    Write(#[from] OutputError),
    /// The file could not be read, is larger than its cap, or would not fit in memory.
    #[error(transparent)]
    Read(#[from] InputError),
    /// A reference holds more bytes than a color PFM of the image's size can.
    #[error(
        "{} holds more than the {} a color PFM of {width}×{height} pixels takes: the reference must have the image's size",
        path.display(),
        crate::memory::bytes(*limit)
    )]
    LargerThanImage {
        /// The file.
        path: PathBuf,
        /// The image's width.
        width: u32,
        /// The image's height.
        height: u32,
        /// The most bytes such a PFM holds.
        limit: u64,
    },
    /// A reference pixel that is not a finite value ≥ 0 (radiance never is).
    #[error(
        "{}: pixel ({x}, {y}) has {} = {value}; a reference must hold finite values ≥ 0",
        path.display(),
        ["red", "green", "blue"][*channel]
    )]
    BadPixel {
        /// The file.
        path: PathBuf,
        /// The pixel's column, from the left.
        x: u32,
        /// The pixel's row, from the top.
        y: u32,
        /// The channel: 0 red, 1 green, 2 blue.
        channel: usize,
        /// The value.
        value: f64,
    },
}

/// The most bytes of a PFM header [`Image::read_pfm`] accepts: `PF`, the width, the height
/// and the scale with the whitespace between them take well under this.
pub const PFM_HEADER_MAX: u64 = 256;

/// The most bytes [`Image::read_pfm`] reads: 16 GiB, a color PFM of 1.4 billion pixels, far
/// beyond any reference image (what fits in memory is checked besides).
pub const PFM_MAX_BYTES: u64 = 16 << 30;

/// The image formats by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Png,
    Pfm,
    Exr,
}

/// The format `path`'s extension names.
fn format(path: &Path) -> Result<Format, ImageError> {
    match crate::io::extension(path).as_deref() {
        Some("png") => Ok(Format::Png),
        Some("pfm") => Ok(Format::Pfm),
        Some("exr") => Ok(Format::Exr),
        _ => Err(ImageError::Extension {
            path: path.to_owned(),
            allowed: ".png, .pfm or .exr",
        }),
    }
}

/// Checks that `path` names an image format [`Image::write`] writes and can be written, before
/// any rendering is done.
///
/// # Errors
/// [`ImageError::Extension`] or [`ImageError::Write`].
pub fn check_image_path(path: &Path) -> Result<(), ImageError> {
    format(path)?;
    Ok(crate::io::check_output(path)?)
}

/// The 8-bit sRGB encoding of a linear value (clamped to `[0, 1]`), as PNG output stores it.
pub fn srgb8(x: f64) -> u8 {
    let x = x.clamp(0.0, 1.0);
    let v = if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (v * 255.0 + 0.5) as u8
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

    /// Checks that `reference` has this image's size.
    ///
    /// # Errors
    /// [`ImageError::SizeMismatch`].
    pub fn check_size(&self, reference: &Image) -> Result<(), ImageError> {
        if (self.width, self.height) == (reference.width, reference.height) {
            Ok(())
        } else {
            Err(ImageError::SizeMismatch {
                reference: (reference.width, reference.height),
                image: (self.width, self.height),
            })
        }
    }

    /// Writes the image by extension, atomically: `.png` (clamped, sRGB), `.pfm` or `.exr`
    /// (linear float).
    ///
    /// # Errors
    /// Another extension, or an I/O failure.
    pub fn write(&self, path: &Path) -> Result<(), ImageError> {
        let io = |e: &dyn std::fmt::Display| std::io::Error::other(e.to_string());
        match format(path)? {
            Format::Png => {
                let bytes: Vec<u8> = self
                    .pixels
                    .iter()
                    .flat_map(|p| p.to_array().map(srgb8))
                    .collect();
                write_atomic(path, |w| {
                    use image::ImageEncoder;
                    image::codecs::png::PngEncoder::new(w)
                        .write_image(&bytes, self.width, self.height, image::ColorType::Rgb8)
                        .map_err(|e| io(&e))
                })?;
            }
            Format::Pfm => write_atomic(path, |w| {
                write!(w, "PF\n{} {}\n-1.0\n", self.width, self.height)?;
                // PFM stores rows bottom to top, little-endian for a negative scale.
                for y in (0..self.height).rev() {
                    for x in 0..self.width {
                        for c in self.get(x, y).to_array() {
                            w.write_all(&(c as f32).to_le_bytes())?;
                        }
                    }
                }
                Ok(())
            })?,
            Format::Exr => {
                use exr::prelude::{Image as ExrImage, SpecificChannels, Vec2, WritableImage};
                let width = self.width as usize;
                let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
                    let p = self.pixels[y * width + x];
                    (p.x as f32, p.y as f32, p.z as f32)
                });
                let mut bytes = std::io::Cursor::new(Vec::new());
                ExrImage::from_channels((width, self.height as usize), channels)
                    .write()
                    .to_buffered(&mut bytes)
                    .map_err(|e| ImageError::Unwritable {
                        path: path.to_owned(),
                        reason: e.to_string(),
                    })?;
                write_atomic(path, |w| w.write_all(bytes.get_ref()))?;
            }
        }
        Ok(())
    }

    /// Reads a PFM file (color, either byte order), of at most [`PFM_MAX_BYTES`] bytes.
    ///
    /// # Errors
    /// [`ImageError::Read`] for a file that cannot be read, is larger than the cap or does not
    /// fit in memory, [`ImageError::Unreadable`] for a malformed one (a header whose size
    /// overflows included).
    pub fn read_pfm(path: &Path) -> Result<Image, ImageError> {
        Self::parse_pfm(path, &read_input(path, PFM_MAX_BYTES)?)
    }

    /// Reads a reference for a `width × height` image: a PFM of exactly that size whose every
    /// value is finite and ≥ 0. No more bytes are read than such a PFM holds, so an endless or
    /// oversized file is refused at once.
    ///
    /// # Errors
    /// As [`read_pfm`](Self::read_pfm), and [`ImageError::LargerThanImage`],
    /// [`ImageError::SizeMismatch`] or [`ImageError::BadPixel`] (the first bad value, row by
    /// row from the top-left).
    pub fn read_reference(path: &Path, width: u32, height: u32) -> Result<Image, ImageError> {
        // At most 2⁶⁴ pixels of 12 bytes: in u128, no overflow.
        let data = u128::from(width) * u128::from(height) * 12;
        let limit = u64::try_from(data + u128::from(PFM_HEADER_MAX)).unwrap_or(u64::MAX);
        let bytes = read_input(path, limit).map_err(|e| match e {
            InputError::TooLarge { path, .. } => ImageError::LargerThanImage {
                path,
                width,
                height,
                limit,
            },
            e => ImageError::Read(e),
        })?;
        let img = Self::parse_pfm(path, &bytes)?;
        Image::new_unallocated(width, height).check_size(&img)?;
        let bad = img.pixels.iter().enumerate().find_map(|(k, p)| {
            (0..3)
                .find(|&c| !(p[c].is_finite() && p[c] >= 0.0))
                .map(|c| (k, c, p[c]))
        });
        if let Some((k, channel, value)) = bad {
            let w = width as usize;
            return Err(ImageError::BadPixel {
                path: path.to_owned(),
                x: (k % w) as u32,
                y: (k / w) as u32,
                channel,
                value,
            });
        }
        Ok(img)
    }

    /// A `width × height` image with no pixels, for size checks.
    fn new_unallocated(width: u32, height: u32) -> Image {
        Image {
            width,
            height,
            pixels: Vec::new(),
        }
    }

    /// Parses the bytes of a PFM file read from `path`.
    fn parse_pfm(path: &Path, bytes: &[u8]) -> Result<Image, ImageError> {
        let fail = |s: &str| ImageError::Unreadable {
            path: path.to_owned(),
            reason: s.to_owned(),
        };
        // The header lies within the first PFM_HEADER_MAX bytes: four fields and the one
        // whitespace byte that ends it.
        let head = &bytes[..bytes.len().min(PFM_HEADER_MAX as usize)];
        let mut fields = Vec::new();
        let mut pos = 0;
        while fields.len() < 4 {
            while pos < head.len() && head[pos].is_ascii_whitespace() {
                pos += 1;
            }
            let start = pos;
            while pos < head.len() && !head[pos].is_ascii_whitespace() {
                pos += 1;
            }
            if start == pos {
                break;
            }
            fields.push(String::from_utf8_lossy(&head[start..pos]).into_owned());
        }
        if fields.first().map(String::as_str) != Some("PF") {
            return Err(fail("the header must start with PF"));
        }
        if fields.len() < 4 || pos >= head.len() {
            return Err(fail(
                "the header must hold PF, the width, the height and the scale",
            ));
        }
        pos += 1;
        let (w, h, scale): (u32, u32, f64) =
            match (fields[1].parse(), fields[2].parse(), fields[3].parse()) {
                (Ok(w), Ok(h), Ok(s)) if s != 0.0 && f64::is_finite(s) => (w, h, s),
                _ => return Err(fail("bad width, height or scale")),
            };
        let size = (w as usize)
            .checked_mul(h as usize)
            .and_then(|n| Some((n, n.checked_mul(12)?)))
            .and_then(|(n, data)| Some((n, pos.checked_add(data)?)));
        let Some((n, end)) = size else {
            return Err(fail(&format!(
                "its header's {w}×{h} pixels are more than this machine can address"
            )));
        };
        if bytes.len() < end {
            return Err(fail("the file is shorter than its header says"));
        }
        crate::memory::check("the image", crate::memory::times(n as u64, 24)).map_err(
            |source| InputError::Memory {
                path: path.to_owned(),
                source,
            },
        )?;
        let mut img = Image::new(w, h);
        for (k, chunk) in bytes[pos..end].chunks_exact(4).enumerate() {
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
}
