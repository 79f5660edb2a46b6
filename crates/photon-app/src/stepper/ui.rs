//! The stepper's controls, its explanation panel and what the current step draws in 3D.

use super::record::{QueryEvent, Recording};
use super::{Phase, Shown, Step, Timeline};
use crate::view3d::palette;
use glam::Vec3;
use photon_core::World;
use photon_core::kdtree::{KdCell, KdTree};
use photon_core::photon::{PathKind, PhotonMaps};
use photon_core::render::inspect::PixelInspection;
use std::sync::Arc;

/// The stepper's state.
pub struct Stepper {
    /// The window is open.
    pub open: bool,
    /// The steps (once recorded).
    pub timeline: Option<Timeline>,
    /// The current step.
    pub index: usize,
    /// Playing.
    pub playing: bool,
    /// Steps per second when playing.
    pub speed: f32,
    acc: f32,
    /// Photon paths to record.
    pub paths: usize,
    /// kd-tree levels to record.
    pub depth: u32,
    /// What the recording was made for (maps, pixel): re-recorded when either changes.
    made_for: Option<(usize, Option<(u32, u32)>)>,
    world: Option<Arc<World>>,
    pub(super) maps: Option<Arc<PhotonMaps>>,
    pub(super) camera_eye: Vec3,
    pub(super) eye_path: Vec<Vec3>,
    /// Bumped at every new recording.
    pub generation: u64,
}

impl Default for Stepper {
    fn default() -> Self {
        Self {
            open: false,
            timeline: None,
            index: 0,
            playing: false,
            speed: 4.0,
            acc: 0.0,
            paths: 3,
            depth: 6,
            made_for: None,
            world: None,
            maps: None,
            camera_eye: Vec3::ZERO,
            eye_path: Vec::new(),
            generation: 0,
        }
    }
}

pub(super) const DIM: [u8; 4] = [110, 110, 120, 255];
pub(super) const BRIGHT: [u8; 4] = [255, 255, 255, 255];

impl Stepper {
    /// Records again if the photon maps or the selected pixel changed since the last recording.
    pub fn update(
        &mut self,
        world: &Arc<World>,
        maps: &Arc<PhotonMaps>,
        inspection: Option<&PixelInspection>,
    ) {
        let key = (Arc::as_ptr(maps) as usize, inspection.map(|i| i.pixel));
        if self.made_for == Some(key) {
            return;
        }
        self.made_for = Some(key);
        let phase = self.current().map(|s| s.phase);
        let rec = Recording::new(world, maps, self.paths, self.depth, inspection);
        let t = Timeline::new(rec);
        // Stay in the same phase when only the pixel changed.
        self.index = phase.and_then(|p| t.first_of(p)).unwrap_or(0);
        self.timeline = Some(t);
        self.generation += 1;
        self.world = Some(world.clone());
        self.maps = Some(maps.clone());
        self.camera_eye = world.scene.camera.to_world.transform_point3(Vec3::ZERO);
        self.eye_path = inspection.map_or(Vec::new(), |i| i.hits.iter().map(|h| h.point).collect());
    }

    /// Forces a new recording (after the number of paths or levels changed).
    pub fn rerecord(&mut self) {
        self.made_for = None;
    }

    /// The current step.
    pub fn current(&self) -> Option<&Step> {
        self.timeline.as_ref()?.steps.get(self.index)
    }

    /// Steps recorded.
    pub fn len(&self) -> usize {
        self.timeline.as_ref().map_or(0, |t| t.steps.len())
    }

    /// True before anything is recorded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Moves to step `i` (clamped).
    pub fn go(&mut self, i: usize) {
        self.index = i.min(self.len().saturating_sub(1));
    }

    /// The tree the build recording is of.
    pub(super) fn tree(&self) -> Option<&KdTree> {
        self.maps
            .as_ref()?
            .global
            .as_ref()?
            .part(PathKind::Indirect)
            .map(|p| &p.tree)
    }

    /// The kd-tree cells the current step has built so far (from the recorded splits).
    pub fn drawn_cells(&self) -> Vec<KdCell> {
        let Some(t) = &self.timeline else {
            return Vec::new();
        };
        let count = match self.current().map(|s| s.shown) {
            Some(Shown::Splits { count }) => count,
            _ if self.current().is_some_and(|s| s.phase > Phase::Balance) => usize::MAX,
            _ => 0,
        };
        t.recording
            .build
            .as_ref()
            .map_or(Vec::new(), |b| b.cells(count))
    }

    /// The search's candidates after the current step (map-wide index, squared distance),
    /// nearest first, and the squared radius: reconstructed from the recorded accepts as the
    /// search keeps them (the candidates inside the current radius).
    pub fn candidates(&self) -> (Vec<(usize, f32)>, f32) {
        let Some(px) = self
            .timeline
            .as_ref()
            .and_then(|t| t.recording.pixel.as_ref())
        else {
            return (Vec::new(), 0.0);
        };
        let count = match self.current().map(|s| s.shown) {
            Some(Shown::Search { count }) => count,
            _ if self.current().is_some_and(|s| s.phase > Phase::Locate) => px.events.len(),
            _ => 0,
        };
        let mut r2 = px.query.max_d2;
        let mut cands: Vec<(usize, f32)> = Vec::new();
        for e in &px.events[..count.min(px.events.len())] {
            if let QueryEvent::Accept {
                node,
                d2,
                r2: after,
            } = *e
            {
                cands.push((node, d2));
                r2 = after;
            }
        }
        // A candidate farther than the current radius was cut when the buffer was trimmed to
        // the k nearest.
        cands.retain(|c| c.1 <= r2);
        cands.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        cands.truncate(px.query.k);
        (cands, r2)
    }

    /// Advances playback by `dt` seconds; true if the step changed.
    pub fn tick(&mut self, dt: f32) -> bool {
        if !self.playing || self.is_empty() {
            return false;
        }
        self.acc += dt * self.speed;
        let n = self.acc.floor() as usize;
        if n == 0 {
            return false;
        }
        self.acc -= n as f32;
        let before = self.index;
        self.go(self.index + n);
        if self.index + 1 >= self.len() {
            self.playing = false;
        }
        self.index != before
    }

    /// What the current step says: its phase, its explanation, and for the build the photon
    /// arrays, for the search its candidates.
    fn step_text(&self, ui: &mut egui::Ui, step: &Step, n: usize) {
        let Some(t) = &self.timeline else {
            return;
        };
        ui.strong(format!(
            "{} — step {} of {}",
            step.phase.name(),
            self.index + 1,
            n
        ));
        ui.label(&step.text);
        ui.small(format!("more: {}", step.phase.chapter()));
        if let Shown::Splits { count } = step.shown
            && let Some(b) = &t.recording.build
        {
            array_strip(ui, b, count);
        }
        if step.phase == Phase::Locate {
            let (c, r2) = self.candidates();
            let near: Vec<String> = c
                .iter()
                .take(8)
                .map(|(_, d2)| format!("{:.4}", d2.sqrt()))
                .collect();
            let kth = t
                .recording
                .pixel
                .as_ref()
                .and_then(|p| c.get(p.query.k.saturating_sub(1)))
                .map_or(String::new(), |(_, d2)| {
                    format!(", k-th nearest {:.4}", d2.sqrt())
                });
            ui.label(format!(
                "candidates: {} (nearest: {}{}); search radius {:.4}{kth}",
                c.len(),
                near.join(", "),
                if c.len() > 8 { ", …" } else { "" },
                r2.sqrt()
            ));
            ui.small(
                "The search keeps up to 2k candidates and cuts them back to the k nearest when \
                 the buffer fills, so its radius can be a little larger than the k-th distance \
                 until the end.",
            );
        }
    }

    /// The stepper window's contents; true if the step changed.
    pub fn ui(&mut self, ui: &mut egui::Ui) -> bool {
        let before = self.index;
        let Some(t) = &self.timeline else {
            ui.label("waiting for the photon maps…");
            return false;
        };
        let n = t.steps.len();
        let cur_phase = t.steps.get(self.index).map(|s| s.phase);
        let summary = format!(
            "recorded: {} paths, {} splits, {} search events — {:.1} KB",
            t.recording.paths.len(),
            t.recording.build.as_ref().map_or(0, |b| b.splits.len()),
            t.recording.pixel.as_ref().map_or(0, |p| p.events.len()),
            t.recording.bytes() as f64 / 1024.0
        );
        let has_pixel = t.recording.pixel.is_some();
        let mut jump: Option<usize> = None;
        ui.horizontal_wrapped(|ui| {
            for p in Phase::ALL {
                let first = t.first_of(p);
                let r = ui.add_enabled(
                    first.is_some(),
                    egui::Button::selectable(cur_phase == Some(p), p.name()),
                );
                if r.clicked() {
                    jump = first;
                }
            }
        });
        let end_of_phase = cur_phase.and_then(|p| t.last_of(p));
        ui.horizontal(|ui| {
            if ui
                .button("|< first")
                .on_hover_text("the first step")
                .clicked()
            {
                jump = Some(0);
            }
            if ui.button("< back").clicked() {
                jump = Some(self.index.saturating_sub(1));
            }
            let play = if self.playing { "pause" } else { "play" };
            if ui.button(play).clicked() {
                self.playing = !self.playing;
            }
            if ui.button("step >").clicked() {
                jump = Some(self.index + 1);
            }
            if ui
                .button("end of phase >|")
                .on_hover_text("jump to the last step of this phase")
                .clicked()
            {
                jump = end_of_phase;
            }
            ui.add(
                egui::Slider::new(&mut self.speed, 0.5..=200.0)
                    .logarithmic(true)
                    .text("steps/s"),
            );
        });
        let mut idx = self.index;
        if ui
            .add(
                egui::Slider::new(&mut idx, 0..=n.saturating_sub(1))
                    .text("step")
                    .clamping(egui::SliderClamping::Always),
            )
            .changed()
        {
            jump = Some(idx);
        }
        if let Some(step) = t.steps.get(self.index) {
            ui.separator();
            self.step_text(ui, step, n);
        }
        ui.separator();
        ui.horizontal_wrapped(|ui| {
            let mut changed = ui
                .add(
                    egui::DragValue::new(&mut self.paths)
                        .range(1..=super::record::MAX_PATHS)
                        .prefix("paths "),
                )
                .changed();
            changed |= ui
                .add(
                    egui::DragValue::new(&mut self.depth)
                        .range(1..=super::record::MAX_BUILD_DEPTH)
                        .prefix("kd levels "),
                )
                .changed();
            if changed {
                self.rerecord();
            }
            ui.small(summary);
        });
        if !has_pixel {
            ui.small("click a pixel of the image to step through its search, estimate and shading");
        }
        if let Some(j) = jump {
            self.go(j);
        }
        self.index != before
    }
}

/// The photon array of the tree being built: in photon's in-order layout every subtree is one
/// run (each split's median marked at its index); below, the same splits in Jensen's heap
/// layout (node j of depth d at index 2ᵈ − 1 + j), where the levels are far apart.
fn array_strip(ui: &mut egui::Ui, b: &super::record::BuildRecording, count: usize) {
    let cells = b.cells(count);
    let w = ui.available_width().min(520.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(w, 44.0), egui::Sense::hover());
    let p = ui.painter_at(rect);
    let row =
        |y: f32| egui::Rect::from_min_size(rect.min + egui::vec2(0.0, y), egui::vec2(w, 16.0));
    let in_order = row(0.0);
    let heap = row(24.0);
    p.rect_filled(in_order, 0.0, egui::Color32::from_gray(45));
    p.rect_filled(heap, 0.0, egui::Color32::from_gray(45));
    let n = b.len.max(1) as f32;
    let current = count
        .checked_sub(1)
        .and_then(|i| b.splits.get(i))
        .map(|s| s.node);
    // The heap row spans the nodes of the levels drawn (2^levels − 1 of them): the top of a
    // heap is its first few entries, the rest of the array holds the deeper levels.
    let levels = cells.iter().map(|c| c.depth + 1).max().unwrap_or(1);
    let heap_span = ((1u64 << levels) - 1) as f32;
    for c in &cells {
        let Some((_, _, m)) = c.split else { continue };
        let [r, g, bl, _] = palette::level(c.depth);
        let col = egui::Color32::from_rgb(r, g, bl);
        if Some(m) == current {
            let x0 = in_order.min.x + c.range.0 as f32 / n * w;
            let x1 = in_order.min.x + c.range.1 as f32 / n * w;
            p.rect_filled(
                egui::Rect::from_min_max(
                    egui::pos2(x0, in_order.min.y),
                    egui::pos2(x1, in_order.max.y),
                ),
                0.0,
                egui::Color32::from_gray(90),
            );
        }
        let x = in_order.min.x + m as f32 / n * w;
        p.line_segment(
            [egui::pos2(x, in_order.min.y), egui::pos2(x, in_order.max.y)],
            egui::Stroke::new(1.5, col),
        );
        // Heap index of this node: its position among the cells of its depth.
        let j = cells
            .iter()
            .filter(|o| o.depth == c.depth && o.range.0 < c.range.0)
            .count();
        let hi = (1usize << c.depth) - 1 + j;
        let x = heap.min.x + (hi as f32 + 0.5) / heap_span * w;
        p.line_segment(
            [egui::pos2(x, heap.min.y), egui::pos2(x, heap.max.y)],
            egui::Stroke::new(1.5, col),
        );
    }
    p.text(
        in_order.right_top() + egui::vec2(-4.0, 1.0),
        egui::Align2::RIGHT_TOP,
        "in order (photon)",
        egui::FontId::proportional(10.0),
        egui::Color32::from_gray(200),
    );
    p.text(
        heap.right_top() + egui::vec2(-4.0, 1.0),
        egui::Align2::RIGHT_TOP,
        format!(
            "heap order (Jensen): its first {} entries",
            heap_span as u64
        ),
        egui::FontId::proportional(10.0),
        egui::Color32::from_gray(200),
    );
}
