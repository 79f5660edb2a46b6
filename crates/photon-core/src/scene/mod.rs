//! The scene model the loader fills: shapes, materials, lights, camera, film and photon settings.
//!
//! Plain data, no acceleration structures: [`crate::World`] builds what a scene needs from it
//! (the BVH, the light sampler) and the photon pass the photon maps it needs, and only those.

pub mod schema;
mod settings;

pub use settings::{
    Component, FilterKind, GatherShape, PhotonSettings, PhotonTracing, PixelFilter,
};

use crate::bsdf::Bsdf;
use crate::math::Rgb;
use crate::medium::Medium;
use glam::{DVec3, Mat4, Vec3};

/// Everything one render needs, as a scene file describes it.
#[derive(Clone, Debug)]
pub struct Scene {
    /// A name for messages (usually the file name).
    pub name: String,
    /// The perspective camera.
    pub camera: Camera,
    /// Image size and pixel filter.
    pub film: Film,
    /// Samples per pixel (`sample_count` of the sampler).
    pub spp: u32,
    /// Surfaces, each with its BSDF and optionally an area emitter.
    pub shapes: Vec<Shape>,
    /// The BSDFs that shapes refer to by index.
    pub bsdfs: Vec<Bsdf>,
    /// Point and spot lights (area lights live on their shapes).
    pub lights: Vec<Light>,
    /// The participating media that shapes, the camera and lights refer to by index.
    pub media: Vec<Medium>,
    /// The textures that BSDFs and lights refer to by index ([`crate::texture::Colour`]).
    pub textures: Vec<crate::texture::Texture>,
    /// The photon mapper's settings (`<integrator type="photon_mapper">`).
    pub settings: PhotonSettings,
    /// What the file gives that photon reads but does not model, each with where it is and
    /// what is used instead (`photon info` lists them): nothing is dropped without a word.
    pub unmodelled: Vec<String>,
    /// Where this scene's origin lies in the file's coordinates: the loader moves scenes far from
    /// the origin next to it before rounding to f32 (zero when the camera is within 1024 units of it).
    pub origin: DVec3,
}

/// Which image axis `fov` measures (Mitsuba's `fov_axis`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FovAxis {
    /// The horizontal field of view.
    X,
    /// The vertical field of view.
    Y,
    /// The diagonal field of view.
    Diagonal,
    /// The smaller of the two image axes.
    Smaller,
    /// The larger of the two image axes.
    Larger,
}

/// A pinhole camera in Mitsuba 3's convention: it looks along its local +z.
#[derive(Clone, Debug)]
pub struct Camera {
    /// Camera-to-world transform (columns: local x, y, z axes and the origin).
    pub to_world: Mat4,
    /// Full field of view in degrees along `fov_axis`.
    pub fov_deg: f32,
    /// Which axis `fov_deg` measures.
    pub fov_axis: FovAxis,
    /// Distance below which nothing is seen.
    pub near_clip: f32,
    /// Distance beyond which nothing is seen.
    pub far_clip: f32,
    /// The medium the camera sits in (index into [`Scene::media`]).
    pub medium: Option<u32>,
}

impl Scene {
    /// True if anything sits in or bounds a medium that attenuates (σ_t > 0): the camera, a
    /// light or a shape's inside or outside. Only then is light followed through media.
    pub fn has_media(&self) -> bool {
        let thick =
            |m: &Option<u32>| m.is_some_and(|i| self.media[i as usize].sigma_t.max_element() > 0.0);
        thick(&self.camera.medium)
            || self.lights.iter().any(|l| thick(&l.medium()))
            || self
                .shapes
                .iter()
                .any(|s| thick(&s.interior) || thick(&s.exterior))
    }
}

impl Camera {
    /// tan(fov_x / 2) for an image of the given aspect (width / height).
    pub fn tan_half_fov_x(&self, aspect: f32) -> f32 {
        let t = (self.fov_deg.to_radians() * 0.5).tan();
        let (w, h) = (aspect, 1.0f32);
        match self.fov_axis {
            FovAxis::X => t,
            FovAxis::Y => t * aspect,
            FovAxis::Diagonal => t * w / (w * w + h * h).sqrt(),
            FovAxis::Smaller => {
                if aspect >= 1.0 {
                    t * aspect
                } else {
                    t
                }
            }
            FovAxis::Larger => {
                if aspect >= 1.0 {
                    t
                } else {
                    t * aspect
                }
            }
        }
    }
}

/// The image: size and reconstruction filter (`hdrfilm`).
#[derive(Clone, Debug)]
pub struct Film {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Pixel reconstruction filter.
    pub filter: PixelFilter,
}

/// A surface of the scene.
#[derive(Clone, Debug)]
pub struct Shape {
    /// The `id` from the file, or a generated name.
    pub name: String,
    /// Its geometry in world space.
    pub geometry: ShapeGeometry,
    /// Index into [`Scene::bsdfs`].
    pub bsdf: usize,
    /// Radiance of an `area` emitter on its front side, if it has one (textured or not: look
    /// it up with [`crate::World::emitted`]).
    pub emission: Option<crate::texture::Colour>,
    /// The medium inside it (Mitsuba's `interior`; index into [`Scene::media`]).
    pub interior: Option<u32>,
    /// The medium around it (Mitsuba's `exterior`).
    pub exterior: Option<u32>,
}

impl Shape {
    /// The medium a ray leaving this shape's surface along `dir` enters, when it crosses the
    /// surface (refraction, or a `null` boundary): the interior if `dir` points against the
    /// geometric normal `ng`, the exterior otherwise (Mitsuba's `target_medium`).
    #[inline]
    pub fn medium_toward(&self, dir: Vec3, ng: Vec3) -> Option<u32> {
        if dir.dot(ng) < 0.0 {
            self.interior
        } else {
            self.exterior
        }
    }
}

/// Geometry of a shape, already transformed to world space.
#[derive(Clone, Debug)]
pub enum ShapeGeometry {
    /// A triangle mesh (rectangles, cubes, disks and OBJ files all end up here).
    Mesh(TriMesh),
    /// An analytic sphere.
    Sphere {
        /// Centre in world space.
        center: Vec3,
        /// Radius in world space.
        radius: f32,
        /// Normals point inward instead of outward.
        flip_normals: bool,
    },
}

impl ShapeGeometry {
    /// A sphere holding the whole shape (centre, radius): the box's centre and half its
    /// diagonal for meshes, a little larger than the shape so rounding never leaves it out.
    pub fn bounding_sphere(&self) -> Option<(Vec3, f32)> {
        match self {
            Self::Sphere { center, radius, .. } => Some((*center, radius * 1.0001)),
            Self::Mesh(m) => {
                let (lo, hi) = m.positions.iter().fold(
                    (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
                    |(a, b), p| (a.min(*p), b.max(*p)),
                );
                (lo.x <= hi.x).then(|| ((lo + hi) * 0.5, (hi - lo).length() * 0.5 * 1.0001))
            }
        }
    }

    /// Surface area.
    pub fn area(&self) -> f32 {
        match self {
            Self::Mesh(m) => m.area(),
            Self::Sphere { radius, .. } => 4.0 * std::f32::consts::PI * radius * radius,
        }
    }
}

/// An indexed triangle mesh in world space.
#[derive(Clone, Debug, Default)]
pub struct TriMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Per-vertex shading normals; `None` means flat (face) normals.
    pub normals: Option<Vec<Vec3>>,
    /// Per-vertex texture coordinates; `None` means a triangle's own barycentric `(b1, b2)`,
    /// as Mitsuba uses for meshes without them.
    pub uvs: Option<Vec<glam::Vec2>>,
    /// Triangles as vertex indices, counter-clockwise seen from the front.
    pub indices: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Total surface area.
    pub fn area(&self) -> f32 {
        self.indices
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.positions[i as usize]);
                0.5 * (b - a).cross(c - a).length()
            })
            .sum()
    }
}

/// A light that is not a surface.
#[derive(Clone, Debug)]
pub enum Light {
    /// An isotropic point light.
    Point {
        /// Position in world space.
        position: Vec3,
        /// Radiant intensity in W/sr.
        intensity: Rgb,
        /// The medium it sits in.
        medium: Option<u32>,
    },
    /// A spot light looking along the local +z of `to_world`.
    Spot {
        /// Light-to-world transform.
        to_world: Mat4,
        /// Radiant intensity at the centre of the beam, W/sr.
        intensity: Rgb,
        /// Half-angle in radians where the falloff reaches zero.
        cutoff: f32,
        /// Half-angle in radians up to which the beam is at full intensity.
        beam_width: f32,
        /// A texture the beam projects (index into [`Scene::textures`]), over the square of
        /// the cone's tangent (Mitsuba's spot `texture`).
        texture: Option<u32>,
        /// The medium it sits in.
        medium: Option<u32>,
    },
    /// A slide projector (`projector`): a pinhole looking along the local +z of `to_world`
    /// that casts a texture's irradiance at unit distance.
    Projector {
        /// Light-to-world transform.
        to_world: Mat4,
        /// The irradiance image (index into [`Scene::textures`]).
        texture: u32,
        /// Its aspect ratio (width / height), which with `fov_x` spans the projected image.
        aspect: f32,
        /// Full horizontal field of view, radians.
        fov_x: f32,
        /// Scales the irradiance.
        scale: f32,
        /// The medium it sits in.
        medium: Option<u32>,
    },
    /// Parallel light from one direction, infinitely far (`directional`): the sun.
    Directional {
        /// The direction the light travels in (unit).
        direction: Vec3,
        /// Irradiance on a surface facing it, W/m².
        irradiance: Rgb,
    },
    /// Light from infinitely far away: uniform (`constant`) or an image over the sphere of
    /// directions (`envmap`), turned by `to_world`.
    Environment {
        /// Light-to-world transform (its rotation is used).
        to_world: Mat4,
        /// The uniform radiance, or the scale of the map.
        radiance: Rgb,
        /// The latitude–longitude image (linear RGB, not yet scaled), for an `envmap`.
        map: Option<std::sync::Arc<crate::texture::Bitmap>>,
    },
}

impl Light {
    /// The medium the light sits in (none for lights at infinity).
    pub fn medium(&self) -> Option<u32> {
        match self {
            Self::Point { medium, .. }
            | Self::Spot { medium, .. }
            | Self::Projector { medium, .. } => *medium,
            Self::Environment { .. } | Self::Directional { .. } => None,
        }
    }
}
