//! The sum of weighted photon powers `Σ w_p Φ_p`, exact and so independent of the order the
//! photons are added in.
//!
//! A float sum depends on its order: the same k photons summed in the order one search found
//! them and in the order another did differ in the last bits. An estimate whose value depends on
//! how its photons were found cannot be served from a reused candidate list ([`super::reuse`]), a
//! faster traversal or a SIMD scan without changing the image. Here every term is an integer:
//! the power's RGBE mantissa (8 bits) times the filter weight in 24-bit fixed point, shifted by
//! the photon's exponent relative to the map's largest; integer addition is exact and
//! associative, and the exact total is rounded to a float. The weight's fixed point changes a
//! term by at most 2⁻²⁴ of the largest weight (RGBE itself rounds to 2⁻⁹), and powers more than
//! 2⁶⁴ below the map's largest lose their low bits: both depend only on the photon, never on the
//! order.

use crate::math::Rgb;
use crate::photon::Photon;

/// Bits of the filter weight's fixed-point fraction.
const WEIGHT_BITS: u32 = 24;

/// Binary orders below the map's largest exponent that are kept exactly. A term is below
/// 2⁸ · 2²⁵ (mantissa times a weight of at most 2), shifted by at most this many bits: below
/// 2⁹⁷, so 2¹⁶ terms (more than the largest k the settings allow, four times over) fit in 128.
const WINDOW: i32 = 64;

/// A running exact sum of weighted photon powers (see the module text).
#[derive(Clone, Copy, Debug)]
pub struct PowerSum {
    acc: [u128; 3],
    /// The RGBE exponent byte of the map's largest power: the window's top.
    top: i32,
}

impl PowerSum {
    /// An empty sum for photons whose RGBE exponent byte is at most `max_exponent` (the map's
    /// [`crate::kdtree::KdTree::max_exponent`] over its parts).
    pub fn new(max_exponent: u8) -> Self {
        Self {
            acc: [0; 3],
            top: max_exponent as i32,
        }
    }

    // ANCHOR: power_sum_add
    /// Adds `w · Φ` for photon `ph` (`w` is clamped to [0, 2], a NaN weight counts as 0).
    #[inline]
    pub fn add(&mut self, ph: &Photon, w: f32) {
        self.add_rgbe(ph.power_rgbe(), w);
    }

    /// [`PowerSum::add`] for a power given by its RGBE bytes ([`Photon::power_rgbe`]).
    #[inline]
    pub fn add_rgbe(&mut self, rgbe: [u8; 4], w: f32) {
        let [r, g, b, e] = rgbe;
        // `as` saturates and maps NaN to 0; w · 2²⁴ is exact in f32, the cast truncates.
        let wq = (w.clamp(0.0, 2.0) * (1u32 << WEIGHT_BITS) as f32) as u64;
        // At most WINDOW for every photon of the map (its exponent is at most the top); the
        // clamp only keeps a photon of another map from shifting past 128 bits.
        let shift = (e as i32 - (self.top - WINDOW)).min(WINDOW);
        let term = |m: u8| -> u128 {
            let t = m as u64 * wq;
            if shift >= 0 {
                (t as u128) << shift
            } else {
                // Far below the map's brightest photon: the bits below the window go.
                (t >> (-shift).min(63)) as u128
            }
        };
        self.acc[0] += term(r);
        self.acc[1] += term(g);
        self.acc[2] += term(b);
    }
    // ANCHOR_END: power_sum_add

    /// Adds another sum over the same map (exact, like every addition here).
    #[inline]
    pub fn add_sum(&mut self, other: &PowerSum) {
        for (a, b) in self.acc.iter_mut().zip(other.acc) {
            *a += b;
        }
    }

    /// The sum as `f32` per channel: the integer rounded to f64, then to f32 (two roundings,
    /// both of the exact total, so still independent of the order).
    pub fn value(&self) -> Rgb {
        // RGBE decodes to m · 2^(e − 136); the window's bottom is top − WINDOW, the weight's
        // fixed point 2^−WEIGHT_BITS. 2^(that) built from its bits: the exponent lies within
        // f64's normal range for every exponent byte.
        let exp = self.top - WINDOW - 136 - WEIGHT_BITS as i32;
        let scale = f64::from_bits(((exp + 1023) as u64) << 52);
        let ch = |a: u128| (a as f64 * scale) as f32;
        Rgb::new(ch(self.acc[0]), ch(self.acc[1]), ch(self.acc[2]))
    }
}

/// Binary orders below the map's largest exponent that [`UnitSum`] keeps: a term is then below
/// 2⁸ · 2⁴⁰ = 2⁴⁸, and [`UNIT_TERMS`] of them fit in 64 bits.
const UNIT_WINDOW: i32 = 40;
/// The most terms a [`UnitSum`] adds exactly.
const UNIT_TERMS: u32 = 1 << 16;

/// The sum of unit-weight photon powers (the plain estimate's, no filter) in 64-bit integers:
/// the same exact total as [`PowerSum`] with weight 1, at a third of its instructions (one
/// 64-bit shift and add per channel instead of a multiply and a 128-bit shift). It holds that
/// total only while every photon lies within 2⁴⁰ of the map's largest power and at most 2¹⁶
/// were added; [`UnitSum::exact`] says `None` otherwise, and the caller sums again with a
/// [`PowerSum`] (photons that dim are rare: a map's powers span a few binary orders).
#[derive(Clone, Copy, Debug)]
pub struct UnitSum {
    acc: [u64; 3],
    /// The exponent byte of the window's bottom (the map's largest minus [`UNIT_WINDOW`]).
    base: i32,
    top: i32,
    /// Terms added.
    terms: u32,
    /// True once a photon fell outside the window (the total is then not the exact one).
    outside: bool,
}

impl UnitSum {
    /// An empty sum for photons whose RGBE exponent byte is at most `max_exponent`.
    #[inline]
    pub fn new(max_exponent: u8) -> Self {
        Self {
            acc: [0; 3],
            base: max_exponent as i32 - UNIT_WINDOW,
            top: max_exponent as i32,
            terms: 0,
            outside: false,
        }
    }

    /// Adds `Φ` for photon `ph`, as [`PowerSum::add`] with weight 1 does.
    #[inline]
    pub fn add(&mut self, ph: &Photon) {
        self.add_rgbe(ph.power_rgbe());
    }

    /// [`UnitSum::add`] for a power given by its RGBE bytes.
    #[inline]
    pub fn add_rgbe(&mut self, rgbe: [u8; 4]) {
        let [r, g, b, e] = rgbe;
        let shift = e as i32 - self.base;
        self.outside |= !(0..=UNIT_WINDOW).contains(&shift);
        let s = (shift as u32) & 63;
        self.acc[0] += (r as u64) << s;
        self.acc[1] += (g as u64) << s;
        self.acc[2] += (b as u64) << s;
        self.terms += 1;
    }

    /// The same sum as a [`PowerSum`] (bit for bit the one `PowerSum::add(ph, 1.0)` over the
    /// same photons makes), or `None` where this sum could not hold it exactly.
    #[inline]
    pub fn exact(&self) -> Option<PowerSum> {
        if self.outside || self.terms > UNIT_TERMS {
            return None;
        }
        // A PowerSum term is m · 2²⁴ · 2^(e − (top − 64)), this one m · 2^(e − (top − 40)).
        let up = (WEIGHT_BITS as i32 + WINDOW - UNIT_WINDOW) as u32;
        Some(PowerSum {
            acc: self.acc.map(|a| (a as u128) << up),
            top: self.top,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rng;
    use crate::photon::PathKind;
    use glam::Vec3;

    fn photon(power: Rgb) -> Photon {
        Photon::new(Vec3::ZERO, power, Vec3::Z, Vec3::Z, PathKind::Indirect, 1)
    }

    /// `n` photons of random colour, their powers spread over `orders` binary orders around 1.
    fn random_photons(rng: &mut Rng, n: usize, orders: i32) -> Vec<Photon> {
        (0..n)
            .map(|_| {
                let s = 2f32.powi((rng.next_f32() * orders as f32) as i32 - orders / 2);
                photon(Rgb::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * s)
            })
            .collect()
    }

    /// The sum does not depend on the order of its terms, and is the f64 sum of the decoded
    /// powers within float rounding; a reversed f32 sum of the same terms differs in the last
    /// bits (which is why the estimate does not use one).
    #[test]
    fn order_does_not_change_the_sum_and_it_is_the_exact_one() {
        let mut rng = Rng::stream(1, 2, 3);
        let photons = random_photons(&mut rng, 500, 20);
        let weights: Vec<f32> = (0..500).map(|_| rng.next_f32()).collect();
        let top = photons.iter().map(|p| p.power_rgbe()[3]).max().unwrap();
        let (mut fwd, mut back) = (PowerSum::new(top), PowerSum::new(top));
        let (mut f32_fwd, mut f32_back) = (Rgb::ZERO, Rgb::ZERO);
        let mut exact = [0f64; 3];
        for (p, w) in photons.iter().zip(&weights) {
            fwd.add(p, *w);
            f32_fwd += p.power() * *w;
            let wq = (*w * (1u32 << WEIGHT_BITS) as f32) as u64 as f64 / (1u64 << 24) as f64;
            for (c, e) in exact.iter_mut().enumerate() {
                *e += p.power()[c] as f64 * wq;
            }
        }
        for (p, w) in photons.iter().zip(&weights).rev() {
            back.add(p, *w);
            f32_back += p.power() * *w;
        }
        assert_eq!(fwd.value(), back.value());
        for (c, want) in exact.iter().enumerate() {
            let got = fwd.value()[c] as f64;
            assert!((got - want).abs() <= want * 1e-7, "{got} vs {want}");
        }
        assert_ne!(f32_fwd, f32_back, "the float sums were expected to differ");
    }

    /// The 64-bit unit sum is the 128-bit one with weight 1, bit for bit, and says so only
    /// while every photon lies in its window.
    #[test]
    fn unit_sum_is_the_power_sum_of_weight_one() {
        let mut rng = Rng::stream(4, 5, 6);
        let photons = random_photons(&mut rng, 2000, 30);
        let top = photons.iter().map(|p| p.power_rgbe()[3]).max().unwrap();
        let (mut unit, mut full) = (UnitSum::new(top), PowerSum::new(top));
        for p in &photons {
            unit.add(p);
            full.add(p, 1.0);
        }
        let got = unit
            .exact()
            .expect("all photons within 2^40 of the largest");
        assert_eq!(got.acc, full.acc);
        assert_eq!(got.value(), full.value());
        // One photon far dimmer than the brightest: the unit sum cannot hold it.
        let dim = photon(Rgb::splat(2f32.powi(-60)));
        unit.add(&dim);
        assert!(unit.exact().is_none());
    }

    /// Weight 1 sums powers exactly; zero, negative and NaN weights add nothing.
    #[test]
    fn unit_weights_are_plain_sums_and_bad_weights_add_nothing() {
        let p = photon(Rgb::new(0.5, 0.25, 1.0));
        let mut s = PowerSum::new(p.power_rgbe()[3]);
        for _ in 0..3 {
            s.add(&p, 1.0);
        }
        s.add(&p, 0.0);
        s.add(&p, -1.0);
        s.add(&p, f32::NAN);
        assert_eq!(s.value(), p.power() * 3.0);
        assert_eq!(PowerSum::new(200).value(), Rgb::ZERO);
    }
}
