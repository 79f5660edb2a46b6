//! Unit tests of exact gather reuse (`reuse.rs`): against the plain search, bit for bit.

use super::reuse::*;
use super::{GatherQuery, PathKind, PhotonMap};
use crate::bsdf::Bsdf;
use crate::estimate::{estimate_radiance, estimate_radiance_reusing, gather};
use crate::kdtree::KdTree;
use crate::kdtree::NearestPhotons;
use crate::kdtree::synthetic::cornell_like_points;
use crate::math::{Rgb, Rng};
use crate::observe::NoObserver;
use crate::photon::map::MapPart;
use crate::photon::{MapKind, Photon};
use crate::scene::{FilterKind, GatherShape, PhotonSettings};
use glam::Vec3;

fn ids(s: &NearestPhotons) -> Vec<(u32, u32)> {
    let mut v: Vec<_> = s
        .found_unsorted
        .iter()
        .map(|f| (f.index, f.d2.to_bits()))
        .collect();
    v.sort_unstable();
    v
}

/// A global map of caustic and indirect photons in two parts, over a Cornell-box-like
/// spread of points, with powers spanning 2⁻¹⁰…2¹⁰.
fn two_part_map() -> PhotonMap {
    let mut rng = Rng::stream(5, 6, 7);
    let (mut caustic, mut indirect) = (Vec::new(), Vec::new());
    for p in cornell_like_points(60_000, 3) {
        let s = 2f32.powi((rng.next_f32() * 20.0) as i32 - 10);
        let power = Rgb::new(rng.next_f32(), rng.next_f32(), 0.3) * s;
        // Walls of the [-1, 1]³ box face inward; the spheres' photons get the floor's.
        let n = if p.x <= -0.999 { Vec3::X } else { Vec3::Y };
        let incoming = (n + Vec3::new(rng.next_f32() - 0.5, 0.0, 0.3)).normalize();
        if rng.next_f32() < 0.3 {
            caustic.push(Photon::new(p, power, incoming, n, PathKind::Caustic, 1));
        } else {
            indirect.push(Photon::new(p, power, incoming, n, PathKind::Indirect, 2));
        }
    }
    let caustic = KdTree::balance(caustic, &NoObserver);
    let offset = caustic.len() as u32;
    let part = |kind, tree, offset| MapPart { kind, tree, offset };
    PhotonMap {
        kind: MapKind::Global,
        parts: vec![
            part(PathKind::Caustic, caustic, 0),
            part(
                PathKind::Indirect,
                KdTree::balance(indirect, &NoObserver),
                offset,
            ),
        ],
        emitted: 1000,
        power_scale: 1e-3,
        trace_s: 0.0,
        build_s: 0.0,
        hit_emission_cap: false,
        chain: None,
        visible_share: None,
    }
}

/// The plain estimate of `q` (scratch and radius hint of its own) and the one `cache` serves
/// (with the other scratch and hint), side by side.
fn plain_and_reused(
    map: &PhotonMap,
    bsdf: &Bsdf,
    q: &GatherQuery,
    (b, hint_plain): (&mut NearestPhotons, &mut f32),
    (a, hint, cache): (&mut NearestPhotons, &mut f32, &mut GatherCache),
) -> (Rgb, Rgb) {
    let plain = estimate_radiance(map, bsdf, q, &NoObserver, b, hint_plain);
    let reused = estimate_radiance_reusing(map, bsdf, q, &NoObserver, a, hint, cache);
    (plain, reused)
}

/// A global map of one part, indirect photons only, of 1000 emitted.
fn one_part_map(photons: Vec<Photon>) -> PhotonMap {
    super::tests::map_of_emitted(photons, 1000)
}

/// Walks of nearby queries (as a tile's samples are) with every gather option: the cache's
/// photons and estimates are the plain search's, bit for bit, and most queries are served
/// from a list.
#[test]
fn reuse_gives_the_plain_gather() {
    let map = two_part_map();
    let mut rng = Rng::stream(8, 9, 10);
    let bsdf = Bsdf::diffuse(Rgb::splat(0.7));
    let filters = [
        FilterKind::None,
        FilterKind::Cone { k: 1.1 },
        FilterKind::Gaussian,
    ];
    let (mut served, mut estimated, mut total) = (0, 0, 0);
    for case in 0..18 {
        // Cases 12 and on ask the plain estimate (the running sums' case).
        let plain = case >= 12;
        let settings = PhotonSettings {
            lookup_size: [20, 120, 400][case % 3],
            filter: if plain {
                FilterKind::None
            } else {
                filters[(case / 3) % 3]
            },
            gather: [GatherShape::Sphere, GatherShape::Disc][usize::from(!plain) * (case % 2)],
            normal_exclusion: !plain && case % 4 >= 2,
            ..Default::default()
        };
        let kind = [None, Some(PathKind::Indirect), Some(PathKind::Caustic)][(case / 2) % 3];
        let max_r = [0.05, 0.2, 10.0][(case / 4) % 3];
        let mut cache = GatherCache::new();
        let (mut hint, mut hint_plain) = (0.0, 0.0);
        let (mut a, mut b) = (NearestPhotons::new(1), NearestPhotons::new(1));
        let mut p = Vec3::new(0.3, -1.0, 0.4);
        for step in 0..400 {
            // Mostly small steps along the floor, now and then a jump (a new tile, a
            // sample through glass) and a point on the left wall.
            p += Vec3::new(rng.next_f32() - 0.5, 0.0, rng.next_f32() - 0.5) * 0.01;
            if step % 97 == 0 {
                p = Vec3::new(rng.next_f32() * 1.8 - 0.9, -1.0, rng.next_f32() * 1.8 - 0.9);
            }
            let (pt, n) = if step % 13 == 0 {
                (Vec3::new(-1.0, p.x, p.z), Vec3::X)
            } else {
                (p, Vec3::Y)
            };
            let q = GatherQuery::with_settings(&settings, pt, n, n, kind, max_r);
            cache.gather(&map, &q, &mut a, &mut hint);
            gather(&map, &q, &NoObserver, &mut b);
            assert_eq!(ids(&a), ids(&b), "case {case}, step {step}");
            let (plain, reused) = plain_and_reused(
                &map,
                &bsdf,
                &q,
                (&mut b, &mut hint_plain),
                (&mut a, &mut hint, &mut cache),
            );
            assert_eq!(
                plain.to_array().map(f32::to_bits),
                reused.to_array().map(f32::to_bits)
            );
            total += 2;
        }
        let (s, e, _) = cache.counts();
        served += s + e;
        estimated += e;
    }
    assert!(
        served * 2 > total,
        "only {served} of {total} served from a list"
    );
    assert!(
        estimated > 200,
        "only {estimated} estimates from the running sums"
    );
}

/// Photons on a lattice, queried at lattice and half-lattice points, where many photons lie at
/// exactly the k-th distance: the tree search and the lists settle the ties alike (by index),
/// for several k served from one cache, and a non-finite point finds nothing either way.
#[test]
fn ties_and_changing_k_give_the_plain_gather() {
    let mut photons = Vec::new();
    for i in 0..120 {
        for j in 0..120 {
            let p = Vec3::new(i as f32 * 0.01 - 0.6, -1.0, j as f32 * 0.01 - 0.6);
            let power = Rgb::new(1.0 + (i % 7) as f32, 1.0 + (j % 5) as f32, 2.0) * 1e-3;
            photons.push(Photon::new(
                p,
                power,
                Vec3::Y,
                Vec3::Y,
                PathKind::Indirect,
                2,
            ));
        }
    }
    let map = one_part_map(photons);
    let bsdf = Bsdf::diffuse(Rgb::splat(0.5));
    let mut cache = GatherCache::new();
    let (mut hint, mut hint_plain) = (0.0, 0.0);
    let (mut a, mut b) = (NearestPhotons::new(1), NearestPhotons::new(1));
    let mut checked = 0;
    for step in 0..600 {
        let k = [9, 12, 21, 4, 45][step / 120];
        let (i, j) = ((step % 40) as f32, (step / 40 % 3) as f32);
        let half = if step % 2 == 0 { 0.0 } else { 0.005 };
        let p = Vec3::new(i * 0.01 - 0.2 + half, -1.0, j * 0.01 + half);
        let settings = PhotonSettings {
            lookup_size: k,
            ..Default::default()
        };
        let q = GatherQuery::with_settings(&settings, p, Vec3::Y, Vec3::Y, None, 0.2);
        cache.gather(&map, &q, &mut a, &mut hint);
        gather(&map, &q, &NoObserver, &mut b);
        assert_eq!(ids(&a), ids(&b), "step {step}");
        let (plain, reused) = plain_and_reused(
            &map,
            &bsdf,
            &q,
            (&mut b, &mut hint_plain),
            (&mut a, &mut hint, &mut cache),
        );
        assert_eq!(plain.to_array(), reused.to_array(), "step {step}");
        checked += 1;
    }
    let nan = GatherQuery::with_settings(
        &PhotonSettings::default(),
        Vec3::NAN,
        Vec3::Y,
        Vec3::Y,
        None,
        0.2,
    );
    let v = estimate_radiance_reusing(
        &map,
        &bsdf,
        &nan,
        &NoObserver,
        &mut a,
        &mut hint,
        &mut cache,
    );
    assert_eq!(v, Rgb::ZERO);
    assert_eq!(checked, 600);
}

/// Queries scattered far apart (a small image at one sample per pixel): lists serve about one
/// query each, so the cache stops building them and sends queries to the tree for a while,
/// then tries lists again; the estimates stay the plain search's throughout, and close
/// queries afterwards are served from lists again.
#[test]
fn lists_that_do_not_pay_are_bypassed() {
    let map = two_part_map();
    let bsdf = Bsdf::diffuse(Rgb::splat(0.7));
    let settings = PhotonSettings::default();
    let mut rng = Rng::stream(3, 1, 4);
    let mut cache = GatherCache::new();
    let (mut hint, mut hint_plain) = (0.0, 0.0);
    let (mut a, mut b) = (NearestPhotons::new(1), NearestPhotons::new(1));
    let mut check = |p: Vec3, cache: &mut GatherCache| {
        let q = GatherQuery::with_settings(&settings, p, Vec3::Y, Vec3::Y, None, 0.2);
        let plain = estimate_radiance(&map, &bsdf, &q, &NoObserver, &mut b, &mut hint_plain);
        let reused =
            estimate_radiance_reusing(&map, &bsdf, &q, &NoObserver, &mut a, &mut hint, cache);
        assert_eq!(
            plain.to_array().map(f32::to_bits),
            reused.to_array().map(f32::to_bits)
        );
    };
    for _ in 0..1000 {
        let p = Vec3::new(rng.next_f32() * 1.8 - 0.9, -1.0, rng.next_f32() * 1.8 - 0.9);
        check(p, &mut cache);
    }
    let (_, _, built) = cache.counts();
    assert!(
        built < 100,
        "{built} lists built for 1000 scattered queries"
    );
    // Then a slow walk: once the bypass ends, lists pay again and serve most queries.
    let (s0, e0, b0) = cache.counts();
    let mut p = Vec3::new(0.1, -1.0, 0.1);
    for _ in 0..1000 {
        p += Vec3::new(rng.next_f32() - 0.5, 0.0, rng.next_f32() - 0.5) * 0.002;
        check(p, &mut cache);
    }
    let (s1, e1, b1) = cache.counts();
    assert!(s1 + e1 - s0 - e0 > 500, "{} served", s1 + e1 - s0 - e0);
    assert!(b1 - b0 < 100, "{} built", b1 - b0);
}

/// A list made around C from the radius guess of an earlier query (0.01, reach 0.013), where
/// C's own four nearest lie at 0.0125, on one side. A query 0.001 from C, away from them, has
/// its shell past the list's edge; its own fourth nearest candidate (0.0135 away) is farther
/// than a photon just outside the list (0.0121 away), so the list cannot answer it, and the
/// estimate must be the plain one all the same.
#[test]
fn running_sums_past_the_list_edge_check_the_query_radius() {
    let at = |x: f32, z: f32| Vec3::new(x, -1.0, z);
    let (a, c) = ((0.5, 0.5), (0.0, 0.0));
    let mut points = vec![
        at(a.0 + 0.01, a.1),
        at(a.0 - 0.01, a.1),
        at(a.0, a.1 + 0.01),
        at(a.0, a.1 - 0.01),
    ];
    for (dx, dz) in [
        (-0.0125, 0.0003),
        (-0.0125, -0.0003),
        (-0.0124, 0.0012),
        (-0.0124, -0.0012),
    ] {
        points.push(at(c.0 + dx, c.1 + dz));
    }
    points.push(at(c.0 + 0.0131, c.1));
    let photons: Vec<Photon> = (points.iter().enumerate())
        .map(|(i, &p)| {
            let power = Rgb::new(1.0 + i as f32, 2.0, 3.0) * 1e-3;
            Photon::new(p, power, Vec3::Y, Vec3::Y, PathKind::Indirect, 2)
        })
        .collect();
    let map = one_part_map(photons);
    let bsdf = Bsdf::diffuse(Rgb::splat(0.5));
    let settings = PhotonSettings {
        lookup_size: 4,
        ..Default::default()
    };
    let mut cache = GatherCache::new();
    let mut hint = 0.0;
    let (mut s, mut t) = (NearestPhotons::new(1), NearestPhotons::new(1));
    for p in [at(a.0, a.1), at(c.0, c.1), at(c.0 + 0.001, c.1)] {
        let q = GatherQuery::with_settings(&settings, p, Vec3::Y, Vec3::Y, None, 0.3);
        let plain = estimate_radiance(&map, &bsdf, &q, &NoObserver, &mut t, &mut 0.0);
        let reused =
            estimate_radiance_reusing(&map, &bsdf, &q, &NoObserver, &mut s, &mut hint, &mut cache);
        assert_eq!(plain.to_array(), reused.to_array(), "at {p}");
    }
}

/// Clumps of very different density on one plane, walked with small steps and frequent jumps
/// (so that lists are made from the radius guesses of other places): every estimate, running
/// sums past a list's edge included, is the plain one, bit for bit.
#[test]
fn running_sums_past_the_list_edge_give_the_plain_estimate() {
    let mut rng = Rng::stream(11, 12, 13);
    let mut photons = Vec::new();
    for _ in 0..40 {
        let c = Vec3::new(rng.next_f32() * 1.6 - 0.8, -1.0, rng.next_f32() * 1.6 - 0.8);
        let spread = 0.005 + 0.1 * rng.next_f32() * rng.next_f32();
        for _ in 0..(50 + (rng.next_f32() * 1500.0) as usize) {
            let o = Vec3::new(rng.next_f32() - 0.5, 0.0, rng.next_f32() - 0.5) * spread;
            let power = Rgb::new(rng.next_f32(), 0.5, 1.0) * 1e-3;
            photons.push(Photon::new(
                c + o,
                power,
                Vec3::Y,
                Vec3::Y,
                PathKind::Indirect,
                2,
            ));
        }
    }
    let map = one_part_map(photons);
    let bsdf = Bsdf::diffuse(Rgb::splat(0.5));
    let mut estimated = 0;
    for k in [8, 30, 90] {
        let settings = PhotonSettings {
            lookup_size: k,
            ..Default::default()
        };
        let mut cache = GatherCache::new();
        let (mut hint, mut hint_plain) = (0.0, 0.0);
        let (mut a, mut b) = (NearestPhotons::new(1), NearestPhotons::new(1));
        let mut p = Vec3::new(0.0, -1.0, 0.0);
        for step in 0..6000 {
            p += Vec3::new(rng.next_f32() - 0.5, 0.0, rng.next_f32() - 0.5) * 0.0007;
            if step % 7 == 0 {
                p = Vec3::new(rng.next_f32() * 1.6 - 0.8, -1.0, rng.next_f32() * 1.6 - 0.8);
            }
            let q = GatherQuery::with_settings(&settings, p, Vec3::Y, Vec3::Y, None, 0.3);
            let (plain, reused) = plain_and_reused(
                &map,
                &bsdf,
                &q,
                (&mut b, &mut hint_plain),
                (&mut a, &mut hint, &mut cache),
            );
            assert_eq!(
                plain.to_array().map(f32::to_bits),
                reused.to_array().map(f32::to_bits),
                "k {k}, step {step}"
            );
        }
        estimated += cache.counts().1;
    }
    assert!(estimated > 3000, "only {estimated} from the running sums");
}
