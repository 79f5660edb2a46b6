//! Emit: where a photon starts, chosen among the lights in proportion to their power.

use crate::geometry::offset_ray_origin;
use crate::math::{
    Frame, Rgb, Rng, angle_between, sample_uniform_cone, sample_uniform_sphere, uniform_cone_pdf,
    uniform_sphere_pdf,
};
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
// ANCHOR: emit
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
// ANCHOR_END: emit

/// Emits one caustic photon aimed at the mirrors and glass (Jensen's projection maps, with
/// bounding spheres): a light is picked by power and a point on it as in [`emit`], then one
/// specular object uniformly, and a direction uniform in the cone its bounding sphere subtends.
/// The density of the direction is the mixture over all objects' cones, so a direction two cones
/// share is not counted twice, and the photon's power is the light's emission over it: the map
/// stays unbiased for every path that meets a specular object first, which are the only paths a
/// caustic map stores. Photons aimed behind an area light carry nothing and are not emitted
/// (they still count as emitted, as with any photon that stores nothing).
// ANCHOR: aim_caustics
pub fn emit_toward_specular(world: &World, rng: &mut Rng) -> Option<EmittedPhoton> {
    let targets = &world.specular_bounds;
    if targets.is_empty() {
        return emit(world, rng);
    }
    if world.lights.total_luminance() <= 0.0 {
        return None;
    }
    let (light, p_light) = world.lights.pick(rng.next_f32());
    let src = &world.lights.sources[light];
    let (u0, u1) = (rng.next_f32(), rng.next_2d());
    let pick = rng.next_f32();
    let u2 = rng.next_2d();
    let point = src.sample_point(u0, u1);
    let origin = match point {
        Some((y, _, _, _)) => y,
        None => src.position().unwrap_or(Vec3::ZERO),
    };
    let j = ((pick * targets.len() as f32) as usize).min(targets.len() - 1);
    let dir = sample_toward(origin, targets[j], u2);
    let pdf = targets
        .iter()
        .map(|t| toward_pdf(origin, *t, dir))
        .sum::<f32>()
        / targets.len() as f32;
    if pdf.is_nan() || pdf <= 0.0 {
        return None;
    }
    let (power, normal) = match point {
        Some((_, n, area, radiance)) => {
            let cos = dir.dot(n);
            if cos <= 0.0 {
                return None;
            }
            (radiance * (cos * area / pdf), n)
        }
        None => (src.intensity_toward(dir) / pdf, Vec3::ZERO),
    };
    let power = power / p_light;
    if !power.is_finite() || power.max_element() <= 0.0 {
        return None;
    }
    let origin = if normal == Vec3::ZERO {
        origin
    } else {
        offset_ray_origin(origin, normal, world.geometry.scene_scale())
    };
    Some(EmittedPhoton {
        light,
        origin,
        dir,
        power,
    })
}
// ANCHOR_END: aim_caustics

/// A direction from `from` uniform in the cone of the sphere `(center, radius)`, or over all
/// directions when `from` is inside it.
fn sample_toward(from: Vec3, (center, radius): (Vec3, f32), u: glam::Vec2) -> Vec3 {
    let d = center - from;
    let dist = d.length();
    if dist <= radius {
        return sample_uniform_sphere(u);
    }
    let theta = (radius / dist).asin();
    let (local, _) = sample_uniform_cone(u, theta);
    Frame::from_normal(d / dist).to_world(local)
}

/// The density of [`sample_toward`] for direction `dir`.
fn toward_pdf(from: Vec3, (center, radius): (Vec3, f32), dir: Vec3) -> f32 {
    let d = center - from;
    let dist = d.length();
    if dist <= radius {
        return uniform_sphere_pdf();
    }
    let theta = (radius / dist).asin();
    if angle_between(dir, d / dist) <= theta {
        uniform_cone_pdf(theta)
    } else {
        0.0
    }
}
