//! Samplers: where every random number of both passes comes from, and which dimension of a
//! point set each decision reads.
//!
//! A photon path or a pixel sample is a point in a many-dimensional unit cube: its first two
//! coordinates place the photon on a light, two more choose its direction, and so on. The **independent**
//! sampler draws every coordinate from the path's or pixel's own PCG stream, in the order the
//! decisions are made (the renderer's first and default sampler).
//! **Halton** (digit-scrambled) and **Sobol** (Owen-scrambled) take coordinate `d` of point `i`
//! from a low-discrepancy sequence ([`crate::math::sequence`]) instead, so the points of a map or
//! of a pixel cover the cube more evenly — as long as each decision always reads the same
//! dimension. That is why the dimensions are assigned here, deliberately, and not by counting
//! calls.
//!
//! **Photon paths** — point `i` is path number `i` of the map: the whole map is one sequence,
//! so its photons, not only each path's decisions, are spread evenly.
//!
//! | dimensions | decision |
//! |---|---|
//! | 0–1 | the point on the light ([`dims::LIGHT_POINT`]): the first number also picks the light (by power) and a mesh light's triangle (by area), stretched back over [0, 1) after each pick; a point or spot light's direction |
//! | 2–3 | an area light's direction ([`dims::LIGHT_DIRECTION`]) |
//! | 4 | which specular object a caustic photon aims at ([`dims::AIM_TARGET`]) |
//! | 5 + 5s | segment `s`: Russian roulette on the albedo (and the Phong lobe) |
//! | 5 + 5s + 1–2 | segment `s`: the scattered direction (glass: the first number chooses reflection or refraction) |
//! | 5 + 5s + 3–4 | segment `s`: free flight in a medium (colour channel, distance) |
//!
//! A segment is one stretch of flight and what ends it (a bounce, or crossing a medium's
//! boundary): segment `s` never reuses a number of an earlier one.
//!
//! **Pixel samples** — point `j` is sample `j` of the pixel; each pixel has its own
//! randomisation of the sequence (a Cranley–Patterson shift of Halton, its own Owen scrambling
//! of Sobol), so neighbouring pixels are uncorrelated while each pixel's samples are even.
//! A pixel's decisions are coordinates of one point, not separate 2D sets (the "padding" of
//! pbrt-v4's PaddedSobolSampler): Sobol's dimensions 2 and 3 alone are a net only from 16
//! points on, but together with the pixel position the 4D points are spread well, and on the
//! Cornell box's direct light padding measured noisier (relative variance 0.0103 against
//! 0.0068 at 4 spp, 0.00087 against 0.00069 at 16).
//!
//! | dimensions | decision |
//! |---|---|
//! | 0–1 | the position in the pixel ([`dims::PIXEL`]) |
//! | E + 2l + 0–1 | at eye depth `e` (block E = 2 + e·(6 + 2L), L lights): the point on light `l` for its shadow ray |
//! | E + 2L + 0–1 | final gathering's directions: an array of `m` per sample |
//! | E + 2L + 2–3 | the Phong lobe's direction |
//! | E + 2L + 4–5 | the mirror or glass sample |
//!
//! The decisions that matter most come first, where the sequences are best: Halton's low
//! prime bases and Sobol's first dimensions are its most even ones.
//!
//! Both branches of a glass hit read the same dimensions (they are different paths, each
//! unbiased). Final gathering's `m` directions are one 2D array: over a pixel's samples they
//! form one low-discrepancy set of `spp · m` directions.
//!
//! The sequences have [`DIMENSIONS`] dimensions; deeper decisions (long paths, many lights),
//! ray marching's jitter and light samples, and the bounces of a final-gather ray through glass
//! read the path's independent stream, as every number of the independent sampler does. All of
//! it is a function of (seed, path or pixel, sample, dimension): the image is the same for any
//! number of threads.

use crate::math::sequence::{
    HALTON_DIMENSIONS, HaltonTables, SOBOL_DIMENSIONS, sobol_scrambled, sobol_seed,
};
use crate::math::{Rng, hash};
use glam::Vec2;

/// Where a render's random numbers come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SamplerKind {
    /// Independent uniform numbers from one PCG stream per photon path and per pixel.
    #[default]
    Independent,
    /// The Halton sequence with random digit permutations.
    Halton,
    /// The Sobol sequence (Joe–Kuo directions) with Owen scrambling.
    Sobol,
}

impl SamplerKind {
    /// Every kind, in the order menus list them.
    pub const ALL: [SamplerKind; 3] = [Self::Independent, Self::Halton, Self::Sobol];

    /// The name scene files and the command line use.
    pub fn name(self) -> &'static str {
        match self {
            Self::Independent => "independent",
            Self::Halton => "halton",
            Self::Sobol => "sobol",
        }
    }

    /// The kind a name stands for: the three names, and Mitsuba 3's samplers as what they are
    /// closest to (`stratified`, `multijitter` and `orthogonal` jitter pixel positions from
    /// independent numbers; `ldsampler` is a scrambled (0, 2)-sequence: Sobol).
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "independent" | "stratified" | "multijitter" | "orthogonal" => Self::Independent,
            "halton" => Self::Halton,
            "sobol" | "ldsampler" => Self::Sobol,
            _ => return None,
        })
    }

    /// The names [`SamplerKind::parse`] accepts, for messages.
    pub const NAMES: &'static str =
        "independent, halton, sobol (and Mitsuba's stratified, multijitter, orthogonal, ldsampler)";
}

/// Dimensions of a point the sequences provide; deeper ones come from the independent stream.
pub const DIMENSIONS: u32 = if HALTON_DIMENSIONS < SOBOL_DIMENSIONS {
    HALTON_DIMENSIONS as u32
} else {
    SOBOL_DIMENSIONS as u32
};

// ANCHOR: dims
/// The dimension assignment (see the module's tables).
pub mod dims {
    /// Photon path: the point on the light (2D).
    pub const LIGHT_POINT: u32 = 0;
    /// Photon path: the emitted direction (2D).
    pub const LIGHT_DIRECTION: u32 = 2;
    /// Photon path: the specular object a caustic photon aims at.
    pub const AIM_TARGET: u32 = 4;
    /// Photon path: the first dimension of segment 0.
    const SEGMENTS: u32 = 5;
    /// Photon path: dimensions per segment.
    const PER_SEGMENT: u32 = 5;
    /// Within a segment: Russian roulette on the albedo (and the Phong lobe).
    pub const CHOICE: u32 = 0;
    /// Within a segment: the scattered direction (2D).
    pub const DIRECTION: u32 = 1;
    /// Within a segment: the free flight's colour channel and distance (2D).
    pub const FREE_FLIGHT: u32 = 3;

    /// The first dimension of photon-path segment `s`.
    #[inline]
    pub fn segment(s: u32) -> u32 {
        // Clamped well below u32::MAX, so the offsets added within a block cannot overflow
        // (such a block is long past the sequences' dimensions anyway).
        SEGMENTS
            .saturating_add(s.saturating_mul(PER_SEGMENT))
            .min(u32::MAX / 2)
    }

    /// Pixel sample: the position in the pixel (2D).
    pub const PIXEL: u32 = 0;

    /// The first dimension of the block of eye depth `depth` in a scene with `lights` lights.
    #[inline]
    pub fn eye_depth(depth: u32, lights: u32) -> u32 {
        let size = 6u32.saturating_add(lights.saturating_mul(2));
        2u32.saturating_add(depth.saturating_mul(size))
            .min(u32::MAX / 4)
    }

    /// Within an eye-depth block: light `l`'s shadow-ray sample (2D).
    #[inline]
    pub fn shadow(l: u32) -> u32 {
        l.saturating_mul(2).min(u32::MAX / 4)
    }

    /// Within an eye-depth block: final gathering's direction array (2D).
    #[inline]
    pub fn gather(lights: u32) -> u32 {
        lights.saturating_mul(2).min(u32::MAX / 4)
    }

    /// Within an eye-depth block: the Phong lobe's direction (2D).
    #[inline]
    pub fn glossy(lights: u32) -> u32 {
        gather(lights).saturating_add(2)
    }

    /// Within an eye-depth block: the mirror or glass sample (2D).
    #[inline]
    pub fn specular(lights: u32) -> u32 {
        gather(lights).saturating_add(4)
    }
}
// ANCHOR_END: dims

/// A sampler kind set up for one pass: the scrambling its seed and pass choose (Halton's
/// digit permutations are computed here, once).
#[derive(Clone, Debug)]
pub struct PassSampler {
    kind: SamplerKind,
    key: u64,
    halton: Option<HaltonTables>,
    /// Sobol's per-dimension scrambling seeds for the pass's key (photon paths share them).
    seeds: Scrambles,
}

/// Per-dimension numbers of a scrambling key: Sobol's Owen-scrambling seeds, or the
/// Cranley–Patterson shifts of Halton's pixels (as 32-bit fractions).
type Scrambles = [u32; DIMENSIONS as usize];

/// The per-dimension numbers of `key`.
fn scrambles(key: u64) -> Scrambles {
    std::array::from_fn(|d| sobol_seed(key, d))
}

/// The independent sampler needs no tables: a sampler made from a bare stream points here.
static INDEPENDENT: PassSampler = PassSampler {
    kind: SamplerKind::Independent,
    key: 0,
    halton: None,
    seeds: [0; DIMENSIONS as usize],
};

impl PassSampler {
    /// `kind` for the pass `domain` (photon map, eye pass…) of a render seeded with `seed`.
    pub fn new(kind: SamplerKind, seed: u64, domain: u64) -> Self {
        let key = hash(seed, domain ^ 0x5a3f_11e7_0000_0000);
        Self {
            kind,
            key,
            halton: (kind == SamplerKind::Halton).then(|| HaltonTables::new(key)),
            seeds: scrambles(key),
        }
    }

    /// The sampler of photon path `path`, with `rng` its independent stream: point `path` of
    /// the one sequence the whole pass shares.
    pub fn path(&self, path: u64, rng: Rng) -> Sampler<'_> {
        // Both sequences repeat after 2³² points (Sobol's index is 32-bit, Halton keeps 32 bits'
        // worth of digits): each further 2³² paths get a fresh randomisation on top.
        let lap = path >> 32;
        Sampler {
            pass: self,
            seeds: if lap == 0 {
                self.seeds
            } else {
                scrambles(self.key ^ hash(lap, 7))
            },
            shift: lap != 0,
            index: path,
            rng,
        }
    }

    /// The sampler of pixel `pixel`, with `rng` its independent stream: the pixel's own
    /// randomisation of the sequence; [`Sampler::start_sample`] picks the sample.
    pub fn pixel(&self, pixel: u64, rng: Rng) -> Sampler<'_> {
        Sampler {
            pass: self,
            seeds: if self.kind == SamplerKind::Independent {
                [0; DIMENSIONS as usize]
            } else {
                scrambles(hash(self.key, pixel))
            },
            shift: true,
            index: 0,
            rng,
        }
    }
}

/// The random numbers of one photon path or one pixel's samples.
#[derive(Clone, Debug)]
pub struct Sampler<'a> {
    pass: &'a PassSampler,
    /// The scrambling: the pass's for photon paths, the pixel's own for pixels.
    seeds: Scrambles,
    /// Whether Halton coordinates are Cranley–Patterson shifted by the seeds (pixels, and paths
    /// past the first 2³²).
    shift: bool,
    /// The point of the sequence.
    index: u64,
    /// The independent stream.
    rng: Rng,
}

impl Sampler<'static> {
    /// An independent sampler over the stream `rng`, for code that needs a sampler but no
    /// sequence: tests, and the pixel inspector's own averages.
    pub fn independent(rng: Rng) -> Self {
        Sampler {
            pass: &INDEPENDENT,
            seeds: [0; DIMENSIONS as usize],
            shift: false,
            index: 0,
            rng,
        }
    }
}

impl Sampler<'_> {
    /// The kind.
    pub fn kind(&self) -> SamplerKind {
        self.pass.kind
    }

    /// Moves to point `index` (a pixel's sample number).
    pub fn start_sample(&mut self, index: u64) {
        self.index = index;
    }

    /// Whether dimensions `d .. d + n` come from the sequence (not the independent stream).
    #[inline]
    fn in_sequence(&self, d: u32, n: u32) -> bool {
        self.pass.kind != SamplerKind::Independent && d.saturating_add(n) <= DIMENSIONS
    }

    // ANCHOR: coordinate
    /// Coordinate `d` of point `index` of the sequence (`d` below [`DIMENSIONS`]).
    #[inline]
    fn coordinate(&self, index: u64, d: u32) -> f32 {
        let seed = self.seeds[d as usize];
        match self.pass.kind {
            SamplerKind::Independent => unreachable!("the independent sampler has no sequence"),
            SamplerKind::Halton => {
                let tables = self.pass.halton.as_ref().expect("built with the pass");
                let x = tables.value(index, d as usize);
                if self.shift {
                    // Cranley–Patterson: the whole point set shifted, modulo 1.
                    let y = x + (seed >> 8) as f32 * (1.0 / (1u32 << 24) as f32);
                    if y >= 1.0 { y - 1.0 } else { y }
                } else {
                    x
                }
            }
            SamplerKind::Sobol => sobol_scrambled(index as u32, d as usize, seed),
        }
    }
    // ANCHOR_END: coordinate

    /// The number of dimension `d`.
    #[inline]
    pub fn get_1d(&mut self, d: u32) -> f32 {
        if self.in_sequence(d, 1) {
            self.coordinate(self.index, d)
        } else {
            self.rng.next_f32()
        }
    }

    /// The numbers of dimensions `d` and `d + 1`: two coordinates of the one many-dimensional
    /// point, so decisions are even together (a photon's position with its direction, a
    /// pixel sample's position with its shadow ray), not only each on its own.
    #[inline]
    pub fn get_2d(&mut self, d: u32) -> Vec2 {
        if self.in_sequence(d, 2) {
            Vec2::new(
                self.coordinate(self.index, d),
                self.coordinate(self.index, d + 1),
            )
        } else {
            self.rng.next_2d()
        }
    }

    /// Entry `j` of an array of `m` 2D samples in dimensions `d` and `d + 1`: point
    /// `index · m + j`, so over a pixel's samples the arrays make one even set of `spp · m`
    /// (Sobol's index is 32-bit: past 2³² entries the pattern repeats).
    #[inline]
    pub fn get_2d_array(&mut self, d: u32, j: u32, m: u32) -> Vec2 {
        if self.in_sequence(d, 2) {
            let i = self.index.wrapping_mul(m as u64).wrapping_add(j as u64);
            Vec2::new(self.coordinate(i, d), self.coordinate(i, d + 1))
        } else {
            self.rng.next_2d()
        }
    }

    /// The independent stream, for decisions past the assigned dimensions (see the module).
    #[inline]
    pub fn rng(&mut self) -> &mut Rng {
        &mut self.rng
    }
}

/// Where a photon path's numbers come from: a [`Sampler`] (one point of the map's sequence,
/// or the path's own stream), or a Markov chain's state in the cube of all of a path's numbers
/// ([`crate::photon::chain`]). Emission and tracing read only dimensions, never the order
/// of the calls, so a mutated state replays the same decisions from nearby numbers.
pub trait PathNumbers {
    /// The number of dimension `d`.
    fn get_1d(&mut self, d: u32) -> f32;
    /// The numbers of dimensions `d` and `d + 1`.
    fn get_2d(&mut self, d: u32) -> Vec2;
}

impl PathNumbers for Sampler<'_> {
    #[inline]
    fn get_1d(&mut self, d: u32) -> f32 {
        Sampler::get_1d(self, d)
    }
    #[inline]
    fn get_2d(&mut self, d: u32) -> Vec2 {
        Sampler::get_2d(self, d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sequence::star_discrepancy;

    #[test]
    fn names_round_trip_and_aliases_resolve() {
        for k in SamplerKind::ALL {
            assert_eq!(SamplerKind::parse(k.name()), Some(k));
        }
        assert_eq!(SamplerKind::parse("ldsampler"), Some(SamplerKind::Sobol));
        assert_eq!(
            SamplerKind::parse("stratified"),
            Some(SamplerKind::Independent)
        );
        assert_eq!(SamplerKind::parse("zsobol"), None);
    }

    /// The independent sampler is its stream, whatever dimension is asked for.
    #[test]
    fn independent_reads_its_stream_in_order() {
        let mut rng = Rng::stream(3, 1, 9);
        let mut s = Sampler::independent(Rng::stream(3, 1, 9));
        assert_eq!(s.get_1d(4), rng.next_f32());
        assert_eq!(s.get_2d(0), rng.next_2d());
        assert_eq!(s.get_2d_array(9, 1, 4), rng.next_2d());
    }

    /// A map's paths spread their light positions evenly, each pixel its samples, and the
    /// numbers depend only on (seed, path or pixel, sample, dimension).
    #[test]
    fn sequences_are_even_across_paths_and_within_pixels() {
        for kind in [SamplerKind::Halton, SamplerKind::Sobol] {
            let pass = PassSampler::new(kind, 5, 1);
            let paths: Vec<(f32, f32)> = (0..256u64)
                .map(|i| {
                    let u = pass.path(i, Rng::stream(5, 1, i)).get_2d(dims::LIGHT_POINT);
                    (u.x, u.y)
                })
                .collect();
            assert!(star_discrepancy(&paths) < 0.03, "{kind:?} paths");
            let mut px = pass.pixel(77, Rng::stream(5, 3, 77));
            let samples: Vec<(f32, f32)> = (0..64u64)
                .map(|j| {
                    px.start_sample(j);
                    let u = px.get_2d(dims::PIXEL);
                    (u.x, u.y)
                })
                .collect();
            assert!(star_discrepancy(&samples) < 0.09, "{kind:?} pixel");
            // Another pixel is another randomisation; the same pixel gives the same numbers.
            let mut other = pass.pixel(78, Rng::stream(5, 3, 78));
            let mut again = pass.pixel(77, Rng::stream(5, 3, 77));
            other.start_sample(0);
            again.start_sample(0);
            px.start_sample(0);
            assert_ne!(other.get_2d(0), px.get_2d(0));
            assert_eq!(again.get_2d(0), px.get_2d(0));
            // Past the sequence's dimensions, the independent stream takes over.
            let mut deep = pass.path(0, Rng::stream(5, 1, 0));
            assert_eq!(deep.get_1d(DIMENSIONS), Rng::stream(5, 1, 0).next_f32());
        }
    }
}
