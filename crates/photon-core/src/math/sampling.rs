use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// Cosine-weighted direction on the hemisphere around +z (Malley's method).
pub fn sample_cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = sample_concentric_disk(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

/// Density of [`sample_cosine_hemisphere`] per steradian.
pub fn cosine_hemisphere_pdf(w: Vec3) -> f32 {
    w.z.max(0.0) * FRAC_1_PI
}

/// A point on the unit disk, uniform by area (Shirley–Chiu concentric map).
pub fn sample_concentric_disk(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    let (r, theta) = if o.x.abs() > o.y.abs() {
        (o.x, PI / 4.0 * (o.y / o.x))
    } else {
        (o.y, PI / 2.0 - PI / 4.0 * (o.x / o.y))
    };
    Vec2::new(r * theta.cos(), r * theta.sin())
}

/// A direction uniform on the unit sphere.
pub fn sample_uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Density of [`sample_uniform_sphere`] per steradian.
pub fn uniform_sphere_pdf() -> f32 {
    1.0 / (4.0 * PI)
}

/// A direction uniform in the cone of half-angle `acos(cos_max)` around +z.
pub fn sample_uniform_cone(u: Vec2, cos_max: f32) -> Vec3 {
    let z = 1.0 - u.x * (1.0 - cos_max);
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Density of [`sample_uniform_cone`] per steradian.
pub fn uniform_cone_pdf(cos_max: f32) -> f32 {
    1.0 / (2.0 * PI * (1.0 - cos_max))
}

/// Barycentric coordinates uniform over a triangle (the square-root warp).
pub fn sample_uniform_triangle(u: Vec2) -> (f32, f32) {
    let su = u.x.sqrt();
    (1.0 - su, u.y * su)
}

/// A direction around +z with density ∝ cosⁿ θ: the lobe of the modified Phong BRDF.
pub fn sample_phong_lobe(u: Vec2, exponent: f32) -> Vec3 {
    let z = u.x.powf(1.0 / (exponent + 1.0));
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Density of [`sample_phong_lobe`] per steradian.
pub fn phong_lobe_pdf(w: Vec3, exponent: f32) -> f32 {
    if w.z <= 0.0 {
        0.0
    } else {
        (exponent + 1.0) / (2.0 * PI) * w.z.powf(exponent)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rng;

    /// Monte Carlo estimate of ∫ pdf over the sphere, with directions drawn uniformly.
    fn integrate_pdf(pdf: impl Fn(Vec3) -> f32) -> f64 {
        let mut rng = Rng::stream(3, 3, 3);
        let n = 400_000;
        let mut sum = 0.0f64;
        for _ in 0..n {
            let w = sample_uniform_sphere(rng.next_2d());
            sum += (pdf(w) / uniform_sphere_pdf()) as f64;
        }
        sum / n as f64
    }

    #[test]
    fn pdfs_integrate_to_one() {
        assert!((integrate_pdf(cosine_hemisphere_pdf) - 1.0).abs() < 0.01);
        assert!((integrate_pdf(|w| phong_lobe_pdf(w, 10.0)) - 1.0).abs() < 0.02);
        let c = 0.8f32;
        let cone = |w: Vec3| if w.z >= c { uniform_cone_pdf(c) } else { 0.0 };
        assert!((integrate_pdf(cone) - 1.0).abs() < 0.02);
    }

    #[test]
    fn samples_follow_their_pdf() {
        // Mean of cos θ under the cosine lobe is 2/3; under cosⁿ it is (n+1)/(n+2).
        let mut rng = Rng::stream(1, 2, 3);
        let n = 200_000;
        let m: f32 = (0..n)
            .map(|_| sample_cosine_hemisphere(rng.next_2d()).z)
            .sum::<f32>()
            / n as f32;
        assert!((m - 2.0 / 3.0).abs() < 0.005);
        let m: f32 = (0..n)
            .map(|_| sample_phong_lobe(rng.next_2d(), 5.0).z)
            .sum::<f32>()
            / n as f32;
        assert!((m - 6.0 / 7.0).abs() < 0.005);
        for _ in 0..1000 {
            let d = sample_concentric_disk(rng.next_2d());
            assert!(d.length() <= 1.0 + 1e-6);
            let (b0, b1) = sample_uniform_triangle(rng.next_2d());
            assert!(b0 >= 0.0 && b1 >= 0.0 && b0 + b1 <= 1.0 + 1e-6);
        }
    }
}
