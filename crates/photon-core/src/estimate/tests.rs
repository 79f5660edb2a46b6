//! Unit tests of the radiance estimate: the query, the corner fix, boundary correction, the gather sphere.

use super::*;

/// A global map of indirect photons, each of power scale 1.
pub(super) fn map_of(photons: Vec<Photon>) -> PhotonMap {
    map_of_emitted(photons, 1)
}

/// A global map of indirect photons in one part, of `emitted` photons emitted (power scale
/// 1 / emitted).
pub(super) fn map_of_emitted(photons: Vec<Photon>, emitted: u64) -> PhotonMap {
    use crate::kdtree::KdTree;
    use crate::observe::NoObserver;
    use crate::photon::MapKind;
    use crate::photon::map::MapPart;
    PhotonMap {
        kind: MapKind::Global,
        parts: vec![MapPart {
            kind: PathKind::Indirect,
            tree: KdTree::balance(photons, &NoObserver),
            offset: 0,
        }],
        emitted,
        power_scale: 1.0 / emitted as f32,
        trace_s: 0.0,
        build_s: 0.0,
        hit_emission_cap: false,
        chain: None,
        visible_share: None,
    }
}
use crate::math::{Rng, sample_uniform_sphere};

/// A query at `p` on the plane z = 0 (normal +z, seen from above) for the k nearest photons of
/// any kind within radius 1, plain sphere and no filter, the boundary correction as given.
fn plane_query(p: Vec3, k: usize, boundary: bool) -> GatherQuery {
    GatherQuery {
        p,
        n: Vec3::Z,
        wo: Vec3::Z,
        k,
        max_d2: 1.0,
        kind: None,
        normal_cos: None,
        filter: FilterKind::None,
        shape: GatherShape::Sphere,
        boundary,
        adaptive: None,
    }
}

/// The wedges are 11.25° each: equally many of evenly spread angles fall in every one.
#[test]
fn sectors_are_equal_wedges() {
    let mut count = [0usize; SECTORS];
    let n = 16_000;
    for i in 0..n {
        let a = (i as f32 + 0.5) / n as f32 * 2.0 * PI;
        count[sector(a.cos(), a.sin())] += 1;
    }
    assert!(count.iter().all(|c| *c == n / SECTORS), "{count:?}");
}

/// The covered fraction against the exact area of the disc on the surface, averaged over
/// points at each distance from a straight edge and from a right-angled corner, with
/// photons spread evenly (k = 200). The old 16-wedge rule (a wedge with any photon beyond
/// r/2 counted whole) was 15–40 % off between r/2 and r from an edge or corner; this must
/// stay within 3 % near an edge and 6 % near a corner (15 % at its apex, see the bound),
/// and at 1 (± 1.5 %) in the open.
#[test]
fn coverage_follows_edges_and_corners() {
    use crate::observe::NoObserver;
    const DENSITY: f32 = 25_000.0;
    const K: usize = 200;
    let mut rng = Rng::stream(5, 6, 7);
    // The surface: x < 0 (an edge along y), and for the corner also y < 0.
    let plane = |corner: bool, rng: &mut Rng| -> PhotonMap {
        let n = (DENSITY * 16.0) as usize;
        let photons = (0..n)
            .map(|_| Vec3::new(rng.next_f32() * 4.0 - 4.0, rng.next_f32() * 4.0 - 2.0, 0.0))
            .filter(|p| !corner || p.y < 0.0)
            .map(|p| Photon::new(p, Rgb::ONE, Vec3::Z, Vec3::Z, PathKind::Indirect, 1))
            .collect();
        map_of(photons)
    };
    // The exact fraction of the disc of radius r around (px, py) on the surface, by a grid.
    let exact = |corner: bool, px: f32, py: f32, r: f32| -> f32 {
        let (mut inside, mut total) = (0u32, 0u32);
        for ix in 0..200 {
            for iy in 0..200 {
                let (dx, dy) = (
                    (ix as f32 + 0.5) / 100.0 - 1.0,
                    (iy as f32 + 0.5) / 100.0 - 1.0,
                );
                if dx * dx + dy * dy < 1.0 {
                    total += 1;
                    let (x, y) = (px + dx * r, py + dy * r);
                    inside += u32::from(x < 0.0 && (!corner || y < 0.0));
                }
            }
        }
        inside as f32 / total as f32
    };
    let r_open = (K as f32 / (PI * DENSITY)).sqrt();
    let (mut wedge_error, mut hull_error) = (0.0f32, 0.0f32);
    for corner in [false, true] {
        let map = plane(corner, &mut rng);
        for t in [0.0f32, 0.25, 0.5, 0.75, 1.0, 2.0] {
            let (mut got, mut want) = (0.0, 0.0);
            for j in 0..24 {
                // Along the edge, or on the corner's diagonal, spread over 0.1 r.
                let (px, py) = if corner {
                    let d = (t + j as f32 / 240.0) * r_open;
                    (-d, -d)
                } else {
                    (-t * r_open, -1.0 + j as f32 * 0.08)
                };
                let q = plane_query(Vec3::new(px, py, 0.0), K, true);
                let mut scratch = NearestPhotons::new(K);
                gather(&map, &q, &NoObserver, &mut scratch);
                let r2 = scratch.gather_r2(1.0);
                let (c, e) = (
                    covered_fraction(&map, &q, &scratch, r2, |_, _| true),
                    exact(corner, px, py, r2.sqrt()),
                );
                got += c;
                want += e;
                wedge_error += (c / e - 1.0).abs();
                hull_error += (hull_fraction(&map, &q, &scratch, r2) / e - 1.0).abs();
            }
            let ratio = got / want;
            // At a corner's apex the two wedges the edges cut near the point count whole: 14 %.
            let bound = match (corner, t) {
                (_, 2.0) => 0.015,
                (true, 0.0) => 0.15,
                (true, _) => 0.06,
                (false, _) => 0.03,
            };
            assert!(
                (ratio - 1.0).abs() <= bound,
                "corner {corner}, {t} r from the edge: covered {:.3}, exact {:.3}",
                got / 24.0,
                want / 24.0
            );
        }
    }
    // Jensen's other suggestion, the convex hull of the photons, misses the rim between
    // the outermost photons (9 % of an open disc at k = 200) and cannot see a concave cut.
    let points = 2.0 * 6.0 * 24.0;
    let (wedge_error, hull_error) = (wedge_error / points, hull_error / points);
    println!("mean |error|: wedges {wedge_error:.3}, convex hull {hull_error:.3}");
    assert!(
        wedge_error < 0.5 * hull_error,
        "{wedge_error} vs {hull_error}"
    );
}

/// In the open, the boundary-corrected density is the plain one on average at every photon
/// count: where the search's largest radius holds only a few photons (a dim room), most of
/// the 32 wedges are empty by chance, not by an edge. Dividing by that coverage made such an
/// estimate about 32 / n times too bright (door-ajar's image 3.3 ×); at k = 120 (a full
/// search, 119 photons outlining the disc) the open disc's expected coverage is 0.977, and
/// 2 % bright. Each count is averaged over many independent photon layouts.
#[test]
fn boundary_correction_leaves_open_surfaces_alone_at_any_density() {
    use crate::observe::NoObserver;
    for (mean_found, k) in [
        (4.0f32, 1000usize),
        (12.0, 1000),
        (48.0, 1000),
        (400.0, 120),
    ] {
        let mut rng = Rng::stream(11, 12, mean_found as u64);
        // A 4 × 4 plane whose photons number `mean_found` in the unit disc on average.
        let density = mean_found / PI;
        let (mut plain, mut corrected) = (0.0f64, 0.0f64);
        for _ in 0..400 {
            let n = (density * 16.0) as usize;
            let photons = (0..n)
                .map(|_| Vec3::new(rng.next_f32() * 4.0 - 2.0, rng.next_f32() * 4.0 - 2.0, 0.0))
                .map(|p| Photon::new(p, Rgb::ONE, Vec3::Z, Vec3::Z, PathKind::Indirect, 1))
                .collect();
            let map = map_of(photons);
            for boundary in [false, true] {
                let q = plane_query(Vec3::ZERO, k, boundary);
                let mut scratch = NearestPhotons::new(k);
                let v = estimate_flux_density(&map, &q, &NoObserver, &mut scratch).x as f64;
                if boundary {
                    corrected += v;
                } else {
                    plain += v;
                }
            }
        }
        let ratio = corrected / plain;
        println!("{mean_found} photons in reach, k = {k}: corrected / plain {ratio:.4}");
        assert!(
            (ratio - 1.0).abs() < 0.02,
            "{mean_found} photons in reach, k = {k}: corrected / plain {ratio:.4}"
        );
    }
}

/// The debugger's breakdown multiplies out to the estimate with the boundary correction on:
/// beside an edge it divides by the part `cover` of the disc, and shows it.
#[test]
fn the_breakdown_shows_the_covered_part_of_the_disc() {
    use crate::bsdf::Bsdf;
    use crate::observe::NoObserver;
    let mut rng = Rng::stream(13, 14, 15);
    // A half plane x < 0 of evenly spread photons; the point on its edge.
    let photons = (0..20_000)
        .map(|_| Vec3::new(-rng.next_f32() * 2.0, rng.next_f32() * 4.0 - 2.0, 0.0))
        .map(|p| Photon::new(p, Rgb::ONE, Vec3::Z, Vec3::Z, PathKind::Indirect, 1))
        .collect();
    let map = map_of(photons);
    let bsdf = Bsdf::diffuse(Rgb::splat(0.5));
    let q = plane_query(Vec3::ZERO, 200, true);
    let e = explain_radiance(&map, &bsdf, &q);
    assert!(
        (e.cover - 0.5).abs() < 0.1,
        "an edge covers half: {}",
        e.cover
    );
    let mut scratch = NearestPhotons::new(q.k);
    let value = estimate_radiance(&map, &bsdf, &q, &NoObserver, &mut scratch, &mut 0.0);
    assert_eq!(e.value, value);
    let shown = e.brdf * e.weighted_power * e.power_scale / (e.normalization * PI * e.r2 * e.cover);
    assert!(
        (shown - value).abs().max_element() <= 1e-4 * value.max_element(),
        "{shown:?} vs {value:?}"
    );
}

/// The area of the convex hull of the found photons (in the tangent plane) over πr².
fn hull_fraction(map: &PhotonMap, q: &GatherQuery, scratch: &NearestPhotons, r2: f32) -> f32 {
    let frame = Frame::from_normal(q.n);
    let mut pts: Vec<(f32, f32)> = scratch
        .found_unsorted
        .iter()
        .map(|f| {
            let d = frame.to_local(map.photon(f.index).pos() - q.p);
            (d.x, d.y)
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let cross = |o: (f32, f32), a: (f32, f32), b: (f32, f32)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    // Andrew's monotone chain: the lower hull left to right, then the upper back.
    let mut hull: Vec<(f32, f32)> = Vec::new();
    for pass in [true, false] {
        let start = hull.len();
        let ordered: Vec<_> = if pass {
            pts.clone()
        } else {
            pts.iter().rev().copied().collect()
        };
        for p in ordered {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    let area: f32 = (0..hull.len())
        .map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum();
    0.5 * area / (PI * r2)
}

/// In a corner the sphere reaches photons on the wall; the disc keeps to within r/5 of the
/// floor's plane, with no help from the corner fix.
#[test]
fn the_disc_gather_stays_near_the_tangent_plane() {
    use crate::observe::NoObserver;
    let mut rng = Rng::stream(9, 9, 9);
    let mut photons = Vec::new();
    for _ in 0..4000 {
        let (a, b) = (rng.next_f32(), rng.next_f32() - 0.5);
        photons.push(Photon::new(
            Vec3::new(a, b, 0.0),
            Rgb::ONE,
            Vec3::Z,
            Vec3::Z,
            PathKind::Indirect,
            1,
        ));
        photons.push(Photon::new(
            Vec3::new(0.0, b, a),
            Rgb::ONE,
            Vec3::X,
            Vec3::X,
            PathKind::Indirect,
            1,
        ));
    }
    let map = map_of(photons);
    let q = |shape| GatherQuery {
        p: Vec3::new(0.05, 0.0, 0.0),
        n: Vec3::Z,
        wo: Vec3::Z,
        k: 100,
        max_d2: 0.3 * 0.3,
        kind: None,
        normal_cos: None,
        filter: FilterKind::None,
        shape,
        boundary: false,
        adaptive: None,
    };
    let mut scratch = NearestPhotons::new(100);
    let on_wall = |scratch: &NearestPhotons| {
        scratch
            .found_unsorted
            .iter()
            .filter(|f| map.photon(f.index).pos().z > 0.01)
            .count()
    };
    gather(&map, &q(GatherShape::Sphere), &NoObserver, &mut scratch);
    assert!(on_wall(&scratch) > 10, "the sphere reaches the wall");
    gather(&map, &q(GatherShape::Disc), &NoObserver, &mut scratch);
    let r = scratch.gather_r2(0.09).sqrt();
    assert!(scratch.is_full());
    for f in &scratch.found_unsorted {
        assert!(map.photon(f.index).pos().z <= r / 5.0 + 1e-5);
    }
}

/// The same-code fast path of the corner fix never admits a photon the full test would
/// reject, for every threshold it is used with.
#[test]
fn coded_admission_agrees_with_the_decoded_normal() {
    let mut rng = Rng::stream(3, 1, 4);
    for _ in 0..20_000 {
        let n = sample_uniform_sphere(rng.next_2d());
        // A photon whose normal is the query normal, or a nearby one with the same code.
        let jitter = sample_uniform_sphere(rng.next_2d()) * 0.004;
        let ph = Photon::new(
            Vec3::ZERO,
            Rgb::ONE,
            n,
            (n + jitter).normalize(),
            PathKind::Indirect,
            1,
        );
        for c in [0.0f32, 0.5, 0.9, 0.99, 0.998] {
            let q = GatherQuery {
                p: Vec3::ZERO,
                n,
                wo: n,
                k: 1,
                max_d2: 1.0,
                kind: None,
                normal_cos: Some(c),
                filter: FilterKind::None,
                shape: GatherShape::Sphere,
                boundary: false,
                adaptive: None,
            };
            let code = encode_normal_code(n);
            if q.admit_coded(&ph, code).is_ok() {
                assert!(
                    ph.normal().dot(n) >= c - 1e-3,
                    "threshold {c}: admitted at cos {}",
                    ph.normal().dot(n)
                );
            }
        }
    }
}
