//! Estimate: radiance from the photons near a point, `L ≈ Σ f_r Φ_p w_p / (N_w π r²)`.
//!
//! The k nearest photons (of the wanted path kind, and, with the corner fix, with a stored
//! normal that agrees with the surface's) are gathered in a sphere; `r` is the distance to the
//! k-th, or the maximum radius when fewer were found. `w_p` is the [`filter`] weight and `N_w`
//! its normalisation, so every filter gives the same answer on a uniform photon density.

pub mod adaptive;
mod coverage;
pub mod filter;
mod gather;
pub mod irradiance;
pub mod reuse;
pub mod sight;
pub mod sum;
mod verdict;
pub mod volume;

use crate::bsdf::Bsdf;
use crate::kdtree::{Nearest, NearestPhotons};
use crate::math::{Frame, Rgb};
use crate::observe::{Observer, Rejection};
use crate::photon::{PathKind, Photon, PhotonMap, encode_normal_code};
use crate::scene::{FilterKind, GatherShape};
pub use coverage::covered_fraction;
#[cfg(test)]
use coverage::{SECTORS, sector};
pub(crate) use gather::{HINT_GROWTH, next_hint};
pub use gather::{gather, gather_with_hint};
use glam::Vec3;
use std::f32::consts::PI;
use sum::{PowerSum, UnitSum};
pub use verdict::{GatherSphere, SpherePhoton, Verdict, classify_gather, classify_gather_in_sight};

/// One radiance estimate's question: where, seen from where, and which photons count.
#[derive(Clone, Copy, Debug)]
pub struct GatherQuery {
    /// The shading point.
    pub p: Vec3,
    /// The shading normal turned toward the viewer.
    pub n: Vec3,
    /// Direction toward the viewer, world space.
    pub wo: Vec3,
    /// k: photons to gather.
    pub k: usize,
    /// Largest gather radius, squared.
    pub max_d2: f32,
    /// Only photons of this path kind count (`None`: all); each kind is its own kd-tree.
    pub kind: Option<PathKind>,
    /// The corner fix: least cosine between a photon's stored normal and `n`.
    pub normal_cos: Option<f32>,
    /// The density filter.
    pub filter: FilterKind,
    /// Sphere or disc.
    pub shape: GatherShape,
    /// Boundary correction: divide by the part of the disc πr² the counted photons actually
    /// cover (see [`covered_fraction`]) instead of all of it (made anyway wherever the
    /// visibility test hides a photon).
    pub boundary: bool,
    /// The adaptive radius ([`adaptive`]): `Some(k0)` with the setting's k0, `k` then being the
    /// widest candidate the query gathers; each estimate keeps the prefix of the nearest photons
    /// with the least estimated error.
    pub adaptive: Option<usize>,
}

impl GatherQuery {
    /// The query at `p` (normal `n` toward the viewer, `wo` toward the viewer) for photons of
    /// `kind` within `max_r`, with `settings`' k, corner fix, filter, gather shape and boundary
    /// correction: how every radiance estimate of the eye pass asks.
    pub fn with_settings(
        settings: &crate::scene::PhotonSettings,
        p: Vec3,
        n: Vec3,
        wo: Vec3,
        kind: Option<PathKind>,
        max_r: f32,
    ) -> Self {
        Self {
            p,
            n,
            wo,
            k: settings.gathered(),
            max_d2: max_r * max_r,
            kind,
            normal_cos: settings.normal_cos(),
            filter: settings.filter,
            shape: settings.gather,
            boundary: settings.boundary_correction,
            adaptive: settings.adaptive_radius.then_some(settings.lookup_size),
        }
    }

    /// The distance metric's flattening for [`crate::kdtree::KdTree::locate_nearest_more`].
    #[inline]
    pub fn stretch(&self) -> Option<(Vec3, f32)> {
        match self.shape {
            GatherShape::Sphere => None,
            GatherShape::Disc => Some((self.n, GatherShape::DISC_STRETCH)),
        }
    }

    /// Whether photon `ph` may be used; the reason if not.
    pub fn admit(&self, ph: &Photon) -> Result<(), Rejection> {
        self.admit_coded(ph, encode_normal_code(self.n))
    }

    /// [`GatherQuery::admit`] with the query normal's stored-photon code precomputed: a photon
    /// on the same flat surface carries exactly that code and is admitted without decoding its
    /// normal (the common case on walls). Only for thresholds the code's 1° quantisation cannot
    /// decide is the decoded normal always compared.
    // ANCHOR: corner_fix
    #[inline]
    pub fn admit_coded(&self, ph: &Photon, code: [u8; 2]) -> Result<(), Rejection> {
        if let Some(c) = self.normal_cos {
            if c < 0.999 && ph.normal_code() == code {
                return Ok(());
            }
            if !ph.normal_agrees(self.n, c) {
                return Err(Rejection::Normal);
            }
        }
        Ok(())
    }
    // ANCHOR_END: corner_fix
}

/// The radiance estimate from `map` for the diffuse part of `bsdf` at `q`.
///
/// `scratch` is the reusable k-nearest heap; after the call it holds the photons used. `hint`
/// is the radius guess of [`gather_with_hint`] (pass `&mut 0.0` for none).
pub fn estimate_radiance<O: Observer>(
    map: &PhotonMap,
    bsdf: &Bsdf,
    q: &GatherQuery,
    obs: &O,
    scratch: &mut NearestPhotons,
    hint: &mut f32,
) -> Rgb {
    observe!(obs.gather_query(map.kind, q, *hint));
    gather_with_hint(map, q, obs, scratch, hint);
    estimate_gathered(map, bsdf, q, obs, scratch)
}

/// [`estimate_radiance`] with the photons from `cache` where it provably holds them
/// ([`reuse`]): the same value, bit for bit. An observed estimate (the debugger watches the
/// tree search), the adaptive radius (whose choice sums in the order found), a non-finite
/// point and k = 0 always search.
pub fn estimate_radiance_reusing<O: Observer>(
    map: &PhotonMap,
    bsdf: &Bsdf,
    q: &GatherQuery,
    obs: &O,
    scratch: &mut NearestPhotons,
    hint: &mut f32,
    cache: &mut reuse::GatherCache,
) -> Rgb {
    // A non-finite point (the tree search finds nothing there) never meets a list.
    // Where lists do not pay for themselves (`GatherCache::bypass`) the tree serves too: the
    // value is the same either way, only the time differs.
    if O::ENABLED || q.adaptive.is_some() || !q.p.is_finite() || q.k == 0 || cache.bypass() {
        return estimate_radiance(map, bsdf, q, obs, scratch, hint);
    }
    match cache.estimate(map, bsdf, q, scratch, hint) {
        Some(value) => value,
        None => estimate_gathered(map, bsdf, q, obs, scratch),
    }
}

/// The estimate over the photons a gather left in `scratch`.
fn estimate_gathered<O: Observer>(
    map: &PhotonMap,
    bsdf: &Bsdf,
    q: &GatherQuery,
    obs: &O,
    scratch: &mut NearestPhotons,
) -> Rgb {
    estimate_gathered_seen(map, bsdf, q, obs, scratch, |_| true)
}

/// [`estimate_gathered`] where a photon `seen` denies ([`sight`]) counts as found but adds
/// nothing, like one arriving from behind; unlike one from behind, it also takes the area it
/// lies on out of the disc (see [`radiance_of_gathered`]).
fn estimate_gathered_seen<O: Observer>(
    map: &PhotonMap,
    bsdf: &Bsdf,
    q: &GatherQuery,
    obs: &O,
    scratch: &mut NearestPhotons,
    seen: impl Fn(&Photon) -> bool,
) -> Rgb {
    if scratch.is_empty() {
        observe!(obs.estimate(map.kind, q.p, q.max_d2, 0, Rgb::ZERO));
        return Rgb::ZERO;
    }
    adapt(map, q, scratch);
    let (value, r2, _) = radiance_of_gathered(map, bsdf, q, scratch, seen, |_, _, _| {});
    observe!(obs.estimate(map.kind, q.p, r2, scratch.len(), value));
    value
}

/// Found photons whose counting [`radiance_of_gathered`] remembers for the coverage (k is 120
/// by default; beyond this many the rest are asked again).
const COUNTED: usize = 1024;

/// The estimate over the photons `scratch` gathered: `Σ f_r Φ_p w_p / (N_w π r² c)`, calling
/// `each(found, photon, weight)` for every gathered photon (weight 0 for one arriving from
/// behind, or one `seen` denies: hidden by a wall). [`estimate_radiance`] and [`explain_radiance`] share it, so the debugger's
/// breakdown is the estimate's own arithmetic. Returns the value, r² and `c`, the part of the
/// disc counted: the counted photons' coverage ([`covered_fraction`]) where the boundary
/// correction is on or `seen` denied a photon, else 1.
// ANCHOR: radiance_estimate
#[inline]
fn radiance_of_gathered(
    map: &PhotonMap,
    bsdf: &Bsdf,
    q: &GatherQuery,
    scratch: &NearestPhotons,
    seen: impl Fn(&Photon) -> bool,
    mut each: impl FnMut(&Nearest, &Photon, f32),
) -> (Rgb, f32, f32) {
    let r2 = scratch.gather_r2(q.max_d2);
    // Whether the visibility test hid a photon that arrived from the front: a wall cuts the
    // disc (`seen` is asked only of those).
    let hidden = std::cell::Cell::new(false);
    let seen_here = |ph: &Photon| {
        let sees = seen(ph);
        hidden.set(hidden.get() | !sees);
        sees
    };
    // Which of the first `COUNTED` found photons count, so the coverage below asks no sight
    // line twice (a bit each, on the stack: most estimates never read it).
    let mut counted = [0u64; COUNTED / 64];
    let mut mark = |i: usize, yes: bool| {
        if yes && i < COUNTED {
            counted[i / 64] |= 1 << (i % 64);
        }
    };
    // Exact, so the value does not depend on the order the search found the photons in.
    let top = map.max_exponent();
    let sum = if q.filter == FilterKind::None {
        // Every weight is 1: the cheaper exact sum, the same total (`UnitSum`).
        let mut unit = UnitSum::new(top);
        for (i, found) in scratch.found_unsorted.iter().enumerate() {
            let ph = map.photon(found.index);
            let front = ph.arrives_from_front(q.n) && seen_here(&ph);
            if front {
                unit.add(&ph);
            }
            mark(i, front);
            each(found, &ph, if front { 1.0 } else { 0.0 });
        }
        unit.exact()
            .unwrap_or_else(|| weighted_sum(map, q, scratch, r2, seen_here, |_, _, _| {}))
    } else {
        // A counted photon's weight is positive, but at r, where only the k-th lies (which the
        // coverage leaves out).
        let mut i = 0;
        weighted_sum(map, q, scratch, r2, seen_here, |f, ph, w| {
            mark(i, w > 0.0);
            i += 1;
            each(f, ph, w);
        })
    };
    // Where a wall hides photons it also hides the area they lie on (beside a thin wall the
    // disc's far part; around a box's convex edge the part of the tangent disc past the edge,
    // where only the next face's hidden photons were): dividing by all of πr² darkened both
    // (the cube's edges in `scenes/corner.xml` at k = 800: relMSE 0.00257 without the test,
    // 0.00446 with it). The boundary correction's coverage of the counted photons measures
    // the part left, whether or not it is switched on.
    let cover = if q.boundary || hidden.get() {
        covered_fraction(map, q, scratch, r2, |i, ph| {
            if i < COUNTED {
                counted[i / 64] & (1 << (i % 64)) != 0
            } else {
                ph.arrives_from_front(q.n) && seen(ph)
            }
        })
    } else {
        1.0
    };
    (radiance_of_sum(map, bsdf, q, &sum, r2, cover), r2, cover)
}
// ANCHOR_END: radiance_estimate

/// `Σ w_p Φ_p` over the gathered photons with the query's filter weights (0 from behind, or
/// where `seen` denies), calling `each(found, photon, weight)` for every one.
#[inline]
fn weighted_sum(
    map: &PhotonMap,
    q: &GatherQuery,
    scratch: &NearestPhotons,
    r2: f32,
    seen: impl Fn(&Photon) -> bool,
    mut each: impl FnMut(&Nearest, &Photon, f32),
) -> PowerSum {
    let mut sum = PowerSum::new(map.max_exponent());
    for found in &scratch.found_unsorted {
        let ph = map.photon(found.index);
        if ph.arrives_from_front(q.n) && seen(&ph) {
            let w = filter::weight(q.filter, found.d2, r2);
            sum.add(&ph, w);
            each(found, &ph, w);
        } else {
            each(found, &ph, 0.0);
        }
    }
    sum
}

/// `f_r Σ w_p Φ_p / (N_w π r² · cover)` from the summed power: the one place the estimate's
/// last arithmetic is written, so an estimate served from a reused list ([`reuse`]) is the
/// search's bit for bit.
#[inline]
pub(crate) fn radiance_of_sum(
    map: &PhotonMap,
    bsdf: &Bsdf,
    q: &GatherQuery,
    sum: &PowerSum,
    r2: f32,
    cover: f32,
) -> Rgb {
    // The diffuse part of every BSDF here is constant over the front hemisphere, so photons
    // only need a side test and the BRDF is applied once to the filtered sum of power.
    let frame = Frame::from_normal(q.n);
    let f = bsdf.eval_diffuse(frame.to_local(q.wo), glam::Vec3::Z);
    let area = PI * r2 * cover;
    sum.value() * f * (map.power_scale / (filter::normalization(q.filter) * area))
}

/// One gathered photon's term in an estimate.
#[derive(Clone, Copy, Debug)]
pub struct Term {
    /// Its index in the map.
    pub index: u32,
    /// Squared distance to the query point.
    pub d2: f32,
    /// Its power Φ_p (before the map's 1 / emitted scale).
    pub power: Rgb,
    /// The filter weight w_p (0 if it arrives from behind the surface).
    pub weight: f32,
}

/// An estimate worked out term by term, for the debugger's Estimate step.
#[derive(Clone, Debug, Default)]
pub struct EstimateBreakdown {
    /// The gathered photons, nearest first.
    pub terms: Vec<Term>,
    /// The squared gather radius r².
    pub r2: f32,
    /// The diffuse BRDF f_r at the point.
    pub brdf: Rgb,
    /// The filter's normalisation N_w (1 without a filter).
    pub normalization: f32,
    /// The map's power scale (1 / photons emitted).
    pub power_scale: f32,
    /// Σ Φ_p w_p over the terms.
    pub weighted_power: Rgb,
    /// The part `c` of the disc πr² the estimate divides by: the counted photons' coverage
    /// ([`covered_fraction`]) where the boundary correction is on or a photon was hidden
    /// behind a wall, else 1.
    pub cover: f32,
    /// The estimate: brdf × weighted_power × power_scale / (N_w π r² c), exactly
    /// [`estimate_radiance`]'s value.
    pub value: Rgb,
}

/// [`estimate_radiance`] with every term recorded (no radius hint: the full search).
pub fn explain_radiance(map: &PhotonMap, bsdf: &Bsdf, q: &GatherQuery) -> EstimateBreakdown {
    explain_radiance_in_sight(map, bsdf, q, None)
}

/// [`explain_radiance`] with the visibility test made where `sight` is given (the eye pass's
/// [`sight::estimate_radiance_in_sight`]): a photon behind a wall is a term of weight 0.
pub fn explain_radiance_in_sight(
    map: &PhotonMap,
    bsdf: &Bsdf,
    q: &GatherQuery,
    sight: Option<sight::Sight<'_>>,
) -> EstimateBreakdown {
    let mut scratch = NearestPhotons::new(q.k);
    gather_adapted(map, q, &mut scratch);
    let walls = sight.map(|s| {
        (
            s,
            sight::Blockers::near(s, q, scratch.gather_r2(q.max_d2).sqrt()),
        )
    });
    let seen = |ph: &Photon| {
        walls
            .as_ref()
            .is_none_or(|(s, b)| b.sees(s.geometry, q, ph))
    };
    let frame = Frame::from_normal(q.n);
    let mut out = EstimateBreakdown {
        brdf: bsdf.eval_diffuse(frame.to_local(q.wo), glam::Vec3::Z),
        normalization: filter::normalization(q.filter),
        power_scale: map.power_scale,
        cover: 1.0,
        ..Default::default()
    };
    if scratch.is_empty() {
        out.r2 = q.max_d2;
        return out;
    }
    let mut terms = Vec::with_capacity(scratch.len());
    let (value, r2, cover) = radiance_of_gathered(map, bsdf, q, &scratch, seen, |f, ph, w| {
        terms.push(Term {
            index: f.index,
            d2: f.d2,
            power: ph.power(),
            weight: w,
        });
    });
    out.weighted_power = terms.iter().map(|t| t.power * t.weight).sum();
    terms.sort_by(|a, b| a.d2.total_cmp(&b.d2).then(a.index.cmp(&b.index)));
    out.terms = terms;
    out.r2 = r2;
    out.cover = cover;
    out.value = value;
    out
}

/// What the adaptive radius chose for query `q` (`None` for a fixed-k query, or where too few
/// photons were found to choose): the same gather and choice as [`estimate_radiance`].
pub fn adaptive_choice(map: &PhotonMap, q: &GatherQuery) -> Option<adaptive::Choice> {
    let mut scratch = NearestPhotons::new(q.k);
    gather_adapted(map, q, &mut scratch)
}

/// With the adaptive radius, keeps in `scratch` only the photons its choice uses (see
/// [`adaptive::choose`]); a fixed-k query's photons are all used.
fn adapt(
    map: &PhotonMap,
    q: &GatherQuery,
    scratch: &mut NearestPhotons,
) -> Option<adaptive::Choice> {
    adaptive::choose(map, q, q.adaptive?, scratch)
}

/// The photons an estimate uses, without the radius hint: [`gather`], then [`adapt`]. What the
/// debugger's breakdown, gather sphere and adaptive report ask, so they see the estimate's own.
fn gather_adapted(
    map: &PhotonMap,
    q: &GatherQuery,
    scratch: &mut NearestPhotons,
) -> Option<adaptive::Choice> {
    gather(map, q, &crate::observe::NoObserver, scratch);
    adapt(map, q, scratch)
}

/// Irradiance-like density `Σ w_p Φ_p / (N_w π r²)` (no BSDF): what the uniformly-lit-plane test checks.
pub fn estimate_flux_density<O: Observer>(
    map: &PhotonMap,
    q: &GatherQuery,
    obs: &O,
    scratch: &mut NearestPhotons,
) -> Rgb {
    gather(map, q, obs, scratch);
    if scratch.is_empty() {
        return Rgb::ZERO;
    }
    let r2 = scratch.gather_r2(q.max_d2);
    let mut sum = PowerSum::new(map.max_exponent());
    for found in &scratch.found_unsorted {
        let ph = map.photon(found.index);
        // As in the radiance estimate: light arriving from behind the surface is not its light.
        if ph.arrives_from_front(q.n) {
            sum.add(&ph, filter::weight(q.filter, found.d2, r2));
        }
    }
    let sum = sum.value();
    let cover = if q.boundary {
        covered_fraction(map, q, scratch, r2, |_, ph| ph.arrives_from_front(q.n))
    } else {
        1.0
    };
    sum * (map.power_scale / (filter::normalization(q.filter) * PI * r2 * cover))
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_adaptive;
#[cfg(test)]
mod tests_reuse;
