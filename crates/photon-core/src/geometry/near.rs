//! Surfaces near a point that could hide photons from it: the geometry side of the gather's
//! visibility test ([`crate::estimate::sight`]).

use super::{Geometry, Primitive, Ray, ShapeShading, intersect_sphere, intersect_triangle};
use crate::bsdf::Bsdf;
use glam::{Vec3, Vec4};

/// A shape's front (the side its geometric normal points to) can hold photons.
pub(super) const FRONT: u8 = 1;
/// A shape's back can hold photons (a two-sided or transmitting BSDF).
pub(super) const BACK: u8 = 2;
/// A shape's shading normals are interpolated: a photon's stored normal may tilt off the
/// geometric one.
pub(super) const SMOOTH: u8 = 4;

/// Which sides of a shape with `bsdf` the photon pass stores photons on (its rule: a surface
/// with a diffuse part, from the front, or from either side if the BSDF has a back).
pub(super) fn photon_sides(bsdf: &Bsdf, shading: &ShapeShading) -> u8 {
    let smooth = if matches!(shading, ShapeShading::Smooth { .. }) {
        SMOOTH
    } else {
        0
    };
    match (bsdf.stores_photons(), bsdf.has_back()) {
        (false, _) => smooth,
        (true, false) => FRONT | smooth,
        (true, true) => FRONT | BACK | smooth,
    }
}

/// A primitive that may cross a sight line ([`Geometry::near_ball`]), with its plane
/// `(n, −n·p₀)` for the cheap side test (zero for a sphere, which has none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blocker {
    /// The primitive's index.
    pub id: u32,
    /// Its plane: `plane · (x, 1)` is the signed distance of `x` from it.
    pub plane: Vec4,
    /// False for a surface that holds photons but cannot hide any ([`Geometry::near_ball`]).
    pub blocks: bool,
}

/// Past this many surfaces near a point, the pairwise test (whose cost is their number
/// squared) is skipped and every one kept as a blocker.
const PAIRWISE: usize = 48;

impl Geometry {
    /// Into `out`, the primitives that could cross a sight line drawn from `c` (on a surface
    /// with geometric normal `ng`, lifted along `n` by at most `lift`) to a photon within `r`
    /// (lifted as much along its stored normal): what the gather's visibility test tests its
    /// sight lines against ([`crate::estimate::sight`]). `out` is cleared first.
    ///
    /// Left out, because no such line can cross them: triangles in the plane `c` lies on, and
    /// triangles with `c` (however lifted) on one side and every photon that can lie within
    /// `r` on the same side, so that both ends of every line are. Which side a photon can lie
    /// on follows from the surfaces near `c` (their corners) and, for a surface in the
    /// triangle's own plane, from which of its sides the photon pass stores photons on. A
    /// room's wall beside a floor point is left out so (the floor ends at the wall, the wall
    /// holds photons only on its front); a thin wall standing on a floor that runs on beneath
    /// it into the next room is kept, and so is a box's face seen from the next face round.
    pub fn near_ball(&self, c: Vec3, n: Vec3, ng: Vec3, r: f32, lift: f32, out: &mut Vec<Blocker>) {
        out.clear();
        let eps = 1e-5 * self.scene_scale;
        self.bvh.in_ball(c, r, |id| {
            let (plane, near, own) = match self.prims[id as usize] {
                Primitive::Triangle { p0, e1, e2, .. } => {
                    let nt = e1.cross(e2).normalize_or_zero();
                    let off = nt.dot(c - p0);
                    let (a, b) = (p0.min(p0 + e1).min(p0 + e2), p0.max(p0 + e1).max(p0 + e2));
                    let near = off.abs() <= r && c.clamp(a, b).distance_squared(c) <= r * r;
                    let own = off.abs() <= eps && nt.dot(ng).abs() > 1.0 - 1e-5;
                    (nt.extend(-nt.dot(p0)), near, own)
                }
                Primitive::Sphere { center, radius, .. } => {
                    (Vec4::ZERO, (c.distance(center) - radius).abs() <= r, false)
                }
            };
            if near {
                out.push(Blocker {
                    id,
                    plane,
                    blocks: !own,
                });
            }
        });
        if out.len() <= PAIRWISE {
            for i in 0..out.len() {
                if out[i].blocks {
                    out[i].blocks = self.may_hide(&out[i], out, (c, n), lift, eps);
                }
            }
        }
        out.retain(|b| b.blocks);
    }

    /// The geometric normal of the surface at `p` whose normal lies nearest `n` (a shading
    /// point's, from its shading normal), or `n` itself if no triangle passes through `p`:
    /// what the debugger, which records shading normals only, gives [`Geometry::near_ball`].
    pub fn plane_normal_at(&self, p: Vec3, n: Vec3) -> Vec3 {
        let eps = 1e-4 * self.scene_scale;
        let mut best = (f32::NEG_INFINITY, n);
        self.bvh.in_ball(p, eps, |id| {
            if let Primitive::Triangle { p0, e1, e2, .. } = self.prims[id as usize] {
                let nt = e1.cross(e2).normalize_or_zero();
                let cos = nt.dot(n).abs();
                if nt.dot(p - p0).abs() <= eps && cos > best.0 {
                    best = (cos, nt);
                }
            }
        });
        best.1
    }

    /// The sides a primitive's photons can lie on ([`FRONT`], [`BACK`], [`SMOOTH`] bits).
    fn sides_of(&self, id: u32) -> u8 {
        let shape = match self.prims[id as usize] {
            Primitive::Triangle { shape, .. } | Primitive::Sphere { shape, .. } => shape,
        };
        self.photon_sides[shape as usize]
    }

    /// Whether blocker `b` could cross a sight line from `c` (lifted along `n` by up to `lift`)
    /// to a photon on one of `all` (lifted by up to `lift` along its stored normal).
    fn may_hide(
        &self,
        b: &Blocker,
        all: &[Blocker],
        (c, n): (Vec3, Vec3),
        lift: f32,
        eps: f32,
    ) -> bool {
        let nb = b.plane.truncate();
        if nb == Vec3::ZERO {
            return true;
        }
        let side = b.plane.dot(c.extend(1.0));
        if side.abs() <= lift * nb.dot(n).abs() + eps {
            return true;
        }
        // `b`'s plane oriented so the lifted `c` lies in front: a line can cross it only to
        // a photon behind.
        let plane = b.plane * side.signum();
        all.iter().any(|h| {
            let sides = self.sides_of(h.id);
            if sides & (FRONT | BACK) == 0 {
                return false;
            }
            match self.prims[h.id as usize] {
                Primitive::Triangle { p0, e1, e2, .. } => {
                    let nh = h.plane.truncate();
                    let d = [p0, p0 + e1, p0 + e2].map(|v| plane.dot(v.extend(1.0)));
                    let facing = plane.truncate().dot(nh);
                    if facing.abs() > 1.0 - 1e-5 && d.iter().all(|x| x.abs() <= eps) {
                        // In `b`'s own plane (`b` itself, or the rest of the same wall): its
                        // photons lie on the sides it stores them on, lifted off the plane.
                        let front_behind = facing < 0.0;
                        (sides & FRONT != 0 && front_behind) || (sides & BACK != 0 && !front_behind)
                    } else {
                        // Photons on it lift along its normal, or anywhere with smooth normals.
                        let tilt = if sides & SMOOTH != 0 {
                            1.0
                        } else {
                            facing.abs()
                        };
                        d[0].min(d[1]).min(d[2]) - lift * tilt < -eps
                    }
                }
                Primitive::Sphere { center, radius, .. } => {
                    plane.dot(center.extend(1.0)) - radius - lift < -eps
                }
            }
        })
    }

    /// The first of `blockers` that the segment from `a` to `b` crosses, if any (a sphere
    /// counts where the segment enters or leaves it).
    pub fn segment_blocked(&self, blockers: &[Blocker], a: Vec3, b: Vec3) -> Option<u32> {
        let (a4, b4) = (a.extend(1.0), b.extend(1.0));
        let mut ray = None;
        blockers.iter().find_map(|bl| {
            // Both ends strictly on one side of a triangle's plane: it cannot cross. Most
            // blockers are decided so, by two dot products (a sphere's zero plane never is).
            if bl.plane.dot(a4) * bl.plane.dot(b4) > 0.0 {
                return None;
            }
            let ray: &Ray = ray.get_or_insert_with(|| {
                let d = b - a;
                let len = d.length();
                Ray {
                    origin: a,
                    dir: d / len,
                    t_max: len,
                }
            });
            if ray.t_max.is_nan() || ray.t_max <= 0.0 {
                return None;
            }
            let hit = match self.prims[bl.id as usize] {
                Primitive::Triangle { p0, e1, e2, .. } => {
                    intersect_triangle(ray, p0, e1, e2).is_some()
                }
                Primitive::Sphere { center, radius, .. } => {
                    intersect_sphere(ray, center, radius) < ray.t_max
                }
            };
            hit.then_some(bl.id)
        })
    }
}
