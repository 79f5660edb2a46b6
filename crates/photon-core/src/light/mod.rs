//! Lights: emission sampling (where photons start) and direct sampling (shadow rays).
//!
//! Area lights are the front sides of emissive shapes; point, spot and projector lights and the
//! lights at infinity ([`env`]) come from the scene. Photons are shared among lights in
//! proportion to their power ([`Lights::pick`]).

mod env;
mod lights;

pub use env::{EnvLight, EnvMap};
pub use lights::Lights;

use crate::math::{
    Frame, Rgb, angle_between, sample_cosine_hemisphere, sample_uniform_cone,
    sample_uniform_sphere, sample_uniform_triangle, uniform_cone_pdf,
};
use crate::texture::Texture;
use glam::{Mat3, Vec2, Vec3};
use lights::pick_cdf_reuse;
use std::f32::consts::PI;

/// One light, ready for sampling.
#[derive(Clone, Debug)]
pub enum LightSource {
    /// A mesh with an area emitter on its front side.
    AreaMesh {
        /// Emitted radiance (the texture's scale when it has one).
        radiance: Rgb,
        /// Owning shape.
        shape: u32,
        /// Triangles with normals.
        tris: Vec<EmitTriPub>,
        /// Cumulative area, for picking a triangle by area.
        cdf: Vec<f32>,
        /// Total area.
        area: f32,
        /// A radiance texture and each triangle's texture coordinates (aligned with `tris`).
        texture: Option<Box<(Texture, Vec<[Vec2; 3]>)>>,
    },
    /// A sphere with an area emitter on its outside (inside when flipped).
    AreaSphere {
        /// Emitted radiance (the texture's scale when it has one).
        radiance: Rgb,
        /// Owning shape.
        shape: u32,
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
        /// Emits inward.
        flip: bool,
        /// A radiance texture over the sphere's `(φ/2π, θ/π)`.
        texture: Option<Box<Texture>>,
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
        /// The texture it projects, if any.
        texture: Option<Box<SpotTexture>>,
    },
    /// A projector: a pinhole casting a texture's irradiance.
    Projector(Box<Projector>),
    /// Light from infinitely far away.
    Environment(Box<EnvLight>),
    /// Parallel light from one direction.
    Directional {
        /// The direction the light travels in.
        direction: Vec3,
        /// Irradiance on a surface facing it.
        irradiance: Rgb,
        /// The scene's bounding sphere: photons start on a disc of its radius.
        center: Vec3,
        /// Its radius.
        radius: f32,
    },
}

/// A spot light's projected texture, over `[0, 1]²` spanning the cone's tangent square.
#[derive(Clone, Debug)]
pub struct SpotTexture {
    /// The texture.
    pub texture: Texture,
    /// World-to-light rotation (the file's `to_world`, whose x and y orient the texture).
    pub to_local: Mat3,
    /// tan(cutoff): the texture's half-width at unit distance.
    pub tan_cutoff: f32,
}

/// Mitsuba's `projector`, in the camera's convention (image right is local −x, top local +y).
#[derive(Clone, Debug)]
pub struct Projector {
    /// Where it sits.
    pub position: Vec3,
    /// Light-to-world rotation.
    pub to_world: Mat3,
    /// Its inverse.
    pub to_local: Mat3,
    /// The irradiance image at unit distance.
    pub texture: Texture,
    /// Scales it.
    pub scale: f32,
    /// tan of the half field of view across and up.
    pub tan: Vec2,
}

impl Projector {
    /// The image coordinates of local direction `l` (`None` outside the image or behind).
    fn uv_of(&self, l: Vec3) -> Option<Vec2> {
        if l.z <= 0.0 {
            return None;
        }
        let uv = Vec2::new(
            0.5 - 0.5 * l.x / (l.z * self.tan.x),
            0.5 - 0.5 * l.y / (l.z * self.tan.y),
        );
        (uv.cmpge(Vec2::ZERO).all() && uv.cmple(Vec2::ONE).all()).then_some(uv)
    }

    /// Radiant intensity toward world direction `dir`: `π s E(uv) / cos³ θ`, which casts
    /// irradiance `π s E` on the plane at unit distance.
    pub fn intensity_toward(&self, dir: Vec3) -> Rgb {
        let l = (self.to_local * dir).normalize_or_zero();
        match self.uv_of(l) {
            Some(uv) => self.texture.eval(uv) * (PI * self.scale / (l.z * l.z * l.z)),
            None => Rgb::ZERO,
        }
    }

    /// The area of the image on the plane at unit distance.
    fn image_area(&self) -> f32 {
        4.0 * self.tan.x * self.tan.y
    }
}

impl SpotTexture {
    /// The texture's value toward world direction `dir` from the spot.
    fn toward(&self, dir: Vec3) -> Rgb {
        let l = self.to_local * dir;
        if l.z <= 0.0 {
            return Rgb::ZERO;
        }
        let uv = Vec2::new(
            0.5 + 0.5 * l.x / (l.z * self.tan_cutoff),
            0.5 + 0.5 * l.y / (l.z * self.tan_cutoff),
        );
        self.texture.eval(uv)
    }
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

/// The unit direction from `p` to `y`, their distance and its square (`None` if they meet).
fn toward(p: Vec3, y: Vec3) -> Option<(Vec3, f32, f32)> {
    let d = y - p;
    let dist2 = d.length_squared();
    let dist = dist2.sqrt();
    (dist > 0.0).then(|| (d / dist, dist, dist2))
}

impl LightSource {
    /// Emitted power (W) per channel (a textured light's from its texture's mean: it only
    /// shares photons among lights, each photon carries its own point's value).
    pub fn power(&self) -> Rgb {
        match self {
            Self::AreaMesh {
                radiance,
                area,
                texture,
                ..
            } => *radiance * texture.as_ref().map_or(Rgb::ONE, |t| t.0.mean()) * (*area * PI),
            Self::AreaSphere {
                radiance,
                radius,
                texture,
                ..
            } => {
                *radiance
                    * texture.as_ref().map_or(Rgb::ONE, |t| t.mean())
                    * (4.0 * PI * radius * radius * PI)
            }
            Self::Point { intensity, .. } => *intensity * (4.0 * PI),
            Self::Spot {
                intensity,
                cutoff,
                beam_width,
                texture,
                ..
            } => {
                // ∫ falloff dω over the cone, by the midpoint rule in θ (smooth integrand).
                let n = 2048;
                let mut s = 0.0;
                for i in 0..n {
                    let th = (i as f32 + 0.5) / n as f32 * cutoff;
                    s += spot_falloff(th, *cutoff, *beam_width) * th.sin();
                }
                let tex = texture.as_ref().map_or(Rgb::ONE, |t| t.texture.mean());
                *intensity * tex * (2.0 * PI * s * cutoff / n as f32)
            }
            Self::Projector(p) => p.texture.mean() * (PI * p.scale * p.image_area()),
            Self::Environment(e) => e.power(),
            // What crosses the scene's bounding disc.
            Self::Directional {
                irradiance, radius, ..
            } => *irradiance * (PI * radius * radius),
        }
    }

    // ANCHOR: light_emit
    /// A photon leaving this light from two uniform pairs: where (`u1`) and which way (`u2`).
    /// Zero power if the light has nothing to send that way.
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
        let at = |origin: Vec3, dir: Vec3, power: Rgb| Emission {
            origin,
            dir,
            normal: Vec3::ZERO,
            power,
        };
        match self {
            Self::AreaMesh { .. } | Self::AreaSphere { .. } => unreachable!("handled above"),
            Self::Point {
                position,
                intensity,
            } => at(
                *position,
                sample_uniform_sphere(u1),
                *intensity * (4.0 * PI),
            ),
            Self::Spot {
                position,
                frame,
                cutoff,
                ..
            } => {
                let (local, _) = sample_uniform_cone(u1, *cutoff);
                let dir = frame.to_world(local);
                at(
                    *position,
                    dir,
                    self.intensity_toward(dir) / uniform_cone_pdf(*cutoff),
                )
            }
            Self::Projector(p) => {
                // Uniform over the image: the direction through (u, v) on the unit plane.
                let l = Vec3::new(
                    (1.0 - 2.0 * u1.x) * p.tan.x,
                    (1.0 - 2.0 * u1.y) * p.tan.y,
                    1.0,
                );
                let dir = (p.to_world * l).normalize();
                let power = p.texture.eval(u1) * (PI * p.scale * p.image_area());
                at(p.position, dir, power)
            }
            Self::Environment(e) => match e.emit(u1, u2) {
                Some((origin, dir, power)) => at(origin, dir, power),
                None => at(e.center, Vec3::Z, Rgb::ZERO),
            },
            Self::Directional {
                direction,
                irradiance,
                center,
                radius,
            } => {
                // From a disc of the bounding radius across the light's path, just outside.
                let d = crate::math::sample_concentric_disk(u1);
                let offset = Frame::from_normal(*direction).to_world(Vec3::new(d.x, d.y, 0.0));
                let origin = *center + (offset - *direction) * *radius;
                at(origin, *direction, *irradiance * (PI * radius * radius))
            }
        }
    }

    // ANCHOR_END: light_emit

    /// A direction from `p` toward this light from a uniform pair, for a shadow ray.
    pub fn sample_direct(&self, p: Vec3, u1: Vec2) -> Option<DirectSample> {
        if let Some((y, n, area, radiance)) = self.sample_area_point(u1) {
            let (wi, dist, dist2) = toward(p, y)?;
            let cos_l = -wi.dot(n);
            if cos_l <= 0.0 {
                return None;
            }
            return Some(DirectSample {
                wi,
                dist,
                point: y,
                value: radiance * (cos_l * area / dist2),
                light_normal: n,
            });
        }
        if let Self::Environment(e) = self {
            let (wi, pdf) = e.sample_dir(u1)?;
            let dist = e.far(p);
            return Some(DirectSample {
                wi,
                dist,
                point: p + wi * dist,
                value: e.eval(wi) / pdf,
                light_normal: -wi,
            });
        }
        if let Self::Directional {
            direction,
            irradiance,
            center,
            radius,
        } = self
        {
            let dist = 2.0 * radius.max((p - *center).length());
            return Some(DirectSample {
                wi: -*direction,
                dist,
                point: p - *direction * dist,
                value: *irradiance,
                light_normal: *direction,
            });
        }
        // Point, spot and projector: one position, its intensity toward `p` over dist².
        let position = self.position()?;
        let (wi, dist, dist2) = toward(p, position)?;
        let i = self.intensity_toward(-wi);
        (i != Rgb::ZERO).then(|| DirectSample {
            wi,
            dist,
            point: position,
            value: i / dist2,
            light_normal: Vec3::ZERO,
        })
    }

    /// For area lights: a point uniform by area with its front normal, the total area and the
    /// radiance there; `None` for other lights. Photon emission and shadow rays share it.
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
                texture,
                ..
            } => {
                let (i, x) = pick_cdf_reuse(cdf, u.x);
                let [p0, e1, e2, n] = tris[i];
                let (b1, b2) = sample_uniform_triangle(Vec2::new(x, u.y));
                let le = match texture.as_deref() {
                    None => *radiance,
                    Some((tex, uvs)) => {
                        let [a, b, c] = uvs[i];
                        *radiance * tex.eval(a * (1.0 - b1 - b2) + b * b1 + c * b2)
                    }
                };
                Some((p0 + e1 * b1 + e2 * b2, n, *area, le))
            }
            Self::AreaSphere {
                radiance,
                center,
                radius,
                flip,
                texture,
                ..
            } => {
                let n = sample_uniform_sphere(u);
                let y = *center + n * *radius;
                let le = match texture.as_deref() {
                    None => *radiance,
                    Some(t) => *radiance * t.eval(crate::geometry::sphere_uv(n)),
                };
                Some((
                    y,
                    if *flip { -n } else { n },
                    4.0 * PI * radius * radius,
                    le,
                ))
            }
            _ => None,
        }
    }

    /// A point on an area light uniform by area, with its normal, the light's area and
    /// radiance, from a uniform pair (`None` for other lights).
    pub fn sample_point(&self, u: Vec2) -> Option<(Vec3, Vec3, f32, Rgb)> {
        self.sample_area_point(u)
    }

    /// Where a point, spot or projector light sits (`None` for area lights and lights at
    /// infinity).
    pub fn position(&self) -> Option<Vec3> {
        match self {
            Self::Point { position, .. } | Self::Spot { position, .. } => Some(*position),
            Self::Projector(p) => Some(p.position),
            _ => None,
        }
    }

    /// The radiant intensity (W/sr) of a point, spot or projector light in direction `dir`
    /// (zero for other lights and outside a spot's cone or a projector's image).
    pub fn intensity_toward(&self, dir: Vec3) -> Rgb {
        match self {
            Self::Point { intensity, .. } => *intensity,
            Self::Spot {
                frame,
                intensity,
                cutoff,
                beam_width,
                texture,
                ..
            } => {
                let f = spot_falloff(angle_between(dir, frame.n), *cutoff, *beam_width);
                match texture.as_deref() {
                    Some(t) if f > 0.0 => *intensity * f * t.toward(dir),
                    _ => *intensity * f,
                }
            }
            Self::Projector(p) => p.intensity_toward(dir),
            _ => Rgb::ZERO,
        }
    }

    /// The emitting area of an area light (`None` for the others).
    pub fn area(&self) -> Option<f32> {
        match self {
            Self::AreaMesh { area, .. } => Some(*area),
            Self::AreaSphere { radius, .. } => Some(4.0 * PI * radius * radius),
            _ => None,
        }
    }

    /// A short name for reports.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::AreaMesh { .. } | Self::AreaSphere { .. } => "area",
            Self::Point { .. } => "point",
            Self::Spot { .. } => "spot",
            Self::Projector(_) => "projector",
            Self::Environment(e) if e.map.is_some() => "envmap",
            Self::Environment(_) => "constant",
            Self::Directional { .. } => "directional",
        }
    }

    /// True for lights of zero size (point, spot, projector) or from one direction
    /// (directional): no path tracer can see them through glass.
    pub fn is_delta(&self) -> bool {
        matches!(
            self,
            Self::Point { .. } | Self::Spot { .. } | Self::Projector(_) | Self::Directional { .. }
        )
    }

    /// The light at infinity, if this is one.
    pub fn environment(&self) -> Option<&EnvLight> {
        match self {
            Self::Environment(e) => Some(e),
            _ => None,
        }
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
            texture: None,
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
