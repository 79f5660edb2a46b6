//! The pixel inspector reports the core's own estimate for the pixel, with its breakdown (that
//! its value and components equal the render's for every scene and mode is checked in
//! tests/inspector_agrees.rs).

use photon_core::World;
use photon_core::integrator::photon_mapper::photon_pass;
use photon_core::observe::NoObserver;
use photon_core::photon::MapKind;
use photon_core::render::inspect::{EyeSamples, inspect_pixel};
use photon_core::render::{NoProgress, RenderStats};
use std::path::Path;

#[test]
fn inspector_breaks_down_the_estimate_at_a_pixel() {
    let mut scene =
        photon_scene::load_str(photon_scene::DEFAULT_SCENE, "default", Path::new("."), &[])
            .unwrap();
    scene.settings.global_photons = 100_000;
    scene.settings.caustic_photons = 20_000;
    let world = World::new(scene);
    let maps = photon_pass(
        &world,
        &NoObserver,
        &NoProgress,
        &mut RenderStats::default(),
    );
    // The back wall, left of the mirror sphere's reflection: one diffuse hit.
    let samples = EyeSamples::render(&world, 4);
    let ins = inspect_pixel(&world, &maps, (64, 64), (20, 20), &samples);
    assert_eq!(ins.hits.len(), 1, "{:?}", ins.hits);
    assert_eq!(
        (ins.hits[0].shape.as_str(), ins.hits[0].event),
        ("back", "shade")
    );
    assert!(ins.direct.max_element() > 0.0);
    let indirect = ins
        .estimates
        .iter()
        .find(|e| e.map == MapKind::Global)
        .unwrap();
    assert_eq!(indirect.found, world.scene.settings.lookup_size);
    assert!(
        indirect.visited >= indirect.candidates && indirect.candidates >= indirect.found as u64
    );
    // The scene uses neither the filter nor the corner fix: the estimate is the "neither"
    // variant (to rounding: the render's search started from the previous pixel's radius, so
    // the same photons came in another order).
    let d = (indirect.value - indirect.variants[0]).abs().max_element();
    assert!(d <= 1e-6 * indirect.value.max_element(), "{d}");
    assert!(indirect.variants[0] != indirect.variants[3]);
    // Through the glass sphere: refractions first, then the shaded surface.
    let through = inspect_pixel(&world, &maps, (64, 64), (45, 43), &samples);
    assert!(
        through.hits.iter().any(|h| h.event == "refract"),
        "{:?}",
        through.hits
    );
    assert_eq!(through.hits.last().unwrap().event, "shade");
}

fn scene(name: &str, defines: &[(&str, &str)]) -> World {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name);
    let d: Vec<(String, String)> = defines
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    World::new(photon_scene::load_file(&path, &d).unwrap())
}

/// Through haze the inspector shows the render's own march along the pixel's ray: its steps,
/// with single and multiple scattering and volume caustics, and the shaded surface behind them.
#[test]
fn inspector_breaks_down_the_light_scattered_along_the_ray() {
    // The second pixel looks through the volume caustic under the glass sphere.
    for (name, pixel, photons, caustic) in [
        ("smoke-cornell.xml", (20, 24), "200000", false),
        ("volume-caustic.xml", (32, 40), "100000", true),
    ] {
        let world = scene(name, &[("photons", photons)]);
        let maps = photon_pass(
            &world,
            &NoObserver,
            &NoProgress,
            &mut RenderStats::default(),
        );
        let ins = inspect_pixel(
            &world,
            &maps,
            (64, 64),
            pixel,
            &EyeSamples::render(&world, 4),
        );
        assert!(!ins.media.is_empty(), "{name}: no medium on the ray");
        for seg in &ins.media {
            let n = seg.steps.len();
            assert!(n > 1 && (seg.step * n as f32 - seg.length).abs() < 1e-3 * seg.length);
            // Transmittance falls along the segment.
            assert!(
                seg.steps
                    .windows(2)
                    .all(|w| w[1].transmittance.x <= w[0].transmittance.x)
            );
        }
        let sum = |f: fn(&photon_core::render::inspect::MediumReport) -> photon_core::math::Rgb| {
            ins.media.iter().map(|s| f(s).element_sum()).sum::<f32>()
        };
        let (single, multiple) = (sum(|s| s.single()), sum(|s| s.multiple()));
        assert!(
            single > 0.0 && multiple > 0.0,
            "{name}: {single} {multiple}"
        );
        assert_eq!(
            sum(|s| s.caustic()) > 0.1 * (single + multiple),
            caustic,
            "{name}"
        );
        assert_eq!(ins.hits.last().map(|h| h.event), Some("shade"), "{name}");
        assert!(
            ins.surface_transmittance.x < 1.0,
            "{name}: the haze attenuates"
        );
    }
}
