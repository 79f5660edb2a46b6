//! Surface scattering: diffuse, perfect mirror, smooth dielectric, modified Phong and smooth
//! plastic.
//!
//! A closed set, so an enum matched explicitly. Every function works in the local shading frame
//! (`z` is the normal) with both directions pointing away from the surface. One-sided BSDFs are
//! black from behind, as in Mitsuba; `twosided` mirrors the back side onto the front.

mod fresnel;
mod microfacet;
mod plastic;

pub use fresnel::{fresnel_dielectric, fresnel_transmittance};
pub use microfacet::{Conductor, Microfacet, MicrofacetKind, RoughDielectric, fresnel_conductor};
pub use plastic::{Plastic, RoughPlastic, diffuse_fresnel};

use crate::math::{Frame, Rgb, phong_lobe_pdf, sample_cosine_hemisphere, sample_phong_lobe};
use crate::texture::Texture;
use glam::{Vec2, Vec3};
use std::borrow::Cow;
use std::f32::consts::FRAC_1_PI;

/// The scattering model of a surface.
#[derive(Clone, Debug, PartialEq)]
pub enum BsdfKind {
    /// Lambertian reflection.
    Diffuse {
        /// Albedo per channel.
        reflectance: Rgb,
    },
    /// A perfect mirror (`conductor`, whose default `material` is `none`).
    Mirror,
    /// A smooth glass interface with Fresnel reflection and refraction.
    Dielectric {
        /// Relative index `int_ior / ext_ior`.
        eta: f32,
    },
    /// Energy-conserving modified Phong (Lafortune & Willems): `kd/π + ks (n+2)/(2π) cosⁿ α`.
    Phong {
        /// Diffuse albedo.
        diffuse: Rgb,
        /// Specular albedo; `diffuse + specular ≤ 1` per channel.
        specular: Rgb,
        /// The Phong exponent n.
        exponent: f32,
    },
    /// No surface at all (`null`): the boundary of a medium. Light passes straight through.
    Null,
    /// A diffuse base under a smooth dielectric coat (`plastic`): a mirror lobe weighted by
    /// Fresnel over a nearly Lambertian one.
    Plastic(Plastic),
    /// A metal with a complex index (`conductor` with `eta`/`k` or a `material`, and
    /// `roughconductor`): smooth, a Fresnel-weighted mirror; rough, a glossy microfacet lobe.
    Conductor(Conductor),
    /// A thin sheet of glass (`thindielectric`): reflects `2R / (1 + R)` of the light (every
    /// inner reflection counted) and lets the rest through undeflected, from either side.
    ThinDielectric {
        /// Relative index `int_ior / ext_ior`.
        eta: f32,
    },
    /// Rough glass (`roughdielectric`): microfacet reflection and refraction, glossy.
    RoughDielectric(RoughDielectric),
    /// A diffuse base under a rough coat (`roughplastic`): a glossy lobe over a nearly
    /// Lambertian one.
    RoughPlastic(RoughPlastic),
}

/// Which of a BSDF's colours come from textures (indices into
/// [`crate::scene::Scene::textures`]); [`Bsdf::at`] puts their values in.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BsdfTextures {
    /// The diffuse colour: `reflectance` of `diffuse`, `diffuse_reflectance` of `phong` and
    /// `plastic`.
    pub diffuse: Option<u32>,
    /// `specular_reflectance` of `phong` and `plastic`.
    pub specular: Option<u32>,
}

/// A BSDF and whether it reflects on both sides.
#[derive(Clone, Debug, PartialEq)]
pub struct Bsdf {
    /// The scattering model.
    pub kind: BsdfKind,
    /// Wrapped in `twosided`: the back side behaves like the front.
    pub twosided: bool,
    /// Its textured colours, if any.
    pub textures: BsdfTextures,
}

/// Transport mode: radiance (eye pass) or importance/power (photon pass). They differ only in
/// the `1/η²` scaling of radiance on refraction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Tracing from the camera.
    Radiance,
    /// Tracing photons from the lights.
    Power,
}

/// A sampled scattering direction.
#[derive(Clone, Copy, Debug)]
pub struct BsdfSample {
    /// The new direction, local frame.
    pub wi: Vec3,
    /// `f cos θ / pdf`, or the delta lobe's weight.
    pub weight: Rgb,
    /// True for mirror and glass (delta) lobes.
    pub specular: bool,
    /// True when the direction crossed the surface.
    pub transmitted: bool,
}

impl BsdfKind {
    /// The name photon reports it by (`photon info`, the inspector): Mitsuba's plugin name,
    /// `mirror` for a bare conductor.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Diffuse { .. } => "diffuse",
            Self::Mirror => "mirror",
            Self::Dielectric { .. } => "dielectric",
            Self::Phong { .. } => "phong",
            Self::Null => "null (medium boundary)",
            Self::Plastic(_) => "plastic",
            Self::Conductor(c) if c.distribution.is_some() => "roughconductor",
            Self::Conductor(_) => "conductor",
            Self::ThinDielectric { .. } => "thindielectric",
            Self::RoughDielectric(_) => "roughdielectric",
            Self::RoughPlastic(_) => "roughplastic",
        }
    }
}

impl Bsdf {
    /// A one-sided diffuse BSDF.
    pub fn diffuse(reflectance: Rgb) -> Self {
        Self::of(BsdfKind::Diffuse { reflectance })
    }

    /// A one-sided, untextured BSDF of `kind`.
    pub fn of(kind: BsdfKind) -> Self {
        Self {
            kind,
            twosided: false,
            textures: BsdfTextures::default(),
        }
    }

    /// This BSDF at surface coordinates `uv`: itself when nothing is textured (no copy), else
    /// a copy with the textures' values there.
    #[inline]
    pub fn at(&self, uv: Vec2, textures: &[Texture]) -> Cow<'_, Bsdf> {
        let t = self.textures;
        if t == BsdfTextures::default() {
            return Cow::Borrowed(self);
        }
        let mut b = self.clone();
        let look = |i: Option<u32>, c: &mut Rgb| {
            if let Some(i) = i {
                *c = textures[i as usize].eval(uv);
            }
        };
        match &mut b.kind {
            BsdfKind::Diffuse { reflectance } => look(t.diffuse, reflectance),
            BsdfKind::Phong {
                diffuse, specular, ..
            } => {
                look(t.diffuse, diffuse);
                look(t.specular, specular);
            }
            BsdfKind::Plastic(p) => {
                look(t.diffuse, &mut p.diffuse);
                look(t.specular, &mut p.specular);
            }
            BsdfKind::Conductor(c) => look(t.specular, &mut c.specular),
            BsdfKind::RoughPlastic(p) => {
                look(t.diffuse, &mut p.diffuse);
                look(t.specular, &mut p.specular);
            }
            BsdfKind::ThinDielectric { .. } | BsdfKind::RoughDielectric(_) => {}
            BsdfKind::Mirror | BsdfKind::Dielectric { .. } | BsdfKind::Null => {}
        }
        Cow::Owned(b)
    }

    /// True for mirrors and glass (smooth conductors too): only delta lobes, no photons stored.
    pub fn is_specular(&self) -> bool {
        match &self.kind {
            BsdfKind::Mirror | BsdfKind::Dielectric { .. } | BsdfKind::ThinDielectric { .. } => {
                true
            }
            BsdfKind::Conductor(c) => c.distribution.is_none(),
            _ => false,
        }
    }

    /// True where photons are stored: a surface with a diffuse part (diffuse, Phong, plastic),
    /// which is all the photon estimate multiplies them with. A rough conductor is glossy
    /// only: its light is traced and shadow-ray sampled, so photons pass it by.
    pub fn stores_photons(&self) -> bool {
        matches!(
            self.kind,
            BsdfKind::Diffuse { .. }
                | BsdfKind::Phong { .. }
                | BsdfKind::Plastic(_)
                | BsdfKind::RoughPlastic(_)
        )
    }

    /// True if light arriving at the back scatters: a `twosided` BSDF, or glass, which has two
    /// sides of its own. Otherwise the back is black, as in Mitsuba.
    pub fn has_back(&self) -> bool {
        self.twosided
            || matches!(
                self.kind,
                BsdfKind::Dielectric { .. }
                    | BsdfKind::ThinDielectric { .. }
                    | BsdfKind::RoughDielectric(_)
            )
    }

    /// True for BSDFs the photon pass samples whole and plays roulette on the sampled weight
    /// (plastic, rough conductors), rather than choosing between diffuse and Phong parts.
    pub fn roulette_on_sample(&self) -> bool {
        matches!(
            self.kind,
            BsdfKind::Plastic(_) | BsdfKind::RoughDielectric(_) | BsdfKind::RoughPlastic(_)
        ) || matches!(&self.kind, BsdfKind::Conductor(c) if c.distribution.is_some())
    }

    /// True for a `null` medium boundary, which every pass crosses as if it were not there.
    #[inline]
    pub fn is_null(&self) -> bool {
        matches!(self.kind, BsdfKind::Null)
    }

    /// The diffuse albedo (zero for specular BSDFs); photons are stored where it is non-zero.
    pub fn diffuse_reflectance(&self) -> Rgb {
        match self.kind {
            BsdfKind::Diffuse { reflectance } => reflectance,
            BsdfKind::Phong { diffuse, .. } => diffuse,
            BsdfKind::Plastic(p) => p.diffuse,
            BsdfKind::RoughPlastic(ref p) => p.diffuse,
            _ => Rgb::ZERO,
        }
    }

    /// Folds a local direction pair onto the front side for two-sided BSDFs; `None` if the
    /// outgoing direction sees the black back of a one-sided BSDF.
    fn orient(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, Vec3)> {
        if wo.z > 0.0 {
            Some((wo, wi))
        } else if self.twosided && wo.z < 0.0 {
            let flip = Vec3::new(1.0, 1.0, -1.0);
            Some((wo * flip, wi * flip))
        } else {
            None
        }
    }

    /// The non-delta part of `f(wo, wi)` (no cosine). Zero for delta BSDFs.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        // Glass has two sides of its own (no orientation to fold).
        if let BsdfKind::RoughDielectric(r) = &self.kind {
            return r.eval(wo, wi);
        }
        let Some((wo, wi)) = self.orient(wo, wi) else {
            return Rgb::ZERO;
        };
        if wi.z <= 0.0 {
            return Rgb::ZERO;
        }
        match self.kind {
            BsdfKind::Diffuse { reflectance } => reflectance * FRAC_1_PI,
            BsdfKind::Phong {
                diffuse,
                specular,
                exponent,
            } => diffuse * FRAC_1_PI + specular * phong_lobe(wo, wi, exponent),
            BsdfKind::Plastic(p) => p.eval(wo, wi),
            BsdfKind::RoughPlastic(ref p) => p.eval(wo, wi),
            BsdfKind::Conductor(c) => c.eval(wo, wi),
            BsdfKind::Mirror
            | BsdfKind::Dielectric { .. }
            | BsdfKind::ThinDielectric { .. }
            | BsdfKind::RoughDielectric(_)
            | BsdfKind::Null => Rgb::ZERO,
        }
    }

    /// The solid-angle density with which [`Bsdf::sample`] picks `wi` for `wo` (both local);
    /// zero for delta BSDFs and for directions it never samples.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if self.is_specular() || self.is_null() {
            return 0.0;
        }
        if let BsdfKind::RoughDielectric(r) = &self.kind {
            return r.pdf(wo, wi);
        }
        let Some((wo, wi)) = self.orient(wo, wi) else {
            return 0.0;
        };
        if wi.z <= 0.0 {
            return 0.0;
        }
        if let BsdfKind::Plastic(p) = &self.kind {
            return (1.0 - p.specular_probability(wo.z)) * wi.z * FRAC_1_PI;
        }
        if let BsdfKind::Conductor(c) = &self.kind {
            return c.pdf(wo, wi);
        }
        if let BsdfKind::RoughPlastic(p) = &self.kind {
            return p.pdf(wo, wi);
        }
        let (kd, ks, n) = self.phong_parts();
        let pd = kd.element_sum() / (kd.element_sum() + ks.element_sum()).max(1e-12);
        lobe_pdf(wo, wi, pd, n)
    }

    /// The diffuse part of `f(wo, wi)`: what a photon-map estimate multiplies photon power with.
    pub fn eval_diffuse(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let Some((wo, wi)) = self.orient(wo, wi) else {
            return Rgb::ZERO;
        };
        if wi.z <= 0.0 {
            Rgb::ZERO
        } else if let BsdfKind::Plastic(p) = &self.kind {
            p.eval_estimate(wo)
        } else if let BsdfKind::RoughPlastic(p) = &self.kind {
            p.eval_estimate(wo)
        } else {
            self.diffuse_reflectance() * FRAC_1_PI
        }
    }

    /// Samples a direction for `wo` with two uniform numbers (`u.x` also picks the lobe).
    pub fn sample(&self, wo: Vec3, u: Vec2, mode: Mode) -> Option<BsdfSample> {
        let flip = if wo.z < 0.0 && self.twosided {
            -1.0
        } else {
            1.0
        };
        match self.kind {
            BsdfKind::Mirror => {
                let (wo, _) = self.orient(wo, Vec3::Z)?;
                let wi = Vec3::new(-wo.x, -wo.y, wo.z * flip);
                Some(BsdfSample {
                    wi,
                    weight: Rgb::ONE,
                    specular: true,
                    transmitted: false,
                })
            }
            BsdfKind::Dielectric { eta } => Some(sample_dielectric(wo, eta, u.x, mode)),
            BsdfKind::ThinDielectric { eta } => {
                let r = fresnel_dielectric(wo.z.abs(), eta).0;
                let r = 2.0 * r / (1.0 + r);
                let reflect = u.x < r;
                Some(BsdfSample {
                    wi: if reflect {
                        Vec3::new(-wo.x, -wo.y, wo.z)
                    } else {
                        -wo
                    },
                    weight: Rgb::ONE,
                    specular: true,
                    transmitted: !reflect,
                })
            }
            BsdfKind::Null => Some(BsdfSample {
                wi: -wo,
                weight: Rgb::ONE,
                specular: true,
                transmitted: true,
            }),
            BsdfKind::RoughPlastic(ref p) => {
                let (wo_f, _) = self.orient(wo, Vec3::Z)?;
                let (wi, weight) = p.sample(wo_f, u)?;
                Some(BsdfSample {
                    wi: wi * Vec3::new(1.0, 1.0, flip),
                    weight,
                    specular: false,
                    transmitted: false,
                })
            }
            BsdfKind::RoughDielectric(r) => {
                let (wi, weight, transmitted) = r.sample(wo, u, mode == Mode::Power)?;
                Some(BsdfSample {
                    wi,
                    weight,
                    specular: false,
                    transmitted,
                })
            }
            BsdfKind::Conductor(c) => {
                let (wo_f, _) = self.orient(wo, Vec3::Z)?;
                let (wi, weight, specular) = c.sample(wo_f, u)?;
                Some(BsdfSample {
                    wi: wi * Vec3::new(1.0, 1.0, flip),
                    weight,
                    specular,
                    transmitted: false,
                })
            }
            BsdfKind::Plastic(p) => {
                let (wo_f, _) = self.orient(wo, Vec3::Z)?;
                let ps = p.specular_probability(wo_f.z);
                let (wi, weight, specular) = if u.x < ps {
                    let wi = Vec3::new(-wo_f.x, -wo_f.y, wo_f.z);
                    (wi, p.coat(wo_f.z) / ps, true)
                } else {
                    let uu = Vec2::new(((u.x - ps) / (1.0 - ps)).min(0.999_999), u.y);
                    let wi = sample_cosine_hemisphere(uu);
                    if wi.z <= 0.0 {
                        return None;
                    }
                    // f cos / (pd cos/π) = f π / pd.
                    (
                        wi,
                        p.eval(wo_f, wi) * (std::f32::consts::PI / (1.0 - ps)),
                        false,
                    )
                };
                Some(BsdfSample {
                    wi: wi * Vec3::new(1.0, 1.0, flip),
                    weight,
                    specular,
                    transmitted: false,
                })
            }
            BsdfKind::Diffuse { .. } | BsdfKind::Phong { .. } => {
                let (wo_f, _) = self.orient(wo, Vec3::Z)?;
                let (kd, ks, n) = self.phong_parts();
                let pd = kd.element_sum() / (kd.element_sum() + ks.element_sum()).max(1e-12);
                let wi = if u.x < pd || ks == Rgb::ZERO {
                    sample_cosine_hemisphere(Vec2::new((u.x / pd.max(1e-12)).min(0.999_999), u.y))
                } else {
                    let ur = Vec2::new(((u.x - pd) / (1.0 - pd)).min(0.999_999), u.y);
                    let r = Vec3::new(-wo_f.x, -wo_f.y, wo_f.z);
                    Frame::from_normal(r).to_world(sample_phong_lobe(ur, n))
                };
                if wi.z <= 0.0 {
                    return None;
                }
                let pdf = lobe_pdf(wo_f, wi, pd, n);
                let f = kd * FRAC_1_PI + ks * phong_lobe(wo_f, wi, n);
                let weight = f * wi.z / pdf;
                Some(BsdfSample {
                    wi: wi * Vec3::new(1.0, 1.0, flip),
                    weight,
                    specular: false,
                    transmitted: false,
                })
            }
        }
    }

    /// Samples the glossy lobe of a Phong BSDF alone (the eye pass traces it while the diffuse
    /// part comes from the photon maps). Weight is `f_glossy cos θ / pdf`.
    ///
    /// A plastic's coat is this lobe too: its mirror direction, always, with weight `F(θ_o)`
    /// (`specular` set, so the ray counts the lights it reaches).
    pub fn sample_glossy(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        let flip = if wo.z < 0.0 && self.twosided {
            -1.0
        } else {
            1.0
        };
        if let BsdfKind::RoughDielectric(_) = &self.kind {
            return self.sample(wo, u, Mode::Radiance);
        }
        if let BsdfKind::RoughPlastic(p) = &self.kind {
            let (wo, _) = self.orient(wo, Vec3::Z)?;
            let (wi, weight) = p.sample_coat(wo, u)?;
            return Some(BsdfSample {
                wi: wi * Vec3::new(1.0, 1.0, flip),
                weight,
                specular: false,
                transmitted: false,
            });
        }
        if let BsdfKind::Conductor(c) = &self.kind
            && c.distribution.is_some()
        {
            // A rough conductor is all glossy lobe: its whole BSDF, sampled.
            return self.sample(wo, u, Mode::Radiance);
        }
        if let BsdfKind::Plastic(p) = &self.kind {
            let (wo, _) = self.orient(wo, Vec3::Z)?;
            return Some(BsdfSample {
                wi: Vec3::new(-wo.x, -wo.y, wo.z * flip),
                weight: p.coat(wo.z),
                specular: true,
                transmitted: false,
            });
        }
        let BsdfKind::Phong {
            specular, exponent, ..
        } = self.kind
        else {
            return None;
        };
        let (wo, _) = self.orient(wo, Vec3::Z)?;
        let r = Vec3::new(-wo.x, -wo.y, wo.z);
        let wi = Frame::from_normal(r).to_world(sample_phong_lobe(u, exponent));
        if wi.z <= 0.0 {
            return None;
        }
        let weight = specular * ((exponent + 2.0) / (exponent + 1.0) * wi.z);
        Some(BsdfSample {
            wi: wi * Vec3::new(1.0, 1.0, flip),
            weight,
            specular: false,
            transmitted: false,
        })
    }

    /// `(kd, ks, n)`: diffuse and glossy albedo and exponent (diffuse BSDFs have `ks = 0`).
    pub fn phong_parts(&self) -> (Rgb, Rgb, f32) {
        match self.kind {
            BsdfKind::Diffuse { reflectance } => (reflectance, Rgb::ZERO, 1.0),
            BsdfKind::Phong {
                diffuse,
                specular,
                exponent,
            } => (diffuse, specular, exponent),
            _ => (Rgb::ZERO, Rgb::ZERO, 1.0),
        }
    }
}

/// Density of the diffuse-or-Phong sampling mixture (front side, local frame): cosine-weighted
/// with probability `pd`, the Phong lobe around the mirror direction otherwise.
fn lobe_pdf(wo: Vec3, wi: Vec3, pd: f32, n: f32) -> f32 {
    let mut pdf = pd * wi.z * FRAC_1_PI;
    if pd < 1.0 {
        pdf += (1.0 - pd)
            * phong_lobe_pdf(
                Frame::from_normal(Vec3::new(-wo.x, -wo.y, wo.z)).to_local(wi),
                n,
            );
    }
    pdf
}

/// The normalised modified-Phong lobe `(n+2)/(2π) cosⁿ α`, α between `wi` and the mirror of `wo`.
fn phong_lobe(wo: Vec3, wi: Vec3, n: f32) -> f32 {
    let cos_a = Vec3::new(-wo.x, -wo.y, wo.z).dot(wi);
    if cos_a <= 0.0 {
        0.0
    } else {
        (n + 2.0) / (2.0 * std::f32::consts::PI) * cos_a.powf(n)
    }
}

fn sample_dielectric(wo: Vec3, eta: f32, u: f32, mode: Mode) -> BsdfSample {
    let (r, cos_t, eta_it) = fresnel_dielectric(wo.z, eta);
    if u < r {
        BsdfSample {
            wi: Vec3::new(-wo.x, -wo.y, wo.z),
            weight: Rgb::ONE,
            specular: true,
            transmitted: false,
        }
    } else {
        let eta_ti = 1.0 / eta_it;
        let wi = Vec3::new(-eta_ti * wo.x, -eta_ti * wo.y, cos_t).normalize();
        let scale = if mode == Mode::Radiance {
            eta_ti * eta_ti
        } else {
            1.0
        };
        BsdfSample {
            wi,
            weight: Rgb::splat(scale),
            specular: true,
            transmitted: true,
        }
    }
}

/// Both branches of a dielectric at once, for the eye pass's Whitted split:
/// `[(reflected wi, R), (refracted wi, (1 − R) · scale)]`, the second absent under total internal reflection.
pub fn dielectric_split(wo: Vec3, eta: f32) -> [(Vec3, f32); 2] {
    let (r, cos_t, eta_it) = fresnel_dielectric(wo.z, eta);
    let refl = (Vec3::new(-wo.x, -wo.y, wo.z), r);
    let eta_ti = 1.0 / eta_it;
    let t = Vec3::new(-eta_ti * wo.x, -eta_ti * wo.y, cos_t).normalize_or_zero();
    [refl, (t, (1.0 - r) * eta_ti * eta_ti)]
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_microfacet;
