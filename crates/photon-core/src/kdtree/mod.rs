//! Jensen's balanced kd-tree over photons: median split on the axis of largest extent, the
//! photons themselves are the nodes, no pointers.
//!
//! Jensen stores the tree as a heap (node `i` has children `2i + 1`, `2i + 2`). We keep the same
//! left-balanced tree but store it *in order*: the subtree over index range `[lo, hi)` has its
//! median at `lo + left_subtree_size(hi − lo)`, its left subtree before and its right subtree
//! after it. Every subtree is then one contiguous run of memory, so the bottom of the tree —
//! runs of at most [`BUCKET`] photons — is scanned linearly instead of descended one cache miss
//! per level. Measured on 10⁶ clustered photons, k = 100: 17.0 ms per 1000 queries in heap order,
//! 11.1 ms in order with buckets (benches/kdtree.rs; the book's kd-tree chapter has the rest). The split axis lives in two bits of the
//! photon record, so the tree costs no memory beyond the photons.
//! [`balance`](KdTree::balance) builds it, [`locate`] searches it.

mod balance;

pub use balance::left_subtree_size;

/// Subtrees of at most this many photons are not split further: they are contiguous in memory
/// and the search scans them, which beats descending the last few levels one photon at a time.
pub const BUCKET: usize = 48;
pub mod locate;
pub mod synthetic;

pub use locate::{Nearest, NearestPhotons};

use crate::photon::Photon;
use glam::Vec3;

/// A balanced photon kd-tree: the photon records in tree order, 24 bytes per photon in all.
///
/// One array of whole records, not separate arrays of positions and the rest: every photon a
/// search accepts is then read for its normal and power too, and one cache line serves both.
/// (Split arrays measured no faster for bare queries and 10 % slower in the eye pass.)
#[derive(Clone, Debug, Default)]
pub struct KdTree {
    nodes: Vec<Photon>,
    /// Bounds of all photons.
    pub bounds: (Vec3, Vec3),
    /// Photons dropped at insertion for a non-finite position or power.
    pub rejected_nonfinite: usize,
    /// The largest RGBE exponent byte of any photon's power: the top of an estimate's exact
    /// sum ([`crate::estimate::sum::PowerSum`]).
    pub max_exponent: u8,
}

impl KdTree {
    /// Number of photons.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True if it holds no photons.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Photon `i` in tree order.
    #[inline]
    pub fn photon(&self, i: usize) -> Photon {
        self.nodes[i]
    }

    /// All photons in tree order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = Photon> + '_ {
        (0..self.len()).map(|i| self.photon(i))
    }

    /// Memory used, in bytes (records only: the tree is implicit).
    pub fn bytes(&self) -> usize {
        self.len() * std::mem::size_of::<Photon>()
    }
}

/// One cell of a [`KdTree`]: the region of space a subtree covers, as the debugger draws it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KdCell {
    /// Depth below the root (the root is 0).
    pub depth: u32,
    /// The subtree's photons: indices `range.0..range.1` in tree order.
    pub range: (usize, usize),
    /// The cell: the root's bounds cut by every split plane above it.
    pub bounds: (Vec3, Vec3),
    /// The split of an inner node: axis, plane position and the median photon's index; `None`
    /// for a bucket of at most [`BUCKET`] photons that is scanned, not split.
    pub split: Option<(usize, f32, usize)>,
}

impl KdTree {
    /// The cells down to depth `max_depth` (inclusive), parents before children (breadth
    /// first). Follows the in-order layout exactly as the search does: the subtree over
    /// `[lo, hi)` has its median at `lo + left_subtree_size(hi − lo)`.
    pub fn cells(&self, max_depth: u32) -> Vec<KdCell> {
        let mut out = Vec::new();
        if self.is_empty() {
            return out;
        }
        let mut level = vec![(0usize, self.len(), self.bounds)];
        for depth in 0..=max_depth {
            let mut next = Vec::new();
            for (lo, hi, bounds) in level {
                let n = hi - lo;
                let split = if n > BUCKET {
                    let m = lo + left_subtree_size(n);
                    let ph = self.photon(m);
                    let axis = ph.axis();
                    Some((axis, ph.position[axis], m))
                } else {
                    None
                };
                out.push(KdCell {
                    depth,
                    range: (lo, hi),
                    bounds,
                    split,
                });
                if let Some((axis, value, m)) = split {
                    let (mut left_hi, mut right_lo) = (bounds.1, bounds.0);
                    left_hi[axis] = value;
                    right_lo[axis] = value;
                    next.push((lo, m, (bounds.0, left_hi)));
                    next.push((m + 1, hi, (right_lo, bounds.1)));
                }
            }
            level = next;
        }
        out
    }

    /// The cell of the subtree over index range `range` (as a search's prune reports it), found
    /// by descending from the root; `None` if no subtree has exactly that range.
    pub fn cell_of(&self, range: (usize, usize)) -> Option<KdCell> {
        let (mut lo, mut hi, mut bounds, mut depth) = (0usize, self.len(), self.bounds, 0u32);
        loop {
            let n = hi - lo;
            let split = (n > BUCKET).then(|| {
                let m = lo + left_subtree_size(n);
                let ph = self.photon(m);
                (ph.axis(), ph.position[ph.axis()], m)
            });
            if (lo, hi) == range {
                return Some(KdCell {
                    depth,
                    range,
                    bounds,
                    split,
                });
            }
            let (axis, value, m) = split?;
            if range.1 <= m {
                hi = m;
                bounds.1[axis] = value;
            } else if range.0 > m {
                lo = m + 1;
                bounds.0[axis] = value;
            } else {
                return None;
            }
            depth += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rgb;
    use crate::observe::NoObserver;
    use crate::photon::PathKind;

    /// Cells contain exactly their photons, children split their parent at the median and each
    /// level's ranges tile the parent ranges without the medians.
    #[test]
    fn cells_partition_space_and_photons() {
        let pts = synthetic::cornell_like_points(20_000, 7);
        let photons = pts
            .iter()
            .map(|&p| Photon::new(p, Rgb::ONE, Vec3::Z, Vec3::Z, PathKind::Indirect, 1))
            .collect();
        let tree = KdTree::balance(photons, &NoObserver);
        let cells = tree.cells(40);
        assert_eq!(cells[0].range, (0, tree.len()));
        let mut leaves = 0;
        let mut medians = 0;
        for c in &cells {
            for i in c.range.0..c.range.1 {
                let p = tree.photon(i).pos();
                assert!(p.cmpge(c.bounds.0 - 1e-6).all() && p.cmple(c.bounds.1 + 1e-6).all());
            }
            match c.split {
                Some((axis, v, m)) => {
                    medians += 1;
                    assert!(c.range.0 <= m && m < c.range.1);
                    assert_eq!(tree.photon(m).position[axis], v);
                    for i in c.range.0..m {
                        assert!(tree.photon(i).position[axis] <= v);
                    }
                    for i in m + 1..c.range.1 {
                        assert!(tree.photon(i).position[axis] >= v);
                    }
                }
                None => {
                    assert!(c.range.1 - c.range.0 <= BUCKET);
                    leaves += c.range.1 - c.range.0;
                }
            }
        }
        // Deep enough to reach every bucket: medians and buckets account for every photon.
        assert_eq!(leaves + medians, tree.len());
        // Every cell is found again from its range alone.
        for c in cells.iter().step_by(7) {
            assert_eq!(tree.cell_of(c.range), Some(*c));
        }
        assert_eq!(tree.cell_of((1, 3)), None);
        let per_level = |d| cells.iter().filter(|c| c.depth == d).count();
        assert_eq!((per_level(0), per_level(1), per_level(2)), (1, 2, 4));
    }
}
