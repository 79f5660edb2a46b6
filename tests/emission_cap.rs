//! The emission cap: a map whose lights barely reach what stores photons stops at
//! `emission_cap × target` paths, in bounded time, says why, and reports its counts.

mod common;
use common::*;

const SCENE: &str = "tests/data/scenes/blocked-light.xml";

#[test]
fn an_almost_blocked_light_stops_at_the_cap_with_the_counts_and_the_reason() {
    let d = tmp("emission-cap");
    let out = d.join("blocked.exr");
    let v = photon_json(&["render", SCENE, "-o", s(&out)]);
    let g = &v["photons"]["global"];
    let (emitted, stored) = (
        g["emitted"].as_u64().unwrap(),
        g["stored"].as_u64().unwrap(),
    );
    assert_eq!(g["capped"], true, "{v}");
    // 2000 photons asked for × the default cap of 500 paths each, give or take the last
    // round of batches the tracer runs in parallel.
    let cap = v["settings"]["emission_cap"].as_u64().unwrap();
    assert_eq!(cap, 500);
    assert!((1_000_000..1_100_000).contains(&emitted), "{emitted} paths");
    // About 1 path in 1800 stores a photon here: far fewer than asked, but some.
    assert!(stored > 100 && stored < 2000, "{stored} stored");
    let w = v["warnings"][0].as_str().unwrap();
    assert!(
        w.contains("emission cap") && w.contains(&format!("{emitted} paths")),
        "{w}"
    );
    assert!(w.contains(&format!("stored {stored} of its 2000")), "{w}");
    // Text mode warns too.
    let o = photon(&["render", SCENE, "-o", s(&d.join("b.exr"))]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("warning: the global map stopped at its emission cap"),
        "{err}"
    );
}

#[test]
fn a_higher_cap_traces_on_to_the_target() {
    let d = tmp("emission-cap-high");
    let v = photon_json(&[
        "render",
        SCENE,
        "-o",
        s(&d.join("b.exr")),
        "--emission-cap",
        "20000",
        "--photons",
        "500",
    ]);
    let g = &v["photons"]["global"];
    assert_eq!(
        (g["capped"].as_bool(), g["stored"].as_u64()),
        (Some(false), Some(500)),
        "{v}"
    );
    assert!(v["warnings"].as_array().unwrap().is_empty());
    // photon info states the cap and what it allows.
    let i = photon_json(&["info", SCENE]);
    assert_eq!(i["maps"]["emission_cap"], 500);
    assert_eq!(i["maps"]["global"]["max_paths"], 1_000_000);
}
