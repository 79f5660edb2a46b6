//! The compact photon record: 24 bytes with the normal, as in Jensen's book plus the seed's
//! stored normal.
//!
//! | field | bytes | encoding |
//! |---|---|---|
//! | position | 12 | three `f32`: the kd-tree compares them exactly, so no quantisation |
//! | power | 4 | RGBE, Ward's shared exponent, rounded to nearest (1/256 relative) |
//! | incoming direction | 4 | octahedral, 16 bits per coordinate (≈ 0.005°), Phong needs it exact-ish |
//! | surface normal | 2 | octahedral, 8 bits per coordinate (≈ 1°), enough for a cosine threshold |
//! | flags | 1 | kd split axis (2 bits: x, y, z, leaf), path kind (2 bits) |
//! | bounce | 1 | diffuse/specular bounces before storing, for the debugger |
//!
//! The kd-tree is an implicit (pointer-free) array of these records, so the tree adds no bytes:
//! 24 bytes per photon all-in.

use crate::math::Rgb;
use glam::{Vec2, Vec3};

/// How the light reached a stored photon, which decides which estimate may use it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PathKind {
    /// First hit after leaving the light (L D): the eye pass computes this with shadow rays.
    Direct,
    /// Only mirror/glass bounces before this diffuse hit (L S+ D): the caustic map's photons.
    Caustic,
    /// At least one diffuse or glossy bounce before (L (S|D)* D D): indirect illumination.
    Indirect,
}

/// One stored photon: its position and the rest of the record, 24 bytes in all.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Photon {
    /// Where it landed.
    pub position: [f32; 3],
    /// Everything else: power, directions, flags.
    pub data: PhotonData,
}

/// The record of a photon without its position: 12 bytes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct PhotonData {
    power: [u8; 4],
    dir: [u16; 2],
    normal: [u8; 2],
    flags: u8,
    bounce: u8,
}

const _: () = assert!(std::mem::size_of::<Photon>() == 24);

impl PhotonData {
    /// The kd-tree split axis (0, 1, 2) or [`LEAF_AXIS`].
    #[inline]
    pub fn axis(&self) -> usize {
        (self.flags & 3) as usize
    }
}
const _: () = assert!(std::mem::size_of::<PhotonData>() == 12);

/// The kd split axis value of a leaf (no children).
pub const LEAF_AXIS: usize = 3;

impl Photon {
    /// A record for a photon at `position` with `power`, arriving from direction `incoming`
    /// (unit, pointing away from the surface toward where it came from), on a surface with
    /// normal `normal` (turned to the side it arrived on).
    pub fn new(
        position: Vec3,
        power: Rgb,
        incoming: Vec3,
        normal: Vec3,
        kind: PathKind,
        bounce: u32,
    ) -> Self {
        let k = match kind {
            PathKind::Direct => 0,
            PathKind::Caustic => 1,
            PathKind::Indirect => 2,
        };
        Self {
            position: position.to_array(),
            data: PhotonData {
                power: encode_rgbe(power),
                dir: encode_oct16(incoming),
                normal: encode_oct8(normal),
                flags: (LEAF_AXIS as u8) | (k << 2),
                bounce: bounce.min(255) as u8,
            },
        }
    }

    /// Position as a vector.
    #[inline]
    pub fn pos(&self) -> Vec3 {
        Vec3::from_array(self.position)
    }

    /// Decoded power (before the map's `1 / emitted` scale).
    #[inline]
    pub fn power(&self) -> Rgb {
        decode_rgbe(self.data.power)
    }

    /// The power's RGBE bytes: three mantissas and the shared exponent (`e` decodes to
    /// 2^(e − 136)), what [`crate::estimate::sum::PowerSum`] adds exactly.
    #[inline]
    pub fn power_rgbe(&self) -> [u8; 4] {
        self.data.power
    }

    /// Unit direction toward where the photon came from.
    pub fn incoming(&self) -> Vec3 {
        decode_oct(Vec2::new(self.data.dir[0] as f32, self.data.dir[1] as f32) / 65535.0)
    }

    /// Unit surface normal on the side the photon arrived from.
    pub fn normal(&self) -> Vec3 {
        decode_oct(Vec2::new(self.data.normal[0] as f32, self.data.normal[1] as f32) / 255.0)
    }

    /// The sign of `incoming · n` without normalising the decoded direction: which side of a
    /// surface with normal `n` the photon came from (all a diffuse BRDF needs to know).
    #[inline]
    pub fn arrives_from_front(&self, n: Vec3) -> bool {
        oct_unnormalized(Vec2::new(self.data.dir[0] as f32, self.data.dir[1] as f32) / 65535.0)
            .dot(n)
            > 0.0
    }

    /// The kd-tree split axis (0, 1, 2) or [`LEAF_AXIS`].
    #[inline]
    pub fn axis(&self) -> usize {
        self.data.axis()
    }

    /// The stored normal's 2-byte octahedral code.
    #[inline]
    pub fn normal_code(&self) -> [u8; 2] {
        self.data.normal
    }

    /// True if the stored normal has a cosine of at least `min_cos` with the unit vector `n`.
    ///
    /// The corner fix's test, run for every photon inside a gather sphere: it skips the
    /// normalisation of the decoded octahedral vector by comparing squares.
    #[inline]
    pub fn normal_agrees(&self, n: Vec3, min_cos: f32) -> bool {
        let v = oct_unnormalized(
            Vec2::new(self.data.normal[0] as f32, self.data.normal[1] as f32) / 255.0,
        );
        let d = v.dot(n);
        let c2 = min_cos * min_cos * v.length_squared();
        if min_cos >= 0.0 {
            d >= 0.0 && d * d >= c2
        } else {
            d >= 0.0 || d * d <= c2
        }
    }

    /// Bounces before it was stored (0 for direct photons).
    pub fn bounce(&self) -> u32 {
        self.data.bounce as u32
    }

    /// How the light got here.
    pub fn kind(&self) -> PathKind {
        match (self.data.flags >> 2) & 3 {
            0 => PathKind::Direct,
            1 => PathKind::Caustic,
            _ => PathKind::Indirect,
        }
    }

    /// The same photon carrying `factor` times its power (a Markov chain's state held for
    /// several steps is stored once, with its power times their count).
    pub fn scaled(&self, factor: f32) -> Self {
        let mut p = *self;
        p.data.power = encode_rgbe(self.power() * factor);
        p
    }

    /// Sets the kd-tree split axis.
    pub fn set_axis(&mut self, axis: usize) {
        self.data.flags = (self.data.flags & !3) | (axis as u8 & 3);
    }
}

fn encode_rgbe(c: Rgb) -> [u8; 4] {
    let c = c.max(Rgb::ZERO);
    let m = c.max_element();
    if m.is_nan() || m <= 1e-32 || !m.is_finite() {
        return [0; 4];
    }
    // m = f · 2^e with f in [0.5, 1); each channel becomes round(c · 256 / 2^e).
    let mut e = m.log2().floor() as i32 + 1;
    let enc = |e: i32| (c * (256.0 / 2f32.powi(e))).round();
    let mut q = enc(e);
    if q.max_element() > 255.0 {
        e += 1;
        q = enc(e);
    }
    [
        q.x as u8,
        q.y as u8,
        q.z as u8,
        (e + 128).clamp(0, 255) as u8,
    ]
}

#[inline]
fn decode_rgbe(v: [u8; 4]) -> Rgb {
    if v == [0; 4] {
        return Rgb::ZERO;
    }
    // 2^(e − 128 − 8) built from the bits of two halves, each a normal float for every byte e:
    // decoding runs for every photon of every estimate. A branch to `powi` for the rare
    // exponents outside one float's range was turned by the compiler into a select that called
    // `powi` for every photon (callgrind: 4.9 % of a render's instructions).
    let n = v[3] as i32 - 136;
    let half = |e: i32| f32::from_bits(((e + 127) as u32) << 23);
    let s = half(n >> 1) * half(n - (n >> 1));
    Rgb::new(v[0] as f32, v[1] as f32, v[2] as f32) * s
}

fn oct(v: Vec3) -> Vec2 {
    let v = v / (v.x.abs() + v.y.abs() + v.z.abs()).max(1e-30);
    let p = Vec2::new(v.x, v.y);
    let p = if v.z < 0.0 {
        (Vec2::ONE - Vec2::new(p.y.abs(), p.x.abs())) * Vec2::new(sign(p.x), sign(p.y))
    } else {
        p
    };
    p * 0.5 + Vec2::splat(0.5)
}

fn sign(x: f32) -> f32 {
    if x >= 0.0 { 1.0 } else { -1.0 }
}

fn encode_oct16(v: Vec3) -> [u16; 2] {
    let p = (oct(v) * 65535.0).round();
    [p.x as u16, p.y as u16]
}

/// The 2-byte octahedral code a photon would store for normal `v`.
pub fn encode_normal_code(v: Vec3) -> [u8; 2] {
    encode_oct8(v)
}

fn encode_oct8(v: Vec3) -> [u8; 2] {
    let p = (oct(v) * 255.0).round();
    [p.x as u8, p.y as u8]
}

/// The octahedral map's inverse before normalisation: the right direction, not unit length.
#[inline]
fn oct_unnormalized(e: Vec2) -> Vec3 {
    let p = e * 2.0 - Vec2::ONE;
    let z = 1.0 - p.x.abs() - p.y.abs();
    let (x, y) = if z < 0.0 {
        ((1.0 - p.y.abs()) * sign(p.x), (1.0 - p.x.abs()) * sign(p.y))
    } else {
        (p.x, p.y)
    };
    Vec3::new(x, y, z)
}

fn decode_oct(e: Vec2) -> Vec3 {
    oct_unnormalized(e).normalize_or(Vec3::Z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Rng, sample_uniform_sphere};

    #[test]
    fn round_trips() {
        let mut rng = Rng::stream(2, 2, 2);
        for _ in 0..10_000 {
            let d = sample_uniform_sphere(rng.next_2d());
            let n = sample_uniform_sphere(rng.next_2d());
            let c = Rgb::new(rng.next_f32(), rng.next_f32(), rng.next_f32())
                * 10f32.powi((rng.next_f32() * 8.0) as i32 - 4);
            let p = Photon::new(Vec3::ONE, c, d, n, PathKind::Caustic, 3);
            assert!(p.incoming().dot(d) > 0.999_999, "{d} {}", p.incoming());
            assert!(p.normal().dot(n) > 0.999, "{n} {}", p.normal());
            let back = p.power();
            let m = c.max_element();
            assert!((back - c).abs().max_element() <= m / 255.0, "{c} {back}");
            assert_eq!(p.kind(), PathKind::Caustic);
            for c in [-0.5f32, 0.0, 0.5, 0.9] {
                let m = sample_uniform_sphere(rng.next_2d());
                let exact = p.normal().dot(m) >= c;
                if (p.normal().dot(m) - c).abs() > 1e-4 {
                    assert_eq!(p.normal_agrees(m, c), exact);
                }
            }
            assert_eq!(p.axis(), LEAF_AXIS);
        }
    }

    #[test]
    fn every_exponent_byte_decodes_to_its_power_of_two() {
        for e in 0..=255u8 {
            let exact = 2f64.powi(e as i32 - 136) * 128.0;
            let got = decode_rgbe([128, 0, 0, e]).x as f64;
            assert_eq!(got, exact, "exponent byte {e}");
        }
    }

    #[test]
    fn rgbe_rounding_is_unbiased_on_average() {
        let mut rng = Rng::stream(5, 5, 5);
        let (mut sum, mut sum_back) = (0.0f64, 0.0f64);
        for _ in 0..100_000 {
            let c = Rgb::new(1.0, 0.03 + 0.05 * rng.next_f32(), 0.5);
            sum += c.y as f64;
            sum_back += decode_rgbe(encode_rgbe(c)).y as f64;
        }
        assert!((sum_back / sum - 1.0).abs() < 1e-3);
    }
}
