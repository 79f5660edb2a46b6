//! Emit: where a photon starts, chosen among the lights in proportion to their power.

use super::map::{MapKind, MapSampler};
use crate::geometry::offset_ray_origin;
use crate::light::LightSource;
use crate::math::{
    Frame, Rgb, angle_between, sample_uniform_cone, sample_uniform_sphere, uniform_cone_pdf,
    uniform_sphere_pdf,
};
use crate::sampler::{PathNumbers, dims};
use crate::world::World;
use glam::{Vec2, Vec3};

/// A photon at the moment it leaves its light.
#[derive(Clone, Copy, Debug)]
pub struct EmittedPhoton {
    /// Index of the light it left.
    pub light: usize,
    /// Ray origin (already offset off an area light's surface).
    pub origin: Vec3,
    /// Direction of flight.
    pub dir: Vec3,
    /// The light's surface normal where it left (zero for point and spot lights).
    pub normal: Vec3,
    /// Its power, before the map's `1 / emitted` scale: `Φ_light / P(light)` over the density.
    pub power: Rgb,
}

/// Emits one photon: picks a light by power, then a point and a direction on it (from the
/// sampler's dimensions for them, [`dims`]; the light is chosen by the point's first number,
/// which then places the point on the light).
// ANCHOR: emit
pub fn emit(world: &World, sampler: &mut impl PathNumbers) -> Option<EmittedPhoton> {
    if world.lights.total_luminance() <= 0.0 {
        return None;
    }
    let mut point = sampler.get_2d(dims::LIGHT_POINT);
    let (light, p_light, x) = world.lights.pick_reuse(point.x);
    point.x = x;
    let direction = sampler.get_2d(dims::LIGHT_DIRECTION);
    let e = world.lights.sources[light].emit(point, direction);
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
        normal: e.normal,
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
pub fn emit_toward_specular(
    world: &World,
    sampler: &mut impl PathNumbers,
) -> Option<EmittedPhoton> {
    let targets = &world.specular_bounds;
    if targets.is_empty() {
        return emit(world, sampler);
    }
    if world.lights.total_luminance() <= 0.0 {
        return None;
    }
    let mut u1 = sampler.get_2d(dims::LIGHT_POINT);
    let (light, p_light, x) = world.lights.pick_reuse(u1.x);
    u1.x = x;
    let src = &world.lights.sources[light];
    let pick = sampler.get_1d(dims::AIM_TARGET);
    let u2 = sampler.get_2d(dims::LIGHT_DIRECTION);
    if let Some(env) = src.environment() {
        let (toward, pdf) = env.sample_dir(u2)?;
        // Beyond the whole scene from any target (targets lie inside it).
        let far = 2.0 * env.far(targets[0].0);
        let weight = env.eval(toward) / pdf;
        return aim_from_infinity(targets, (pick, u1), (toward, weight, far), light, p_light);
    }
    if let LightSource::Directional {
        direction,
        irradiance,
        radius,
        center,
    } = src
    {
        let far = 4.0 * radius.max((targets[0].0 - *center).length());
        let aim = (-*direction, *irradiance, far);
        return aim_from_infinity(targets, (pick, u1), aim, light, p_light);
    }
    let point = src.sample_point(u1);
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
        normal,
        power,
    })
}
// ANCHOR_END: aim_caustics

/// A caustic photon from a light at infinity (an environment or a directional light), arriving
/// from `toward` with `weight` (radiance over the direction's density, or the directional
/// light's irradiance): a point uniform on the disc of one specular object's bounding sphere,
/// `far` outside it. The density of the ray across its direction is the mixture over the
/// objects whose disc it crosses (each `1 / (N π r²)`), so a ray two spheres share is not
/// counted twice.
fn aim_from_infinity(
    targets: &[(Vec3, f32)],
    (pick, u1): (f32, glam::Vec2),
    (toward, weight, far): (Vec3, Rgb, f32),
    light: usize,
    p_light: f32,
) -> Option<EmittedPhoton> {
    let j = ((pick * targets.len() as f32) as usize).min(targets.len() - 1);
    let (c, r) = targets[j];
    let d = crate::math::sample_concentric_disk(u1) * r;
    let origin = c + Frame::from_normal(toward).to_world(Vec3::new(d.x, d.y, 0.0)) + toward * far;
    let dir = -toward;
    let density: f32 = targets
        .iter()
        .filter(|(ck, rk)| (*ck - origin).cross(dir).length() <= *rk)
        .map(|(_, rk)| 1.0 / (std::f32::consts::PI * rk * rk))
        .sum::<f32>()
        / targets.len() as f32;
    let power = weight / (density * p_light);
    if !power.is_finite() || power.max_element() <= 0.0 || density <= 0.0 {
        return None;
    }
    Some(EmittedPhoton {
        light,
        origin,
        dir,
        normal: Vec3::ZERO,
        power,
    })
}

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

/// Where a map's first photons leave one light, for the debugger's side-by-side view of the
/// samplers: positions in the light's own unit square and directions on the unit disc.
#[derive(Clone, Debug, Default)]
pub struct EmissionPattern {
    /// Each photon's start in the light's unit square: a mesh light's bounding rectangle in
    /// the plane of its first triangle (whose first edge sets the axes), a sphere's
    /// (φ / 2π, (1 + cos θ) / 2) — both uniform for photons uniform by area. Empty for point
    /// and spot lights, which emit from one point.
    pub positions: Vec<Vec2>,
    /// Each photon's direction projected onto the plane of the surface it left (a spot's
    /// axis; a point light's z axis, upper half only): the unit disc, which cosine-distributed
    /// directions cover uniformly (Nusselt's analogue).
    pub directions: Vec<Vec2>,
    /// How many paths it took (other lights' photons, and a point light's lower half, are
    /// skipped).
    pub paths: u64,
}

/// The first `n` photons the global map's paths send from light `light` with sampler `kind`
/// and seed `seed` — exactly the photons the photon pass emits first (same paths, same
/// numbers, [`MapSampler`]), projected for drawing ([`EmissionPattern`]). Gives up after
/// 200 paths per photon asked for (a light with a tiny share of the power).
pub fn emission_pattern(
    world: &World,
    light: usize,
    kind: crate::sampler::SamplerKind,
    seed: u64,
    n: usize,
) -> EmissionPattern {
    let mut out = EmissionPattern::default();
    let Some(src) = world.lights.sources.get(light) else {
        return out;
    };
    let sampler = MapSampler::of(kind, seed, MapKind::Global);
    let mut starts = Vec::new();
    let max_paths = (n as u64).saturating_mul(200).max(1000);
    while out.directions.len() < n && out.paths < max_paths {
        let path = out.paths;
        out.paths += 1;
        let Some(e) = emit(world, &mut sampler.path(path)) else {
            continue;
        };
        if e.light != light {
            continue;
        }
        let frame = match src {
            LightSource::Spot { frame, .. } => *frame,
            _ if e.normal != Vec3::ZERO => Frame::from_normal(e.normal),
            _ => Frame::from_normal(Vec3::Z),
        };
        let local = frame.to_local(e.dir);
        if local.z < 0.0 {
            // A point light's lower half would land on the same disc.
            continue;
        }
        out.directions.push(Vec2::new(local.x, local.y));
        starts.push(e.origin);
    }
    match src {
        LightSource::AreaMesh { tris, .. } => {
            let [p0, e1, _, n] = tris[0];
            let x = e1.normalize_or_zero();
            let y = n.cross(x);
            let plane = |p: Vec3| Vec2::new((p - p0).dot(x), (p - p0).dot(y));
            let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
            for &[q0, f1, f2, _] in tris {
                for v in [q0, q0 + f1, q0 + f2] {
                    lo = lo.min(plane(v));
                    hi = hi.max(plane(v));
                }
            }
            let size = (hi - lo).max(Vec2::splat(1e-12));
            out.positions = starts
                .iter()
                .map(|&p| ((plane(p) - lo) / size).clamp(Vec2::ZERO, Vec2::ONE))
                .collect();
        }
        LightSource::AreaSphere { center, .. } => {
            out.positions = starts
                .iter()
                .map(|&p| {
                    let d = (p - *center).normalize_or_zero();
                    let phi = d.y.atan2(d.x).rem_euclid(std::f32::consts::TAU);
                    Vec2::new(phi / std::f32::consts::TAU, (1.0 + d.z) / 2.0)
                })
                .collect();
        }
        LightSource::Point { .. }
        | LightSource::Spot { .. }
        | LightSource::Projector(_)
        | LightSource::Environment(_)
        | LightSource::Directional { .. } => {}
    }
    out
}
