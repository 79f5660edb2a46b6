//! Presenting a teaching demo: its slides, each setting the app up (settings, comparison,
//! pixel, camera, stepper phase), and the bar that moves between them.

use super::commands::Command;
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
                self.queue(Command::Slide(0));
                self.queue(Command::Fullscreen(true));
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
        // A slide that names no room: the 3D view beside the image, or the image alone for a
        // side-by-side comparison (three images across need the width).
        let named = slide.actions.iter().find_map(|a| match a {
            Action::Room(r) => Some(*r),
            _ => None,
        });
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
                Action::Pixel(x, y) => self.queue(Command::Inspect(x, y)),
                Action::FocusSphere(on) => self.queue(Command::Focus(on)),
                Action::Camera([x, y, z, yaw, pitch, d]) => {
                    // A saved camera wins over focusing on the sphere.
                    self.unqueue(|c| matches!(c, Command::Focus(_)));
                    self.queue(Command::Orbit(glam::Vec3::new(x, y, z), yaw, pitch, d));
                }
                Action::Step(p) => {
                    self.stepper.open = p.is_some();
                    self.unqueue(|c| matches!(c, Command::Step(_)));
                    if let Some(p) = p {
                        self.queue(Command::Step(p));
                    }
                }
                Action::KdDepth(d) => self.view3d.kd_depth = d,
                Action::Paths(n) => self.view3d.paths_shown = n,
                Action::Photons(n) => self.view3d.photons_shown = n,
                Action::Colour(c) => self.view3d.photon_color = c,
                Action::Room(_) => {}
            }
        }
        let side_by_side =
            self.compare != Compare::Off && self.compare_view == CompareView::SideBySide;
        self.layout.demo_room = named.unwrap_or(if side_by_side {
            crate::demo::Room::Image
        } else {
            crate::demo::Room::View3d
        });
        self.layout.demo_inspector = self.layout.demo_room == crate::demo::Room::Inspector;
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
            self.queue(Command::Fullscreen(false));
        } else if let Some(i) = go {
            self.queue(Command::Slide(i));
        }
    }
}
