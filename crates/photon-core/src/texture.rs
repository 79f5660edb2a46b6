//! Textures: colours that vary over a surface, looked up by the hit point's `(u, v)`.
//!
//! Mitsuba 3's `bitmap` and `checkerboard`, with its conventions: `to_uv` maps the surface's
//! `(u, v)` first; a bitmap's row 0 is the image's top and lies at `v = 0`, its texel `(i, j)`
//! is centred on `((i + ½)/w, (j + ½)/h)`; 8-bit images are sRGB-decoded to linear values
//! (when the file asks, as Mitsuba does), so bilinear filtering blends linear values.

use crate::math::{Rgb, luminance};
use glam::{Affine2, Vec2};
use std::sync::Arc;

/// How a bitmap is read between texel centres (Mitsuba's `filter_type`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TexFilter {
    /// The nearest texel.
    Nearest,
    /// Bilinear interpolation of the four nearest texels (the default).
    Bilinear,
}

/// How coordinates outside [0, 1) are folded back (Mitsuba's `wrap_mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TexWrap {
    /// Tiles the image (the default).
    Repeat,
    /// Tiles it, every other copy mirrored.
    Mirror,
    /// Repeats the edge texels.
    Clamp,
}

/// A decoded image, linear RGB, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Bitmap {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// `width × height` linear RGB values, row by row from the top.
    pub texels: Vec<Rgb>,
}

impl Bitmap {
    /// The texel at column `x`, row `y` (both already inside the image).
    #[inline]
    pub fn texel(&self, x: u32, y: u32) -> Rgb {
        self.texels[(y * self.width + x) as usize]
    }

    /// The mean of all texels.
    pub fn mean(&self) -> Rgb {
        let sum: glam::DVec3 = self.texels.iter().map(|t| t.as_dvec3()).sum();
        (sum / self.texels.len().max(1) as f64).as_vec3()
    }
}

/// One texture of the scene.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// An image (`bitmap`).
    Bitmap {
        /// The image, shared by every texture that reads the same file.
        image: Arc<Bitmap>,
        /// Between texel centres.
        filter: TexFilter,
        /// Outside [0, 1).
        wrap: TexWrap,
        /// Applied to the surface's `(u, v)` first (`to_uv`).
        to_uv: Affine2,
    },
    /// Two colours in squares of half a unit of `(u, v)` (`checkerboard`).
    Checkerboard {
        /// Where the two halves of `u` and `v` agree.
        color0: Rgb,
        /// Where they differ.
        color1: Rgb,
        /// Applied to the surface's `(u, v)` first.
        to_uv: Affine2,
    },
}

/// Folds texel index `i` into `0..n` by `wrap`.
#[inline]
fn wrap_index(i: i64, n: u32, wrap: TexWrap) -> u32 {
    let n = n as i64;
    let r = match wrap {
        TexWrap::Repeat => i.rem_euclid(n),
        TexWrap::Clamp => i.clamp(0, n - 1),
        TexWrap::Mirror => {
            let m = i.rem_euclid(2 * n);
            if m < n { m } else { 2 * n - 1 - m }
        }
    };
    r as u32
}

impl Texture {
    /// The colour at surface coordinates `uv`.
    pub fn eval(&self, uv: Vec2) -> Rgb {
        match self {
            Self::Checkerboard {
                color0,
                color1,
                to_uv,
            } => {
                let p = to_uv.transform_point2(uv);
                let f = p - p.floor();
                if (f.x > 0.5) == (f.y > 0.5) {
                    *color0
                } else {
                    *color1
                }
            }
            Self::Bitmap {
                image,
                filter,
                wrap,
                to_uv,
            } => {
                let p = to_uv.transform_point2(uv);
                if !p.is_finite() {
                    return Rgb::ZERO;
                }
                let (w, h) = (image.width, image.height);
                // Texel space: texel (i, j) is centred on (i + ½, j + ½).
                let x = p.x as f64 * w as f64;
                let y = p.y as f64 * h as f64;
                match filter {
                    TexFilter::Nearest => {
                        let i = wrap_index(x.floor() as i64, w, *wrap);
                        let j = wrap_index(y.floor() as i64, h, *wrap);
                        image.texel(i, j)
                    }
                    TexFilter::Bilinear => {
                        let (x, y) = (x - 0.5, y - 0.5);
                        let (x0, y0) = (x.floor(), y.floor());
                        let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
                        let (x0, y0) = (x0 as i64, y0 as i64);
                        let [i0, i1] = [x0, x0 + 1].map(|i| wrap_index(i, w, *wrap));
                        let [j0, j1] = [y0, y0 + 1].map(|j| wrap_index(j, h, *wrap));
                        let top = image.texel(i0, j0) * (1.0 - fx) + image.texel(i1, j0) * fx;
                        let bottom = image.texel(i0, j1) * (1.0 - fx) + image.texel(i1, j1) * fx;
                        top * (1.0 - fy) + bottom * fy
                    }
                }
            }
        }
    }

    /// The texture's mean colour over its unit square (what a BSDF's lobe choice uses, as
    /// Mitsuba's `mean()` does).
    pub fn mean(&self) -> Rgb {
        match self {
            Self::Checkerboard { color0, color1, .. } => (*color0 + *color1) * 0.5,
            Self::Bitmap { image, .. } => image.mean(),
        }
    }

    /// The largest luminance the texture takes anywhere: bounds what a textured light emits.
    pub fn max_luminance(&self) -> f32 {
        match self {
            Self::Checkerboard { color0, color1, .. } => luminance(*color0).max(luminance(*color1)),
            Self::Bitmap { image, .. } => image
                .texels
                .iter()
                .map(|t| luminance(*t))
                .fold(0.0, f32::max),
        }
    }
}

/// A colour property that may be textured: a constant, or a texture of
/// [`crate::scene::Scene::textures`] by index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Colour {
    /// The same everywhere.
    Constant(Rgb),
    /// Texture `i` of the scene.
    Texture(u32),
}

impl Colour {
    /// The value at `uv`, looking textures up in `textures`.
    #[inline]
    pub fn at(&self, uv: Vec2, textures: &[Texture]) -> Rgb {
        match *self {
            Self::Constant(c) => c,
            Self::Texture(i) => textures[i as usize].eval(uv),
        }
    }

    /// The mean value (a constant's own).
    pub fn mean(&self, textures: &[Texture]) -> Rgb {
        match *self {
            Self::Constant(c) => c,
            Self::Texture(i) => textures[i as usize].mean(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image() -> Arc<Bitmap> {
        // 2 × 2: red, green / blue, white.
        Arc::new(Bitmap {
            width: 2,
            height: 2,
            texels: vec![Rgb::X, Rgb::Y, Rgb::Z, Rgb::ONE],
        })
    }

    fn bitmap(filter: TexFilter, wrap: TexWrap) -> Texture {
        Texture::Bitmap {
            image: image(),
            filter,
            wrap,
            to_uv: Affine2::IDENTITY,
        }
    }

    #[test]
    fn texel_centres_give_the_texel_and_row_zero_is_at_v_zero() {
        let t = bitmap(TexFilter::Bilinear, TexWrap::Repeat);
        assert_eq!(t.eval(Vec2::new(0.25, 0.25)), Rgb::X);
        assert_eq!(t.eval(Vec2::new(0.75, 0.25)), Rgb::Y);
        assert_eq!(t.eval(Vec2::new(0.25, 0.75)), Rgb::Z);
        let n = bitmap(TexFilter::Nearest, TexWrap::Repeat);
        assert_eq!(n.eval(Vec2::new(0.99, 0.99)), Rgb::ONE);
    }

    #[test]
    fn bilinear_blends_between_centres_and_wraps_by_mode() {
        let t = bitmap(TexFilter::Bilinear, TexWrap::Repeat);
        let mid = t.eval(Vec2::new(0.5, 0.25));
        assert!((mid - Rgb::new(0.5, 0.5, 0.0)).abs().max_element() < 1e-6);
        // At u = 0 the repeat wraps to the last column: half red, half green.
        let edge = t.eval(Vec2::new(0.0, 0.25));
        assert!((edge - Rgb::new(0.5, 0.5, 0.0)).abs().max_element() < 1e-6);
        let c = bitmap(TexFilter::Bilinear, TexWrap::Clamp);
        assert_eq!(c.eval(Vec2::new(0.0, 0.25)), Rgb::X);
        assert_eq!(c.eval(Vec2::new(-3.0, 0.25)), Rgb::X);
        let m = bitmap(TexFilter::Nearest, TexWrap::Mirror);
        assert_eq!(m.eval(Vec2::new(1.25, 0.25)), Rgb::Y);
        assert_eq!(m.eval(Vec2::new(1.75, 0.25)), Rgb::X);
    }

    #[test]
    fn checkerboard_alternates_at_half_units_after_to_uv() {
        let t = Texture::Checkerboard {
            color0: Rgb::splat(0.4),
            color1: Rgb::splat(0.2),
            to_uv: Affine2::from_scale(Vec2::splat(2.0)),
        };
        assert_eq!(t.eval(Vec2::new(0.1, 0.1)), Rgb::splat(0.4));
        assert_eq!(t.eval(Vec2::new(0.3, 0.1)), Rgb::splat(0.2));
        assert_eq!(t.eval(Vec2::new(0.3, 0.3)), Rgb::splat(0.4));
        assert!((t.mean() - Rgb::splat(0.3)).abs().max_element() < 1e-6);
    }
}
