//! The parameter panel (left): the scene, the photon settings, the comparison and the
//! reference, each control made from the settings schema.

use super::*;

impl PhotonApp {
    /// The parameter panel: each section below, then a new render if a setting changed.
    pub(super) fn settings_panel(&mut self, ui: &mut egui::Ui) {
        self.scene_section(ui);
        ui.separator();
        let mut restart = self.photon_settings(ui);
        restart |= self.component_menu(ui);
        ui.separator();
        restart |= self.render_section(ui);
        ui.separator();
        restart |= self.compare_section(ui);
        ui.separator();
        self.reference_section(ui);
        ui.separator();
        self.save_section(ui);
        if restart {
            self.start(ui.ctx());
        }
    }

    /// The scene: its name, the file field, Open, Browse… and Demo…, and the last load error.
    fn scene_section(&mut self, ui: &mut egui::Ui) {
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
        // What the file gives that is read but not modelled, as `photon info` lists it.
        if let Some(s) = &self.scene
            && !s.unmodelled.is_empty()
        {
            let title = format!("read, not modelled ({})", s.unmodelled.len());
            egui::CollapsingHeader::new(title).show(ui, |ui| {
                for line in &s.unmodelled {
                    ui.label(egui::RichText::new(line).small());
                }
            });
        }
    }

    /// The photon pass's, the estimate's and the eye pass's settings, each control made from
    /// the settings schema; true if one changed.
    fn photon_settings(&mut self, ui: &mut egui::Ui) -> bool {
        let mut restart = false;
        // The diffuse area the automatic radius is derived from, once a render has built the world.
        let area = self.prepared.as_ref().map(|p| p.world.diffuse_area);
        if let Some(s) = &mut self.scene {
            let media = s.has_media();
            let st = &mut s.settings;
            ui.strong("photon pass");
            restart |=
                controls::drag(ui, st, "global_photons", "global photons ", 1000.0).changed();
            restart |=
                controls::drag(ui, st, "caustic_photons", "caustic photons ", 1000.0).changed();
            restart |= controls::drag(ui, st, "seed", "seed ", 1.0).changed();
            let tracing = photon_core::scene::schema::by_flag("photon-tracing");
            egui::ComboBox::from_label("photon tracing")
                .selected_text(st.photon_tracing.name())
                .show_ui(ui, |ui| {
                    use photon_core::scene::PhotonTracing;
                    for t in [PhotonTracing::Uniform, PhotonTracing::Adaptive] {
                        restart |= ui
                            .selectable_value(&mut st.photon_tracing, t, t.name())
                            .changed();
                    }
                })
                .response
                .on_hover_text(tracing.map_or("", |s| s.doc));
            ui.strong("estimate (no re-tracing)");
            restart |= controls::drag(ui, st, "lookup_size", "k ", 1.0).changed();
            restart |= radius_row(ui, st, area, &mut self.radius);
            // The radius the render derives: a fifth of the global one.
            let global = match (st.auto_radius, area) {
                (true, Some(a)) => st.auto_radius_for(a),
                _ => st.global_lookup_radius,
            };
            let caustic = st.caustic_radius_for(global);
            restart |= controls::drag_or_auto(
                ui,
                st,
                "caustic_lookup_radius",
                "caustic radius ",
                0.002,
                caustic,
            );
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
            // greyed out, and a scene that asks for them is refused as on the command line.
            ui.add_enabled_ui(!media, |ui| {
                restart |= controls::drag(ui, st, "final_gather", "final gather rays ", 1.0)
                    .on_disabled_hover_text(NOT_WITH_MEDIA)
                    .changed();
                ui.horizontal(|ui| {
                    restart |= controls::drag(ui, st, "sppm_passes", "SPPM passes ", 1.0)
                        .on_disabled_hover_text(NOT_WITH_MEDIA)
                        .changed();
                    if st.sppm_passes > 0 {
                        restart |= controls::slider(ui, st, "sppm_alpha", "α").changed();
                    }
                });
            });
            if media {
                ui.label(if st.final_gather > 0 || st.sppm_passes > 0 {
                    "this scene has a medium: final gathering and SPPM are not available, \
                     and the render is refused until they are off"
                } else {
                    "this scene has a medium: final gathering and SPPM are not available"
                });
            }
            restart |= ui
                .checkbox(&mut st.normal_exclusion, "corner fix (normal exclusion)")
                .changed();
            if st.normal_exclusion {
                restart |= controls::slider(ui, st, "normal_threshold", "min cos").changed();
            }
            ui.strong("eye pass");
            restart |= controls::spp(ui, &mut s.spp).changed();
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
        restart
    }

    /// Which part of the light transport the image shows; true if it changed.
    fn component_menu(&mut self, ui: &mut egui::Ui) -> bool {
        let mut restart = false;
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
        restart
    }

    /// Render and Cancel, the progress bar, a failed render's reason and the photon maps'
    /// figures; true if Render was pressed.
    fn render_section(&mut self, ui: &mut egui::Ui) -> bool {
        let mut restart = false;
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
        restart
    }

    /// The comparison: off, the corner fix or another remedy before/after, or pinned A against
    /// the current B; true if it changed.
    fn compare_section(&mut self, ui: &mut egui::Ui) -> bool {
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
        self.compare != before
    }

    /// The reference image: load one, and the render's relMSE against it with its heat map.
    fn reference_section(&mut self, ui: &mut egui::Ui) {
        ui.strong("reference");
        let hover = "an EXR reference image (e.g. rendered by Mitsuba 3)";
        if path_and_button(ui, &mut self.reference_input, 150.0, hover, "Load") {
            self.load_reference();
        }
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
    }

    /// Saving the image and screenshots.
    fn save_section(&mut self, ui: &mut egui::Ui) {
        ui.strong("save");
        let hover = ".png (as shown, exposure applied) or .exr (linear)";
        if path_and_button(ui, &mut self.save_input, 120.0, hover, "Save image") {
            self.save_image();
        }
        if ui.button("Screenshot").clicked() {
            let ctx = ui.ctx().clone();
            self.screenshot(&ctx);
        }
        if let Some(s) = &self.status {
            ui.label(s);
        }
    }
}

/// A file-path field `width` points wide with `hover` as its tooltip, and a button `label`
/// beside it; true when the button is clicked.
fn path_and_button(
    ui: &mut egui::Ui,
    path: &mut String,
    width: f32,
    hover: &str,
    label: &str,
) -> bool {
    ui.horizontal(|ui| {
        ui.add(egui::TextEdit::singleline(path).desired_width(width))
            .on_hover_text(hover);
        ui.button(label).clicked()
    })
    .inner
}

/// The global radius's row (the value, or the automatic one the render uses, and the *auto* and
/// *adaptive* switches) and the radius heat map's switch and legend. True if a setting changed.
fn radius_row(
    ui: &mut egui::Ui,
    st: &mut PhotonSettings,
    area: Option<f32>,
    radius: &mut super::radius_view::RadiusView,
) -> bool {
    let mut restart = false;
    ui.horizontal(|ui| {
        match (st.auto_radius, area) {
            // The radius the render uses, not the fixed one it would fall back to.
            (true, Some(a)) => {
                ui.label(format!("radius {:.4}", st.auto_radius_for(a)));
            }
            _ => {
                ui.add_enabled_ui(!st.auto_radius, |ui| {
                    restart |= controls::drag(ui, st, "global_lookup_radius", "radius ", 0.005).changed();
                });
            }
        }
        restart |= ui
            .checkbox(&mut st.auto_radius, "auto")
            .on_hover_text("2 √(k A / (π N)): twice the radius holding k photons on average over the diffuse area A")
            .changed();
        restart |= ui
            .checkbox(&mut st.adaptive_radius, "adaptive")
            .on_hover_text("each estimate keeps the k/4 to 4k nearest photons whose estimated bias and noise balance (the radius above is then only the search's limit)")
            .changed();
    });
    ui.checkbox(&mut radius.on, "radius heat map")
        .on_hover_text(
            "show, in place of the image, the gather radius each pixel's indirect \
         estimate used (its first sample), on a log scale",
        );
    if radius.on {
        ui.label(radius.legend());
    }
    restart
}
