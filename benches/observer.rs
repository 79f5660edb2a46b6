//! Observation is free when off: the photon pass and radiance estimates with the no-op observer
//! against a counting one, and (with `--features photon-core/strip-observer`... see the book)
//! the same code whose hook calls are compiled out entirely.
//!
//! `noop` vs `counting` shows the price of observing; `noop` run once normally and once with
//! hooks removed by the `strip-observer` feature shows the price of the hooks themselves
//! (criterion's saved baselines compare the two runs).

use criterion::{Criterion, criterion_group, criterion_main};
use photon_core::World;
use photon_core::integrator::photon_mapper::{eye_pass, photon_pass};
use photon_core::observe::{CountingObserver, NoObserver, Observer};
use photon_core::render::{NoProgress, RenderOptions, RenderStats};
use photon_core::scene::Component;
use std::path::Path;

fn world() -> World {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scene = photon_scene::load_file(&root.join("scenes/cornell-glass.xml"), &[]).unwrap();
    scene.settings.global_photons = 100_000;
    scene.settings.caustic_photons = 20_000;
    World::new(scene)
}

fn run<O: Observer>(world: &World, obs: &O) {
    let mut stats = RenderStats::default();
    let maps = photon_pass(world, obs, &NoProgress, &mut stats);
    let opts = RenderOptions {
        width: 96,
        height: 96,
        spp: 1,
        component: Component::All,
    };
    eye_pass(world, &maps, &opts, obs, &NoProgress, &mut stats);
}

fn bench(c: &mut Criterion) {
    let world = world();
    let mut g = c.benchmark_group("observer");
    g.sample_size(20);
    g.bench_function("noop", |b| b.iter(|| run(&world, &NoObserver)));
    g.bench_function("counting", |b| {
        b.iter(|| run(&world, &CountingObserver::default()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
