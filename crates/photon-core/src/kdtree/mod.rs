//! Jensen's balanced kd-tree over photons, stored as an implicit left-balanced heap.
//!
//! Node `i` has children `2i + 1` and `2i + 2`; the split axis lives in two bits of the photon
//! record, so the tree costs no memory beyond the photons. [`balance`](KdTree::balance) builds
//! it (median split on the axis of largest extent), [`locate`] searches it.

mod balance;
pub mod locate;

pub use locate::{Nearest, NearestPhotons};

use crate::photon::Photon;
use glam::Vec3;

/// A balanced photon kd-tree.
#[derive(Clone, Debug, Default)]
pub struct KdTree {
    /// Photons in heap order.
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

    /// The photons in heap order (node `i` is `photons()[i]`).
    pub fn photons(&self) -> &[Photon] {
        &self.nodes
    }

    /// Memory used, in bytes (records only: the tree is implicit).
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Photon>()
    }
}
