//! Where the panels go: the settings on the left, the inspector on the right, the 3D view
//! beside the image (or below it, or hidden: the user's choice, remembered), the image in the
//! middle taking the room that is left. A presented demo folds the settings and the inspector
//! away: the image shares the screen with what the slide names (`room 3d|image|inspector`).

use super::*;

/// Where the 3D view sits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Placement {
    /// To the right of the image (the default: a window is wider than tall).
    #[default]
    Beside,
    /// Below the image.
    Below,
    /// Not shown (the image takes all the room).
    Hidden,
}

impl Placement {
    /// Every placement, in the order the selector lists them.
    pub const ALL: [Self; 3] = [Self::Beside, Self::Below, Self::Hidden];

    /// The name saved between runs and shown in the selector.
    pub fn name(self) -> &'static str {
        match self {
            Self::Beside => "beside",
            Self::Below => "below",
            Self::Hidden => "hidden",
        }
    }

    /// The placement saved as `name`.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }
}

/// The layout's state.
#[derive(Clone, Debug, Default)]
pub struct Layout {
    /// Where the 3D view sits.
    pub place: Placement,
    /// While presenting a demo: the settings panel unfolded.
    pub demo_settings: bool,
    /// While presenting a demo: the inspector unfolded.
    pub demo_inspector: bool,
    /// While presenting a demo: what the slide gives the room beside the image.
    pub demo_room: crate::demo::Room,
}

/// The smallest width or height the 3D view's panel is given.
const VIEW_MIN: f32 = 240.0;
/// The room the 3D view always leaves the image (so opening the inspector narrows the view,
/// not the image).
const IMAGE_MIN: f32 = 400.0;
/// The 3D view's first share of the room beside (or below) the image.
const VIEW_SHARE: f32 = 0.4;

impl PhotonApp {
    /// Where the 3D view sits.
    pub fn placement(&self) -> Placement {
        self.layout.place
    }

    /// Puts the 3D view beside or below the image, or hides it.
    pub fn set_placement(&mut self, place: Placement) {
        self.layout.place = place;
    }

    /// Draws the panels around the image, then the image in what is left.
    pub(super) fn panels(&mut self, ui: &mut egui::Ui) {
        let presenting = self.demo.is_some();
        if !presenting || self.layout.demo_settings {
            egui::Panel::left("settings")
                .default_size(270.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| self.settings_panel(ui));
                });
        }
        if self.inspection.is_some() && (!presenting || self.layout.demo_inspector) {
            egui::Panel::right("inspector")
                .default_size(330.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| self.inspector_panel(ui));
                });
        }
        self.copy_breakdown(ui.ctx());
        self.tool_windows(ui.ctx());
        self.view3d_panel(ui, presenting);
        egui::CentralPanel::default().show(ui, |ui| self.image_panel(ui));
    }

    /// The 3D view's panel where the user placed it: at first two fifths of the room, so the
    /// image keeps the larger part (a square image then fills the height of a 1280 × 800
    /// window); after that the divider is where it was dragged (egui keeps a panel's size, per
    /// placement, and in demos on its own).
    fn view3d_panel(&mut self, ui: &mut egui::Ui, presenting: bool) {
        let room = ui.available_size();
        let id = |base: &str| {
            if presenting {
                format!("{base}-demo")
            } else {
                base.to_string()
            }
        };
        let place = match (presenting, self.layout.demo_room) {
            (false, _) => self.layout.place,
            (true, crate::demo::Room::View3d) => Placement::Beside,
            (true, _) => Placement::Hidden,
        };
        // Beside: the room's width is shared; below: its height.
        let (panel, extent) = match place {
            Placement::Beside => (egui::Panel::right(id("view3d-beside")), room.x),
            Placement::Below => (egui::Panel::bottom(id("view3d-below")), room.y),
            Placement::Hidden => {
                egui::Panel::bottom(id("view3d-hidden"))
                    .resizable(false)
                    .show(ui, |ui| self.view_bar(ui));
                return;
            }
        };
        panel
            .resizable(true)
            .default_size((extent * VIEW_SHARE).clamp(VIEW_MIN, extent.max(VIEW_MIN)))
            .size_range(VIEW_MIN..=(extent - IMAGE_MIN).max(VIEW_MIN))
            .show(ui, |ui| self.view3d_contents(ui));
    }

    /// The 3D view with its bar and controls, all within the panel's width (so that no row
    /// of controls widens the panel beyond where its divider was left).
    fn view3d_contents(&mut self, ui: &mut egui::Ui) {
        let width = ui.available_width();
        ui.set_max_width(width);
        self.view_bar(ui);
        self.view3d.controls(ui);
        let size = egui::vec2(width, ui.available_height()).max(egui::vec2(64.0, 64.0));
        if self.has_3d {
            self.view3d.show(ui, size);
        } else {
            ui.label("the 3D view needs the wgpu renderer");
        }
    }

    /// The tools' toggles, where the 3D view goes, and (in a demo) the folded panels.
    fn view_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.toggle_value(&mut self.stepper.open, "Step through…")
                .on_hover_text("the algorithm one photon, one split, one candidate at a time");
            ui.toggle_value(&mut self.charts.open, "Charts…")
                .on_hover_text(
                    "photon power, photons per bounce, gather radii, speed against error",
                );
            ui.toggle_value(&mut self.samplers.open, "Sampler patterns…")
                .on_hover_text("the first photons each sampler emits from a light, side by side");
            if self.demo.is_none() {
                crate::view3d::controls::room_for(ui, 140.0);
                egui::ComboBox::from_id_salt("view3d-place")
                    .selected_text(format!("3D view {}", self.layout.place.name()))
                    .show_ui(ui, |ui| {
                        for p in Placement::ALL {
                            ui.selectable_value(&mut self.layout.place, p, p.name());
                        }
                    })
                    .response
                    .on_hover_text("the 3D view beside the image, below it, or hidden");
            } else {
                use crate::demo::Room;
                let mut shown = self.layout.demo_room == Room::View3d;
                if ui
                    .toggle_value(&mut shown, "3D view")
                    .on_hover_text("the 3D view beside the image, or the image alone")
                    .changed()
                {
                    self.layout.demo_room = if shown { Room::View3d } else { Room::Image };
                }
                ui.toggle_value(&mut self.layout.demo_settings, "settings")
                    .on_hover_text("unfold the settings panel (folded while presenting)");
                if self.inspection.is_some() {
                    ui.toggle_value(&mut self.layout.demo_inspector, "inspector")
                        .on_hover_text("unfold the pixel inspector (folded while presenting)");
                }
            }
        });
    }

    /// The stepper, charts and sampler windows, where open.
    fn tool_windows(&mut self, ctx: &egui::Context) {
        self.stepper_window(ctx);
        if self.charts.open {
            if let (Some(p), Some(img)) = (&self.prepared, &self.main.image) {
                self.charts
                    .update(&p.world, &p.maps, (img.width, img.height), ctx);
            }
            let mut open = true;
            tool_window("Charts", &mut open, [420.0, 600.0], [560.0, 40.0])
                .show(ctx, |ui| self.charts.ui(ui));
            self.charts.open = open;
        }
        if self.samplers.open {
            let mut open = true;
            let world = self.prepared.as_ref().map(|p| p.world.clone());
            tool_window("Sampler patterns", &mut open, [640.0, 620.0], [420.0, 40.0])
                .show(ctx, |ui| self.samplers.ui(ui, world.as_deref()));
            self.samplers.open = open;
        }
    }

    /// Copies the inspected pixel's breakdown when *copy* was clicked, or on Ctrl+C (⌘C)
    /// while no text field has the keyboard (there Ctrl+C copies the field's selection).
    fn copy_breakdown(&mut self, ctx: &egui::Context) {
        let ctrl_c = ctx.input(|i| i.events.iter().any(|e| matches!(e, egui::Event::Copy)));
        let typing = ctx.memory(|m| m.focused().is_some());
        let asked = std::mem::take(&mut self.copy_requested) || (ctrl_c && !typing);
        if let Some(ins) = &self.inspection
            && asked
            && !self.inspector_text.is_empty()
        {
            ctx.copy_text(self.inspector_text.clone());
            let (x, y) = ins.pixel;
            self.status = Some(format!("copied pixel {x}, {y}'s breakdown"));
        }
    }
}
