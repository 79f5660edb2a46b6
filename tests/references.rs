//! The scenes of the Mitsuba 3 references render within relMSE 0.02, mean within 5%.
//!
//! Settings: the scenes' own photon settings (400k global photons, 100k caustic, k = 120,
//! k = 200 for corner), 256×256, 16 spp. The references are converged Mitsuba 3 path-traced
//! images (tests/data/refs/README.md). `point-spot` is scenes/phong.xml with diffuse materials
//! (tests/data/scenes/), checking point and spot lights.

mod common;
use common::*;
use photon_core::image::{Image, rel_mse};

fn check(scene: &str) {
    check_file(&format!("scenes/{scene}.xml"), scene);
}

fn check_file(file: &str, scene: &str) {
    let d = tmp(scene);
    let out = d.join(format!("{scene}.exr"));
    let v = photon_json(&["render", file, "-o", s(&out), "--spp", "16"]);
    assert_eq!(v["nan_count"], 0);
    let img = Image::read(&out).unwrap();
    let reference = Image::read(&root().join(format!("tests/data/refs/{scene}.exr"))).unwrap();
    let e = rel_mse(&img, &reference).unwrap();
    let ratio = img.mean() / reference.mean();
    println!("{scene}: relMSE {e:.5}, mean ratio {ratio:.4}");
    assert!(e <= 0.02, "{scene}: relMSE {e}");
    assert!((ratio - 1.0).abs() <= 0.05, "{scene}: mean ratio {ratio}");
}

#[test]
fn cornell_box_matches_mitsuba() {
    check("cornell-box");
}

#[test]
fn cornell_glass_matches_mitsuba() {
    check("cornell-glass");
}

#[test]
fn corner_matches_mitsuba() {
    check("corner");
}

#[test]
fn point_and_spot_lights_match_mitsuba() {
    check_file("tests/data/scenes/point-spot.xml", "point-spot");
}
