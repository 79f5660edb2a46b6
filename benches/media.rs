//! No cost when absent: on scenes without participating media, the photon and eye passes as
//! shipped (media code compiled in, skipped at run time) beside the same passes with the media
//! code compiled out ([`photon_core::integrator::photon_mapper::media_free`], the renderer as it was before
//! media). The two are measured side by side in one run; their ratio is the price of media
//! support for a scene that has none.
//!
//! Criterion times each variant in turn; because a shared machine drifts over the minutes
//! that takes, the benchmark then also times them interleaved (A, B, A, B, … 15 rounds) and
//! prints the median of the per-round ratios, the figure to quote.
//!
//! Both run in one thread: on a two-core machine multi-threaded timings wander by ±8 % from
//! run to run, more than the difference being measured.
//!
//! Besides timing, each run checks that both variants render the same image bit for bit, so
//! the comparison is between two ways of doing the same work.

mod common;

use common::{OPTS, interleaved, one_thread, scene};
use criterion::{Criterion, criterion_group, criterion_main};
use photon_core::World;
use photon_core::integrator::photon_mapper::{eye_pass, media_free, photon_pass};
use photon_core::observe::NoObserver;
use photon_core::render::{NoProgress, RenderStats};

fn world(name: &str) -> World {
    let world = World::new(scene(name));
    assert!(!world.has_media && !world.has_null, "{name} has media");
    world
}

fn bench(c: &mut Criterion) {
    one_thread();
    let opts = OPTS;
    let mut g = c.benchmark_group("media");
    g.sample_size(20);
    for name in ["cornell-box.xml", "cornell-glass.xml"] {
        let world = world(name);
        let stats = &mut RenderStats::default();
        let maps = photon_pass(&world, &NoObserver, &NoProgress, stats);
        let free_maps = media_free::photon_pass(&world);
        let a = eye_pass(&world, &maps, &opts, &NoObserver, &NoProgress, stats);
        let b = media_free::eye_pass(&world, &free_maps, &opts);
        assert!(a.data == b.data, "{name}: the two variants differ");

        let scene = name.trim_end_matches(".xml");
        // The four runs measured, each both interleaved and by criterion.
        let photons_with = || {
            photon_pass(
                &world,
                &NoObserver,
                &NoProgress,
                &mut RenderStats::default(),
            )
        };
        let photons_without = || media_free::photon_pass(&world);
        let eye_with = || {
            eye_pass(
                &world,
                &maps,
                &opts,
                &NoObserver,
                &NoProgress,
                &mut RenderStats::default(),
            )
        };
        let eye_without = || media_free::eye_pass(&world, &maps, &opts);
        interleaved(
            &format!("media/{scene}/photon_pass"),
            "with-media-code / media-compiled-out",
            15,
            || drop(photons_with()),
            || drop(photons_without()),
        );
        interleaved(
            &format!("media/{scene}/eye_pass"),
            "with-media-code / media-compiled-out",
            15,
            || drop(eye_with()),
            || drop(eye_without()),
        );
        g.bench_function(format!("{scene}/photon_pass/with-media-code"), |b| {
            b.iter(photons_with)
        });
        g.bench_function(format!("{scene}/photon_pass/media-compiled-out"), |b| {
            b.iter(photons_without)
        });
        g.bench_function(format!("{scene}/eye_pass/with-media-code"), |b| {
            b.iter(eye_with)
        });
        g.bench_function(format!("{scene}/eye_pass/media-compiled-out"), |b| {
            b.iter(eye_without)
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
