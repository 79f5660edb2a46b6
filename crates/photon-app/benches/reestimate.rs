//! How soon the app shows a new image after an estimate-only change (k): from starting the job
//! over the photon maps already traced to its first full image (one sample per pixel of the
//! default scene at its 256² film), as the app's worker does it. No GPU is involved.

use criterion::{Criterion, criterion_group, criterion_main};
use photon_app::worker::{RenderJob, Update};
use photon_core::scene::Component;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let scene = photon_scene::load_str(photon_scene::DEFAULT_SCENE, "default", Path::new("."), &[])
        .expect("the default scene");
    println!(
        "default scene: {}×{}, {} + {} photons, k = {}",
        scene.film.width,
        scene.film.height,
        scene.settings.global_photons,
        scene.settings.caustic_photons,
        scene.settings.lookup_size
    );
    // The photon pass, once: what the app keeps when only an estimate setting changes.
    let first = RenderJob::start(scene.clone(), Component::All, || {});
    let reuse = loop {
        match first.updates.recv().expect("the first job's photon maps") {
            Update::Photons {
                stats, world, maps, ..
            } => break (world, maps, stats),
            Update::Failed(why) => panic!("the first job failed: {why}"),
            _ => {}
        }
    };
    drop(first);
    let mut k = scene.settings.lookup_size;
    c.bench_function("reestimate/first image after a change of k", |b| {
        b.iter(|| {
            // A different k every time, as a user dragging the slider makes.
            k = if k == scene.settings.lookup_size {
                k - 20
            } else {
                scene.settings.lookup_size
            };
            let mut changed = scene.clone();
            changed.settings.lookup_size = k;
            let job = RenderJob::start_with(changed, Component::All, Some(reuse.clone()), || {});
            loop {
                match job.updates.recv().expect("an image") {
                    Update::Photons { reused, .. } => assert!(reused, "the maps were re-traced"),
                    Update::Image { image, .. } => break image.width,
                    Update::Failed(why) => panic!("the job failed: {why}"),
                    _ => {}
                }
            }
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
