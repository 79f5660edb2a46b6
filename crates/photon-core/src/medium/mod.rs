//! Media: homogeneous participating media (smoke, haze) — transmittance, free-flight sampling and
//! the phase function.
//!
//! A medium fills the inside of a shape (`interior`) or surrounds it (`exterior`), as in
//! Mitsuba 3; the camera and point and spot lights may sit in one. Light travelling a distance t
//! through it keeps `T(t) = e^{−σ_t t}` of its radiance per channel; of what is lost, the share
//! `α = σ_s / σ_t` (the albedo) is scattered into other directions by the phase function and
//! the rest absorbed.

use crate::math::{Frame, Rgb};
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// How a medium scatters: the distribution of the new direction around the old one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Phase {
    /// Every direction equally likely, `1 / 4π`.
    Isotropic,
    /// Henyey–Greenstein with asymmetry `g` in (−1, 1): forward for g > 0, backward for g < 0.
    HenyeyGreenstein {
        /// The mean cosine of the scattering angle.
        g: f32,
    },
}

impl Phase {
    /// The phase function for light travelling along `travel` that leaves along `out` (both unit
    /// vectors in the direction light moves), per steradian.
    #[inline]
    pub fn eval(&self, travel: Vec3, out: Vec3) -> f32 {
        match *self {
            Phase::Isotropic => 1.0 / (4.0 * PI),
            Phase::HenyeyGreenstein { g } => hg(travel.dot(out), g),
        }
    }

    /// Samples the direction light leaves along, given that it travelled along `travel`; its
    /// density is [`Phase::eval`] (the weight is exactly 1).
    pub fn sample(&self, travel: Vec3, u: Vec2) -> Vec3 {
        let cos = match *self {
            Phase::Isotropic => 1.0 - 2.0 * u.x,
            Phase::HenyeyGreenstein { g } if g.abs() < 1e-3 => 1.0 - 2.0 * u.x,
            Phase::HenyeyGreenstein { g } => {
                // Inverting the HG cumulative distribution (pbrt's form, for travel directions).
                let s = (1.0 - g * g) / (1.0 + g - 2.0 * g * u.x);
                ((1.0 + g * g - s * s) / (2.0 * g)).clamp(-1.0, 1.0)
            }
        };
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let phi = 2.0 * PI * u.y;
        Frame::from_normal(travel).to_world(Vec3::new(sin * phi.cos(), sin * phi.sin(), cos))
    }

    /// The asymmetry g (0 for isotropic).
    pub fn g(&self) -> f32 {
        match *self {
            Phase::Isotropic => 0.0,
            Phase::HenyeyGreenstein { g } => g,
        }
    }
}

/// Henyey–Greenstein: `(1 − g²) / (4π (1 + g² − 2g cos θ)^{3/2})`.
#[inline]
fn hg(cos: f32, g: f32) -> f32 {
    let d = (1.0 + g * g - 2.0 * g * cos).max(1e-12);
    (1.0 - g * g) / (4.0 * PI * d * d.sqrt())
}

/// A homogeneous medium: the same coefficients everywhere inside its boundary.
#[derive(Clone, Debug, PartialEq)]
pub struct Medium {
    /// A name for messages (the `id` from the file).
    pub name: String,
    /// The extinction coefficient σ_t per unit length, per channel (`scale` applied).
    pub sigma_t: Rgb,
    /// The single-scattering albedo α = σ_s / σ_t per channel.
    pub albedo: Rgb,
    /// The phase function.
    pub phase: Phase,
}

/// What a free-flight sample found along a ray segment.
#[derive(Clone, Copy, Debug)]
pub enum FreeFlight {
    /// The light (or importance) collides with the medium at distance `t`; `weight` is
    /// `σ_t T(t) / pdf(t)` (1 for a grey medium): a photon's power arriving at the collision
    /// is its power times this, and a path that scatters there also takes the albedo.
    Scatter {
        /// Distance along the ray.
        t: f32,
        /// The throughput factor.
        weight: Rgb,
    },
    /// It crosses the whole segment; `weight` is `T(t_max) / P(crossing)` (1 for a grey medium).
    Pass {
        /// The throughput factor.
        weight: Rgb,
    },
}

impl Medium {
    /// σ_s = α σ_t.
    pub fn sigma_s(&self) -> Rgb {
        self.sigma_t * self.albedo
    }

    /// `T(t) = e^{−σ_t t}` per channel.
    #[inline]
    pub fn transmittance(&self, t: f32) -> Rgb {
        if t.is_infinite() {
            return Rgb::from_array(
                self.sigma_t
                    .to_array()
                    .map(|s| if s > 0.0 { 0.0 } else { 1.0 }),
            );
        }
        Rgb::from_array((-self.sigma_t * t).to_array().map(f32::exp))
    }

    /// Samples where along a segment of length `t_max` (possibly infinite) light interacts.
    ///
    /// The distance follows one channel's `σ_c e^{−σ_c t}`, the channel picked uniformly by
    /// `u_channel`; the density used for the weights is the average over the three channels
    /// (one-sample multiple importance sampling over wavelengths, as Mitsuba's volpath does), so
    /// a coloured medium is sampled without bias and without a channel's weight blowing up.
    pub fn sample_distance(&self, t_max: f32, u_channel: f32, u: f32) -> FreeFlight {
        let s = self.sigma_t.to_array();
        let c = ((u_channel * 3.0) as usize).min(2);
        let t = if s[c] > 0.0 {
            -(1.0 - u).max(f32::MIN_POSITIVE).ln() / s[c]
        } else {
            f32::INFINITY
        };
        if t < t_max {
            let tr = self.transmittance(t);
            let pdf = (self.sigma_t * tr).element_sum() / 3.0;
            FreeFlight::Scatter {
                t,
                weight: if pdf > 0.0 {
                    self.sigma_t * tr / pdf
                } else {
                    Rgb::ZERO
                },
            }
        } else {
            let tr = self.transmittance(t_max);
            let p = tr.element_sum() / 3.0;
            FreeFlight::Pass {
                weight: if p > 0.0 { tr / p } else { Rgb::ZERO },
            }
        }
    }

    /// The mean free path `1 / σ_t` of the least dense channel (infinite for vacuum).
    pub fn mean_free_path(&self) -> f32 {
        let m = self.sigma_t.min_element();
        if m > 0.0 { 1.0 / m } else { f32::INFINITY }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rng;

    /// Both phase functions integrate to one over the sphere, and sampling follows them: the
    /// mean cosine of sampled directions is g.
    #[test]
    fn phase_functions_are_normalised_and_sampled_by_their_density() {
        let travel = Vec3::new(0.3, -0.5, 0.8).normalize();
        for phase in [
            Phase::Isotropic,
            Phase::HenyeyGreenstein { g: 0.7 },
            Phase::HenyeyGreenstein { g: -0.4 },
        ] {
            // ∫ p dω by the midpoint rule in cos θ (p depends on θ only).
            let n = 200_000;
            let integral: f64 = (0..n)
                .map(|i| {
                    let cos = -1.0 + 2.0 * (i as f32 + 0.5) / n as f32;
                    let sin = (1.0 - cos * cos).sqrt();
                    let out = Frame::from_normal(travel).to_world(Vec3::new(sin, 0.0, cos));
                    phase.eval(travel, out) as f64 * 2.0 * std::f64::consts::PI * 2.0 / n as f64
                })
                .sum();
            assert!((integral - 1.0).abs() < 1e-3, "{phase:?}: {integral}");
            let mut rng = Rng::stream(1, 2, 3);
            let m = 200_000;
            let mean: f64 = (0..m)
                .map(|_| phase.sample(travel, rng.next_2d()).dot(travel) as f64)
                .sum::<f64>()
                / m as f64;
            assert!(
                (mean - phase.g() as f64).abs() < 0.01,
                "{phase:?}: mean cos {mean}"
            );
        }
    }

    /// Free-flight sampling is unbiased for a coloured medium: the mean of the collision
    /// weights times the albedo over a segment is ∫ σ_s T dt, and of the pass weights
    /// T(t_max), per channel.
    #[test]
    fn free_flight_weights_are_unbiased_per_channel() {
        let m = Medium {
            name: "fog".into(),
            sigma_t: Rgb::new(0.5, 1.0, 2.0),
            albedo: Rgb::new(0.9, 0.6, 0.3),
            phase: Phase::Isotropic,
        };
        let t_max = 1.3;
        let mut rng = Rng::stream(4, 5, 6);
        let (mut scatter, mut pass) = (Rgb::ZERO, Rgb::ZERO);
        let n = 400_000;
        for _ in 0..n {
            match m.sample_distance(t_max, rng.next_f32(), rng.next_f32()) {
                FreeFlight::Scatter { t, weight } => {
                    assert!(t < t_max);
                    scatter += weight * m.albedo;
                }
                FreeFlight::Pass { weight } => pass += weight,
            }
        }
        let (scatter, pass) = (scatter / n as f32, pass / n as f32);
        for c in 0..3 {
            let s = m.sigma_t[c];
            let want_scatter = m.albedo[c] * (1.0 - (-s * t_max).exp());
            let want_pass = (-s * t_max).exp();
            assert!(
                (scatter[c] - want_scatter).abs() < 0.005,
                "channel {c}: {}",
                scatter[c]
            );
            assert!(
                (pass[c] - want_pass).abs() < 0.005,
                "channel {c}: {}",
                pass[c]
            );
        }
    }
}
