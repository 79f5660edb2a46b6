//! The image is the largest thing on screen: at 1280 × 800 with default settings it is drawn
//! at least 440 px tall beside the 3D view, and in the corner demo (panels folded) at least
//! 560 px; the inspector's breakdown goes to the clipboard with *copy* and Ctrl+C.

use egui_kittest::kittest::Queryable;
use egui_kittest::{Harness, SnapshotOptions};
use photon_app::{PhotonApp, Placement};

mod common;
use common::{harness_with, inspect_pixel, open_corner_demo, wait};

/// The default scene with fewer photons and samples, so a debug build renders it in seconds.
fn harness() -> Harness<'static, PhotonApp> {
    harness_with(None, |app| {
        let scene = app.scene_mut().expect("the default scene loads");
        scene.settings.global_photons = 50_000;
        scene.settings.caustic_photons = 10_000;
        scene.spp = 1;
    })
}

/// The image's drawn height, after a frame or two for the panels to settle.
fn image_height(h: &mut Harness<'_, PhotonApp>) -> f32 {
    h.run();
    h.state().image_rect().expect("the image is drawn").height()
}

/// Text fields show paths that depend on the checkout; timings change from run to run.
fn snapshot(h: &mut Harness<'_, PhotonApp>, name: &str) {
    let masked: Vec<egui::Rect> = h
        .query_all_by_role(egui::accesskit::Role::TextInput)
        .map(|n| n.rect())
        .chain(["passes,", ", kd-trees"].iter().flat_map(|t| {
            h.query_all_by_label_contains(t)
                .map(|n| n.rect())
                .collect::<Vec<_>>()
        }))
        .collect();
    for r in masked {
        h.mask(r);
    }
    h.snapshot_options(name, &SnapshotOptions::new().max_failed_pixels(400));
}

#[test]
fn the_image_is_drawn_large_beside_the_3d_view() {
    let mut h = harness();
    wait(&mut h);
    assert_eq!(h.state().placement(), Placement::Beside);
    let beside = image_height(&mut h);
    let image = h.state().image_rect().unwrap();
    snapshot(&mut h, "layout_beside");
    assert!(beside >= 440.0, "the image is drawn {beside} px tall");
    // Hidden, the image takes the whole room (less the tools' bar below it); below the image,
    // as the 3D view once was, it is drawn smaller.
    h.state_mut().set_placement(Placement::Hidden);
    let hidden = image_height(&mut h);
    assert!(hidden >= 440.0, "hidden: {hidden} px");
    h.state_mut().set_placement(Placement::Below);
    let below = image_height(&mut h);
    assert!(below < beside, "below {below} vs beside {beside}");
    assert!(image.width() >= 440.0, "{image:?}");
}

#[test]
fn the_corner_demo_gives_the_image_the_room() {
    let mut h = harness();
    open_corner_demo(&mut h);
    let first = image_height(&mut h);
    assert!(
        first >= 560.0,
        "slide 1: the image is drawn {first} px tall"
    );
    // The pixel slide: the inspector stays folded (a toggle in the bar unfolds it).
    h.get_by_label("next >").click();
    wait(&mut h);
    assert!(h.state().inspection().is_some());
    let second = image_height(&mut h);
    assert!(
        second >= 560.0,
        "slide 2: the image is drawn {second} px tall"
    );
    snapshot(&mut h, "layout_demo");
    h.get_by_label("inspector").click();
    h.run();
    h.get_by_label_contains("value as rendered");
    // The side-by-side before/after (slide 5) gives its three images the whole width.
    for _ in 0..3 {
        h.get_by_label("next >").click();
        wait(&mut h);
    }
    assert_eq!(h.state().demo_slide(), Some((4, 8)));
    h.run();
    let each = h.state().image_rect().expect("the images are drawn");
    assert!(
        each.width() >= 380.0,
        "slide 5: each image is {} px wide",
        each.width()
    );
    snapshot(&mut h, "layout_demo_side_by_side");
}

/// The copied text of the last frame's clipboard commands.
fn copied(h: &Harness<'_, PhotonApp>) -> Vec<String> {
    h.output()
        .platform_output
        .commands
        .iter()
        .filter_map(|c| match c {
            egui::OutputCommand::CopyText(t) => Some(t.clone()),
            _ => None,
        })
        .collect()
}

#[test]
fn the_inspectors_breakdown_is_copied_to_the_clipboard() {
    let mut h = harness();
    wait(&mut h);
    let ins = inspect_pixel(&mut h, (100, 90));
    let text = h.state().inspector_text().to_string();
    assert!(text.starts_with("pixel 100, 90\n"), "{text}");
    // Every line the panel shows, the estimates' breakdown included.
    let v = ins.value;
    assert!(
        text.contains(&format!(
            "value as rendered: {:.4} {:.4} {:.4}",
            v.x, v.y, v.z
        )),
        "{text}"
    );
    assert!(
        text.contains("k found ") && text.contains("  both  "),
        "{text}"
    );
    // Ctrl+C (egui's copy event) with no text field focused copies the breakdown.
    h.event(egui::Event::Copy);
    h.step();
    assert_eq!(copied(&h), std::slice::from_ref(&text));
    h.step();
    assert!(copied(&h).is_empty(), "copied once");
    // So does the panel's *copy* button.
    h.get_by_label("copy").click();
    let mut got = Vec::new();
    for _ in 0..3 {
        h.step();
        got.extend(copied(&h));
    }
    assert_eq!(got, [text]);
}
