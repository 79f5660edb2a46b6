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
        let d_mean = means.0.element_sum() / 3.0;
        let s_mean = means.1.map_or(1.0, |s| s.element_sum() / 3.0);
        Self {
            diffuse,
            specular: specular.unwrap_or(Rgb::ONE),
            eta,
            nonlinear,
            fdr_int: diffuse_fresnel(1.0 / eta),
            fdr_ext: diffuse_fresnel(eta),
            specular_weight: s_mean / (d_mean + s_mean).max(1e-12),
        }
    }

    /// Fresnel reflectance of the coat for a direction with cosine `cos` (front side).
    #[inline]
    fn fresnel(&self, cos: f32) -> f32 {
        fresnel_dielectric(cos, self.eta).0
    }

    /// ρ' / (π η²): the base's reflectance with the inner bounces, over π and η².
    fn base(&self) -> Rgb {
        let d = if self.nonlinear {
            self.diffuse / (Rgb::ONE - self.diffuse * self.fdr_int)
        } else {
            self.diffuse / (1.0 - self.fdr_int)
        };
        d * (FRAC_1_PI / (self.eta * self.eta))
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
        let f = self.fresnel(cos_o);
        let ps = f * self.specular_weight;
        let pd = (1.0 - f) * (1.0 - self.specular_weight);
        if ps + pd > 0.0 { ps / (ps + pd) } else { 0.0 }
    }

    /// The coat's mirror weight, `F(θ_o)` times its scale (the delta lobe's `f cos / δ`).
    pub fn coat(&self, cos_o: f32) -> Rgb {
        self.specular * self.fresnel(cos_o)
    }
}
