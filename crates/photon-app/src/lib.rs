//! photon-app: the visual debugger. This first part opens a scene, renders it progressively on
//! worker threads and shows the image with the photon settings beside it; the 3D view, the
//! pixel inspector and the before/after panels build on the same job/update plumbing.
//!
//! The UI thread never waits on rendering: a [`worker::RenderJob`] runs on its own thread and
//! streams [`worker::Update`]s through a bounded channel.

mod app;
mod browser;
pub mod persist;
pub mod view3d;
pub mod worker;

pub use app::{Compare, CompareView, PhotonApp, heat_map};

use std::path::PathBuf;

/// Opens the app window on `scene` (the built-in default scene if `None`).
pub fn run(scene: Option<PathBuf>) -> Result<(), String> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("photon"),
        ..Default::default()
    };
    eframe::run_native(
        "photon",
        options,
        Box::new(move |cc| Ok(Box::new(PhotonApp::new(cc, scene)))),
    )
    .map_err(|e| format!("cannot open the app window: {e}"))
}
