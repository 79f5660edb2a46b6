//! The visibility test's cost (`estimate::sight`): the eye pass with it off and on, side by
//! side, on scenes where a wall hides photons (door-ajar), where a box stands in a large gather
//! radius (corner), and where light is everywhere (cornell-box). The photon maps are the same
//! for both: the test changes only which gathered photons count.

use criterion::{Criterion, criterion_group, criterion_main};
use photon_core::World;
use photon_core::integrator::photon_mapper::{eye_pass, photon_pass};
use photon_core::observe::NoObserver;
use photon_core::render::{NoProgress, RenderOptions, RenderStats};
use photon_core::scene::Component;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut g = c.benchmark_group("walls");
    g.sample_size(10);
    for file in [
        "scenes/cornell-box.xml",
        "scenes/corner.xml",
        "tests/data/scenes/door-ajar.xml",
    ] {
        let scene = photon_scene::load_file(&root.join(file), &[]).unwrap();
        let name = scene.name.trim_end_matches(".xml").to_string();
        let opts = RenderOptions {
            width: scene.film.width,
            height: scene.film.height,
            spp: 2,
            component: Component::All,
        };
        let worlds = [false, true].map(|on| {
            let mut s = scene.clone();
            s.settings.visibility_test = on;
            World::new(s)
        });
        let maps = photon_pass(
            &worlds[0],
            &NoObserver,
            &NoProgress,
            &mut RenderStats::default(),
        );
        for (world, label) in worlds.iter().zip(["off", "on"]) {
            g.bench_function(format!("{name}/eye_pass/visibility-{label}"), |b| {
                b.iter(|| {
                    eye_pass(
                        world,
                        &maps,
                        &opts,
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
