//! Microfacet distributions (Mitsuba's `beckmann` and `ggx`, with `alpha_u`, `alpha_v`) and the
//! rough conductor built on them.
//!
//! A rough surface is a field of tiny mirrors whose normals `m` follow `D(m)`; Smith's masking
//! `G1` says how many a direction sees. GGX normals are sampled from the distribution of
//! *visible* normals (Heitz 2018), so every sample faces the viewer and its weight is just
//! `F · G1(wi)`; Beckmann normals from `D(m) cos θ_m` (Walter et al. 2007), weighted by the
//! rest. Both are exact in expectation, as the χ² test of their densities checks.

use crate::math::Rgb;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// Which distribution of microfacet normals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MicrofacetKind {
    /// Beckmann–Spizzichino (Gaussian slopes).
    Beckmann,
    /// Trowbridge–Reitz / GGX (long tails): Mitsuba's default.
    Ggx,
}

/// A microfacet distribution: its kind and roughness along local x and y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microfacet {
    /// Beckmann or GGX.
    pub kind: MicrofacetKind,
    /// Roughness α along local x.
    pub alpha_x: f32,
    /// Roughness α along local y.
    pub alpha_y: f32,
}

/// The error function, to 1.5 × 10⁻⁷ (Abramowitz & Stegun 7.1.26).
fn erf(x: f32) -> f32 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = 1.0
        - (((((1.061_405_4 * t - 1.453_152_1) * t) + 1.421_413_8) * t - 0.284_496_74) * t
            + 0.254_829_6)
            * t
            * (-x * x).exp();
    y.copysign(x)
}

impl Microfacet {
    /// The density of normal `m` (per unit projected area: `∫ D(m) cos θ_m dm = 1`).
    pub fn d(&self, m: Vec3) -> f32 {
        if m.z <= 0.0 {
            return 0.0;
        }
        let (ax, ay) = (self.alpha_x, self.alpha_y);
        let (x, y, z2) = (m.x / ax, m.y / ay, m.z * m.z);
        match self.kind {
            MicrofacetKind::Ggx => {
                let k = x * x + y * y + z2;
                1.0 / (PI * ax * ay * k * k)
            }
            MicrofacetKind::Beckmann => (-(x * x + y * y) / z2).exp() / (PI * ax * ay * z2 * z2),
        }
    }

    /// Smith's Λ of direction `v`.
    fn lambda(&self, v: Vec3) -> f32 {
        let a2 = self.alpha_x * self.alpha_x * v.x * v.x + self.alpha_y * self.alpha_y * v.y * v.y;
        let z2 = v.z * v.z;
        if a2 <= 0.0 || z2 <= 0.0 {
            return if z2 <= 0.0 { f32::INFINITY } else { 0.0 };
        }
        // tan²θ scaled by the roughness along v's azimuth.
        let t2 = a2 / z2;
        match self.kind {
            MicrofacetKind::Ggx => 0.5 * (-1.0 + (1.0 + t2).sqrt()),
            MicrofacetKind::Beckmann => {
                let a = 1.0 / t2.sqrt();
                0.5 * (erf(a) - 1.0) + (-a * a).exp() / (2.0 * a * PI.sqrt())
            }
        }
    }

    /// The fraction of microfacets of normal `m` that direction `v` sees.
    pub fn g1(&self, v: Vec3, m: Vec3) -> f32 {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        1.0 / (1.0 + self.lambda(v))
    }

    /// Smith's masking–shadowing of the pair, separable as Mitsuba's.
    pub fn g(&self, wi: Vec3, wo: Vec3, m: Vec3) -> f32 {
        self.g1(wi, m) * self.g1(wo, m)
    }

    /// A microfacet normal for a viewer in direction `wo` (front side), from a uniform pair.
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Vec3 {
        match self.kind {
            MicrofacetKind::Ggx => self.sample_visible_ggx(wo, u),
            MicrofacetKind::Beckmann => {
                let (ax, ay) = (self.alpha_x, self.alpha_y);
                let a = 2.0 * PI * u.y;
                let phi = (ay * a.sin()).atan2(ax * a.cos());
                let (s, c) = phi.sin_cos();
                let inv_a2 = c * c / (ax * ax) + s * s / (ay * ay);
                let tan2 = -(1.0 - u.x).max(1e-12).ln() / inv_a2;
                let cos = 1.0 / (1.0 + tan2).sqrt();
                let sin = (1.0 - cos * cos).max(0.0).sqrt();
                Vec3::new(sin * c, sin * s, cos)
            }
        }
    }

    /// Heitz's sampling of GGX's visible normals: stretch the view to the unit roughness,
    /// sample the projected hemisphere, unstretch.
    fn sample_visible_ggx(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let (ax, ay) = (self.alpha_x, self.alpha_y);
        let vh = Vec3::new(ax * wo.x, ay * wo.y, wo.z).normalize();
        let len2 = vh.x * vh.x + vh.y * vh.y;
        let t1 = if len2 > 0.0 {
            Vec3::new(-vh.y, vh.x, 0.0) / len2.sqrt()
        } else {
            Vec3::X
        };
        let t2 = vh.cross(t1);
        let r = u.x.sqrt();
        let phi = 2.0 * PI * u.y;
        let p1 = r * phi.cos();
        let s = 0.5 * (1.0 + vh.z);
        let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * r * phi.sin();
        let nh = t1 * p1 + t2 * p2 + vh * (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt();
        Vec3::new(ax * nh.x, ay * nh.y, nh.z.max(1e-6)).normalize()
    }

    /// The density of [`Microfacet::sample`] for normal `m` seen from `wo`.
    pub fn pdf(&self, wo: Vec3, m: Vec3) -> f32 {
        match self.kind {
            MicrofacetKind::Ggx => {
                if wo.z <= 0.0 {
                    return 0.0;
                }
                self.g1(wo, m) * wo.dot(m).max(0.0) * self.d(m) / wo.z
            }
            MicrofacetKind::Beckmann => self.d(m) * m.z,
        }
    }
}

/// A complex number, just enough for the conductor Fresnel equations.
#[derive(Clone, Copy, Debug)]
struct C(f32, f32);

impl C {
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn sqrt(self) -> C {
        let r = (self.0 * self.0 + self.1 * self.1).sqrt();
        let re = ((r + self.0) * 0.5).max(0.0).sqrt();
        let im = ((r - self.0) * 0.5).max(0.0).sqrt().copysign(self.1);
        C(re, im)
    }
    fn norm2(self) -> f32 {
        self.0 * self.0 + self.1 * self.1
    }
    fn sub_c(self, o: C) -> C {
        C(self.0 - o.0, self.1 - o.1)
    }
    fn add_c(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
}

/// Unpolarised Fresnel reflectance of a conductor of complex index `eta + i k` (relative to
/// the outside) for light arriving with cosine `cos_i` (front side), per channel.
pub fn fresnel_conductor(cos_i: f32, eta: Rgb, k: Rgb) -> Rgb {
    let c = cos_i.clamp(0.0, 1.0);
    let sin2 = 1.0 - c * c;
    let one = |e: f32, kk: f32| {
        let n = C(e, kk);
        let n2 = n.mul(n);
        // cos θt = √(1 − sin²θ / n²)
        let cos_t = C(1.0, 0.0).sub_c(C(sin2, 0.0).div(n2)).sqrt();
        let nc = n.mul(C(c, 0.0));
        let r_par = nc.sub_c(cos_t).div(nc.add_c(cos_t));
        let nct = n.mul(cos_t);
        let r_perp = C(c, 0.0).sub_c(nct).div(C(c, 0.0).add_c(nct));
        0.5 * (r_par.norm2() + r_perp.norm2())
    };
    Rgb::new(one(eta.x, k.x), one(eta.y, k.y), one(eta.z, k.z))
}

/// Mitsuba's `roughconductor` (and `conductor` with `eta`, `k`): microfacet reflection off a
/// metal, `F(wi·m) D(m) G / (4 cos θ_i cos θ_o)` times `specular_reflectance`. A smooth one
/// (`distribution: None`) is a Fresnel-weighted mirror.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conductor {
    /// The normals' distribution; `None` for a smooth conductor.
    pub distribution: Option<Microfacet>,
    /// Real part of the relative index, per channel.
    pub eta: Rgb,
    /// Imaginary part (absorption), per channel.
    pub k: Rgb,
    /// Scales the reflection.
    pub specular: Rgb,
}

impl Conductor {
    /// The reflectance for a microfacet cosine `cos`.
    pub fn fresnel(&self, cos: f32) -> Rgb {
        fresnel_conductor(cos, self.eta, self.k) * self.specular
    }

    /// `f(wo, wi)` for both on the front side (zero for a smooth one).
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let Some(d) = self.distribution else {
            return Rgb::ZERO;
        };
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::ZERO;
        }
        let m = (wo + wi).normalize();
        let v = d.d(m) * d.g(wi, wo, m) / (4.0 * wo.z * wi.z);
        self.fresnel(wi.dot(m)) * v
    }

    /// The density of [`Conductor::sample`] choosing `wi` (zero for a smooth one).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let Some(d) = self.distribution else {
            return 0.0;
        };
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let m = (wo + wi).normalize();
        d.pdf(wo, m) / (4.0 * wo.dot(m).abs())
    }

    /// A direction for `wo` (front side) and its weight `f cos / pdf`; `specular` if smooth.
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<(Vec3, Rgb, bool)> {
        let Some(d) = self.distribution else {
            return Some((Vec3::new(-wo.x, -wo.y, wo.z), self.fresnel(wo.z), true));
        };
        let m = d.sample(wo, u);
        let wi = 2.0 * wo.dot(m) * m - wo;
        if wi.z <= 0.0 || wo.dot(m) <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wo, wi);
        if pdf <= 0.0 {
            return None;
        }
        Some((wi, self.eval(wo, wi) * wi.z / pdf, false))
    }
}

/// Mitsuba's `roughdielectric`: microfacet reflection and refraction at a rough glass
/// interface (Walter et al. 2007), from either side. `eval` is radiance's BSDF (the `1/η²` of
/// refraction included); power's differs by `η²` on transmission, which [`RoughDielectric::sample`]
/// puts back in power mode.
///
/// Sampling picks reflection or refraction first, with the macro surface's Fresnel reflectance
/// (kept between 0.1 and 0.9, so microfacets that refract past the macro surface's critical
/// angle are still reached), then a visible normal: an unbiased pair whose density
/// [`RoughDielectric::pdf`] states exactly (the χ² test checks it), with one fewer random
/// number than Mitsuba's choice by the microfacet's own Fresnel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughDielectric {
    /// The normals' distribution.
    pub distribution: Microfacet,
    /// Relative index `int_ior / ext_ior`.
    pub eta: f32,
}

impl RoughDielectric {
    /// `wo`, `wi` turned so that `wo` is on the front, and the index across from `wo`'s side.
    fn side(&self, wo: Vec3, wi: Vec3) -> (Vec3, Vec3, f32) {
        if wo.z >= 0.0 {
            (wo, wi, self.eta)
        } else {
            let f = Vec3::new(1.0, 1.0, -1.0);
            (wo * f, wi * f, 1.0 / self.eta)
        }
    }

    /// The probability of sampling reflection for a front-side `wo`.
    fn reflect_probability(&self, wo: Vec3, eta: f32) -> f32 {
        super::fresnel_dielectric(wo.z, eta).0.clamp(0.1, 0.9)
    }

    /// The half vector of `wo`, `wi` (front-side `wo`, index `eta` across): reflection's or
    /// refraction's, facing the front; `None` if the pair is impossible.
    fn half(wo: Vec3, wi: Vec3, eta: f32) -> Option<(Vec3, bool)> {
        let reflect = wi.z > 0.0;
        let h = if reflect { wo + wi } else { wo + wi * eta };
        let h = h.normalize_or_zero();
        let h = if h.z < 0.0 { -h } else { h };
        // Refraction goes through the microfacet: wo and wi on its two sides.
        let ok = h != Vec3::ZERO
            && wo.dot(h) > 0.0
            && if reflect {
                wi.dot(h) > 0.0
            } else {
                wi.dot(h) < 0.0
            };
        ok.then_some((h, reflect))
    }

    /// Radiance's `f(wo, wi)` from either side.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let (wo, wi, eta) = self.side(wo, wi);
        if wo.z <= 0.0 || wi.z == 0.0 {
            return Rgb::ZERO;
        }
        let Some((h, reflect)) = Self::half(wo, wi, eta) else {
            return Rgb::ZERO;
        };
        let d = &self.distribution;
        let f = super::fresnel_dielectric(wo.dot(h), eta).0;
        // Smith's masking is even in z: a direction below the surface is masked alike.
        let dg = d.d(h) * d.g1(wo, h) * d.g1(wi, h);
        let v = if reflect {
            f * dg / (4.0 * wo.z * wi.z)
        } else {
            let denom = wo.dot(h) + eta * wi.dot(h);
            (1.0 - f) * dg * wi.dot(h).abs() * wo.dot(h) / (wo.z * wi.z.abs() * denom * denom)
        };
        Rgb::splat(v.max(0.0))
    }

    /// The density with which [`RoughDielectric::sample`] picks `wi` for `wo`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (wo, wi, eta) = self.side(wo, wi);
        if wo.z <= 0.0 || wi.z == 0.0 {
            return 0.0;
        }
        let Some((h, reflect)) = Self::half(wo, wi, eta) else {
            return 0.0;
        };
        let pr = self.reflect_probability(wo, eta);
        let pm = self.distribution.pdf(wo, h);
        if reflect {
            pr * pm / (4.0 * wo.dot(h))
        } else {
            let denom = wo.dot(h) + eta * wi.dot(h);
            (1.0 - pr) * pm * eta * eta * wi.dot(h).abs() / (denom * denom)
        }
    }

    /// A direction for `wo` and its weight `f cos / pdf` (power's on transmission in power
    /// mode), and whether it crossed the surface.
    pub fn sample(&self, wo: Vec3, u: Vec2, power: bool) -> Option<(Vec3, Rgb, bool)> {
        let flip = if wo.z >= 0.0 { 1.0 } else { -1.0 };
        let (wf, _, eta) = self.side(wo, Vec3::Z);
        let pr = self.reflect_probability(wf, eta);
        let reflect = u.x < pr;
        let u = if reflect {
            Vec2::new(u.x / pr, u.y)
        } else {
            Vec2::new(((u.x - pr) / (1.0 - pr)).min(0.999_999), u.y)
        };
        let h = self.distribution.sample(wf, u);
        let c = wf.dot(h);
        if c <= 0.0 {
            return None;
        }
        let wi = if reflect {
            2.0 * c * h - wf
        } else {
            let (r, cos_t, _) = super::fresnel_dielectric(c, eta);
            if r >= 1.0 {
                return None;
            }
            (-wf / eta + (c / eta + cos_t) * h).normalize()
        };
        // A reflection must stay on wo's side of the surface and a refraction cross it
        // (microfacets can turn either the wrong way): otherwise it is no sample of its lobe.
        if (wi.z > 0.0) != reflect || wi.z == 0.0 {
            return None;
        }
        let wi = Vec3::new(wi.x, wi.y, wi.z * flip);
        let pdf = self.pdf(wo, wi);
        if pdf <= 0.0 {
            return None;
        }
        let mut weight = self.eval(wo, wi) * (wi.z.abs() / pdf);
        if power && !reflect {
            weight *= eta * eta;
        }
        Some((wi, weight, !reflect))
    }
}
