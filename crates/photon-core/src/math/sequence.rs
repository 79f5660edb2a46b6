//! Low-discrepancy sequences: the seed paper's "better generators of random numbers".
//!
//! A quasi-Monte Carlo point set covers the unit square (or cube) more evenly than independent
//! random points: fewer clumps and holes, so estimates averaged over it are less noisy. Two
//! classics, both randomised so that each seed gives an unbiased, independent-looking set:
//!
//! - **Halton**: coordinate `d` of point `i` is the radical inverse of `i` in the `d`-th prime
//!   base (the digits of `i` mirrored around the radix point), with every digit passed through a
//!   random permutation (Faure–Tezuka style digit scrambling), which breaks the correlations of
//!   the plain sequence in higher bases.
//! - **Sobol**: base 2, coordinate `d` from a generator matrix (Joe and Kuo's direction numbers),
//!   then Owen-scrambled — every binary digit flipped by a hash of the digits above it (Laine and
//!   Karras's hash, as Burley 2020 uses it) — which keeps the sequence's stratification and makes
//!   it random.
//!
//! This module only generates the point sets (and measures them); which dimension of a photon
//! path or a pixel sample each coordinate feeds is the sampler's business.

/// Joe–Kuo direction-number parameters (new-joe-kuo-6.21201) for Sobol dimensions 2 to 32
/// (dimension 1 is the van der Corput sequence): (degree s, coefficients a, initial m values).
const JOE_KUO: [(u32, u32, [u32; 7]); 31] = [
    (1, 0, [1, 0, 0, 0, 0, 0, 0]),
    (2, 1, [1, 3, 0, 0, 0, 0, 0]),
    (3, 1, [1, 3, 1, 0, 0, 0, 0]),
    (3, 2, [1, 1, 1, 0, 0, 0, 0]),
    (4, 1, [1, 1, 3, 3, 0, 0, 0]),
    (4, 4, [1, 3, 5, 13, 0, 0, 0]),
    (5, 2, [1, 1, 5, 5, 17, 0, 0]),
    (5, 4, [1, 1, 5, 5, 5, 0, 0]),
    (5, 7, [1, 1, 7, 11, 19, 0, 0]),
    (5, 11, [1, 1, 5, 1, 1, 0, 0]),
    (5, 13, [1, 1, 1, 3, 11, 0, 0]),
    (5, 14, [1, 3, 5, 5, 31, 0, 0]),
    (6, 1, [1, 3, 3, 9, 7, 49, 0]),
    (6, 13, [1, 1, 1, 15, 21, 21, 0]),
    (6, 16, [1, 3, 1, 13, 27, 49, 0]),
    (6, 19, [1, 1, 1, 15, 7, 5, 0]),
    (6, 22, [1, 3, 1, 15, 13, 25, 0]),
    (6, 25, [1, 1, 5, 5, 19, 61, 0]),
    (7, 1, [1, 3, 7, 11, 23, 15, 103]),
    (7, 4, [1, 3, 7, 13, 13, 15, 69]),
    (7, 7, [1, 1, 3, 13, 7, 35, 63]),
    (7, 8, [1, 3, 5, 9, 1, 25, 53]),
    (7, 14, [1, 3, 1, 13, 9, 35, 107]),
    (7, 19, [1, 3, 1, 5, 27, 61, 31]),
    (7, 21, [1, 1, 5, 11, 19, 41, 61]),
    (7, 28, [1, 3, 5, 3, 3, 13, 69]),
    (7, 31, [1, 1, 7, 13, 1, 19, 1]),
    (7, 32, [1, 3, 7, 5, 13, 19, 59]),
    (7, 37, [1, 1, 3, 9, 25, 29, 41]),
    (7, 41, [1, 3, 5, 13, 23, 1, 55]),
    (7, 42, [1, 3, 7, 3, 13, 59, 17]),
];

/// Sobol dimensions available.
pub const SOBOL_DIMENSIONS: usize = JOE_KUO.len() + 1;

/// The 32 direction numbers of Sobol dimension `d` (0-based), as 32-bit fractions.
const fn sobol_directions(d: usize) -> [u32; 32] {
    let mut v = [0u32; 32];
    if d == 0 {
        let mut i = 0;
        while i < 32 {
            v[i] = 1 << (31 - i);
            i += 1;
        }
        return v;
    }
    let (s, a, m) = JOE_KUO[d - 1];
    let s = s as usize;
    let mut i = 0;
    while i < s {
        v[i] = m[i] << (31 - i);
        i += 1;
    }
    while i < 32 {
        let mut x = v[i - s] ^ (v[i - s] >> s);
        let mut k = 1;
        while k < s {
            if (a >> (s - 1 - k)) & 1 == 1 {
                x ^= v[i - k];
            }
            k += 1;
        }
        v[i] = x;
        i += 1;
    }
    v
}

/// Every dimension's generator matrix, computed at compile time.
static SOBOL_MATRICES: [[u32; 32]; SOBOL_DIMENSIONS] = {
    let mut all = [[0u32; 32]; SOBOL_DIMENSIONS];
    let mut d = 0;
    while d < SOBOL_DIMENSIONS {
        all[d] = sobol_directions(d);
        d += 1;
    }
    all
};

/// Coordinate `d` of Sobol point `index`, before scrambling, as a 32-bit fraction.
pub fn sobol_bits(index: u32, d: usize) -> u32 {
    let v = &SOBOL_MATRICES[d % SOBOL_DIMENSIONS];
    let mut x = 0u32;
    let mut i = index;
    // One XOR per set bit of the index.
    while i != 0 {
        x ^= v[i.trailing_zeros() as usize];
        i &= i - 1;
    }
    x
}

/// Laine and Karras's hash, whose low bits depend only on the input's low bits: applied to a
/// bit-reversed fraction it flips each digit by a function of the digits above it.
fn laine_karras(mut x: u32, seed: u32) -> u32 {
    x = x.wrapping_add(seed);
    x ^= x.wrapping_mul(0x6c50_b47c);
    x ^= x.wrapping_mul(0xb82f_1e52);
    x ^= x.wrapping_mul(0xc7af_e638);
    x ^= x.wrapping_mul(0x8d22_f6e6);
    x
}

// ANCHOR: owen
/// Owen's nested uniform scrambling of a 32-bit fraction (hash-based, Burley 2020).
pub fn owen_scramble(x: u32, seed: u32) -> u32 {
    laine_karras(x.reverse_bits(), seed).reverse_bits()
}
// ANCHOR_END: owen

/// A 32-bit fraction as an `f32` in [0, 1).
#[inline]
fn to_unit(x: u32) -> f32 {
    // 24 bits: the most an f32 below 1 holds exactly.
    (x >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

/// The 32-bit Owen-scrambling seed of dimension `d` for `seed`.
#[inline]
pub fn sobol_seed(seed: u64, d: usize) -> u32 {
    (super::rng::hash(seed, d as u64) & 0xffff_ffff) as u32
}

/// Coordinate `d` of the Owen-scrambled Sobol point `index` for `seed`.
pub fn sobol(index: u32, d: usize, seed: u64) -> f32 {
    sobol_scrambled(index, d, sobol_seed(seed, d))
}

/// Coordinate `d` of Sobol point `index`, Owen-scrambled with the dimension's own 32-bit seed
/// (from [`sobol_seed`]): samplers compute the seeds once.
#[inline]
pub fn sobol_scrambled(index: u32, d: usize, scramble: u32) -> f32 {
    to_unit(owen_scramble(sobol_bits(index, d), scramble))
}

/// The first primes, the bases of the Halton dimensions.
const PRIMES: [u32; 32] = [
    2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97,
    101, 103, 107, 109, 113, 127, 131,
];

/// Halton dimensions available.
pub const HALTON_DIMENSIONS: usize = PRIMES.len();

/// The digits a base-`base` coordinate keeps: enough that `base^digits ≥ 2³²`, so the first
/// 2³² points stay distinct and the dropped digits weigh less than 2⁻³² (below an `f32`'s
/// resolution).
fn halton_digits(base: u32) -> usize {
    let mut digits = 0;
    let mut reach = 1u64;
    while reach < 1 << 32 {
        reach *= base as u64;
        digits += 1;
    }
    digits
}

/// Coordinate `d` of the digit-scrambled Halton point `index` for `seed`: the radical inverse in
/// base `PRIMES[d]`, each digit mapped by a permutation of the digits drawn from `seed`, the
/// dimension and the digit's position (so the point set stays a Halton set, only reordered
/// within each digit). The definition: it builds the dimension's tables on every call, so
/// samplers use the same numbers from [`HaltonTables`], computed once.
pub fn halton(index: u64, d: usize, seed: u64) -> f32 {
    HaltonDimension::new(d % HALTON_DIMENSIONS, seed).value(index)
}

/// The permutation of base `base`'s digits for (seed, dimension, position): a Fisher–Yates
/// shuffle driven by a hash, so every (seed, dimension, position) has its own.
fn digit_permutation(base: u32, seed: u64, d: u64, position: u64) -> Vec<u8> {
    let mut perm: Vec<u8> = (0..base as u8).collect();
    let mut h = super::rng::hash(seed ^ (d << 32), position);
    for k in (1..base as usize).rev() {
        h = super::rng::hash(h, k as u64);
        let j = (h % (k as u64 + 1)) as usize;
        perm.swap(k, j);
    }
    perm
}

/// One Halton dimension's digit permutations for one seed.
#[derive(Clone, Debug)]
struct HaltonDimension {
    base: u32,
    /// The permutations of the digit positions, one after the other (`base` entries each).
    perms: Vec<u8>,
    /// `tail[k]`: what the positions from `k` on add when the index has no digits left there
    /// (every digit zero — but a permuted zero need not be zero).
    tail: Vec<f64>,
}

impl HaltonDimension {
    fn new(d: usize, seed: u64) -> Self {
        let base = PRIMES[d];
        let digits = halton_digits(base);
        let mut perms = Vec::with_capacity(digits * base as usize);
        for position in 0..digits {
            perms.extend(digit_permutation(base, seed, d as u64, position as u64));
        }
        let inv = 1.0 / base as f64;
        let mut tail = vec![0.0f64; digits + 1];
        for k in (0..digits).rev() {
            let weight = inv.powi(k as i32 + 1);
            tail[k] = tail[k + 1] + perms[k * base as usize] as f64 * weight;
        }
        Self { base, perms, tail }
    }

    /// The scrambled radical inverse of `index`: its digits through the permutations, then the
    /// zeros beyond its last digit from the precomputed tail.
    #[inline]
    fn value(&self, index: u64) -> f32 {
        let base = self.base as u64;
        let inv = 1.0 / base as f64;
        let digits = self.tail.len() - 1;
        let mut f = inv;
        let mut x = 0.0f64;
        let mut k = 0;
        let mut i = index;
        // 64-bit division only while the index needs it; 32-bit is the faster.
        while i > u32::MAX as u64 && k < digits {
            x += self.perms[k * base as usize + (i % base) as usize] as f64 * f;
            i /= base;
            f *= inv;
            k += 1;
        }
        let (mut i, base) = (i as u32, base as u32);
        while i != 0 && k < digits {
            x += self.perms[k * base as usize + (i % base) as usize] as f64 * f;
            i /= base;
            f *= inv;
            k += 1;
        }
        ((x + self.tail[k]) as f32).min(1.0 - f32::EPSILON / 2.0)
    }
}

/// Every Halton dimension's digit permutations for one seed, computed once (≈ 12 000 bytes), so
/// a coordinate costs one table lookup per digit instead of a shuffle.
#[derive(Clone, Debug)]
pub struct HaltonTables {
    dims: Vec<HaltonDimension>,
}

impl HaltonTables {
    /// The permutations [`halton`] uses for `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            dims: (0..HALTON_DIMENSIONS)
                .map(|d| HaltonDimension::new(d, seed))
                .collect(),
        }
    }

    /// Coordinate `d` (below [`HALTON_DIMENSIONS`]) of point `index`: the same number as
    /// [`halton`] for this table's seed.
    #[inline]
    pub fn value(&self, index: u64, d: usize) -> f32 {
        self.dims[d].value(index)
    }
}

/// The star discrepancy of 2D points in [0, 1)²: the largest difference, over boxes
/// [0, x) × [0, y) anchored at the origin, between the share of points inside and the box's area.
/// Computed exactly — the extreme boxes have corners at the points' coordinates (or 1), open
/// or closed — in O(n³), for the test's few hundred points.
pub fn star_discrepancy(points: &[(f32, f32)]) -> f64 {
    let n = points.len() as f64;
    let mut xs: Vec<f64> = points.iter().map(|p| p.0 as f64).collect();
    let mut ys: Vec<f64> = points.iter().map(|p| p.1 as f64).collect();
    xs.push(1.0);
    ys.push(1.0);
    xs.sort_by(f64::total_cmp);
    ys.sort_by(f64::total_cmp);
    xs.dedup();
    ys.dedup();
    let mut worst = 0.0f64;
    for &x in &xs {
        for &y in &ys {
            let (mut open, mut closed) = (0usize, 0usize);
            for p in points {
                let (px, py) = (p.0 as f64, p.1 as f64);
                if px < x && py < y {
                    open += 1;
                }
                if px <= x && py <= y {
                    closed += 1;
                }
            }
            let area = x * y;
            worst = worst
                .max(area - open as f64 / n)
                .max(closed as f64 / n - area);
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rng;

    /// The first 2^m points of Sobol dimensions 0 and 1 form a (0, m, 2)-net: every box of
    /// area 2^-m that is a product of dyadic intervals holds exactly one point — and Owen
    /// scrambling keeps that.
    #[test]
    fn sobol_is_a_zero_net_in_two_dimensions_scrambled_or_not() {
        let m = 8u32;
        let n = 1usize << m;
        for seed in [None, Some(1u64), Some(77)] {
            let pts: Vec<(f32, f32)> = (0..n as u32)
                .map(|i| match seed {
                    None => (to_unit(sobol_bits(i, 0)), to_unit(sobol_bits(i, 1))),
                    Some(s) => (sobol(i, 0, s), sobol(i, 1, s)),
                })
                .collect();
            for kx in 0..=m {
                let ky = m - kx;
                let mut cells = vec![0u32; n];
                for &(x, y) in &pts {
                    let cx = (x * (1u32 << kx) as f32) as usize;
                    let cy = (y * (1u32 << ky) as f32) as usize;
                    cells[(cx << ky) | cy] += 1;
                }
                assert!(
                    cells.iter().all(|&c| c == 1),
                    "seed {seed:?}, {kx}×{ky} boxes"
                );
            }
        }
    }

    /// Every Sobol dimension is a (0, 1)-sequence: its first 2^k points fill every interval of
    /// width 2^-k once. (That holds for any odd initial numbers, so it checks the recurrence,
    /// not the rows: those were compared with new-joe-kuo-6.21201 itself.) And dimensions 2
    /// and 3, as Joe and Kuo chose them, are a (0, 4, 2)-net from 16 points on.
    #[test]
    fn every_sobol_dimension_is_stratified() {
        let n = 1usize << 10;
        for d in 0..SOBOL_DIMENSIONS {
            let mut cells = vec![0u32; n];
            for i in 0..n as u32 {
                cells[(sobol(i, d, 5) * n as f32) as usize] += 1;
            }
            assert!(cells.iter().all(|&c| c == 1), "dimension {d}");
        }
        for kx in 0..=4u32 {
            let ky = 4 - kx;
            let mut cells = [0u32; 16];
            for i in 0..16u32 {
                let (x, y) = (sobol(i, 2, 5), sobol(i, 3, 5));
                cells[(((x * (1 << kx) as f32) as usize) << ky)
                    | (y * (1 << ky) as f32) as usize] += 1;
            }
            assert!(
                cells.iter().all(|&c| c == 1),
                "dimensions 2 and 3, {kx}×{ky} boxes"
            );
        }
    }

    /// The fast radical inverse (stopping at the index's last digit, then the precomputed tail)
    /// is the plain digit-by-digit sum over every kept position.
    #[test]
    fn halton_matches_the_digit_by_digit_sum() {
        for d in [0usize, 1, 7, 31] {
            let base = PRIMES[d];
            for i in [0u64, 1, 5, 1234, 99_999, (1 << 32) + 3] {
                let (mut x, mut f, mut j) = (0.0f64, 1.0 / base as f64, i);
                for position in 0..halton_digits(base) {
                    let perm = digit_permutation(base, 11, d as u64, position as u64);
                    x += perm[(j % base as u64) as usize] as f64 * f;
                    j /= base as u64;
                    f /= base as f64;
                }
                let fast = halton(i, d, 11) as f64;
                assert!((fast - x).abs() < 1e-7, "{d} {i}: {fast} vs {x}");
            }
        }
    }

    /// The tables give exactly the definition's numbers, in every dimension.
    #[test]
    fn halton_tables_match_the_definition() {
        let t = HaltonTables::new(42);
        for d in 0..HALTON_DIMENSIONS {
            for i in [0u64, 1, 2, 17, 1000, 123_456, 1 << 33] {
                assert_eq!(t.value(i, d), halton(i, d, 42), "point {i}, dimension {d}");
            }
        }
    }

    /// Every Halton coordinate stays in [0, 1), and a base-b coordinate's first b^k points
    /// fill every interval of width b^-k once, with the digit permutations too.
    #[test]
    fn halton_strata_are_filled_once() {
        for (d, k) in [(0usize, 8u32), (1, 5), (2, 3), (31, 2)] {
            let b = PRIMES[d] as usize;
            let n = b.pow(k);
            let mut cells = vec![0u32; n];
            for i in 0..n as u64 {
                let x = halton(i, d, 9);
                assert!((0.0..1.0).contains(&x));
                cells[((x as f64 * n as f64) as usize).min(n - 1)] += 1;
            }
            assert!(cells.iter().all(|&c| c == 1), "dimension {d}");
        }
    }

    /// In 2D, Sobol and Halton point sets have a lower star
    /// discrepancy than independent random points of the same count — computed, not assumed.
    #[test]
    fn low_discrepancy_sets_have_lower_star_discrepancy_than_random_ones() {
        let n = 256;
        let mean = |f: &dyn Fn(u64) -> Vec<(f32, f32)>| {
            (0..4u64).map(|s| star_discrepancy(&f(s))).sum::<f64>() / 4.0
        };
        let random = mean(&|s| {
            let mut rng = Rng::stream(s, 99, 0);
            (0..n).map(|_| (rng.next_f32(), rng.next_f32())).collect()
        });
        let sobol2 = mean(&|s| {
            (0..n as u32)
                .map(|i| (sobol(i, 0, s), sobol(i, 1, s)))
                .collect()
        });
        let halton2 = mean(&|s| {
            (0..n as u64)
                .map(|i| (halton(i, 0, s), halton(i, 1, s)))
                .collect()
        });
        eprintln!(
            "star discrepancy, {n} points, mean of 4 seeds: independent {random:.4}, Halton {halton2:.4}, Sobol {sobol2:.4}"
        );
        // Independent points: about 1/√n; low-discrepancy sets: about log n / n.
        assert!(sobol2 < random / 3.0, "Sobol {sobol2} vs random {random}");
        assert!(
            halton2 < random / 3.0,
            "Halton {halton2} vs random {random}"
        );
        // A known value pins the measure itself: one point at the centre has D* = 3/4.
        assert!((star_discrepancy(&[(0.5, 0.5)]) - 0.75).abs() < 1e-12);
    }
}
