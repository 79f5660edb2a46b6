//! The window: parameters on the left, the progressively rendered image in the middle.

use crate::worker::{RenderJob, Update};
use photon_core::World;
use photon_core::image::Image;
use photon_core::photon::PhotonMaps;
use photon_core::render::RenderStats;
use photon_core::render::inspect::{PixelInspection, inspect_pixel};
use photon_core::scene::{Component, FilterKind, Scene};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The photon app.
pub struct PhotonApp {
    scene_path: Option<PathBuf>,
    scene: Option<Scene>,
    /// The last scene error (file:line:col and what was wrong); the previous scene stays loaded.
    error: Option<String>,
    component: Component,
    exposure: f32,
    zoom: f32,
    job: Option<RenderJob>,
    image: Option<Image>,
    texture: Option<egui::TextureHandle>,
    progress: (u32, u32),
    elapsed_s: f64,
    photon_stats: Option<RenderStats>,
    path_input: String,
    /// Before/after: also render the same view with the corner fix flipped, and the difference.
    compare: bool,
    other: Option<RenderJob>,
    other_image: Option<Image>,
    other_texture: Option<egui::TextureHandle>,
    diff_texture: Option<egui::TextureHandle>,
    /// The scene and photon maps of the current render, for the pixel inspector.
    prepared: Option<(Arc<World>, Arc<PhotonMaps>)>,
    inspection: Option<PixelInspection>,
}

impl PhotonApp {
    /// Creates the app and starts rendering `scene` (or the default scene).
    pub fn new(cc: &eframe::CreationContext<'_>, scene: Option<PathBuf>) -> Self {
        let mut app = Self {
            scene_path: None,
            scene: None,
            error: None,
            component: Component::All,
            exposure: 0.0,
            zoom: 2.0,
            job: None,
            image: None,
            texture: None,
            progress: (0, 0),
            elapsed_s: 0.0,
            photon_stats: None,
            path_input: scene
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            compare: false,
            other: None,
            other_image: None,
            other_texture: None,
            diff_texture: None,
            prepared: None,
            inspection: None,
        };
        app.load(scene.as_deref());
        if app.scene.is_none() {
            // A bad scene on the command line: show its error over the default scene.
            let error = app.error.take();
            app.load(None);
            app.error = error;
        }
        app.start(&cc.egui_ctx);
        app
    }

    /// Loads a scene file (or the default one); on error keeps the previous scene.
    fn load(&mut self, path: Option<&Path>) {
        let loaded = match path {
            Some(p) => photon_scene::load_file(p, &[]),
            None => photon_scene::load_str(
                photon_scene::DEFAULT_SCENE,
                "<default scene: cornell-glass>",
                Path::new("."),
                &[],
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
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    fn start(&mut self, ctx: &egui::Context) {
        let Some(scene) = self.scene.clone() else {
            return;
        };
        self.job = None;
        self.progress = (0, scene.spp);
        self.photon_stats = None;
        self.other = None;
        self.other_image = None;
        self.other_texture = None;
        self.diff_texture = None;
        if self.compare {
            let mut flipped = scene.clone();
            flipped.settings.normal_exclusion = match scene.settings.normal_exclusion {
                Some(_) => None,
                None => Some(0.9),
            };
            let ctx = ctx.clone();
            self.other = Some(RenderJob::start(flipped, self.component, move || {
                ctx.request_repaint()
            }));
        }
        let ctx = ctx.clone();
        self.job = Some(RenderJob::start(scene, self.component, move || {
            ctx.request_repaint()
        }));
    }

    fn poll(&mut self, ctx: &egui::Context) {
        let Some(job) = &self.job else { return };
        let mut finished = false;
        while let Ok(u) = job.updates.try_recv() {
            match u {
                Update::Photons(s, world, maps) => {
                    self.photon_stats = Some(s);
                    self.prepared = Some((world, maps));
                    self.inspection = None;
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
                }
                Update::Finished => finished = true,
            }
        }
        if finished {
            self.job = None;
        }
        let mut other_done = false;
        if let Some(job) = &self.other {
            while let Ok(u) = job.updates.try_recv() {
                match u {
                    Update::Image { image, .. } => {
                        self.other_image = Some(image);
                        self.other_texture = None;
                    }
                    Update::Finished => other_done = true,
                    Update::Photons(..) => {}
                }
            }
        }
        if other_done {
            self.other = None;
        }
        if self.compare
            && (self.texture.is_none() || self.other_texture.is_none())
            && let (Some(a), Some(b)) = (&self.image, &self.other_image)
            && a.width == b.width
            && a.height == b.height
        {
            // |with − without| × 4, so the corner problem's light leaks stand out.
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
        if self.other_texture.is_none()
            && let Some(img) = &self.other_image
        {
            self.other_texture = Some(texture(ctx, "other", img, self.exposure));
        }
        if self.texture.is_none()
            && let Some(img) = &self.image
        {
            self.texture = Some(texture(ctx, "render", img, self.exposure));
        }
    }

    fn settings_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("photon");
        let name = self
            .scene
            .as_ref()
            .map_or("no scene".to_string(), |s| s.name.clone());
        ui.label(format!("scene: {name}"));
        ui.horizontal(|ui| {
            ui.text_edit_singleline(&mut self.path_input)
                .on_hover_text("a scene file; empty for the default scene");
            if ui.button("Open").clicked() {
                let p = self.path_input.trim().to_string();
                self.load(if p.is_empty() {
                    None
                } else {
                    Some(Path::new(&p))
                });
                if self.error.is_none() {
                    self.start(ui.ctx());
                }
            }
        });
        if let Some(e) = &self.error {
            ui.colored_label(egui::Color32::from_rgb(220, 80, 60), e);
        }
        ui.separator();
        let mut restart = false;
        if let Some(s) = &mut self.scene {
            let st = &mut s.settings;
            ui.label("photon settings");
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
                .add(
                    egui::DragValue::new(&mut st.lookup_size)
                        .range(1..=2000)
                        .prefix("k "),
                )
                .changed();
            restart |= ui
                .add(
                    egui::DragValue::new(&mut st.global_lookup_radius)
                        .range(0.001..=10.0)
                        .speed(0.005)
                        .prefix("radius "),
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
            restart |= ui
                .add(
                    egui::DragValue::new(&mut s.spp)
                        .range(1..=4096)
                        .prefix("spp "),
                )
                .changed();
            restart |= ui
                .add(egui::DragValue::new(&mut s.settings.seed).prefix("seed "))
                .changed();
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
            if let Some(j) = &self.job
                && ui.button("Cancel").clicked()
            {
                j.cancel();
            }
        });
        let (done, total) = self.progress;
        ui.add(
            egui::ProgressBar::new(if total > 0 {
                done as f32 / total as f32
            } else {
                0.0
            })
            .text(format!("{done}/{total} passes, {:.1} s", self.elapsed_s)),
        );
        if let Some(st) = &self.photon_stats {
            ui.label(format!(
                "global map: {} photons ({} paths)",
                st.global_stored, st.global_emitted
            ));
            ui.label(
                if st.built.contains(&photon_core::photon::MapKind::Caustic) {
                    format!("caustic map: {} photons", st.caustic_stored)
                } else {
                    "caustic map: not needed".into()
                },
            );
            ui.label(format!(
                "photon pass {:.2} s, kd-trees {:.2} s",
                st.emit_s, st.build_s
            ));
        }
        ui.separator();
        if ui
            .add(egui::Slider::new(&mut self.exposure, -5.0..=5.0).text("exposure (stops)"))
            .changed()
        {
            self.texture = None;
            self.other_texture = None;
        }
        if ui
            .checkbox(&mut self.compare, "before/after: corner fix on and off")
            .changed()
        {
            restart = true;
        }
        ui.add(
            egui::Slider::new(&mut self.zoom, 0.25..=8.0)
                .logarithmic(true)
                .text("zoom"),
        );
        if restart {
            self.start(ui.ctx());
        }
    }
}

impl PhotonApp {
    /// The pixel inspector: the eye path and, at its diffuse hit, each estimate broken down.
    fn inspector_panel(&mut self, ui: &mut egui::Ui) {
        let Some(ins) = &self.inspection else { return };
        ui.heading(format!("pixel {}, {}", ins.pixel.0, ins.pixel.1));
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
        if ins.hits.last().is_some_and(|h| h.event == "shade") {
            let c = |v: glam::Vec3| format!("{:.4} {:.4} {:.4}", v.x, v.y, v.z);
            ui.separator();
            ui.label(format!("direct (shadow rays): {}", c(ins.direct)));
            for e in &ins.estimates {
                ui.separator();
                ui.strong(format!("{} map", e.map.name()));
                ui.label(format!("k found {} within radius {:.4}", e.found, e.radius));
                ui.label(format!(
                    "visited {}, candidates {}, rejected by the corner fix {}",
                    e.visited, e.candidates, e.rejected_normal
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
        if ui.button("close").clicked() {
            self.inspection = None;
        }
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

/// Tone maps a linear image to an egui texture: exposure in stops, clamp, sRGB.
fn to_color_image(img: &Image, exposure: f32) -> egui::ColorImage {
    let scale = 2f32.powf(exposure);
    let enc = |v: f32| {
        let v = (v * scale).clamp(0.0, 1.0);
        let s = if v <= 0.003_130_8 {
            12.92 * v
        } else {
            1.055 * v.powf(1.0 / 2.4) - 0.055
        };
        (s * 255.0 + 0.5) as u8
    };
    let pixels = img
        .data
        .iter()
        .map(|c| egui::Color32::from_rgb(enc(c.x), enc(c.y), enc(c.z)))
        .collect();
    egui::ColorImage::new([img.width as usize, img.height as usize], pixels)
}

impl eframe::App for PhotonApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        // A scene file dropped on the window is opened like one typed in.
        let dropped: Option<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .find_map(|f| (!f.path().as_os_str().is_empty()).then(|| f.path().to_path_buf()))
        });
        if let Some(p) = dropped {
            self.path_input = p.display().to_string();
            self.load(Some(&p));
            if self.error.is_none() {
                self.start(&ctx);
            }
        }
        self.poll(&ctx);
        egui::Panel::left("settings")
            .default_size(300.0)
            .show(ui, |ui| self.settings_panel(ui));
        let fix_on = self
            .scene
            .as_ref()
            .is_some_and(|s| s.settings.normal_exclusion.is_some());
        let mut clicked: Option<(egui::Vec2, [usize; 2])> = None;
        if self.inspection.is_some() {
            egui::Panel::right("inspector")
                .default_size(320.0)
                .show(ui, |ui| self.inspector_panel(ui));
        }
        egui::CentralPanel::default().show(ui, |ui| {
            let Some(tex) = &self.texture else {
                ui.centered_and_justified(|ui| ui.label("rendering…"));
                return;
            };
            let zoom = self.zoom;
            let shown = |ui: &mut egui::Ui, title: &str, t: Option<&egui::TextureHandle>| {
                ui.vertical(|ui| {
                    ui.label(title);
                    match t {
                        Some(t) => {
                            ui.add(egui::Image::new(t).fit_to_exact_size(t.size_vec2() * zoom))
                        }
                        None => ui.label("rendering…"),
                    };
                });
            };
            egui::ScrollArea::both().show(ui, |ui| {
                if self.compare {
                    let (a, b) = if fix_on {
                        ("corner fix on", "corner fix off")
                    } else {
                        ("corner fix off", "corner fix on")
                    };
                    ui.horizontal(|ui| {
                        shown(ui, a, Some(tex));
                        shown(ui, b, self.other_texture.as_ref());
                        shown(ui, "difference × 4", self.diff_texture.as_ref());
                    });
                } else {
                    let r = ui.add(
                        egui::Image::new(tex)
                            .fit_to_exact_size(tex.size_vec2() * zoom)
                            .sense(egui::Sense::click()),
                    );
                    if r.clicked()
                        && let Some(pos) = r.interact_pointer_pos()
                    {
                        clicked = Some(((pos - r.rect.min) / zoom, tex.size()));
                    }
                }
            });
        });
        if let (Some((at, [w, h])), Some((world, maps))) = (clicked, &self.prepared) {
            let (px, py) = (at.x.floor().max(0.0) as u32, at.y.floor().max(0.0) as u32);
            if (px as usize) < w && (py as usize) < h {
                self.inspection = Some(inspect_pixel(world, maps, w as u32, h as u32, px, py));
            }
        }
    }
}
