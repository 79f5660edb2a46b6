//! The four-wide BVH against brute force: every primitive tested for every ray.

use super::*;
use crate::geometry::intersect_triangle;
use crate::math::{Rng, sample_uniform_sphere};

/// Brute force with the same tests: the nearest distance and every primitive at that distance.
fn brute(shapes: &[Shape], ray: &Ray) -> (f32, Vec<u32>) {
    let t_of = |s: &Shape| match *s {
        Shape::Triangle(p0, e1, e2) => {
            intersect_triangle(ray, p0, e1, e2).map_or(f32::INFINITY, |h| h.0)
        }
        Shape::Sphere(c, r) => intersect_sphere(ray, c, r),
    };
    let ts: Vec<f32> = shapes.iter().map(t_of).collect();
    let best = ts.iter().copied().fold(f32::INFINITY, f32::min);
    let at = (0..shapes.len() as u32).filter(|&i| ts[i as usize] == best && best < f32::INFINITY);
    (best, at.collect())
}

/// A box of axis-aligned walls (two triangles each, rays can start on them and run along
/// them), small random triangles inside, a few spheres, and one thin slab.
fn scene(rng: &mut Rng, small: usize) -> Vec<Shape> {
    let mut s = Vec::new();
    for axis in 0..3 {
        for side in [-1.0f32, 1.0] {
            let (u, v) = (
                Vec3::AXES[(axis + 1) % 3] * 2.0,
                Vec3::AXES[(axis + 2) % 3] * 2.0,
            );
            let p0 = Vec3::AXES[axis] * side - (u + v) * 0.5;
            s.push(Shape::Triangle(p0, u, v));
            s.push(Shape::Triangle(p0 + u + v, -u, -v));
        }
    }
    for _ in 0..small {
        let p0 = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 1.6 - 0.8;
        let e =
            |rng: &mut Rng| (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) - 0.5) * 0.2;
        s.push(Shape::Triangle(p0, e(rng), e(rng)));
    }
    for k in 0..3 {
        s.push(Shape::Sphere(
            Vec3::new(-0.5 + 0.5 * k as f32, 0.3, 0.0),
            0.05 + 0.1 * k as f32,
        ));
    }
    s.push(Shape::Triangle(
        Vec3::new(-0.3, 0.0, -0.3),
        Vec3::new(0.6, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.6),
    ));
    s.push(Shape::Triangle(
        Vec3::new(-0.3, 1e-6, -0.3),
        Vec3::new(0.0, 0.0, 0.6),
        Vec3::new(0.6, 0.0, 0.0),
    ));
    s
}

fn rays(rng: &mut Rng, n: usize) -> Vec<Ray> {
    let mut out = Vec::new();
    for i in 0..n {
        let o = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 1.9 - 0.95;
        let d = sample_uniform_sphere(rng.next_2d());
        let t_max = if i % 3 == 0 {
            rng.next_f32() * 2.0
        } else {
            f32::INFINITY
        };
        out.push(Ray {
            origin: o,
            dir: d,
            t_max,
        });
    }
    // Axis-aligned directions with ±0 components, from inside and from exactly on a wall.
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            for zero in [0.0f32, -0.0] {
                let mut d = Vec3::splat(zero);
                d[axis] = sign;
                let mut o = Vec3::new(0.11, -0.23, 0.37);
                out.push(Ray::new(o, d));
                o[(axis + 1) % 3] = 1.0;
                out.push(Ray::new(o, d));
            }
        }
    }
    out
}

#[test]
fn closest_and_shadow_hits_are_brute_forces() {
    let mut rng = Rng::stream(11, 0, 0);
    for small in [0, 3, 40, 2000] {
        let shapes = scene(&mut rng, small);
        let bvh = Bvh4::build(&shapes);
        for ray in rays(&mut rng, 3000) {
            let (t, at) = brute(&shapes, &ray);
            let got = bvh.closest(&ray);
            match got {
                None => assert!(
                    at.is_empty(),
                    "missed t = {t} along {ray:?} ({small} small)"
                ),
                Some(c) => {
                    assert!(
                        c.t.to_bits() == t.to_bits() && at.contains(&c.prim),
                        "{c:?} but brute force t = {t} on {at:?} along {ray:?}"
                    );
                    if let Shape::Triangle(p0, e1, e2) = shapes[c.prim as usize] {
                        let (_, b1, b2) = intersect_triangle(&ray, p0, e1, e2).unwrap();
                        assert_eq!(
                            (b1.to_bits(), b2.to_bits()),
                            (c.b.0.to_bits(), c.b.1.to_bits())
                        );
                    }
                }
            }
            assert_eq!(bvh.occluded(&ray), !at.is_empty(), "shadow ray {ray:?}");
        }
    }
}

#[test]
fn one_primitive_and_none() {
    let tri = [Shape::Triangle(Vec3::ZERO, Vec3::X, Vec3::Y)];
    let bvh = Bvh4::build(&tri);
    let hit = bvh
        .closest(&Ray::new(Vec3::new(0.2, 0.2, 1.0), Vec3::NEG_Z))
        .unwrap();
    assert_eq!((hit.t, hit.prim), (1.0, 0));
    assert!(bvh.occluded(&Ray::new(Vec3::new(0.2, 0.2, -1.0), Vec3::Z)));
    assert!(!bvh.occluded(&Ray::new(Vec3::new(0.9, 0.9, -1.0), Vec3::Z)));
    let none = Bvh4::build(&[]);
    assert!(none.closest(&Ray::new(Vec3::ZERO, Vec3::Z)).is_none());
    assert!(!none.occluded(&Ray::new(Vec3::ZERO, Vec3::Z)));
}

#[test]
fn the_stack_bound_holds() {
    // Triangles shrinking geometrically toward a point make a deep tree; a stack of exactly
    // `stack_need` entries (as the heap path allocates) must never overflow.
    let shapes: Vec<Shape> = (0..400)
        .map(|i| {
            let s = 0.9f32.powi(i);
            Shape::Triangle(
                Vec3::new(s, 0.0, -1.0),
                Vec3::new(s * 0.5, 0.0, 2.0),
                Vec3::new(0.0, s * 0.5, 0.0),
            )
        })
        .collect();
    let mut rng = Rng::stream(5, 0, 0);
    for shapes in [shapes, scene(&mut rng, 2000)] {
        let bvh = Bvh4::build(&shapes);
        for ray in rays(&mut rng, 500) {
            let (t, at) = brute(&shapes, &ray);
            let heap = bvh.closest_with(&ray, &mut vec![(0, 0.0); bvh.stack_need]);
            assert_eq!(
                heap.map(|c| c.t.to_bits()),
                (!at.is_empty()).then_some(t.to_bits())
            );
            assert_eq!(
                bvh.occluded_with(&ray, &mut vec![0; bvh.stack_need]),
                !at.is_empty()
            );
        }
    }
}

#[test]
fn hits_right_beside_the_origin_are_found() {
    // A ray leaving the floor 5·10⁻⁵ from a wall toward it: the wall is hit at t ≈ 7·10⁻⁵.
    // (The traversal before this BVH clamped a box's entry to 10⁻⁴ and passed through walls
    // this near: photons leaving a corner leaked out of it.)
    let shapes = [
        Shape::Triangle(
            Vec3::new(0.0, -1.0, -1.0),
            Vec3::new(0.0, 2.0, 0.0),
            Vec3::new(0.0, 0.0, 2.0),
        ),
        Shape::Triangle(
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 2.0),
        ),
    ];
    let bvh = Bvh4::build(&shapes);
    let ray = Ray::new(
        Vec3::new(-5e-5, 1e-6, -0.5),
        Vec3::new(1.0, 1.0, 0.0).normalize(),
    );
    let hit = bvh
        .closest(&ray)
        .unwrap_or_else(|| panic!("{:?}", brute(&shapes, &ray)));
    assert_eq!(hit.prim, 0);
    assert!(hit.t < 1e-4, "{hit:?}");
    assert!(bvh.occluded(&Ray { t_max: 1e-4, ..ray }));
}
