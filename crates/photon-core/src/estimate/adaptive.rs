//! Adaptive radius: per shading point, the gather radius that minimises the estimate's
//! estimated error, balancing bias against noise as Kaplanyan and Dachsbacher's adaptive
//! progressive photon mapping (2013) does, from the photons themselves.
//!
//! The query gathers [`SPAN`] × k photons. Sorted by distance, every prefix of them is an
//! ordinary estimate of radius `r_m` (the m-th photon's distance): the candidates are m = k/4
//! to 4k in steps of √2. For each the estimate's two errors are estimated:
//!
//! - **noise**: the variance of a sum of photons, `Σ y_i² / (π r²)²` (Poisson: each photon's
//!   squared contribution `y_i`, the luminance of `f_r Φ_i` scaled, counts once);
//! - **bias**: a disc of radius r averages the radiance over it, and for radiance that curves
//!   as `L(x) ≈ L₀ + g·x + ½ xᵀHx` the average is `L₀ + ΔL r²/8`. The Laplacian ΔL comes from
//!   the candidate's own photons: with `u_i = d_i²/r²`, `ΔL ≈ 48/(π r⁴) Σ y_i (u_i − ½)`. The
//!   weight `u − ½` integrates to zero over the disc (an even density gives ΔL ≈ 0) and picks
//!   out exactly the quadratic part, so the relative bias is `6 (ū − ½)`, ū the photons'
//!   power-weighted mean of u: photons crowding toward the rim (a corner's other wall, a
//!   brighter neighbour across an edge) say the disc's average is too high, photons crowding
//!   toward the centre (a peak, the dark side of a step seen from the bright) that it is too
//!   low. Each disc judges itself, so a small disc that has not yet reached a step shows no
//!   bias while a wider one that has does (one Laplacian from the widest disc, extrapolated
//!   down, blamed the small discs for the step too and chose them 2× too noisy). Its variance
//!   `(48/(π r⁴))² Σ y_i² (u_i − ½)²` says how sure the bias is: only the part of it more than
//!   `SURE` (3) deviations from zero counts, so noise in the Laplacian does not pass for bias.
//!
//! The chosen m minimises `sure bias² + noise²`; the estimate is then the ordinary one
//! over those m photons, so every remedy (filter, corner fix, boundary correction) and the
//! debugger's breakdown apply to it unchanged.

use crate::kdtree::{Nearest, NearestPhotons};
use crate::math::luminance;
use crate::photon::PhotonMap;
use std::f32::consts::PI;

use super::GatherQuery;

/// The bias counted is the least the photons are sure of: the estimated bias less this many of
/// its standard deviations (none if that leaves nothing). The Laplacian of a few hundred
/// photons is noisy (its bias estimate's deviation is about 1.7 times the estimate's own noise
/// at the widest candidate), and counting its noise as bias shrank the radius at random points
/// all over flat walls: measured on spot-corner and shadow-corner (400 000 photons, k = 100,
/// 16 spp), subtracting one variance gave a relMSE 1.5× that of counting only bias three
/// deviations sure, which matched the widest fixed k wherever bias was small.
const SURE: f64 = 3.0;

/// Prefix sums over the photons nearer than a candidate's radius (leaving out the photon that
/// sets it, see [`choose`]).
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    y: f64,
    y2: f64,
    yd: f64,
    y2d: f64,
    y2d2: f64,
}

impl Sums {
    fn add(&mut self, y: f64, d2: f64) {
        self.y += y;
        self.y2 += y * y;
        self.yd += y * d2;
        self.y2d += y * y * d2;
        self.y2d2 += y * y * d2 * d2;
    }
}

/// Most candidates an estimate weighs (the √2 ladder from k/4 to 4k has 9).
const MAX_CANDIDATES: usize = 24;

/// The adaptive estimate gathers this many times the setting's k: the widest candidate.
pub const SPAN: usize = 4;

/// The narrowest candidate is k divided by this.
pub const NARROW: usize = 4;

/// Fewest photons an estimate may be made of, whatever k: below this the variance estimate
/// itself is too noisy to choose with.
pub const MIN_PHOTONS: usize = 8;

/// The photons an adaptive query with the setting's `k` gathers: the widest candidate.
pub fn gathered(k: usize) -> usize {
    k.saturating_mul(SPAN)
        .min(crate::scene::schema::MAX_LOOKUP as usize * SPAN)
}

/// What the adaptive estimate chose at one point, and why (the inspector shows it).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Choice {
    /// Photons the estimate was made of.
    pub k: usize,
    /// Its squared gather radius.
    pub r2: f32,
    /// The estimated bias of the chosen estimate (`ΔL r²/8`, signed), as a fraction of it.
    pub bias: f32,
    /// The estimated standard deviation of the chosen estimate, as a fraction of it.
    pub noise: f32,
    /// The estimated Laplacian ΔL of the flux density (luminance per area, per area²).
    pub laplacian: f32,
    /// The chosen estimate's flux density (luminance of power per area).
    pub value: f32,
    /// Photons gathered (the widest candidate).
    pub gathered: usize,
}

/// The candidate photon counts for a query that gathered up to `wide` photons with the
/// setting's `k`: `k/4` to `wide` in steps of √2, narrowest first.
pub fn candidates(k: usize, wide: usize) -> impl Iterator<Item = usize> {
    let mut m = (k / NARROW).max(MIN_PHOTONS).min(wide) as f32;
    let (mut last, mut done) = (0usize, false);
    std::iter::from_fn(move || {
        if done {
            return None;
        }
        let mut c = (m.round() as usize).max(last + 1);
        m *= std::f32::consts::SQRT_2;
        // The widest candidate is always offered, however the ladder falls.
        if c >= wide {
            c = wide;
            done = true;
        }
        last = c;
        Some(c)
    })
}

/// Chooses how many of the photons `scratch` gathered for `q` (an adaptive query of
/// `gathered(k)` photons, `k` the setting's) the estimate uses, keeps only those nearest in
/// `scratch`, and says why. `None` (and `scratch` untouched) when too few were found to choose.
///
/// The errors are worked out on the photons' flux density (luminance of the power), not on
/// the radiance: the diffuse BRDF is the same for every photon of an estimate, so it scales
/// bias and noise alike and cannot change the choice; the gather sphere can then be drawn
/// (and its verdicts given) without the surface's BSDF.
pub fn choose(
    map: &PhotonMap,
    q: &GatherQuery,
    k: usize,
    scratch: &mut NearestPhotons,
) -> Option<Choice> {
    let n = scratch.len();
    if n < MIN_PHOTONS {
        return None;
    }
    let full = scratch.is_full();
    let mut ms = [0usize; MAX_CANDIDATES];
    let mut count = 0;
    for m in candidates(k, n).take(MAX_CANDIDATES) {
        ms[count] = m;
        count += 1;
    }
    let ms = &ms[..count];
    // Nested selections instead of a sort: after them the m nearest come first for every
    // candidate m, and the m-th nearest sits at m − 1 (expected O(n) in all, a sort of 480
    // photons per estimate cost more than the search).
    let order = |a: &Nearest, b: &Nearest| a.d2.total_cmp(&b.d2).then(a.index.cmp(&b.index));
    let found = &mut scratch.found_unsorted;
    let mut end = n;
    for &m in ms.iter().rev() {
        found[..end].select_nth_unstable_by(m - 1, order);
        end = m;
    }
    let found = &scratch.found_unsorted;
    // One pass over the photons, nearest candidates first: each photon's contribution y (the
    // luminance of its power, scaled) and prefix sums of y, y², y d², y² d², y² d⁴, read off at
    // every candidate. The photon that sets a candidate's radius (at u = 1 by construction,
    // not by chance) counts in its value but not in its Laplacian: each candidate keeps its
    // sums before that photon and the photon's own contribution.
    let mut sums = [(Sums::default(), 0.0f64); MAX_CANDIDATES];
    let mut acc = Sums::default();
    let mut j = 0;
    for (i, nb) in found.iter().enumerate() {
        let ph = map.photon(nb.index);
        let y = if ph.arrives_from_front(q.n) {
            (luminance(ph.power()) * map.power_scale) as f64
        } else {
            0.0
        };
        if j < ms.len() && i + 1 == ms[j] {
            sums[j] = (acc, y);
            j += 1;
        }
        acc.add(y, nb.d2 as f64);
    }
    let mut best: Option<(f64, Choice)> = None;
    for (&m, (s, last)) in ms.iter().zip(&sums) {
        let r2 = if m < n || full {
            found[m - 1].d2
        } else {
            q.max_d2
        };
        let (y, y2) = (s.y + last, s.y2 + last * last);
        // NaN-safe: a radius or sum that is not positive (or not a number) is no candidate.
        if r2.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
            || y.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        {
            continue;
        }
        let r2d = r2 as f64;
        let area = PI as f64 * r2d;
        let value = y / area;
        let noise2 = y2 / (area * area);
        // ANCHOR: choose
        // Σ y (u − ½) and its variance Σ y² (u − ½)², u = d²/r², over the disc's photons.
        let (yu, y2u, y2u2) = (s.yd / r2d, s.y2d / r2d, s.y2d2 / (r2d * r2d));
        let moment = yu - 0.5 * s.y;
        let moment_var = (y2u2 - y2u + 0.25 * s.y2).max(0.0);
        // ΔL = 48/(π r⁴) Σ y (u − ½), so the bias ΔL r²/8 is 6 Σ y (u − ½) / (π r²).
        let bias = 6.0 * moment / area;
        let bias_sd = 6.0 * moment_var.sqrt() / area;
        let sure = (bias.abs() - SURE * bias_sd).max(0.0);
        let mse = sure * sure + noise2;
        // ANCHOR_END: choose
        if best.as_ref().is_none_or(|(e, _)| mse < *e) {
            let choice = Choice {
                k: m,
                r2,
                bias: (bias / value) as f32,
                noise: (noise2.sqrt() / value) as f32,
                laplacian: (bias * 8.0 / r2d) as f32,
                value: value as f32,
                gathered: n,
            };
            best = Some((mse, choice));
        }
    }
    let (_, choice) = best?;
    scratch.keep_nearest_first(choice.k);
    Some(choice)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn candidates_run_from_a_quarter_of_k_to_the_widest_in_root_two_steps() {
        let c: Vec<usize> = candidates(120, 480).collect();
        assert_eq!(c.first(), Some(&30));
        assert_eq!(c.last(), Some(&480));
        assert!(c.contains(&120) || c.contains(&119) || c.contains(&121));
        for w in c.windows(2) {
            assert!(w[1] > w[0]);
            let ratio = w[1] as f32 / w[0] as f32;
            assert!(ratio < 1.5, "{c:?}");
        }
        // Fewer photons found than the ladder's start: only what there is.
        assert_eq!(candidates(120, 20).collect::<Vec<_>>(), vec![20]);
        // A tiny k still gets MIN_PHOTONS.
        assert_eq!(candidates(4, 100).next(), Some(MIN_PHOTONS));
    }
}
