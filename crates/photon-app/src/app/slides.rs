//! Presenting a teaching demo: its slides, each setting the app up (settings, comparison,
//! pixel, camera, stepper phase), and the bar that moves between them.

use super::*;

impl PhotonApp {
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
    pub(super) fn apply_slide(&mut self, i: usize, ctx: &egui::Context) {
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
                        // Every photon setting by its flag name, checked by the schema; a
                        // value it refuses is reported, never clamped or dropped silently.
                        let set = if name == "spp" {
                            value
                                .parse::<u32>()
                                .ok()
                                .filter(|n| (schema::SPP.0..=schema::SPP.1).contains(n))
                                .map(|n| s.spp = n)
                                .ok_or_else(|| {
                                    format!(
                                        "'{value}' is not allowed (allowed: {} to {})",
                                        schema::SPP.0,
                                        schema::SPP.1
                                    )
                                })
                        } else {
                            schema::apply_flag(&mut s.settings, &name, &value)
                        };
                        if let Err(why) = set {
                            self.error = Some(format!("demo: set {name} {value}: {why}"));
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
    pub(super) fn demo_bar(&mut self, ui: &mut egui::Ui) {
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
    pub(super) fn apply_pending(&mut self) {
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
}
