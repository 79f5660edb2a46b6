//! Balance: build the left-balanced kd-tree in O(n log n).

use super::{BUCKET, KdTree};
use crate::observe::Observer;
use crate::photon::LEAF_AXIS;
use crate::photon::Photon;
use glam::Vec3;

/// Subtrees smaller than this are balanced on the current thread.
const PARALLEL_CUTOFF: usize = 1 << 15;

/// Size of the left subtree of a left-balanced (complete) binary tree with `n` nodes.
pub fn left_subtree_size(n: usize) -> usize {
    if n <= 1 {
        return 0;
    }
    let h = usize::BITS - 1 - n.leading_zeros(); // full levels below the root: floor(log2 n)
    let full = (1usize << h) - 1;
    let last = n - full;
    let half_cap = 1usize << (h - 1);
    (full - 1) / 2 + last.min(half_cap)
}

fn bounds_of(pts: &[Photon]) -> (Vec3, Vec3) {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for p in pts {
        let v = p.pos();
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo, hi)
}

/// Puts each subtree's median at position `left_subtree_size` of its range, recursively: the
/// slice ends up in "in-order" layout (left subtree, median, right subtree), every subtree one
/// contiguous run. Runs of at most [`BUCKET`] photons are left as they are: the search scans them.
/// `base` is the index of `pts[0]` in the whole array (for the observer).
// ANCHOR: balance
fn balance_in_order<O: Observer>(pts: &mut [Photon], base: usize, obs: &O) {
    let n = pts.len();
    if n <= BUCKET {
        for p in pts.iter_mut() {
            p.set_axis(LEAF_AXIS);
        }
        return;
    }
    let (lo, hi) = bounds_of(pts);
    let axis = (hi - lo).max_position();
    let m = left_subtree_size(n);
    pts.select_nth_unstable_by(m, |a, b| a.position[axis].total_cmp(&b.position[axis]));
    pts[m].set_axis(axis);
    observe!(obs.split(base + m, axis, pts[m].pos(), (lo, hi)));
    let (left, rest) = pts.split_at_mut(m);
    let right = &mut rest[1..];
    if n >= PARALLEL_CUTOFF {
        rayon::join(
            || balance_in_order(left, base, obs),
            || balance_in_order(right, base + m + 1, obs),
        );
    } else {
        balance_in_order(left, base, obs);
        balance_in_order(right, base + m + 1, obs);
    }
}
// ANCHOR_END: balance

impl KdTree {
    /// Balances `photons` into a kd-tree: median split on the axis of largest extent.
    ///
    /// Photons with a non-finite position or power are dropped and counted first. The result
    /// depends only on the input order, not on the number of threads.
    pub fn balance<O: Observer>(mut photons: Vec<Photon>, obs: &O) -> KdTree {
        let before = photons.len();
        photons.retain(|p| p.pos().is_finite() && p.power().is_finite());
        let rejected_nonfinite = before - photons.len();
        balance_in_order(&mut photons, 0, obs);
        let bounds = if photons.is_empty() {
            (Vec3::ZERO, Vec3::ZERO)
        } else {
            bounds_of(&photons)
        };
        let max_exponent = photons.iter().map(|p| p.power_rgbe()[3]).max().unwrap_or(0);
        KdTree {
            nodes: photons,
            bounds,
            rejected_nonfinite,
            max_exponent,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn left_sizes_form_complete_trees() {
        assert_eq!(left_subtree_size(1), 0);
        assert_eq!(left_subtree_size(2), 1);
        assert_eq!(left_subtree_size(3), 1);
        assert_eq!(left_subtree_size(4), 2);
        assert_eq!(left_subtree_size(5), 3);
        assert_eq!(left_subtree_size(6), 3);
        assert_eq!(left_subtree_size(7), 3);
        assert_eq!(left_subtree_size(8), 4);
        // In a heap array of n nodes, node 1 (left child of the root) has exactly this many
        // descendants-or-self.
        for n in 1..300usize {
            let mut count = 0;
            let mut level = vec![1usize];
            while !level.is_empty() {
                level.retain(|&i| i < n);
                count += level.len();
                level = level.iter().flat_map(|&i| [2 * i + 1, 2 * i + 2]).collect();
            }
            assert_eq!(count, left_subtree_size(n), "n = {n}");
        }
    }
}
