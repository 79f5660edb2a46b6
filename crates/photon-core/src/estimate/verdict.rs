//! The gather sphere photon by photon, for the debugger: what an estimate made of every photon
//! near its point (used, from behind, behind a wall, normal disagrees, other kind, outside the
//! radius), by the estimate's own rules.

use super::{GatherQuery, gather_adapted, sight};
use crate::kdtree::NearestPhotons;
use crate::photon::{PhotonMap, encode_normal_code};
use glam::Vec3;

/// What an estimate made of one photon near the query point: the gather sphere's colours.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Verdict {
    /// Among the k nearest admitted photons and arriving from the front: its power counts.
    Used,
    /// Among the k nearest but arriving from behind the surface: counted in k, adds nothing.
    WrongSide,
    /// Among the k nearest, but a surface crosses the line from the point to it (the
    /// visibility test, [`sight`]): light from beyond a wall, counted in k, adds nothing.
    BehindWall,
    /// Inside the search radius, but its stored normal disagrees (rejected by the corner fix).
    NormalDisagrees,
    /// Of a path kind this estimate does not use (direct photons, for the indirect estimate).
    OtherKind,
    /// Admitted, but farther than the k-th nearest: outside the gather radius.
    OutsideRadius,
}

impl Verdict {
    /// Every verdict, in the order the debugger lists them.
    pub const ALL: [Verdict; 6] = [
        Verdict::Used,
        Verdict::WrongSide,
        Verdict::BehindWall,
        Verdict::NormalDisagrees,
        Verdict::OtherKind,
        Verdict::OutsideRadius,
    ];

    /// A short label.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Used => "used",
            Verdict::WrongSide => "wrong side",
            Verdict::BehindWall => "behind a wall",
            Verdict::NormalDisagrees => "normal disagrees",
            Verdict::OtherKind => "other path kind",
            Verdict::OutsideRadius => "outside radius",
        }
    }
}

/// One photon near a query and what the estimate made of it.
#[derive(Clone, Copy, Debug)]
pub struct SpherePhoton {
    /// Where it is stored.
    pub position: Vec3,
    /// Its index in the map (see [`PhotonMap::photon`]).
    pub index: u32,
    /// Squared distance to the query point.
    pub d2: f32,
    /// Why it was or was not used.
    pub verdict: Verdict,
}

/// The gather sphere of one estimate, photon by photon, with the estimate's own rules.
#[derive(Clone, Debug, Default)]
pub struct GatherSphere {
    /// The query point.
    pub center: Vec3,
    /// The query normal.
    pub normal: Vec3,
    /// The gather radius: distance to the k-th nearest admitted photon, or the largest radius
    /// when fewer than k were found.
    pub radius: f32,
    /// The largest radius the search may use.
    pub max_radius: f32,
    /// Every photon within `extent` of the query point, with its verdict.
    pub photons: Vec<SpherePhoton>,
    /// How far around the query point photons were listed.
    pub extent: f32,
}

impl GatherSphere {
    /// How many photons got verdict `v`.
    pub fn count(&self, v: Verdict) -> usize {
        self.photons.iter().filter(|p| p.verdict == v).count()
    }
}

/// Classifies every photon within `extent_d2` of `q.p`: the same gather as
/// [`estimate_radiance`](super::estimate_radiance) (the k nearest admitted photons of the wanted kind), then each nearby
/// photon's verdict by the same rules the estimate applies.
pub fn classify_gather(map: &PhotonMap, q: &GatherQuery, extent_d2: f32) -> GatherSphere {
    classify_gather_in_sight(map, q, extent_d2, None)
}

/// [`classify_gather`] with the visibility test made where `sight` is given, as the eye pass
/// makes it ([`sight::estimate_radiance_in_sight`]): used photons it hides are
/// [`Verdict::BehindWall`].
pub fn classify_gather_in_sight(
    map: &PhotonMap,
    q: &GatherQuery,
    extent_d2: f32,
    sight: Option<sight::Sight<'_>>,
) -> GatherSphere {
    let mut scratch = NearestPhotons::new(q.k);
    gather_adapted(map, q, &mut scratch);
    let r2 = if scratch.is_empty() {
        q.max_d2
    } else {
        scratch.gather_r2(q.max_d2)
    };
    let walls = sight.map(|s| (s, sight::Blockers::near(s, q, r2.sqrt())));
    let mut used: Vec<u32> = scratch.found_unsorted.iter().map(|f| f.index).collect();
    used.sort_unstable();
    let code = encode_normal_code(q.n);
    let mut photons = Vec::new();
    for part in &map.parts {
        part.tree.locate_in_radius(q.p, extent_d2, |i, d2| {
            let ph = part.tree.photon(i as usize);
            let index = part.offset + i;
            // ANCHOR: verdict
            let verdict = if q.kind.is_some_and(|k| k != part.kind) {
                Verdict::OtherKind
            } else if q.admit_coded(&ph, code).is_err() {
                Verdict::NormalDisagrees
            } else if used.binary_search(&index).is_err() {
                Verdict::OutsideRadius
            } else if !ph.arrives_from_front(q.n) {
                Verdict::WrongSide
            } else if walls
                .as_ref()
                .is_some_and(|(s, b)| !b.sees(s.geometry, q, &ph))
            {
                Verdict::BehindWall
            } else {
                Verdict::Used
            };
            // ANCHOR_END: verdict
            photons.push(SpherePhoton {
                position: ph.pos(),
                index,
                d2,
                verdict,
            });
        });
    }
    photons.sort_by(|a, b| a.d2.total_cmp(&b.d2).then(a.index.cmp(&b.index)));
    GatherSphere {
        center: q.p,
        normal: q.n,
        radius: r2.sqrt(),
        max_radius: q.max_d2.sqrt(),
        photons,
        extent: extent_d2.sqrt(),
    }
}
