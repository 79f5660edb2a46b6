//! A four-wide BVH laid out for the CPU: each node holds its four children's boxes as a
//! structure of arrays, so one ray meets four boxes in one pass of vector arithmetic, and each
//! leaf holds its triangles as packets of four with their edges precomputed, so one ray meets
//! four triangles at once with no per-primitive indirection (the layout of Embree's BVH4 and
//! its `triangle4`; Wald et al., "Embree", 2014).
//!
//! The tree itself is built by obvhs (PLOC with reinsertion, Meister & Bittner 2018) as a
//! binary tree and collapsed here: four-wide trees halve the depth, and the box tests of one
//! node cost about what one binary node's do.

use super::Ray;
use super::shapes::intersect_sphere;
use glam::Vec3;
use obvhs::{BvhBuildParams, aabb::Aabb, bvh2::Bvh2, bvh2::builder::build_bvh2};
use std::time::Duration;
use wide::f32x4;

/// Children (boxes) per node and primitives per packet.
const W: usize = 4;
/// A child code with this bit set is a leaf: bits 28–30 hold its packet count − 1, bits 0–27
/// its first packet.
const LEAF: u32 = 1 << 31;
/// Packets per leaf at most (a leaf of the binary tree has at most `W · MAX_PACKETS` primitives).
const MAX_PACKETS: usize = 2;
/// A packet lane's id with this bit set is a sphere: centre in `p0`, radius in `e1.x`.
const SPHERE: u32 = 1 << 31;
/// The far distance of a box is widened by `2γ₃` so rounding in the slab test never loses a
/// box the ray really meets (Ize, "Robust BVH Ray Traversal", 2013).
const WIDEN: f32 = 1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);
/// Traversal stack entries kept on the call stack; deeper trees use a heap stack.
const STACK: usize = 64;

/// Four children's boxes (`lo_x, hi_x, lo_y, hi_y, lo_z, hi_z`, each four wide) and codes.
/// An unused child has an empty box (`lo = +∞, hi = −∞`), which no ray meets.
#[derive(Clone, Copy, Debug)]
struct Node {
    b: [f32x4; 6],
    child: [u32; W],
}

/// Four primitives, each coordinate four wide. A triangle is `p0, p0 + e1, p0 + e2`; an unused
/// lane has zero edges, which the triangle test rejects (its determinant is 0).
#[derive(Clone, Copy, Debug)]
struct Packet {
    p0: [f32x4; 3],
    e1: [f32x4; 3],
    e2: [f32x4; 3],
    /// Index into the geometry's primitives, [`SPHERE`] set for a sphere, `u32::MAX` unused.
    id: [u32; W],
}

/// The closest hit of a traversal: distance, primitive and the triangle's barycentrics.
#[derive(Clone, Copy, Debug)]
pub(super) struct Closest {
    /// Distance along the ray.
    pub t: f32,
    /// Index into the geometry's primitives.
    pub prim: u32,
    /// Barycentric coordinates of the hit for a triangle (unused for a sphere).
    pub b: (f32, f32),
}

/// One primitive as the BVH sees it.
#[derive(Clone, Copy, Debug)]
pub(super) enum Shape {
    /// `p0, p0 + e1, p0 + e2`.
    Triangle(Vec3, Vec3, Vec3),
    /// Centre and radius.
    Sphere(Vec3, f32),
}

impl Shape {
    /// The smallest box holding the shape.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        match *self {
            Shape::Triangle(p0, e1, e2) => {
                let (a, b, c) = (p0, p0 + e1, p0 + e2);
                (a.min(b).min(c), a.max(b).max(c))
            }
            Shape::Sphere(c, r) => (c - r, c + r),
        }
    }
}

/// The four-wide BVH over a scene's primitives.
#[derive(Clone, Debug, Default)]
pub(super) struct Bvh4 {
    nodes: Vec<Node>,
    packets: Vec<Packet>,
    /// Any sphere lanes at all: a scene of triangles skips the check.
    has_spheres: bool,
    /// Stack entries a traversal may need (three per level below the root, plus one).
    stack_need: usize,
}

/// A ray prepared for the four-wide tests: origin, direction and reciprocal direction in
/// every lane, and which of `lo`/`hi` is the near plane per axis. The reciprocal is finite
/// everywhere (a zero component becomes ±10⁻³⁰'s reciprocal), so `(plane − origin) · inv` is
/// never `0 · ∞`.
struct Prepared {
    ray: Ray,
    o: [f32x4; 3],
    d: [f32x4; 3],
    inv: [f32x4; 3],
    near: [usize; 3],
}

impl Prepared {
    #[inline(always)]
    fn new(ray: &Ray) -> Self {
        let inv = ray.dir.to_array().map(|c| {
            let c = if c.abs() < 1e-30 {
                1e-30f32.copysign(c)
            } else {
                c
            };
            1.0 / c
        });
        Self {
            ray: *ray,
            o: ray.origin.to_array().map(f32x4::splat),
            d: ray.dir.to_array().map(f32x4::splat),
            inv: inv.map(f32x4::splat),
            near: [0, 2, 4].map(|k| k + usize::from(inv[k / 2] < 0.0)),
        }
    }

    /// Entry distance per child and the mask of children whose box the ray meets before
    /// `t_max`.
    #[inline(always)]
    fn boxes(&self, n: &Node, t_max: f32) -> (f32x4, u32) {
        let slab = |k: usize| {
            let a = self.near[k];
            (
                (n.b[a] - self.o[k]) * self.inv[k],
                (n.b[a ^ 1] - self.o[k]) * self.inv[k],
            )
        };
        let ((nx, fx), (ny, fy), (nz, fz)) = (slab(0), slab(1), slab(2));
        // No operand is NaN for a finite origin (see above), so the one-instruction min and
        // max are exact here.
        let t0 = nx.fast_max(ny).fast_max(nz.fast_max(f32x4::ZERO));
        let t1 = fx.fast_min(fy).fast_min(fz.fast_min(f32x4::splat(t_max))) * f32x4::splat(WIDEN);
        (t0, t0.simd_le(t1).to_bitmask())
    }

    /// Möller–Trumbore on four triangles at once, with exactly the operations of
    /// [`super::intersect_triangle`] in the same order (so a hit's distance and barycentrics
    /// are its bits): distance per lane, `+∞` for a miss, and the barycentrics.
    #[inline(always)]
    fn triangles(&self, p: &Packet, t_max: f32) -> (f32x4, f32x4, f32x4) {
        let [dx, dy, dz] = self.d;
        let [e1x, e1y, e1z] = p.e1;
        let [e2x, e2y, e2z] = p.e2;
        let px = dy * e2z - e2y * dz;
        let py = dz * e2x - e2z * dx;
        let pz = dx * e2y - e2x * dy;
        let det = e1x * px + e1y * py + e1z * pz;
        let inv = f32x4::ONE / det;
        let tx = self.o[0] - p.p0[0];
        let ty = self.o[1] - p.p0[1];
        let tz = self.o[2] - p.p0[2];
        let u = (tx * px + ty * py + tz * pz) * inv;
        let qx = ty * e1z - e1y * tz;
        let qy = tz * e1x - e1z * tx;
        let qz = tx * e1y - e1x * ty;
        let v = (dx * qx + dy * qy + dz * qz) * inv;
        let t = (e2x * qx + e2y * qy + e2z * qz) * inv;
        let (zero, one) = (f32x4::ZERO, f32x4::ONE);
        let ok = det.simd_ne(zero)
            & det.abs().simd_lt(f32x4::splat(f32::INFINITY))
            & u.simd_ge(zero)
            & u.simd_le(one)
            & v.simd_ge(zero)
            & (u + v).simd_le(one)
            & t.simd_gt(zero)
            & t.simd_lt(f32x4::splat(t_max));
        (ok.select(t, f32x4::splat(f32::INFINITY)), u, v)
    }

    /// The sphere lanes of a packet, one at a time (spheres are few): each hit nearer than
    /// the ones before it is reported.
    fn spheres(&self, p: &Packet, mut t_max: f32, mut hit: impl FnMut(usize, f32)) {
        let (c, r) = (p.p0.map(f32x4::to_array), p.e1[0].to_array());
        for i in 0..W {
            if p.id[i] & SPHERE != 0 && p.id[i] != u32::MAX {
                let ray = Ray { t_max, ..self.ray };
                let t = intersect_sphere(&ray, Vec3::new(c[0][i], c[1][i], c[2][i]), r[i]);
                if t < t_max {
                    t_max = t;
                    hit(i, t);
                }
            }
        }
    }
}

/// A leaf's packets.
#[inline(always)]
fn leaf_range(code: u32) -> std::ops::Range<usize> {
    let first = (code & 0x0fff_ffff) as usize;
    first..first + ((code >> 28) & 7) as usize + 1
}

impl Bvh4 {
    /// Builds the tree over `shapes` (indices are the caller's primitive order).
    pub fn build(shapes: &[Shape]) -> Self {
        if shapes.is_empty() {
            return Self::default();
        }
        let aabbs: Vec<Aabb> = shapes.iter().map(shape_aabb).collect();
        let params = BvhBuildParams {
            max_prims_per_leaf: (W * MAX_PACKETS) as u32,
            ..BvhBuildParams::slow_build()
        };
        let bvh2 = build_bvh2(&aabbs, params, &mut Duration::default());
        let mut out = Self {
            has_spheres: shapes.iter().any(|s| matches!(s, Shape::Sphere(..))),
            ..Self::default()
        };
        out.collapse(&bvh2, shapes);
        out
    }

    /// Collapses the binary tree into four-wide nodes, breadth first from the root (node 0):
    /// each node takes its binary children and keeps opening the largest inner one until it
    /// has four (the surface-area choice of Wald et al. 2008).
    fn collapse(&mut self, bvh2: &Bvh2, shapes: &[Shape]) {
        let (lo, hi) = (f32x4::splat(f32::INFINITY), f32x4::splat(f32::NEG_INFINITY));
        let empty = Node {
            b: [lo, hi, lo, hi, lo, hi],
            child: [0; W],
        };
        let root = &bvh2.nodes[0];
        // A root that is itself a leaf becomes the single child of node 0.
        let mut work = vec![(
            0usize,
            if root.is_leaf() { None } else { Some(0usize) },
            1usize,
        )];
        self.nodes.push(empty);
        let mut depth = 1;
        while let Some((at, inner, level)) = work.pop() {
            depth = depth.max(level);
            let kids = match inner {
                None => vec![0usize],
                Some(n) => open(bvh2, n),
            };
            let mut b = [[f32::INFINITY, f32::NEG_INFINITY]; 3].map(|[l, h]| ([l; W], [h; W]));
            let mut child = [0; W];
            for (slot, &k) in kids.iter().enumerate() {
                let n2 = &bvh2.nodes[k];
                let (lo, hi) = (n2.aabb.min, n2.aabb.max);
                for (axis, (l, h)) in [(lo.x, hi.x), (lo.y, hi.y), (lo.z, hi.z)]
                    .into_iter()
                    .enumerate()
                {
                    b[axis].0[slot] = l - pad(l);
                    b[axis].1[slot] = h + pad(h);
                }
                child[slot] = if n2.is_leaf() {
                    self.leaf(bvh2, n2.first_index, n2.prim_count, shapes)
                } else {
                    let j = self.nodes.len();
                    self.nodes.push(empty);
                    work.push((j, Some(k), level + 1));
                    j as u32
                };
            }
            let b = b.map(|(l, h)| [f32x4::from(l), f32x4::from(h)]);
            self.nodes[at] = Node {
                b: [b[0][0], b[0][1], b[1][0], b[1][1], b[2][0], b[2][1]],
                child,
            };
        }
        self.stack_need = 3 * depth + 1;
    }

    /// Packs a binary leaf's primitives into packets; returns the child code.
    fn leaf(&mut self, bvh2: &Bvh2, first: u32, count: u32, shapes: &[Shape]) -> u32 {
        let start = self.packets.len();
        let ids = &bvh2.primitive_indices[first as usize..(first + count) as usize];
        for chunk in ids.chunks(W) {
            let (mut p0, mut pe1, mut pe2) = ([[0.0; W]; 3], [[0.0; W]; 3], [[0.0; W]; 3]);
            let mut pid = [u32::MAX; W];
            for (lane, &id) in chunk.iter().enumerate() {
                let (a, e1, e2, flag) = match shapes[id as usize] {
                    Shape::Triangle(p0, e1, e2) => (p0, e1, e2, 0),
                    Shape::Sphere(c, r) => (c, Vec3::new(r, 0.0, 0.0), Vec3::ZERO, SPHERE),
                };
                for k in 0..3 {
                    p0[k][lane] = a[k];
                    pe1[k][lane] = e1[k];
                    pe2[k][lane] = e2[k];
                }
                pid[lane] = id | flag;
            }
            self.packets.push(Packet {
                p0: p0.map(f32x4::from),
                e1: pe1.map(f32x4::from),
                e2: pe2.map(f32x4::from),
                id: pid,
            });
        }
        let packets = self.packets.len() - start;
        assert!(
            (1..=8).contains(&packets) && start < 1 << 28,
            "BVH leaf of {packets} packets at {start}: the scene is beyond the BVH's limits"
        );
        LEAF | ((packets as u32 - 1) << 28) | start as u32
    }

    /// The closest hit along `ray` before its `t_max`.
    pub fn closest(&self, ray: &Ray) -> Option<Closest> {
        if self.nodes.is_empty() {
            return None;
        }
        if self.stack_need <= STACK {
            self.closest_with(ray, &mut [(0, 0.0); STACK])
        } else {
            self.closest_with(ray, &mut vec![(0, 0.0); self.stack_need])
        }
    }

    fn closest_with(&self, ray: &Ray, stack: &mut [(u32, f32)]) -> Option<Closest> {
        let r = Prepared::new(ray);
        let mut best = Closest {
            t: ray.t_max,
            prim: u32::MAX,
            b: (0.0, 0.0),
        };
        let mut sp = 0;
        let mut cur = 0u32;
        loop {
            if cur & LEAF == 0 {
                let n = &self.nodes[cur as usize];
                let (tn, mut mask) = r.boxes(n, best.t);
                let tn = tn.to_array();
                // Hit children, nearest first; the nearest is visited now, the rest pushed
                // far to near so the stack pops them in order.
                let mut hits = [(0u32, 0.0f32); W];
                let mut h = 0;
                while mask != 0 {
                    let i = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    {
                        let mut j = h;
                        while j > 0 && hits[j - 1].1 > tn[i] {
                            hits[j] = hits[j - 1];
                            j -= 1;
                        }
                        hits[j] = (n.child[i], tn[i]);
                        h += 1;
                    }
                }
                if h > 0 {
                    for &e in hits[1..h].iter().rev() {
                        stack[sp] = e;
                        sp += 1;
                    }
                    cur = hits[0].0;
                    continue;
                }
            } else {
                for p in &self.packets[leaf_range(cur)] {
                    let (t, b1, b2) = r.triangles(p, best.t);
                    let mut mask = t.simd_lt(f32x4::splat(best.t)).to_bitmask();
                    let (t, b1, b2) = (t.to_array(), b1.to_array(), b2.to_array());
                    while mask != 0 {
                        let i = mask.trailing_zeros() as usize;
                        mask &= mask - 1;
                        if t[i] < best.t {
                            best = Closest {
                                t: t[i],
                                prim: p.id[i],
                                b: (b1[i], b2[i]),
                            };
                        }
                    }
                    if self.has_spheres {
                        r.spheres(p, best.t, |i, t| {
                            best = Closest {
                                t,
                                prim: p.id[i] & !SPHERE,
                                b: (0.0, 0.0),
                            };
                        });
                    }
                }
            }
            // Next: the nearest pushed child still in front of the closest hit.
            loop {
                if sp == 0 {
                    return (best.prim != u32::MAX).then_some(best);
                }
                sp -= 1;
                if stack[sp].1 <= best.t {
                    cur = stack[sp].0;
                    break;
                }
            }
        }
    }

    /// True if anything blocks `ray` before its `t_max`; stops at the first blocker.
    pub fn occluded(&self, ray: &Ray) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        if self.stack_need <= STACK {
            self.occluded_with(ray, &mut [0; STACK])
        } else {
            self.occluded_with(ray, &mut vec![0; self.stack_need])
        }
    }

    fn occluded_with(&self, ray: &Ray, stack: &mut [u32]) -> bool {
        let r = Prepared::new(ray);
        let mut sp = 0;
        let mut cur = 0u32;
        loop {
            if cur & LEAF == 0 {
                let n = &self.nodes[cur as usize];
                let (_, mut mask) = r.boxes(n, ray.t_max);
                while mask != 0 {
                    stack[sp] = n.child[mask.trailing_zeros() as usize];
                    sp += 1;
                    mask &= mask - 1;
                }
            } else {
                for p in &self.packets[leaf_range(cur)] {
                    let (t, _, _) = r.triangles(p, ray.t_max);
                    if t.simd_lt(f32x4::splat(ray.t_max)).any() {
                        return true;
                    }
                    let mut blocked = false;
                    if self.has_spheres {
                        r.spheres(p, ray.t_max, |_, _| blocked = true);
                    }
                    if blocked {
                        return true;
                    }
                }
            }
            if sp == 0 {
                return false;
            }
            sp -= 1;
            cur = stack[sp];
        }
    }
}

impl Bvh4 {
    /// Calls `each` with every primitive of a leaf whose box meets the ball of radius `r`
    /// around `c` (each primitive once; a primitive itself may lie outside the ball: the
    /// caller tests its shape). What the gather's visibility test asks: which surfaces could
    /// stand between a shading point and the photons around it ([`super::Geometry::near_ball`]).
    pub fn in_ball(&self, c: Vec3, r: f32, each: impl FnMut(u32)) {
        if self.nodes.is_empty() || r.is_nan() || r < 0.0 || !c.is_finite() {
            return;
        }
        if self.stack_need <= STACK {
            self.in_ball_with(c, r, each, &mut [0; STACK]);
        } else {
            self.in_ball_with(c, r, each, &mut vec![0; self.stack_need]);
        }
    }

    fn in_ball_with(&self, c: Vec3, r: f32, mut each: impl FnMut(u32), stack: &mut [u32]) {
        let (cc, r2) = (c.to_array().map(f32x4::splat), f32x4::splat(r * r));
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let cur = stack[sp];
            if cur & LEAF == 0 {
                let n = &self.nodes[cur as usize];
                // Squared distance from `c` to each child's box: per axis how far `c` lies
                // outside it (an empty box's −∞ upper end puts it infinitely far).
                let mut d2 = f32x4::ZERO;
                for (k, &ck) in cc.iter().enumerate() {
                    let out = (n.b[2 * k] - ck).fast_max(ck - n.b[2 * k + 1]);
                    let out = out.fast_max(f32x4::ZERO);
                    d2 += out * out;
                }
                let mut mask = d2.simd_le(r2).to_bitmask();
                while mask != 0 {
                    stack[sp] = n.child[mask.trailing_zeros() as usize];
                    sp += 1;
                    mask &= mask - 1;
                }
            } else {
                for p in &self.packets[leaf_range(cur)] {
                    for &id in p.id.iter().filter(|&&id| id != u32::MAX) {
                        each(id & !SPHERE);
                    }
                }
            }
        }
    }
}

/// How far a box is widened at `c` (about eight ulps, and at least 10⁻²⁰): a ray that lies
/// in a box's face, such as one running along a wall from a point on it, has a zero direction
/// component whose reciprocal is 10³⁰ (see `Prepared`), and the box must then hold it for every
/// distance: `10⁻²⁰ · 10³⁰` is beyond any scene.
fn pad(c: f32) -> f32 {
    c.abs() * (1.0 / (1 << 20) as f32) + 1e-20
}

/// A binary node's children, opened until four: the inner child of largest surface area is
/// replaced by its two children.
fn open(bvh2: &Bvh2, n: usize) -> Vec<usize> {
    let first = bvh2.nodes[n].first_index as usize;
    let mut kids = vec![first, first + 1];
    while kids.len() < W {
        let widest = kids
            .iter()
            .enumerate()
            .filter(|&(_, &k)| !bvh2.nodes[k].is_leaf())
            .max_by(|a, b| {
                let area = |k: usize| bvh2.nodes[k].aabb.half_area();
                area(*a.1).total_cmp(&area(*b.1))
            })
            .map(|(i, _)| i);
        let Some(i) = widest else { break };
        let f = bvh2.nodes[kids[i]].first_index as usize;
        kids[i] = f;
        kids.push(f + 1);
    }
    kids
}

fn shape_aabb(s: &Shape) -> Aabb {
    let (lo, hi) = s.bounds();
    Aabb::new(lo.into(), hi.into())
}

#[cfg(test)]
#[path = "tests_bvh.rs"]
mod tests;
