//! The real UI driven through egui_kittest, rendered with wgpu (lavapipe on machines without a
//! GPU, `WGPU_BACKEND=vulkan` pins it for the snapshots): open the default scene, wait for the
//! render, click a pixel, compare before/after, draw kd-tree cells.

use egui_kittest::kittest::Queryable;
use egui_kittest::{Harness, SnapshotOptions};
use photon_app::PhotonApp;
use photon_app::view3d::palette;
use photon_core::estimate::{GatherQuery, Verdict, gather};
use photon_core::kdtree::NearestPhotons;
use photon_core::observe::NoObserver;
use photon_core::photon::{MapKind, PathKind};

mod common;
use common::{click_at, harness_with, inspect_pixel, open_corner_demo, step_until, wait};

/// The default scene with fewer photons and samples, so a debug build renders it in seconds.
fn harness() -> Harness<'static, PhotonApp> {
    harness_with(None, |app| {
        let scene = app.scene_mut().expect("the default scene loads");
        scene.settings.global_photons = 100_000;
        scene.settings.caustic_photons = 20_000;
        scene.spp = 2;
    })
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
    // Paths in text fields depend on where the repository is checked out.
    let fields: Vec<egui::Rect> = h
        .query_all_by_role(egui::accesskit::Role::TextInput)
        .map(|n| n.rect())
        .collect();
    for r in rects.into_iter().chain(fields) {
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
    let shown = inspect_pixel(&mut h, (px, py));
    assert_eq!(shown.pixel, (px, py));
    // The inspection is the render's own: its value is the displayed image's pixel, exactly.
    let (world, maps) = h.state().prepared().expect("photon maps");
    let image = h.state().images().0.expect("the image").clone();
    assert_eq!(shown.value, image.data[(py * w + px) as usize]);
    let _ = hgt;
    let core = shown;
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
        normal_cos: s.normal_cos(),
        filter: s.filter,
        shape: s.gather,
        boundary: s.boundary_correction,
        adaptive: None,
    };
    let mut scratch = NearestPhotons::new(q.k);
    gather(maps.global.as_ref().unwrap(), &q, &NoObserver, &mut scratch);
    assert_eq!(global.found, scratch.len());
    assert_eq!(global.found, s.lookup_size);
    // The inspector shows exactly these numbers.
    let sph = &global.sphere;
    let accepted =
        sph.count(Verdict::Used) + sph.count(Verdict::WrongSide) + sph.count(Verdict::BehindWall);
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
        "accepted {} (used {}, wrong side {}, behind a wall {})",
        accepted,
        sph.count(Verdict::Used),
        sph.count(Verdict::WrongSide),
        sph.count(Verdict::BehindWall)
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
fn the_inspector_breaks_down_the_light_a_medium_scatters() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/smoke-cornell.xml");
    let mut h = harness_with(Some(path), |app| {
        let scene = app.scene_mut().expect("smoke-cornell loads");
        scene.settings.global_photons = 100_000;
        scene.spp = 1;
        (scene.film.width, scene.film.height) = (128, 128);
    });
    wait(&mut h);
    // Final gathering and SPPM do not follow light through media: the app says so.
    h.get_by_label("this scene has a medium: final gathering and SPPM are not available");
    let rect = h.state().image_rect().expect("the image is shown");
    let zoom = h.state().zoom();
    click_at(&mut h, rect.min + egui::vec2(40.5, 48.5) * zoom);
    let ins = h
        .state()
        .inspection()
        .expect("the inspector opened")
        .clone();
    let image = h.state().images().0.expect("the image").clone();
    let (px, py) = ins.pixel;
    assert_eq!(ins.value, image.data[(py * image.width + px) as usize]);
    let core = ins.clone();
    assert_eq!(core.media.len(), 1, "one stretch of haze: {:?}", core.hits);
    let seg = &core.media[0];
    assert!(seg.single().x > 0.0 && seg.multiple().x > 0.0);
    let c = |v: glam::Vec3| format!("{:.4} {:.4} {:.4}", v.x, v.y, v.z);
    h.get_by_label(&format!(
        "  single scattering (shadow rays)  {}",
        c(seg.single())
    ));
    h.get_by_label(&format!(
        "  multiple scattering (volume map) {}",
        c(seg.multiple())
    ));
    h.get_by_label(&format!(
        "  reaching the camera              {}",
        c(seg.at_camera())
    ));
    h.get_by_label_contains(&format!("medium haze: {:.3} to haze_boundary", seg.length));
    snapshot(&mut h, "inspector-media");
}

/// Waits until the app's render threads have all ended (cancelled ones at their next pass).
fn wait_for_threads(h: &mut Harness<'_, PhotonApp>) {
    step_until(h, 60, "render threads still running", |app| {
        app.render_threads_alive() == 0
    });
}

#[test]
fn a_failing_render_is_reported_and_the_app_stays_usable() {
    let mut h = harness();
    wait(&mut h);
    // A render whose worker panics, as a bug would: caught, reported, nothing left running.
    h.state_mut().inject_render_failure();
    h.get_by_label("Render").click();
    wait(&mut h);
    let why = h
        .state()
        .render_failure()
        .expect("the failure is reported")
        .to_string();
    assert!(why.contains("injected failure"), "{why}");
    h.get_by_label_contains("render failed: the render stopped with an internal error");
    wait_for_threads(&mut h);
    snapshot(&mut h, "render-failed");
    // Still usable: the next render works.
    h.get_by_label("Render").click();
    wait(&mut h);
    assert!(h.state().render_failure().is_none());
    assert!(h.state().images().0.is_some());
    // Cancelled mid-render (a long one): the job ends and its thread with it.
    h.state_mut().scene_mut().unwrap().spp = 4096;
    h.get_by_label("Render").click();
    // One frame takes the click and starts the job; the next shows its Cancel button.
    h.step();
    h.step();
    h.get_by_label("Cancel").click();
    wait(&mut h);
    wait_for_threads(&mut h);
    assert!(h.state().render_threads_alive() == 0);
    // A new scene opened while a render runs: the old job is dropped, the new one renders.
    h.get_by_label("Render").click();
    h.step();
    h.step();
    assert!(h.state().render_threads_alive() >= 1);
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-box.xml");
    let field = h
        .query_all_by_role(egui::accesskit::Role::TextInput)
        .next()
        .expect("the scene path field");
    field.focus();
    field.type_text(&path.display().to_string());
    h.get_by_label("Open").click();
    wait(&mut h);
    wait_for_threads(&mut h);
    assert_eq!(h.state().scene_path(), Some(path.as_path()));
    assert!(h.state().render_failure().is_none());
    let (img, _) = h.state().images();
    assert!(img.expect("the new scene's image").mean() > 0.0);
}

/// The largest per-channel difference between the image and the one it is compared with.
fn compared_max_diff(h: &Harness<'_, PhotonApp>) -> f32 {
    let (a, b) = h.state().images();
    let (a, b) = (a.unwrap(), b.expect("the compared image"));
    a.data
        .iter()
        .zip(&b.data)
        .map(|(x, y)| (*x - *y).abs().max_element())
        .fold(0.0f32, f32::max)
}

#[test]
fn the_corner_fix_before_and_after_differ_and_reuse_the_photons() {
    let mut h = harness();
    wait(&mut h);
    h.get_by_label("before/after: corner fix").click();
    wait(&mut h);
    let max_diff = compared_max_diff(&h);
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

#[test]
fn one_click_compares_final_gathering_before_and_after() {
    let mut h = harness();
    wait(&mut h);
    // The menu opens on final gathering; choosing the radio compares without/with it.
    h.get_by_label("before/after:").click();
    wait(&mut h);
    let max_diff = compared_max_diff(&h);
    assert!(
        max_diff > 1e-3,
        "with and without final gathering are the same image"
    );
    h.get_by_label("final gathering  |  no final gathering");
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
    // At the radius's value.
    assert!(err.contains(&format!("{path}:3:26")), "{err}");
    assert!(err.contains("radius must be > 0"), "{err}");
    h.get_by_label_contains(&format!("{path}:3:26"));
    // The default scene is still loaded and renders.
    assert_eq!(h.state().scene_path(), None);
    h.get_by_label("Render").click();
    wait(&mut h);
    assert!(h.state().images().0.is_some());
}

// ---- The stepper -------------------------------------------------------------------------

use photon_app::stepper::record::{PathEvent, record_path};
use photon_app::stepper::{Phase, Shown};

fn open_stepper(h: &mut Harness<'_, PhotonApp>) {
    h.get_by_label("Step through…").click();
    h.run();
    assert!(!h.state().stepper().is_empty(), "nothing recorded");
}

fn current(h: &Harness<'_, PhotonApp>) -> (Phase, Shown, String) {
    let s = h.state().stepper().current().expect("a step").clone();
    (s.phase, s.shown, s.text)
}

fn fmt3(v: glam::Vec3) -> String {
    format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z)
}

#[test]
fn stepping_three_photons_follows_the_cores_paths() {
    let mut h = harness();
    wait(&mut h);
    open_stepper(&mut h);
    // The core's own record of the first three paths, made here independently of the app.
    let world = h.state().prepared().unwrap().0.clone();
    let paths: Vec<Vec<PathEvent>> = (0..3)
        .map(|p| record_path(&world, MapKind::Global, p))
        .collect();
    let total: usize = paths.iter().map(Vec::len).sum();
    let mut seen = 0;
    loop {
        let (phase, shown, text) = current(&h);
        if !matches!(phase, Phase::Emit | Phase::Trace | Phase::Store) {
            break;
        }
        let Shown::Path { path, event } = shown else {
            panic!("a path step shows {shown:?}")
        };
        let expected = &paths[path][event];
        match expected {
            PathEvent::Emit { origin, .. } => {
                assert_eq!(phase, Phase::Emit);
                assert!(text.contains(&fmt3(*origin)), "{text}");
            }
            PathEvent::Bounce { point, event } => {
                assert_eq!(phase, Phase::Trace);
                let word = match event {
                    photon_core::observe::BounceEvent::Diffuse => "diffusely",
                    photon_core::observe::BounceEvent::Reflect => "reflected",
                    photon_core::observe::BounceEvent::Refract => "refracted",
                    photon_core::observe::BounceEvent::Absorb => "absorbed",
                    photon_core::observe::BounceEvent::Escape => "leaves the scene",
                    _ => "",
                };
                assert!(text.contains(word), "{event:?}: {text}");
                if *event != photon_core::observe::BounceEvent::Escape {
                    assert!(text.contains(&fmt3(*point)), "{text}");
                }
            }
            PathEvent::Decide { .. } => {
                assert_eq!(phase, Phase::Trace);
                assert!(text.contains("u = "), "{text}");
            }
            PathEvent::Store { photon, .. } => {
                assert_eq!(phase, Phase::Store);
                assert!(text.contains(&fmt3(photon.pos())), "{text}");
            }
        }
        seen += 1;
        h.get_by_label("step >").click();
        h.run();
    }
    assert_eq!(seen, total, "every event of the three paths was a step");
}

#[test]
fn stepping_the_build_three_levels_draws_the_trees_cells() {
    let mut h = harness();
    wait(&mut h);
    open_stepper(&mut h);
    h.get_by_label("balance").click();
    h.run();
    for _ in 0..7 {
        h.get_by_label("step >").click();
        h.run();
    }
    let drawn = h.state().stepper().drawn_cells();
    let maps = h.state().prepared().unwrap().1.clone();
    let tree = &maps
        .global
        .as_ref()
        .unwrap()
        .part(PathKind::Indirect)
        .unwrap()
        .tree;
    let expected: Vec<_> = tree
        .cells(2)
        .into_iter()
        .filter(|c| c.split.is_some())
        .collect();
    assert_eq!(expected.len(), 7);
    assert_eq!(drawn, expected);
    snapshot(&mut h, "stepper_balance");
}

#[test]
fn stepping_a_search_to_the_end_finds_the_brute_force_k_nearest() {
    let mut h = harness();
    wait(&mut h);
    let rect = h.state().image_rect().unwrap();
    let zoom = h.state().zoom();
    click_at(&mut h, rect.min + egui::vec2(100.5, 90.5) * zoom);
    open_stepper(&mut h);
    h.get_by_label("locate").click();
    h.run();
    h.get_by_label("end of phase >|").click();
    h.run();
    let (phase, _, text) = current(&h);
    assert_eq!(phase, Phase::Locate);
    assert!(text.starts_with("Done:"), "{text}");
    let (found, _) = h.state().stepper().candidates();
    // Brute force over every indirect photon, with the same question.
    let q = h
        .state()
        .stepper()
        .timeline
        .as_ref()
        .unwrap()
        .recording
        .pixel
        .as_ref()
        .unwrap()
        .query;
    let maps = h.state().prepared().unwrap().1.clone();
    let map = maps.global.as_ref().unwrap();
    let part = map.part(PathKind::Indirect).unwrap();
    let mut all: Vec<(usize, f32)> = (0..part.tree.len())
        .map(|i| (i, part.tree.photon(i)))
        .filter(|(_, ph)| q.admit(ph).is_ok())
        .map(|(i, ph)| (i + part.offset as usize, ph.pos().distance_squared(q.p)))
        .filter(|(_, d2)| *d2 < q.max_d2)
        .collect();
    all.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    all.truncate(q.k);
    let ids = |v: &[(usize, f32)]| {
        let mut v: Vec<usize> = v.iter().map(|x| x.0).collect();
        v.sort_unstable();
        v
    };
    assert_eq!(found.len(), q.k);
    assert_eq!(ids(&found), ids(&all));
    snapshot(&mut h, "stepper_locate");
    // Every step can be shown (the harness fails on a glyph the fonts lack).
    let n = h.state().stepper().len();
    for i in 0..n {
        h.state_mut().stepper_mut().go(i);
        h.step();
    }
    // The last step is the pixel, assembled from its components.
    let (phase, _, text) = current(&h);
    assert_eq!(phase, Phase::Shade);
    assert!(text.starts_with("The pixel:"), "{text}");
}

#[test]
fn the_corner_demo_walks_from_the_artefact_to_the_fix() {
    let mut h = harness();
    open_corner_demo(&mut h);
    assert_eq!(h.state_mut().demo_slide(), Some((0, 8)));
    let fix = |h: &mut Harness<'_, PhotonApp>| {
        h.state_mut().scene_mut().unwrap().settings.normal_exclusion
    };
    assert!(!fix(&mut h), "the first slide shows the artefact");
    h.get_by_label("The corner problem");
    h.get_by_label("next >").click();
    wait(&mut h);
    let ins = h
        .state()
        .inspection()
        .expect("slide 2 selects a pixel")
        .clone();
    assert_eq!(ins.pixel, (124, 75));
    let global = ins
        .estimates
        .iter()
        .find(|e| e.map == MapKind::Global)
        .unwrap();
    assert_eq!(
        global.sphere.count(Verdict::NormalDisagrees),
        0,
        "no fix yet"
    );
    for _ in 0..2 {
        h.get_by_label("next >").click();
        wait(&mut h);
    }
    assert_eq!(h.state_mut().demo_slide(), Some((3, 8)));
    assert!(fix(&mut h));
    let ins = h.state().inspection().unwrap().clone();
    let global = ins
        .estimates
        .iter()
        .find(|e| e.map == MapKind::Global)
        .unwrap();
    assert!(
        global.sphere.count(Verdict::NormalDisagrees) > 0,
        "with the fix, the other wall's photons are rejected"
    );
    h.get_by_label("next >").click();
    wait(&mut h);
    assert_eq!(h.state().compare(), photon_app::Compare::CornerFix);
    let (a, b) = h.state().images();
    assert_ne!(a.unwrap().data, b.unwrap().data);
    snapshot(&mut h, "demo_before_after");
    // The last slides compare the boundary correction, the full corner fix at k = 800, then
    // final gathering, one click each.
    h.get_by_label("next >").click();
    wait(&mut h);
    assert_eq!(
        h.state().compare(),
        photon_app::Compare::Remedy(photon_app::Remedy::Boundary)
    );
    h.get_by_label("next >").click();
    wait(&mut h);
    assert_eq!(
        h.state().compare(),
        photon_app::Compare::Remedy(photon_app::Remedy::FullCornerFix)
    );
    assert_eq!(h.state_mut().scene_mut().unwrap().settings.lookup_size, 800);
    h.get_by_label("next >").click();
    wait(&mut h);
    assert_eq!(
        h.state().compare(),
        photon_app::Compare::Remedy(photon_app::Remedy::FinalGather)
    );
    let (a, b) = h.state().images();
    assert_ne!(a.unwrap().data, b.unwrap().data);
    h.get_by_label("end demo").click();
    h.run();
    assert_eq!(h.state_mut().demo_slide(), None);
}

#[test]
fn the_charts_count_the_maps_and_every_estimate() {
    let mut h = harness();
    wait(&mut h);
    h.get_by_label("Charts…").click();
    h.run();
    step_until(&mut h, 120, "no radius histogram", |app| {
        app.charts().radius().is_some()
    });
    h.run();
    // Every pixel's global estimate at its first diffuse hit is one count; glass and mirror
    // paths add more, pixels that see no surface none.
    let [global, caustic] = h.state().charts().radius().unwrap().clone();
    let n: u64 = global.count.iter().sum();
    assert!(n > 40_000, "{n} global estimates for a 256 × 256 image");
    assert!(caustic.count.iter().sum::<u64>() > 0);
    // A sweep CSV: loaded, or its error located.
    let dir = std::env::temp_dir().join("photon-ui-test");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("sweep.csv");
    std::fs::write(
        &csv,
        "photons,total_s,rel_mse\n10000,0.4,0.05\n100000,1.2,0.01\n",
    )
    .unwrap();
    h.state_mut().charts_mut().load_sweep(&csv);
    h.run();
    assert_eq!(h.state().charts().sweep().unwrap().error, vec![0.05, 0.01]);
    std::fs::write(&csv, "photons,total_s,rel_mse\n10000,0.4,oops\n").unwrap();
    h.state_mut().charts_mut().load_sweep(&csv);
    h.run();
    h.get_by_label_contains(&format!("{}:2:", csv.display()));
}

/// The parameter panel's sampler menu re-traces the photons with the chosen sampler, and the
/// sampler window draws each sampler's first photons on the light side by side, with the
/// low-discrepancy ones measurably more even.
#[test]
fn the_sampler_menu_and_the_sampler_patterns_window() {
    let mut h = harness();
    wait(&mut h);
    let before = h
        .state()
        .prepared()
        .unwrap()
        .1
        .global
        .as_ref()
        .unwrap()
        .emitted;
    h.get_by_label("sampler").click();
    h.run();
    h.get_by_label("sobol").click();
    wait(&mut h);
    let (world, maps) = h.state().prepared().unwrap();
    assert_eq!(
        world.scene.settings.sampler,
        photon_core::sampler::SamplerKind::Sobol
    );
    assert!(!h.state().reused_maps(), "a new sampler needs new photons");
    assert_ne!(maps.global.as_ref().unwrap().emitted, before);
    h.get_by_label("Sampler patterns…").click();
    h.run();
    let p = &h.state().samplers().patterns;
    assert_eq!(p.len(), 3);
    let d: Vec<f64> = p.iter().map(|p| p.discrepancy.unwrap()).collect();
    assert!(d[1] < d[0] / 2.0 && d[2] < d[0] / 2.0, "{d:?}");
    assert_eq!(
        h.query_all_by_label_contains("star discrepancy 0.").count(),
        3
    );
    snapshot(&mut h, "sampler_patterns");
}

/// With adaptive photon tracing the stepper steps through the chain's proposals: stepping to
/// the first mutation shows the acceptance draw the core itself drew for it (replayed here
/// with the core's own function and a plain recorder, apart from the app), its visibility
/// and its fate; the 3D view colours the chain's paths by what it decided, and the charts
/// plot its acceptance rate and mutation size.
#[test]
fn stepping_one_mutation_shows_the_cores_acceptance_draw() {
    use photon_app::stepper::draw_text;
    use photon_core::photon::chain::{ChainStep, Proposal, replay_chain};
    use photon_core::scene::PhotonTracing;
    use std::sync::Mutex;
    #[derive(Default)]
    struct Steps(Mutex<Vec<ChainStep>>);
    impl photon_core::observe::Observer for Steps {
        fn chain_step(&self, _: MapKind, s: &ChainStep) {
            self.0.lock().unwrap().push(*s);
        }
    }
    let mut h = harness_with(None, |app| {
        let scene = app.scene_mut().expect("the default scene loads");
        scene.settings.global_photons = 50_000;
        scene.settings.caustic_photons = 10_000;
        scene.settings.photon_tracing = PhotonTracing::Adaptive;
        scene.spp = 1;
    });
    wait(&mut h);
    open_stepper(&mut h);
    // Enough proposals that some uniform one misses what the camera sees and the chain mutates.
    h.state_mut().stepper_mut().paths = 40;
    h.state_mut().stepper_mut().rerecord();
    h.run();
    let (world, maps) = h.state().prepared().unwrap();
    let (world, maps) = (world.clone(), maps.clone());
    let guide = &maps
        .visible
        .as_ref()
        .expect("the pass kept what the camera sees")
        .global;
    let core = Steps::default();
    let pass = maps.global.as_ref().and_then(|m| m.chain.clone());
    replay_chain(
        &world,
        (MapKind::Global, &pass.expect("the pass ran chains")),
        &world.scene.settings,
        guide,
        200,
        &core,
    );
    let core = core.0.into_inner().unwrap();
    let mut checked = false;
    for _ in 0..h.state().stepper().len() {
        let (phase, shown, text) = current(&h);
        if text.starts_with("Adaptive tracing") {
            assert_eq!(phase, Phase::Trace);
            let Shown::Path { path, .. } = shown else {
                panic!("a chain step shows {shown:?}")
            };
            let step = core[path];
            if step.proposal == Proposal::Mutation {
                assert!(text.contains(&draw_text(step.draw)), "{step:?}: {text}");
                let fate = if step.accepted {
                    "accepted"
                } else {
                    "rejected"
                };
                assert!(text.contains(fate), "{step:?}: {text}");
                assert!(text.contains(&format!("d = {:.4}", step.size)), "{text}");
                checked = true;
                break;
            }
        }
        h.get_by_label("step >").click();
        h.run();
    }
    assert!(checked, "no mutation among the recorded proposals");
    // The 3D view draws the chain's first proposals in the colours of what it decided.
    h.get_by_label("photons").click();
    h.state_mut().view3d_mut().paths_shown = 40;
    h.run();
    assert!(h.state().view3d().paths_are_chain);
    let img = h.render().expect("a rendered frame");
    let _ = img.save(std::env::temp_dir().join("photon-chain-paths.png"));
    for (colour, seen) in [
        (
            palette::EXCHANGED,
            core[..40]
                .iter()
                .any(|s| s.accepted && s.proposal == Proposal::Uniform),
        ),
        (
            palette::MUTATED,
            core[..40].iter().any(|s| {
                s.accepted && matches!(s.proposal, Proposal::Mutation | Proposal::Tail { .. })
            }),
        ),
        (palette::REJECTED, core[..40].iter().any(|s| !s.accepted)),
    ] {
        assert_eq!(count_color(&img, colour) > 0, seen, "{colour:?}");
    }
    // The chain's acceptance rate and mutation size, per round, for the charts.
    let chain = photon_app::charts::chain_rounds(&maps);
    assert_eq!(
        chain.len(),
        2,
        "the global and the caustic map were traced by chains"
    );
    let rounds = &chain[0].1;
    assert!(
        !rounds.is_empty()
            && rounds
                .iter()
                .all(|(a, d)| (0.0..=1.0).contains(a) && *d > 0.0)
    );
}
