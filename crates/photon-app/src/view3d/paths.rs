//! The photon paths layer: the first paths of a map, re-traced by the core — or, where adaptive
//! tracing built the map, the first proposals of its chain 0, replayed by the core and coloured
//! by what the chain decided (exchanged in, mutated, rejected).

use super::draw::{cross, line};
use super::{View3d, layer, palette};
use crate::stepper::record::{PathEvent, chain_guide, record_chain, record_path_with};
use glam::Vec3;
use gpu::{FlatVertex, LayerKind};
use photon_core::observe::BounceEvent;
use photon_core::photon::map::MapSampler;

use super::gpu;

impl View3d {
    /// Rebuilds the paths layer when the count or the map changed.
    pub(super) fn update_paths(&mut self) {
        let key = (self.paths_shown, self.paths_map);
        if key == self.paths_key {
            return;
        }
        self.paths_key = key;
        let (Some(world), Some(maps)) = (&self.world, &self.maps) else {
            return;
        };
        let built = maps.get(self.paths_map).is_some();
        if self.paths_shown == 0 || !built {
            self.paths = None;
            return;
        }
        let mut v = Vec::new();
        let far = self.scene_size * 0.3;
        let mark = self.scene_size * 0.004;
        // The stepper's recordings of the core's own paths: one recorder for both.
        let paths: Vec<(Vec<PathEvent>, Option<[u8; 4]>)> =
            match chain_guide(world, maps, self.paths_map) {
                Some((guide, pass)) => {
                    record_chain(world, (self.paths_map, &pass), &guide, self.paths_shown)
                        .into_iter()
                        .map(|p| (p.events, Some(palette::proposal(&p.step))))
                        .collect()
                }
                None => {
                    let sampler = MapSampler::new(&world.scene.settings, self.paths_map);
                    (0..self.paths_shown as u64)
                        .map(|p| (record_path_with(world, self.paths_map, &sampler, p), None))
                        .collect()
                }
            };
        self.paths_are_chain = paths.first().is_some_and(|p| p.1.is_some());
        for (events, colour) in paths {
            draw_path(&mut v, &events, colour, (far, mark));
        }
        self.paths = Some(layer("paths", LayerKind::Lines, &v));
    }
}

/// One path's segments, coloured by the event at their end (or all `colour`), with a cross
/// where it stored a photon.
fn draw_path(
    v: &mut Vec<FlatVertex>,
    events: &[PathEvent],
    colour: Option<[u8; 4]>,
    (far, mark): (f32, f32),
) {
    let events = events.iter().filter_map(|e| match e {
        PathEvent::Emit { origin, .. } => Some((*origin, None, false)),
        PathEvent::Bounce { point, event } => Some((*point, Some(*event), false)),
        PathEvent::Store { photon, .. } => Some((photon.pos(), None, true)),
        PathEvent::Decide { .. } => None,
    });
    let mut last: Option<Vec3> = None;
    for (p, event, stored) in events {
        if stored {
            cross(v, p, mark, palette::STORE);
            continue;
        }
        let tint = |e: BounceEvent| colour.unwrap_or(palette::event(e));
        match (last, event) {
            (Some(a), Some(BounceEvent::Escape)) => {
                // The core reports a unit step along the ray; draw it out of the scene.
                let dir = (p - a).normalize_or_zero();
                line(v, a, a + dir * far, tint(BounceEvent::Escape));
            }
            (Some(a), Some(e)) => line(v, a, p, tint(e)),
            _ => {}
        }
        last = Some(p);
    }
}
