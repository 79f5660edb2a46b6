//! The speed check: cornell-glass at 512×512, 4 spp, 200k global + 50k caustic photons,
//! on the machine's cores. Phases are measured separately (photon pass, kd-tree balance, eye pass)
//! and together.

use criterion::{Criterion, criterion_group, criterion_main};
use photon_core::World;
use photon_core::integrator::photon_mapper::{eye_pass, photon_pass};
use photon_core::integrator::{Integrator, for_scene};
use photon_core::observe::NoObserver;
use photon_core::render::{NoProgress, RenderOptions, RenderStats};
use photon_core::scene::Component;
use std::path::Path;

fn world() -> World {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scene = photon_scene::load_file(&root.join("scenes/cornell-glass.xml"), &[]).unwrap();
    scene.settings.global_photons = 200_000;
    scene.settings.caustic_photons = 50_000;
    World::new(scene)
}

fn bench(c: &mut Criterion) {
    let world = world();
    let opts = RenderOptions {
        width: 512,
        height: 512,
        spp: 4,
        component: Component::All,
    };
    let mut g = c.benchmark_group("render");
    g.sample_size(10);
    // The whole render as `photon render` runs it: through the integrator the scene asks for.
    let integrator = for_scene(&world, &opts).expect("the scene renders");
    g.bench_function("cornell-glass-512-4spp/total", |b| {
        b.iter(|| integrator.render(&world, &opts, &NoObserver, &NoProgress))
    });
    g.bench_function("cornell-glass-512-4spp/photon_pass", |b| {
        b.iter(|| {
            photon_pass(
                &world,
                &NoObserver,
                &NoProgress,
                &mut RenderStats::default(),
            )
        })
    });
    let maps = photon_pass(
        &world,
        &NoObserver,
        &NoProgress,
        &mut RenderStats::default(),
    );
    g.bench_function("cornell-glass-512-4spp/eye_pass", |b| {
        b.iter(|| {
            eye_pass(
                &world,
                &maps,
                &opts,
                &NoObserver,
                &NoProgress,
                &mut RenderStats::default(),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
