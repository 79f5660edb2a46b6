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
            Update::Photons(st, _, _) => photons = st.global_stored >= 5_000,
            Update::Image {
                image, done, total, ..
            } => {
                assert_eq!((image.width, image.height, total), (24, 16, 3));
                assert!(image.mean() > 0.0 && image.nonfinite_count() == 0);
                passes.push(done);
            }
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
            Update::Finished => break,
            Update::Photons(..) => {}
        }
    }
    assert!(images < 10_000, "cancelled job rendered every pass");
}
