//! Locate: the k nearest photons within a maximum radius, and all photons within a radius.
//!
//! Depth-first with an explicit stack, near child first; the max-heap of the k best so far
//! shrinks the search radius as it fills (Jensen's `locate_photons`, without recursion).

use super::BUCKET;
use super::KdTree;
use super::balance::left_subtree_size;
use crate::observe::{Observer, Rejection};
use crate::photon::Photon;
use glam::Vec3;

/// One found photon: squared distance and index in the tree (plus the part offset).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    /// Squared distance to the query point.
    pub d2: f32,
    /// The photon's index in the tree ([`KdTree::photon`]), counted map-wide with its part's
    /// offset.
    pub index: u32,
}

impl Nearest {
    /// The order of nearness, by distance then index, as one integer: a distance is never
    /// negative (a sum of squares), and a non-negative float's bits order as its value. One
    /// integer comparison instead of a float comparison and a tie test made the selection
    /// of the k nearest (a sixth of a render's instructions) cheaper.
    #[inline]
    pub fn order_key(&self) -> u64 {
        ((self.d2.to_bits() as u64) << 32) | self.index as u64
    }
}

/// The result of a k-nearest query; reuse one per thread to avoid allocation.
///
/// Candidates are appended to a buffer of up to 2k; when it is full, a selection keeps the k
/// nearest and their farthest distance becomes the search radius. This does what Jensen's
/// max-heap does (the radius shrinks as closer photons arrive) at O(1) amortised per candidate
/// instead of a sift-down of log k mispredicted branches; measured on 10⁶ photons, k = 100, it
/// made queries 1.6× faster (11.3 → 6.9 ms per 1000). After a query exactly the k nearest
/// (or all, if fewer) are held.
#[derive(Clone, Debug, Default)]
pub struct NearestPhotons {
    /// The photons found, in no particular order.
    pub found_unsorted: Vec<Nearest>,
    k: usize,
    /// The k-th smallest distance known so far (infinite until k candidates were selected).
    bound: f32,
}

impl NearestPhotons {
    /// An empty result for up to `k` photons.
    pub fn new(k: usize) -> Self {
        Self {
            found_unsorted: Vec::with_capacity(2 * k),
            k,
            bound: f32::INFINITY,
        }
    }

    /// Empties the result and sets its capacity to `k` photons.
    pub fn reset(&mut self, k: usize) {
        self.found_unsorted.clear();
        self.k = k;
        self.bound = f32::INFINITY;
    }

    /// True once k photons are held.
    pub fn is_full(&self) -> bool {
        self.found_unsorted.len() >= self.k
    }

    /// The largest squared distance held (the radius of the gather sphere after a query).
    pub fn max_d2(&self) -> f32 {
        self.found_unsorted.iter().fold(0.0, |m, n| m.max(n.d2))
    }

    /// The squared radius of the gather disc after a query with maximum `max_d2`: the k-th
    /// distance when k photons were found, else the whole maximum disc (using the farthest
    /// photon's distance then would overestimate the density).
    pub fn gather_r2(&self, max_d2: f32) -> f32 {
        if self.is_full() {
            self.max_d2()
        } else {
            max_d2
        }
    }

    /// Number of photons found.
    pub fn len(&self) -> usize {
        self.found_unsorted.len()
    }

    /// True if nothing was found.
    pub fn is_empty(&self) -> bool {
        self.found_unsorted.is_empty()
    }

    /// The found photons sorted by distance (allocates; for tests and the debugger).
    pub fn sorted(&self) -> Vec<Nearest> {
        let mut v = self.found_unsorted.clone();
        v.sort_by(|a, b| a.d2.total_cmp(&b.d2).then(a.index.cmp(&b.index)));
        v
    }

    /// Keeps only the first `m` found, as if the query had asked for `m` (so the gather radius
    /// becomes the farthest of them's distance): the m nearest, once a sort or a selection has
    /// put them first.
    pub fn keep_nearest_first(&mut self, m: usize) {
        if m < self.found_unsorted.len() {
            self.found_unsorted.truncate(m);
            self.k = m;
            self.bound = tie_inclusive(self.max_d2());
        }
    }

    /// Starts a search over a candidate list instead of the tree ([`crate::estimate::reuse`]):
    /// empty, for up to `k` photons, accepting only candidates closer than `sqrt(bound)`; the
    /// caller [`pushes`](Self::push) them and [`selects`](Self::select) at the end.
    pub(crate) fn start(&mut self, k: usize, bound: f32) {
        self.reset(k);
        self.bound = bound;
    }

    /// Adds a candidate (one the caller found closer than the current bound); returns the
    /// squared radius a closer candidate must now beat.
    #[inline]
    pub(crate) fn push(&mut self, n: Nearest) -> f32 {
        self.found_unsorted.push(n);
        if self.found_unsorted.len() >= 2 * self.k.max(1) {
            self.select();
        }
        self.bound
    }

    /// Keeps only the k nearest; just above their farthest distance becomes the bound ([`tie_inclusive`]).
    pub(crate) fn select(&mut self) {
        let k = self.k;
        let f = &mut self.found_unsorted;
        if k > 0 && f.len() > k {
            // The k-th in order is the farthest kept: the bound without another pass.
            let (_, kth, _) = f.select_nth_unstable_by_key(k - 1, Nearest::order_key);
            let kth = kth.d2;
            f.truncate(k);
            self.bound = tie_inclusive(kth);
        } else if f.len() == k {
            self.bound = tie_inclusive(f.iter().fold(0.0, |m, n| m.max(n.d2)));
        }
    }
}

/// The bound a candidate must be strictly nearer than once `kth` is the k-th distance held: the
/// next float above it, so a candidate exactly as far as the k-th still comes in and the
/// selection settles the tie by index. With the bound at `kth` itself, which of two equally far
/// photons a search keeps would depend on the order it met them, and a search of the same
/// photons in another order (a reused list, `estimate/reuse.rs`) could keep the other.
#[inline]
fn tie_inclusive(kth: f32) -> f32 {
    if kth.is_finite() {
        f32::from_bits(kth.to_bits() + 1)
    } else {
        kth
    }
}

/// Maximum depth of a left-balanced tree of up to 2⁶⁴ nodes, so the stack never overflows.
const STACK: usize = 64;

impl KdTree {
    /// Finds the `k` nearest photons to `p` closer than `sqrt(max_d2)` for which `filter`
    /// returns `Ok`, into `out`. Rejected photons do not count toward k.
    pub fn locate_nearest<O: Observer>(
        &self,
        p: Vec3,
        k: usize,
        max_d2: f32,
        filter: impl Fn(&Photon) -> Result<(), Rejection>,
        obs: &O,
        out: &mut NearestPhotons,
    ) {
        out.reset(k);
        self.locate_nearest_more(p, max_d2, None, filter, obs, out, 0);
    }

    /// Like [`KdTree::locate_nearest`] but keeps what `out` already holds (from another tree of
    /// the same map) and adds `index_offset` to the indices it stores and reports.
    ///
    /// `stretch = Some((n, s))` measures distance as `|Δ|² + s (Δ·n)²` (an ellipsoid flattened
    /// along `n`, the disc-shaped gather); the Euclidean pruning stays exact because this
    /// distance is never smaller than the Euclidean one.
    // The query's parts (point, radius, metric, filter, observer, output, offset) are each
    // needed by the traversal; bundling them would only rename them.
    #[allow(clippy::too_many_arguments)]
    pub fn locate_nearest_more<O: Observer>(
        &self,
        p: Vec3,
        max_d2: f32,
        stretch: Option<(Vec3, f32)>,
        filter: impl Fn(&Photon) -> Result<(), Rejection>,
        obs: &O,
        out: &mut NearestPhotons,
        index_offset: u32,
    ) {
        if out.k == 0 || self.is_empty() || max_d2.is_nan() || max_d2 <= 0.0 || !p.is_finite() {
            return;
        }
        let r2 = out.bound.min(max_d2);
        self.search(p, r2, index_offset, obs, |id, i, d2, r2| {
            let d2 = match stretch {
                None => d2,
                Some((n, s)) => {
                    let off = (self.nodes[i].pos() - p).dot(n);
                    let d2 = d2 + s * off * off;
                    if d2 >= r2 {
                        return r2;
                    }
                    d2
                }
            };
            match filter(&self.nodes[i]) {
                Ok(()) => {
                    let r2 = out.push(Nearest { d2, index: id }).min(r2);
                    observe!(obs.accept(id as usize, d2, r2));
                    r2
                }
                Err(reason) => {
                    observe!(obs.reject(id as usize, reason));
                    r2
                }
            }
        });
        out.select();
    }

    /// The traversal both queries share: depth-first, near child first, far children on an
    /// explicit stack. `inside(id, index, d2, r2)` is called for every photon closer than the
    /// current radius and returns the new (never larger) squared radius.
    // ANCHOR: locate
    fn search<O: Observer>(
        &self,
        p: Vec3,
        mut r2: f32,
        index_offset: u32,
        obs: &O,
        mut inside: impl FnMut(u32, usize, f32, f32) -> f32,
    ) {
        let nodes = &self.nodes[..];
        // Pending far subtrees: index range and the squared distance to their splitting plane.
        let mut stack = [(0u32, 0u32, 0f32); STACK];
        let mut sp = 0usize;
        let (mut lo, mut hi) = (0usize, nodes.len());
        loop {
            // Descend toward the query, testing each median and leaving far subtrees on the stack.
            while lo < hi {
                let n = hi - lo;
                if n <= BUCKET {
                    // A small subtree is one contiguous run: scan it instead of descending.
                    if O::ENABLED {
                        for (i, ph) in nodes[lo..hi].iter().enumerate() {
                            let d2 = ph.pos().distance_squared(p);
                            let id = (lo + i) as u32 + index_offset;
                            observe!(obs.visit(id as usize, d2));
                            if d2 < r2 {
                                r2 = inside(id, lo + i, d2, r2);
                            }
                        }
                    } else {
                        r2 = scan_bucket(&nodes[lo..hi], p, r2, |i, d2, r2| {
                            inside((lo + i) as u32 + index_offset, lo + i, d2, r2)
                        });
                    }
                    break;
                }
                let m = lo + left_subtree_size(n);
                let ph = &nodes[m];
                let d2 = ph.pos().distance_squared(p);
                let id = m as u32 + index_offset;
                observe!(obs.visit(id as usize, d2));
                if d2 < r2 {
                    r2 = inside(id, m, d2, r2);
                }
                let axis = ph.axis();
                let delta = p[axis] - ph.position[axis];
                let (near, far) = if delta < 0.0 {
                    ((lo, m), (m + 1, hi))
                } else {
                    ((m + 1, hi), (lo, m))
                };
                // Far subtrees already beyond the radius are never pushed; the radius can only
                // shrink, so the test is repeated when popping.
                if far.0 < far.1 {
                    if delta * delta < r2 {
                        stack[sp] = (far.0 as u32, far.1 as u32, delta * delta);
                        sp += 1;
                    } else {
                        observe!(obs.prune(
                            far.0 + index_offset as usize,
                            far.1 - far.0,
                            delta * delta,
                            r2
                        ));
                    }
                }
                (lo, hi) = near;
            }
            // Pop the next far subtree that can still hold a closer photon.
            loop {
                if sp == 0 {
                    return;
                }
                sp -= 1;
                let (f_lo, f_hi, plane_d2) = stack[sp];
                if plane_d2 < r2 {
                    (lo, hi) = (f_lo as usize, f_hi as usize);
                    break;
                }
                observe!(obs.prune(
                    f_lo as usize + index_offset as usize,
                    (f_hi - f_lo) as usize,
                    plane_d2,
                    r2
                ));
            }
        }
    }
    // ANCHOR_END: locate

    /// Calls `found(index, d2)` for every photon closer than `sqrt(r2)` to `p` (in tree order).
    pub fn locate_in_radius(&self, p: Vec3, r2: f32, mut found: impl FnMut(u32, f32)) {
        if self.is_empty() || r2.is_nan() || r2 <= 0.0 || !p.is_finite() {
            return;
        }
        self.search(p, r2, 0, &crate::observe::NoObserver, |id, _, d2, r2| {
            found(id, d2);
            r2
        });
    }

    /// Calls `found(index, t)` for every photon within `r` of the ray segment from `origin`
    /// along the unit `dir` to `t_max` whose projection `t` on the ray lies on the segment (a
    /// cylinder of radius r, no end caps): the photons of a beam radiance estimate. Each
    /// subtree's box (the tree's bounds cut by the splits above it) is entered only if the
    /// segment passes within it grown by r — a long diagonal segment's own bounding box would
    /// hold most of the tree.
    pub fn locate_near_segment(
        &self,
        origin: Vec3,
        dir: Vec3,
        t_max: f32,
        r: f32,
        mut found: impl FnMut(u32, f32),
    ) {
        let usable = |v: f32| v > 0.0 && v.is_finite();
        if self.is_empty() || !usable(r) || !usable(t_max) {
            return;
        }
        let r2 = r * r;
        let grow = Vec3::splat(r);
        let inv = dir.recip();
        // Slab test of the segment against a box grown by r.
        let crosses = |lo: Vec3, hi: Vec3| {
            let (a, b) = ((lo - grow - origin) * inv, (hi + grow - origin) * inv);
            let (near, far) = (a.min(b), a.max(b));
            let t0 = near.max_element().max(0.0);
            let t1 = far.min_element().min(t_max);
            // NaN (a zero direction component on the box's face) keeps the box: safe.
            t0 <= t1 || t0.is_nan() || t1.is_nan()
        };
        let nodes = &self.nodes[..];
        let mut test = |i: usize| {
            let v = nodes[i].pos() - origin;
            let t = v.dot(dir);
            if (0.0..=t_max).contains(&t) && (v - dir * t).length_squared() < r2 {
                found(i as u32, t);
            }
        };
        let mut stack: Vec<(usize, usize, Vec3, Vec3)> = Vec::with_capacity(64);
        if crosses(self.bounds.0, self.bounds.1) {
            stack.push((0, nodes.len(), self.bounds.0, self.bounds.1));
        }
        while let Some((lo, hi, bmin, bmax)) = stack.pop() {
            let n = hi - lo;
            if n == 0 {
                continue;
            }
            if n <= BUCKET {
                (lo..hi).for_each(&mut test);
                continue;
            }
            let m = lo + left_subtree_size(n);
            test(m);
            let axis = nodes[m].axis();
            let c = nodes[m].position[axis];
            let (mut left_max, mut right_min) = (bmax, bmin);
            left_max[axis] = c;
            right_min[axis] = c;
            if crosses(bmin, left_max) {
                stack.push((lo, m, bmin, left_max));
            }
            if crosses(right_min, bmax) {
                stack.push((m + 1, hi, right_min, bmax));
            }
        }
    }
}

/// The scan of a bucket, four photons at a time: their squared distances in one vector (the
/// same operations as `distance_squared`, so the same bits), then `inside(i, d2, r2)` for
/// each closer than the radius, in order, with the radius as it is then. The same calls as
/// the one-at-a-time loop, with one branch per four photons instead of one per photon
/// (most of a bucket lies outside the radius, and that branch mispredicted often).
#[inline]
fn scan_bucket(
    run: &[Photon],
    p: Vec3,
    mut r2: f32,
    mut inside: impl FnMut(usize, f32, f32) -> f32,
) -> f32 {
    use wide::f32x4;
    let (px, py, pz) = (f32x4::splat(p.x), f32x4::splat(p.y), f32x4::splat(p.z));
    let mut chunks = run.chunks_exact(4);
    let mut base = 0;
    for c in &mut chunks {
        let axis = |k: usize| {
            f32x4::from([
                c[0].position[k],
                c[1].position[k],
                c[2].position[k],
                c[3].position[k],
            ])
        };
        let (dx, dy, dz) = (axis(0) - px, axis(1) - py, axis(2) - pz);
        let d2 = dx * dx + dy * dy + dz * dz;
        let mut mask = d2.simd_lt(f32x4::splat(r2)).to_bitmask();
        if mask != 0 {
            let d2 = d2.to_array();
            while mask != 0 {
                let j = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                if d2[j] < r2 {
                    r2 = inside(base + j, d2[j], r2);
                }
            }
        }
        base += 4;
    }
    for (j, ph) in chunks.remainder().iter().enumerate() {
        let d2 = ph.pos().distance_squared(p);
        if d2 < r2 {
            r2 = inside(base + j, d2, r2);
        }
    }
    r2
}

#[cfg(test)]
mod segment_tests {
    use super::*;
    use crate::math::{Rgb, Rng};
    use crate::photon::{PathKind, Photon};

    /// The segment query finds exactly the photons a brute-force scan finds.
    #[test]
    fn segment_query_matches_brute_force() {
        let mut rng = Rng::stream(3, 1, 4);
        let photons: Vec<Photon> = (0..20_000)
            .map(|_| {
                let p = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
                Photon::new(p, Rgb::ONE, Vec3::Z, Vec3::Z, PathKind::Caustic, 1)
            })
            .collect();
        let tree = KdTree::balance(photons, &crate::observe::NoObserver);
        for _ in 0..20 {
            let origin = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 3.0 - 1.5;
            let dir = (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) - 0.5).normalize();
            let (t_max, r) = (0.5 + 2.0 * rng.next_f32(), 0.02 + 0.1 * rng.next_f32());
            let mut got = Vec::new();
            tree.locate_near_segment(origin, dir, t_max, r, |i, _| got.push(i));
            got.sort_unstable();
            let want: Vec<u32> = (0..tree.len())
                .filter(|&i| {
                    let v = tree.photon(i).pos() - origin;
                    let t = v.dot(dir);
                    (0.0..=t_max).contains(&t) && (v - dir * t).length_squared() < r * r
                })
                .map(|i| i as u32)
                .collect();
            assert_eq!(got, want);
        }
    }
}
