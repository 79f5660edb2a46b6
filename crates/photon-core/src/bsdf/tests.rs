//! BSDF tests: sampling matches evaluation, reciprocity, energy, one-sidedness.
use super::*;

/// `pdf` is the density `sample` draws with: every sample's weight is f cos θ / pdf, and
/// the density integrates to one over the hemisphere.
#[test]
fn pdf_matches_sampling() {
    let bsdfs = [
        Bsdf::diffuse(Rgb::new(0.7, 0.5, 0.3)),
        Bsdf {
            kind: BsdfKind::Phong {
                diffuse: Rgb::splat(0.3),
                specular: Rgb::splat(0.4),
                exponent: 20.0,
            },
            twosided: false,
            textures: Default::default(),
        },
    ];
    let wo = Vec3::new(0.3, -0.2, 0.9).normalize();
    let mut rng = crate::math::Rng::stream(1, 2, 3);
    for b in &bsdfs {
        for _ in 0..2000 {
            let Some(s) = b.sample(wo, rng.next_2d(), Mode::Radiance) else {
                continue;
            };
            let expect = b.eval(wo, s.wi) * s.wi.z / b.pdf(wo, s.wi);
            assert!((s.weight - expect).abs().max_element() < 1e-3 * (1.0 + expect.max_element()));
        }
        // ∫ pdf dω over the hemisphere, by uniform hemisphere sampling.
        let n = 200_000;
        let mut sum = 0.0f64;
        for _ in 0..n {
            let u = rng.next_2d();
            let z = u.x;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let phi = std::f32::consts::TAU * u.y;
            let wi = Vec3::new(r * phi.cos(), r * phi.sin(), z);
            sum += b.pdf(wo, wi) as f64 * std::f64::consts::TAU;
        }
        let total = sum / n as f64;
        assert!((total - 1.0).abs() < 0.03, "∫ pdf = {total}");
    }
    assert_eq!(
        Bsdf {
            kind: BsdfKind::Mirror,
            twosided: false,
            textures: Default::default(),
        }
        .pdf(wo, wo),
        0.0
    );
}
use crate::math::{Rng, sample_uniform_sphere, uniform_sphere_pdf};

fn all_bsdfs() -> Vec<Bsdf> {
    let mut v = vec![
        Bsdf::diffuse(Rgb::new(0.8, 0.5, 0.2)),
        Bsdf {
            kind: BsdfKind::Phong {
                diffuse: Rgb::splat(0.3),
                specular: Rgb::splat(0.6),
                exponent: 20.0,
            },
            twosided: false,
            textures: Default::default(),
        },
        Bsdf {
            kind: BsdfKind::Phong {
                diffuse: Rgb::splat(0.0),
                specular: Rgb::splat(1.0),
                exponent: 3.0,
            },
            twosided: false,
            textures: Default::default(),
        },
    ];
    let two: Vec<Bsdf> = v
        .iter()
        .map(|b| Bsdf {
            twosided: true,
            ..b.clone()
        })
        .collect();
    v.extend(two);
    v
}

#[test]
fn reciprocity() {
    let mut rng = Rng::stream(9, 9, 9);
    for b in all_bsdfs() {
        for _ in 0..2000 {
            let wo = sample_uniform_sphere(rng.next_2d());
            let wi = sample_uniform_sphere(rng.next_2d());
            let (a, c) = (b.eval(wo, wi), b.eval(wi, wo));
            assert!(
                (a - c).abs().max_element() <= 1e-4 * a.max_element().max(1.0),
                "{b:?}"
            );
        }
    }
}

#[test]
fn energy_conservation_and_sampling_agree() {
    // ∫ f cos dω ≤ 1, estimated two ways: uniform directions and the BSDF's own sampling.
    let mut rng = Rng::stream(4, 4, 4);
    for b in all_bsdfs() {
        for &cz in &[1.0f32, 0.7, 0.3, 0.05] {
            let wo = Vec3::new((1.0 - cz * cz).sqrt(), 0.0, cz);
            let n = 200_000;
            let mut uni = Rgb::ZERO;
            let mut imp = Rgb::ZERO;
            for _ in 0..n {
                let w = sample_uniform_sphere(rng.next_2d());
                uni += b.eval(wo, w) * w.z.abs() / uniform_sphere_pdf();
                if let Some(s) = b.sample(wo, rng.next_2d(), Mode::Radiance) {
                    imp += s.weight;
                }
            }
            uni /= n as f32;
            imp /= n as f32;
            assert!(uni.max_element() <= 1.01, "{b:?} {uni}");
            assert!(
                (uni - imp).abs().max_element() < 0.02,
                "{b:?} cos {cz}: {uni} vs {imp}"
            );
        }
    }
}

#[test]
fn one_sided_back_is_black() {
    let b = Bsdf::diffuse(Rgb::ONE);
    assert_eq!(
        b.eval(Vec3::new(0.0, 0.0, -1.0), Vec3::new(0.0, 0.0, -1.0)),
        Rgb::ZERO
    );
    let t = Bsdf {
        twosided: true,
        ..b
    };
    assert!(
        t.eval(Vec3::new(0.0, 0.0, -1.0), Vec3::new(0.0, 0.6, -0.8))
            .x
            > 0.3
    );
}

#[test]
fn dielectric_is_energy_conserving_in_power_mode() {
    let mut rng = Rng::stream(1, 1, 1);
    for &eta in &[1.5f32, 1.33] {
        for &cz in &[0.9f32, 0.2, -0.9, -0.5, -0.2] {
            let wo = Vec3::new((1.0 - cz * cz).sqrt(), 0.0, cz);
            let b = Bsdf {
                kind: BsdfKind::Dielectric { eta },
                twosided: false,
                textures: Default::default(),
            };
            for _ in 0..100 {
                let s = b.sample(wo, rng.next_2d(), Mode::Power).unwrap();
                assert_eq!(s.weight, Rgb::ONE);
                assert!((s.wi.length() - 1.0).abs() < 1e-5);
                // Refraction bends toward the other side; reflection stays.
                assert_eq!(s.transmitted, s.wi.z * wo.z < 0.0);
            }
        }
    }
}

fn plastic(diffuse: Rgb, eta: f32, nonlinear: bool) -> Bsdf {
    Bsdf::of(BsdfKind::Plastic(Plastic::new(
        diffuse,
        None,
        eta,
        nonlinear,
        (diffuse, None),
    )))
}

#[test]
fn diffuse_fresnel_matches_its_known_values() {
    // Egan & Hilgeman's and d'Eon & Irving's fits agree on these to 0.1 %.
    assert!(
        (diffuse_fresnel(1.5) - 0.0918).abs() < 0.001,
        "{}",
        diffuse_fresnel(1.5)
    );
    assert!((diffuse_fresnel(1.0 / 1.5) - 0.5963).abs() < 0.002);
    assert!(diffuse_fresnel(1.0).abs() < 1e-6);
}

#[test]
fn plastic_samples_its_density_conserves_energy_and_is_reciprocal() {
    let mut rng = Rng::stream(5, 6, 7);
    for b in [
        plastic(Rgb::new(0.94, 0.27, 0.36), 1.9, false),
        plastic(Rgb::ONE, 1.5, false),
        plastic(Rgb::ONE, 1.5, true),
    ] {
        let BsdfKind::Plastic(p) = b.kind else {
            unreachable!()
        };
        for &cz in &[1.0f32, 0.6, 0.2, 0.05] {
            let wo = Vec3::new((1.0 - cz * cz).sqrt(), 0.0, cz);
            let n = 200_000;
            let (mut imp, mut uni, mut pdf_sum) = (Rgb::ZERO, Rgb::ZERO, 0.0f64);
            for _ in 0..n {
                if let Some(s) = b.sample(wo, rng.next_2d(), Mode::Radiance) {
                    imp += s.weight;
                    if !s.specular {
                        let expect = b.eval(wo, s.wi) * s.wi.z / b.pdf(wo, s.wi);
                        assert!(
                            (s.weight - expect).abs().max_element()
                                < 1e-3 * (1.0 + expect.max_element())
                        );
                    }
                }
                let w = sample_uniform_sphere(rng.next_2d());
                uni += b.eval(wo, w) * w.z.abs() / uniform_sphere_pdf();
                pdf_sum += (b.pdf(wo, w) / uniform_sphere_pdf()) as f64;
            }
            let (imp, uni) = (imp / n as f32, uni / n as f32 + p.coat(cz));
            // The albedo: at most 1 (a white base under a coat reflects a little less).
            assert!(imp.max_element() <= 1.0 + 0.01, "{b:?} cos {cz}: {imp}");
            assert!((imp - uni).abs().max_element() < 0.02, "{imp} vs {uni}");
            // The diffuse lobe's density integrates to its probability.
            let pd = 1.0 - p.specular_probability(cz) as f64;
            assert!((pdf_sum / n as f64 - pd).abs() < 0.02);
        }
        for _ in 0..1000 {
            let (wo, wi) = (
                sample_uniform_sphere(rng.next_2d()),
                sample_uniform_sphere(rng.next_2d()),
            );
            assert!((b.eval(wo, wi) - b.eval(wi, wo)).abs().max_element() < 1e-5);
        }
    }
}

#[test]
fn plastic_coat_follows_fresnel_and_its_estimate_is_exact_for_diffuse_light() {
    let b = plastic(Rgb::splat(0.5), 1.5, false);
    let BsdfKind::Plastic(p) = b.kind else {
        unreachable!()
    };
    // At normal incidence the coat reflects ((η − 1)/(η + 1))² = 4 %; at grazing almost all.
    assert!((p.coat(1.0).x - 0.04).abs() < 1e-4);
    assert!(p.coat(0.01).x > 0.9);
    let g = b.sample_glossy(Vec3::Z, glam::Vec2::ZERO).unwrap();
    assert!(g.specular && g.wi == Vec3::Z);
    // ∫ f cos dωi under uniform incoming light equals the estimate's factor times π.
    let wo = Vec3::new(0.6, 0.0, 0.8);
    let mut rng = Rng::stream(8, 8, 8);
    let n = 400_000;
    let mut s = Rgb::ZERO;
    for _ in 0..n {
        let w = sample_uniform_sphere(rng.next_2d());
        s += b.eval(wo, w) * w.z.abs() / uniform_sphere_pdf();
    }
    let exact = b.eval_diffuse(wo, Vec3::Z) * std::f32::consts::PI;
    assert!(
        ((s / n as f32) - exact).abs().max_element() < 2e-3,
        "{} vs {exact}",
        s / n as f32
    );
}

#[test]
fn textures_replace_the_colours_they_give() {
    use crate::texture::Texture;
    let tex = vec![Texture::Checkerboard {
        color0: Rgb::splat(0.8),
        color1: Rgb::splat(0.1),
        to_uv: glam::Affine2::IDENTITY,
    }];
    let mut b = Bsdf::diffuse(Rgb::splat(0.5));
    assert!(matches!(
        b.at(glam::Vec2::ZERO, &tex),
        std::borrow::Cow::Borrowed(_)
    ));
    b.textures.diffuse = Some(0);
    assert_eq!(
        b.at(glam::Vec2::new(0.1, 0.1), &tex).diffuse_reflectance(),
        Rgb::splat(0.8)
    );
    assert_eq!(
        b.at(glam::Vec2::new(0.6, 0.1), &tex).diffuse_reflectance(),
        Rgb::splat(0.1)
    );
}
