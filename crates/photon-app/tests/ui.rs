//! The real UI driven through egui_kittest, rendered with wgpu (lavapipe on machines without a
//! GPU, `WGPU_BACKEND=vulkan` pins it for the snapshots): open the default scene, wait for the
//! render, click a pixel, compare before/after, draw kd-tree cells.

use eframe::egui_wgpu;
use egui_kittest::kittest::Queryable;
use egui_kittest::wgpu::{WgpuTestRenderer, create_render_state, default_wgpu_setup};
use egui_kittest::{Harness, SnapshotOptions};
use photon_app::PhotonApp;
use photon_app::view3d::gpu::Gpu3d;
use photon_app::view3d::palette;
use photon_core::estimate::{GatherQuery, Verdict, gather};
use photon_core::kdtree::NearestPhotons;
use photon_core::observe::NoObserver;
use photon_core::photon::{MapKind, PathKind};
use photon_core::render::inspect::inspect_pixel;
use std::time::{Duration, Instant};

const SIZE: [f32; 2] = [1280.0, 800.0];

/// The default scene with fewer photons and samples, so a debug build renders it in seconds.
fn harness() -> Harness<'static, PhotonApp> {
    let rs = create_render_state(
        default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    Gpu3d::register(&rs);
    let mut app = PhotonApp::with_options(None, true, None);
    let scene = app.scene_mut().expect("the default scene loads");
    scene.settings.global_photons = 100_000;
    scene.settings.caustic_photons = 20_000;
    scene.spp = 2;
    Harness::builder()
        .with_size(SIZE)
        .renderer(WgpuTestRenderer::from_render_state(rs))
        .build_ui_state(|ui, app: &mut PhotonApp| app.show(ui), app)
}

/// Steps the UI until every render has finished.
fn wait(h: &mut Harness<'_, PhotonApp>) {
    let t0 = Instant::now();
    h.step();
    while !h.state().is_idle() {
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "render did not finish"
        );
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    h.run();
}

fn click_at(h: &mut Harness<'_, PhotonApp>, pos: egui::Pos2) {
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

/// Masks what changes from run to run (timings) before a snapshot.
fn mask_timings(h: &mut Harness<'_, PhotonApp>) {
    let rects: Vec<egui::Rect> = ["passes,", ", kd-trees"]
        .iter()
        .flat_map(|t| {
            h.query_all_by_label_contains(t)
                .map(|n| n.rect())
                .collect::<Vec<_>>()
        })
        .collect();
    for r in rects {
        h.mask(r);
    }
}

fn snapshot(h: &mut Harness<'_, PhotonApp>, name: &str) {
    mask_timings(h);
    // Text and panels match exactly; allow a few hundred pixels for rasteriser differences of
    // points and lines between lavapipe builds.
    h.snapshot_options(name, &SnapshotOptions::new().max_failed_pixels(400));
}

#[test]
fn clicking_a_pixel_shows_the_cores_estimate() {
    let mut h = harness();
    wait(&mut h);
    let (w, hgt) = {
        let (img, _) = h.state().images();
        let img = img.expect("an image after the render");
        (img.width, img.height)
    };
    // The back wall, left of the light's reflection.
    let (px, py) = (100u32, 90u32);
    let rect = h.state().image_rect().expect("the image is shown");
    let zoom = h.state().zoom();
    click_at(
        &mut h,
        rect.min + egui::vec2(px as f32 + 0.5, py as f32 + 0.5) * zoom,
    );
    let shown = h
        .state()
        .inspection()
        .expect("the inspector opened")
        .clone();
    assert_eq!(shown.pixel, (px, py));
    // The core's own answer for that pixel, computed here independently of the UI.
    let (world, maps) = h.state().prepared().expect("photon maps");
    let core = inspect_pixel(world, maps, w, hgt, px, py);
    let hit = core.hits.last().expect("a hit");
    assert_eq!((hit.shape.as_str(), hit.event), ("back", "shade"));
    let global = core
        .estimates
        .iter()
        .find(|e| e.map == MapKind::Global)
        .expect("an indirect estimate");
    // And the k nearest straight from the kd-tree search, as the eye pass gathers them.
    let s = &world.scene.settings;
    let q = GatherQuery {
        p: hit.point,
        n: glam::Vec3::Z,
        wo: glam::Vec3::Z,
        k: s.lookup_size,
        max_d2: s.global_lookup_radius * s.global_lookup_radius,
        kind: Some(PathKind::Indirect),
        normal_cos: s.normal_exclusion,
        filter: s.filter,
    };
    let mut scratch = NearestPhotons::new(q.k);
    gather(maps.global.as_ref().unwrap(), &q, &NoObserver, &mut scratch);
    assert_eq!(global.found, scratch.len());
    assert_eq!(global.found, s.lookup_size);
    // The inspector shows exactly these numbers.
    let sph = &global.sphere;
    let accepted = sph.count(Verdict::Used) + sph.count(Verdict::WrongSide);
    assert_eq!(accepted, global.found);
    h.get_by_label(&format!(
        "k found {} within radius {:.4}",
        global.found, global.radius
    ));
    h.get_by_label(&format!(
        "visited {}, candidates {}, rejected by the corner fix {}",
        global.visited, global.candidates, global.rejected_normal
    ));
    h.get_by_label(&format!(
        "accepted {} (used {}, wrong side {})",
        accepted,
        sph.count(Verdict::Used),
        sph.count(Verdict::WrongSide)
    ));
    h.get_by_label(&format!(
        "outside the radius (to {:.4}): {}",
        sph.extent,
        sph.count(Verdict::OutsideRadius)
    ));
    // The 3D view's legend counts the same sphere.
    h.get_by_label(&format!("used {}", sph.count(Verdict::Used)));
    snapshot(&mut h, "inspector");
}

#[test]
fn the_corner_fix_before_and_after_differ_and_reuse_the_photons() {
    let mut h = harness();
    wait(&mut h);
    h.get_by_label("before/after: corner fix").click();
    wait(&mut h);
    let (a, b) = h.state().images();
    let (a, b) = (a.unwrap(), b.expect("the compared image"));
    let max_diff = a
        .data
        .iter()
        .zip(&b.data)
        .map(|(x, y)| (*x - *y).abs().max_element())
        .fold(0.0f32, f32::max);
    assert!(max_diff > 1e-3, "before and after are the same image");
    snapshot(&mut h, "before_after");
    // Flipping the fix itself re-estimates over the same photon maps.
    let maps_before = h.state().prepared().unwrap().1.clone();
    h.get_by_label("corner fix (normal exclusion)").click();
    wait(&mut h);
    assert!(h.state().reused_maps());
    assert!(std::sync::Arc::ptr_eq(
        &maps_before,
        h.state().prepared().unwrap().1
    ));
    h.get_by_label("photon maps reused: only the estimate changed");
}

fn count_color(img: &image::RgbaImage, c: [u8; 4]) -> usize {
    img.pixels()
        .filter(|p| (0..3).all(|i| p.0[i].abs_diff(c[i]) <= 2))
        .count()
}

#[test]
fn kd_depth_three_draws_three_levels_of_cells() {
    let mut h = harness();
    wait(&mut h);
    // Photons off, so only the cells carry the level colours.
    h.get_by_label("photons").click();
    h.run();
    let before = h.render().expect("a rendered frame");
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "kd depth")
        .set_value_accesskit(3.0);
    h.run();
    assert_eq!(h.state().view3d().kd_depth, 3);
    assert_eq!(h.state().view3d().kd_planes_per_level, vec![1, 2, 4]);
    h.get_by_label("kd-tree cells: 3 levels (1 + 2 + 4 split planes)");
    let after = h.render().expect("a rendered frame");
    for level in 0..3 {
        let c = palette::level(level);
        assert_eq!(count_color(&before, c), 0, "level {level} colour before");
        assert!(count_color(&after, c) > 20, "level {level} not drawn");
    }
    assert_eq!(count_color(&after, palette::level(3)), 0, "a fourth level");
    snapshot(&mut h, "kd_depth_3");
}

#[test]
fn a_bad_scene_shows_its_location_and_the_app_keeps_working() {
    let dir = std::env::temp_dir().join("photon-ui-test");
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.xml");
    std::fs::write(
        &bad,
        "<scene version=\"3.0.0\">\n  <shape type=\"sphere\">\n    <float name=\"radius\" value=\"-1\"/>\n  </shape>\n</scene>\n",
    )
    .unwrap();
    let mut h = harness();
    wait(&mut h);
    let path = bad.display().to_string();
    // The first text field is the scene path.
    let field = h
        .query_all_by_role(egui::accesskit::Role::TextInput)
        .next()
        .expect("the scene path field");
    field.focus();
    field.type_text(&path);
    h.get_by_label("Open").click();
    h.run();
    let err = h.state().error().expect("an error is shown").to_string();
    assert!(err.contains(&format!("{path}:2:3")), "{err}");
    assert!(err.contains("radius must be > 0"), "{err}");
    h.get_by_label_contains(&format!("{path}:2:3"));
    // The default scene is still loaded and renders.
    assert_eq!(h.state().scene_path(), None);
    h.get_by_label("Render").click();
    wait(&mut h);
    assert!(h.state().images().0.is_some());
}
