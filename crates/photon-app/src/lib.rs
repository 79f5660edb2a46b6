//! photon-app: the visual debugger. It renders a scene progressively beside its settings, shows
//! the photon pass in 3D ([`view3d`]: photons, paths, kd-tree cells, the selected pixel's gather
//! sphere), breaks one pixel's estimate down, and compares two settings (before/after the corner
//! fix, or any A/B) with a split slider and their difference. Everything shown comes from
//! photon-core's own code and data; nothing here re-implements an algorithm.
//!
//! The UI thread never waits on rendering: a [`worker::RenderJob`] runs on its own thread and
//! streams [`worker::Update`]s through a bounded channel.

mod app;
mod browser;
pub mod charts;
pub mod controls;
pub mod demo;
pub mod persist;
pub mod samplers;
pub mod stepper;
pub mod view3d;
pub mod worker;

pub use app::{Compare, CompareView, PhotonApp, Placement, Remedy, heat_map, set_load_options};

use std::path::PathBuf;

/// Opens the app window on `scene` (the built-in default scene if `None`), with `reference`
/// as the image to compare against and `demo` as the teaching demo to present, if given.
pub fn run(
    scene: Option<PathBuf>,
    reference: Option<PathBuf>,
    demo: Option<PathBuf>,
) -> Result<(), String> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("photon"),
        ..Default::default()
    };
    eframe::run_native(
        "photon",
        options,
        Box::new(move |cc| {
            let mut app = PhotonApp::new(cc, scene);
            if let Some(r) = reference {
                app.set_reference(&r);
            }
            if let Some(d) = demo {
                app.open_demo(&d);
            }
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| format!("cannot open the app window: {e}"))
}
