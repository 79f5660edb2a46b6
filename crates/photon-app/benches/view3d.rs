//! Frame time of the 3D view with 10⁶ photons shown (the debugger must stay interactive).
//!
//! Renders the default scene's geometry, fixtures and a real 10⁶-photon global map offscreen at
//! 960 × 540 with the same `Gpu3d::encode` the app's paint callback uses, and reads the frame back
//! (so the time includes finishing it, an upper bound on what the window waits for). The same
//! view without photons runs beside it. Run under lavapipe with `WGPU_BACKEND=vulkan`; with no
//! adapter at all the benchmark says so and does nothing.

use criterion::{Criterion, criterion_group, criterion_main};
use eframe::egui_wgpu;
use photon_app::view3d::View3d;
use photon_app::view3d::gpu::Gpu3d;
use photon_core::World;
use photon_core::integrator::photon_mapper::photon_pass;
use photon_core::observe::NoObserver;
use photon_core::render::{NoProgress, RenderStats};
use std::path::Path;
use std::sync::Arc;

fn bench(c: &mut Criterion) {
    let rs = match std::panic::catch_unwind(|| {
        egui_kittest::wgpu::create_render_state(
            egui_kittest::wgpu::default_wgpu_setup(),
            egui_wgpu::RendererOptions::PREDICTABLE,
        )
    }) {
        Ok(rs) => rs,
        Err(_) => {
            eprintln!("view3d bench: no wgpu adapter, skipped");
            return;
        }
    };
    eprintln!("view3d bench adapter: {:?}", rs.adapter.get_info());
    let mut scene =
        photon_scene::load_str(photon_scene::DEFAULT_SCENE, "default", Path::new("."), &[])
            .expect("the default scene");
    scene.settings.global_photons = 1_000_000;
    scene.settings.caustic_photons = 0;
    let world = Arc::new(World::new(scene));
    let maps = Arc::new(photon_pass(
        &world,
        &NoObserver,
        &NoProgress,
        &mut RenderStats::default(),
    ));
    let mut view = View3d::default();
    let (view_world, view_maps) = (world.clone(), maps.clone());
    view.set_world(world);
    view.set_maps(maps);
    view.photons_shown = usize::MAX;
    let size = [960, 540];
    let mut gpu = Gpu3d::new(&rs.device, rs.target_format);
    let mut g = c.benchmark_group("view3d");
    g.sample_size(10);
    for (name, photons) in [("frame_1e6_photons", true), ("frame_no_photons", false)] {
        view.show_photons = photons;
        let (params, layers) = view.frame_data(size);
        let shown: u32 = layers
            .iter()
            .filter(|l| l.name == "photons")
            .map(|l| l.count)
            .sum();
        assert!(!photons || shown >= 1_000_000, "{shown} photons drawn");
        // The first frame uploads the buffers; the measured ones only draw, as in the app.
        gpu.render_to_image(&rs.device, &rs.queue, size, &params, &layers);
        g.bench_function(name, |b| {
            b.iter(|| gpu.render_to_image(&rs.device, &rs.queue, size, &params, &layers))
        });
    }
    // Stepping: record the default settings' steps for one pixel over the 10⁶-photon map (done
    // once per pixel or map change), and a frame with the search step's overlay drawn.
    let world = view_world.clone();
    let maps = view_maps.clone();
    let ins = photon_core::render::inspect::inspect_pixel(
        &world,
        &maps,
        (256, 256),
        (100, 90),
        &photon_core::render::inspect::EyeSamples::render(&world, 1),
    );
    g.bench_function("stepper_record_1e6", |b| {
        b.iter(|| photon_app::stepper::record::Recording::new(&world, &maps, 3, 6, Some(&ins)))
    });
    let rec = photon_app::stepper::record::Recording::new(&world, &maps, 3, 6, Some(&ins));
    let timeline = photon_app::stepper::Timeline::new(rec);
    let mut stepper = photon_app::stepper::ui::Stepper::default();
    stepper.timeline = Some(timeline);
    let last_search = stepper
        .timeline
        .as_ref()
        .and_then(|t| t.last_of(photon_app::stepper::Phase::Locate))
        .expect("search steps");
    stepper.go(last_search);
    view.show_photons = true;
    view.set_step_overlay(Some(&stepper.overlay(view.scene_size())));
    let (params, layers) = view.frame_data(size);
    gpu.render_to_image(&rs.device, &rs.queue, size, &params, &layers);
    g.bench_function("frame_1e6_photons_stepping", |b| {
        b.iter(|| gpu.render_to_image(&rs.device, &rs.queue, size, &params, &layers))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
