//! The hard-case suite: every scene of scenes/hard/ rendered by both the photon mapper and the
//! reference path tracer, in-process at a small size.
//!
//! Each test asserts what its scene's comment promises: no NaN or infinity anywhere (image and
//! the renderer's own count of dropped samples), no panic, energy within analytic bounds where
//! there are some, and agreement with the path tracer within the bias the test states. The
//! path tracer is our reference because tests/path_tracer.rs checks it against Mitsuba 3.
//!
//! Agreement is judged on two numbers, each with the bound measured for its scene (each test
//! prints its values): the ratio of mean luminance (photon
//! mapping's bias is mostly a blur, which keeps the mean) and the relMSE of the two images
//! after averaging 4 × 4 pixel blocks, which keeps the shape of the light but removes most of
//! both images' noise.

use glam::Vec3;
use photon_core::World;
use photon_core::geometry::{Geometry, Ray, offset_ray_origin};
use photon_core::image::{Image, rel_mse};
use photon_core::integrator::path_tracer::path_trace;
use photon_core::integrator::photon_mapper::{eye_pass, photon_pass, render};
use photon_core::math::{Frame, Rng, sample_cosine_hemisphere};
use photon_core::observe::NoObserver;
use photon_core::photon::PhotonMaps;
use photon_core::render::{NoProgress, RenderOptions, RenderStats};
use photon_core::scene::Component;
use std::path::PathBuf;

const RES: u32 = 48;

fn scene_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/hard/{name}.xml"))
}

/// Loads scenes/hard/NAME.xml with `-D` overrides (and a RES × RES film).
fn world(name: &str, defines: &[(&str, &str)]) -> World {
    let mut d: Vec<(String, String)> = vec![("res".into(), RES.to_string())];
    d.extend(defines.iter().map(|(k, v)| (k.to_string(), v.to_string())));
    let scene = photon_scene::load_file(&scene_path(name), &d)
        .unwrap_or_else(|e| panic!("{name} loads: {e}"));
    World::new(scene)
}

fn opts(spp: u32, component: Component) -> RenderOptions {
    RenderOptions {
        width: RES,
        height: RES,
        spp,
        component,
    }
}

/// Asserts an image and its render's statistics hold only finite, non-negative values.
fn assert_clean(what: &str, img: &Image, stats: &RenderStats) {
    assert_eq!(stats.nan_count, 0, "{what}: NaN/Inf samples dropped");
    assert_eq!(img.nonfinite_count(), 0, "{what}: non-finite pixels");
    assert!(
        img.data.iter().all(|c| c.min_element() >= 0.0),
        "{what}: negative pixels"
    );
}

/// Photon-mapped image (the scene's own photon counts unless overridden) with `spp` samples.
fn photon_mapped(w: &World, spp: u32) -> (Image, RenderStats) {
    let (img, stats) = render(w, &opts(spp, Component::All), &NoObserver, &NoProgress);
    assert_clean(&format!("{} photon map", w.scene.name), &img, &stats);
    (img, stats)
}

/// Reference path-traced image.
fn path_traced(w: &World, spp: u32) -> Image {
    let mut stats = RenderStats::default();
    let img = path_trace(w, &opts(spp, Component::All), 7, &NoProgress, &mut stats);
    assert_clean(&format!("{} path tracer", w.scene.name), &img, &stats);
    img
}

/// Averages `b` × `b` pixel blocks.
fn blocks(img: &Image, b: u32) -> Image {
    let mut out = Image::new(img.width / b, img.height / b);
    for y in 0..out.height {
        for x in 0..out.width {
            let mut s = Vec3::ZERO;
            for dy in 0..b {
                for dx in 0..b {
                    s += img.get(x * b + dx, y * b + dy);
                }
            }
            out.data[(y * out.width + x) as usize] = s / (b * b) as f32;
        }
    }
    out
}

/// Mean luminance ratio and 4 × 4-block relMSE of `img` against `reference`.
fn agreement(img: &Image, reference: &Image) -> (f64, f64) {
    let ratio = img.mean() / reference.mean();
    let e = rel_mse(&blocks(img, 4), &blocks(reference, 4)).unwrap();
    (ratio, e)
}

/// Renders `name` both ways (photon map with 16 samples per pixel) and asserts the stated bias:
/// mean within `mean_tol`, block relMSE below `rel_tol`.
fn agrees_with_path_tracer(
    name: &str,
    defines: &[(&str, &str)],
    pt_spp: u32,
    mean_tol: f64,
    rel_tol: f64,
) -> (World, Image, Image) {
    agrees_with_path_tracer_at(name, defines, 16, pt_spp, mean_tol, rel_tol)
}

/// [`agrees_with_path_tracer`] with `pm_spp` eye samples for the photon map.
fn agrees_with_path_tracer_at(
    name: &str,
    defines: &[(&str, &str)],
    pm_spp: u32,
    pt_spp: u32,
    mean_tol: f64,
    rel_tol: f64,
) -> (World, Image, Image) {
    let w = world(name, defines);
    let (pm, _) = photon_mapped(&w, pm_spp);
    let pt = path_traced(&w, pt_spp);
    let (ratio, e) = agreement(&pm, &pt);
    println!("{name}: mean ratio {ratio:.4}, block relMSE {e:.5} (bounds ±{mean_tol}, {rel_tol})");
    assert!(
        (ratio - 1.0).abs() <= mean_tol,
        "{name}: mean ratio {ratio:.4} against the path tracer (allowed ±{mean_tol})"
    );
    assert!(
        e <= rel_tol,
        "{name}: block relMSE {e:.5} against the path tracer (allowed {rel_tol})"
    );
    (w, pm, pt)
}

/// The Cornell box moved as a whole must give the image of the untransformed box.
fn matches_untransformed(defines: &[(&str, &str)], rel_tol: f64) {
    let small = [("spp", "4"), ("photons", "50000")];
    let base = world("cornell-transformed", &small);
    let mut d = small.to_vec();
    d.extend_from_slice(defines);
    let moved = world("cornell-transformed", &d);
    let (a, _) = photon_mapped(&base, 4);
    let (b, sb) = photon_mapped(&moved, 4);
    assert!(sb.capped.is_empty(), "{defines:?}: emission cap reached");
    let e = rel_mse(&b, &a).unwrap();
    let ratio = b.mean() / a.mean();
    println!("{defines:?}: relMSE {e:.6} against the untransformed box, mean ratio {ratio:.5}");
    assert!(
        e <= rel_tol,
        "{defines:?}: relMSE {e} against the untransformed box (allowed {rel_tol})"
    );
    assert!(
        (ratio - 1.0).abs() <= 0.01,
        "{defines:?}: mean ratio {ratio}"
    );
}

// Two renders of the untransformed box with different seeds differ by relMSE ≈ 0.0115 at this
// size; a transformed scene must differ from the untransformed one far less than that, i.e.
// follow the same random paths to the same pixels.

#[test]
fn translated_by_1e5_matches_the_original() {
    matches_untransformed(&[("t", "100000")], 0.001);
}

#[test]
fn translated_by_1e3_without_recentring_matches_the_original() {
    // The camera stays within 1024 of the origin, so the loader keeps the coordinates: this is
    // the ray offsets' and shadow rays' work alone at coordinates of 1000.
    matches_untransformed(&[("t", "1000")], 0.003);
}

#[test]
fn scaled_by_1e_minus_3_matches_the_original() {
    matches_untransformed(
        &[("s", "0.001"), ("radius", "0.00025"), ("near", "0.00001")],
        0.002,
    );
}

#[test]
fn scaled_by_1e3_matches_the_original() {
    matches_untransformed(&[("s", "1000"), ("radius", "250"), ("near", "10")], 0.001);
}

/// Fraction of rays leaving a small tilted square at `(y0, y0, y0)` (the camera stays at the
/// origin, so the loader keeps these coordinates) that hit the square again, with the origin
/// offset by `offset`. Tilted, so hit points are not exactly representable on the plane.
fn self_hit_rate(y0: f32, offset: impl Fn(Vec3, Vec3) -> Vec3) -> f64 {
    let xml = format!(
        r#"<scene version="3.0.0"><sensor type="perspective"/>
        <shape type="rectangle"><transform name="to_world"><scale value="{s}"/>
        <rotate x="1" angle="-90"/><rotate x="1" y="0" z="1" angle="37"/>
        <translate x="{y0}" y="{y0}" z="{y0}"/></transform></shape></scene>"#,
        s = 1e-3 * y0.abs().max(1.0)
    );
    let scene = photon_scene::load_str(&xml, "plane", std::path::Path::new("."), &[]).unwrap();
    let geo = Geometry::build(&scene);
    let mut rng = Rng::stream(3, 1, 4);
    let (n, mut hits, mut tried) = (20_000, 0u32, 0u32);
    let size = 1e-3 * y0.abs().max(1.0);
    for _ in 0..n {
        // Aim from above at a random point of the plane, as an eye ray would.
        let target = Vec3::splat(y0)
            + Vec3::new(2.0 * rng.next_f32() - 1.0, 0.0, 2.0 * rng.next_f32() - 1.0) * (0.5 * size);
        let from = target + Vec3::new(0.3, 1.0, 0.2) * (3.0 * size);
        let Some(hit) = geo.intersect(&Ray::new(from, (target - from).normalize())) else {
            continue;
        };
        tried += 1;
        let dir = Frame::from_normal(hit.ng).to_world(sample_cosine_hemisphere(rng.next_2d()));
        let ray = Ray::new(offset(hit.p, hit.ng), dir);
        if geo.intersect(&ray).is_some() {
            hits += 1;
        }
    }
    assert!(
        tried > n / 2,
        "the plane at {y0} was hit by {tried} of {n} rays"
    );
    hits as f64 / tried as f64
}

/// The large-coordinate case, shown: a fixed epsilon fails where floats are coarse, the
/// Wächter–Binder offset does not.
#[test]
fn ray_offsets_scale_with_the_coordinates() {
    println!("plane at   self-hits, fixed ε 1e-4   self-hits, Wächter–Binder");
    for y0 in [1.0f32, 1e3, 1e5, 1e6] {
        let fixed = self_hit_rate(y0, |p, n| p + n * 1e-4);
        let robust = self_hit_rate(y0, |p, n| offset_ray_origin(p, n, y0.abs()));
        println!(
            "{y0:>8e}   {:>10.2} %   {:>10.2} %",
            100.0 * fixed,
            100.0 * robust
        );
        assert_eq!(robust, 0.0, "Wächter–Binder offset self-hits at {y0}");
        if y0 >= 1e5 {
            assert!(fixed > 0.1, "a fixed epsilon should fail at {y0}: {fixed}");
        }
    }
}

/// A ray whose direction has a −0.0 component (leaving along −n of an axis-aligned face) must
/// find what it points at: obvhs 0.4 alone misses it (see `geometry::bvh_ray`).
#[test]
fn negative_zero_directions_find_their_hit() {
    let xml = r#"<scene version="3.0.0"><sensor type="perspective"/>
        <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/></transform></shape></scene>"#;
    let scene = photon_scene::load_str(xml, "plane", std::path::Path::new("."), &[]).unwrap();
    let geo = Geometry::build(&scene);
    for dir in [Vec3::new(-0.0, -1.0, -0.0), Vec3::new(0.0, -1.0, -0.0)] {
        let hit = geo.intersect(&Ray::new(Vec3::new(0.2, 1.0, 0.3), dir));
        assert!(hit.is_some_and(|h| (h.t - 1.0).abs() < 1e-6), "{dir:?}");
    }
}

#[test]
fn grazing_camera_rays() {
    agrees_with_path_tracer("grazing", &[], 256, 0.05, 0.02);
}

#[test]
fn glass_sphere_with_total_internal_reflection() {
    agrees_with_path_tracer("glass-tir", &[], 512, 0.05, 0.05);
}

#[test]
fn thin_glass_slab() {
    let (w, _, _) = agrees_with_path_tracer("thin-slab", &[], 512, 0.05, 0.05);
    // A ray refracted into the slab must next meet the slab's other face, 0.001 away, not jump
    // through it or hit the face it entered.
    let slab = (w.scene.shapes.len() - 1) as u32;
    let mut through = 0;
    for i in 0..100 {
        let x = -0.3 + 0.006 * i as f32;
        let from = Vec3::new(x, 0.5, 2.0);
        let to = Vec3::new(x * 0.5, -0.2, -0.2);
        let hit = w
            .geometry
            .intersect(&Ray::new(from, (to - from).normalize()))
            .unwrap();
        assert_eq!(hit.shape, slab, "ray {i} misses the slab");
        // Straight on, like a ray refracted along the inward normal.
        let inside = hit.spawn(-hit.ng);
        let next = w
            .geometry
            .intersect(&inside)
            .unwrap_or_else(|| panic!("ray {i}: no back face; hit {hit:?}, inside {inside:?}"));
        assert_eq!(
            next.shape, slab,
            "ray {i} left the slab without its back face"
        );
        assert!(
            (next.t - 0.001).abs() < 1e-4,
            "ray {i}: back face at {} (slab 0.001 thick)",
            next.t
        );
        through += 1;
    }
    assert_eq!(through, 100);
}

#[test]
fn coplanar_and_coincident_faces() {
    let (w, pm, _) = agrees_with_path_tracer("coplanar", &[], 256, 0.05, 0.02);
    // Whichever of two coincident faces a ray picks, it picks the same for any thread count.
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| photon_mapped(&w, 16).0);
    assert!(
        one.data == pm.data,
        "coplanar: image depends on the thread count"
    );
}

#[test]
fn light_touching_walls() {
    // Photon mapping darkens the corners next to the upright light (the gather disc reaches
    // past the corner): measured −4.4 % in the mean here, −2.5 % at 128², so the bound is 8 %.
    let (w, _, _) = agrees_with_path_tracer("light-touching-wall", &[], 256, 0.08, 0.02);
    // No photon may be stored outside the box: none leaks through a wall a light touches.
    let mut stats = RenderStats::default();
    let maps = photon_pass(&w, &NoObserver, &NoProgress, &mut stats);
    let global = maps.global.as_ref().expect("global map");
    let outside = (0..global.len() as u32)
        .filter(|&i| global.photon(i).pos().abs().max_element() > 1.0 + 1e-4)
        .count();
    assert_eq!(outside, 0, "{outside} photons stored outside the box");
}

#[test]
fn degenerate_triangles_in_meshes() {
    let (w, _, _) = agrees_with_path_tracer("degenerate-mesh", &[], 256, 0.05, 0.02);
    // The light is the 2 × 2 quad scaled to 0.5 × 0.4: its power is L·π·0.2 whatever the
    // zero-area triangles do.
    let expect = Vec3::new(18.387, 13.9873, 6.75357) * (std::f32::consts::PI * 0.2);
    let got = w.lights.total_power;
    assert!(
        ((got - expect).abs() / expect).max_element() < 1e-4,
        "light power {got}, expected {expect}"
    );
}

#[test]
fn point_light_in_a_closed_box() {
    agrees_with_path_tracer("point-in-box", &[], 256, 0.05, 0.02);
    // Nothing escapes and every diffuse hit stores: the stored power is Φ Σ ρᵏ = Φ / (1 − ρ).
    let w = world("point-in-box", &[]);
    let mut stats = RenderStats::default();
    let maps = photon_pass(&w, &NoObserver, &NoProgress, &mut stats);
    let stored = stored_power(&maps);
    let phi = 4.0 * std::f64::consts::PI;
    let ratio = stored / (phi / (1.0 - 0.5));
    println!("point-in-box: stored power / (Φ / (1 − ρ)) = {ratio:.4}");
    assert!((ratio - 1.0).abs() < 0.02, "stored power ratio {ratio}");
}

fn stored_power(maps: &PhotonMaps) -> f64 {
    let g = maps.global.as_ref().expect("global map");
    (0..g.len() as u32)
        .map(|i| g.photon(i).power().x as f64)
        .sum::<f64>()
        * g.power_scale as f64
}

#[test]
fn tiny_spot_light_with_many_identical_photons() {
    // A path tracer cannot find a spot 0.0005 wide (no eye path reaches it), so the reference
    // is the same spot widened to 2° at the same power: it lights the box almost the same way.
    let wide = [("cutoff", "2"), ("intensity", "2500")];
    // The directly lit disc is a pixel or two wide: 64 eye samples keep its noise out of the mean.
    // The path tracer finds the disc's own bounce light only by chance (an eye path that hits
    // the disc, then the spot): measured over seeds at 2048 samples its mean still varies by
    // ±1.3 % (one σ), the photon map's by ±1.2 %, around a photon-map bias of about −3 %; the
    // bound is that bias plus 2.5 σ of the two.
    let (w_wide, pm_wide, _) =
        agrees_with_path_tracer_at("tiny-spot", &wide, 64, 2048, 0.075, 0.05);
    let _ = pm_wide;
    // The tiny spot's own disc is far below a pixel and no eye sample finds it, so compare the
    // indirect light (the global map's work), which must be the same for both spots.
    let w = world("tiny-spot", &[]);
    let indirect = |w: &World| {
        let (img, stats) = render(w, &opts(16, Component::Indirect), &NoObserver, &NoProgress);
        assert_clean("tiny-spot indirect", &img, &stats);
        img
    };
    let ratio = indirect(&w).mean() / indirect(&w_wide).mean();
    println!("tiny-spot: indirect light, 0.01° / 2° spot {ratio:.4}");
    assert!(
        (ratio - 1.0).abs() < 0.05,
        "tiny spot vs wide spot: {ratio}"
    );
    let power = |w: &World| w.lights.total_power.x as f64;
    assert!((power(&w) / power(&w_wide) - 1.0).abs() < 0.01);

    // Every first-hit photon lies within 0.001 of one point, and they carry the spot's power.
    let mut stats = RenderStats::default();
    let maps = photon_pass(&w, &NoObserver, &NoProgress, &mut stats);
    let g = maps.global.as_ref().unwrap();
    let first: Vec<_> = (0..g.len() as u32)
        .map(|i| g.photon(i))
        .filter(|p| p.bounce() == 0)
        .collect();
    let c = first[0].pos();
    let near = first
        .iter()
        .filter(|p| (p.pos() - c).length() < 1e-3)
        .count();
    assert!(
        first.len() > 10_000 && near == first.len(),
        "{near} of {} first-hit photons in the spot",
        first.len()
    );
    let first_power: f64 =
        first.iter().map(|p| p.power().x as f64).sum::<f64>() * g.power_scale as f64;
    let phi = power(&w);
    println!("tiny-spot: first-hit power / Φ = {:.4}", first_power / phi);
    assert!((first_power / phi - 1.0).abs() < 0.01);
}

#[test]
fn reflectance_zero_reflects_nothing() {
    let w = world("reflectance-0", &[]);
    let (pm, stats) = photon_mapped(&w, 16);
    assert!(
        stats.built.is_empty(),
        "nothing reflects, so no photon map is needed"
    );
    let pt = path_traced(&w, 64);
    let (ratio, _) = agreement(&pm, &pt);
    assert!((ratio - 1.0).abs() < 0.01, "mean ratio {ratio}");
    // Everything but the light itself is exactly black.
    let mut s = RenderStats::default();
    let maps = PhotonMaps::default();
    let indirect = eye_pass(
        &w,
        &maps,
        &opts(4, Component::Indirect),
        &NoObserver,
        &NoProgress,
        &mut s,
    );
    assert!(indirect.data.iter().all(|c| *c == Vec3::ZERO));
    let lit = pm.data.iter().filter(|c| c.max_element() > 0.0).count();
    assert!(lit > 0 && lit < pm.data.len() / 20, "{lit} lit pixels");
}

#[test]
fn reflectance_one_conserves_energy() {
    let (w, _, _) = agrees_with_path_tracer("reflectance-1", &[], 256, 0.05, 0.02);
    let mut stats = RenderStats::default();
    let maps = photon_pass(&w, &NoObserver, &NoProgress, &mut stats);
    assert!(
        stats.capped.is_empty(),
        "every path ends (escape or safety depth)"
    );
    // Russian roulette survives with probability 1 and ρ = 1: every photon keeps the power it
    // left the light with.
    let g = maps.global.as_ref().unwrap();
    let p0 = g.photon(0).power().x;
    let spread = (0..g.len() as u32)
        .map(|i| (g.photon(i).power().x / p0 - 1.0).abs())
        .fold(0.0f32, f32::max);
    assert!(spread < 0.01, "photon powers differ by {spread}");
}

#[test]
fn lookup_radius_far_too_small() {
    let w = world("radius-tiny", &[]);
    let (pm, _) = photon_mapped(&w, 16);
    let pt = path_traced(&w, 256);
    let mut s = RenderStats::default();
    let direct = eye_pass(
        &w,
        &PhotonMaps::default(),
        &opts(16, Component::Direct),
        &NoObserver,
        &NoProgress,
        &mut s,
    );
    let (lo, hi) = (direct.mean(), pt.mean());
    println!(
        "radius-tiny: direct {lo:.4} ≤ photon map {:.4} ≤ path tracer {hi:.4}",
        pm.mean()
    );
    assert!(pm.mean() >= 0.98 * lo && pm.mean() <= 1.02 * hi);
}

#[test]
fn lookup_radius_far_too_large() {
    agrees_with_path_tracer("radius-huge", &[], 256, 0.05, 0.02);
}

/// Every scene in scenes/hard/ has a test here: its name is a string in this file's code — not
/// in a comment, and not in this test.
#[test]
fn every_hard_scene_is_tested() {
    let me = include_str!("hard_cases.rs");
    let mine = me
        .find("fn every_hard_scene_is_tested")
        .expect("this test is in the file");
    let code: String = me[..mine]
        .lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/hard");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().and_then(|e| e.to_str()) != Some("xml") {
            continue;
        }
        let stem = p.file_stem().unwrap().to_str().unwrap().to_string();
        assert!(
            code.contains(&format!("\"{stem}\"")),
            "scenes/hard/{stem}.xml has no test in tests/hard_cases.rs"
        );
        n += 1;
    }
    assert!(n >= 12, "{n} hard scenes, want at least 12");
}
