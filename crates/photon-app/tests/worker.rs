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
            Update::Sppm(_) => panic!("SPPM state from a photon-mapping render"),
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
    // Cancelled before it starts: not one pass is rendered.
    let job = RenderJob::start(small_scene(10_000), Component::All, || {});
    job.cancel();
    let mut images = 0;
    while let Ok(u) = job.updates.recv_timeout(Duration::from_secs(60)) {
        match u {
            Update::Image { .. } => images += 1,
            Update::Failed(why) => panic!("the job failed: {why}"),
            Update::Finished => break,
            Update::Photons { .. } | Update::Sppm(_) => {}
        }
    }
    assert_eq!(
        images, 0,
        "a job cancelled before its first pass rendered passes"
    );

    // Cancelled after its first image: it stops after the pass it is in. The passes it had
    // finished but not yet handed over wait in the bounded channel (4 updates), so at most
    // 4 + 1 more images arrive, of 10 000.
    let job = RenderJob::start(small_scene(10_000), Component::All, || {});
    let mut after = None;
    while let Ok(u) = job.updates.recv_timeout(Duration::from_secs(60)) {
        match u {
            Update::Image { .. } => match &mut after {
                None => {
                    job.cancel();
                    after = Some(0);
                }
                Some(n) => *n += 1,
            },
            Update::Failed(why) => panic!("the job failed: {why}"),
            Update::Finished => break,
            Update::Photons { .. } | Update::Sppm(_) => {}
        }
    }
    let after = after.expect("no image before the cancel");
    assert!(after <= 5, "{after} images after the cancel");
}

#[test]
fn the_worker_refuses_what_the_command_line_refuses_with_the_same_reason() {
    // Final gathering in a scene with a medium: the command line refuses it; so does the app's
    // worker, with the integrator's own reason, before tracing a photon.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut scene = photon_scene::load_file(&root.join("scenes/smoke-cornell.xml"), &[]).unwrap();
    scene.film.width = 16;
    scene.film.height = 16;
    scene.spp = 1;
    scene.settings.global_photons = 1_000;
    scene.settings.final_gather = 4;
    let world = photon_core::World::new(scene.clone());
    let opts = photon_core::render::RenderOptions {
        width: 16,
        height: 16,
        spp: 1,
        component: Component::All,
    };
    let reason = photon_core::integrator::for_scene(&world, &opts)
        .unwrap_err()
        .to_string();
    let job = RenderJob::start(scene, Component::All, || {});
    let mut failed = None;
    while let Ok(u) = job.updates.recv_timeout(Duration::from_secs(60)) {
        match u {
            Update::Failed(why) => failed = Some(why),
            Update::Finished => break,
            Update::Photons { .. } => panic!("photons were traced for a refused render"),
            Update::Image { .. } | Update::Sppm(_) => panic!("a refused render rendered"),
        }
    }
    assert_eq!(failed.as_deref(), Some(reason.as_str()));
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
            Update::Sppm(_) => {}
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
            Update::Sppm(_) => {}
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
    let (mut passes, mut last, mut state) = (Vec::new(), None, None);
    while let Ok(u) = job.updates.recv_timeout(Duration::from_secs(60)) {
        match u {
            Update::Image {
                image, done, total, ..
            } => {
                assert_eq!(total, 4);
                assert!(image.mean() > 0.0 && image.nonfinite_count() == 0);
                passes.push(done);
                last = Some(image);
            }
            Update::Sppm(s) => state = Some(s),
            Update::Failed(why) => panic!("the job failed: {why}"),
            Update::Finished => break,
            Update::Photons { .. } => {}
        }
    }
    assert_eq!(passes, vec![1, 2, 3, 4]);
    // The final pixel state comes too, and the inspector reads the last image's pixels from it.
    let (state, last) = (state.expect("the SPPM state"), last.unwrap());
    assert_eq!(state.passes, 4);
    for (px, py) in [(0, 0), (12, 8), (23, 15)] {
        let ins = photon_core::render::inspect::inspect_sppm_pixel(&state, 24, (px, py)).unwrap();
        assert_eq!(ins.value, last.data[(py * 24 + px) as usize]);
        let sp = ins.sppm.unwrap();
        assert_eq!(sp.eye + sp.photon, ins.value);
    }
}
