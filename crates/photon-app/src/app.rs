//! The window: parameters on the left, the image (or an A/B comparison) in the middle, the 3D
//! view below it and the pixel inspector on the right.

use crate::browser::Browser;
use crate::persist::Saved;
use crate::view3d::View3d;
use crate::view3d::gpu::Gpu3d;
use crate::worker::{JobOptions, RenderJob, ThreadCount, Update};
use photon_core::World;
use photon_core::image::Image;
use photon_core::photon::{MapKind, PhotonMaps};
use photon_core::render::RenderStats;
use photon_core::render::inspect::{PixelInspection, inspect_pixel};
use photon_core::sampler::SamplerKind;
use photon_core::scene::{Component, FilterKind, GatherShape, PhotonSettings, Scene};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What the image panel compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compare {
    /// Just the image.
    Off,
    /// The same view with the corner fix flipped: before/after.
    CornerFix,
    /// The same view with another remedy flipped: before/after.
    Remedy(Remedy),
    /// Settings pinned earlier (A) against the current ones (B).
    Pinned,
}

/// The image-quality remedies a before/after comparison can flip with one click.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Remedy {
    /// Nothing ↔ the full corner fix: the cone filter, the corner fix (cos ≥ 0.9) and the
    /// boundary correction together, the book's corner table's headline comparison.
    FullCornerFix,
    /// No filter ↔ the cone filter.
    Filter,
    /// Sphere ↔ disc gather.
    Disc,
    /// Boundary correction off ↔ on.
    Boundary,
    /// Final gathering off ↔ 16 rays.
    FinalGather,
    /// Ordinary photon mapping ↔ 16 SPPM passes.
    Sppm,
    /// The scene's radius ↔ the automatic one.
    AutoRadius,
    /// Independent random numbers ↔ the Sobol sequence (the seed paper's "better generators
    /// of random numbers"); from Halton it goes to independent.
    LowDiscrepancy,
}

impl Remedy {
    /// Every remedy, in the menu's order.
    pub const ALL: [Remedy; 8] = [
        Remedy::FullCornerFix,
        Remedy::Filter,
        Remedy::Disc,
        Remedy::Boundary,
        Remedy::FinalGather,
        Remedy::Sppm,
        Remedy::AutoRadius,
        Remedy::LowDiscrepancy,
    ];

    /// The remedy a demo's `compare KEY` names (see `demo::REMEDIES`).
    pub fn from_key(key: &str) -> Option<Remedy> {
        Some(match key {
            "full-corner-fix" => Remedy::FullCornerFix,
            "cone-filter" => Remedy::Filter,
            "disc" => Remedy::Disc,
            "boundary-correction" => Remedy::Boundary,
            "final-gather" => Remedy::FinalGather,
            "sppm" => Remedy::Sppm,
            "auto-radius" => Remedy::AutoRadius,
            "sobol" => Remedy::LowDiscrepancy,
            _ => return None,
        })
    }

    /// The menu entry.
    pub fn name(self) -> &'static str {
        match self {
            Remedy::FullCornerFix => "full corner fix (filter, exclusion, boundary)",
            Remedy::Filter => "cone filter",
            Remedy::Disc => "disc gather",
            Remedy::Boundary => "boundary correction",
            Remedy::FinalGather => "final gathering",
            Remedy::Sppm => "progressive (SPPM)",
            Remedy::AutoRadius => "automatic radius",
            Remedy::LowDiscrepancy => "low-discrepancy sampler (Sobol)",
        }
    }

    /// Whether `s` has this remedy on.
    pub fn is_on(self, s: &PhotonSettings) -> bool {
        match self {
            Remedy::FullCornerFix => {
                s.filter != FilterKind::None
                    && s.normal_exclusion.is_some()
                    && s.boundary_correction
            }
            Remedy::Filter => s.filter != FilterKind::None,
            Remedy::Disc => s.gather == GatherShape::Disc,
            Remedy::Boundary => s.boundary_correction,
            Remedy::FinalGather => s.final_gather > 0,
            Remedy::Sppm => s.sppm_passes > 0,
            Remedy::AutoRadius => s.auto_radius,
            Remedy::LowDiscrepancy => s.sampler != SamplerKind::Independent,
        }
    }

    /// `s` with this remedy switched the other way.
    pub fn flipped(self, s: &PhotonSettings) -> PhotonSettings {
        let mut f = s.clone();
        let on = self.is_on(s);
        match self {
            Remedy::FullCornerFix => {
                (f.filter, f.normal_exclusion, f.boundary_correction) = if on {
                    (FilterKind::None, None, false)
                } else {
                    (FilterKind::Cone { k: 1.1 }, Some(0.9), true)
                }
            }
            Remedy::Filter => {
                f.filter = if on {
                    FilterKind::None
                } else {
                    FilterKind::Cone { k: 1.1 }
                }
            }
            Remedy::Disc => {
                f.gather = if on {
                    GatherShape::Sphere
                } else {
                    GatherShape::Disc
                }
            }
            Remedy::Boundary => f.boundary_correction = !on,
            Remedy::FinalGather => f.final_gather = if on { 0 } else { 16 },
            Remedy::Sppm => f.sppm_passes = if on { 0 } else { 16 },
            Remedy::AutoRadius => f.auto_radius = !on,
            Remedy::LowDiscrepancy => {
                f.sampler = if on {
                    SamplerKind::Independent
                } else {
                    SamplerKind::Sobol
                }
            }
        }
        f
    }
}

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

/// One render stream: its job, latest image and texture.
#[derive(Default)]
struct Stream {
    job: Option<RenderJob>,
    image: Option<Image>,
    texture: Option<egui::TextureHandle>,
    progress: (u32, u32),
    elapsed_s: f64,
    stats: Option<RenderStats>,
    reused: bool,
    /// The settings it renders with.
    settings: Option<PhotonSettings>,
    /// Why the job failed, if it did (refused, or a panic on its thread, caught).
    failed: Option<String>,
}

/// A job's photon figures, world and maps, as its `Photons` update brought them.
type MapsArrived = (RenderStats, Arc<World>, Arc<PhotonMaps>);

impl Stream {
    /// True once its job has ended: finished, cancelled or failed.
    fn finished(&self) -> bool {
        self.job.is_none()
    }

    /// Takes the job's pending updates: keeps the newest image and the photon figures, ends
    /// the job when it says so. Returns the photon maps if they arrived, and whether a new image
    /// did.
    fn poll(&mut self) -> (Option<MapsArrived>, bool) {
        let (mut photons, mut new_image, mut finished) = (None, false, false);
        let Some(job) = &self.job else {
            return (None, false);
        };
        loop {
            let u = match job.updates.try_recv() {
                Ok(u) => u,
                Err(std::sync::mpsc::TryRecvError::Empty) => break,
                // The thread is gone without saying it finished: never wait for it.
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    if !finished {
                        self.failed.get_or_insert_with(|| {
                            "the render thread ended without finishing".into()
                        });
                    }
                    finished = true;
                    break;
                }
            };
            match u {
                Update::Photons {
                    stats,
                    world,
                    maps,
                    reused,
                } => {
                    self.stats = Some(stats.clone());
                    self.reused = reused;
                    photons = Some((stats, world, maps));
                }
                Update::Image {
                    image,
                    done,
                    total,
                    elapsed_s,
                } => {
                    self.progress = (done, total);
                    self.elapsed_s = elapsed_s;
                    self.image = Some(image);
                    self.texture = None;
                    new_image = true;
                }
                Update::Failed(why) => self.failed = Some(why),
                Update::Finished => finished = true,
            }
            if finished {
                break;
            }
        }
        if finished {
            self.job = None;
        }
        (photons, new_image)
    }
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
    /// A slide to set up at the next frame.
    pending_slide: Option<usize>,
    /// A pixel to inspect once its render's photon maps are there.
    pending_pixel: Option<(u32, u32)>,
    /// Focus the 3D view on the gather sphere (true) or go home (false) after that.
    pending_focus: Option<bool>,
    /// A saved camera to set once the scene is in the 3D view.
    pending_camera: Option<(glam::Vec3, f32, f32, f32)>,
    /// A stepper phase to jump to once recorded.
    pending_step: Option<crate::stepper::Phase>,
    /// Full screen to switch to at the next frame.
    want_fullscreen: Option<bool>,
    /// The (recording, step) the 3D overlay shows.
    step_shown: Option<(u64, usize)>,
    /// Where the (main) image was drawn last frame, and its zoom: pixel (x, y) is at
    /// `min + (x + ½, y + ½) × zoom`.
    image_rect: Option<egui::Rect>,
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
            save_input: "photon.png".into(),
            threads: ThreadCount::default(),
            inject_failure: false,
            status: None,
            browser: None,
            image_rect: None,
            stepper: Default::default(),
            step_shown: None,
            charts: Default::default(),
            samplers: Default::default(),
            demo: None,
            pending_slide: None,
            pending_pixel: None,
            pending_focus: None,
            pending_step: None,
            pending_camera: None,
            want_fullscreen: None,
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
            s.apply(&mut app);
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

    /// Opens a teaching demo: loads its scene and sets up its first slide, full screen.
    pub fn open_demo(&mut self, path: &Path) {
        match crate::demo::Demo::load(path) {
            Ok(d) => {
                let scene = d.scene.clone();
                self.load(Some(&scene));
                if self.error.is_some() {
                    return;
                }
                self.path_input = scene.display().to_string();
                self.demo = Some((d, 0));
                self.pending_slide = Some(0);
                self.want_fullscreen = Some(true);
                self.started = false;
            }
            Err(e) => self.error = Some(e),
        }
    }

    /// The demo slide shown (index) and the number of slides, while presenting.
    pub fn demo_slide(&self) -> Option<(usize, usize)> {
        self.demo.as_ref().map(|(d, i)| (*i, d.slides.len()))
    }

    /// The comparison shown.
    pub fn compare(&self) -> Compare {
        self.compare
    }

    /// Sets up slide `i` of the demo.
    fn apply_slide(&mut self, i: usize, ctx: &egui::Context) {
        use crate::demo::Action;
        let Some((demo, cur)) = &mut self.demo else {
            return;
        };
        let Some(slide) = demo.slides.get(i).cloned() else {
            return;
        };
        *cur = i;
        let mut restart = !self.started;
        for a in slide.actions {
            match a {
                Action::Set(name, value) => {
                    if let Some(s) = &mut self.scene {
                        let st = &mut s.settings;
                        let f = value.parse::<f32>().ok();
                        let n = value.parse::<usize>().ok();
                        match name.as_str() {
                            "normal_exclusion" => {
                                st.normal_exclusion = match value.as_str() {
                                    "off" => None,
                                    "on" => Some(0.9),
                                    _ => f.map(|c| c.clamp(0.0, 1.0)).or(st.normal_exclusion),
                                }
                            }
                            "k" => st.lookup_size = n.unwrap_or(st.lookup_size).max(1),
                            "radius" if value == "auto" => st.auto_radius = true,
                            "radius" => {
                                st.auto_radius = false;
                                st.global_lookup_radius =
                                    f.filter(|r| *r > 0.0).unwrap_or(st.global_lookup_radius)
                            }
                            "filter" => {
                                st.filter = photon_core::scene::FilterKind::parse(&value)
                                    .unwrap_or(st.filter)
                            }
                            "gather" => st.gather = GatherShape::parse(&value).unwrap_or(st.gather),
                            "boundary_correction" => {
                                st.boundary_correction = match value.as_str() {
                                    "on" => true,
                                    "off" => false,
                                    _ => st.boundary_correction,
                                }
                            }
                            "final_gather" => {
                                st.final_gather = n.map_or(st.final_gather, |v| v.min(1024) as u32)
                            }
                            "photons" => st.global_photons = n.unwrap_or(st.global_photons),
                            "caustic_photons" => {
                                st.caustic_photons = n.unwrap_or(st.caustic_photons)
                            }
                            "spp" => s.spp = n.map_or(s.spp, |n| n.clamp(1, 4096) as u32),
                            "sampler" => {
                                st.sampler = SamplerKind::parse(&value).unwrap_or(st.sampler)
                            }
                            _ => {}
                        }
                        restart = true;
                    }
                }
                Action::CompareRemedy(key) => {
                    if let Some(r) = Remedy::from_key(&key) {
                        let c = Compare::Remedy(r);
                        self.remedy = r;
                        if c != self.compare {
                            self.compare = c;
                            self.fit = true;
                            restart = true;
                        }
                    }
                }
                Action::CompareCornerFix(on) => {
                    let c = if on { Compare::CornerFix } else { Compare::Off };
                    if c != self.compare {
                        self.compare = c;
                        self.fit = true;
                        restart = true;
                    }
                }
                Action::SideBySide(on) => {
                    self.compare_view = if on {
                        CompareView::SideBySide
                    } else {
                        CompareView::Split
                    };
                    self.fit = true;
                }
                Action::Pixel(x, y) => self.pending_pixel = Some((x, y)),
                Action::FocusSphere(on) => self.pending_focus = Some(on),
                Action::Camera([x, y, z, yaw, pitch, d]) => {
                    self.pending_focus = None;
                    self.pending_camera = Some((glam::Vec3::new(x, y, z), yaw, pitch, d));
                }
                Action::Step(p) => {
                    self.stepper.open = p.is_some();
                    self.pending_step = p;
                }
                Action::KdDepth(d) => self.view3d.kd_depth = d,
                Action::Paths(n) => self.view3d.paths_shown = n,
                Action::Photons(n) => self.view3d.photons_shown = n,
                Action::Colour(c) => self.view3d.photon_color = c,
            }
        }
        if restart {
            self.start(ctx);
        }
    }

    /// The presenter's bar: the slide's title and caption, previous / next, end.
    fn demo_bar(&mut self, ui: &mut egui::Ui) {
        let Some((demo, i)) = &self.demo else { return };
        let (i, n) = (*i, demo.slides.len());
        let slide = demo.slides[i].clone();
        let mut go: Option<usize> = None;
        let mut end = false;
        let (next, prev, esc) = ui.input(|inp| {
            (
                inp.key_pressed(egui::Key::ArrowRight)
                    || inp.key_pressed(egui::Key::PageDown)
                    || inp.key_pressed(egui::Key::Space),
                inp.key_pressed(egui::Key::ArrowLeft) || inp.key_pressed(egui::Key::PageUp),
                inp.key_pressed(egui::Key::Escape),
            )
        });
        egui::Panel::top("demo").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.label(egui::RichText::new(&slide.title).size(26.0).strong());
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                    if ui.button("end demo").clicked() {
                        end = true;
                    }
                    if ui
                        .add_enabled(i + 1 < n, egui::Button::new("next >"))
                        .clicked()
                    {
                        go = Some(i + 1);
                    }
                    ui.label(format!("{} / {n}", i + 1));
                    if ui
                        .add_enabled(i > 0, egui::Button::new("< previous"))
                        .clicked()
                    {
                        go = Some(i - 1);
                    }
                });
            });
            ui.label(egui::RichText::new(&slide.text).size(17.0));
        });
        if next && i + 1 < n {
            go = Some(i + 1);
        }
        if prev && i > 0 {
            go = Some(i - 1);
        }
        if end || esc {
            self.demo = None;
            self.want_fullscreen = Some(false);
        } else if go.is_some() {
            self.pending_slide = go;
        }
    }

    /// Applies what a slide left pending once the render it needs is there.
    fn apply_pending(&mut self) {
        if let Some((x, y)) = self.pending_pixel
            && self.prepared.is_some()
            && self.main.image.is_some()
        {
            self.pending_pixel = None;
            self.inspect(x, y);
        }
        if self.pending_pixel.is_none()
            && let Some(on) = self.pending_focus
        {
            self.pending_focus = None;
            if on {
                self.view3d.focus_sphere();
            } else {
                self.view3d.home();
            }
        }
        // Only once this render's photon maps are in the 3D view (new maps reframe it).
        if self.main.stats.is_some()
            && let Some((t, yaw, pitch, d)) = self.pending_camera.take()
        {
            self.view3d.set_orbit(t, yaw, pitch, d);
        }
        if let Some(p) = self.pending_step
            && let Some(i) = self.stepper.timeline.as_ref().and_then(|t| t.first_of(p))
            && self.pending_pixel.is_none()
        {
            self.pending_step = None;
            self.stepper.go(i);
        }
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

    /// Where the image was drawn in the last frame (screen points).
    pub fn image_rect(&self) -> Option<egui::Rect> {
        self.image_rect
    }

    /// The current zoom: screen points per image pixel.
    pub fn zoom(&self) -> f32 {
        self.zoom
    }

    /// Loads a scene file (or the default one); on error keeps the previous scene.
    fn load(&mut self, path: Option<&Path>) {
        let opts = load_options();
        let loaded = match path {
            Some(p) => photon_scene::load_file_with(p, &opts),
            None => photon_scene::load_str_with(
                photon_scene::DEFAULT_SCENE,
                "<default scene: cornell-glass>",
                Path::new("."),
                &opts,
            )
            .map(|mut s| {
                s.name = "default (cornell-glass)".into();
                s
            }),
        };
        match loaded {
            Ok(s) => {
                self.scene = Some(s);
                self.scene_path = path.map(Path::to_path_buf);
                self.error = None;
                self.serial += 1;
                self.prepared = None;
                self.inspection = None;
                self.pinned = None;
                if self.compare == Compare::Pinned {
                    self.compare = Compare::Off;
                }
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    fn open(&mut self, path: Option<&Path>, ctx: &egui::Context) {
        self.load(path);
        if self.error.is_none() {
            self.start(ctx);
        }
    }

    /// The photon maps to reuse for `settings`, if they were traced for this scene with the
    /// same photon-pass settings.
    fn reusable(
        &self,
        settings: &PhotonSettings,
    ) -> Option<(Arc<World>, Arc<PhotonMaps>, RenderStats)> {
        self.prepared
            .as_ref()
            .filter(|p| {
                p.serial == self.serial && p.world.scene.settings.same_photon_pass(settings)
            })
            .map(|p| (p.world.clone(), p.maps.clone(), p.stats.clone()))
    }

    /// (Re)starts rendering with the current settings, reusing photon maps where it can.
    fn start(&mut self, ctx: &egui::Context) {
        let Some(scene) = self.scene.clone() else {
            return;
        };
        self.started = true;
        let reuse = self.reusable(&scene.settings);
        self.main = Stream {
            progress: (0, scene.spp),
            settings: Some(scene.settings.clone()),
            ..Default::default()
        };
        self.other = Stream::default();
        self.diff_texture = None;
        self.heat_texture = None;
        self.pending_other = match self.compare {
            Compare::Off => None,
            Compare::CornerFix => {
                let mut flipped = scene.clone();
                flipped.settings.normal_exclusion = match scene.settings.normal_exclusion {
                    Some(_) => None,
                    None => Some(0.9),
                };
                Some(flipped)
            }
            Compare::Remedy(r) => {
                let mut flipped = scene.clone();
                flipped.settings = r.flipped(&scene.settings);
                Some(flipped)
            }
            Compare::Pinned => self.pinned.clone().map(|settings| {
                let mut a = scene.clone();
                a.settings = settings;
                a
            }),
        };
        let wake = {
            let ctx = ctx.clone();
            move || ctx.request_repaint()
        };
        let opts = JobOptions {
            reuse,
            threads: self.threads.clone(),
            inject_panic: std::mem::take(&mut self.inject_failure),
        };
        self.main.job = Some(RenderJob::start_job(scene, self.component, opts, wake));
        self.start_other(ctx);
    }

    /// Starts the compared stream once photon maps it can share exist (or with its own).
    fn start_other(&mut self, ctx: &egui::Context) {
        let Some(scene) = &self.pending_other else {
            return;
        };
        let reuse = self.reusable(&scene.settings);
        let ready = self
            .prepared
            .as_ref()
            .is_some_and(|p| p.serial == self.serial);
        if reuse.is_none() && !ready {
            // The main stream is still tracing: wait for its maps rather than trace twice.
            return;
        }
        let scene = self.pending_other.take().expect("checked above");
        self.other = Stream {
            progress: (0, scene.spp),
            settings: Some(scene.settings.clone()),
            ..Default::default()
        };
        let ctx = ctx.clone();
        let opts = JobOptions {
            reuse,
            threads: self.threads.clone(),
            inject_panic: false,
        };
        self.other.job = Some(RenderJob::start_job(
            scene,
            self.component,
            opts,
            move || ctx.request_repaint(),
        ));
    }

    fn poll(&mut self, ctx: &egui::Context) {
        let (photons, new_image) = self.main.poll();
        if new_image {
            self.heat_texture = None;
            self.diff_texture = None;
        }
        let new_maps = photons.is_some();
        if let Some((stats, world, maps)) = photons {
            let same_maps = self
                .prepared
                .as_ref()
                .is_some_and(|p| Arc::ptr_eq(&p.maps, &maps));
            self.prepared = Some(Prepared {
                serial: self.serial,
                world: world.clone(),
                maps: maps.clone(),
                stats,
            });
            if !same_maps {
                self.view3d.set_world(world);
                self.view3d.set_maps(maps);
            }
        }
        if new_maps {
            // Settings changed under an open inspector: inspect the same pixel again.
            if let Some(ins) = &self.inspection {
                let (px, py) = ins.pixel;
                self.inspect(px, py);
            }
            self.start_other(ctx);
        }
        if self.other.poll().1 {
            self.diff_texture = None;
        }
        self.update_textures(ctx);
    }

    fn update_textures(&mut self, ctx: &egui::Context) {
        if self.main.texture.is_none()
            && let Some(img) = &self.main.image
        {
            self.main.texture = Some(texture(ctx, "render", img, self.exposure));
        }
        if self.other.texture.is_none()
            && let Some(img) = &self.other.image
        {
            self.other.texture = Some(texture(ctx, "other", img, self.exposure));
        }
        if self.compare != Compare::Off
            && self.diff_texture.is_none()
            && let (Some(a), Some(b)) = (&self.main.image, &self.other.image)
            && a.width == b.width
            && a.height == b.height
        {
            // |B − A| × 4, so the corner problem's light leaks stand out.
            let diff = Image {
                width: a.width,
                height: a.height,
                data: a
                    .data
                    .iter()
                    .zip(&b.data)
                    .map(|(x, y)| (*x - *y).abs() * 4.0)
                    .collect(),
            };
            self.diff_texture = Some(texture(ctx, "difference", &diff, self.exposure));
        }
        if self.heatmap
            && self.heat_texture.is_none()
            && let (Some(img), Some(r)) = (&self.main.image, &self.reference)
            && img.width == r.width
            && img.height == r.height
        {
            self.heat_texture = Some(ctx.load_texture(
                "error heat-map",
                heat_map(img, r),
                egui::TextureOptions::NEAREST,
            ));
        }
    }

    fn inspect(&mut self, px: u32, py: u32) {
        // The film's size, not the image's: right after a restart there is no image yet, but
        // the inspection must already follow the new settings.
        let Some(p) = &self.prepared else {
            return;
        };
        let (w, h) = (p.world.scene.film.width, p.world.scene.film.height);
        let ins = inspect_pixel(&p.world, &p.maps, w, h, px, py);
        let sphere = ins
            .estimates
            .iter()
            .find(|e| e.map == self.sphere_of)
            .or(ins.estimates.first())
            .map(|e| e.sphere.clone());
        self.view3d.set_sphere(sphere);
        self.inspection = Some(ins);
    }

    /// Loads `path` as the reference image (its error shows in the settings panel).
    pub fn set_reference(&mut self, path: &Path) {
        self.reference_input = path.display().to_string();
        self.load_reference();
    }

    /// The loaded reference image.
    pub fn reference(&self) -> Option<&Image> {
        self.reference.as_ref()
    }

    fn load_reference(&mut self) {
        let p = self.reference_input.trim().to_string();
        self.heat_texture = None;
        if p.is_empty() {
            self.reference = None;
            self.reference_error = None;
            return;
        }
        match Image::read(Path::new(&p)) {
            Ok(img) => {
                self.reference = Some(img);
                self.reference_error = None;
                self.heatmap = true;
            }
            Err(e) => {
                self.reference = None;
                self.reference_error = Some(format!("{p}: {e}"));
            }
        }
    }

    fn save_image(&mut self) {
        let Some(img) = &self.main.image else {
            self.status = Some("nothing rendered yet".into());
            return;
        };
        let path = PathBuf::from(self.save_input.trim());
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        // PNG is what the user sees (exposure applied); EXR keeps the linear radiance.
        let scale = if ext.as_deref() == Some("png") {
            2f32.powf(self.exposure)
        } else {
            1.0
        };
        let out = Image {
            width: img.width,
            height: img.height,
            data: img.data.iter().map(|c| *c * scale).collect(),
        };
        self.status = Some(match out.write(&path) {
            Ok(()) => format!("saved {}", path.display()),
            Err(e) => format!("cannot save {}: {e}", path.display()),
        });
    }

    fn screenshot(&mut self, ctx: &egui::Context) {
        let path = PathBuf::from(self.save_input.trim()).with_file_name("photon-screenshot.png");
        let path = if self.save_input.trim().is_empty() {
            PathBuf::from("photon-screenshot.png")
        } else {
            path
        };
        self.status = Some(format!("screenshot saved to {}", path.display()));
        ctx.request_screenshot(move |img| {
            if let Err(e) = crate::persist::write_screenshot(&img, &path) {
                eprintln!(
                    "photon: cannot write the screenshot {}: {e}",
                    path.display()
                );
            }
        });
    }

    fn settings_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("photon");
        let name = self
            .scene
            .as_ref()
            .map_or("no scene".to_string(), |s| s.name.clone());
        ui.label(format!("scene: {name}"));
        ui.add(egui::TextEdit::singleline(&mut self.path_input).desired_width(250.0))
            .on_hover_text("a scene file; empty for the default scene");
        ui.horizontal(|ui| {
            if ui.button("Open").clicked() {
                let p = self.path_input.trim().to_string();
                let ctx = ui.ctx().clone();
                self.open(
                    if p.is_empty() {
                        None
                    } else {
                        Some(Path::new(&p))
                    },
                    &ctx,
                );
            }
            if ui.button("Browse…").clicked() {
                let dir = self
                    .scene_path
                    .as_ref()
                    .and_then(|p| p.parent().map(Path::to_path_buf))
                    .unwrap_or_else(|| std::env::current_dir().unwrap_or_default());
                self.browser = Some((Browser::new("Open a scene", &dir, &["xml"]), false));
            }
            if ui
                .button("Demo…")
                .on_hover_text("present a teaching demo (a .demo file beside a scene)")
                .clicked()
            {
                let dir = std::env::current_dir().unwrap_or_default();
                let dir = if dir.join("scenes").is_dir() {
                    dir.join("scenes")
                } else {
                    dir
                };
                self.browser = Some((Browser::new("Open a teaching demo", &dir, &["demo"]), true));
            }
        });
        if let Some(e) = &self.error {
            egui::Frame::group(ui.style())
                .fill(egui::Color32::from_rgb(60, 20, 20))
                .show(ui, |ui| {
                    ui.colored_label(egui::Color32::from_rgb(255, 140, 120), e);
                });
        }
        ui.separator();
        let mut restart = false;
        if let Some(s) = &mut self.scene {
            let media = s.has_media();
            let st = &mut s.settings;
            ui.strong("photon pass");
            restart |= ui
                .add(
                    egui::DragValue::new(&mut st.global_photons)
                        .range(0..=20_000_000)
                        .speed(1000)
                        .prefix("global photons "),
                )
                .changed();
            restart |= ui
                .add(
                    egui::DragValue::new(&mut st.caustic_photons)
                        .range(0..=20_000_000)
                        .speed(1000)
                        .prefix("caustic photons "),
                )
                .changed();
            restart |= ui
                .add(egui::DragValue::new(&mut st.seed).prefix("seed "))
                .changed();
            ui.strong("estimate (no re-tracing)");
            restart |= ui
                .add(
                    egui::DragValue::new(&mut st.lookup_size)
                        .range(1..=2000)
                        .prefix("k "),
                )
                .changed();
            ui.horizontal(|ui| {
                ui.add_enabled_ui(!st.auto_radius, |ui| {
                    restart |= ui
                        .add(
                            egui::DragValue::new(&mut st.global_lookup_radius)
                                .range(0.001..=10.0)
                                .speed(0.005)
                                .prefix("radius "),
                        )
                        .changed();
                });
                restart |= ui
                    .checkbox(&mut st.auto_radius, "auto")
                    .on_hover_text("2 √(k A / (π N)): twice the radius holding k photons on average over the diffuse area A")
                    .changed();
            });
            restart |= ui
                .add(
                    egui::DragValue::new(&mut st.caustic_lookup_radius)
                        .range(0.001..=10.0)
                        .speed(0.002)
                        .prefix("caustic radius "),
                )
                .changed();
            egui::ComboBox::from_label("filter")
                .selected_text(st.filter.name())
                .show_ui(ui, |ui| {
                    for f in [
                        FilterKind::None,
                        FilterKind::Cone { k: 1.1 },
                        FilterKind::Gaussian,
                    ] {
                        restart |= ui.selectable_value(&mut st.filter, f, f.name()).changed();
                    }
                });
            egui::ComboBox::from_label("gather")
                .selected_text(st.gather.name())
                .show_ui(ui, |ui| {
                    for g in [GatherShape::Sphere, GatherShape::Disc] {
                        restart |= ui.selectable_value(&mut st.gather, g, g.name()).changed();
                    }
                });
            restart |= ui
                .checkbox(&mut st.boundary_correction, "boundary correction")
                .on_hover_text("divide by the part of the gather disc the photons found cover (edges, and corners with the corner fix)")
                .changed();
            // Neither follows light through participating media yet: with a medium they are
            // greyed out and the render is ordinary photon mapping (the command line refuses).
            ui.add_enabled_ui(!media, |ui| {
                restart |= ui
                    .add(
                        egui::DragValue::new(&mut st.final_gather)
                            .range(0..=1024)
                            .prefix("final gather rays "),
                    )
                    .on_hover_text("0: read the global map where the eye ray lands; N: average N hemisphere rays that read it where they land")
                    .on_disabled_hover_text(NOT_WITH_MEDIA)
                    .changed();
                ui.horizontal(|ui| {
                    restart |= ui
                        .add(
                            egui::DragValue::new(&mut st.sppm_passes)
                                .range(0..=100_000)
                                .prefix("SPPM passes "),
                        )
                        .on_hover_text("stochastic progressive photon mapping: 0 off; N passes of fresh photons with shrinking radii")
                        .on_disabled_hover_text(NOT_WITH_MEDIA)
                        .changed();
                    if st.sppm_passes > 0 {
                        restart |= ui
                            .add(egui::Slider::new(&mut st.sppm_alpha, 0.05..=0.95).text("α"))
                            .changed();
                    }
                });
            });
            if media {
                ui.label(if st.final_gather > 0 || st.sppm_passes > 0 {
                    "this scene has a medium: final gathering and SPPM are not available, \
                     so it renders by ordinary photon mapping"
                } else {
                    "this scene has a medium: final gathering and SPPM are not available"
                });
            }
            let mut on = st.normal_exclusion.is_some();
            if ui
                .checkbox(&mut on, "corner fix (normal exclusion)")
                .changed()
            {
                st.normal_exclusion = on.then_some(0.9);
                restart = true;
            }
            if let Some(c) = &mut st.normal_exclusion {
                restart |= ui
                    .add(egui::Slider::new(c, 0.0..=1.0).text("min cos"))
                    .changed();
            }
            ui.strong("eye pass");
            restart |= ui
                .add(
                    egui::DragValue::new(&mut s.spp)
                        .range(1..=4096)
                        .prefix("spp "),
                )
                .changed();
            let st = &mut s.settings;
            egui::ComboBox::from_label("sampler")
                .selected_text(st.sampler.name())
                .show_ui(ui, |ui| {
                    for k in SamplerKind::ALL {
                        restart |= ui.selectable_value(&mut st.sampler, k, k.name()).changed();
                    }
                })
                .response
                .on_hover_text(
                    "where the random numbers of the photon paths and the pixel samples come \
                     from: independent, or the low-discrepancy Halton and Sobol sequences \
                     (the Sampler patterns… window compares them)",
                );
        }
        egui::ComboBox::from_label("component")
            .selected_text(self.component.name())
            .show_ui(ui, |ui| {
                for c in [
                    Component::All,
                    Component::Direct,
                    Component::Caustic,
                    Component::Indirect,
                    Component::Specular,
                ] {
                    restart |= ui
                        .selectable_value(&mut self.component, c, c.name())
                        .changed();
                }
            });
        ui.separator();
        ui.horizontal(|ui| {
            if ui.button("Render").clicked() {
                restart = true;
            }
            if (self.main.job.is_some() || self.other.job.is_some())
                && ui.button("Cancel").clicked()
            {
                if let Some(j) = &self.main.job {
                    j.cancel();
                }
                if let Some(j) = &self.other.job {
                    j.cancel();
                }
                self.pending_other = None;
            }
        });
        let (done, total) = self.main.progress;
        ui.add(
            egui::ProgressBar::new(if total > 0 {
                done as f32 / total as f32
            } else {
                0.0
            })
            .text(format!(
                "{done}/{total} passes, {:.1} s",
                self.main.elapsed_s
            )),
        );
        for f in [&self.main.failed, &self.other.failed]
            .into_iter()
            .flatten()
        {
            ui.colored_label(
                egui::Color32::from_rgb(255, 140, 120),
                format!("render failed: {f}"),
            );
            ui.label("the app keeps running: change a setting or press Render to try again");
        }
        if let Some(st) = &self.main.stats {
            ui.label(format!(
                "global map: {} photons ({} paths)",
                st.global_stored, st.global_emitted
            ));
            ui.label(if st.built.contains(&MapKind::Caustic) {
                format!("caustic map: {} photons", st.caustic_stored)
            } else {
                "caustic map: not needed".into()
            });
            ui.label(if self.main.reused {
                "photon maps reused: only the estimate changed".to_string()
            } else {
                format!(
                    "photon pass {:.2} s, kd-trees {:.2} s",
                    st.emit_s, st.build_s
                )
            });
        }
        ui.separator();
        ui.strong("compare");
        let before = self.compare;
        ui.radio_value(&mut self.compare, Compare::Off, "off");
        ui.radio_value(
            &mut self.compare,
            Compare::CornerFix,
            "before/after: corner fix",
        );
        let media = self.scene.as_ref().is_some_and(|s| s.has_media());
        let usable = |r: Remedy| !(media && matches!(r, Remedy::FinalGather | Remedy::Sppm));
        if !usable(self.remedy) {
            // A scene with a medium: offer a remedy that changes something there.
            self.remedy = Remedy::FullCornerFix;
        }
        if let Compare::Remedy(r) = self.compare
            && !usable(r)
        {
            self.compare = Compare::Remedy(self.remedy);
        }
        ui.horizontal(|ui| {
            let current = match self.compare {
                Compare::Remedy(r) => r,
                _ => self.remedy,
            };
            let mut chosen = current;
            ui.radio_value(&mut self.compare, Compare::Remedy(current), "before/after:");
            egui::ComboBox::from_label("remedy")
                .selected_text(current.name())
                .show_ui(ui, |ui| {
                    for r in Remedy::ALL {
                        ui.add_enabled_ui(usable(r), |ui| {
                            ui.selectable_value(&mut chosen, r, r.name())
                                .on_disabled_hover_text(NOT_WITH_MEDIA);
                        });
                    }
                });
            if chosen != current {
                self.remedy = chosen;
                self.compare = Compare::Remedy(chosen);
            }
        });
        ui.horizontal(|ui| {
            let can_pin = self.pinned.is_some();
            ui.add_enabled_ui(can_pin, |ui| {
                ui.radio_value(&mut self.compare, Compare::Pinned, "A/B: pinned vs current");
            });
            if ui
                .button("Pin as A")
                .on_hover_text("keep the current settings as A; change any setting for B")
                .clicked()
                && let Some(s) = &self.scene
            {
                self.pinned = Some(s.settings.clone());
                self.compare = Compare::Pinned;
            }
        });
        if self.compare != before {
            restart = true;
        }
        ui.separator();
        ui.strong("reference");
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.reference_input).desired_width(150.0))
                .on_hover_text("an EXR reference image (e.g. rendered by Mitsuba 3)");
            if ui.button("Load").clicked() {
                self.load_reference();
            }
        });
        if let Some(e) = &self.reference_error {
            ui.colored_label(egui::Color32::from_rgb(255, 140, 120), e);
        }
        if let (Some(r), Some(img)) = (&self.reference, &self.main.image) {
            match photon_core::image::rel_mse(img, r) {
                Ok(v) => {
                    ui.label(format!("relative MSE {v:.5}"));
                    if ui.checkbox(&mut self.heatmap, "error heat-map").changed() {
                        self.heat_texture = None;
                    }
                }
                Err(e) => {
                    ui.label(format!("reference: {e}"));
                }
            }
        }
        ui.separator();
        ui.strong("save");
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.save_input).desired_width(120.0))
                .on_hover_text(".png (as shown, exposure applied) or .exr (linear)");
            if ui.button("Save image").clicked() {
                self.save_image();
            }
        });
        if ui.button("Screenshot").clicked() {
            let ctx = ui.ctx().clone();
            self.screenshot(&ctx);
        }
        if let Some(s) = &self.status {
            ui.label(s);
        }
        if restart {
            self.start(ui.ctx());
        }
    }

    /// The pixel inspector: the eye path and, at its diffuse hit, each estimate broken down.
    fn inspector_panel(&mut self, ui: &mut egui::Ui) {
        let Some(ins) = &self.inspection else { return };
        ui.heading(format!("pixel {}, {}", ins.pixel.0, ins.pixel.1));
        ui.label("eye path:");
        for (i, h) in ins.hits.iter().enumerate() {
            ui.label(format!(
                "{}. {} ({}) at ({:.3}, {:.3}, {:.3}): {}",
                i + 1,
                h.shape,
                h.material,
                h.point.x,
                h.point.y,
                h.point.z,
                h.event
            ));
        }
        let c = |v: glam::Vec3| format!("{:.4} {:.4} {:.4}", v.x, v.y, v.z);
        for (i, seg) in ins.media.iter().enumerate() {
            ui.separator();
            medium_breakdown(
                ui,
                i,
                seg,
                ins.hits.get(seg.before_hit).map(|h| &h.shape[..]),
            );
        }
        let mut pick: Option<MapKind> = None;
        if ins.hits.last().is_some_and(|h| h.event == "shade") {
            ui.separator();
            if !ins.media.is_empty() {
                ui.label(format!(
                    "the shaded surface, seen through transmittance {}:",
                    c(ins.surface_transmittance)
                ));
            }
            ui.label(format!("direct (shadow rays): {}", c(ins.direct)));
            for e in &ins.estimates {
                ui.separator();
                ui.horizontal(|ui| {
                    ui.strong(format!("{} map", e.map.name()));
                    let shown = self.sphere_of == e.map;
                    if ui
                        .selectable_label(shown, "show sphere")
                        .on_hover_text("draw this estimate's gather sphere in the 3D view")
                        .clicked()
                    {
                        pick = Some(e.map);
                    }
                });
                ui.label(format!("k found {} within radius {:.4}", e.found, e.radius));
                ui.label(format!(
                    "visited {}, candidates {}, rejected by the corner fix {}",
                    e.visited, e.candidates, e.rejected_normal
                ));
                let s = &e.sphere;
                use photon_core::estimate::Verdict;
                ui.label(format!(
                    "accepted {} (used {}, wrong side {})",
                    s.count(Verdict::Used) + s.count(Verdict::WrongSide),
                    s.count(Verdict::Used),
                    s.count(Verdict::WrongSide)
                ));
                let r2 = s.radius * s.radius;
                let normal_inside = s
                    .photons
                    .iter()
                    .filter(|p| p.verdict == Verdict::NormalDisagrees && p.d2 <= r2)
                    .count();
                ui.label(format!(
                    "rejected inside the radius: normal disagrees {}, other path kind {}",
                    normal_inside,
                    s.photons
                        .iter()
                        .filter(|p| p.verdict == Verdict::OtherKind && p.d2 <= r2)
                        .count()
                ));
                ui.label(format!(
                    "outside the radius (to {:.4}): {}",
                    s.extent,
                    s.count(Verdict::OutsideRadius)
                ));
                ui.label(format!("estimate {}", c(e.value)));
                ui.label(format!("  no filter, no exclusion   {}", c(e.variants[0])));
                ui.label(format!("  weighting only            {}", c(e.variants[1])));
                ui.label(format!("  normal exclusion only     {}", c(e.variants[2])));
                ui.label(format!("  both                      {}", c(e.variants[3])));
            }
        } else {
            ui.label("the eye ray left the scene");
        }
        let px = ins.pixel;
        if let Some(m) = pick {
            self.sphere_of = m;
            self.inspect(px.0, px.1);
        }
        if ui.button("close").clicked() {
            self.inspection = None;
            self.view3d.set_sphere(None);
        }
    }

    /// The image panel: the render, or two renders compared, with a click to inspect a pixel.
    fn image_panel(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            if ui
                .add(egui::Slider::new(&mut self.exposure, -5.0..=5.0).text("exposure"))
                .changed()
            {
                self.main.texture = None;
                self.other.texture = None;
                self.diff_texture = None;
            }
            if ui
                .add(
                    egui::Slider::new(&mut self.zoom, 0.25..=8.0)
                        .logarithmic(true)
                        .text("zoom"),
                )
                .changed()
            {
                self.fit = false;
            }
            if ui
                .selectable_label(self.fit, "fit")
                .on_hover_text("zoom so the image fits the panel")
                .clicked()
            {
                self.fit = true;
            }
            if self.compare != Compare::Off {
                ui.radio_value(&mut self.compare_view, CompareView::Split, "split");
                ui.radio_value(
                    &mut self.compare_view,
                    CompareView::SideBySide,
                    "side by side",
                );
                if self.compare_view == CompareView::Split {
                    ui.add(egui::Slider::new(&mut self.split, 0.0..=1.0).text("split"));
                }
            }
        });
        let Some(tex) = self.main.texture.clone() else {
            let note = match (&self.main.failed, &self.main.job) {
                (Some(_), _) => "no image: the render failed (see the left panel)",
                (None, Some(_)) => "rendering…",
                (None, None) => "no image: press Render",
            };
            ui.centered_and_justified(|ui| ui.label(note));
            return;
        };
        if self.fit {
            let avail = ui.available_size();
            let across = match (self.compare, self.compare_view) {
                (Compare::Off, _) | (_, CompareView::Split) => 1.0,
                (_, CompareView::SideBySide) => 3.0,
            };
            let t = tex.size_vec2();
            // Room for the titles above the image(s) and the scroll area's margins.
            let z = ((avail.x - 12.0 * across) / (t.x * across)).min((avail.y - 30.0) / t.y);
            self.zoom = z.clamp(0.25, 8.0);
        }
        let zoom = self.zoom;
        let size = tex.size_vec2() * zoom;
        let (a_label, b_label): (String, String) = match self.compare {
            Compare::CornerFix => {
                let on = self
                    .main
                    .settings
                    .as_ref()
                    .is_some_and(|s| s.normal_exclusion.is_some());
                if on {
                    ("corner fix off".into(), "corner fix on".into())
                } else {
                    ("corner fix on".into(), "corner fix off".into())
                }
            }
            Compare::Remedy(r) => {
                // The other stream (A) shows the flipped setting, the main one (B) the current.
                let on = self.main.settings.as_ref().is_some_and(|s| r.is_on(s));
                let (with, without) = (r.name().to_string(), format!("no {}", r.name()));
                if on { (without, with) } else { (with, without) }
            }
            _ => ("A: pinned".into(), "B: current".into()),
        };
        let mut clicked: Option<egui::Vec2> = None;
        let mut rect_out: Option<egui::Rect> = None;
        let heat = if self.heatmap {
            self.heat_texture.clone()
        } else {
            None
        };
        egui::ScrollArea::both().show(ui, |ui| {
            let mut pick = |r: &egui::Response| {
                rect_out.get_or_insert(r.rect);
                if r.clicked()
                    && let Some(pos) = r.interact_pointer_pos()
                {
                    clicked = Some((pos - r.rect.min) / zoom);
                }
            };
            let other = self.other.texture.clone();
            match (self.compare, self.compare_view) {
                (Compare::Off, _) => {
                    let t = heat.as_ref().unwrap_or(&tex);
                    let r = ui.add(
                        egui::Image::new(t)
                            .fit_to_exact_size(size)
                            .sense(egui::Sense::click()),
                    );
                    pick(&r);
                }
                (_, CompareView::Split) => {
                    ui.label(format!("{a_label}  |  {b_label}"));
                    let (rect, r) = ui.allocate_exact_size(size, egui::Sense::click());
                    let x = rect.min.x + rect.width() * self.split;
                    let uv_split = self.split;
                    let left = egui::Rect::from_min_max(rect.min, egui::pos2(x, rect.max.y));
                    let right = egui::Rect::from_min_max(egui::pos2(x, rect.min.y), rect.max);
                    let painter = ui.painter_at(rect);
                    let uv = |a: f32, b: f32| {
                        egui::Rect::from_min_max(egui::pos2(a, 0.0), egui::pos2(b, 1.0))
                    };
                    if let Some(o) = &other {
                        painter.image(o.id(), left, uv(0.0, uv_split), egui::Color32::WHITE);
                    } else {
                        painter.rect_filled(left, 0.0, egui::Color32::from_gray(40));
                    }
                    painter.image(tex.id(), right, uv(uv_split, 1.0), egui::Color32::WHITE);
                    painter.line_segment(
                        [egui::pos2(x, rect.min.y), egui::pos2(x, rect.max.y)],
                        egui::Stroke::new(1.5, egui::Color32::from_rgb(255, 220, 60)),
                    );
                    pick(&r);
                }
                (_, CompareView::SideBySide) => {
                    ui.horizontal(|ui| {
                        for (title, t) in [
                            (a_label.as_str(), other.as_ref()),
                            (b_label.as_str(), Some(&tex)),
                            ("difference × 4", self.diff_texture.as_ref()),
                        ] {
                            ui.vertical(|ui| {
                                ui.label(title);
                                match t {
                                    Some(t) => {
                                        let r = ui.add(
                                            egui::Image::new(t)
                                                .fit_to_exact_size(size)
                                                .sense(egui::Sense::click()),
                                        );
                                        pick(&r);
                                    }
                                    None => {
                                        ui.label("rendering…");
                                    }
                                }
                            });
                        }
                    });
                }
            }
        });
        self.image_rect = rect_out;
        // Ctrl + scroll (or a pinch) over the image zooms it.
        if let Some(r) = rect_out
            && ui.rect_contains_pointer(r)
        {
            let z = ui.input(|i| i.zoom_delta());
            if z != 1.0 {
                self.zoom = (self.zoom * z).clamp(0.25, 8.0);
                self.fit = false;
            }
        }
        if let Some(at) = clicked {
            let [w, h] = tex.size();
            let (px, py) = (at.x.floor().max(0.0) as u32, at.y.floor().max(0.0) as u32);
            if (px as usize) < w && (py as usize) < h {
                self.inspect(px, py);
            }
        }
    }

    /// Draws the whole UI into `ui` (the eframe app and the UI tests both call this).
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        if let Some(i) = self.pending_slide.take() {
            self.apply_slide(i, &ctx);
        }
        if !self.started {
            self.start(&ctx);
        }
        if let Some(f) = self.want_fullscreen.take() {
            ctx.send_viewport_cmd(egui::ViewportCommand::Fullscreen(f));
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
        self.apply_pending();
        self.demo_bar(ui);
        egui::Panel::left("settings")
            .default_size(270.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.settings_panel(ui));
            });
        if self.inspection.is_some() {
            egui::Panel::right("inspector")
                .default_size(330.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| self.inspector_panel(ui));
                });
        }
        let avail = ui.available_height();
        self.stepper_window(&ctx);
        if self.charts.open {
            if let (Some(p), Some(img)) = (&self.prepared, &self.main.image) {
                self.charts
                    .update(&p.world, &p.maps, (img.width, img.height), &ctx);
            }
            let mut open = true;
            egui::Window::new("Charts")
                .open(&mut open)
                .default_width(420.0)
                .default_height(600.0)
                .default_pos([560.0, 40.0])
                .vscroll(true)
                .show(&ctx, |ui| self.charts.ui(ui));
            self.charts.open = open;
        }
        if self.samplers.open {
            let mut open = true;
            let world = self.prepared.as_ref().map(|p| p.world.clone());
            egui::Window::new("Sampler patterns")
                .open(&mut open)
                .default_width(640.0)
                .default_height(620.0)
                .default_pos([420.0, 40.0])
                .vscroll(true)
                .show(&ctx, |ui| self.samplers.ui(ui, world.as_deref()));
            self.samplers.open = open;
        }
        egui::Panel::bottom("view3d")
            .resizable(true)
            .default_size((avail * 0.58).max(200.0))
            .show(ui, |ui| {
                ui.horizontal(|ui| {
                    ui.toggle_value(&mut self.stepper.open, "Step through…")
                        .on_hover_text(
                            "the algorithm one photon, one split, one candidate at a time",
                        );
                    ui.toggle_value(&mut self.charts.open, "Charts…")
                        .on_hover_text(
                            "photon power, photons per bounce, gather radii, speed against error",
                        );
                    ui.toggle_value(&mut self.samplers.open, "Sampler patterns…")
                        .on_hover_text(
                            "the first photons each sampler emits from a light, side by side",
                        );
                });
                self.view3d.controls(ui);
                let size = ui.available_size().max(egui::vec2(64.0, 64.0));
                if self.has_3d {
                    self.view3d.show(ui, size);
                } else {
                    ui.label("the 3D view needs the wgpu renderer");
                }
            });
        egui::CentralPanel::default().show(ui, |ui| self.image_panel(ui));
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
        if let (Some(p), Some(img)) = (&self.prepared, &self.main.image) {
            self.stepper.update(
                &p.world,
                &p.maps,
                self.inspection.as_ref(),
                (img.width, img.height),
            );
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

/// Uploads `img`, tone mapped, as texture `name` (nearest filtering: pixels stay pixels).
fn texture(ctx: &egui::Context, name: &str, img: &Image, exposure: f32) -> egui::TextureHandle {
    ctx.load_texture(
        name,
        to_color_image(img, exposure),
        egui::TextureOptions::NEAREST,
    )
}

/// One medium segment of the inspected pixel's ray: what it adds (single and multiple
/// scattering, volume caustics) and, plotted along the ray, where it adds it. Segment `i`
/// ends at the surface `end` (none: the ray leaves the scene).
fn medium_breakdown(
    ui: &mut egui::Ui,
    i: usize,
    seg: &photon_core::render::inspect::MediumReport,
    end: Option<&str>,
) {
    use egui_plot::{Legend, Line, Plot, PlotPoints};
    use photon_core::math::luminance;
    let c = |v: glam::Vec3| format!("{:.4} {:.4} {:.4}", v.x, v.y, v.z);
    ui.strong(format!(
        "medium {}: {:.3} to {} in {} steps of {:.3}",
        seg.medium,
        seg.length,
        end.unwrap_or("the scene's end"),
        seg.steps.len(),
        seg.step
    ));
    ui.label(format!(
        "transmittance across {}, from the camera to here {}",
        c(seg.transmittance),
        c(seg.eye_transmittance)
    ));
    ui.label(format!(
        "  single scattering (shadow rays)  {}",
        c(seg.single())
    ));
    ui.label(format!(
        "  multiple scattering (volume map) {}",
        c(seg.multiple())
    ));
    ui.label(format!(
        "  volume caustics (beam estimate)  {}",
        c(seg.caustic())
    ));
    ui.label(format!(
        "  reaching the camera              {}",
        c(seg.at_camera())
    ));
    // Per unit length, so the curves do not depend on the step length.
    let curve = |f: fn(&photon_core::render::inspect::MarchStep) -> glam::Vec3| {
        PlotPoints::from(
            seg.steps
                .iter()
                .map(|s| [s.t as f64, (luminance(f(s)) / seg.step) as f64])
                .collect::<Vec<_>>(),
        )
    };
    Plot::new(("march", i))
        .height(110.0)
        .legend(Legend::default())
        .x_axis_label("distance along the ray")
        .allow_scroll(false)
        .show(ui, |p| {
            p.line(Line::new("single", curve(|s| s.single)));
            p.line(Line::new("multiple", curve(|s| s.multiple)));
            p.line(Line::new("caustic", curve(|s| s.caustic)));
        })
        .response
        .on_hover_text(
            "light added per unit length along the ray toward the camera (luminance), \
             already attenuated back to the segment's start",
        );
}

use crate::view3d::srgb_byte as srgb;

/// Tone maps a linear image to an egui texture: exposure in stops, clamp, sRGB.
fn to_color_image(img: &Image, exposure: f32) -> egui::ColorImage {
    let scale = 2f32.powf(exposure);
    let pixels = img
        .data
        .iter()
        .map(|c| egui::Color32::from_rgb(srgb(c.x * scale), srgb(c.y * scale), srgb(c.z * scale)))
        .collect();
    egui::ColorImage::new([img.width as usize, img.height as usize], pixels)
}

/// Per-pixel relative squared error against `reference` (the measure of `photon compare`:
/// `(x − r)² / (r² + 0.01)`, averaged over channels), on a log scale from 10⁻⁴ (black) through
/// red and yellow to 1 and above (white).
pub fn heat_map(img: &Image, reference: &Image) -> egui::ColorImage {
    let pixels = img
        .data
        .iter()
        .zip(&reference.data)
        .map(|(x, r)| {
            let [cr, cg, cb] = photon_core::image::heat_color(photon_core::image::rel_se(*x, *r));
            egui::Color32::from_rgb((cr * 255.0) as u8, (cg * 255.0) as u8, (cb * 255.0) as u8)
        })
        .collect();
    egui::ColorImage::new([img.width as usize, img.height as usize], pixels)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Every remedy flips its own setting and back, and its demo key names it.
    #[test]
    fn remedies_flip_and_flip_back() {
        let plain = PhotonSettings {
            filter: FilterKind::None,
            normal_exclusion: None,
            boundary_correction: false,
            ..PhotonSettings::default()
        };
        for r in Remedy::ALL {
            let on = r.flipped(&plain);
            assert!(!r.is_on(&plain) && r.is_on(&on), "{}", r.name());
            assert!(!r.is_on(&r.flipped(&on)), "{}", r.name());
        }
        let full = Remedy::FullCornerFix.flipped(&plain);
        assert_eq!(full.filter, FilterKind::Cone { k: 1.1 });
        assert_eq!(full.normal_exclusion, Some(0.9));
        assert!(full.boundary_correction);
        for key in crate::demo::REMEDIES.split(", ") {
            assert!(Remedy::from_key(key).is_some(), "{key}");
        }
    }
}
