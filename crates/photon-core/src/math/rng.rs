/// A small, fast PCG32 generator; one independent stream per `(seed, index)`.
///
/// Each photon path and each pixel gets its own stream, so the image does not depend on which
/// thread ran which piece of work: the heart of "same seed, same image, any thread count".
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    inc: u64,
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A 64-bit hash of two values (splitmix64 twice): the random digit permutations and scrambling
/// seeds of the low-discrepancy sequences come from it.
pub(crate) fn hash(a: u64, b: u64) -> u64 {
    splitmix64(a ^ splitmix64(b))
}

impl Rng {
    /// The stream for work item `index` of a run seeded with `seed`; `domain` keeps the photon
    /// pass, the caustic pass and the eye pass apart even for equal indices.
    pub fn stream(seed: u64, domain: u64, index: u64) -> Self {
        let a = splitmix64(seed ^ splitmix64(domain.wrapping_mul(0x9e37_79b9)));
        let state = splitmix64(a ^ index);
        let inc = (splitmix64(state ^ 0xda3e_39cb_94b9_5bdb) << 1) | 1;
        let mut rng = Self { state: 0, inc };
        rng.next_u32();
        rng.state = rng.state.wrapping_add(state);
        rng.next_u32();
        rng
    }

    /// The next 32 random bits.
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// A uniform float in [0, 1).
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }

    /// Two uniform floats in [0, 1)².
    pub fn next_2d(&mut self) -> glam::Vec2 {
        let x = self.next_f32();
        glam::Vec2::new(x, self.next_f32())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_and_repeat() {
        let mut a = Rng::stream(1, 0, 5);
        let mut b = Rng::stream(1, 0, 5);
        let mut c = Rng::stream(1, 0, 6);
        let xa: Vec<u32> = (0..8).map(|_| a.next_u32()).collect();
        let xb: Vec<u32> = (0..8).map(|_| b.next_u32()).collect();
        let xc: Vec<u32> = (0..8).map(|_| c.next_u32()).collect();
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
    }

    #[test]
    fn uniform_mean() {
        let mut r = Rng::stream(7, 1, 0);
        let n = 100_000;
        let m: f64 = (0..n).map(|_| r.next_f32() as f64).sum::<f64>() / n as f64;
        assert!((m - 0.5).abs() < 0.005, "{m}");
    }
}
