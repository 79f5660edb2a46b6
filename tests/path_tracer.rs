//! The reference path tracer against Mitsuba 3's path tracer on the same scene files: the
//! difference must be what the two images' own noise explains.
//!
//! Our noise is measured, not guessed: two renders a, b with different seeds give our noise as
//! half the mean of (a − b)² / (r² + 0.01) — relMSE's weighting with the reference r in the
//! denominator for both, so a firefly in b does not hide itself — and the expected relMSE of a
//! against the converged (8192–16384 spp) Mitsuba image is that noise plus Mitsuba's own small
//! noise. We allow 1.3 × our noise plus 0.004 for Mitsuba's noise, and the mean within 1 %.
//! Run by the real `photon reference`.

mod common;
use common::*;
use photon_core::image::{Image, rel_mse};

fn check(file: &str, name: &str, spp: u32) {
    check_at(file, name, spp, None);
}

/// [`check`] at an image size other than the scene's (its reference's size).
fn check_at(file: &str, name: &str, spp: u32, size: Option<&str>) {
    let d = tmp(&format!("pt-{name}"));
    let render = |seed: u64| {
        let out = d.join(format!("{name}-{seed}.exr"));
        let (spp, seed) = (spp.to_string(), seed.to_string());
        let mut args = vec![
            "reference",
            file,
            "-o",
            s(&out),
            "--spp",
            &spp,
            "--seed",
            &seed,
        ];
        if let Some(size) = size {
            args.extend(["--size", size]);
        }
        let v = photon_json(&args);
        assert_eq!(v["nan_count"], 0, "{name}: NaN/Inf samples");
        Image::read(&out).unwrap()
    };
    let (a, b) = (render(1), render(2));
    let reference = Image::read(&root().join(format!("tests/data/refs/{name}.exr"))).unwrap();
    let noise = a
        .data
        .iter()
        .zip(&b.data)
        .zip(&reference.data)
        .map(|((x, y), r)| {
            let d = *x - *y;
            ((d * d) / (*r * *r + glam::Vec3::splat(0.01))).element_sum() as f64
        })
        .sum::<f64>()
        / (3 * a.data.len()) as f64
        / 2.0;
    let e = (rel_mse(&a, &reference).unwrap() + rel_mse(&b, &reference).unwrap()) / 2.0;
    let ratio = (a.mean() + b.mean()) / (2.0 * reference.mean());
    println!("{name}: relMSE vs Mitsuba {e:.5}, own noise {noise:.5}, mean ratio {ratio:.4}");
    assert!(
        e <= 1.3 * noise + 0.004,
        "{name}: relMSE {e} against noise {noise}"
    );
    assert!((ratio - 1.0).abs() <= 0.01, "{name}: mean ratio {ratio}");
}

#[test]
fn path_tracer_matches_mitsuba_on_the_cornell_box() {
    check("scenes/cornell-box.xml", "cornell-box", 64);
}

#[test]
fn path_tracer_matches_mitsuba_through_glass_and_mirror() {
    check("scenes/cornell-glass.xml", "cornell-glass", 64);
}

#[test]
fn path_tracer_matches_mitsuba_in_the_corner_scene() {
    check("scenes/corner.xml", "corner", 64);
}

#[test]
fn path_tracer_matches_mitsuba_with_point_and_spot_lights() {
    check("tests/data/scenes/point-spot.xml", "point-spot", 64);
}

/// Media: the Cornell box in haze (an area light, Henyey–Greenstein scattering) and a spot
/// light through glass into haze (isotropic; neither path tracer can see the spot's caustics,
/// so both leave them out alike), against Mitsuba 3's `volpath` at 16384 spp, 128².
#[test]
fn path_tracer_matches_mitsuba_volpath_in_haze() {
    check_at(
        "scenes/smoke-cornell.xml",
        "smoke-cornell",
        64,
        Some("128x128"),
    );
}

#[test]
fn path_tracer_matches_mitsuba_volpath_with_a_spot_through_glass() {
    check_at(
        "scenes/volume-caustic.xml",
        "volume-caustic",
        256,
        Some("128x128"),
    );
}

/// What real Mitsuba files use (our own scenes of it): an environment map, bitmap and
/// checkerboard textures, plastic, a PLY mesh (env-plastic); textured area and spot lights,
/// plastic inside twosided (textured-box). Mitsuba 3.9.1 `scalar_rgb`, 8192 spp, 96².
#[test]
fn path_tracer_matches_mitsuba_under_an_envmap_on_textures_and_plastic() {
    check("tests/data/scenes/env-plastic.xml", "env-plastic", 64);
}

#[test]
fn path_tracer_matches_mitsuba_with_textured_lights_and_plastic() {
    check("tests/data/scenes/textured-box.xml", "textured-box", 64);
}

/// Rough and smooth metals (GGX and Beckmann, a named material, eta and k given) under the
/// test sky: Mitsuba 3.9.1 `scalar_rgb`, 8192 spp, 96².
#[test]
fn path_tracer_matches_mitsuba_on_rough_and_smooth_metals() {
    check("tests/data/scenes/rough-metal.xml", "rough-metal", 64);
}

/// Rough glass (GGX and Beckmann, both sides, past the critical angle inside) under the test
/// sky: Mitsuba 3.9.1 `scalar_rgb`, 8192 spp, 96².
#[test]
fn path_tracer_matches_mitsuba_through_rough_glass() {
    check("tests/data/scenes/rough-glass.xml", "rough-glass", 64);
}

/// Rough plastic coats (Beckmann and GGX, `nonlinear`) under the test sky: Mitsuba 3.9.1
/// `scalar_rgb`, 8192 spp, 96².
#[test]
fn path_tracer_matches_mitsuba_on_rough_plastic() {
    check("tests/data/scenes/rough-plastic.xml", "rough-plastic", 64);
}
