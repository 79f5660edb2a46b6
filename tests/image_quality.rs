//! The caustic map done well: aimed at the mirrors and glass it stores the same light with far
//! fewer paths, and without a caustic map the global map's caustic photons still carry it.

use photon_core::World;
use photon_core::observe::NoObserver;
use photon_core::photon::{PathKind, PhotonMap};
use photon_core::render::{NoProgress, RenderOptions, RenderStats, photon_pass, render};
use photon_core::scene::Component;
use std::path::PathBuf;

fn glass(defines: &[(&str, &str)]) -> photon_core::scene::Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/cornell-glass.xml");
    let d: Vec<(String, String)> = defines
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    photon_scene::load_file(&path, &d).unwrap()
}

/// Σ Φ / emitted over a map's photons of `kind` (its part's total stored power).
fn power(map: &PhotonMap, kind: Option<PathKind>) -> f64 {
    map.parts
        .iter()
        .filter(|p| kind.is_none_or(|k| k == p.kind))
        .flat_map(|p| p.tree.iter())
        .map(|ph| ph.power().element_sum() as f64)
        .sum::<f64>()
        * map.power_scale as f64
}

#[test]
fn aimed_caustic_photons_carry_the_same_light_with_fewer_paths() {
    let run = |aim: bool| {
        let mut scene = glass(&[("photons", "1000"), ("caustic_photons", "100000")]);
        scene.settings.aim_caustics = aim;
        let world = World::new(scene);
        let mut st = RenderStats::default();
        let maps = photon_pass(&world, &NoObserver, &NoProgress, &mut st);
        let c = maps.caustic.expect("a caustic map");
        (power(&c, None), c.emitted)
    };
    let ((aimed, aimed_paths), (all, all_paths)) = (run(true), run(false));
    println!(
        "caustic power aimed {aimed:.4} ({aimed_paths} paths), not aimed {all:.4} ({all_paths} paths)"
    );
    assert!((aimed / all - 1.0).abs() < 0.03, "power {aimed} vs {all}");
    assert!(
        aimed_paths * 4 < all_paths,
        "aiming should need far fewer paths: {aimed_paths} vs {all_paths}"
    );
}

#[test]
fn without_a_caustic_map_the_global_map_carries_the_caustics() {
    let opts = RenderOptions {
        width: 48,
        height: 48,
        spp: 4,
        component: Component::Caustic,
    };
    let mean = |caustic: &str| {
        let world = World::new(glass(&[
            ("caustic_photons", caustic),
            ("photons", "200000"),
        ]));
        let (img, st) = render(&world, &opts, &NoObserver, &NoProgress);
        assert_eq!(st.nan_count, 0);
        img.mean()
    };
    let (with, without) = (mean("100000"), mean("0"));
    println!("caustic component: with a caustic map {with:.5}, without {without:.5}");
    assert!(without > 0.0 && (without / with - 1.0).abs() < 0.15);
}
