//! Sight: a gathered photon counts only if the shaded point can see it.
//!
//! The gather sphere knows nothing of walls. Where one floor runs under a thin wall (two
//! rooms, one floor), a point beside the wall gathers photons from the room beyond: on the
//! floor there (their stored normals agree with its own, so the corner fix cannot tell them
//! apart), on the wall's far face, on the far floor seen from the wall's foot. The wall's feet
//! glow with the other room's light. The visibility test draws a sight line from the shaded
//! point to each gathered photon; where a surface crosses it, the photon is *behind a wall*: it
//! stays among the k found (the radius is still the k-th's distance) but adds nothing, as a
//! photon arriving from behind the surface adds nothing. So the test changes only which photons
//! count, never the search: the cost is the sight lines alone, and where the room beyond is far
//! brighter (its photons far denser) the radius stays as small as the density there makes it,
//! instead of growing through thousands of hidden photons in search of k visible ones. A wall that
//! hides photons hides the area they lie on too (beside a thin wall, the disc's far part; around
//! a box's convex edge, the tangent disc past the edge, where only the next face's hidden
//! photons were): wherever a photon is hidden, the estimate divides by the part of the disc its
//! counted photons cover ([`super::covered_fraction`]), not by all of πr².
//!
//! Both ends are lifted off their surfaces by a quarter of the photon's distance `d`, each along
//! its own normal (the point's toward the viewer, the photon's on the side it arrived from): on
//! a flat floor the line then runs `d/4` above it and meets every wall standing between; on a
//! convex surface of curvature radius `R ≥ d/2` the chord's sag `d²/8R` stays below the lift, so
//! a sphere does not hide its own photons. The line lies within `1.25 r` of the point, so only
//! surfaces that come that close to it (found by one walk of the BVH's boxes,
//! [`Geometry::near_ball`]) can block it, and the plane the point lies on never can.
//!
//! Most estimates have no such surface near them (and [`Geometry::near_ball`] leaves out every
//! surface that provably crosses no line): the estimate is made as it always was (reused lists
//! and running sums included), for the price of one box walk. Only where a surface is kept are
//! the k photons gathered (from a reused list where one holds them) and tested
//! ([`estimate_radiance_in_sight`]).

use super::{GatherQuery, estimate_gathered_seen, estimate_radiance_reusing, reuse};
use crate::bsdf::Bsdf;
use crate::geometry::{Blocker, Geometry};
use crate::kdtree::NearestPhotons;
use crate::math::Rgb;
use crate::observe::{NoObserver, Observer};
use crate::photon::{Photon, PhotonMap};
use glam::Vec3;

/// How far each end of a sight line is lifted off its surface, per unit of the photon's
/// distance (see the module's notes).
pub const LIFT: f32 = 0.25;

/// The radius of the ball that holds every sight line to photons within `r` of the point:
/// `(1 + LIFT) r`, with a margin for rounding.
#[inline]
pub fn reach(r: f32) -> f32 {
    r * (1.0 + LIFT) * 1.001
}

/// Where the test is made: the scene's geometry and the shading point's geometric normal
/// (whose plane, the surface the point lies on, never blocks).
#[derive(Clone, Copy)]
pub struct Sight<'a> {
    /// The scene's geometry.
    pub geometry: &'a Geometry,
    /// The geometric normal at the shading point.
    pub ng: Vec3,
}

impl<'a> Sight<'a> {
    /// The test at shading point `p` with shading normal `n`, its surface's plane found in
    /// `geometry` ([`Geometry::plane_normal_at`]): for the debugger, which records no
    /// geometric normal.
    pub fn at(geometry: &'a Geometry, p: Vec3, n: Vec3) -> Self {
        Self {
            geometry,
            ng: geometry.plane_normal_at(p, n),
        }
    }
}

/// The surfaces that could hide photons within a radius from one shading point.
#[derive(Clone, Debug, Default)]
pub struct Blockers {
    prims: Vec<Blocker>,
}

impl Blockers {
    /// The primitives that could cross a sight line from `q.p` to a photon within `r` of it.
    pub fn near(sight: Sight<'_>, q: &GatherQuery, r: f32) -> Self {
        let mut prims = Vec::new();
        near(sight, q, r, &mut prims);
        Self { prims }
    }

    /// How many primitives the sight lines are tested against.
    pub fn len(&self) -> usize {
        self.prims.len()
    }

    /// True if no surface comes near enough to block anything.
    pub fn is_empty(&self) -> bool {
        self.prims.is_empty()
    }

    /// Whether `q`'s point sees `ph` (no surface crosses the sight line).
    #[inline]
    pub fn sees(&self, geometry: &Geometry, q: &GatherQuery, ph: &Photon) -> bool {
        in_sight(geometry, &self.prims, (q.p, q.n), ph)
    }

    /// Whether the point `p` with normal `n` these blockers were found for sees a photon at
    /// `at` whose normal `normal` gives (asked for only where a blocker may cross the line).
    #[inline]
    pub fn sees_from(
        &self,
        geometry: &Geometry,
        (p, n): (Vec3, Vec3),
        at: Vec3,
        normal: impl FnOnce() -> Vec3,
    ) -> bool {
        in_sight_of(geometry, &self.prims, (p, n), at, normal)
    }
}

/// The end points of the sight line from `q`'s point to `ph`, both lifted off their
/// surfaces (what the 3D view draws for a photon behind a wall).
#[inline]
pub fn sight_line(q: &GatherQuery, ph: &Photon) -> (Vec3, Vec3) {
    let at = ph.pos();
    let lift = LIFT * q.p.distance(at);
    (q.p + q.n * lift, at + ph.normal() * lift)
}

/// Into `out`, the surfaces that could hide a photon within `r` of `q.p`.
#[inline]
fn near(sight: Sight<'_>, q: &GatherQuery, r: f32, out: &mut Vec<Blocker>) {
    sight
        .geometry
        .near_ball(q.p, q.n, sight.ng, reach(r), LIFT * r * 1.001, out);
}

/// True if no primitive of `prims` crosses the sight line from `p` (normal `n`) to `ph`.
#[inline]
fn in_sight(geometry: &Geometry, prims: &[Blocker], (p, n): (Vec3, Vec3), ph: &Photon) -> bool {
    in_sight_of(geometry, prims, (p, n), ph.pos(), || ph.normal())
}

/// [`in_sight`] to a photon at `at` whose normal `normal` gives (decoded only if needed).
// ANCHOR: in_sight
#[inline]
fn in_sight_of(
    geometry: &Geometry,
    prims: &[Blocker],
    (p, n): (Vec3, Vec3),
    at: Vec3,
    normal: impl FnOnce() -> Vec3,
) -> bool {
    if prims.is_empty() {
        return true;
    }
    let lift = LIFT * p.distance(at);
    let a = p + n * lift;
    // Most photons lie on the lifted point's side of every blocker's plane by more than the
    // lift, so on it whichever way their normal points: decided without decoding it.
    let (a4, x4) = (a.extend(1.0), at.extend(1.0));
    let clear = prims.iter().all(|b| {
        let (sa, sx) = (b.plane.dot(a4), b.plane.dot(x4));
        sa * sx > 0.0 && sx.abs() > lift
    });
    clear
        || geometry
            .segment_blocked(prims, a, at + normal() * lift)
            .is_none()
}
// ANCHOR_END: in_sight

/// What the eye pass needs for the test at one shading point: where, and a reusable list.
pub struct Walls<'a, 's> {
    /// The geometry and the point's geometric normal.
    pub sight: Sight<'a>,
    /// The blockers' list, kept between estimates so the hot path does not allocate.
    pub near: &'s mut Vec<Blocker>,
}

/// [`estimate_radiance_reusing`] with the visibility test: the same value wherever no blocker
/// comes within [`reach`] of the gather radius (looked for first at the radius the hint
/// foresees, again only if the estimate's came out larger); else the k photons themselves,
/// the hidden ones counting nothing.
// Each part is the estimate's own (map, query, observer, scratch, hint, cache) plus the walls.
#[allow(clippy::too_many_arguments)]
pub fn estimate_radiance_in_sight<O: Observer>(
    walls: Option<Walls<'_, '_>>,
    map: &PhotonMap,
    bsdf: &Bsdf,
    q: &GatherQuery,
    obs: &O,
    scratch: &mut NearestPhotons,
    hint: &mut f32,
    cache: &mut reuse::GatherCache,
) -> Rgb {
    let Some(w) = walls else {
        return estimate_radiance_reusing(map, bsdf, q, obs, scratch, hint, cache);
    };
    let geometry = w.sight.geometry;
    // The radius the blockers in `w.near` were found for (a larger one only adds blockers
    // that cross nothing, which changes no answer).
    let mut covered = -1.0;
    if O::ENABLED {
        observe!(obs.gather_query(map.kind, q, *hint));
        super::gather_with_hint(map, q, obs, scratch, hint);
    } else {
        // Blockers at the radius the hint foresees (the last estimate's r, grown by a tenth,
        // and a tenth more): where none comes near, the estimate as ever, and checked again
        // only if its own radius came out larger.
        covered = hint.sqrt() * 1.1;
        near(w.sight, q, covered, w.near);
        if w.near.is_empty() {
            let value = estimate_radiance_reusing(map, bsdf, q, obs, scratch, hint, cache);
            // The hint is now at least the estimate's r² (1.21 r², or the largest radius²).
            let r = hint.sqrt();
            if r <= covered {
                return value;
            }
            covered = r;
            near(w.sight, q, covered, w.near);
            if w.near.is_empty() {
                return value;
            }
        }
        // The k photons themselves (running sums know none), from a list where one holds them.
        if !q.p.is_finite() || q.k == 0 || q.adaptive.is_some() || cache.bypass() {
            super::gather_with_hint(map, q, &NoObserver, scratch, hint);
        } else {
            cache.gather(map, q, scratch, hint);
        }
    }
    let r = scratch.gather_r2(q.max_d2).sqrt();
    // (A NaN radius, from a non-finite point, searches again too.)
    if r.is_nan() || r > covered {
        near(w.sight, q, r, w.near);
    }
    let prims = &*w.near;
    estimate_gathered_seen(map, bsdf, q, obs, scratch, |ph| {
        in_sight(geometry, prims, (q.p, q.n), ph)
    })
}
