//! What the low-discrepancy samplers are for, measured (the book's chapter "Better random
//! numbers"): at the same photon count the photon map's density is more even — the count of
//! direct photons in a patch of the floor varies far less from seed to seed than for
//! independent numbers — and at the same samples per pixel the direct light's soft shadows are
//! less noisy.

use photon_core::World;
use photon_core::image::Image;
use photon_core::integrator::photon_mapper::eye_pass_samples;
use photon_core::observe::NoObserver;
use photon_core::photon::map::{MapSampler, retrace_path_with};
use photon_core::photon::{MapKind, PathKind, PhotonMaps};
use photon_core::render::{NoProgress, RenderOptions, RenderStats};
use photon_core::sampler::SamplerKind;
use photon_core::scene::Component;
use std::path::Path;

fn cornell_box(kind: SamplerKind, seed: u64) -> World {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scene = photon_scene::load_file(&root.join("scenes/cornell-box.xml"), &[]).unwrap();
    scene.settings.sampler = kind;
    scene.settings.seed = seed;
    World::new(scene)
}

/// Seed-to-seed variance over mean of `counts[seed][cell]`, summed over cells: the index of
/// dispersion, about 1 for photons landing independently (Poisson), below for even ones.
fn dispersion(counts: &[Vec<f64>]) -> f64 {
    let n = counts.len() as f64;
    let cells = counts[0].len();
    let (mut var, mut mean) = (0.0, 0.0);
    for c in 0..cells {
        let m = counts.iter().map(|s| s[c]).sum::<f64>() / n;
        var += counts.iter().map(|s| (s[c] - m).powi(2)).sum::<f64>() / (n - 1.0);
        mean += m;
    }
    var / mean
}

/// The photon pass's first 20 000 paths, 8 seeds: direct photons on the floor counted in an
/// 8 × 8 grid. Independent numbers scatter them like a Poisson process (dispersion ≈ 1);
/// Halton and Sobol, whose paths are one sequence over the map, much less.
#[test]
fn low_discrepancy_photon_maps_are_more_even() {
    let mut d = Vec::new();
    for kind in SamplerKind::ALL {
        let counts: Vec<Vec<f64>> = (0..8u64)
            .map(|seed| {
                let world = cornell_box(kind, seed);
                let mut cells = vec![0.0f64; 64];
                let settings = &world.scene.settings;
                let sampler = MapSampler::new(settings, MapKind::Global);
                for path in 0..20_000 {
                    let photons = retrace_path_with(
                        &world,
                        MapKind::Global,
                        settings,
                        &sampler,
                        path,
                        &NoObserver,
                    );
                    for p in photons.iter().filter(|p| p.kind() == PathKind::Direct) {
                        let q = p.pos();
                        if (q.y + 1.0).abs() < 1e-3 {
                            let cx = (((q.x + 1.0) * 4.0) as usize).min(7);
                            let cz = (((q.z + 1.0) * 4.0) as usize).min(7);
                            cells[cz * 8 + cx] += 1.0;
                        }
                    }
                }
                cells
            })
            .collect();
        let total: f64 = counts[0].iter().sum();
        assert!(total > 2000.0, "{kind:?}: {total} floor photons");
        d.push(dispersion(&counts));
    }
    eprintln!(
        "dispersion of floor photon counts: independent {:.3}, Halton {:.3}, Sobol {:.3}",
        d[0], d[1], d[2]
    );
    assert!(
        (0.6..1.4).contains(&d[0]),
        "independent photons should be Poisson-like: {}",
        d[0]
    );
    assert!(d[1] < 0.5 * d[0] && d[2] < 0.5 * d[0], "{d:?}");
}

/// The direct light alone (shadow rays to the area light and the pixel positions), 16 samples
/// per pixel, 6 seeds: the per-pixel variance over seeds, relative to the mean, is lower with
/// the low-discrepancy samplers, whose light samples in a pixel are stratified. (At 4 samples
/// Halton gains nothing here: its shadow samples read bases 5 and 7, and four points of those
/// are stratified along each axis but not jointly.)
#[test]
fn low_discrepancy_pixels_have_less_noisy_soft_shadows() {
    let opts = RenderOptions {
        width: 32,
        height: 32,
        spp: 16,
        component: Component::Direct,
    };
    let mut v = Vec::new();
    for kind in SamplerKind::ALL {
        let world = cornell_box(kind, 0);
        let maps = PhotonMaps::default();
        let images: Vec<Image> = (0..6u64)
            .map(|seed| {
                let st = &mut RenderStats::default();
                eye_pass_samples(&world, &maps, &opts, seed, 0, &NoObserver, &NoProgress, st)
            })
            .collect();
        let n = images.len() as f64;
        let mut rel_var = 0.0f64;
        for i in 0..images[0].data.len() {
            let xs: Vec<f64> = images.iter().map(|img| img.data[i].x as f64).collect();
            let m = xs.iter().sum::<f64>() / n;
            let var = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
            rel_var += var / (m * m + 0.01);
        }
        v.push(rel_var / images[0].data.len() as f64);
    }
    eprintln!(
        "relative variance of the direct light: independent {:.5}, Halton {:.5}, Sobol {:.5}",
        v[0], v[1], v[2]
    );
    assert!(v[1] < 0.8 * v[0] && v[2] < 0.5 * v[0], "{v:?}");
}
