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

/// Joe–Kuo direction-number parameters (new-joe-kuo-6.21201) for Sobol dimensions 2 onward
/// (dimension 1 is the van der Corput sequence): (degree s, coefficients a, initial m values).
const JOE_KUO: [(u32, u32, [u32; 5]); 8] = [
    (1, 0, [1, 0, 0, 0, 0]),
    (2, 1, [1, 3, 0, 0, 0]),
    (3, 1, [1, 3, 1, 0, 0]),
    (3, 2, [1, 1, 1, 0, 0]),
    (4, 1, [1, 1, 3, 3, 0]),
    (4, 4, [1, 3, 5, 13, 0]),
    (5, 2, [1, 1, 5, 5, 17]),
    (5, 4, [1, 1, 5, 5, 5]),
];

/// Sobol dimensions available.
pub const SOBOL_DIMENSIONS: usize = JOE_KUO.len() + 1;

/// The 32 direction numbers of Sobol dimension `d` (0-based), as 32-bit fractions.
fn sobol_directions(d: usize) -> [u32; 32] {
    let mut v = [0u32; 32];
    if d == 0 {
        for (i, x) in v.iter_mut().enumerate() {
            *x = 1 << (31 - i);
        }
        return v;
    }
    let (s, a, m) = JOE_KUO[d - 1];
    let s = s as usize;
    for i in 0..s.min(32) {
        v[i] = m[i] << (31 - i);
    }
    for i in s..32 {
        let mut x = v[i - s] ^ (v[i - s] >> s);
        for k in 1..s {
            if (a >> (s - 1 - k)) & 1 == 1 {
                x ^= v[i - k];
            }
        }
        v[i] = x;
    }
    v
}

/// Coordinate `d` of Sobol point `index`, before scrambling, as a 32-bit fraction.
pub fn sobol_bits(index: u32, d: usize) -> u32 {
    let v = sobol_directions(d % SOBOL_DIMENSIONS);
    let mut x = 0u32;
    let mut i = index;
    let mut k = 0;
    while i != 0 {
        if i & 1 == 1 {
            x ^= v[k];
        }
        i >>= 1;
        k += 1;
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

/// Owen's nested uniform scrambling of a 32-bit fraction (hash-based, Burley 2020).
pub fn owen_scramble(x: u32, seed: u32) -> u32 {
    laine_karras(x.reverse_bits(), seed).reverse_bits()
}

/// A 32-bit fraction as an `f32` in [0, 1).
#[inline]
fn to_unit(x: u32) -> f32 {
    // 24 bits: the most an f32 below 1 holds exactly.
    (x >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

/// Coordinate `d` of the Owen-scrambled Sobol point `index` for `seed`.
pub fn sobol(index: u32, d: usize, seed: u64) -> f32 {
    let s = (super::rng::hash(seed, d as u64) & 0xffff_ffff) as u32;
    to_unit(owen_scramble(sobol_bits(index, d), s))
}

/// The first primes, the bases of the Halton dimensions.
const PRIMES: [u32; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];

/// Halton dimensions available.
pub const HALTON_DIMENSIONS: usize = PRIMES.len();

/// Coordinate `d` of the digit-scrambled Halton point `index` for `seed`: the radical inverse in
/// base `PRIMES[d]`, each digit mapped by a permutation of the digits drawn from `seed` and the
/// digit's position (so the point set stays a Halton set, only reordered within each digit).
pub fn halton(index: u64, d: usize, seed: u64) -> f32 {
    let base = PRIMES[d % HALTON_DIMENSIONS] as u64;
    let inv = 1.0 / base as f64;
    let mut i = index;
    let mut f = inv;
    let mut x = 0.0f64;
    let mut position = 0u64;
    // Digits beyond f64's precision change nothing; stop there (also for index 0's zeros).
    while f > 1e-16 {
        let digit = i % base;
        x += permuted_digit(digit, base, seed, d as u64, position) as f64 * f;
        i /= base;
        f *= inv;
        position += 1;
        if i == 0 && position >= 24 {
            break;
        }
    }
    (x as f32).min(1.0 - f32::EPSILON / 2.0)
}

/// Digit `digit` of base `base` through the permutation for (seed, dimension, position): a
/// Fisher–Yates shuffle driven by a hash, so every (seed, dimension, position) has its own.
fn permuted_digit(digit: u64, base: u64, seed: u64, d: u64, position: u64) -> u64 {
    let mut perm = [0u8; 64];
    for (k, p) in perm.iter_mut().enumerate().take(base as usize) {
        *p = k as u8;
    }
    let mut h = super::rng::hash(seed ^ (d << 32), position);
    for k in (1..base as usize).rev() {
        h = super::rng::hash(h, k as u64);
        let j = (h % (k as u64 + 1)) as usize;
        perm.swap(k, j);
    }
    perm[digit as usize] as u64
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

    /// Every Halton coordinate stays in [0, 1), and a base-b coordinate's first b^k points
    /// fill every interval of width b^-k once, with the digit permutations too.
    #[test]
    fn halton_strata_are_filled_once() {
        for (d, k) in [(0usize, 8u32), (1, 5), (2, 3)] {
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

    /// The acceptance 2: in 2D, Sobol and Halton point sets have a lower star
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
