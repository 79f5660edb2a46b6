//! The lights of a scene together: built from the scene, chosen among by power.

use super::env::{EnvLight, EnvMap};
use super::{LightSource, SpotTexture};
use crate::math::{Frame, Rgb, luminance};
use crate::scene::{Light, Scene, ShapeGeometry};
use crate::texture::Colour;
use glam::{Mat3, Mat4, Vec2, Vec3};

/// [`pick_cdf`], and `u` stretched over [0, 1) within the picked entry's share: uniform again,
/// and independent of the pick, so the same number can go on to place the sample (in f64, so
/// the stretch loses no more of the number's 24 bits than the entry's share takes).
pub(super) fn pick_cdf_reuse(cdf: &[f32], u: f32) -> (usize, f32) {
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
    /// Which source is the light at infinity, if any.
    environment: Option<usize>,
}

impl Lights {
    /// Collects the emissive shapes and the scene's other lights; `sphere` bounds the scene
    /// (lights at infinity send their photons across it).
    pub fn build(scene: &Scene, sphere: (Vec3, f32)) -> Self {
        let mut sources = Vec::new();
        for (si, shape) in scene.shapes.iter().enumerate() {
            let Some(emission) = shape.emission else {
                continue;
            };
            let (radiance, texture) = match emission {
                Colour::Constant(c) => (c, None),
                Colour::Texture(i) => (Rgb::ONE, Some(scene.textures[i as usize].clone())),
            };
            match &shape.geometry {
                ShapeGeometry::Mesh(m) => {
                    let mut tris = Vec::new();
                    let mut uvs = Vec::new();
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
                        // The triangle's own uv, as a hit on it reads them (barycentric without).
                        uvs.push(match &m.uvs {
                            Some(uv) => t.map(|i| uv[i as usize]),
                            None => [Vec2::ZERO, Vec2::X, Vec2::Y],
                        });
                    }
                    if acc > 0.0 {
                        sources.push(LightSource::AreaMesh {
                            radiance,
                            shape: si as u32,
                            tris,
                            cdf,
                            area: acc,
                            texture: texture.map(|t| Box::new((t, uvs))),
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
                    texture: texture.map(Box::new),
                }),
            }
        }
        for l in &scene.lights {
            sources.push(source_of(scene, l, sphere));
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
        // Area lights come first (one per emissive shape), then the scene's other lights in order.
        let mut media: Vec<Option<u32>> = sources
            .iter()
            .filter_map(|s| match s {
                LightSource::AreaMesh { shape, .. } | LightSource::AreaSphere { shape, .. } => {
                    Some(scene.shapes[*shape as usize].exterior)
                }
                _ => None,
            })
            .collect();
        media.extend(scene.lights.iter().map(Light::medium));
        debug_assert_eq!(media.len(), sources.len());
        let environment = sources.iter().position(|s| s.environment().is_some());
        Self {
            sources,
            cdf,
            total_power,
            media,
            environment,
        }
    }

    /// The light at infinity (at most one is read from a scene) and its index.
    pub fn environment(&self) -> Option<(usize, &super::EnvLight)> {
        let i = self.environment?;
        Some((i, self.sources[i].environment()?))
    }

    /// The radiance arriving from the light at infinity along world direction `dir` (zero
    /// without one): what a ray that leaves the scene sees.
    pub fn escaped(&self, dir: Vec3) -> Rgb {
        self.environment().map_or(Rgb::ZERO, |(_, e)| e.eval(dir))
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

/// The light source of a scene light `l`.
fn source_of(scene: &Scene, l: &Light, sphere: (Vec3, f32)) -> LightSource {
    let tex = |i: u32| scene.textures[i as usize].clone();
    match l {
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
            texture,
            ..
        } => {
            let position = to_world.transform_point3(Vec3::ZERO);
            let axis = to_world.transform_vector3(Vec3::Z).normalize_or(Vec3::Z);
            LightSource::Spot {
                position,
                frame: Frame::from_normal(axis),
                intensity: *intensity,
                cutoff: *cutoff,
                beam_width: *beam_width,
                texture: texture.map(|t| {
                    Box::new(SpotTexture {
                        texture: tex(t),
                        to_local: rotation(to_world).inverse(),
                        tan_cutoff: cutoff.tan(),
                    })
                }),
            }
        }
        Light::Projector {
            to_world,
            texture,
            aspect,
            fov_x,
            scale,
            ..
        } => {
            let r = rotation(to_world);
            let tan_x = (fov_x * 0.5).tan();
            LightSource::Projector(Box::new(super::Projector {
                position: to_world.transform_point3(Vec3::ZERO),
                to_world: r,
                to_local: r.inverse(),
                texture: tex(*texture),
                scale: *scale,
                tan: Vec2::new(tan_x, tan_x / aspect),
            }))
        }
        Light::Directional {
            direction,
            irradiance,
        } => LightSource::Directional {
            direction: direction.normalize_or(Vec3::Z),
            irradiance: *irradiance,
            center: sphere.0,
            radius: sphere.1.max(1e-6),
        },
        Light::Environment {
            to_world,
            radiance,
            map,
        } => {
            let map = map.as_ref().map(|m| {
                let scaled = crate::texture::Bitmap {
                    texels: m.texels.iter().map(|t| *t * *radiance).collect(),
                    ..(**m).clone()
                };
                EnvMap::new(std::sync::Arc::new(scaled))
            });
            LightSource::Environment(Box::new(EnvLight::new(
                rotation(to_world),
                *radiance,
                map,
                sphere,
            )))
        }
    }
}

/// The rotation of a light's `to_world`, its axes normalised (a light ignores scale).
fn rotation(m: &Mat4) -> Mat3 {
    let m = Mat3::from_mat4(*m);
    Mat3::from_cols(
        m.x_axis.normalize_or(Vec3::X),
        m.y_axis.normalize_or(Vec3::Y),
        m.z_axis.normalize_or(Vec3::Z),
    )
}
