//! The pixel inspector reports the core's own estimate for the pixel, with its breakdown.

use photon_core::World;
use photon_core::observe::NoObserver;
use photon_core::photon::MapKind;
use photon_core::render::inspect::inspect_pixel;
use photon_core::render::{NoProgress, RenderStats, photon_pass};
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
    let ins = inspect_pixel(&world, &maps, 64, 64, 20, 20);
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
    // The scene uses the cone filter and the corner fix: the estimate is the "both" variant.
    assert_eq!(indirect.value, indirect.variants[3]);
    assert!(indirect.variants[0] != indirect.variants[3]);
    // Through the glass sphere: refractions first, then the shaded surface.
    let through = inspect_pixel(&world, &maps, 64, 64, 45, 43);
    assert!(
        through.hits.iter().any(|h| h.event == "refract"),
        "{:?}",
        through.hits
    );
    assert_eq!(through.hits.last().unwrap().event, "shade");
}
