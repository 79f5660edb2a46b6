//! Driving the app in egui_kittest: waiting for its renders and clicking, shared by the UI
//! tests and the example that makes the book's inspector figures.

use eframe::egui_wgpu;
use egui_kittest::Harness;
use egui_kittest::wgpu::{WgpuTestRenderer, create_render_state, default_wgpu_setup};
use photon_app::PhotonApp;
use photon_app::view3d::gpu::Gpu3d;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// The app in a 1280 × 800 window rendered with wgpu (the 3D view's pipelines registered),
/// opened on `scene` (`None`: the default scene) and adjusted by `setup` before its first frame.
pub fn harness_with(
    scene: Option<PathBuf>,
    setup: impl FnOnce(&mut PhotonApp),
) -> Harness<'static, PhotonApp> {
    let rs = create_render_state(
        default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    Gpu3d::register(&rs);
    let mut app = PhotonApp::with_options(scene, true, None);
    setup(&mut app);
    Harness::builder()
        .with_size([1280.0, 800.0])
        .renderer(WgpuTestRenderer::from_render_state(rs))
        .build_ui_state(|ui, app: &mut PhotonApp| app.show(ui), app)
}

/// Steps the UI until every render has finished.
pub fn wait(h: &mut Harness<'_, PhotonApp>) {
    h.step();
    // A click's effect (a demo slide, a restart) may only start a render a frame or two
    // later, after the first idle check: run the frames and look again until it stays idle.
    loop {
        step_until(h, 300, "render did not finish", |app| app.is_idle());
        h.run();
        if h.state().is_idle() {
            break;
        }
    }
}

/// Steps the UI every 20 ms until `done` holds for the app, failing with `what` after
/// `seconds`.
pub fn step_until(
    h: &mut Harness<'_, PhotonApp>,
    seconds: u64,
    what: &str,
    done: impl Fn(&PhotonApp) -> bool,
) {
    let t0 = Instant::now();
    while !done(h.state()) {
        assert!(t0.elapsed() < Duration::from_secs(seconds), "{what}");
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
}

pub fn click_at(h: &mut Harness<'_, PhotonApp>, pos: egui::Pos2) {
    h.hover_at(pos);
    h.step();
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
        h.step();
    }
    h.run();
}

/// Clicks image pixel `(px, py)` and returns the inspection it opens.
// Not every user of this module inspects (the figures example does its own clicking).
#[allow(dead_code)]
pub fn inspect_pixel(
    h: &mut Harness<'_, PhotonApp>,
    (px, py): (u32, u32),
) -> photon_core::render::inspect::PixelInspection {
    let rect = h.state().image_rect().expect("the image is shown");
    let zoom = h.state().zoom();
    click_at(
        h,
        rect.min + egui::vec2(px as f32 + 0.5, py as f32 + 0.5) * zoom,
    );
    h.state()
        .inspection()
        .expect("the inspector opened")
        .clone()
}

/// Opens `scenes/corner.demo` in `h` with fewer photons and samples (50 000 photons, 2 spp,
/// so a debug build renders it in seconds) and waits for its first slide's render.
// Only the tests that present the demo use it.
#[allow(dead_code)]
pub fn open_corner_demo(h: &mut Harness<'_, PhotonApp>) {
    let demo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/corner.demo");
    h.state_mut().open_demo(&demo);
    assert!(h.state().error().is_none(), "{:?}", h.state().error());
    let s = h.state_mut().scene_mut().unwrap();
    s.settings.global_photons = 50_000;
    s.spp = 2;
    wait(h);
}
