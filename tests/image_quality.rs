//! The caustic map done well: aimed at the mirrors and glass it stores the same light with far
//! fewer paths, and without a caustic map the global map's caustic photons still carry it.

use photon_core::World;
use photon_core::integrator::photon_mapper::{photon_pass, render};
use photon_core::observe::NoObserver;
use photon_core::photon::{PathKind, PhotonMap};
use photon_core::render::{NoProgress, RenderOptions, RenderStats};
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

/// Photon mapping's boundary bias at a free edge, and the boundary correction: on the rim of a
/// floating plate the gather disc is half empty, so the plain estimate is too dark there; the
/// correction brings the rim's indirect light back to the path tracer's.
#[test]
fn the_boundary_correction_removes_the_free_edge_darkening() {
    use photon_core::geometry::Ray;
    use photon_core::integrator::path_tracer::path_trace;
    use photon_core::render::CameraRays;
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/scenes/floating-plate.xml");
    let d = [("res".to_string(), "64".to_string())];
    let base = photon_scene::load_file(&path, &d).unwrap();
    let plate = base.shapes.iter().position(|s| s.name == "plate").unwrap() as u32;
    let opts = RenderOptions {
        width: 64,
        height: 64,
        spp: 16,
        component: Component::All,
    };
    // The rim: pixels whose centre sees the plate within 0.12 of its edge (it spans ±0.4).
    let world = World::new(base.clone());
    let cam = CameraRays::new(&world.scene.camera, 64, 64);
    let mut rim = Vec::new();
    for y in 0..64 {
        for x in 0..64 {
            let ray: Ray = cam.ray(x as f32 + 0.5, y as f32 + 0.5);
            if let Some(h) = world.geometry.intersect(&ray)
                && h.shape == plate
                && (h.p.x.abs() > 0.28 || h.p.z.abs() > 0.28)
            {
                rim.push((y * 64 + x) as usize);
            }
        }
    }
    assert!(rim.len() > 40, "{} rim pixels", rim.len());
    let rim_mean = |img: &photon_core::image::Image| {
        rim.iter()
            .map(|&i| img.data[i].element_sum() as f64)
            .sum::<f64>()
            / rim.len() as f64
    };
    let mut st = RenderStats::default();
    // The reference at 256 samples: at 16 its rim mean wanders by more than the 1–3 % measured.
    let pt_opts = RenderOptions {
        spp: 256,
        ..opts.clone()
    };
    let pt = rim_mean(&path_trace(&world, &pt_opts, 3, &NoProgress, &mut st));
    let pm = |boundary: bool| {
        let mut s = base.clone();
        s.settings.boundary_correction = boundary;
        let (img, st) = render(&World::new(s), &opts, &NoObserver, &NoProgress);
        assert_eq!(st.nan_count, 0);
        rim_mean(&img) / pt
    };
    let (off, on) = (pm(false), pm(true));
    println!("plate rim against the path tracer: plain {off:.4}, boundary correction {on:.4}");
    assert!(
        (on - 1.0).abs() < (off - 1.0).abs(),
        "plain {off}, corrected {on}"
    );
    assert!((on - 1.0).abs() < 0.015, "corrected rim {on}");
}

/// The corner fix measured as the book does (`tools/quality_figures.sh`), smaller: on
/// scenes/corner.xml with wide gather spheres (k = 800), the cone filter, the corner fix and
/// the boundary correction together must at least halve the error on the pixels within 0.3
/// of a concave edge against no filter and no fix, at the same photon count; the corner fix
/// without the boundary correction must be worse than nothing (the dark edges).
#[test]
fn the_full_corner_fix_halves_the_corner_error() {
    use photon_core::image::Image;
    use photon_core::render::mask::corner_mask;
    use photon_core::scene::FilterKind;
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let d = [("res".to_string(), "64".to_string())];
    let base = photon_scene::load_file(&root.join("scenes/corner.xml"), &d).unwrap();
    // The 256² Mitsuba reference, averaged over 4 × 4 blocks: the 64² film's pixels.
    let full = Image::read(&root.join("tests/data/refs/corner.exr")).unwrap();
    let reference: Vec<[f32; 3]> = (0..64 * 64)
        .map(|i| {
            let (x, y) = (i % 64, i / 64);
            let mut s = [0f32; 3];
            for dy in 0..4 {
                for dx in 0..4 {
                    let p = full.data[(y * 4 + dy) * 256 + x * 4 + dx];
                    for c in 0..3 {
                        s[c] += p[c] / 16.0;
                    }
                }
            }
            s
        })
        .collect();
    let world = World::new(base.clone());
    let mask = corner_mask(&world, 64, 64, 0.3);
    assert!(mask.iter().filter(|m| **m).count() > 400);
    let opts = RenderOptions {
        width: 64,
        height: 64,
        spp: 16,
        component: Component::All,
    };
    let corner_error = |filter: FilterKind, fix: Option<f32>, boundary: bool| {
        let mut s = base.clone();
        s.settings.lookup_size = 800;
        s.settings.filter = filter;
        s.settings.normal_exclusion = fix.is_some();
        s.settings.normal_threshold = fix.unwrap_or(0.9);
        s.settings.boundary_correction = boundary;
        // The corner remedies alone, as the seed paper has them: the visibility test corrects
        // the cube's convex edges on its own (the area its hidden photons lay on), which would
        // make the naive estimate part-fixed (tests/walls.rs tests that).
        s.settings.visibility_test = false;
        let (img, st) = render(&World::new(s), &opts, &NoObserver, &NoProgress);
        assert_eq!(st.nan_count, 0);
        let (mut e, mut n) = (0.0f64, 0usize);
        for (i, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
            for (c, &b) in reference[i].iter().enumerate() {
                let (a, b) = (img.data[i][c] as f64, b as f64);
                e += (a - b) * (a - b) / (b * b + 0.01);
            }
            n += 3;
        }
        e / n as f64
    };
    let naive = corner_error(FilterKind::None, None, false);
    let fix_only = corner_error(FilterKind::None, Some(0.9), false);
    let full_fix = corner_error(FilterKind::Cone { k: 1.1 }, Some(0.9), true);
    println!(
        "corner relMSE: naive {naive:.5}, corner fix alone {fix_only:.5}, full fix {full_fix:.5} ({:.2}x)",
        naive / full_fix
    );
    assert!(full_fix * 2.0 <= naive, "{full_fix} vs {naive}");
    assert!(fix_only > naive, "{fix_only} vs {naive}");
}
