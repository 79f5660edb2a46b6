//! A real scene in the app: one that uses what Mitsuba files use (a PLY mesh, a bitmap texture,
//! an environment map) opens when dropped on the window, renders, and the pixel inspector says
//! which texel the clicked surface point shows.

use egui_kittest::kittest::Queryable;
use std::path::PathBuf;

mod common;
use common::{harness_with, inspect_pixel, wait};

/// The sRGB-encoded byte `b` as a linear value.
fn linear(b: u8) -> f32 {
    let c = b as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The floor's texture at `uv`, worked out from the PNG itself: tiled three times (its
/// `to_uv`), texel (i, j) centred on ((i + ½)/16, (j + ½)/16), bilinear, repeating.
fn floor_texel(png: &image::RgbImage, uv: glam::Vec2) -> glam::Vec3 {
    let (w, h) = (png.width() as i64, png.height() as i64);
    let (x, y) = (uv.x * 3.0 * w as f32 - 0.5, uv.y * 3.0 * h as f32 - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let at = |i: i64, j: i64| {
        let p = png
            .get_pixel(i.rem_euclid(w) as u32, j.rem_euclid(h) as u32)
            .0;
        glam::Vec3::new(linear(p[0]), linear(p[1]), linear(p[2]))
    };
    let (i, j) = (x0 as i64, y0 as i64);
    let top = at(i, j) * (1.0 - fx) + at(i + 1, j) * fx;
    let bottom = at(i, j + 1) * (1.0 - fx) + at(i + 1, j + 1) * fx;
    top * (1.0 - fy) + bottom * fy
}

/// A file dropped on the window, as a windowing backend hands it to egui.
#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &std::path::Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn a_dropped_real_scene_renders_and_the_inspector_shows_the_texel() {
    let mut h = harness_with(None, |app| {
        let scene = app.scene_mut().expect("the default scene loads");
        scene.settings.global_photons = 20_000;
        scene.settings.caustic_photons = 5_000;
        scene.spp = 1;
    });
    wait(&mut h);
    // Drop the scene file on the window.
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let path = root.join("tests/data/scenes/env-plastic.xml");
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(path.clone())));
    h.step();
    assert_eq!(
        h.state().scene_path(),
        Some(path.as_path()),
        "{:?}",
        h.state().error()
    );
    // Fewer photons and samples than the file asks for, so a debug build renders it quickly.
    let scene = h.state_mut().scene_mut().expect("the dropped scene loaded");
    assert_eq!(
        scene.textures.len(),
        2,
        "the checkerboard and the floor's bitmap"
    );
    assert!(
        scene
            .lights
            .iter()
            .any(|l| matches!(l, photon_core::scene::Light::Environment { .. }))
    );
    scene.settings.global_photons = 30_000;
    scene.spp = 1;
    h.get_by_label("Render").click();
    wait(&mut h);
    // A floor pixel near the bottom of the image, between the two objects.
    let (px, py) = (48u32, 86u32);
    let ins = inspect_pixel(&mut h, (px, py));
    let hit = ins.hits.last().expect("the floor");
    assert_eq!(
        (hit.material, hit.event, hit.textured),
        ("diffuse", "shade", true)
    );
    // The floor is the rectangle turned flat and scaled by 3: its uv follows from the point.
    let (x, y) = (hit.point.x / 3.0, -hit.point.z / 3.0);
    let uv = glam::Vec2::new((x + 1.0) / 2.0, (y + 1.0) / 2.0);
    assert!((hit.uv - uv).length() < 1e-4, "{} vs {uv}", hit.uv);
    let png = image::open(root.join("tests/data/scenes/assets/tiles.png"))
        .unwrap()
        .to_rgb8();
    let texel = floor_texel(&png, uv);
    assert!(
        (hit.albedo - texel).abs().max_element() < 1e-3,
        "{} vs {texel}",
        hit.albedo
    );
    h.get_by_label_contains(&format!("texture at uv ({:.3}, {:.3})", hit.uv.x, hit.uv.y));
}
