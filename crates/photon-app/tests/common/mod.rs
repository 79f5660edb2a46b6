//! Driving the app in egui_kittest: waiting for its renders and clicking, shared by the UI
//! tests and the example that makes the book's inspector figures.

use egui_kittest::Harness;
use photon_app::PhotonApp;
use std::time::{Duration, Instant};

/// Steps the UI until every render has finished.
pub fn wait(h: &mut Harness<'_, PhotonApp>) {
    h.step();
    // A click's effect (a demo slide, a restart) may only start a render a frame or two
    // later, after the first idle check: run the frames and look again until it stays idle.
    loop {
        step_until(h, 300, "render did not finish", |app| app.is_idle());
        h.run();
        if h.state().is_idle() {
            break;
        }
    }
}

/// Steps the UI every 20 ms until `done` holds for the app, failing with `what` after
/// `seconds`.
pub fn step_until(
    h: &mut Harness<'_, PhotonApp>,
    seconds: u64,
    what: &str,
    done: impl Fn(&PhotonApp) -> bool,
) {
    let t0 = Instant::now();
    while !done(h.state()) {
        assert!(t0.elapsed() < Duration::from_secs(seconds), "{what}");
        std::thread::sleep(Duration::from_millis(20));
        h.step();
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
