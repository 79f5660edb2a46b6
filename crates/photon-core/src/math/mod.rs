//! Math the passes share: colours, orthonormal frames, random streams, low-discrepancy
//! sequences and sampling warps.
//!
//! Every warp comes as a pair, `sample_x` and `x_pdf`, as in Nori, so a test can check that the
//! density integrates to one and matches the histogram of the samples.

mod frame;
mod rng;
mod sampling;
pub mod sequence;

pub use frame::Frame;
pub use rng::Rng;
pub(crate) use rng::hash;
pub use sampling::*;

/// Linear RGB radiance, power or reflectance.
pub type Rgb = glam::Vec3;

/// Luminance of a linear sRGB colour (Rec. 709 weights).
pub fn luminance(c: Rgb) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// Whether every channel is finite.
pub fn is_finite(c: Rgb) -> bool {
    c.is_finite()
}
