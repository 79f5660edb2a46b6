//! Ray intersection: triangles and analytic spheres in one four-wide BVH (module `bvh`).

mod bvh;
mod near;
mod offset;
mod shapes;

pub use near::Blocker;
pub use offset::offset_ray_origin;
pub use shapes::{intersect_sphere, intersect_triangle};

use crate::scene::{Scene, ShapeGeometry};
use bvh::{Bvh4, Shape};
use glam::{Vec2, Vec3};

/// A ray with a finite extent `(0, t_max)`; the origin is already offset off the surface it left.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: Vec3,
    /// Unit direction.
    pub dir: Vec3,
    /// Farthest distance considered.
    pub t_max: f32,
}

impl Ray {
    /// A ray to infinity.
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        Self {
            origin,
            dir,
            t_max: f32::INFINITY,
        }
    }
}

/// What a ray hit.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    /// Distance along the ray.
    pub t: f32,
    /// The hit point.
    pub p: Vec3,
    /// Geometric normal, on the shape's front side (not turned toward the ray).
    pub ng: Vec3,
    /// Shading normal (interpolated for smooth meshes), on the same side as `ng`.
    pub ns: Vec3,
    /// Index into [`Scene::shapes`].
    pub shape: u32,
    /// Surface coordinates for textures: the mesh's own, a triangle's barycentric `(b1, b2)`
    /// where it has none, a sphere's `(φ/2π, θ/π)` (Mitsuba's parameterisations); zero in a
    /// scene without textures, where nothing reads them.
    pub uv: Vec2,
    /// The scene's largest coordinate magnitude, which sets the ray offset near the origin
    /// ([`offset_ray_origin`]).
    pub scene_scale: f32,
}

impl Hit {
    /// A ray leaving this surface point in direction `dir`, its origin pushed off the surface
    /// on the side `dir` leaves from (Wächter–Binder, see [`offset_ray_origin`]), so it cannot
    /// hit the same surface again.
    #[inline]
    pub fn spawn(&self, dir: Vec3) -> Ray {
        let side = if dir.dot(self.ng) > 0.0 {
            self.ng
        } else {
            -self.ng
        };
        Ray::new(offset_ray_origin(self.p, side, self.scene_scale), dir)
    }

    /// A shadow ray from this surface to `target`, a point on a light whose surface normal is
    /// `target_normal` (zero for point and spot lights, which are not surfaces). Both ends are
    /// pushed off their surfaces, so the ray hits neither the surface it leaves nor the light it
    /// aims at: a fixed shortening (`dist · (1 − 10⁻⁴)`) is below the spacing of floats far
    /// from the origin, where the light then shadows itself.
    #[inline]
    pub fn shadow_ray_to(&self, target: Vec3, target_normal: Vec3) -> Ray {
        let origin = self.spawn(target - self.p).origin;
        shadow_ray_from(origin, target, target_normal, self.scene_scale)
    }
}

/// A shadow ray from `origin` (already off any surface it leaves, or a point in a medium) to
/// `target` on a light whose surface normal is `target_normal` (zero for point and spot
/// lights): its far end is pushed off the light's surface toward `origin`, so the light does
/// not shadow itself (see [`Hit::shadow_ray_to`]).
#[inline]
pub fn shadow_ray_from(origin: Vec3, target: Vec3, target_normal: Vec3, scene_scale: f32) -> Ray {
    let dir = target - origin;
    let end = if target_normal == Vec3::ZERO {
        target
    } else {
        let toward = if target_normal.dot(dir) < 0.0 {
            target_normal
        } else {
            -target_normal
        };
        offset_ray_origin(target, toward, scene_scale)
    };
    let d = end - origin;
    let dist = d.length();
    Ray {
        origin,
        dir: d / dist.max(f32::MIN_POSITIVE),
        t_max: dist,
    }
}

/// One primitive of the BVH: a triangle with precomputed edges, or a sphere.
#[derive(Clone, Copy, Debug)]
pub enum Primitive {
    /// A triangle `p0, p0 + e1, p0 + e2` of a mesh.
    Triangle {
        /// First vertex.
        p0: Vec3,
        /// Edge to the second vertex.
        e1: Vec3,
        /// Edge to the third vertex.
        e2: Vec3,
        /// Owning shape.
        shape: u32,
        /// Index of the triangle within its mesh (for smooth normals).
        index: u32,
    },
    /// An analytic sphere.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
        /// Owning shape.
        shape: u32,
    },
}

impl Primitive {
    fn shape(&self) -> Shape {
        match *self {
            Primitive::Triangle { p0, e1, e2, .. } => Shape::Triangle(p0, e1, e2),
            Primitive::Sphere { center, radius, .. } => Shape::Sphere(center, radius),
        }
    }
}

/// The scene's geometry, ready for closest-hit and shadow queries.
#[derive(Clone)]
pub struct Geometry {
    bvh: Bvh4,
    /// Primitives in scene order (shape by shape).
    prims: Vec<Primitive>,
    /// Smooth normals per shape (when its mesh has them) and sphere orientation, for shading.
    shading: Vec<ShapeShading>,
    /// Texture coordinates per triangle, per shape.
    uvs: Vec<ShapeUvs>,
    /// True if the scene has textures: only then is a hit's `uv` worked out (it costs a sphere
    /// an `atan2` and an `acos` on every hit).
    wants_uv: bool,
    /// Bounds of everything.
    pub bounds: (Vec3, Vec3),
    /// Largest coordinate magnitude of `bounds` (1 for an empty scene).
    scene_scale: f32,
    /// Per shape, which sides can hold photons: [`near::FRONT`] and [`near::BACK`] bits (from
    /// its BSDF, by the photon pass's own rule), and [`near::SMOOTH`] for interpolated normals.
    photon_sides: Vec<u8>,
}

#[derive(Clone)]
enum ShapeShading {
    Flat,
    Smooth {
        normals: Vec<Vec3>,
        indices: Vec<[u32; 3]>,
    },
    Sphere {
        flip: bool,
    },
}

/// A triangle's texture coordinates at its three corners, per shape (empty for shapes without
/// them): kept apart from [`ShapeShading`] so meshes without UVs pay nothing.
type ShapeUvs = Vec<[Vec2; 3]>;

impl Geometry {
    /// Builds the BVH over every shape of the scene.
    pub fn build(scene: &Scene) -> Self {
        let mut prims = Vec::new();
        let mut shading = Vec::new();
        let mut uvs = Vec::new();
        for (si, shape) in scene.shapes.iter().enumerate() {
            let shape_id = si as u32;
            match &shape.geometry {
                ShapeGeometry::Mesh(mesh) => {
                    for (ti, t) in mesh.indices.iter().enumerate() {
                        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
                        prims.push(Primitive::Triangle {
                            p0: a,
                            e1: b - a,
                            e2: c - a,
                            shape: shape_id,
                            index: ti as u32,
                        });
                    }
                    shading.push(match &mesh.normals {
                        Some(n) => ShapeShading::Smooth {
                            normals: n.clone(),
                            indices: mesh.indices.clone(),
                        },
                        None => ShapeShading::Flat,
                    });
                    uvs.push(mesh.uvs.as_ref().map_or_else(Vec::new, |t| {
                        mesh.indices
                            .iter()
                            .map(|tri| tri.map(|i| t[i as usize]))
                            .collect()
                    }));
                }
                ShapeGeometry::Sphere {
                    center,
                    radius,
                    flip_normals,
                } => {
                    prims.push(Primitive::Sphere {
                        center: *center,
                        radius: *radius,
                        shape: shape_id,
                    });
                    shading.push(ShapeShading::Sphere {
                        flip: *flip_normals,
                    });
                    uvs.push(Vec::new());
                }
            }
        }
        let mut bounds = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
        for p in &prims {
            let (lo, hi) = p.shape().bounds();
            bounds.0 = bounds.0.min(lo);
            bounds.1 = bounds.1.max(hi);
        }
        if prims.is_empty() {
            bounds = (Vec3::ZERO, Vec3::ZERO);
        }
        let bvh = Bvh4::build(&prims.iter().map(Primitive::shape).collect::<Vec<_>>());
        let scene_scale = bounds.0.abs().max(bounds.1.abs()).max_element();
        let photon_sides = scene
            .shapes
            .iter()
            .zip(&shading)
            .map(|(shape, sh)| near::photon_sides(&scene.bsdfs[shape.bsdf], sh))
            .collect();
        Self {
            photon_sides,
            bvh,
            prims,
            shading,
            uvs,
            wants_uv: !scene.textures.is_empty(),
            bounds,
            // An empty or point-sized scene still needs a positive scale.
            scene_scale: if scene_scale > 0.0 { scene_scale } else { 1.0 },
        }
    }

    /// The largest coordinate magnitude of the scene, which sets ray offsets near the origin.
    pub fn scene_scale(&self) -> f32 {
        self.scene_scale
    }

    /// Number of primitives (triangles plus spheres).
    pub fn primitive_count(&self) -> usize {
        self.prims.len()
    }

    /// The closest hit along `ray`, if any.
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let c = self.bvh.closest(ray)?;
        Some(self.surface_at(ray, c.prim as usize, c.t, c.b))
    }

    /// True if nothing blocks `ray` before `t_max`.
    pub fn unoccluded(&self, ray: &Ray) -> bool {
        !self.bvh.occluded(ray)
    }

    /// The surface at the hit `t` on `prim`, with barycentrics `(b1, b2)` for a triangle (the
    /// traversal's, from the same operations as [`intersect_triangle`]).
    fn surface_at(&self, ray: &Ray, prim: usize, t: f32, (b1, b2): (f32, f32)) -> Hit {
        match self.prims[prim] {
            Primitive::Triangle {
                p0,
                e1,
                e2,
                shape,
                index,
            } => {
                let ng = e1.cross(e2).normalize_or(Vec3::Z);
                // The barycentric point is more accurate than origin + t·dir far from the origin.
                let p = p0 + e1 * b1 + e2 * b2;
                let ns = match &self.shading[shape as usize] {
                    ShapeShading::Smooth { normals, indices } => {
                        let [a, b, c] = indices[index as usize].map(|i| normals[i as usize]);
                        let n = (a * (1.0 - b1 - b2) + b * b1 + c * b2).normalize_or(ng);
                        if n.dot(ng) < 0.0 { -n } else { n }
                    }
                    _ => ng,
                };
                let uv = match self.uvs[shape as usize].get(index as usize) {
                    _ if !self.wants_uv => Vec2::ZERO,
                    Some([a, b, c]) => *a * (1.0 - b1 - b2) + *b * b1 + *c * b2,
                    None => Vec2::new(b1, b2),
                };
                Hit {
                    t,
                    p,
                    ng,
                    ns,
                    shape,
                    uv,
                    scene_scale: self.scene_scale,
                }
            }
            Primitive::Sphere {
                center,
                radius,
                shape,
            } => {
                let p_ray = ray.origin + ray.dir * t;
                let mut n = (p_ray - center).normalize_or(Vec3::Z);
                // Re-project onto the sphere: removes the error of the quadratic solve.
                let p = center + n * radius;
                let uv = if self.wants_uv {
                    sphere_uv(n)
                } else {
                    Vec2::ZERO
                };
                if let ShapeShading::Sphere { flip: true } = self.shading[shape as usize] {
                    n = -n;
                }
                Hit {
                    t,
                    p,
                    ng: n,
                    ns: n,
                    shape,
                    uv,
                    scene_scale: self.scene_scale,
                }
            }
        }
    }

    /// Uniform parameter `u` to a point on a primitive (area light sampling); see [`crate::light`].
    pub fn primitives(&self) -> &[Primitive] {
        &self.prims
    }

    /// The shading normal at barycentric `(b1, b2)` of triangle `index` of `shape`.
    pub fn shading_normal(&self, shape: u32, index: u32, b: Vec2, ng: Vec3) -> Vec3 {
        match &self.shading[shape as usize] {
            ShapeShading::Smooth { normals, indices } => {
                let [a, bb, c] = indices[index as usize].map(|i| normals[i as usize]);
                let n = (a * (1.0 - b.x - b.y) + bb * b.x + c * b.y).normalize_or(ng);
                if n.dot(ng) < 0.0 { -n } else { n }
            }
            ShapeShading::Sphere { flip: true } => -ng,
            _ => ng,
        }
    }
}

/// A sphere's texture coordinates at the outward unit normal `n`: `(φ/2π, θ/π)` with φ around
/// +z from +x and θ from +z (Mitsuba's, in world axes: photon keeps no sphere rotation).
pub fn sphere_uv(n: Vec3) -> Vec2 {
    let phi = n.y.atan2(n.x);
    let phi = if phi < 0.0 {
        phi + std::f32::consts::TAU
    } else {
        phi
    };
    Vec2::new(
        phi / std::f32::consts::TAU,
        n.z.clamp(-1.0, 1.0).acos() / std::f32::consts::PI,
    )
}
