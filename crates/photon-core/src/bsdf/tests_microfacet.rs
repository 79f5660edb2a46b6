//! Tests of the microfacet BSDFs (rough conductors, rough glass, rough plastic) and thin glass:
//! χ² tests of their sampling as Mitsuba runs them, energy, Fresnel limits.
use super::*;
use crate::math::{Rng, sample_uniform_sphere};

/// The p-value of Pearson's χ² statistic `chi2` with `dof` degrees of freedom
/// (Wilson–Hilferty: (χ²/k)^⅓ is nearly normal), as Mitsuba's χ² tests compute it.
fn chi2_p_value(chi2: f64, dof: usize) -> f64 {
    let k = dof as f64;
    let z = ((chi2 / k).powf(1.0 / 3.0) - (1.0 - 2.0 / (9.0 * k))) / (2.0 / (9.0 * k)).sqrt();
    // 1 − Φ(z), by the complementary error function's continued fraction-free approximation.
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

/// erfc to 1.2 × 10⁻⁷ (Numerical Recipes' Chebyshev fit).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07
                                + t * (-1.135_203_98
                                    + t * (1.488_515_87
                                        + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

/// Mitsuba's χ² test of a BSDF's sampling: samples binned over (cos θ, φ) of the whole sphere
/// against the density its `pdf` integrates to over each bin; bins expecting fewer than 5
/// samples are pooled. Returns the p-value.
fn chi2_of_sampling(b: &Bsdf, wo: Vec3, seed: u64) -> f64 {
    chi2(b, b, wo, seed)
}

/// [`chi2_of_sampling`] with the samples of `sampler` against the density of `density` (the
/// same BSDF, unless a test shows the test can fail).
fn chi2(sampler: &Bsdf, density: &Bsdf, wo: Vec3, seed: u64) -> f64 {
    let (nc, np) = (20usize, 40usize);
    let n = 200_000usize;
    let bin = |w: Vec3| {
        let c = (((w.z + 1.0) * 0.5 * nc as f32) as usize).min(nc - 1);
        let phi = w.y.atan2(w.x).rem_euclid(std::f32::consts::TAU);
        let p = ((phi / std::f32::consts::TAU * np as f32) as usize).min(np - 1);
        c * np + p
    };
    let mut observed = vec![0f64; nc * np];
    let mut rng = Rng::stream(seed, 7, 7);
    for _ in 0..n {
        if let Some(s) = sampler.sample(wo, rng.next_2d(), Mode::Radiance) {
            assert!(!s.specular, "a glossy BSDF sampled a delta lobe");
            observed[bin(s.wi)] += 1.0;
        }
    }
    // ∫ pdf over each bin, by an 8 × 8 midpoint rule in (cos θ, φ) (dω = d cos θ dφ).
    let sub = 8;
    let mut expected = vec![0f64; nc * np];
    for (i, e) in expected.iter_mut().enumerate() {
        let (c, p) = (i / np, i % np);
        let mut s = 0.0f64;
        for a in 0..sub {
            for bb in 0..sub {
                let z = -1.0 + 2.0 * (c as f64 + (a as f64 + 0.5) / sub as f64) / nc as f64;
                let phi =
                    std::f64::consts::TAU * (p as f64 + (bb as f64 + 0.5) / sub as f64) / np as f64;
                let r = (1.0 - z * z).max(0.0).sqrt();
                let w = Vec3::new((r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32);
                s += density.pdf(wo, w) as f64;
            }
        }
        let area = 2.0 / nc as f64 * std::f64::consts::TAU / np as f64;
        *e = s / (sub * sub) as f64 * area * n as f64;
    }
    // Pool the small bins, as Mitsuba does, and sum Pearson's statistic.
    let mut order: Vec<usize> = (0..expected.len()).collect();
    order.sort_by(|a, b| expected[*a].total_cmp(&expected[*b]));
    let (mut pool_e, mut pool_o, mut stat, mut dof) = (0.0, 0.0, 0.0, 0usize);
    for i in order {
        if expected[i] < 5.0 || pool_e > 0.0 {
            pool_e += expected[i];
            pool_o += observed[i];
            if pool_e >= 5.0 {
                stat += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
                dof += 1;
                (pool_e, pool_o) = (0.0, 0.0);
            }
            continue;
        }
        stat += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
        dof += 1;
    }
    chi2_p_value(stat, dof.max(2) - 1)
}

fn rough(kind: MicrofacetKind, ax: f32, ay: f32, material: Option<(Rgb, Rgb)>) -> Bsdf {
    let (eta, k) = material.unwrap_or((Rgb::ZERO, Rgb::ONE));
    Bsdf::of(BsdfKind::Conductor(Conductor {
        distribution: Some(Microfacet {
            kind,
            alpha_x: ax,
            alpha_y: ay,
        }),
        eta,
        k,
        specular: Rgb::ONE,
    }))
}

#[test]
fn rough_conductors_sample_what_they_evaluate_by_chi2() {
    let gold = (Rgb::new(0.143, 0.375, 1.442), Rgb::new(3.983, 2.386, 1.603));
    let cases = [
        rough(MicrofacetKind::Ggx, 0.3, 0.3, None),
        rough(MicrofacetKind::Ggx, 0.1, 0.4, Some(gold)),
        rough(MicrofacetKind::Beckmann, 0.25, 0.25, None),
        rough(MicrofacetKind::Beckmann, 0.5, 0.15, Some(gold)),
    ];
    for (i, b) in cases.iter().enumerate() {
        for (j, &cz) in [0.9f32, 0.5, 0.15].iter().enumerate() {
            let wo = Vec3::new(
                (1.0 - cz * cz).sqrt() * 0.6,
                (1.0 - cz * cz).sqrt() * 0.8,
                cz,
            );
            let p = chi2_of_sampling(b, wo, (i * 10 + j) as u64);
            assert!(p > 0.01, "{b:?} cos {cz}: χ² p-value {p}");
        }
    }
}

#[test]
fn a_wrongly_sampled_lobe_fails_the_chi2_test() {
    // The test can fail: GGX samples against Beckmann's density (same roughness) are caught.
    let ggx = rough(MicrofacetKind::Ggx, 0.3, 0.3, None);
    let beckmann = rough(MicrofacetKind::Beckmann, 0.3, 0.3, None);
    let wo = Vec3::new(0.3, 0.0, 0.95).normalize();
    assert!(chi2(&ggx, &ggx, wo, 3) > 0.01);
    let p = chi2(&ggx, &beckmann, wo, 3);
    assert!(p < 1e-6, "p-value {p}");
}

#[test]
fn rough_conductors_conserve_energy_and_their_weights_match_eval() {
    let mut rng = Rng::stream(12, 1, 1);
    for b in [
        rough(MicrofacetKind::Ggx, 0.5, 0.5, None),
        rough(MicrofacetKind::Beckmann, 0.05, 0.05, None),
        rough(MicrofacetKind::Ggx, 0.02, 0.3, None),
    ] {
        for &cz in &[1.0f32, 0.5, 0.1] {
            let wo = Vec3::new((1.0 - cz * cz).sqrt(), 0.0, cz);
            let n = 100_000;
            let mut albedo = Rgb::ZERO;
            for _ in 0..n {
                if let Some(s) = b.sample(wo, rng.next_2d(), Mode::Radiance) {
                    let expect = b.eval(wo, s.wi) * s.wi.z / b.pdf(wo, s.wi);
                    assert!(
                        (s.weight - expect).abs().max_element()
                            < 1e-3 * (1.0 + expect.max_element())
                    );
                    albedo += s.weight;
                }
            }
            let albedo = albedo / n as f32;
            // A perfect reflector's rough surface loses only what masking hides (single scattering).
            assert!(
                albedo.max_element() <= 1.0 + 0.01,
                "{b:?} cos {cz}: {albedo}"
            );
            assert!(albedo.min_element() > 0.5, "{b:?} cos {cz}: {albedo}");
        }
    }
    // Fresnel limits: a conductor's reflectance goes to 1 at grazing incidence.
    let gold = fresnel_conductor(
        1e-4,
        Rgb::new(0.143, 0.375, 1.442),
        Rgb::new(3.983, 2.386, 1.603),
    );
    assert!(gold.min_element() > 0.99, "{gold}");
    assert!(
        (fresnel_conductor(1.0, Rgb::ZERO, Rgb::ONE) - Rgb::ONE)
            .abs()
            .max_element()
            < 1e-6
    );
}

#[test]
fn a_thin_sheet_of_glass_reflects_its_inner_bounces_and_passes_the_rest_straight() {
    let b = Bsdf::of(BsdfKind::ThinDielectric { eta: 1.5 });
    let mut rng = Rng::stream(2, 3, 4);
    for &cz in &[0.95f32, -0.95, 0.3, -0.3] {
        let wo = Vec3::new((1.0 - cz * cz).sqrt(), 0.0, cz);
        let r = fresnel_dielectric(cz.abs(), 1.5).0;
        let n = 100_000;
        let mut reflected = 0;
        for _ in 0..n {
            let s = b.sample(wo, rng.next_2d(), Mode::Radiance).unwrap();
            assert_eq!(s.weight, Rgb::ONE);
            if s.transmitted {
                assert_eq!(s.wi, -wo, "undeflected");
            } else {
                assert_eq!(s.wi, Vec3::new(-wo.x, -wo.y, wo.z));
                reflected += 1;
            }
        }
        // R' = R + T R T + T R³ T + … = 2R / (1 + R), from either side.
        let want = 2.0 * r / (1.0 + r);
        assert!(
            (reflected as f32 / n as f32 - want).abs() < 0.005,
            "cos {cz}"
        );
    }
    assert!(b.is_specular() && b.eval(Vec3::Z, Vec3::Z) == Rgb::ZERO);
}

fn rough_glass(kind: MicrofacetKind, alpha: f32, eta: f32) -> Bsdf {
    Bsdf::of(BsdfKind::RoughDielectric(RoughDielectric {
        distribution: Microfacet {
            kind,
            alpha_x: alpha,
            alpha_y: alpha,
        },
        eta,
    }))
}

#[test]
fn rough_glass_samples_what_it_evaluates_by_chi2_from_both_sides() {
    for (i, b) in [
        rough_glass(MicrofacetKind::Ggx, 0.3, 1.5),
        rough_glass(MicrofacetKind::Beckmann, 0.2, 1.33),
    ]
    .iter()
    .enumerate()
    {
        // Outside, and inside below and past the critical angle (about 42° for 1.5).
        for (j, &cz) in [0.8f32, 0.3, -0.9, -0.6].iter().enumerate() {
            let wo = Vec3::new((1.0 - cz * cz).sqrt(), 0.0, cz);
            let p = chi2_of_sampling(b, wo, (40 + i * 10 + j) as u64);
            assert!(p > 0.01, "{b:?} cos {cz}: χ² p-value {p}");
        }
    }
}

#[test]
fn rough_glass_keeps_power_and_its_weights_match_eval() {
    let mut rng = Rng::stream(13, 1, 1);
    let b = rough_glass(MicrofacetKind::Ggx, 0.2, 1.5);
    for &cz in &[0.9f32, 0.4, -0.9, -0.4] {
        let wo = Vec3::new((1.0 - cz * cz).sqrt(), 0.0, cz);
        let n = 100_000;
        let mut power = Rgb::ZERO;
        for _ in 0..n {
            let u = rng.next_2d();
            if let Some(s) = b.sample(wo, u, Mode::Radiance) {
                let expect = b.eval(wo, s.wi) * s.wi.z.abs() / b.pdf(wo, s.wi);
                assert!(
                    (s.weight - expect).abs().max_element() < 1e-3 * (1.0 + expect.max_element())
                );
            }
            if let Some(s) = b.sample(wo, u, Mode::Power) {
                power += s.weight;
            }
        }
        // Power is kept up to what masking loses (single scattering): between 0.85 and 1.
        let kept = power / n as f32;
        assert!(kept.x <= 1.0 + 0.01 && kept.x > 0.85, "cos {cz}: {kept}");
    }
    // Nearly smooth, it reflects what a smooth interface does at normal incidence (4 %).
    let smooth = rough_glass(MicrofacetKind::Ggx, 0.001, 1.5);
    let mut reflected = 0.0;
    for _ in 0..100_000 {
        if let Some(s) = smooth.sample(Vec3::Z, rng.next_2d(), Mode::Power)
            && !s.transmitted
        {
            reflected += s.weight.x;
        }
    }
    assert!((reflected / 100_000.0 - 0.04).abs() < 0.005, "{reflected}");
}

fn rough_plastic(kind: MicrofacetKind, alpha: f32, diffuse: Rgb, nonlinear: bool) -> Bsdf {
    let d = Microfacet {
        kind,
        alpha_x: alpha,
        alpha_y: alpha,
    };
    Bsdf::of(BsdfKind::RoughPlastic(RoughPlastic::new(
        diffuse,
        None,
        1.5,
        nonlinear,
        d,
        (diffuse, None),
    )))
}

#[test]
fn rough_plastic_samples_what_it_evaluates_by_chi2_and_conserves_energy() {
    let mut rng = Rng::stream(21, 2, 2);
    for (i, b) in [
        rough_plastic(
            MicrofacetKind::Beckmann,
            0.2,
            Rgb::new(0.8, 0.2, 0.1),
            false,
        ),
        rough_plastic(MicrofacetKind::Ggx, 0.1, Rgb::ONE, true),
    ]
    .iter()
    .enumerate()
    {
        for (j, &cz) in [0.9f32, 0.4, 0.1].iter().enumerate() {
            let wo = Vec3::new((1.0 - cz * cz).sqrt(), 0.0, cz);
            let p = chi2_of_sampling(b, wo, (60 + i * 10 + j) as u64);
            assert!(p > 0.01, "{b:?} cos {cz}: χ² p-value {p}");
            let n = 100_000;
            let mut albedo = Rgb::ZERO;
            for _ in 0..n {
                if let Some(s) = b.sample(wo, rng.next_2d(), Mode::Power) {
                    albedo += s.weight;
                }
            }
            let albedo = albedo / n as f32;
            assert!(
                albedo.max_element() <= 1.0 + 0.01,
                "{b:?} cos {cz}: {albedo}"
            );
        }
        for _ in 0..1000 {
            let (wo, wi) = (
                sample_uniform_sphere(rng.next_2d()),
                sample_uniform_sphere(rng.next_2d()),
            );
            let (a, c) = (b.eval(wo, wi), b.eval(wi, wo));
            assert!(
                (a - c).abs().max_element() <= 1e-4 * a.max_element().max(1.0),
                "reciprocity"
            );
        }
    }
}
