//! Images: the linear float image, tone mapping, atomic EXR/PNG writing, and error metrics.

use crate::math::Rgb;
use std::path::{Path, PathBuf};

/// A linear-radiance RGB image, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Pixels, row-major.
    pub data: Vec<Rgb>,
}

/// Errors reading or writing images.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The file name has no extension we write.
    #[error("{0}: unsupported image format (allowed: .png, .exr)")]
    Format(PathBuf),
    /// The encoder or the file system failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: image::ImageError,
    },
    /// The two images differ in size.
    #[error("image sizes differ: {0}x{1} vs {2}x{3}")]
    Size(u32, u32, u32, u32),
}

fn srgb_encode(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

impl Image {
    /// 8-bit sRGB bytes, RGB row by row, clamped to [0, 1] (non-finite values black): what a
    /// PNG of this image shows.
    pub fn to_srgb8(&self) -> Vec<u8> {
        self.data
            .iter()
            .flat_map(|c| {
                c.to_array().map(|v| {
                    (srgb_encode(if v.is_finite() {
                        v.clamp(0.0, 1.0)
                    } else {
                        0.0
                    }) * 255.0
                        + 0.5) as u8
                })
            })
            .collect()
    }

    /// A black image.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            data: vec![Rgb::ZERO; (width * height) as usize],
        }
    }

    /// The pixel at column `x`, row `y`.
    pub fn get(&self, x: u32, y: u32) -> Rgb {
        self.data[(y * self.width + x) as usize]
    }

    /// Mean over pixels and channels.
    pub fn mean(&self) -> f64 {
        self.data
            .iter()
            .map(|c| (c.x + c.y + c.z) as f64)
            .sum::<f64>()
            / (3 * self.data.len()).max(1) as f64
    }

    /// Count of pixels with a NaN or infinite channel.
    pub fn nonfinite_count(&self) -> usize {
        self.data.iter().filter(|c| !c.is_finite()).count()
    }

    /// Writes `.exr` (linear float) or `.png` (clamped, sRGB-encoded) atomically: to a temporary
    /// file beside the target, then renamed, so a reader never sees half an image.
    pub fn write(&self, path: &Path) -> Result<(), ImageError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let (fmt, dynimg) = match ext.as_deref() {
            Some("exr") => {
                let raw: Vec<f32> = self.data.iter().flat_map(|c| c.to_array()).collect();
                let img = image::Rgb32FImage::from_raw(self.width, self.height, raw)
                    .expect("buffer size matches");
                (
                    image::ImageFormat::OpenExr,
                    image::DynamicImage::ImageRgb32F(img),
                )
            }
            Some("png") => {
                let img = image::RgbImage::from_raw(self.width, self.height, self.to_srgb8())
                    .expect("buffer size matches");
                (image::ImageFormat::Png, image::DynamicImage::ImageRgb8(img))
            }
            _ => return Err(ImageError::Format(path.to_path_buf())),
        };
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
        let io = |source| ImageError::Io {
            path: path.to_path_buf(),
            source,
        };
        dynimg.save_with_format(&tmp, fmt).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            io(e)
        })?;
        std::fs::rename(&tmp, path).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            io(image::ImageError::IoError(e))
        })
    }

    /// Reads an image (EXR as linear; 8-bit formats are decoded from sRGB).
    pub fn read(path: &Path) -> Result<Self, ImageError> {
        let img = image::open(path).map_err(|source| ImageError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let linear = matches!(
            img,
            image::DynamicImage::ImageRgb32F(_) | image::DynamicImage::ImageRgba32F(_)
        );
        let f = img.to_rgb32f();
        let (width, height) = f.dimensions();
        let dec = |v: f32| if linear { v } else { srgb_decode(v) };
        let data = f
            .pixels()
            .map(|p| Rgb::new(dec(p[0]), dec(p[1]), dec(p[2])))
            .collect();
        Ok(Self {
            width,
            height,
            data,
        })
    }
}

/// The sRGB transfer function's inverse: display value in [0, 1] to linear.
pub fn srgb_decode(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// What relMSE adds to the reference's square before dividing by it: the error where the
/// reference is black still counts, and stays finite (as in Mitsuba's and pbrt's relMSE).
pub const REL_EPSILON: f64 = 0.01;

/// The denominator of a relMSE term for reference value `r`: `r² + ε` ([`REL_EPSILON`]). Every
/// relMSE in photon (an image's, a pixel's, noise and bias apart) divides by it.
#[inline]
pub fn rel_denominator(r: f64) -> f64 {
    r * r + REL_EPSILON
}

// ANCHOR: rel_se
/// One pixel's relMSE term: the mean over its channels of `(x − r)² / (r² + 0.01)`.
pub fn rel_se(x: Rgb, r: Rgb) -> f32 {
    let d = x - r;
    (d * d / (r * r + Rgb::splat(REL_EPSILON as f32))).element_sum() / 3.0
}
// ANCHOR_END: rel_se

/// The error heat-map colour of a per-pixel relative squared error, as display (sRGB) values:
/// black at 10⁻⁴ and below, through red and yellow to white at 1 and above, on a log scale;
/// non-finite errors are white. `photon compare --heatmap` and the app draw with it.
pub fn heat_color(e: f32) -> [f32; 3] {
    let t = if e.is_finite() {
        ((e.max(1e-8).log10() + 4.0) / 4.0).clamp(0.0, 1.0)
    } else {
        1.0
    };
    let ramp = |a: f32, b: f32| ((t - a) / (b - a)).clamp(0.0, 1.0);
    [ramp(0.0, 0.4), ramp(0.4, 0.8), ramp(0.8, 1.0)]
}

/// The error heat-map of `x` against `r` as an image: [`heat_color`] of every pixel's
/// [`rel_se`], stored linear so that writing it as PNG gives exactly those display colours.
pub fn error_heat_map(x: &Image, r: &Image) -> Image {
    Image {
        width: x.width,
        height: x.height,
        data: x
            .data
            .iter()
            .zip(&r.data)
            .map(|(p, q)| {
                let [a, b, c] = heat_color(rel_se(*p, *q));
                Rgb::new(srgb_decode(a), srgb_decode(b), srgb_decode(c))
            })
            .collect(),
    }
}

/// relMSE: mean over pixels and channels of `(x − r)² / (r² + 0.01)`.
pub fn rel_mse(x: &Image, r: &Image) -> Result<f64, ImageError> {
    same_size(x, r)?;
    let mut s = 0.0f64;
    for (a, b) in x.data.iter().zip(&r.data) {
        for c in 0..3 {
            let (a, b) = (a[c] as f64, b[c] as f64);
            s += (a - b) * (a - b) / rel_denominator(b);
        }
    }
    Ok(s / (3 * x.data.len()).max(1) as f64)
}

fn same_size(x: &Image, r: &Image) -> Result<(), ImageError> {
    if x.width != r.width || x.height != r.height {
        return Err(ImageError::Size(x.width, x.height, r.width, r.height));
    }
    Ok(())
}
