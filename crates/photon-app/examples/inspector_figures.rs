//! The book's pixel-inspector figures, rendered by the real app (egui_kittest with wgpu,
//! lavapipe without a GPU): the whole window on the default scene with a pixel inspected
//! (`debugger-overview.png`, also the README's `assets/app-debugger.png`), the corner scene's
//! gather sphere at a pixel by the wall (`debugger-corner-sphere.png`) and a pixel seen through
//! the haze of the smoke-filled box (`debugger-media-inspector.png`).
//!
//! `cargo run -p photon-app --example inspector_figures` writes them into book/src/figures/.

use photon_app::PhotonApp;
use std::path::{Path, PathBuf};

#[path = "../tests/common/mod.rs"]
mod common;
use common::{click_at, wait};

/// Renders `scene` (changed by `setup`), clicks pixel `pixel`, focuses the 3D view on its gather
/// sphere if `focus`, and writes the window to `out`.
fn figure(
    scene: &Path,
    setup: impl FnOnce(&mut PhotonApp),
    pixel: (u32, u32),
    focus: bool,
    out: &Path,
) {
    let mut h = common::harness_with(Some(scene.to_path_buf()), setup);
    wait(&mut h);
    let rect = h.state().image_rect().expect("the image is shown");
    let zoom = h.state().zoom();
    click_at(
        &mut h,
        rect.min + egui::vec2(pixel.0 as f32 + 0.5, pixel.1 as f32 + 0.5) * zoom,
    );
    wait(&mut h);
    if focus {
        h.state_mut().view3d_mut().focus_sphere();
        h.run();
    }
    let img = h.render().expect("the window renders");
    img.save(out).expect("the figure is written");
    // Kept small enough to commit: quantise with `convert FILE +dither -colors 200 PNG8:FILE`.
    eprintln!("{}", out.display());
}

fn main() {
    // The repository, as a plain path (the scene field shows it).
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the repository");
    let figures = root.join("book/src/figures");
    figure(
        &root.join("scenes/cornell-glass.xml"),
        |app| {
            let s = app.scene_mut().expect("the default scene loads");
            s.settings.global_photons = 200_000;
            s.settings.caustic_photons = 50_000;
            s.spp = 16;
        },
        (100, 90),
        false,
        &figures.join("debugger-overview.png"),
    );
    figure(
        &root.join("scenes/corner.xml"),
        |app| {
            let s = app.scene_mut().expect("the corner scene loads");
            s.settings.global_photons = 200_000;
            s.settings.lookup_size = 200;
            s.settings.global_lookup_radius = 0.4;
            s.spp = 16;
            app.view3d_mut().photons_shown = 100_000;
        },
        (124, 75),
        true,
        &figures.join("debugger-corner-sphere.png"),
    );
    figure(
        &root.join("scenes/smoke-cornell.xml"),
        |app| {
            let s = app.scene_mut().expect("smoke-cornell loads");
            s.settings.global_photons = 200_000;
            s.spp = 4;
            (s.film.width, s.film.height) = (128, 128);
        },
        (40, 48),
        false,
        &figures.join("debugger-media-inspector.png"),
    );
}
