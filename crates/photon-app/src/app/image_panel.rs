//! The image panel (centre): the render, or two renders compared, with a click to inspect a
//! pixel.

use super::*;

impl PhotonApp {
    /// The image panel: the render, or two renders compared, with a click to inspect a pixel.
    pub(super) fn image_panel(&mut self, ui: &mut egui::Ui) {
        self.image_toolbar(ui);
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
        let (a_label, b_label) = self.compare_labels();
        let mut clicked: Option<egui::Vec2> = None;
        let mut rect_out: Option<egui::Rect> = None;
        let heat = if let Some(t) = self.radius.texture() {
            Some(t.clone())
        } else if self.heatmap {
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
                    let r = split_view(ui, size, self.split, other.as_ref(), &tex);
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
    /// Exposure, zoom and fit, and how a comparison is shown.
    fn image_toolbar(&mut self, ui: &mut egui::Ui) {
        // Sliders are one group each, which the wrapped row cannot break: each starts a new
        // row where this one has no room, so the toolbar never widens the image's panel.
        let room_for = crate::view3d::controls::room_for;
        ui.horizontal_wrapped(|ui| {
            room_for(ui, 200.0);
            if ui
                .add(egui::Slider::new(&mut self.exposure, -5.0..=5.0).text("exposure"))
                .changed()
            {
                self.main.texture = None;
                self.other.texture = None;
                self.diff_texture = None;
            }
            room_for(ui, 200.0);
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
            if let Some(img) = &self.main.image
                && ui
                    .button("copy image")
                    .on_hover_text("copy the image as shown (exposure applied) to the clipboard")
                    .clicked()
            {
                ui.ctx()
                    .copy_image(textures::to_color_image(img, self.exposure));
                self.status = Some(format!("copied the {}×{} image", img.width, img.height));
            }
            if self.compare != Compare::Off {
                ui.radio_value(&mut self.compare_view, CompareView::Split, "split");
                ui.radio_value(
                    &mut self.compare_view,
                    CompareView::SideBySide,
                    "side by side",
                );
                if self.compare_view == CompareView::Split {
                    room_for(ui, 200.0);
                    ui.add(egui::Slider::new(&mut self.split, 0.0..=1.0).text("split"));
                }
            }
        });
    }

    /// The titles of the compared images: (A, the other stream; B, the main one).
    fn compare_labels(&self) -> (String, String) {
        match self.compare {
            Compare::CornerFix => {
                let on = self
                    .main
                    .settings
                    .as_ref()
                    .is_some_and(|s| s.normal_exclusion);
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
        }
    }
}

/// The split view: A (`other`, grey while it renders) left of the slider at `split`, B
/// (`main`) right of it, at `size`; its response (a click inspects a pixel).
fn split_view(
    ui: &mut egui::Ui,
    size: egui::Vec2,
    split: f32,
    other: Option<&egui::TextureHandle>,
    main: &egui::TextureHandle,
) -> egui::Response {
    let (rect, r) = ui.allocate_exact_size(size, egui::Sense::click());
    let x = rect.min.x + rect.width() * split;
    let uv_split = split;
    let left = egui::Rect::from_min_max(rect.min, egui::pos2(x, rect.max.y));
    let right = egui::Rect::from_min_max(egui::pos2(x, rect.min.y), rect.max);
    let painter = ui.painter_at(rect);
    let uv = |a: f32, b: f32| egui::Rect::from_min_max(egui::pos2(a, 0.0), egui::pos2(b, 1.0));
    if let Some(o) = other {
        painter.image(o.id(), left, uv(0.0, uv_split), egui::Color32::WHITE);
    } else {
        painter.rect_filled(left, 0.0, egui::Color32::from_gray(40));
    }
    painter.image(main.id(), right, uv(uv_split, 1.0), egui::Color32::WHITE);
    painter.line_segment(
        [egui::pos2(x, rect.min.y), egui::pos2(x, rect.max.y)],
        egui::Stroke::new(1.5, egui::Color32::from_rgb(255, 220, 60)),
    );
    r
}
