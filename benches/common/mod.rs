//! What the side-by-side benchmarks share: their scenes, their image, one thread, and timing
//! two runs against each other.

use photon_core::render::RenderOptions;
use photon_core::scene::{Component, Scene};
use std::path::Path;

/// `scenes/NAME` with the benchmarks' photon counts: 100 000 global, 20 000 caustic.
pub fn scene(name: &str) -> Scene {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scene = photon_scene::load_file(&root.join("scenes").join(name), &[]).unwrap();
    scene.settings.global_photons = 100_000;
    scene.settings.caustic_photons = 20_000;
    scene
}

/// The eye pass's image: 128², 4 samples per pixel, every component.
pub const OPTS: RenderOptions = RenderOptions {
    width: 128,
    height: 128,
    spp: 4,
    component: Component::All,
};

/// Runs everything in one thread: on a two-core machine multi-threaded timings wander by more
/// than the differences measured. Call before anything touches rayon's global pool.
pub fn one_thread() {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build_global()
        .expect("the benchmark sets up rayon's pool first");
}

/// Times `a` and `b` alternately for `rounds` rounds (one under `cargo test --benches`, which
/// runs every benchmark once without `--bench`), alternating which runs first so neither
/// always finds the caches warm, and prints `name: label = ` the median of the per-round
/// ratios a / b and the range of the middle half. A shared machine drifts over the minutes
/// criterion's one-after-the-other runs take; ratios of neighbouring runs do not.
pub fn interleaved(
    name: &str,
    label: &str,
    rounds: usize,
    mut a: impl FnMut(),
    mut b: impl FnMut(),
) {
    let time = |f: &mut dyn FnMut()| {
        let t = std::time::Instant::now();
        f();
        t.elapsed().as_secs_f64()
    };
    let rounds = if std::env::args().any(|a| a == "--bench") {
        rounds.max(1)
    } else {
        1
    };
    let mut ratios: Vec<f64> = (0..rounds)
        .map(|r| {
            if r % 2 == 0 {
                let ta = time(&mut a);
                ta / time(&mut b)
            } else {
                let tb = time(&mut b);
                time(&mut a) / tb
            }
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    let at = |q: usize| ratios[q * (rounds - 1) / 4];
    println!(
        "{name}: {label} = {:.3} (middle half {:.3}..{:.3})",
        at(2),
        at(1),
        at(3)
    );
}
