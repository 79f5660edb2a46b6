//! The render worker streams progressive images and ends, or stops when cancelled, without a
//! window.

use photon_app::worker::{RenderJob, Update};
use photon_core::scene::Component;
use std::path::Path;
use std::time::Duration;

fn small_scene(spp: u32) -> photon_core::scene::Scene {
    let mut s = photon_scene::load_str(photon_scene::DEFAULT_SCENE, "default", Path::new("."), &[])
        .unwrap();
    s.film.width = 24;
    s.film.height = 16;
    s.spp = spp;
    s.settings.global_photons = 5_000;
    s.settings.caustic_photons = 1_000;
    s
}

#[test]
fn passes_stream_in_and_the_job_finishes() {
    let job = RenderJob::start(small_scene(3), Component::All, || {});
    let (mut photons, mut passes, mut finished) = (false, Vec::new(), false);
    while let Ok(u) = job.updates.recv_timeout(Duration::from_secs(60)) {
        match u {
            Update::Photons { stats, reused, .. } => {
                photons = stats.global_stored >= 5_000 && !reused
            }
            Update::Image {
                image, done, total, ..
            } => {
                assert_eq!((image.width, image.height, total), (24, 16, 3));
                assert!(image.mean() > 0.0 && image.nonfinite_count() == 0);
                passes.push(done);
            }
            Update::Failed(why) => panic!("the job failed: {why}"),
            Update::Finished => {
                finished = true;
                break;
            }
        }
    }
    assert!(photons && finished);
    assert_eq!(passes, vec![1, 2, 3]);
}

#[test]
fn cancel_stops_early() {
    let job = RenderJob::start(small_scene(10_000), Component::All, || {});
    job.cancel();
    let mut images = 0;
    while let Ok(u) = job.updates.recv_timeout(Duration::from_secs(60)) {
        match u {
            Update::Image { .. } => images += 1,
            Update::Failed(why) => panic!("the job failed: {why}"),
            Update::Finished => break,
            Update::Photons { .. } => {}
        }
    }
    assert!(images < 10_000, "cancelled job rendered every pass");
}

/// Changing only k re-estimates over the same photon maps: no photon is traced again.
#[test]
fn an_estimate_only_change_reuses_the_photon_maps() {
    let first = RenderJob::start(small_scene(1), Component::All, || {});
    let mut prepared = None;
    let mut image_k120 = None;
    while let Ok(u) = first.updates.recv_timeout(Duration::from_secs(60)) {
        match u {
            Update::Photons {
                stats, world, maps, ..
            } => prepared = Some((world, maps, stats)),
            Update::Image { image, .. } => image_k120 = Some(image),
            Update::Failed(why) => panic!("the job failed: {why}"),
            Update::Finished => break,
        }
    }
    let (world, maps, stats) = prepared.unwrap();
    let mut scene = small_scene(1);
    scene.settings.lookup_size = 10;
    assert!(scene.settings.same_photon_pass(&world.scene.settings));
    let second = RenderJob::start_with(
        scene,
        Component::All,
        Some((world, maps.clone(), stats)),
        || {},
    );
    let mut image_k10 = None;
    while let Ok(u) = second.updates.recv_timeout(Duration::from_secs(60)) {
        match u {
            Update::Photons {
                maps: m2,
                reused,
                world,
                ..
            } => {
                assert!(reused && std::sync::Arc::ptr_eq(&m2, &maps));
                assert_eq!(world.scene.settings.lookup_size, 10);
            }
            Update::Image { image, .. } => image_k10 = Some(image),
            Update::Failed(why) => panic!("the job failed: {why}"),
            Update::Finished => break,
        }
    }
    // Same photons, different k: a different image.
    assert_ne!(image_k120.unwrap().data, image_k10.unwrap().data);
}

#[test]
fn sppm_passes_stream_in_too() {
    let mut scene = small_scene(1);
    scene.settings.sppm_passes = 4;
    let job = RenderJob::start(scene, Component::All, || {});
    let mut passes = Vec::new();
    while let Ok(u) = job.updates.recv_timeout(Duration::from_secs(60)) {
        match u {
            Update::Image {
                image, done, total, ..
            } => {
                assert_eq!(total, 4);
                assert!(image.mean() > 0.0 && image.nonfinite_count() == 0);
                passes.push(done);
            }
            Update::Failed(why) => panic!("the job failed: {why}"),
            Update::Finished => break,
            Update::Photons { .. } => {}
        }
    }
    assert_eq!(passes, vec![1, 2, 3, 4]);
}
