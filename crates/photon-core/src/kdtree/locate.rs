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
    /// Index into [`KdTree::photons`].
    pub index: u32,
}

/// The bounded max-heap of a k-nearest query; reuse one per thread to avoid allocation.
#[derive(Clone, Debug, Default)]
pub struct NearestPhotons {
    /// The found photons: a binary max-heap on `d2` once k are held, else in insertion order.
    pub heap_unsorted: Vec<Nearest>,
    k: usize,
}

impl NearestPhotons {
    /// An empty result for up to `k` photons.
    pub fn new(k: usize) -> Self {
        Self {
            heap_unsorted: Vec::with_capacity(k),
            k,
        }
    }

    /// Empties the result and sets its capacity to `k` photons.
    pub fn reset(&mut self, k: usize) {
        self.heap_unsorted.clear();
        self.k = k;
    }

    /// True once k photons are held.
    pub fn is_full(&self) -> bool {
        self.heap_unsorted.len() >= self.k
    }

    /// The largest squared distance held (the radius of the gather sphere).
    pub fn max_d2(&self) -> f32 {
        if self.is_full() {
            // A heap once full: the root is the farthest.
            self.heap_unsorted.first().map_or(0.0, |n| n.d2)
        } else {
            self.heap_unsorted.iter().fold(0.0, |m, n| m.max(n.d2))
        }
    }

    /// Number of photons found.
    pub fn len(&self) -> usize {
        self.heap_unsorted.len()
    }

    /// True if nothing was found.
    pub fn is_empty(&self) -> bool {
        self.heap_unsorted.is_empty()
    }

    /// The found photons sorted by distance (allocates; for tests and the debugger).
    pub fn sorted(&self) -> Vec<Nearest> {
        let mut v = self.heap_unsorted.clone();
        v.sort_by(|a, b| a.d2.total_cmp(&b.d2).then(a.index.cmp(&b.index)));
        v
    }

    /// Adds a photon. Until k are held they are only appended (the radius cannot shrink yet);
    /// the k-th append turns the array into a max-heap in O(k), and from then on each closer
    /// photon replaces the farthest with one sift-down.
    #[inline]
    fn push(&mut self, n: Nearest) {
        let k = self.k;
        let h = &mut self.heap_unsorted;
        if h.len() < k {
            h.push(n);
            if h.len() == k {
                for i in (0..k / 2).rev() {
                    sift_down(h, i);
                }
            }
        } else {
            h[0] = n;
            sift_down(h, 0);
        }
    }
}

/// Moves `h[i]` down to its place in the max-heap, shifting larger children up into the hole
/// (one write per level instead of a swap).
#[inline]
fn sift_down(h: &mut [Nearest], mut i: usize) {
    let len = h.len();
    let item = h[i];
    loop {
        let l = 2 * i + 1;
        if l >= len {
            break;
        }
        let r = l + 1;
        let c = if r < len && h[r].d2 > h[l].d2 { r } else { l };
        if h[c].d2 <= item.d2 {
            break;
        }
        h[i] = h[c];
        i = c;
    }
    h[i] = item;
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
        self.locate_nearest_more(p, max_d2, filter, obs, out, 0);
    }

    /// Like [`KdTree::locate_nearest`] but keeps what `out` already holds (from another tree of
    /// the same map) and adds `index_offset` to the indices it stores and reports.
    pub fn locate_nearest_more<O: Observer>(
        &self,
        p: Vec3,
        max_d2: f32,
        filter: impl Fn(&Photon) -> Result<(), Rejection>,
        obs: &O,
        out: &mut NearestPhotons,
        index_offset: u32,
    ) {
        if out.k == 0 || self.is_empty() || max_d2.is_nan() || max_d2 <= 0.0 || !p.is_finite() {
            return;
        }
        let r2 = if out.is_full() {
            out.max_d2().min(max_d2)
        } else {
            max_d2
        };
        self.search(p, r2, index_offset, obs, |id, i, d2, r2| {
            match filter(&self.photon(i)) {
                Ok(()) => {
                    out.push(Nearest { d2, index: id });
                    let r2 = if out.is_full() { out.max_d2() } else { r2 };
                    observe!(obs.accept(id as usize, d2, r2));
                    r2
                }
                Err(reason) => {
                    observe!(obs.reject(id as usize, reason));
                    r2
                }
            }
        });
    }

    /// The traversal both queries share: depth-first, near child first, far children on an
    /// explicit stack. `inside(id, index, d2, r2)` is called for every photon closer than the
    /// current radius and returns the new (never larger) squared radius.
    fn search<O: Observer>(
        &self,
        p: Vec3,
        mut r2: f32,
        index_offset: u32,
        obs: &O,
        mut inside: impl FnMut(u32, usize, f32, f32) -> f32,
    ) {
        let positions = &self.positions[..];
        // Pending far subtrees: index range and the squared distance to their splitting plane.
        let mut stack = [(0u32, 0u32, 0f32); STACK];
        let mut sp = 0usize;
        let (mut lo, mut hi) = (0usize, positions.len());
        loop {
            // Descend toward the query, testing each median and leaving far subtrees on the stack.
            while lo < hi {
                let n = hi - lo;
                if n <= BUCKET {
                    // A small subtree is one contiguous run: scan it instead of descending.
                    for (i, pos) in positions[lo..hi].iter().enumerate() {
                        let d2 = Vec3::from_array(*pos).distance_squared(p);
                        let id = (lo + i) as u32 + index_offset;
                        observe!(obs.visit(id as usize, d2));
                        if d2 < r2 {
                            r2 = inside(id, lo + i, d2, r2);
                        }
                    }
                    break;
                }
                let m = lo + left_subtree_size(n);
                let pos = positions[m];
                let d2 = Vec3::from_array(pos).distance_squared(p);
                let id = m as u32 + index_offset;
                observe!(obs.visit(id as usize, d2));
                if d2 < r2 {
                    r2 = inside(id, m, d2, r2);
                }
                let axis = self.data[m].axis();
                let delta = p[axis] - pos[axis];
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
                        observe!(obs.prune(far.0 + index_offset as usize, delta * delta, r2));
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
                observe!(obs.prune(f_lo as usize + index_offset as usize, plane_d2, r2));
            }
        }
    }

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
}
