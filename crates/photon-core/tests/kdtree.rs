//! The kd-tree against brute force: k nearest within a radius, with and without a filter,
//! on every awkward distribution we could think of.

use glam::Vec3;
use photon_core::kdtree::{KdTree, NearestPhotons};
use photon_core::math::Rgb;
use photon_core::observe::{NoObserver, Rejection};
use photon_core::photon::{PathKind, Photon};
use proptest::prelude::*;

fn photon(p: Vec3, i: usize) -> Photon {
    // The normal alternates so the filter test has something to reject.
    let n = if i.is_multiple_of(3) {
        Vec3::X
    } else {
        Vec3::Z
    };
    Photon::new(p, Rgb::ONE, Vec3::Z, n, PathKind::Indirect, 1)
}

fn brute(
    points: &[Photon],
    q: Vec3,
    k: usize,
    max_d2: f32,
    keep: impl Fn(&Photon) -> bool,
) -> Vec<f32> {
    let mut d: Vec<f32> = points
        .iter()
        .filter(|p| keep(p))
        .map(|p| p.pos().distance_squared(q))
        .filter(|&d| d < max_d2)
        .collect();
    d.sort_by(f32::total_cmp);
    d.truncate(k);
    d
}

fn check(points: Vec<Vec3>, queries: &[Vec3], k: usize, max_d2: f32) {
    let photons: Vec<Photon> = points
        .iter()
        .enumerate()
        .map(|(i, &p)| photon(p, i))
        .collect();
    let tree = KdTree::balance(photons.clone(), &NoObserver);
    assert_eq!(tree.len(), photons.len());
    let mut out = NearestPhotons::new(k);
    for &q in queries {
        tree.locate_nearest(q, k, max_d2, |_| Ok(()), &NoObserver, &mut out);
        let got: Vec<f32> = out.sorted().iter().map(|n| n.d2).collect();
        assert_eq!(
            got,
            brute(&photons, q, k, max_d2, |_| true),
            "query {q}, k {k}, n {}",
            photons.len()
        );
        // Indices point at photons at those distances.
        for n in out.sorted() {
            assert_eq!(
                tree.photon(n.index as usize).pos().distance_squared(q),
                n.d2
            );
        }
        // With the normal filter (the corner fix), rejected photons do not count toward k.
        let filter = |p: &Photon| {
            if p.normal().dot(Vec3::Z) > 0.5 {
                Ok(())
            } else {
                Err(Rejection::Normal)
            }
        };
        tree.locate_nearest(q, k, max_d2, filter, &NoObserver, &mut out);
        let got: Vec<f32> = out.sorted().iter().map(|n| n.d2).collect();
        assert_eq!(
            got,
            brute(&photons, q, k, max_d2, |p| p.normal().dot(Vec3::Z) > 0.5)
        );
        // Fixed-radius query.
        let mut found: Vec<f32> = Vec::new();
        tree.locate_in_radius(q, max_d2, |_, d2| found.push(d2));
        found.sort_by(f32::total_cmp);
        assert_eq!(found, brute(&photons, q, usize::MAX, max_d2, |_| true));
    }
}

fn v(a: [f32; 3]) -> Vec3 {
    Vec3::from_array(a)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn random_points(points in prop::collection::vec(prop::array::uniform3(-10.0f32..10.0), 0..400),
                     queries in prop::collection::vec(prop::array::uniform3(-12.0f32..12.0), 1..8),
                     k in 1usize..60, r in 0.1f32..30.0) {
        check(points.into_iter().map(v).collect(), &queries.into_iter().map(v).collect::<Vec<_>>(), k, r * r);
    }

    #[test]
    fn clustered_points(centers in prop::collection::vec(prop::array::uniform3(-5.0f32..5.0), 1..5),
                        offsets in prop::collection::vec((0usize..5, prop::array::uniform3(-0.01f32..0.01)), 1..400),
                        k in 1usize..100) {
        let pts: Vec<Vec3> = offsets.iter().map(|(c, o)| v(centers[c % centers.len()]) + v(*o)).collect();
        let qs: Vec<Vec3> = centers.iter().map(|&c| v(c)).chain([Vec3::ZERO]).collect();
        check(pts, &qs, k, 100.0);
    }

    #[test]
    fn coplanar_and_collinear(coords in prop::collection::vec((-5.0f32..5.0, -5.0f32..5.0), 1..300), k in 1usize..50) {
        let plane: Vec<Vec3> = coords.iter().map(|&(a, b)| Vec3::new(a, b, 1.0)).collect();
        let line: Vec<Vec3> = coords.iter().map(|&(a, _)| Vec3::new(a, 2.0 * a, -a)).collect();
        let qs = [Vec3::new(0.3, -0.2, 1.0), Vec3::new(1.0, 1.0, 0.0), Vec3::ZERO];
        check(plane, &qs, k, 4.0);
        check(line, &qs, k, 4.0);
    }
}

#[test]
fn degenerate_sets() {
    let qs = [Vec3::ZERO, Vec3::ONE, Vec3::splat(-3.0)];
    check(vec![], &qs, 5, 100.0);
    check(vec![Vec3::ONE], &qs, 5, 100.0);
    check(vec![Vec3::ONE], &qs, 1, 100.0);
    // All identical: every distance ties.
    check(vec![Vec3::splat(0.5); 1000], &qs, 50, 100.0);
    // k larger than the map.
    check(
        (0..20).map(|i| Vec3::splat(i as f32 * 0.1)).collect(),
        &qs,
        1000,
        1e6,
    );
    // Radius zero finds nothing; k zero finds nothing.
    let tree = KdTree::balance(vec![photon(Vec3::ZERO, 0)], &NoObserver);
    let mut out = NearestPhotons::new(4);
    tree.locate_nearest(Vec3::ZERO, 4, 0.0, |_| Ok(()), &NoObserver, &mut out);
    assert!(out.is_empty());
    tree.locate_nearest(Vec3::ZERO, 0, 1.0, |_| Ok(()), &NoObserver, &mut out);
    assert!(out.is_empty());
}

#[test]
fn nonfinite_photons_are_rejected_and_counted() {
    let mut ps: Vec<Photon> = (0..10).map(|i| photon(Vec3::splat(i as f32), i)).collect();
    ps.push(photon(Vec3::new(f32::NAN, 0.0, 0.0), 0));
    ps.push(photon(Vec3::new(0.0, f32::INFINITY, 0.0), 0));
    let tree = KdTree::balance(ps, &NoObserver);
    assert_eq!(tree.len(), 10);
    assert_eq!(tree.rejected_nonfinite, 2);
}

#[test]
fn large_tree_matches_brute_force() {
    let mut rng = photon_core::math::Rng::stream(1, 2, 3);
    let pts: Vec<Vec3> = (0..100_000)
        .map(|_| Vec3::new(rng.next_f32(), rng.next_f32() * 0.5, rng.next_f32() * 0.01))
        .collect();
    let qs: Vec<Vec3> = (0..50)
        .map(|_| Vec3::new(rng.next_f32(), rng.next_f32(), 0.0))
        .collect();
    check(pts, &qs, 100, 0.04);
}
