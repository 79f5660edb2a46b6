//! Images as egui textures: tone-mapped renders and error heat maps.

use crate::view3d::srgb_byte as srgb;
use photon_core::image::Image;

/// Uploads `img`, tone mapped, as texture `name` (nearest filtering: pixels stay pixels).
pub(super) fn texture(
    ctx: &egui::Context,
    name: &str,
    img: &Image,
    exposure: f32,
) -> egui::TextureHandle {
    ctx.load_texture(
        name,
        to_color_image(img, exposure),
        egui::TextureOptions::NEAREST,
    )
}

/// Tone maps a linear image to an egui texture: exposure in stops, clamp, sRGB.
pub(super) fn to_color_image(img: &Image, exposure: f32) -> egui::ColorImage {
    let scale = 2f32.powf(exposure);
    let pixels = img
        .data
        .iter()
        .map(|c| egui::Color32::from_rgb(srgb(c.x * scale), srgb(c.y * scale), srgb(c.z * scale)))
        .collect();
    egui::ColorImage::new([img.width as usize, img.height as usize], pixels)
}

/// Per-pixel relative squared error against `reference` (the measure of `photon compare`:
/// `(x − r)² / (r² + 0.01)`, averaged over channels), on a log scale from 10⁻⁴ (black) through
/// red and yellow to 1 and above (white).
pub fn heat_map(img: &Image, reference: &Image) -> egui::ColorImage {
    let pixels = img
        .data
        .iter()
        .zip(&reference.data)
        .map(|(x, r)| {
            let [cr, cg, cb] = photon_core::image::heat_color(photon_core::image::rel_se(*x, *r));
            egui::Color32::from_rgb((cr * 255.0) as u8, (cg * 255.0) as u8, (cb * 255.0) as u8)
        })
        .collect();
    egui::ColorImage::new([img.width as usize, img.height as usize], pixels)
}
