//! Emit: where a photon starts, chosen among the lights in proportion to their power.

use crate::geometry::offset_ray_origin;
use crate::math::{Rgb, Rng};
use crate::world::World;
use glam::Vec3;

/// A photon at the moment it leaves its light.
#[derive(Clone, Copy, Debug)]
pub struct EmittedPhoton {
    /// Index of the light it left.
    pub light: usize,
    /// Ray origin (already offset off an area light's surface).
    pub origin: Vec3,
    /// Direction of flight.
    pub dir: Vec3,
    /// Its power, before the map's `1 / emitted` scale: `Φ_light / P(light)` over the density.
    pub power: Rgb,
}

/// Emits one photon: picks a light by power, then a point and a direction on it.
pub fn emit(world: &World, rng: &mut Rng) -> Option<EmittedPhoton> {
    if world.lights.total_luminance() <= 0.0 {
        return None;
    }
    let (light, p_light) = world.lights.pick(rng.next_f32());
    let u = [
        rng.next_f32(),
        rng.next_f32(),
        rng.next_f32(),
        rng.next_f32(),
        rng.next_f32(),
    ];
    let e = world.lights.sources[light].emit(u);
    let power = e.power / p_light;
    if !power.is_finite() || power.max_element() <= 0.0 {
        return None;
    }
    let origin = if e.normal == Vec3::ZERO {
        e.origin
    } else {
        offset_ray_origin(e.origin, e.normal, world.geometry.scene_scale())
    };
    Some(EmittedPhoton {
        light,
        origin,
        dir: e.dir,
        power,
    })
}
