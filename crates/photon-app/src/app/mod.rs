//! The window: parameters on the left, the image (or an A/B comparison) in the middle, the 3D
//! view below it and the pixel inspector on the right.
//!
//! | part | file |
//! |---|---|
//! | the app's state, loading, the render streams' jobs, the frame | `mod.rs` |
//! | the render jobs behind the image, their textures | `jobs.rs` |
//! | scenes, the reference, saved images and screenshots | `files.rs` |
//! | the parameter panel | `settings_panel.rs` |
//! | the image panel and its comparisons | `image_panel.rs` |
//! | the pixel inspector's panel | `inspector_panel.rs` |
//! | the before/after remedies | `remedy.rs` |
//! | one render stream and its updates | `stream.rs` |
//! | presenting a teaching demo | `slides.rs` |
//! | images as textures, heat maps | `textures.rs` |

mod commands;
mod files;
mod image_panel;
mod inspector_panel;
mod jobs;
mod layout;
mod radius_view;
mod remedy;
mod settings_panel;
mod slides;
mod stream;
mod textures;

pub use layout::Placement;
pub use remedy::{Compare, Remedy};
pub use textures::heat_map;

use crate::browser::Browser;
use crate::controls;
use crate::persist::Saved;
use crate::view3d::View3d;
use crate::view3d::gpu::Gpu3d;
use crate::worker::{self, JobOptions, RenderJob, ThreadCount};
use photon_core::World;
use photon_core::image::Image;
use photon_core::photon::{MapKind, PhotonMaps};
use photon_core::render::RenderStats;
use photon_core::render::inspect::{
    EyeSamples, PixelInspection, inspect_pixel, inspect_sppm_pixel,
};
use photon_core::sampler::SamplerKind;
use photon_core::scene::{Component, FilterKind, GatherShape, PhotonSettings, Scene, schema};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use stream::Stream;
use textures::texture;

/// The guards the app loads and renders under (`photon --allow-outside-paths --memory-limit …
/// view`), set once before the app starts.
static LOAD_OPTIONS: std::sync::OnceLock<photon_scene::LoadOptions> = std::sync::OnceLock::new();

/// Sets the guards every scene the app opens is loaded with (and the memory limit its renders
/// are checked against); the first call wins. Without it, the defaults: mesh files only inside
/// the scene's folder, half of physical memory (or `PHOTON_MEMORY_LIMIT`).
pub fn set_load_options(opts: photon_scene::LoadOptions) {
    let _ = LOAD_OPTIONS.set(opts);
}

/// The guards set by [`set_load_options`], or the defaults.
pub(crate) fn load_options() -> photon_scene::LoadOptions {
    LOAD_OPTIONS.get().cloned().unwrap_or_default()
}

/// Why final gathering and SPPM are greyed out for a scene with a medium.
const NOT_WITH_MEDIA: &str = "not available with participating media yet: \
     final gathering and SPPM do not follow light through a medium (the command line refuses them)";

/// How two images are shown side by side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompareView {
    /// One image, A left of the split line and B right of it.
    Split,
    /// A, B and their difference next to each other.
    SideBySide,
}

/// Photon maps traced for a scene, reusable while only estimate settings change.
struct Prepared {
    serial: u64,
    world: Arc<World>,
    maps: Arc<PhotonMaps>,
    stats: RenderStats,
}

/// The photon app.
pub struct PhotonApp {
    pub(crate) scene_path: Option<PathBuf>,
    pub(crate) scene: Option<Scene>,
    /// Bumped whenever a scene is loaded: photon maps are reused only within one.
    serial: u64,
    /// The last scene error (file:line:col and what was wrong); the previous scene stays loaded.
    error: Option<String>,
    pub(crate) component: Component,
    pub(crate) exposure: f32,
    pub(crate) zoom: f32,
    /// Zoom to fit the panel (until the zoom slider is moved).
    fit: bool,
    path_input: String,
    main: Stream,
    other: Stream,
    /// The other stream's scene, started once the main stream's photon maps are ready.
    pending_other: Option<Scene>,
    compare: Compare,
    compare_view: CompareView,
    split: f32,
    pinned: Option<PhotonSettings>,
    /// The remedy the before/after menu shows.
    remedy: Remedy,
    diff_texture: Option<egui::TextureHandle>,
    prepared: Option<Prepared>,
    inspection: Option<PixelInspection>,
    /// Which estimate's gather sphere the 3D view shows (index into the inspection's estimates).
    sphere_of: MapKind,
    pub(crate) view3d: View3d,
    has_3d: bool,
    started: bool,
    reference_input: String,
    reference: Option<Image>,
    reference_error: Option<String>,
    heatmap: bool,
    heat_texture: Option<egui::TextureHandle>,
    /// The radius heat map.
    radius: radius_view::RadiusView,
    pub(crate) save_input: String,
    /// This app's render threads still running.
    threads: ThreadCount,
    /// The next render panics on purpose ([`PhotonApp::inject_render_failure`]).
    inject_failure: bool,
    status: Option<String>,
    browser: Option<(Browser, bool)>,
    /// Stepping through the algorithm.
    stepper: crate::stepper::ui::Stepper,
    /// The charts window.
    charts: crate::charts::Charts,
    /// The sampler comparison window.
    samplers: crate::samplers::SamplerPatterns,
    /// The teaching demo being presented, and its current slide.
    demo: Option<(crate::demo::Demo, usize)>,
    /// Deferred work: slides to set up, pixels to inspect once rendered, … (see [`commands`]).
    commands: Vec<commands::Command>,
    /// The (recording, step) the 3D overlay shows.
    step_shown: Option<(u64, usize)>,
    /// Where the (main) image was drawn last frame, and its zoom: pixel (x, y) is at
    /// `min + (x + ½, y + ½) × zoom`.
    image_rect: Option<egui::Rect>,
    /// The pixel inspector's breakdown as text, as last drawn (what *copy* and Ctrl+C copy).
    inspector_text: String,
    /// The inspector's *copy* was clicked: copy once its text of this frame is complete.
    copy_requested: bool,
    /// Where the 3D view sits beside the image, and which panels a demo shows.
    layout: layout::Layout,
}

impl PhotonApp {
    /// Creates the app in eframe: registers the 3D view's GPU resources and restores the
    /// settings of the last run (unless a scene was given on the command line).
    pub fn new(cc: &eframe::CreationContext<'_>, scene: Option<PathBuf>) -> Self {
        let has_3d = match &cc.wgpu_render_state {
            Some(rs) => {
                Gpu3d::register(rs);
                true
            }
            None => false,
        };
        let saved = cc
            .storage
            .and_then(|s| s.get_string(crate::persist::KEY))
            .map(|s| Saved::parse(&s));
        Self::with_options(scene, has_3d, saved)
    }

    /// Creates the app without eframe (tests drive it through `egui_kittest`): `has_3d` says
    /// whether [`Gpu3d`] was registered with the renderer; `saved` restores settings.
    pub fn with_options(scene: Option<PathBuf>, has_3d: bool, saved: Option<Saved>) -> Self {
        let mut app = Self {
            scene_path: None,
            scene: None,
            serial: 0,
            error: None,
            component: Component::All,
            exposure: 0.0,
            zoom: 1.5,
            fit: true,
            path_input: String::new(),
            main: Stream::default(),
            other: Stream::default(),
            pending_other: None,
            compare: Compare::Off,
            compare_view: CompareView::Split,
            split: 0.5,
            pinned: None,
            remedy: Remedy::FinalGather,
            diff_texture: None,
            prepared: None,
            inspection: None,
            sphere_of: MapKind::Global,
            view3d: View3d::default(),
            has_3d,
            started: false,
            reference_input: String::new(),
            reference: None,
            reference_error: None,
            heatmap: false,
            heat_texture: None,
            radius: Default::default(),
            save_input: "photon.png".into(),
            threads: ThreadCount::default(),
            inject_failure: false,
            status: None,
            browser: None,
            image_rect: None,
            inspector_text: String::new(),
            copy_requested: false,
            layout: Default::default(),
            stepper: Default::default(),
            step_shown: None,
            charts: Default::default(),
            samplers: Default::default(),
            demo: None,
            commands: Vec::new(),
        };
        // A scene on the command line wins over the one of the last run.
        let scene = scene.or_else(|| saved.as_ref().and_then(|s| s.scene.clone()));
        app.path_input = scene
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        app.load(scene.as_deref());
        if app.scene.is_none() {
            // A bad scene: show its error over the default scene.
            let error = app.error.take();
            app.load(None);
            app.error = error;
        }
        if let Some(s) = &saved {
            let refused = s.apply(&mut app);
            if !refused.is_empty() && app.error.is_none() {
                app.error = Some(format!(
                    "saved settings not restored: {}",
                    refused.join("; ")
                ));
            }
        }
        app
    }

    /// The loaded scene (tests lower its sample count before the first frame).
    pub fn scene_mut(&mut self) -> Option<&mut Scene> {
        self.scene.as_mut()
    }

    /// The current scene file (`None`: the built-in default scene).
    pub fn scene_path(&self) -> Option<&Path> {
        self.scene_path.as_deref()
    }

    /// The last scene error shown.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// Why the last render failed, if it did (the main image's, else the compared one's).
    pub fn render_failure(&self) -> Option<&str> {
        self.main.failed.as_deref().or(self.other.failed.as_deref())
    }

    /// Render threads of this app still running (cancelled ones end at their next pass).
    pub fn render_threads_alive(&self) -> usize {
        self.threads.alive()
    }

    /// For tests of the app's recovery: the next render's worker panics after its photon pass,
    /// as a bug would; the app must catch it, say so and stay usable.
    pub fn inject_render_failure(&mut self) {
        self.inject_failure = true;
    }

    /// True once every running render has delivered all its passes (or failed).
    pub fn is_idle(&self) -> bool {
        self.started
            && self.main.finished()
            && self.pending_other.is_none()
            && (self.compare == Compare::Off || self.other.finished())
    }

    /// The main image and the compared one, when both are there.
    pub fn images(&self) -> (Option<&Image>, Option<&Image>) {
        (self.main.image.as_ref(), self.other.image.as_ref())
    }

    /// The world and photon maps of the main render.
    pub fn prepared(&self) -> Option<(&Arc<World>, &Arc<PhotonMaps>)> {
        self.prepared.as_ref().map(|p| (&p.world, &p.maps))
    }

    /// True if the last main render re-estimated over photon maps it did not trace.
    pub fn reused_maps(&self) -> bool {
        self.main.reused
    }

    /// The radius heat map of the render on show, once made (see [`PhotonApp::show_radius_map`]).
    pub fn radius_map(&self) -> Option<&photon_core::render::radius_map::RadiusMap> {
        let p = self.prepared.as_ref()?;
        self.radius.map_for(&p.world)
    }

    /// Shows the radius heat map in place of the image (or the image again).
    pub fn show_radius_map(&mut self, on: bool) {
        self.radius.on = on;
    }

    /// The pixel inspector's current report.
    pub fn inspection(&self) -> Option<&PixelInspection> {
        self.inspection.as_ref()
    }

    /// The 3D view's state.
    pub fn view3d(&self) -> &View3d {
        &self.view3d
    }

    /// The stepper.
    pub fn stepper(&self) -> &crate::stepper::ui::Stepper {
        &self.stepper
    }

    /// The charts.
    pub fn charts(&self) -> &crate::charts::Charts {
        &self.charts
    }

    /// The charts, to change.
    pub fn charts_mut(&mut self) -> &mut crate::charts::Charts {
        &mut self.charts
    }

    /// The sampler comparison window.
    pub fn samplers(&self) -> &crate::samplers::SamplerPatterns {
        &self.samplers
    }

    /// The sampler comparison window, to open or change.
    pub fn samplers_mut(&mut self) -> &mut crate::samplers::SamplerPatterns {
        &mut self.samplers
    }

    /// The stepper, to change.
    pub fn stepper_mut(&mut self) -> &mut crate::stepper::ui::Stepper {
        &mut self.stepper
    }

    /// The 3D view's state, to change.
    pub fn view3d_mut(&mut self) -> &mut View3d {
        &mut self.view3d
    }

    /// The pixel inspector's breakdown as the text *copy* and Ctrl+C put on the clipboard
    /// (empty when no pixel is inspected).
    pub fn inspector_text(&self) -> &str {
        if self.inspection.is_some() {
            &self.inspector_text
        } else {
            ""
        }
    }

    /// Where the image was drawn in the last frame (screen points).
    pub fn image_rect(&self) -> Option<egui::Rect> {
        self.image_rect
    }

    /// The current zoom: screen points per image pixel.
    pub fn zoom(&self) -> f32 {
        self.zoom
    }

    fn inspect(&mut self, px: u32, py: u32) {
        // The film's size, not the image's: right after a restart there is no image yet, but
        // the inspection must already follow the new settings.
        let Some(p) = &self.prepared else {
            return;
        };
        let (w, h) = (p.world.scene.film.width, p.world.scene.film.height);
        let ins = match &self.main.sppm {
            // Progressive photon mapping: the render's own pixel state after its last pass.
            Some(sppm) if p.world.scene.settings.sppm_passes > 0 => {
                match inspect_sppm_pixel(sppm, w, (px, py)) {
                    Some(ins) => ins,
                    None => return,
                }
            }
            // The passes shown so far, replayed exactly as the worker rendered them.
            _ => {
                let samples = EyeSamples {
                    seed: worker::eye_seed(&p.world.scene.settings),
                    spp: 1,
                    passes: self.main.progress.0.max(1),
                };
                inspect_pixel(&p.world, &p.maps, (w, h), (px, py), &samples)
            }
        };
        let sphere = ins
            .estimates
            .iter()
            .find(|e| e.map == self.sphere_of)
            .or(ins.estimates.first())
            .map(|e| e.sphere.clone());
        self.view3d.set_sphere(sphere);
        self.inspection = Some(ins);
    }

    /// Draws the whole UI into `ui` (the eframe app and the UI tests both call this).
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.run_commands(&ctx);
        if !self.started {
            self.start(&ctx);
        }
        // A file dropped on the window: a scene (.xml) is opened, an image becomes the reference.
        let dropped: Option<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .find_map(|f| (!f.path().as_os_str().is_empty()).then(|| f.path().to_path_buf()))
        });
        if let Some(p) = dropped {
            let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
            if ext.eq_ignore_ascii_case("demo") {
                self.open_demo(&p);
            } else if ext.eq_ignore_ascii_case("exr") || ext.eq_ignore_ascii_case("png") {
                self.reference_input = p.display().to_string();
                self.load_reference();
            } else {
                self.path_input = p.display().to_string();
                self.open(Some(&p), &ctx);
            }
        }
        if let Some((b, is_demo)) = &mut self.browser {
            let is_demo = *is_demo;
            match b.show(&ctx) {
                Some(Some(p)) if is_demo => {
                    self.browser = None;
                    self.open_demo(&p);
                }
                Some(Some(p)) => {
                    self.browser = None;
                    self.path_input = p.display().to_string();
                    self.open(Some(&p), &ctx);
                }
                Some(None) => self.browser = None,
                None => {}
            }
        }
        self.poll(&ctx);
        self.run_commands(&ctx);
        self.demo_bar(ui);
        self.panels(ui);
    }

    /// The stepper window, and keeping its recording and 3D overlay up to date.
    fn stepper_window(&mut self, ctx: &egui::Context) {
        if !self.stepper.open {
            if self.stepper.timeline.is_some() {
                self.view3d.set_step_overlay(None);
                self.stepper.timeline = None;
                self.stepper.rerecord();
                self.step_shown = None;
            }
            return;
        }
        // Recorded once an image shows (the steps are about the render on screen).
        if let (Some(p), Some(_)) = (&self.prepared, &self.main.image) {
            self.stepper
                .update(&p.world, &p.maps, self.inspection.as_ref());
        }
        let mut open = true;
        egui::Window::new("Step through the algorithm")
            .open(&mut open)
            .default_width(560.0)
            .default_pos([300.0, 60.0])
            .show(ctx, |ui| {
                self.stepper.ui(ui);
            });
        if !open {
            self.stepper.open = false;
        }
        let dt = ctx.input(|i| i.stable_dt).min(0.1);
        self.stepper.tick(dt);
        if self.stepper.playing {
            ctx.request_repaint();
        }
        let shown = (self.stepper.generation, self.stepper.index);
        if self.step_shown != Some(shown) {
            self.step_shown = Some(shown);
            let v = self.stepper.overlay(self.view3d.scene_size());
            self.view3d.set_step_overlay(Some(&v));
        }
    }

    /// The settings to keep for the next run.
    pub fn saved(&self) -> Saved {
        Saved::of(self)
    }
}

impl eframe::App for PhotonApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.show(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        storage.set_string(crate::persist::KEY, self.saved().to_string());
    }

    /// Often: a change is saved within seconds even if the window is never closed normally
    /// (the settings are a few hundred bytes).
    fn auto_save_interval(&self) -> std::time::Duration {
        std::time::Duration::from_secs(2)
    }
}

/// A tool window (charts, sampler patterns) titled `title`, closed through `open`, first
/// shown `size` points large at `pos`, its contents scrolling.
fn tool_window<'a>(
    title: &str,
    open: &'a mut bool,
    size: [f32; 2],
    pos: [f32; 2],
) -> egui::Window<'a> {
    egui::Window::new(title)
        .open(open)
        .default_width(size[0])
        .default_height(size[1])
        .default_pos(pos)
        .vscroll(true)
}
