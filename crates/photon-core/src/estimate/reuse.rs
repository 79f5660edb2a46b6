//! Exact gather reuse: one wider search serves the estimates of nearby points.
//!
//! The samples of a pixel, and the pixels next to it, shade points a fraction of a gather radius
//! apart, and each asks the kd-tree for nearly the same k photons. A [`GatherCache`] keeps lists
//! of every photon within a reach `R` of a centre `c` (one radius search each). For a query
//! point `p` at distance `e < R` from `c`, every photon *not* in a list lies at least `R − e`
//! from `p`; so if the k-th nearest admitted candidate is closer than that, the k nearest of the
//! whole map are exactly the k nearest candidates, and if fewer than k candidates lie within the
//! maximum radius while `R − e` exceeds it, so do all the map's. Otherwise a list is made
//! around `p`.
//!
//! For the plain estimate (no filter, sphere, no corner fix), which is the default, a list also
//! keeps its photons ring by ring around the centre with the running sum of their power: the
//! query's k nearest are then all of the inner rings (counted by one sum) plus a selection
//! from a thin shell of rings measured one by one (`List::estimate`).
//!
//! Because the power sum is exact ([`super::sum`]), an estimate is the plain search's, bit for
//! bit, however its photons were found (`reuse_gives_the_plain_gather` checks it over every
//! gather option). Floating-point distances carry a relative error below 10⁻⁶; every test
//! keeps a margin of 10⁻⁵ R.

use super::GatherQuery;
use super::sum::{PowerSum, UnitSum};
use crate::bsdf::Bsdf;
use crate::kdtree::{Nearest, NearestPhotons};
use crate::math::Rgb;
use crate::photon::{PathKind, PhotonMap, encode_normal_code};
use crate::scene::{FilterKind, GatherShape};
use glam::Vec3;

#[path = "reuse_sums.rs"]
mod sums;

/// The reach beyond the gather radius at the centre: larger serves more queries from one list
/// but makes each list dearer to build and every query test more candidates. Render bench
/// (cornell-glass, 512², 4 spp, 2 threads), seconds: 0.1: 2.87, 0.2: 2.31, 0.3: 2.19,
/// 0.6: 2.39 (the book's "Making it fast").
const MARGIN: f32 = 0.3;

/// Rings of equal area the list is stored in (see [`List::fill`], [`ring_of`]).
const RINGS: usize = 64;

/// `RINGS / reach²`: a squared distance times this is its ring's index ([`ring_of`]).
#[inline]
fn ring_scale(reach: f32) -> f32 {
    RINGS as f32 / (reach * reach)
}

/// The ring of a candidate at squared distance `d2` from the centre, with `per_area` =
/// [`ring_scale`]: rings of equal area, ring j holding `j ≤ d2 · RINGS / reach² < j + 1`.
/// Equal area rather than equal width needs no square root per candidate, and makes the
/// rings thinnest toward the reach, where the gather radii of nearby queries lie (at 0.77 of
/// the reach a ring is 1 % of it wide, against 1.6 % for equal widths): fewer candidates to
/// measure one by one. A float product is monotone in `d2`, so `d2 < d2'` never puts `d2` in
/// a later ring: the ring tests of [`List::estimate`] hold with rounding.
#[inline]
fn ring_of(d2: f32, per_area: f32) -> usize {
    // `as` saturates (a NaN becomes 0); candidates lie within the reach, so only rounding
    // at the very edge reaches RINGS.
    ((d2 * per_area) as u32).min(RINGS as u32 - 1) as usize
}

/// Relative slack on the reuse test for floating-point rounding of the distances.
const SLACK: f32 = 1e-5;

/// Whether `q` asks the plain estimate the running sums work out: no filter, the sphere, no
/// corner fix, no boundary correction, a fixed k.
fn plain_estimate(q: &GatherQuery) -> bool {
    q.filter == FilterKind::None
        && q.shape == GatherShape::Sphere
        && q.normal_cos.is_none()
        && !q.boundary
        && q.adaptive.is_none()
}

/// The query parameters a candidate list is valid for (besides the point and the normal).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Key {
    /// Which map (its address: one render's maps do not move).
    map: usize,
    kind: Option<PathKind>,
    max_d2: u32,
    /// k: a list's ring of the centre's k-th nearest is for this k.
    k: usize,
}

impl Key {
    fn of(map: &PhotonMap, q: &GatherQuery) -> Self {
        Key {
            map: map as *const PhotonMap as usize,
            kind: q.kind,
            max_d2: q.max_d2.to_bits(),
            k: q.k,
        }
    }
}

/// How many lists a thread keeps per estimate. A glass pixel's samples alternate between the
/// reflected and the refracted point, each far from the other: with one list every sample
/// would rebuild it.
const LISTS: usize = 4;

/// Candidate lists of the photons near recent queries, for serving the k-nearest queries of
/// points near them (see the module text).
///
/// Per thread and per estimate kind; the eye pass makes a fresh one for every tile, like the
/// radius hint, so what a pixel gets never depends on which thread rendered its neighbours.
#[derive(Clone, Debug)]
pub struct GatherCache {
    lists: [List; LISTS],
    /// When each list last served (`clock` ticks once per query); the oldest is rebuilt.
    used: [u64; LISTS],
    clock: u64,
    /// Queries each replaced list served, averaged over the last few (weight 1/4 each).
    payoff: f32,
    /// Queries left that go to the tree without trying a list ([`GatherCache::bypass`]).
    skip: u32,
}

impl Default for GatherCache {
    fn default() -> Self {
        Self {
            lists: Default::default(),
            used: [0; LISTS],
            clock: 0,
            payoff: PAYOFF_START,
            skip: 0,
        }
    }
}

/// Queries a list must serve to pay for itself: building one costs about what two searches
/// of the tree do. Where neighbouring queries are far apart beside the gather radius (a 256²
/// image at one sample per pixel: 1.2 per list), lists cost more than they save (0.33 s
/// against 0.22 s for that eye pass); at 4 or 16 samples per pixel they serve 4.3 each and
/// the eye pass is 1.36× faster with them.
const BREAK_EVEN: f32 = 2.0;
/// The average a cache starts with, and restarts with after a bypass: a little above
/// [`BREAK_EVEN`], so that three poor lists in a row are enough to turn lists off again.
const PAYOFF_START: f32 = 3.0;
/// Queries sent straight to the tree once lists have not paid, before trying lists again
/// (the picture can change within a tile: a wall seen edge-on, then face-on).
const SKIP: u32 = 256;

impl GatherCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// True if this query should search the tree without trying a list: the lists replaced
    /// lately served fewer than `BREAK_EVEN` (2) queries each. Either way the estimate is the
    /// same, bit for bit; this only chooses the faster way to it.
    pub fn bypass(&mut self) -> bool {
        if self.skip == 0 {
            return false;
        }
        self.skip -= 1;
        if self.skip == 0 {
            self.payoff = PAYOFF_START;
        }
        true
    }

    /// The list to rebuild: the oldest, with what it served counted into the payoff.
    fn replace(&mut self) -> usize {
        let i = self.oldest();
        let l = &self.lists[i];
        if l.key.is_some() {
            let uses = (l.served + l.estimated - l.uses_at_fill) as f32;
            self.payoff = 0.75 * self.payoff + 0.25 * uses;
            if self.payoff < BREAK_EVEN {
                self.skip = SKIP;
            }
        }
        i
    }

    /// Queries served from a list, estimates worked out from the running sums, lists built.
    pub fn counts(&self) -> (u64, u64, u64) {
        self.lists.iter().fold((0, 0, 0), |(s, e, b), l| {
            (s + l.served, e + l.estimated, b + l.built)
        })
    }

    /// The list nearest `p` made for queries like `key` that reaches past `p`.
    fn nearest(&self, key: Key, p: Vec3) -> Option<usize> {
        let mut best: Option<(usize, f32)> = None;
        for (i, l) in self.lists.iter().enumerate() {
            if l.key == Some(key) {
                let e = l.center.distance(p);
                if e < l.reach && best.is_none_or(|(_, b)| e < b) {
                    best = Some((i, e));
                }
            }
        }
        best.map(|(i, _)| i)
    }

    /// The list unused longest: the one a new list replaces.
    fn oldest(&self) -> usize {
        (0..LISTS).min_by_key(|&i| self.used[i]).unwrap_or(0)
    }

    fn touch(&mut self, i: usize) {
        self.clock += 1;
        self.used[i] = self.clock;
    }

    /// The k nearest admitted photons for `q` into `scratch`, from a list if it provably holds
    /// them, else by a new list around `q.p` (or, where no list can hold them, the tree).
    /// `hint` is the radius guess of [`super::gather_with_hint`], updated the same way.
    pub fn gather(
        &mut self,
        map: &PhotonMap,
        q: &GatherQuery,
        scratch: &mut NearestPhotons,
        hint: &mut f32,
    ) {
        let key = Key::of(map, q);
        let served = self
            .nearest(key, q.p)
            .filter(|&i| self.lists[i].serve(map, q, scratch));
        let i = served.unwrap_or_else(|| {
            let oldest = self.replace();
            self.lists[oldest].rebuild(map, q, key, scratch, hint, false);
            oldest
        });
        self.touch(i);
        *hint = super::next_hint(scratch, q.max_d2);
    }

    /// The estimate of `q` worked out from a list's running sums (`List::estimate`) where
    /// `q` asks the plain estimate (making a new list around `q.p` if none near it can), or
    /// `None` with `q`'s k nearest photons gathered into `scratch` ([`GatherCache::gather`]).
    pub fn estimate(
        &mut self,
        map: &PhotonMap,
        bsdf: &Bsdf,
        q: &GatherQuery,
        scratch: &mut NearestPhotons,
        hint: &mut f32,
    ) -> Option<Rgb> {
        if !plain_estimate(q) {
            self.gather(map, q, scratch, hint);
            return None;
        }
        let key = Key::of(map, q);
        // Nearest first: the shell to measure is thinnest there.
        let mut order = [(f32::INFINITY, 0usize); LISTS];
        for (i, l) in self.lists.iter().enumerate() {
            if l.key == Some(key) && l.normal == q.n {
                order[i] = (l.center.distance(q.p), i);
            }
        }
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        for (e, i) in order {
            if e == f32::INFINITY {
                break;
            }
            if let Some(value) = self.lists[i].estimate(map, bsdf, q, key, hint) {
                self.touch(i);
                return Some(value);
            }
        }
        // Where the nearest list has no running sums (fewer than k photons within the
        // maximum radius there, as in a caustic map away from its caustics), a new list would
        // not have them either: gather.
        if let Some(i) = self.nearest(key, q.p)
            && self.lists[i].kth_ring.is_none()
            && !self.lists[i].sparse
        {
            self.gather(map, q, scratch, hint);
            return None;
        }
        // None near enough: a new list here serves this query and its neighbours'.
        let i = self.replace();
        self.touch(i);
        scratch.reset(q.k);
        let list = &mut self.lists[i];
        list.rebuild(map, q, key, scratch, hint, true);
        if let Some(value) = list.estimate(map, bsdf, q, key, hint) {
            return Some(value);
        }
        // The running sums do not apply here (fewer than k photons within the maximum
        // radius, say): the photons themselves.
        if scratch.is_empty() && !list.serve(map, q, scratch) {
            super::gather_with_hint(map, q, &crate::observe::NoObserver, scratch, hint);
        }
        *hint = super::next_hint(scratch, q.max_d2);
        None
    }
}

/// Every photon within a reach of a centre, nearest first.
#[derive(Clone, Debug, Default)]
struct List {
    key: Option<Key>,
    center: Vec3,
    /// Every photon of the wanted kind within this distance of `center` is listed.
    reach: f32,
    /// The gather radius at the centre (a first guess of a nearby query's).
    radius: f32,
    xs: Vec<f32>,
    ys: Vec<f32>,
    zs: Vec<f32>,
    index: Vec<u32>,
    /// Each candidate's power as RGBE bytes where it arrives from the front of the surface
    /// with normal `normal`, zero mantissas where not (lists made for a plain estimate only):
    /// what the running-sum estimates add, without going back to the map.
    power: Vec<[u8; 4]>,
    /// `ring_start[j]`: the first candidate of ring j (candidates are stored ring by ring);
    /// `ring_start[RINGS]` their number.
    ring_start: Vec<u32>,
    /// `ring_power[j]`: the summed power of the candidates in rings below j that arrive from
    /// the front of the surface with normal `normal` (lists made for a plain estimate only).
    ring_power: Vec<PowerSum>,
    /// The ring holding the centre's k-th nearest photon, when the running sums apply.
    kth_ring: Option<usize>,
    /// True if the list holds every photon within the maximum radius of its centre (the
    /// running sums of [`List::estimate_sparse`] apply).
    sparse: bool,
    /// The normal of the query the list was made for.
    normal: Vec3,
    /// The radius search's photons and rings while filling.
    found: Vec<(u32, u8)>,
    /// The shell's sort keys while estimating: squared distance above, place in the list below.
    shell: Vec<u64>,
    /// Squared distances of the current query, one per candidate.
    d2: Vec<f32>,
    served: u64,
    estimated: u64,
    built: u64,
    /// `served + estimated` when last filled: what it served since is the difference.
    uses_at_fill: u64,
}

impl List {
    /// A new list around `q.p`: first with the reach the radius hint suggests, served at once
    /// (or, with `sums_suffice`, holding the k nearest at its centre for the running sums; then
    /// `scratch` is left empty); if that list is too
    /// short, the tree's own search into `scratch` and then a list around its radius.
    fn rebuild(
        &mut self,
        map: &PhotonMap,
        q: &GatherQuery,
        key: Key,
        scratch: &mut NearestPhotons,
        hint: &mut f32,
        sums_suffice: bool,
    ) {
        let max_r = q.max_d2.sqrt();
        if *hint > 0.0 && *hint < q.max_d2 {
            // The hint is 1.21 × the last query's r²: that radius, plus the margin.
            let r = (*hint / super::HINT_GROWTH).sqrt();
            self.fill(map, q, key, r * (1.0 + MARGIN), r);
            if (sums_suffice && (self.kth_ring.is_some() || self.sparse))
                || self.serve(map, q, scratch)
            {
                return;
            }
        } else if sums_suffice && *hint >= q.max_d2 {
            // The last query found fewer than k photons within the maximum radius (a caustic
            // map away from its caustics), and so most likely does this one: a list reaching
            // past the maximum radius has the sparse sums ([`List::estimate_sparse`]), with no
            // search of the tree first to learn the radius (half of all the caustic map's
            // searches went there).
            self.fill(map, q, key, max_r * (1.0 + MARGIN), max_r);
            return;
        }
        super::gather_with_hint(map, q, &crate::observe::NoObserver, scratch, hint);
        let r = if scratch.is_full() {
            scratch.max_d2().sqrt()
        } else {
            max_r
        };
        self.fill(map, q, key, r * (1.0 + MARGIN), r);
    }

    /// Lists every photon of `q`'s kind within `reach` of `q.p`, ring by ring around it, and
    /// when `q` asks the plain estimate, the running sums for [`GatherCache::estimate`].
    ///
    /// Rings of equal area ([`ring_of`]), not a sort by distance: a counting sort into
    /// [`RINGS`] rings is linear, and the estimate needs only to know which photons are surely
    /// inside or surely outside its radius, which whole rings tell; a full sort of the list
    /// took half of all the instructions of building it (callgrind).
    fn fill(&mut self, map: &PhotonMap, q: &GatherQuery, key: Key, reach: f32, radius: f32) {
        self.built += 1;
        self.uses_at_fill = self.served + self.estimated;
        self.key = Some(key);
        self.center = q.p;
        self.reach = reach;
        self.radius = radius;
        self.found.clear();
        let mut count = [0u32; RINGS + 1];
        let per_area = ring_scale(reach);
        for part in &map.parts {
            if q.kind.is_none_or(|k| k == part.kind) {
                part.tree.locate_in_radius(q.p, reach * reach, |i, d2| {
                    let ring = ring_of(d2, per_area);
                    count[ring + 1] += 1;
                    self.found.push((i + part.offset, ring as u8));
                });
            }
        }
        for j in 0..RINGS {
            count[j + 1] += count[j];
        }
        self.ring_start.clear();
        self.ring_start.extend_from_slice(&count);
        let n = self.found.len();
        self.xs.resize(n, 0.0);
        self.ys.resize(n, 0.0);
        self.zs.resize(n, 0.0);
        self.index.resize(n, 0);
        let plain = plain_estimate(q);
        let top = map.max_exponent();
        // A photon from behind adds nothing; its exponent is the top's, inside every window.
        let behind = [0, 0, 0, top];
        self.power.resize(n, behind);
        let mut unit = [UnitSum::new(top); RINGS + 1];
        let mut next = count;
        for &(index, ring) in &self.found {
            let ring = ring as usize;
            let at = next[ring] as usize;
            next[ring] += 1;
            let ph = map.photon(index);
            self.xs[at] = ph.position[0];
            self.ys[at] = ph.position[1];
            self.zs[at] = ph.position[2];
            self.index[at] = index;
            if plain && ph.arrives_from_front(q.n) {
                unit[ring + 1].add(&ph);
                self.power[at] = ph.power_rgbe();
            } else {
                self.power[at] = behind;
            }
        }
        let mut ring_power = [PowerSum::new(top); RINGS + 1];
        if plain {
            let mut exact = true;
            for (sum, u) in ring_power.iter_mut().zip(&unit) {
                match u.exact() {
                    Some(e) => *sum = e,
                    None => exact = false,
                }
            }
            if !exact {
                ring_power = [PowerSum::new(top); RINGS + 1];
                // A photon outside the unit sums' window: the 128-bit sums, ring by ring.
                for j in 0..RINGS {
                    let ring = count[j] as usize..count[j + 1] as usize;
                    for &rgbe in &self.power[ring] {
                        ring_power[j + 1].add_rgbe(rgbe, 1.0);
                    }
                }
            }
        }
        for j in 0..RINGS {
            let below = ring_power[j];
            ring_power[j + 1].add_sum(&below);
        }
        self.ring_power.clear();
        self.ring_power.extend_from_slice(&ring_power);
        // The ring of the centre's k-th nearest, when the list holds the k nearest there (not
        // in the last ring: that one may be cut by the reach).
        self.kth_ring = (plain && q.k >= 1 && n >= q.k)
            .then(|| (0..RINGS).find(|&j| count[j + 1] as usize >= q.k))
            .flatten()
            .filter(|&j| j + 1 < RINGS);
        self.sparse = plain && reach * reach > q.max_d2;
        self.normal = q.n;
    }

    /// Serves `q` from the list if it provably holds `q`'s k nearest; false if not.
    fn serve(&mut self, map: &PhotonMap, q: &GatherQuery, scratch: &mut NearestPhotons) -> bool {
        let e = self.center.distance(q.p);
        // Photons not listed lie at least this far from q.p.
        let unlisted = self.reach - e - SLACK * self.reach;
        // (NaN, from a non-finite point, fails too.)
        if unlisted.is_nan() || unlisted <= 0.0 {
            return false;
        }
        self.distances(q);
        // First only the candidates inside the centre's radius grown by e (most of the k
        // nearest are there); all of them if that finds fewer than k.
        let guess = (self.radius + e) * (1.0 + SLACK);
        for bound in [guess * guess, f32::INFINITY] {
            self.select(map, q, scratch, bound);
            if scratch.is_full() || bound == f32::INFINITY || guess * guess >= q.max_d2 {
                break;
            }
        }
        let ok = if scratch.is_full() {
            scratch.max_d2() < unlisted * unlisted
        } else {
            q.max_d2 < unlisted * unlisted
        };
        if ok {
            self.served += 1;
        }
        ok
    }

    /// Squared distances from `q.p` to every candidate, in the query's metric before the
    /// disc's flattening (the arithmetic of the tree search: `(Δx² + Δy²) + Δz²`, bit for bit).
    fn distances(&mut self, q: &GatherQuery) {
        let n = self.index.len();
        self.d2.resize(n, 0.0);
        let (xs, ys, zs) = (&self.xs[..n], &self.ys[..n], &self.zs[..n]);
        for (i, d2) in self.d2.iter_mut().enumerate() {
            let (dx, dy, dz) = (xs[i] - q.p.x, ys[i] - q.p.y, zs[i] - q.p.z);
            *d2 = dx * dx + dy * dy + dz * dz;
        }
    }

    /// The k nearest admitted candidates closer than `sqrt(bound)` into `scratch`, with the
    /// tree search's rules (maximum radius, disc flattening, corner fix).
    fn select(&self, map: &PhotonMap, q: &GatherQuery, scratch: &mut NearestPhotons, bound: f32) {
        scratch.start(q.k, bound);
        let code = encode_normal_code(q.n);
        let stretch = q.stretch();
        let mut r2 = bound.min(q.max_d2);
        for (i, &d2) in self.d2.iter().enumerate() {
            if d2 >= r2 {
                continue;
            }
            let d2 = match stretch {
                None => d2,
                Some((n, s)) => {
                    let pos = Vec3::new(self.xs[i], self.ys[i], self.zs[i]);
                    let off = (pos - q.p).dot(n);
                    let d2 = d2 + s * off * off;
                    if d2 >= r2 {
                        continue;
                    }
                    d2
                }
            };
            let index = self.index[i];
            if q.normal_cos.is_some() && q.admit_coded(&map.photon(index), code).is_err() {
                continue;
            }
            r2 = scratch.push(Nearest { d2, index }).min(r2);
        }
        scratch.select();
    }
}
