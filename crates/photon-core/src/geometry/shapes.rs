use super::Ray;
use glam::Vec3;

/// Möller–Trumbore: `(t, b1, b2)` of the hit with triangle `p0, p0+e1, p0+e2`, if in `(0, t_max)`.
#[inline]
pub fn intersect_triangle(ray: &Ray, p0: Vec3, e1: Vec3, e2: Vec3) -> Option<(f32, f32, f32)> {
    let pvec = ray.dir.cross(e2);
    let det = e1.dot(pvec);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let tvec = ray.origin - p0;
    let b1 = tvec.dot(pvec) * inv;
    if !(0.0..=1.0).contains(&b1) {
        return None;
    }
    let qvec = tvec.cross(e1);
    let b2 = ray.dir.dot(qvec) * inv;
    if b2 < 0.0 || b1 + b2 > 1.0 {
        return None;
    }
    let t = e2.dot(qvec) * inv;
    if t > 0.0 && t < ray.t_max {
        Some((t, b1, b2))
    } else {
        None
    }
}

/// Distance to the nearest hit with a sphere in `(0, t_max)`, or infinity.
///
/// Uses the numerically careful form of Ray Tracing Gems ch. 7: the discriminant from the
/// distance of the centre to the ray, and the smaller root from `c / q`.
#[inline]
pub fn intersect_sphere(ray: &Ray, center: Vec3, radius: f32) -> f32 {
    let f = ray.origin - center;
    let b = -f.dot(ray.dir);
    let perp = f + b * ray.dir;
    let disc = radius * radius - perp.length_squared();
    if disc < 0.0 {
        return f32::INFINITY;
    }
    let c = f.length_squared() - radius * radius;
    let q = b + disc.sqrt().copysign(b);
    let (mut t0, mut t1) = if q == 0.0 { (0.0, 0.0) } else { (c / q, q) };
    if t0 > t1 {
        std::mem::swap(&mut t0, &mut t1);
    }
    // A small relative floor keeps a ray that leaves the sphere from hitting it again at t ≈ 0.
    let eps = 1e-5 * radius;
    if t0 > eps && t0 < ray.t_max {
        t0
    } else if t1 > eps && t1 < ray.t_max {
        t1
    } else {
        f32::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_hit_and_miss() {
        let r = Ray::new(Vec3::new(0.2, 0.2, 1.0), Vec3::NEG_Z);
        let h = intersect_triangle(&r, Vec3::ZERO, Vec3::X, Vec3::Y).unwrap();
        assert!((h.0 - 1.0).abs() < 1e-6 && (h.1 - 0.2).abs() < 1e-6 && (h.2 - 0.2).abs() < 1e-6);
        let r = Ray::new(Vec3::new(0.8, 0.8, 1.0), Vec3::NEG_Z);
        assert!(intersect_triangle(&r, Vec3::ZERO, Vec3::X, Vec3::Y).is_none());
    }

    #[test]
    fn sphere_from_outside_and_inside() {
        let r = Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::NEG_Z);
        assert!((intersect_sphere(&r, Vec3::ZERO, 1.0) - 4.0).abs() < 1e-5);
        let r = Ray::new(Vec3::ZERO, Vec3::X);
        assert!((intersect_sphere(&r, Vec3::ZERO, 2.0) - 2.0).abs() < 1e-5);
        let r = Ray::new(Vec3::new(0.0, 3.0, 5.0), Vec3::NEG_Z);
        assert!(intersect_sphere(&r, Vec3::ZERO, 1.0).is_infinite());
    }
}
