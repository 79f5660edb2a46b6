//! The radius heat map shows, at each pixel, the gather radius the render's own indirect
//! estimate used there: the pixel inspector, replaying that pixel, reports the same radius,
//! and with the adaptive radius the map varies over the image.

mod common;

use common::{harness_with, inspect_pixel, step_until, wait};
use egui_kittest::kittest::Queryable;
use photon_core::photon::{MapKind, PathKind};
use std::path::Path;

#[test]
fn the_radius_heat_map_shows_the_radius_each_estimate_used() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/spot-corner.xml");
    let mut h = harness_with(Some(path), |app| {
        let scene = app.scene_mut().expect("spot-corner loads");
        scene.settings.global_photons = 50_000;
        scene.settings.adaptive_radius = true;
        scene.spp = 1;
        (scene.film.width, scene.film.height) = (64, 64);
    });
    wait(&mut h);
    h.state_mut().show_radius_map(true);
    step_until(&mut h, 120, "the radius map was not made", |app| {
        app.radius_map().is_some()
    });
    h.run();
    h.get_by_label_contains("(black) …");
    let map = h.state().radius_map().unwrap().clone();
    let (lo, hi) = map.range().expect("some pixel has an indirect estimate");
    assert!(hi > 1.5 * lo, "the adaptive radius varies: {lo} … {hi}");
    // A few pixels over the walls, the floor, the block and the spot: the inspector's indirect
    // estimate (the first sample's, as the map's) has the map's radius, bit for bit.
    for px in [(8, 8), (30, 20), (40, 50), (20, 44), (50, 30)] {
        let ins = inspect_pixel(&mut h, px);
        let e = ins
            .estimates
            .iter()
            .find(|e| e.map == MapKind::Global && e.query.kind == Some(PathKind::Indirect))
            .expect("an indirect estimate");
        assert_eq!(e.radius, map.at(px.0, px.1), "pixel {px:?}");
        let a = e
            .adaptive
            .expect("the adaptive radius's choice is reported");
        assert_eq!(a.r2.sqrt(), e.radius, "pixel {px:?}");
        h.get_by_label_contains("estimated bias");
    }
}
