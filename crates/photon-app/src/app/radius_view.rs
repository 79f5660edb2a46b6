//! The radius heat map: the gather radius each pixel's indirect estimate used, on a log colour
//! scale, in place of the image — where the adaptive radius narrowed (edges, corners, light
//! changing fast) and where it widened (flat, evenly lit walls).
//!
//! The map is the render's own (`photon_core::render::radius_map`): the first sample of every
//! pixel through the same eye pass, made on a thread of its own once the photon maps are ready
//! and made again when they or the estimate's settings change.

use photon_core::photon::PhotonMaps;
use photon_core::render::inspect::EyeSamples;
use photon_core::render::radius_map::{RadiusMap, radius_map};
use photon_core::world::World;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, channel};

/// The radius heat map's state.
#[derive(Default)]
pub(crate) struct RadiusView {
    /// Shown in place of the image.
    pub on: bool,
    /// The map, and the world it was made for (held, so it is compared by identity: the app
    /// makes a new world for every render, with the settings the estimate used).
    map: Option<(Arc<World>, Arc<RadiusMap>)>,
    /// Its texture.
    texture: Option<egui::TextureHandle>,
    /// A map being made, for the world it is made for.
    job: Option<(Arc<World>, Receiver<RadiusMap>)>,
}

/// The samples the map replays: every pixel's first, as the first pass of the app's render
/// and the pixel inspector's first camera path take it.
pub(crate) fn samples(world: &World) -> EyeSamples {
    EyeSamples {
        seed: crate::worker::eye_seed(&world.scene.settings),
        spp: 1,
        passes: 1,
    }
}

impl RadiusView {
    /// The finished map for `world`, if there is one.
    pub fn map_for(&self, world: &Arc<World>) -> Option<&RadiusMap> {
        self.map
            .as_ref()
            .filter(|(w, _)| Arc::ptr_eq(w, world))
            .map(|(_, m)| &**m)
    }

    /// The texture to show, if the map is on and made.
    pub fn texture(&self) -> Option<&egui::TextureHandle> {
        self.on.then_some(self.texture.as_ref()).flatten()
    }

    /// Starts, collects and turns into a texture the map for `world` and `maps` (the render
    /// on show) while the view is on.
    pub fn update(&mut self, ctx: &egui::Context, world: &Arc<World>, maps: &Arc<PhotonMaps>) {
        if !self.on {
            return;
        }
        if let Some((jw, rx)) = &self.job
            && let Ok(m) = rx.try_recv()
        {
            if Arc::ptr_eq(jw, world) {
                self.texture = Some(ctx.load_texture(
                    "radius heat-map",
                    colours(&m),
                    egui::TextureOptions::NEAREST,
                ));
                self.map = Some((world.clone(), Arc::new(m)));
            }
            self.job = None;
        }
        let current = self
            .map
            .as_ref()
            .is_some_and(|(w, _)| Arc::ptr_eq(w, world));
        let running = self
            .job
            .as_ref()
            .is_some_and(|(w, _)| Arc::ptr_eq(w, world));
        if !current && !running {
            self.texture = None;
            let (tx, rx) = channel();
            let (w, maps, ctx) = (world.clone(), maps.clone(), ctx.clone());
            std::thread::spawn(move || {
                let size = (w.scene.film.width, w.scene.film.height);
                let m = radius_map(&w, &maps, size, &samples(&w));
                let _ = tx.send(m);
                ctx.request_repaint();
            });
            self.job = Some((world.clone(), rx));
        }
    }

    /// The legend: the radius range the colours span, or that the map is being made.
    pub fn legend(&self) -> String {
        match self.map.as_ref().and_then(|(_, m)| m.range()) {
            _ if self.job.is_some() => "radius heat map: being made…".into(),
            Some((lo, hi)) => format!(
                "radius {lo:.4} (black) … {hi:.4} (white), log scale; grey: no indirect estimate"
            ),
            None => "radius heat map: no indirect estimate in view".into(),
        }
    }
}

/// The map's colours: [`photon_core::image::heat_color`]'s ramp over the log of the radius,
/// from the smallest (black) to the largest (white); grey where no estimate was made.
pub fn colours(m: &RadiusMap) -> egui::ColorImage {
    let (lo, hi) = m.range().unwrap_or((1.0, 1.0));
    let span = (hi / lo).ln().max(1e-6);
    let pixels = m
        .radius
        .iter()
        .map(|&r| {
            if !r.is_finite() {
                return egui::Color32::from_gray(96);
            }
            let t = (r / lo).ln() / span;
            // heat_color's ramp runs over 10⁻⁴..1: t in [0, 1] mapped onto it.
            let [cr, cg, cb] = photon_core::image::heat_color(10f32.powf(4.0 * t - 4.0));
            egui::Color32::from_rgb((cr * 255.0) as u8, (cg * 255.0) as u8, (cb * 255.0) as u8)
        })
        .collect();
    egui::ColorImage::new([m.width as usize, m.height as usize], pixels)
}
