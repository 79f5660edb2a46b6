//! Mitsuba's smooth `plastic`: a diffuse base under a smooth dielectric coat.
//!
//! The coat reflects a fraction `F(θ)` (Fresnel) as a mirror; what it lets through reaches the
//! diffuse base, which scatters it back out through the coat (inner reflections included by
//! `1 / (1 − F_dr,int)`, or `1 / (1 − ρ F_dr,int)` when `nonlinear`). So the non-delta part is
//! `f = ρ' (1 − F(θ_i)) (1 − F(θ_o)) / (π η²)`, and it is not quite Lambertian: where photons
//! estimate it ([`Plastic::eval_estimate`]) the incoming factor `1 − F(θ_i)` is replaced by its
//! cosine-weighted mean `1 − F_dr,ext`, exact for light arriving diffusely.

use super::fresnel_dielectric;
use crate::math::Rgb;
use glam::Vec3;
use std::f32::consts::FRAC_1_PI;

/// A smooth plastic's parameters, with the constants derived from them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plastic {
    /// Diffuse reflectance ρ of the base.
    pub diffuse: Rgb,
    /// Scales the coat's specular reflection (1 for a physical coat).
    pub specular: Rgb,
    /// Relative index of the coat, `int_ior / ext_ior`.
    pub eta: f32,
    /// Mitsuba's `nonlinear`: account for the colour shift of repeated inner bounces.
    pub nonlinear: bool,
    /// Diffuse Fresnel reflectance seen from inside the coat, `F_dr(1/η)`.
    pub fdr_int: f32,
    /// Diffuse Fresnel reflectance seen from outside, `F_dr(η)`.
    pub fdr_ext: f32,
    /// The probability weight of the coat against the base when sampling, from their mean
    /// reflectances (Mitsuba's `specular_sampling_weight`).
    pub specular_weight: f32,
}

/// The diffuse Fresnel reflectance `∫ F(θ) 2 cos θ sin θ dθ` for relative index `eta`, by the
/// midpoint rule (1024 steps in cos² θ, where the integrand is smooth).
pub fn diffuse_fresnel(eta: f32) -> f32 {
    let n = 1024;
    let mut s = 0.0f64;
    for i in 0..n {
        // With x = cos² θ, 2 cos θ sin θ dθ = dx.
        let x = (i as f64 + 0.5) / n as f64;
        s += fresnel_dielectric(x.sqrt() as f32, eta).0 as f64;
    }
    (s / n as f64) as f32
}

/// The sampling weight of a coat against its base, from the mean reflectances (the base's,
/// and the coat's scale, 1 if not given), as Mitsuba's `specular_sampling_weight`.
fn coat_weight((diffuse, specular): (Rgb, Option<Rgb>)) -> f32 {
    let d = diffuse.element_sum() / 3.0;
    let s = specular.map_or(1.0, |s| s.element_sum() / 3.0);
    s / (d + s).max(1e-12)
}

/// The probability of sampling a coat that reflects `r` of the light, against the base that
/// gets the rest, with the coat's sampling weight `w` (Mitsuba's choice for both plastics).
fn coat_choice(r: f32, w: f32) -> f32 {
    let (ps, pd) = (r * w, (1.0 - r) * (1.0 - w));
    if ps + pd > 0.0 { ps / (ps + pd) } else { 0.0 }
}

/// ρ / (π η² (1 − r)) or, `nonlinear`, ρ / (π η² (1 − ρ r)): a base seen under a coat that
/// reflects `r` of the light back down, its inner bounces summed.
fn under_coat(diffuse: Rgb, r: f32, nonlinear: bool, eta: f32) -> Rgb {
    let d = if nonlinear {
        diffuse / (Rgb::ONE - diffuse * r)
    } else {
        diffuse / (1.0 - r)
    };
    d * (FRAC_1_PI / (eta * eta))
}

impl Plastic {
    /// A plastic of base `diffuse`, coat scale `specular` (`None`: 1), index `eta`; the means
    /// of the two reflectances (over their textures) set the sampling weight.
    pub fn new(
        diffuse: Rgb,
        specular: Option<Rgb>,
        eta: f32,
        nonlinear: bool,
        means: (Rgb, Option<Rgb>),
    ) -> Self {
        Self {
            diffuse,
            specular: specular.unwrap_or(Rgb::ONE),
            eta,
            nonlinear,
            fdr_int: diffuse_fresnel(1.0 / eta),
            fdr_ext: diffuse_fresnel(eta),
            specular_weight: coat_weight(means),
        }
    }

    /// Fresnel reflectance of the coat for a direction with cosine `cos` (front side).
    #[inline]
    fn fresnel(&self, cos: f32) -> f32 {
        fresnel_dielectric(cos, self.eta).0
    }

    /// ρ' / (π η²): the base's reflectance with the inner bounces, over π and η².
    fn base(&self) -> Rgb {
        under_coat(self.diffuse, self.fdr_int, self.nonlinear, self.eta)
    }

    /// The non-delta part `f(wo, wi)` for both directions on the front side (local frame).
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        self.base() * ((1.0 - self.fresnel(wo.z)) * (1.0 - self.fresnel(wi.z)))
    }

    /// What the photon estimate multiplies power with: [`Plastic::eval`] with the incoming
    /// factor replaced by its mean over diffusely arriving light.
    pub fn eval_estimate(&self, wo: Vec3) -> Rgb {
        self.base() * ((1.0 - self.fresnel(wo.z)) * (1.0 - self.fdr_ext))
    }

    /// The probability of sampling the coat's mirror reflection for `cos_o`.
    pub fn specular_probability(&self, cos_o: f32) -> f32 {
        coat_choice(self.fresnel(cos_o), self.specular_weight)
    }

    /// The coat's mirror weight, `F(θ_o)` times its scale (the delta lobe's `f cos / δ`).
    pub fn coat(&self, cos_o: f32) -> Rgb {
        self.specular * self.fresnel(cos_o)
    }
}

/// How many cosines the rough coat's transmittance is tabulated at (Mitsuba's resolution).
const TABLE: usize = 64;

/// Mitsuba's `roughplastic`: the diffuse base under a rough dielectric coat. The coat's
/// reflection is the microfacet lobe `F D G / (4 cos θ_i cos θ_o)`; the base is seen through
/// the coat's transmittance `T(cos θ)` on the way in and out, with the coat's inner
/// reflectance `R_int` bouncing light back down: `ρ T(θ_i) T(θ_o) / (π η² (1 − R_int))`.
/// `T` and `R_int` are integrated from the rough dielectric itself when the BSDF is made
/// (64 cosines, 4096 stratified samples each), as Mitsuba precomputes them.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughPlastic {
    /// Diffuse reflectance ρ of the base.
    pub diffuse: Rgb,
    /// Scales the coat's reflection.
    pub specular: Rgb,
    /// Relative index of the coat.
    pub eta: f32,
    /// Mitsuba's `nonlinear`.
    pub nonlinear: bool,
    /// The coat's roughness.
    pub distribution: super::Microfacet,
    /// The coat's transmittance from outside at `cos θ = i / 63`.
    transmittance: std::sync::Arc<[f32; TABLE]>,
    /// Its cosine-weighted mean (what the photon estimate uses for incoming light).
    mean_transmittance: f32,
    /// The coat's hemispherical reflectance from inside.
    internal_reflectance: f32,
    /// The coat's sampling weight against the base, from their mean reflectances.
    specular_weight: f32,
}

impl RoughPlastic {
    /// A rough plastic of base `diffuse`, coat scale `specular` (`None`: 1), index `eta` and
    /// roughness `distribution`; `means` as [`Plastic::new`]'s.
    pub fn new(
        diffuse: Rgb,
        specular: Option<Rgb>,
        eta: f32,
        nonlinear: bool,
        distribution: super::Microfacet,
        means: (Rgb, Option<Rgb>),
    ) -> Self {
        let coat = |eta: f32| super::RoughDielectric { distribution, eta };
        // Power carried across (or back) by the interface for a direction of cosine μ, by a
        // stratified 64 × 64 grid of the interface's own sampling.
        let split = |b: &super::RoughDielectric, mu: f32, below: bool| -> (f32, f32) {
            let mu = mu.max(1e-4);
            let z = if below { -mu } else { mu };
            let wo = Vec3::new((1.0 - mu * mu).max(0.0).sqrt(), 0.0, z);
            let n = 64;
            let (mut t, mut r) = (0.0f64, 0.0f64);
            for i in 0..n {
                for j in 0..n {
                    let u =
                        glam::Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
                    if let Some((_, w, crossed)) = b.sample(wo, u, true) {
                        if crossed {
                            t += w.x as f64;
                        } else {
                            r += w.x as f64;
                        }
                    }
                }
            }
            ((t / (n * n) as f64) as f32, (r / (n * n) as f64) as f32)
        };
        let outside = coat(eta);
        let mut transmittance = [0.0f32; TABLE];
        for (i, t) in transmittance.iter_mut().enumerate() {
            *t = split(&outside, i as f32 / (TABLE - 1) as f32, false).0;
        }
        // ∫ T(μ) 2μ dμ and ∫ R_inside(μ) 2μ dμ by the midpoint rule over the same cosines.
        let mut mean_t = 0.0;
        let mut r_int = 0.0;
        for i in 0..TABLE {
            let mu = (i as f32 + 0.5) / TABLE as f32;
            mean_t += lerp_table(&transmittance, mu) * 2.0 * mu / TABLE as f32;
            r_int += split(&outside, mu, true).1 * 2.0 * mu / TABLE as f32;
        }
        Self {
            diffuse,
            specular: specular.unwrap_or(Rgb::ONE),
            eta,
            nonlinear,
            distribution,
            transmittance: std::sync::Arc::new(transmittance),
            mean_transmittance: mean_t,
            internal_reflectance: r_int,
            specular_weight: coat_weight(means),
        }
    }

    /// The coat's transmittance for a direction of cosine `mu`.
    fn t(&self, mu: f32) -> f32 {
        lerp_table(&self.transmittance, mu)
    }

    /// ρ' / (π η²): the base with its inner bounces, over π and η².
    fn base(&self) -> Rgb {
        under_coat(
            self.diffuse,
            self.internal_reflectance,
            self.nonlinear,
            self.eta,
        )
    }

    /// The coat's lobe `f` for a front-side pair.
    fn coat(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let h = (wo + wi).normalize();
        let d = &self.distribution;
        let f = fresnel_dielectric(wo.dot(h), self.eta).0;
        self.specular * (f * d.d(h) * d.g(wo, wi, h) / (4.0 * wo.z * wi.z))
    }

    /// `f(wo, wi)` for both on the front side.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        self.coat(wo, wi) + self.base() * (self.t(wo.z) * self.t(wi.z))
    }

    /// What the photon estimate multiplies power with: the base, the incoming transmittance
    /// replaced by its mean over diffusely arriving light (the coat's lobe is traced instead).
    pub fn eval_estimate(&self, wo: Vec3) -> Rgb {
        self.base() * (self.t(wo.z) * self.mean_transmittance)
    }

    /// The probability of sampling the coat for `cos_o`.
    fn coat_probability(&self, cos_o: f32) -> f32 {
        coat_choice(1.0 - self.t(cos_o), self.specular_weight)
    }

    /// The density of [`RoughPlastic::sample`] choosing `wi`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let ps = self.coat_probability(wo.z);
        let h = (wo + wi).normalize();
        let coat = self.distribution.pdf(wo, h) / (4.0 * wo.dot(h).abs().max(1e-12));
        ps * coat + (1.0 - ps) * wi.z * FRAC_1_PI
    }

    /// A direction for a front-side `wo`: the coat's lobe or the base's cosine lobe, chosen by
    /// `u.x` (stretched back over [0, 1)); the weight is `f cos / pdf` of the mixture.
    pub fn sample(&self, wo: Vec3, u: glam::Vec2) -> Option<(Vec3, Rgb)> {
        let ps = self.coat_probability(wo.z);
        let wi = if u.x < ps {
            let h = self.distribution.sample(wo, glam::Vec2::new(u.x / ps, u.y));
            2.0 * wo.dot(h) * h - wo
        } else {
            let uu = glam::Vec2::new(((u.x - ps) / (1.0 - ps)).min(0.999_999), u.y);
            crate::math::sample_cosine_hemisphere(uu)
        };
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wo, wi);
        (pdf > 0.0).then(|| (wi, self.eval(wo, wi) * (wi.z / pdf)))
    }

    /// The coat's lobe alone, sampled from its normals: what the eye pass traces (the base
    /// comes from the photons). Weight `f_coat cos / pdf_coat`.
    pub fn sample_coat(&self, wo: Vec3, u: glam::Vec2) -> Option<(Vec3, Rgb)> {
        let h = self.distribution.sample(wo, u);
        let wi = 2.0 * wo.dot(h) * h - wo;
        if wi.z <= 0.0 || wo.dot(h) <= 0.0 {
            return None;
        }
        let pdf = self.distribution.pdf(wo, h) / (4.0 * wo.dot(h));
        (pdf > 0.0).then(|| (wi, self.coat(wo, wi) * (wi.z / pdf)))
    }
}

/// Linear interpolation of a table over `[0, 1]` at `x`.
fn lerp_table(t: &[f32; TABLE], x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0) * (TABLE - 1) as f32;
    let i = (x as usize).min(TABLE - 2);
    let f = x - i as f32;
    t[i] * (1.0 - f) + t[i + 1] * f
}
