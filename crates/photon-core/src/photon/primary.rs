//! A photon path's random numbers as a point of the unit cube, which adaptive photon tracing's
//! chains ([`super::chain`]) move: each coordinate is drawn the first time a decision reads it,
//! so a path holds exactly the numbers it used, and a mutation or a fresh tail changes them.

use crate::math::Rng;
use crate::sampler::PathNumbers;
use glam::Vec2;

/// One photon path's numbers as a point of the unit cube, coordinate `d` for dimension `d`;
/// coordinates no decision has read yet are drawn when first read (from `rng`), so a path
/// only ever holds the numbers it used.
#[derive(Clone, Debug)]
pub struct PrimarySample {
    /// The coordinates read so far.
    pub u: Vec<f32>,
    rng: Rng,
}

impl PrimarySample {
    /// A point with no coordinate drawn yet: a uniform sample of the cube.
    pub fn fresh(rng: Rng) -> Self {
        Self { u: Vec::new(), rng }
    }

    /// `u` with every coordinate from the first of bounce `bounce` on drawn anew (from `rng`,
    /// when read), those before kept.
    pub fn with_fresh_tail(u: &[f32], bounce: u32, rng: Rng) -> Self {
        let keep = (crate::sampler::dims::segment(bounce) as usize).min(u.len());
        Self {
            u: u[..keep].to_vec(),
            rng,
        }
    }

    /// `u` moved by up to `size` along every coordinate (uniformly, wrapped into [0, 1)),
    /// with `draws` giving the moves and `rng` any coordinate not yet read.
    pub fn mutated(u: &[f32], size: f32, draws: &mut Rng, rng: Rng) -> Self {
        let u = u
            .iter()
            .map(|&x| {
                let y = x + size * (2.0 * draws.next_f32() - 1.0);
                let y = y - y.floor();
                // `y - floor(y)` can round to 1.0 for a tiny negative y.
                if y >= 1.0 { 0.0 } else { y }
            })
            .collect();
        Self { u, rng }
    }

    #[inline]
    fn at(&mut self, d: u32) -> f32 {
        let d = d as usize;
        while self.u.len() <= d {
            self.u.push(self.rng.next_f32());
        }
        self.u[d]
    }
}

impl PathNumbers for PrimarySample {
    #[inline]
    fn get_1d(&mut self, d: u32) -> f32 {
        self.at(d)
    }
    #[inline]
    fn get_2d(&mut self, d: u32) -> Vec2 {
        Vec2::new(self.at(d), self.at(d + 1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh tail keeps exactly the numbers before its bounce's first dimension and draws
    /// the rest anew when read.
    #[test]
    fn a_fresh_tail_keeps_the_numbers_before_its_bounce() {
        let mut old = PrimarySample::fresh(Rng::stream(1, 2, 3));
        old.get_1d(40);
        let from = crate::sampler::dims::segment(2) as usize;
        let mut tail = PrimarySample::with_fresh_tail(&old.u, 2, Rng::stream(9, 9, 9));
        assert_eq!(tail.u, old.u[..from]);
        tail.get_1d(40);
        assert_eq!(tail.u[..from], old.u[..from]);
        assert!(
            tail.u[from..]
                .iter()
                .zip(&old.u[from..])
                .all(|(a, b)| a != b)
        );
        // A bounce past the path's end keeps it whole.
        let whole = PrimarySample::with_fresh_tail(&old.u, 100, Rng::stream(0, 0, 0));
        assert_eq!(whole.u, old.u);
    }

    /// A mutation stays in the cube, moves every coordinate by at most the size (wrapped), and
    /// a fresh sample draws its coordinates when they are read, the same ones when read again.
    #[test]
    fn mutations_stay_in_the_cube_and_within_the_size() {
        let mut fresh = PrimarySample::fresh(Rng::stream(1, 2, 3));
        let a = fresh.get_2d(4);
        assert_eq!(fresh.u.len(), 6);
        assert_eq!(fresh.get_2d(4), a);
        let mut draws = Rng::stream(5, 6, 7);
        for size in [1e-4, 0.01, 0.3, 1.0] {
            let m = PrimarySample::mutated(&fresh.u, size, &mut draws, Rng::stream(0, 0, 0));
            for (x, y) in fresh.u.iter().zip(&m.u) {
                assert!((0.0..1.0).contains(y), "{y}");
                let d = (x - y).abs();
                assert!(d.min(1.0 - d) <= size + 1e-6, "{x} -> {y} at size {size}");
            }
        }
    }
}
