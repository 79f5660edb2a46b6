//! Adaptive photon tracing's cost (`photon::chain`): the photon pass uniform and adaptive side
//! by side, at the same stored photon count, on a scene where most light never reaches the
//! camera's room (door-ajar) and one where it is everywhere (cornell-box). The adaptive pass
//! includes finding what the camera sees (one eye pass over empty maps). Equal counts are not
//! equal error: the book's chapter compares the two at equal time against the references.

use criterion::{Criterion, criterion_group, criterion_main};
use photon_core::World;
use photon_core::integrator::photon_mapper::photon_pass;
use photon_core::observe::NoObserver;
use photon_core::render::{NoProgress, RenderStats};
use photon_core::scene::PhotonTracing;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut g = c.benchmark_group("adaptive");
    g.sample_size(10);
    for file in ["scenes/cornell-box.xml", "tests/data/scenes/door-ajar.xml"] {
        let mut scene = photon_scene::load_file(&root.join(file), &[]).unwrap();
        scene.settings.global_photons = 50_000;
        scene.settings.caustic_photons = 10_000;
        let name = scene.name.trim_end_matches(".xml").to_string();
        for tracing in [PhotonTracing::Uniform, PhotonTracing::Adaptive] {
            let mut s = scene.clone();
            s.settings.photon_tracing = tracing;
            let world = World::new(s);
            g.bench_function(format!("{name}/photon_pass/{}", tracing.name()), |b| {
                b.iter(|| {
                    photon_pass(
                        &world,
                        &NoObserver,
                        &NoProgress,
                        &mut RenderStats::default(),
                    )
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
