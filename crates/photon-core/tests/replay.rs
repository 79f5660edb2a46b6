//! The observer's record of a kd-tree build and query, replayed against the final tree and a
//! brute-force answer: what the debugger will show is what the code did.

use glam::Vec3;
use photon_core::kdtree::{BUCKET, KdTree, NearestPhotons, left_subtree_size};
use photon_core::math::{Rgb, Rng};
use photon_core::observe::{Observer, Rejection};
use photon_core::photon::{LEAF_AXIS, PathKind, Photon};
use std::sync::Mutex;

#[derive(Debug, Clone, PartialEq)]
enum Event {
    Split {
        node: usize,
        axis: usize,
        median: Vec3,
        bounds: (Vec3, Vec3),
    },
    Visit {
        node: usize,
        d2: f32,
    },
    Prune {
        node: usize,
        plane_d2: f32,
        r2: f32,
    },
    Accept {
        node: usize,
        d2: f32,
        r2: f32,
    },
    Reject {
        node: usize,
    },
}

#[derive(Default)]
struct Recorder(Mutex<Vec<Event>>);

impl Observer for Recorder {
    fn split(&self, node: usize, axis: usize, median: Vec3, bounds: (Vec3, Vec3)) {
        self.0.lock().unwrap().push(Event::Split {
            node,
            axis,
            median,
            bounds,
        });
    }
    fn visit(&self, node: usize, d2: f32) {
        self.0.lock().unwrap().push(Event::Visit { node, d2 });
    }
    fn prune(&self, node: usize, _len: usize, plane_d2: f32, r2: f32) {
        self.0
            .lock()
            .unwrap()
            .push(Event::Prune { node, plane_d2, r2 });
    }
    fn accept(&self, node: usize, d2: f32, r2: f32) {
        self.0.lock().unwrap().push(Event::Accept { node, d2, r2 });
    }
    fn reject(&self, node: usize, _: Rejection) {
        self.0.lock().unwrap().push(Event::Reject { node });
    }
}

fn cloud(n: usize) -> Vec<Photon> {
    let mut rng = Rng::stream(5, 6, 7);
    (0..n)
        .map(|i| {
            // Two walls and a dense spot: the shapes photon maps have.
            let (a, b) = (rng.next_f32() * 2.0 - 1.0, rng.next_f32() * 2.0 - 1.0);
            let p = match i % 3 {
                0 => Vec3::new(a, -1.0, b),
                1 => Vec3::new(-1.0, a, b),
                _ => Vec3::new(0.3 + 0.05 * a, -1.0, 0.2 + 0.05 * b),
            };
            let n = if i % 3 == 1 { Vec3::X } else { Vec3::Y };
            Photon::new(p, Rgb::ONE, n, n, PathKind::Indirect, 1)
        })
        .collect()
}

/// Walks the tree's ranges and checks every inner node against its recorded split.
fn check_structure(tree: &KdTree, splits: &[Event]) {
    let ph: Vec<Photon> = tree.iter().collect();
    let mut inner = 0;
    let mut stack = vec![(0usize, ph.len())];
    while let Some((lo, hi)) = stack.pop() {
        let n = hi - lo;
        if n <= BUCKET {
            assert!(ph[lo..hi].iter().all(|p| p.axis() == LEAF_AXIS));
            continue;
        }
        inner += 1;
        let m = lo + left_subtree_size(n);
        let axis = ph[m].axis();
        let rec = splits
            .iter()
            .find(|e| matches!(e, Event::Split { node, .. } if *node == m))
            .expect("a split event for every inner node");
        let Event::Split {
            axis: a,
            median,
            bounds,
            ..
        } = rec
        else {
            unreachable!()
        };
        assert_eq!((*a, *median), (axis, ph[m].pos()));
        let (mut bl, mut bh) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for p in &ph[lo..hi] {
            bl = bl.min(p.pos());
            bh = bh.max(p.pos());
        }
        assert_eq!(*bounds, (bl, bh), "bounds of the split at {m}");
        // The axis of largest extent, and the median separates the two halves.
        assert_eq!(axis, (bh - bl).max_position());
        let v = ph[m].position[axis];
        assert!(ph[lo..m].iter().all(|p| p.position[axis] <= v));
        assert!(ph[m + 1..hi].iter().all(|p| p.position[axis] >= v));
        stack.push((lo, m));
        stack.push((m + 1, hi));
    }
    assert_eq!(inner, splits.len(), "one split event per inner node");
}

#[test]
fn build_replays_onto_the_final_tree() {
    for n in [0usize, 1, BUCKET, BUCKET + 1, 1000, 50_000] {
        let rec = Recorder::default();
        let tree = KdTree::balance(cloud(n), &rec);
        let events = rec.0.into_inner().unwrap();
        check_structure(&tree, &events);
    }
}

#[test]
fn query_replays_to_the_brute_force_answer() {
    let tree = KdTree::balance(cloud(20_000), &photon_core::observe::NoObserver);
    let ph: Vec<Photon> = tree.iter().collect();
    let mut rng = Rng::stream(1, 1, 1);
    for _ in 0..50 {
        let q = Vec3::new(
            rng.next_f32() * 2.0 - 1.0,
            -1.0 + 0.3 * rng.next_f32(),
            rng.next_f32() * 2.0 - 1.0,
        );
        let (k, max_d2) = (60, 0.2);
        let rec = Recorder::default();
        let mut out = NearestPhotons::new(k);
        // The corner fix on: photons on the x wall are rejected for a floor query.
        let filter = |p: &Photon| {
            if p.normal().dot(Vec3::Y) > 0.9 {
                Ok(())
            } else {
                Err(Rejection::Normal)
            }
        };
        tree.locate_nearest(q, k, max_d2, filter, &rec, &mut out);
        let events = rec.0.into_inner().unwrap();
        // Replay the candidate buffer from the accept events: up to 2k candidates, then the k
        // nearest are kept and the farthest of them (just above it) becomes the radius.
        let mut buf: Vec<(f32, usize)> = Vec::new();
        let mut bound = f32::INFINITY;
        let mut last_r2 = max_d2;
        let mut visited = std::collections::HashSet::new();
        let keep_nearest = |buf: &mut Vec<(f32, usize)>| {
            buf.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            buf.truncate(k);
        };
        for e in &events {
            match *e {
                Event::Visit { node, d2 } => {
                    assert_eq!(d2, ph[node].pos().distance_squared(q));
                    visited.insert(node);
                }
                Event::Accept { node, d2, r2 } => {
                    assert!(
                        visited.contains(&node) && d2 < last_r2 && r2 <= last_r2,
                        "accepts never grow the radius"
                    );
                    buf.push((d2, node));
                    if buf.len() >= 2 * k {
                        keep_nearest(&mut buf);
                        // Photons exactly as far as the k-th still come in (ties are settled
                        // by index): the radius is the next float above the k-th distance.
                        let kth = buf.iter().map(|b| b.0).fold(0.0, f32::max);
                        bound = f32::from_bits(kth.to_bits() + 1);
                    }
                    assert_eq!(r2, bound.min(last_r2), "the radius after each insertion");
                    last_r2 = r2;
                }
                Event::Reject { node } => assert!(ph[node].normal().dot(Vec3::Y) <= 0.9),
                Event::Prune { plane_d2, r2, .. } => assert!(plane_d2 >= r2),
                Event::Split { .. } => panic!("no splits during a query"),
            }
        }
        keep_nearest(&mut buf);
        let mut replayed: Vec<f32> = buf.iter().map(|h| h.0).collect();
        replayed.sort_by(f32::total_cmp);
        let got: Vec<f32> = out.sorted().iter().map(|n| n.d2).collect();
        assert_eq!(replayed, got);
        let mut brute: Vec<f32> = ph
            .iter()
            .filter(|p| p.normal().dot(Vec3::Y) > 0.9)
            .map(|p| p.pos().distance_squared(q))
            .filter(|&d| d < max_d2)
            .collect();
        brute.sort_by(f32::total_cmp);
        brute.truncate(k);
        assert_eq!(got, brute);
        // Nothing closer than the final radius went unvisited.
        let r2 = if out.is_full() { out.max_d2() } else { max_d2 };
        for (i, p) in ph.iter().enumerate() {
            if p.pos().distance_squared(q) < r2 {
                assert!(
                    visited.contains(&i),
                    "photon {i} inside the final radius was never visited"
                );
            }
        }
    }
}
