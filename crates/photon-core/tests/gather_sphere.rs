//! The debugger's gather sphere against brute force: every photon near the query is listed once,
//! with the verdict the estimate's own rules give it, and the used ones are the estimate's.

use glam::Vec3;
use photon_core::estimate::{GatherQuery, Verdict, classify_gather, gather};
use photon_core::kdtree::{KdTree, NearestPhotons};
use photon_core::math::{Rgb, Rng};
use photon_core::observe::NoObserver;
use photon_core::photon::map::MapPart;
use photon_core::photon::{MapKind, PathKind, Photon, PhotonMap};
use photon_core::scene::FilterKind;

/// Photons on a floor (normal +y) and a wall (normal +x) meeting in a corner, a tenth of them
/// arriving from behind, half of each surface direct, half indirect.
fn corner_map() -> PhotonMap {
    let mut rng = Rng::stream(11, 2, 3);
    let mut by_kind: [Vec<Photon>; 2] = [Vec::new(), Vec::new()];
    for i in 0..20_000 {
        let u = rng.next_2d();
        let (a, b) = (u.x, u.y);
        let c = rng.next_2d().x;
        let (p, n) = if i % 2 == 0 {
            (Vec3::new(a, 0.0, b), Vec3::Y)
        } else {
            (Vec3::new(0.0, a, b), Vec3::X)
        };
        let incoming = if c < 0.1 {
            -n
        } else {
            (n + Vec3::new(0.3, 0.2, 0.1)).normalize()
        };
        let kind = if i % 4 < 2 {
            PathKind::Direct
        } else {
            PathKind::Indirect
        };
        let ph = Photon::new(p, Rgb::ONE, incoming, n, kind, 1);
        by_kind[(kind == PathKind::Indirect) as usize].push(ph);
    }
    let mut parts = Vec::new();
    let mut offset = 0;
    for (kind, photons) in [PathKind::Direct, PathKind::Indirect]
        .into_iter()
        .zip(by_kind)
    {
        let tree = KdTree::balance(photons, &NoObserver);
        let len = tree.len() as u32;
        parts.push(MapPart { kind, tree, offset });
        offset += len;
    }
    PhotonMap {
        kind: MapKind::Global,
        parts,
        emitted: 20_000,
        power_scale: 1.0 / 20_000.0,
        trace_s: 0.0,
        build_s: 0.0,
        hit_emission_cap: false,
        chain: None,
        visible_share: None,
    }
}

#[test]
fn every_nearby_photon_gets_the_estimates_verdict() {
    let map = corner_map();
    for (p, fix) in [
        (Vec3::new(0.02, 0.0, 0.5), Some(0.9)),
        (Vec3::new(0.02, 0.0, 0.5), None),
        (Vec3::new(0.5, 0.0, 0.5), Some(0.9)),
    ] {
        let q = GatherQuery {
            p,
            n: Vec3::Y,
            wo: Vec3::Y,
            k: 100,
            max_d2: 0.2 * 0.2,
            kind: Some(PathKind::Indirect),
            normal_cos: fix,
            filter: FilterKind::None,
            shape: photon_core::scene::GatherShape::Sphere,
            boundary: false,
            adaptive: None,
        };
        let extent_d2 = 0.15f32 * 0.15;
        let sphere = classify_gather(&map, &q, extent_d2);
        // Brute force: the photons within the extent, each listed exactly once.
        let mut brute = Vec::new();
        for i in 0..map.len() as u32 {
            if map.photon(i).pos().distance_squared(p) < extent_d2 {
                brute.push(i);
            }
        }
        let mut listed: Vec<u32> = sphere.photons.iter().map(|s| s.index).collect();
        listed.sort_unstable();
        assert_eq!(listed, brute);
        // The used (and wrong-side) photons are exactly the estimate's k nearest.
        let mut scratch = NearestPhotons::new(q.k);
        gather(&map, &q, &NoObserver, &mut scratch);
        let mut found: Vec<u32> = scratch.found_unsorted.iter().map(|f| f.index).collect();
        found.sort_unstable();
        let mut used: Vec<u32> = sphere
            .photons
            .iter()
            .filter(|s| matches!(s.verdict, Verdict::Used | Verdict::WrongSide))
            .map(|s| s.index)
            .collect();
        used.sort_unstable();
        assert_eq!(used, found);
        assert_eq!(found.len(), q.k);
        let r2 = sphere.radius * sphere.radius;
        for s in &sphere.photons {
            let ph = map.photon(s.index);
            let indirect = ph.kind() == PathKind::Indirect;
            let agrees = fix.is_none_or(|c| ph.normal_agrees(q.n, c));
            match s.verdict {
                Verdict::OtherKind => assert!(!indirect),
                Verdict::NormalDisagrees => assert!(indirect && !agrees),
                Verdict::OutsideRadius => assert!(indirect && agrees && s.d2 >= r2 * 0.9999),
                Verdict::Used => assert!(s.d2 <= r2 * 1.0001 && ph.arrives_from_front(q.n)),
                Verdict::WrongSide => assert!(s.d2 <= r2 * 1.0001 && !ph.arrives_from_front(q.n)),
                // Only with a scene's geometry to test sight lines against (tests/walls.rs).
                Verdict::BehindWall => panic!("no walls here, yet a photon is behind one"),
            }
        }
        // Near the corner the fix rejects the wall's photons; without it there are none.
        let wall = sphere.count(Verdict::NormalDisagrees);
        if fix.is_none() {
            assert_eq!(wall, 0);
        } else if p.x < 0.1 {
            assert!(wall > 0);
        }
        assert!(sphere.count(Verdict::WrongSide) > 0);
        assert!(sphere.count(Verdict::OtherKind) > 0);
        assert!(sphere.count(Verdict::OutsideRadius) > 0);
    }
}
