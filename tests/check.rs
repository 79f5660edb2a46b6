//! `photon check`, the render-test mode, over the scenes with committed references: every scene
//! within the tolerance kept beside it (measured with `photon check --calibrate`); a scene that
//! does not match fails with its error map written; bad tolerance files are located errors.
//!
//! The references are converged Mitsuba 3 path-traced images (tests/data/refs/README.md), and
//! for `phong` (Phong has no Mitsuba 3 counterpart) our own path tracer's.

mod common;
use common::*;

#[test]
fn every_scene_matches_its_reference_within_its_tolerance() {
    let d = tmp("check");
    let junit = d.join("junit.xml");
    let v = photon_json(&[
        "check",
        "scenes",
        "tests/data/scenes/point-spot.xml",
        "tests/data/scenes/door-ajar.xml",
        "--references",
        "tests/data/refs",
        "--out",
        s(&d),
        "--junit",
        s(&junit),
    ]);
    let scenes = v["scenes"].as_array().unwrap();
    let names: Vec<&str> = scenes
        .iter()
        .map(|s| s["scene"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "cornell-box",
            "cornell-glass",
            "corner",
            "phong",
            "shadow-corner",
            "smoke-cornell",
            "spot-corner",
            "volume-caustic",
            "point-spot",
            "door-ajar"
        ]
    );
    for sc in scenes {
        println!(
            "{}: relMSE {:.5} (tolerance {:.5}), mean ratio {:.4}",
            sc["scene"],
            sc["relmse"].as_f64().unwrap(),
            sc["tolerance_relmse"].as_f64().unwrap(),
            sc["mean_ratio"].as_f64().unwrap()
        );
        assert_eq!(sc["pass"], true, "{sc}");
        // None of them asks for SPPM.
        assert_eq!(sc["integrator"], "photon_mapper", "{sc}");
    }
    assert_eq!(v["failed"], 0);
    let x = std::fs::read_to_string(&junit).unwrap();
    assert!(x.contains("tests=\"10\" failures=\"0\""), "{x}");
}

#[test]
fn a_scene_that_does_not_match_fails_with_its_error_map() {
    let d = tmp("check-fail");
    // The Cornell box held against the glass scene's reference: a planted mismatch.
    std::fs::copy(root().join("scenes/cornell-box.xml"), d.join("box.xml")).unwrap();
    std::fs::write(
        d.join("box.check"),
        "relmse = 0.01\nmean_ratio = 0.05\nspp = 1\nreference = cornell-glass.exr\n",
    )
    .unwrap();
    let out_dir = d.join("out");
    let junit = d.join("junit.xml");
    let refs = root().join("tests/data/refs");
    let out = photon(&[
        "check",
        s(&d.join("box.xml")),
        "--references",
        s(&refs),
        "--out",
        s(&out_dir),
        "--junit",
        s(&junit),
    ]);
    // Exit status 3: the check ran and found a scene outside its tolerance.
    assert_eq!(out.status.code(), Some(3), "a mismatch must fail");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("FAIL: relMSE"), "{stdout}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("1 of 1 scenes failed"));
    assert!(out_dir.join("box.error.png").is_file() && out_dir.join("box.exr").is_file());
    let x = std::fs::read_to_string(&junit).unwrap();
    assert!(
        x.contains("failures=\"1\"") && x.contains("<failure message=\"relMSE"),
        "{x}"
    );
}

#[test]
fn a_bad_tolerance_file_is_a_located_error() {
    let d = tmp("check-bad");
    std::fs::copy(root().join("scenes/cornell-box.xml"), d.join("box.xml")).unwrap();
    std::fs::write(d.join("box.check"), "relmse = 0.01\nmean_ratio = lots\n").unwrap();
    let out = photon(&[
        "check",
        s(&d.join("box.xml")),
        "--references",
        "tests/data/refs",
        "--out",
        s(&d),
    ]);
    assert!(!out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("box.check:2:14: 'lots' is not a non-negative number"),
        "{stdout}"
    );
    std::fs::remove_file(d.join("box.check")).unwrap();
    let out = photon(&[
        "check",
        s(&d.join("box.xml")),
        "--references",
        "tests/data/refs",
        "--out",
        s(&d),
    ]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("--calibrate"));
}

#[test]
fn check_renders_a_scene_with_the_integrator_it_asks_for() {
    // The Cornell box asking for SPPM: `photon check` renders it with SPPM, as `photon render`
    // would, and says so.
    let d = tmp("check-sppm");
    let text = std::fs::read_to_string("scenes/cornell-box.xml")
        .unwrap()
        .replace(
            r#"<integer name="lookup_size" value="120"/>"#,
            r#"<integer name="lookup_size" value="120"/><integer name="sppm_passes" value="2"/>"#,
        );
    assert!(text.contains("sppm_passes"));
    std::fs::write(d.join("box.xml"), text).unwrap();
    std::fs::write(
        d.join("box.check"),
        "relmse = 100\nmean_ratio = 1\nspp = 1\nres = 16\n",
    )
    .unwrap();
    photon_ok(&[
        "reference",
        s(&d.join("box.xml")),
        "-o",
        s(&d.join("box.exr")),
        "-D",
        "res=16",
        "--spp",
        "4",
    ]);
    let (scene, out) = (d.join("box.xml"), d.join("out"));
    let v = photon_json(&["check", s(&scene), "--references", s(&d), "--out", s(&out)]);
    let sc = &v["scenes"][0];
    assert_eq!(sc["integrator"], "sppm", "{sc}");
    assert_eq!(sc["pass"], true, "{sc}");
}
