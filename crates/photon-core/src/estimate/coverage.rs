//! Boundary correction: how much of the gather disc the found photons cover.

use super::{GatherQuery, filter};
use crate::kdtree::NearestPhotons;
use crate::math::Frame;
use crate::photon::PhotonMap;

/// Angular sectors of the boundary correction.
pub(super) const SECTORS: usize = 32;

/// Which of the 32 wedges of 11.25° around the origin `(x, y)` lies in, by comparisons only (an
/// `atan2` per photon made the estimate 60 % slower): the quadrant from the signs, the octant
/// from |x| against |y|, then the wedge within it from the tangents of 11.25°, 22.5° and
/// 33.75°. Wedges are numbered in no angular order, which coverage does not need.
#[inline]
pub(super) fn sector(x: f32, y: f32) -> usize {
    const T1: f32 = 0.198_912_37; // tan 11.25°
    const T2: f32 = 0.414_213_57; // tan 22.5°
    const T3: f32 = 0.668_178_6; // tan 33.75°
    let quadrant = (usize::from(x < 0.0) << 1) | usize::from(y < 0.0);
    let (ax, ay) = (x.abs(), y.abs());
    let (octant, lo, hi) = if ay <= ax { (0, ay, ax) } else { (1, ax, ay) };
    let wedge = if lo < T2 * hi {
        usize::from(lo >= T1 * hi)
    } else {
        2 + usize::from(lo >= T3 * hi)
    };
    (quadrant * 2 + octant) * 4 + wedge
}

/// The fraction of the gather disc the found photons cover, for the boundary correction.
///
/// Near a free edge (a table's rim) or, with the corner fix, a concave edge (the photons on
/// the other wall excluded) part of the disc of radius r holds no surface, and dividing by the
/// whole πr² darkens the estimate: a point on an edge gets half its radiance. The photons found
/// show where the surface is: the disc is split into 32 wedges of 11.25° around the point (in
/// the tangent plane), and each wedge counts for the part of it its photons reach. Photons
/// spread evenly over a wedge of radius R have ρ² uniform in [0, R²], and the farthest of n lies
/// at R² n / (n + 1) on average, so ρ²_max (n + 1) / n estimates R² without bias; the k-th
/// photon, which sets r and so lies at r by construction, is left out. Measured on an evenly
/// covered plane (k = 200; `coverage_follows_edges_and_corners`): within 2 % of the exact area
/// from an edge's line to beyond r and 5 % near a right-angled corner, except within r/10 of its
/// apex (14 % over: the two wedges the edges cut there count whole); 16 wedges that counted
/// any wedge with a photon beyond r/2 as whole were 15–40 % off between r/2 and r. Whole wedges are
/// not capped at 1, so an open surface averages 1: capping made interiors 3 % bright. With a
/// filter each wedge counts for its share of the filter's weight ([`filter::weight_within`]),
/// not of the area: the photons the filter favours sit near the point.
///
/// Only photons the estimate `counts` (by their index among those found) outline the
/// surface: one hidden behind a wall (the visibility test) or arriving from behind lies where
/// this side's light cannot, so beside a thin wall the disc's far part is left out as at an
/// edge. And a wedge can be empty only
/// because few photons were found: of n photons spread over a whole disc, a wedge holds one
/// with probability `1 − (31/32)^n`, so the open disc's expected coverage is that, not 1. The
/// sum is divided by it, which keeps an open surface at 1 on average for every n; and below
/// 64 counted photons the correction fades out (none below 32), where too few are found to
/// show an edge (where the search's largest radius caught two photons, the coverage was a
/// sixteenth: the estimate came out 16 × too bright, door-ajar's image 3.3 ×).
pub fn covered_fraction(
    map: &PhotonMap,
    q: &GatherQuery,
    scratch: &NearestPhotons,
    r2: f32,
    counts: impl Fn(usize, &crate::photon::Photon) -> bool,
) -> f32 {
    let frame = Frame::from_normal(q.n);
    let mut count = [0u32; SECTORS];
    let mut far = [0f32; SECTORS];
    let mut off_plane = [false; SECTORS];
    let full = scratch.is_full();
    let mut skipped = false;
    let mut used = 0i32;
    for (i, found) in scratch.found_unsorted.iter().enumerate() {
        if full && !skipped && found.d2 >= r2 {
            skipped = true;
            continue;
        }
        let ph = map.photon(found.index);
        if !counts(i, &ph) {
            continue;
        }
        used += 1;
        let d = frame.to_local(ph.pos() - q.p);
        let i = sector(d.x, d.y);
        count[i] += 1;
        far[i] = far[i].max(d.x * d.x + d.y * d.y);
        // A photon well off the tangent plane (on the other wall of a corner, when the corner
        // fix does not exclude it) lies on surface the disc does not picture: its wedge counts
        // whole, so without the corner fix a corner keeps the plain sphere's estimate.
        off_plane[i] |= d.z * d.z * 16.0 > r2;
    }
    let mut covered = 0.0f32;
    for i in 0..SECTORS {
        covered += if off_plane[i] {
            1.0
        } else if count[i] > 0 {
            let n = count[i] as f32;
            filter::weight_within(q.filter, far[i] * (n + 1.0) / (n * r2))
        } else {
            0.0
        };
    }
    // Below a wedge's worth of photons per wedge the coverage says little of the surface and
    // much of chance (an estimate divides by it: an open disc's 1 / coverage averages 1.07 at
    // n = 8, 1.02 at 32, 1.01 at 64, simulated): the correction fades in from n = 32 to 64.
    let trust = (used as f32 / SECTORS as f32 - 1.0).clamp(0.0, 1.0);
    if trust == 0.0 {
        return 1.0;
    }
    // What an open disc's `used` photons would cover on average (see above).
    let open = 1.0 - (1.0 - 1.0 / SECTORS as f32).powi(used);
    // An estimate always has at least its own photons' wedge; a disc never more than twice
    // over (photons off the tangent plane of a curved surface may project beyond r).
    let cover = (covered / (SECTORS as f32 * open)).clamp(1.0 / SECTORS as f32, 2.0);
    1.0 + (cover - 1.0) * trust
}
