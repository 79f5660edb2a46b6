//! A synthetic photon distribution like cornell-glass's, for benchmarks, scaling runs and tests.
//!
//! Uniform on the five walls of the [-1, 1]³ box and on its two spheres, plus a dense caustic
//! spot on the floor (15 % of the points): clustered and mostly coplanar, as photon maps are.

use crate::math::{Rng, sample_uniform_sphere};
use glam::Vec3;

/// One point of the distribution.
pub fn sample_point(rng: &mut Rng) -> Vec3 {
    let (a, b) = (rng.next_f32() * 2.0 - 1.0, rng.next_f32() * 2.0 - 1.0);
    let u = rng.next_f32();
    if u < 0.15 {
        // The caustic under the glass sphere: a tight bell-shaped spot on the floor.
        let r = 0.08 * (rng.next_f32() + rng.next_f32() + rng.next_f32() - 1.5);
        let s = 0.08 * (rng.next_f32() + rng.next_f32() + rng.next_f32() - 1.5);
        return Vec3::new(0.4 + r, -1.0, 0.3 + s);
    }
    if u < 0.25 {
        let d = sample_uniform_sphere(rng.next_2d());
        return if rng.next_f32() < 0.5 {
            Vec3::new(0.4, -0.45, 0.3) + d * 0.35
        } else {
            Vec3::new(-0.4, -0.6, -0.35) + d * 0.4
        };
    }
    match (u * 20.0) as u32 % 5 {
        0 => Vec3::new(a, -1.0, b),
        1 => Vec3::new(a, 1.0, b),
        2 => Vec3::new(a, b, -1.0),
        3 => Vec3::new(-1.0, a, b),
        _ => Vec3::new(1.0, a, b),
    }
}

/// `n` points of the distribution from stream `seed`.
pub fn cornell_like_points(n: usize, seed: u64) -> Vec<Vec3> {
    let mut rng = Rng::stream(seed, 0, 0);
    (0..n).map(|_| sample_point(&mut rng)).collect()
}
