//! The sampler comparison: the first photons the photon pass emits from one light, drawn for
//! every sampler side by side — where they leave the light and which way they go — with each
//! pattern's star discrepancy, so a student sees the clumps and holes of independent numbers
//! and how Halton and Sobol avoid them.

use photon_core::World;
use photon_core::light::LightSource;
use photon_core::math::sequence::star_discrepancy;
use photon_core::photon::emit::{EmissionPattern, emission_pattern};
use photon_core::sampler::SamplerKind;

/// Photons the star discrepancy is measured over (it costs O(n³)).
pub const DISCREPANCY_POINTS: usize = 256;

/// One sampler's pattern.
#[derive(Clone, Debug)]
pub struct Pattern {
    /// The sampler.
    pub kind: SamplerKind,
    /// The emitted photons, projected.
    pub emission: EmissionPattern,
    /// Star discrepancy of the first [`DISCREPANCY_POINTS`] positions (None for a point or
    /// spot light, which has no area).
    pub discrepancy: Option<f64>,
}

/// The window's state.
#[derive(Default)]
pub struct SamplerPatterns {
    /// The window is open.
    pub open: bool,
    /// Photons drawn per sampler.
    pub count: usize,
    /// The light shown.
    pub light: usize,
    /// What the patterns were computed for: the scene's name, its lights' number and power, the
    /// seed, the count and the light (not the world itself: an estimate-only change makes a
    /// new world over the same photons).
    made_for: Option<(String, usize, [u32; 3], u64, usize, usize)>,
    /// The patterns, one per sampler in [`SamplerKind::ALL`] order.
    pub patterns: Vec<Pattern>,
}

/// The patterns of every sampler for `light` of `world`: the first `count` photons.
pub fn patterns(world: &World, light: usize, count: usize) -> Vec<Pattern> {
    let seed = world.scene.settings.seed;
    SamplerKind::ALL
        .into_iter()
        .map(|kind| {
            let emission = emission_pattern(world, light, kind, seed, count);
            let first: Vec<(f32, f32)> = emission
                .positions
                .iter()
                .take(DISCREPANCY_POINTS)
                .map(|p| (p.x, p.y))
                .collect();
            let discrepancy = (!first.is_empty()).then(|| star_discrepancy(&first));
            Pattern {
                kind,
                emission,
                discrepancy,
            }
        })
        .collect()
}

impl SamplerPatterns {
    /// Recomputes the patterns if the scene, the count or the light changed.
    pub fn update(&mut self, world: &World) {
        if self.count == 0 {
            self.count = 256;
        }
        let lights = world.lights.sources.len();
        if self.light >= lights {
            self.light = 0;
        }
        let key = (
            world.scene.name.clone(),
            lights,
            world.lights.total_power.to_array().map(f32::to_bits),
            world.scene.settings.seed,
            self.count,
            self.light,
        );
        if self.made_for.as_ref() != Some(&key) {
            self.patterns = if lights == 0 {
                Vec::new()
            } else {
                patterns(world, self.light, self.count)
            };
            self.made_for = Some(key);
        }
    }

    /// The window's contents.
    pub fn ui(&mut self, ui: &mut egui::Ui, world: Option<&World>) {
        let Some(world) = world else {
            ui.label("no scene yet");
            return;
        };
        ui.label(
            "The first photons the photon pass emits from one light, for each sampler. \
             Independent numbers clump and leave holes; Halton and Sobol spread every prefix \
             evenly — fewer blotches in the photon map at the same count. Star discrepancy: \
             the largest difference, over boxes anchored at a corner of the light, between a \
             box's share of the photons and its share of the area (independent points: about \
             1/√n; low-discrepancy ones: about (log n)²/n).",
        );
        ui.horizontal(|ui| {
            ui.label("photons");
            for n in [64usize, 256, 1024, 4096] {
                ui.selectable_value(&mut self.count, n, n.to_string());
            }
            let lights = &world.lights.sources;
            if lights.len() == 1 {
                ui.label(format!("from {}", light_name(world, 0)));
            } else if lights.len() > 1 {
                egui::ComboBox::from_label("light")
                    .selected_text(light_name(world, self.light))
                    .show_ui(ui, |ui| {
                        for i in 0..lights.len() {
                            ui.selectable_value(&mut self.light, i, light_name(world, i));
                        }
                    });
            }
        });
        self.update(world);
        if self.patterns.is_empty() {
            ui.label("this scene has no light");
            return;
        }
        let side = ((ui.available_width() - 24.0) / 3.0).clamp(110.0, 200.0);
        ui.columns(3, |cols| {
            for (ui, p) in cols.iter_mut().zip(&self.patterns) {
                ui.strong(p.kind.name());
                if !p.emission.positions.is_empty() {
                    ui.label("where they leave the light");
                    draw_square(ui, side, &p.emission.positions);
                    if let Some(d) = p.discrepancy {
                        ui.label(format!(
                            "star discrepancy {d:.4} (first {})",
                            p.emission.positions.len().min(DISCREPANCY_POINTS)
                        ));
                    }
                }
                ui.label("which way they go (projected on the disc)");
                draw_disc(ui, side, &p.emission.directions);
            }
        });
    }
}

/// A light's name for the menu: its kind and shape.
fn light_name(world: &World, i: usize) -> String {
    let Some(l) = world.lights.sources.get(i) else {
        return "none".into();
    };
    let shape = match l {
        LightSource::AreaMesh { shape, .. } | LightSource::AreaSphere { shape, .. } => world
            .scene
            .shapes
            .get(*shape as usize)
            .map(|s| format!(" '{}'", s.name))
            .unwrap_or_default(),
        _ => String::new(),
    };
    format!("{} {i}{shape}", l.kind_name())
}

/// Points in the unit square, drawn in a square of `side` points.
fn draw_square(ui: &mut egui::Ui, side: f32, points: &[glam::Vec2]) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::hover());
    let p = ui.painter_at(rect);
    p.rect_filled(rect, 0.0, egui::Color32::from_gray(18));
    p.rect_stroke(
        rect,
        0.0,
        egui::Stroke::new(1.0, egui::Color32::from_gray(90)),
        egui::StrokeKind::Inside,
    );
    let r = dot_radius(side, points.len());
    for q in points {
        let at = rect.min + egui::vec2(q.x * side, (1.0 - q.y) * side);
        p.circle_filled(at, r, egui::Color32::from_rgb(255, 210, 120));
    }
}

/// Points in the unit disc, drawn in a disc of diameter `side`.
fn draw_disc(ui: &mut egui::Ui, side: f32, points: &[glam::Vec2]) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::hover());
    let p = ui.painter_at(rect);
    let c = rect.center();
    let radius = side / 2.0 - 1.0;
    p.circle_filled(c, radius, egui::Color32::from_gray(18));
    p.circle_stroke(
        c,
        radius,
        egui::Stroke::new(1.0, egui::Color32::from_gray(90)),
    );
    let r = dot_radius(side, points.len());
    for q in points {
        let at = c + egui::vec2(q.x, -q.y) * radius;
        p.circle_filled(at, r, egui::Color32::from_rgb(140, 200, 255));
    }
}

/// Dots small enough that `n` of them leave the square mostly empty.
fn dot_radius(side: f32, n: usize) -> f32 {
    (side / (n.max(1) as f32).sqrt() * 0.12).clamp(0.7, 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On the default scene's area light, the low-discrepancy samplers' first photons are
    /// measurably more even than independent ones: what the window shows is what it says.
    #[test]
    fn low_discrepancy_patterns_are_more_even_on_the_light() {
        let scene = photon_scene::load_str(
            photon_scene::DEFAULT_SCENE,
            "default",
            std::path::Path::new("."),
            &[],
        )
        .unwrap();
        let world = World::new(scene);
        let ps = patterns(&world, 0, 256);
        assert_eq!(ps.len(), 3);
        for p in &ps {
            assert_eq!(p.emission.positions.len(), 256, "{:?}", p.kind);
            assert_eq!(p.emission.directions.len(), 256);
            assert!(
                p.emission
                    .directions
                    .iter()
                    .all(|d| d.length() <= 1.0 + 1e-4)
            );
        }
        let d: Vec<f64> = ps.iter().map(|p| p.discrepancy.unwrap()).collect();
        assert!(d[1] < d[0] / 2.0 && d[2] < d[0] / 2.0, "{d:?}");
    }
}
