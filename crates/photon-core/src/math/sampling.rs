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

/// `1 − cos θ`, computed as `2 sin²(θ/2)`: for a cone of 0.01° `cos θ` rounds to exactly 1 in
/// f32 and `1 − cos θ` would be 0 (a cone with no solid angle and an infinite pdf).
#[inline]
pub fn one_minus_cos(theta: f32) -> f32 {
    let s = (0.5 * theta).sin();
    2.0 * s * s
}

/// A direction uniform in the cone of half-angle `theta_max` around +z, and its angle from +z.
///
/// Works in `1 − cos θ` throughout, so a cone far narrower than f32's spacing of cosines near 1
/// still spreads its directions (the x and y components carry them; z is 1 to f32 precision).
pub fn sample_uniform_cone(u: Vec2, theta_max: f32) -> (Vec3, f32) {
    let omc = u.x * one_minus_cos(theta_max);
    let r = (omc * (2.0 - omc)).max(0.0).sqrt();
    let theta = 2.0 * (0.5 * omc).sqrt().min(1.0).asin();
    let phi = 2.0 * PI * u.y;
    (Vec3::new(r * phi.cos(), r * phi.sin(), 1.0 - omc), theta)
}

/// Density of [`sample_uniform_cone`] per steradian.
pub fn uniform_cone_pdf(theta_max: f32) -> f32 {
    1.0 / (2.0 * PI * one_minus_cos(theta_max))
}

/// The angle between two unit vectors, accurate near 0 (`acos` of a dot product is not: in f32
/// it cannot tell angles below ~0.02° from 0).
#[inline]
pub fn angle_between(a: Vec3, b: Vec3) -> f32 {
    a.cross(b).length().atan2(a.dot(b))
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
        let t = 0.8f32.acos();
        let cone = |w: Vec3| {
            if angle_between(w, Vec3::Z) <= t {
                uniform_cone_pdf(t)
            } else {
                0.0
            }
        };
        assert!((integrate_pdf(cone) - 1.0).abs() < 0.02);
    }

    #[test]
    fn narrow_cones_keep_their_solid_angle() {
        // 0.01°: cos θ is 1 in f32, yet the cone has a solid angle and its samples spread.
        let t = 0.01f32.to_radians();
        assert_eq!(t.cos(), 1.0);
        let expect = std::f64::consts::PI * (t as f64).powi(2);
        assert!(((1.0 / uniform_cone_pdf(t)) as f64 / expect - 1.0).abs() < 1e-4);
        let mut rng = Rng::stream(4, 5, 6);
        let mut max = 0.0f32;
        for _ in 0..10_000 {
            let (w, th) = sample_uniform_cone(rng.next_2d(), t);
            assert!(th <= t * 1.0001 && (angle_between(w, Vec3::Z) - th).abs() < 1e-3 * t);
            max = max.max(th);
        }
        assert!(
            max > 0.99 * t,
            "samples fill the cone: max angle {max} of {t}"
        );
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
