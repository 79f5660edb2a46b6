//! Unit tests of the adaptive radius: it widens where the density is even and narrows where a
//! wide disc would reach across a change, and lowers the error against the fixed k it starts
//! from in both cases.

use super::tests::map_of;
use super::*;
use crate::math::Rng;
use crate::observe::NoObserver;

/// Photons on the plane z = 0 over [-2, 2]², `density(x)` per unit area (at most `peak`),
/// each of power 1 (kept with probability `density(x) / peak`), so the flux density is
/// `density(x)` on average.
fn plane(peak: f32, density: impl Fn(f32) -> f32, seed: u64) -> PhotonMap {
    let mut rng = Rng::stream(seed, 3, 4);
    let n = (peak * 16.0) as usize;
    let photons = (0..n)
        .filter_map(|_| {
            let p = Vec3::new(rng.next_f32() * 4.0 - 2.0, rng.next_f32() * 4.0 - 2.0, 0.0);
            (rng.next_f32() * peak < density(p.x)).then_some(p)
        })
        .map(|p| Photon::new(p, Rgb::ONE, Vec3::Z, Vec3::Z, PathKind::Indirect, 1))
        .collect();
    map_of(photons)
}

fn query(x: f32, k: usize, adaptive: bool) -> GatherQuery {
    GatherQuery {
        p: Vec3::new(x, 0.0, 0.0),
        n: Vec3::Z,
        wo: Vec3::Z,
        k: if adaptive { adaptive::gathered(k) } else { k },
        max_d2: 1.0,
        kind: None,
        normal_cos: None,
        filter: FilterKind::None,
        shape: GatherShape::Sphere,
        boundary: false,
        adaptive: adaptive.then_some(k),
    }
}

/// The flux density at `x` over many maps, for a fixed k, the adaptive radius and the widest
/// fixed k it may choose (4k): mean squared relative error of each, and the adaptive choices'
/// mean k.
fn errors(density: &dyn Fn(f32) -> f32, peak: f32, x: f32, truth: f32) -> [f32; 4] {
    const K: usize = 60;
    let (mut fixed, mut adapt, mut chosen, mut widest) = (0.0, 0.0, 0.0, 0.0);
    let maps = 24;
    let mut scratch = NearestPhotons::new(K);
    for seed in 0..maps {
        let map = plane(peak, density, seed);
        let e = |q: &GatherQuery, scratch: &mut NearestPhotons| {
            gather(&map, q, &NoObserver, scratch);
            if let Some(k) = q.adaptive {
                adaptive::choose(&map, q, k, scratch);
            }
            let r2 = scratch.gather_r2(q.max_d2);
            let sum: f32 = scratch.found_unsorted.len() as f32;
            (sum / (PI * r2) - truth) / truth
        };
        fixed += e(&query(x, K, false), &mut scratch).powi(2);
        widest += e(&query(x, adaptive::gathered(K), false), &mut scratch).powi(2);
        adapt += e(&query(x, K, true), &mut scratch).powi(2);
        chosen += adaptive_choice(&map, &query(x, K, true)).map_or(0, |c| c.k) as f32;
    }
    let m = maps as f32;
    [fixed / m, adapt / m, chosen / m, widest / m]
}

/// An even density: nothing to be sure of as bias, so the widest candidate (4k) is taken
/// nearly always, and the error falls by about the 4 the photon count rises by.
#[test]
fn an_even_density_takes_the_widest_disc() {
    let [fixed, adapt, chosen, _] = errors(&|_| 4000.0, 4000.0, 0.0, 4000.0);
    assert!(chosen > 0.9 * 240.0, "mean k {chosen}");
    assert!(
        adapt < fixed / 2.5,
        "adaptive {adapt} against k = 60 {fixed}"
    );
}

/// A step: ten times the density for x > 0. At a point on the dark side, the disc of k photons
/// stays clear of it but that of 4k reaches into the bright half; the adaptive estimate must
/// widen only as far as is safe and beat both the fixed k and the widest disc (measured:
/// error 0.020 against 0.029 for k = 60, mean k 172 of 240).
#[test]
fn a_step_in_density_narrows_the_disc() {
    let density = |x: f32| if x > 0.0 { 20_000.0 } else { 2_000.0 };
    // k = 60 at 2000 per unit area: r ≈ 0.098, 4k: r ≈ 0.195; the point lies 0.15 from the step.
    let [fixed, adapt, chosen, widest] = errors(&density, 20_000.0, -0.15, 2000.0);
    assert!(chosen < 0.8 * 240.0, "mean k {chosen}");
    assert!(
        adapt < fixed && adapt < widest,
        "adaptive {adapt} against k = 60 {fixed} and k = 240 {widest}"
    );
}
