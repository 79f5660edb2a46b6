//! The controls above the 3D view, and its legend.

use super::*;

impl View3d {
    /// The controls above the view: what is drawn and how, then the legend.
    pub fn controls(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut self.wireframe, "wireframe");
            ui.checkbox(&mut self.show_photons, "photons");
            room_for(ui, 150.0);
            egui::ComboBox::from_label("colour")
                .selected_text(self.photon_color.name())
                .show_ui(ui, |ui| {
                    for c in [PhotonColor::Power, PhotonColor::Map, PhotonColor::Bounce] {
                        ui.selectable_value(&mut self.photon_color, c, c.name());
                    }
                });
            // Only with photons: a slider over 0..=0 would clamp the saved count away.
            if self.photon_total > 0 {
                room_for(ui, 220.0);
                ui.add(
                    egui::Slider::new(&mut self.photons_shown, 0..=self.photon_total)
                        .logarithmic(true)
                        .text("shown"),
                );
            }
            if ui
                .button("home")
                .on_hover_text("reset the orbit camera")
                .clicked()
            {
                (self.target, self.yaw, self.pitch, self.distance) = self.home;
            }
            if ui
                .button("copy camera")
                .on_hover_text("copy this view as a `camera` line for a teaching demo file")
                .clicked()
            {
                ui.ctx().copy_text(self.camera_line());
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.add(
                egui::DragValue::new(&mut self.paths_shown)
                    .range(0..=5000)
                    .prefix("paths "),
            );
            room_for(ui, 150.0);
            egui::ComboBox::from_label("map's")
                .selected_text(self.paths_map.name())
                .show_ui(ui, |ui| {
                    for m in [MapKind::Global, MapKind::Caustic] {
                        ui.selectable_value(&mut self.paths_map, m, m.name());
                    }
                });
            room_for(ui, 210.0);
            ui.add(egui::Slider::new(&mut self.kd_depth, 0..=12).text("kd depth"))
                .on_hover_text(
                    "split planes of the kd-tree down to this depth, one colour per level",
                );
            if !self.trees.is_empty() {
                let label = self.trees[self.kd_tree.min(self.trees.len() - 1)]
                    .label
                    .clone();
                room_for(ui, 260.0);
                egui::ComboBox::from_label("tree")
                    .selected_text(label)
                    .show_ui(ui, |ui| {
                        for (i, t) in self.trees.iter().enumerate() {
                            ui.selectable_value(&mut self.kd_tree, i, t.label.clone());
                        }
                    });
            }
            ui.checkbox(&mut self.show_sphere, "gather sphere");
            if self.sphere.is_some()
                && ui
                    .button("focus sphere")
                    .on_hover_text("orbit around the gather sphere, close up")
                    .clicked()
            {
                self.focus_sphere();
            }
        });
        self.legend(ui);
    }

    /// What the colours mean, the kd-tree's levels, and the gather sphere's verdict counts.
    fn legend(&mut self, ui: &mut egui::Ui) {
        let c = |[r, g, b, _]: [u8; 4]| egui::Color32::from_rgb(r, g, b);
        if self.show_photons
            && super::gpu::NO_PHOTON_SPLAT.load(std::sync::atomic::Ordering::Relaxed)
        {
            // Said where the photons are missing, not only on stderr.
            ui.colored_label(
                ui.visuals().warn_fg_color,
                "photons not drawn: this GPU backend has no compute shaders (without a GPU on \
                 Linux, Mesa's Vulkan driver has them: apt-get install mesa-vulkan-drivers)",
            );
        }
        ui.horizontal_wrapped(|ui| {
            if self.show_photons {
                match self.photon_color {
                    PhotonColor::Power => {
                        ui.label("photons: colour and brightness of their power");
                    }
                    PhotonColor::Map => {
                        for k in [PathKind::Direct, PathKind::Indirect, PathKind::Caustic] {
                            swatch(ui, c(palette::kind(k)));
                            ui.label(kind_name(k));
                        }
                    }
                    PhotonColor::Bounce => {
                        ui.label("bounces:");
                        for b in 0..8 {
                            swatch(ui, c(palette::bounce(b)));
                            ui.label(if b == 7 {
                                "7+".to_string()
                            } else {
                                b.to_string()
                            });
                        }
                    }
                }
            }
            if self.paths_shown > 0 && self.paths_are_chain {
                ui.separator();
                ui.label("chain proposals:");
                for (colour, name) in [
                    (palette::EXCHANGED, "exchanged in (visible uniform path)"),
                    (palette::MUTATED, "mutated or fresh tail (accepted)"),
                    (palette::REJECTED, "rejected"),
                ] {
                    swatch(ui, c(colour));
                    ui.label(name);
                }
                swatch(ui, c(palette::STORE));
                ui.label("photons (kept where the camera reads them)");
            } else if self.paths_shown > 0 {
                ui.separator();
                ui.label("paths:");
                for (e, name) in [
                    (BounceEvent::Reflect, "reflect"),
                    (BounceEvent::Refract, "refract"),
                    (BounceEvent::Diffuse, "diffuse"),
                    (BounceEvent::Absorb, "absorbed (roulette)"),
                    (BounceEvent::Escape, "escape"),
                ] {
                    swatch(ui, c(palette::event(e)));
                    ui.label(name);
                }
                swatch(ui, c(palette::STORE));
                ui.label("stored");
            }
        });
        if !self.kd_planes_per_level.is_empty() {
            let counts: Vec<String> = self
                .kd_planes_per_level
                .iter()
                .map(|c| c.to_string())
                .collect();
            ui.label(format!(
                "kd-tree cells: {} levels ({} split planes)",
                self.kd_planes_per_level.len(),
                counts.join(" + ")
            ));
        }
        if let Some(s) = &self.sphere
            && self.show_sphere
        {
            ui.horizontal_wrapped(|ui| {
                for v in Verdict::ALL {
                    let [r, g, b, _] = palette::verdict(v);
                    swatch(ui, egui::Color32::from_rgb(r, g, b));
                    ui.label(format!("{} {}", v.name(), s.count(v)));
                }
            });
        }
    }
}

/// A small filled square of `color`, for legends.
pub fn swatch(ui: &mut egui::Ui, color: egui::Color32) {
    let (r, _) = ui.allocate_exact_size(egui::vec2(10.0, 10.0), egui::Sense::hover());
    ui.painter().rect_filled(r, 1.0, color);
}

/// Starts a new row of a wrapped layout unless `width` is left on this one: a slider or a
/// combo box with its label is placed as one group, which the layout cannot wrap itself, and
/// past the edge it would widen the panel it sits in.
pub(crate) fn room_for(ui: &mut egui::Ui, width: f32) {
    if ui.available_size_before_wrap().x < width {
        ui.end_row();
    }
}
