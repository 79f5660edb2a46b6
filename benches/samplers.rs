//! What a low-discrepancy sampler costs: the photon pass and the eye pass of the Cornell box
//! and the glass Cornell box with each sampler, beside the independent sampler, in one run.
//! The quoted figure is the median of per-round ratios sampler / independent over rounds that
//! alternate the two (a shared machine drifts over the minutes criterion's own runs take);
//! criterion times each run too. One thread, as in benches/media.rs: on two cores,
//! multi-threaded timings wander more than the differences measured.

mod common;

use common::{OPTS, interleaved, one_thread, scene};
use criterion::{Criterion, criterion_group, criterion_main};
use photon_core::World;
use photon_core::integrator::photon_mapper::{eye_pass, photon_pass};
use photon_core::observe::NoObserver;
use photon_core::photon::PhotonMaps;
use photon_core::render::{NoProgress, RenderStats};
use photon_core::sampler::SamplerKind;

fn world(name: &str, kind: SamplerKind) -> World {
    let mut scene = scene(name);
    scene.settings.sampler = kind;
    World::new(scene)
}

fn bench(c: &mut Criterion) {
    one_thread();
    let opts = OPTS;
    let mut g = c.benchmark_group("samplers");
    g.sample_size(10);
    for name in ["cornell-box.xml", "cornell-glass.xml"] {
        let scene = name.trim_end_matches(".xml");
        let worlds: Vec<(SamplerKind, World, PhotonMaps)> = SamplerKind::ALL
            .into_iter()
            .map(|k| {
                let w = world(name, k);
                let maps = photon_pass(&w, &NoObserver, &NoProgress, &mut RenderStats::default());
                (k, w, maps)
            })
            .collect();
        let photons = |w: &World| {
            drop(photon_pass(
                w,
                &NoObserver,
                &NoProgress,
                &mut RenderStats::default(),
            ))
        };
        let eye = |w: &World, maps: &PhotonMaps| {
            let st = &mut RenderStats::default();
            drop(eye_pass(w, maps, &opts, &NoObserver, &NoProgress, st))
        };
        let (_, base, base_maps) = &worlds[0];
        for (kind, w, maps) in &worlds[1..] {
            let k = kind.name();
            interleaved(
                &format!("samplers/{scene}/photon_pass/{k}"),
                "/ independent",
                11,
                || photons(w),
                || photons(base),
            );
            interleaved(
                &format!("samplers/{scene}/eye_pass/{k}"),
                "/ independent",
                11,
                || eye(w, maps),
                || eye(base, base_maps),
            );
        }
        for (kind, w, maps) in &worlds {
            let k = kind.name();
            g.bench_function(format!("{scene}/photon_pass/{k}"), |b| {
                b.iter(|| photons(w))
            });
            g.bench_function(format!("{scene}/eye_pass/{k}"), |b| b.iter(|| eye(w, maps)));
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
