//! Lights: emission sampling (where photons start) and direct sampling (shadow rays).
//!
//! Area lights are the front sides of emissive shapes, point and spot lights come from the scene.
//! Photons are shared among lights in proportion to their power ([`Lights::pick`]).

use crate::math::{
    Frame, Rgb, angle_between, luminance, sample_cosine_hemisphere, sample_uniform_cone,
    sample_uniform_sphere, sample_uniform_triangle, uniform_cone_pdf,
};
use crate::scene::{Light, Scene, ShapeGeometry};
use glam::{Mat4, Vec2, Vec3};
use std::f32::consts::PI;

/// One light, ready for sampling.
#[derive(Clone, Debug)]
pub enum LightSource {
    /// A mesh with an area emitter on its front side.
    AreaMesh {
        /// Emitted radiance.
        radiance: Rgb,
        /// Owning shape.
        shape: u32,
        /// Triangles with normals.
        tris: Vec<EmitTriPub>,
        /// Cumulative area, for picking a triangle by area.
        cdf: Vec<f32>,
        /// Total area.
        area: f32,
    },
    /// A sphere with an area emitter on its outside (inside when flipped).
    AreaSphere {
        /// Emitted radiance.
        radiance: Rgb,
        /// Owning shape.
        shape: u32,
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
        /// Emits inward.
        flip: bool,
    },
    /// Isotropic point light.
    Point {
        /// Position.
        position: Vec3,
        /// Intensity, W/sr.
        intensity: Rgb,
    },
    /// Spot light.
    Spot {
        /// Position.
        position: Vec3,
        /// Frame whose normal is the beam axis.
        frame: Frame,
        /// Intensity at the centre, W/sr.
        intensity: Rgb,
        /// Cut-off half-angle, radians.
        cutoff: f32,
        /// Full-intensity half-angle, radians.
        beam_width: f32,
    },
}

/// A public view of an area-light triangle (for the debugger's drawing).
pub type EmitTriPub = [Vec3; 4];

/// A photon leaving a light.
#[derive(Clone, Copy, Debug)]
pub struct Emission {
    /// Start point.
    pub origin: Vec3,
    /// Direction of flight.
    pub dir: Vec3,
    /// Surface normal at the start (zero for point and spot lights): the ray origin is offset along it.
    pub normal: Vec3,
    /// `Le cos / (pdf_area · pdf_dir)` per channel: the power of one photon if it were the only one.
    pub power: Rgb,
}

/// A sampled direction toward a light, for a shadow ray.
#[derive(Clone, Copy, Debug)]
pub struct DirectSample {
    /// Unit direction from the shading point to the light.
    pub wi: Vec3,
    /// Distance to the light point.
    pub dist: f32,
    /// The sampled point on the light (the shadow ray's end).
    pub point: Vec3,
    /// Incident radiance times the geometry term over the pdf (cosine at the receiver excluded).
    pub value: Rgb,
    /// Normal at the light point (zero for point lights), for offsetting the shadow ray's end.
    pub light_normal: Vec3,
}

/// Linear-in-angle spot falloff, as in Mitsuba 3, of the angle `theta` from the spot's axis.
///
/// Takes the angle, not its cosine: for a spot of 0.01° every cosine inside the cone rounds to 1
/// in f32, and the falloff could not tell the centre from the edge.
pub fn spot_falloff(theta: f32, cutoff: f32, beam_width: f32) -> f32 {
    if theta >= cutoff {
        return 0.0;
    }
    if theta <= beam_width {
        return 1.0;
    }
    ((cutoff - theta) / (cutoff - beam_width).max(1e-12)).clamp(0.0, 1.0)
}

impl LightSource {
    /// Emitted power (W) per channel.
    pub fn power(&self) -> Rgb {
        match self {
            Self::AreaMesh { radiance, area, .. } => *radiance * (*area * PI),
            Self::AreaSphere {
                radiance, radius, ..
            } => *radiance * (4.0 * PI * radius * radius * PI),
            Self::Point { intensity, .. } => *intensity * (4.0 * PI),
            Self::Spot {
                intensity,
                cutoff,
                beam_width,
                ..
            } => {
                // ∫ falloff dω over the cone, by the midpoint rule in θ (smooth integrand).
                let n = 2048;
                let mut s = 0.0;
                for i in 0..n {
                    let th = (i as f32 + 0.5) / n as f32 * cutoff;
                    s += spot_falloff(th, *cutoff, *beam_width) * th.sin();
                }
                *intensity * (2.0 * PI * s * cutoff / n as f32)
            }
        }
    }

    // ANCHOR: light_emit
    /// A photon leaving this light from two uniform pairs: where (`u1`) and which way (`u2`).
    pub fn emit(&self, u1: Vec2, u2: Vec2) -> Emission {
        if let Some((origin, n, area, radiance)) = self.sample_area_point(u1) {
            let dir = Frame::from_normal(n).to_world(sample_cosine_hemisphere(u2));
            return Emission {
                origin,
                dir,
                normal: n,
                power: radiance * (area * PI),
            };
        }
        match self {
            Self::AreaMesh { .. } | Self::AreaSphere { .. } => unreachable!("handled above"),
            Self::Point {
                position,
                intensity,
            } => Emission {
                origin: *position,
                dir: sample_uniform_sphere(u1),
                normal: Vec3::ZERO,
                power: *intensity * (4.0 * PI),
            },
            Self::Spot {
                position,
                frame,
                intensity,
                cutoff,
                beam_width,
            } => {
                let (local, theta) = sample_uniform_cone(u1, *cutoff);
                let f = spot_falloff(theta, *cutoff, *beam_width);
                Emission {
                    origin: *position,
                    dir: frame.to_world(local),
                    normal: Vec3::ZERO,
                    power: *intensity * (f / uniform_cone_pdf(*cutoff)),
                }
            }
        }
    }

    // ANCHOR_END: light_emit

    /// A direction from `p` toward this light from a uniform pair, for a shadow ray.
    pub fn sample_direct(&self, p: Vec3, u1: Vec2) -> Option<DirectSample> {
        let area_sample = |y: Vec3, n: Vec3, radiance: Rgb, area: f32| {
            let d = y - p;
            let dist2 = d.length_squared();
            let dist = dist2.sqrt();
            if dist <= 0.0 {
                return None;
            }
            let wi = d / dist;
            let cos_l = -wi.dot(n);
            if cos_l <= 0.0 {
                return None;
            }
            Some(DirectSample {
                wi,
                dist,
                point: y,
                value: radiance * (cos_l * area / dist2),
                light_normal: n,
            })
        };
        if let Some((y, n, area, radiance)) = self.sample_area_point(u1) {
            return area_sample(y, n, radiance, area);
        }
        match self {
            Self::AreaMesh { .. } | Self::AreaSphere { .. } => unreachable!("handled above"),
            Self::Point {
                position,
                intensity,
            } => {
                let d = *position - p;
                let dist2 = d.length_squared();
                let dist = dist2.sqrt();
                (dist > 0.0).then(|| DirectSample {
                    wi: d / dist,
                    dist,
                    point: *position,
                    value: *intensity / dist2,
                    light_normal: Vec3::ZERO,
                })
            }
            Self::Spot {
                position,
                frame,
                intensity,
                cutoff,
                beam_width,
            } => {
                let d = *position - p;
                let dist2 = d.length_squared();
                let dist = dist2.sqrt();
                if dist <= 0.0 {
                    return None;
                }
                let wi = d / dist;
                let f = spot_falloff(angle_between(-wi, frame.n), *cutoff, *beam_width);
                (f > 0.0).then(|| DirectSample {
                    wi,
                    dist,
                    point: *position,
                    value: *intensity * (f / dist2),
                    light_normal: Vec3::ZERO,
                })
            }
        }
    }

    /// For area lights: a point uniform by area with its front normal, the total area and the
    /// radiance; `None` for point and spot lights. Photon emission and shadow rays share it.
    /// A mesh's triangle is chosen by `u.x` (by area), which is then stretched back over
    /// [0, 1): one pair places the point, so a stratified pair stays stratified over the
    /// whole light (a separate number for the triangle would split the pattern at random).
    fn sample_area_point(&self, u: Vec2) -> Option<(Vec3, Vec3, f32, Rgb)> {
        match self {
            Self::AreaMesh {
                radiance,
                tris,
                cdf,
                area,
                ..
            } => {
                let (i, x) = pick_cdf_reuse(cdf, u.x);
                let [p0, e1, e2, n] = tris[i];
                let (b1, b2) = sample_uniform_triangle(Vec2::new(x, u.y));
                Some((p0 + e1 * b1 + e2 * b2, n, *area, *radiance))
            }
            Self::AreaSphere {
                radiance,
                center,
                radius,
                flip,
                ..
            } => {
                let n = sample_uniform_sphere(u);
                let y = *center + n * *radius;
                Some((
                    y,
                    if *flip { -n } else { n },
                    4.0 * PI * radius * radius,
                    *radiance,
                ))
            }
            Self::Point { .. } | Self::Spot { .. } => None,
        }
    }

    /// A point on an area light uniform by area, with its normal, the light's area and
    /// radiance, from a uniform pair (`None` for point and spot lights).
    pub fn sample_point(&self, u: Vec2) -> Option<(Vec3, Vec3, f32, Rgb)> {
        self.sample_area_point(u)
    }

    /// Where a point or spot light sits (`None` for area lights).
    pub fn position(&self) -> Option<Vec3> {
        match self {
            Self::Point { position, .. } | Self::Spot { position, .. } => Some(*position),
            Self::AreaMesh { .. } | Self::AreaSphere { .. } => None,
        }
    }

    /// The radiant intensity (W/sr) of a point or spot light in direction `dir` (zero for area
    /// lights and outside a spot's cone).
    pub fn intensity_toward(&self, dir: Vec3) -> Rgb {
        match self {
            Self::Point { intensity, .. } => *intensity,
            Self::Spot {
                frame,
                intensity,
                cutoff,
                beam_width,
                ..
            } => *intensity * spot_falloff(angle_between(dir, frame.n), *cutoff, *beam_width),
            Self::AreaMesh { .. } | Self::AreaSphere { .. } => Rgb::ZERO,
        }
    }

    /// The emitting area of an area light (`None` for point and spot lights).
    pub fn area(&self) -> Option<f32> {
        match self {
            Self::AreaMesh { area, .. } => Some(*area),
            Self::AreaSphere { radius, .. } => Some(4.0 * PI * radius * radius),
            Self::Point { .. } | Self::Spot { .. } => None,
        }
    }

    /// A short name for reports.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::AreaMesh { .. } | Self::AreaSphere { .. } => "area",
            Self::Point { .. } => "point",
            Self::Spot { .. } => "spot",
        }
    }

    /// True for lights of zero size (point, spot): no path tracer can see them through glass.
    pub fn is_delta(&self) -> bool {
        matches!(self, Self::Point { .. } | Self::Spot { .. })
    }
}

/// [`pick_cdf`], and `u` stretched over [0, 1) within the picked entry's share: uniform again,
/// and independent of the pick, so the same number can go on to place the sample (in f64, so
/// the stretch loses no more of the number's 24 bits than the entry's share takes).
fn pick_cdf_reuse(cdf: &[f32], u: f32) -> (usize, f32) {
    let i = pick_cdf(cdf, u);
    let total = *cdf.last().unwrap_or(&0.0) as f64;
    let lo = if i == 0 { 0.0 } else { cdf[i - 1] as f64 };
    let width = cdf.get(i).map_or(total, |&c| c as f64) - lo;
    let x = if width > 0.0 {
        (u as f64 * total - lo) / width
    } else {
        0.5
    };
    (i, (x as f32).clamp(0.0, 1.0 - f32::EPSILON / 2.0))
}

fn pick_cdf(cdf: &[f32], u: f32) -> usize {
    let total = *cdf.last().unwrap_or(&0.0);
    let x = u * total;
    cdf.partition_point(|&c| c <= x)
        .min(cdf.len().saturating_sub(1))
}

/// All lights of a scene, with the power-proportional choice among them.
#[derive(Clone, Debug, Default)]
pub struct Lights {
    /// The lights.
    pub sources: Vec<LightSource>,
    /// Cumulative luminance power.
    cdf: Vec<f32>,
    /// Total power per channel.
    pub total_power: Rgb,
    /// The medium each light's photons start in: a point or spot light's own, an area light's
    /// shape's exterior.
    pub media: Vec<Option<u32>>,
}

impl Lights {
    /// Collects the emissive shapes and the point and spot lights of `scene`.
    pub fn build(scene: &Scene) -> Self {
        let mut sources = Vec::new();
        for (si, shape) in scene.shapes.iter().enumerate() {
            let Some(radiance) = shape.emission else {
                continue;
            };
            match &shape.geometry {
                ShapeGeometry::Mesh(m) => {
                    let mut tris = Vec::new();
                    let mut cdf = Vec::new();
                    let mut acc = 0.0;
                    for t in &m.indices {
                        let [a, b, c] = t.map(|i| m.positions[i as usize]);
                        let cr = (b - a).cross(c - a);
                        let ar = 0.5 * cr.length();
                        if ar <= 0.0 || !ar.is_finite() {
                            continue;
                        }
                        acc += ar;
                        tris.push([a, b - a, c - a, cr.normalize()]);
                        cdf.push(acc);
                    }
                    if acc > 0.0 {
                        sources.push(LightSource::AreaMesh {
                            radiance,
                            shape: si as u32,
                            tris,
                            cdf,
                            area: acc,
                        });
                    }
                }
                ShapeGeometry::Sphere {
                    center,
                    radius,
                    flip_normals,
                } => sources.push(LightSource::AreaSphere {
                    radiance,
                    shape: si as u32,
                    center: *center,
                    radius: *radius,
                    flip: *flip_normals,
                }),
            }
        }
        for l in &scene.lights {
            sources.push(match l {
                Light::Point {
                    position,
                    intensity,
                    ..
                } => LightSource::Point {
                    position: *position,
                    intensity: *intensity,
                },
                Light::Spot {
                    to_world,
                    intensity,
                    cutoff,
                    beam_width,
                    ..
                } => spot_from(to_world, *intensity, *cutoff, *beam_width),
            });
        }
        let mut cdf = Vec::new();
        let mut acc = 0.0;
        let mut total_power = Rgb::ZERO;
        for s in &sources {
            let p = s.power();
            total_power += p;
            acc += luminance(p).max(0.0);
            cdf.push(acc);
        }
        // Area lights come first (one per emissive shape), then the scene's point and spot
        // lights in order.
        let mut media: Vec<Option<u32>> = sources
            .iter()
            .filter_map(|s| match s {
                LightSource::AreaMesh { shape, .. } | LightSource::AreaSphere { shape, .. } => {
                    Some(scene.shapes[*shape as usize].exterior)
                }
                _ => None,
            })
            .collect();
        media.extend(scene.lights.iter().map(|l| match l {
            Light::Point { medium, .. } | Light::Spot { medium, .. } => *medium,
        }));
        debug_assert_eq!(media.len(), sources.len());
        Self {
            sources,
            cdf,
            total_power,
            media,
        }
    }

    /// Total luminance power: zero means no photon can be emitted.
    pub fn total_luminance(&self) -> f32 {
        *self.cdf.last().unwrap_or(&0.0)
    }

    /// The probability that [`Lights::pick`] picks light `i`.
    pub fn pick_probability(&self, i: usize) -> f32 {
        let prev = if i == 0 { 0.0 } else { self.cdf[i - 1] };
        (self.cdf[i] - prev) / self.total_luminance()
    }

    /// The solid-angle density with which that light's shadow-ray sample from `from` (a point
    /// uniform over its area, see [`LightSource::sample_direct`]; every light gets one) lands
    /// at `at` with normal `n` on the area light of shape `shape`; zero if that shape emits
    /// nothing. Multiple importance sampling weighs a BSDF-sampled hit on a light with it.
    pub fn direct_pdf(&self, shape: u32, from: Vec3, at: Vec3, n: Vec3) -> f32 {
        let Some(area) = self.sources.iter().find_map(|s| match s {
            LightSource::AreaMesh { shape: sh, .. } | LightSource::AreaSphere { shape: sh, .. }
                if *sh == shape =>
            {
                s.area()
            }
            _ => None,
        }) else {
            return 0.0;
        };
        let d = at - from;
        let dist2 = d.length_squared();
        let cos_l = (d.dot(n) / dist2.sqrt()).abs();
        if cos_l <= 0.0 || area <= 0.0 {
            return 0.0;
        }
        dist2 / (cos_l * area)
    }

    /// Picks a light in proportion to its power: `(index, probability)`.
    pub fn pick(&self, u: f32) -> (usize, f32) {
        let i = pick_cdf(&self.cdf, u);
        (i, self.pick_probability(i))
    }

    /// [`Lights::pick`], and `u` stretched back over [0, 1) within the light's share: a photon
    /// places itself on its light with the same number, so an even set of numbers stays even
    /// on every light.
    pub fn pick_reuse(&self, u: f32) -> (usize, f32, f32) {
        let (i, x) = pick_cdf_reuse(&self.cdf, u);
        (i, self.pick_probability(i), x)
    }
}

fn spot_from(to_world: &Mat4, intensity: Rgb, cutoff: f32, beam_width: f32) -> LightSource {
    let position = to_world.transform_point3(Vec3::ZERO);
    let axis = to_world.transform_vector3(Vec3::Z).normalize_or(Vec3::Z);
    LightSource::Spot {
        position,
        frame: Frame::from_normal(axis),
        intensity,
        cutoff,
        beam_width,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spot_power_matches_closed_form_without_transition() {
        let s = LightSource::Spot {
            position: Vec3::ZERO,
            frame: Frame::from_normal(Vec3::Z),
            intensity: Rgb::ONE,
            cutoff: 0.5,
            beam_width: 0.5,
        };
        let expect = 2.0 * PI * (1.0 - 0.5f32.cos());
        assert!((s.power().x - expect).abs() < 1e-3 * expect);
    }

    #[test]
    fn falloff_is_linear_in_angle() {
        let (c, b) = (0.4f32, 0.2f32);
        assert_eq!(spot_falloff(0.0, c, b), 1.0);
        assert!((spot_falloff(0.3, c, b) - 0.5).abs() < 1e-6);
        assert_eq!(spot_falloff(0.5, c, b), 0.0);
    }
}
