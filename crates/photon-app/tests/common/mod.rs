//! Driving the app in egui_kittest: waiting for its renders and clicking, shared by the UI
//! tests and the example that makes the book's inspector figures.

use egui_kittest::Harness;
use photon_app::PhotonApp;
use std::time::{Duration, Instant};

/// Steps the UI until every render has finished.
pub fn wait(h: &mut Harness<'_, PhotonApp>) {
    let t0 = Instant::now();
    h.step();
    // A click's effect (a demo slide, a restart) may only start a render a frame or two
    // later, after the first idle check: run the frames and look again until it stays idle.
    loop {
        while !h.state().is_idle() {
            assert!(
                t0.elapsed() < Duration::from_secs(300),
                "render did not finish"
            );
            std::thread::sleep(Duration::from_millis(20));
            h.step();
        }
        h.run();
        if h.state().is_idle() {
            break;
        }
    }
}

pub fn click_at(h: &mut Harness<'_, PhotonApp>, pos: egui::Pos2) {
    h.hover_at(pos);
    h.step();
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
        h.step();
    }
    h.run();
}
