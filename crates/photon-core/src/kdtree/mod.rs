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
