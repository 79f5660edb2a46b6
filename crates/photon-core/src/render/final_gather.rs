//! Final gathering (Jensen): at the first diffuse surface an eye path reaches, the indirect
//! light from many hemisphere rays, each reading the global map where it lands, instead of the
//! global map read at the surface itself.

use super::shade::{ShadeScratch, Shader};
use crate::bsdf::Mode;
use crate::estimate::{GatherQuery, estimate_radiance};
use crate::geometry::{Hit, Ray};
use crate::math::{Frame, Rgb, sample_cosine_hemisphere};
use crate::observe::{EyeStep, EyeTerm, Observer};
use crate::sampler::{Sampler, dims};
use glam::Vec3;

impl<O: Observer, const MEDIA: bool> Shader<'_, O, MEDIA> {
    /// Final gathering (Jensen): the indirect light at a first diffuse hit from `final_gather`
    /// cosine-distributed rays, each reading the whole global map (direct, caustic and indirect
    /// photons) where it lands. The map's blotches are then averaged over many estimates
    /// instead of seen directly. Light sources a gather ray reaches are not counted (shadow rays
    /// did), nor light that reaches them through mirrors and glass (the caustic map did).
    // ANCHOR: final_gather
    pub(super) fn final_gather(
        &self,
        hit: &Hit,
        n: Vec3,
        depth: u32,
        sampler: &mut Sampler,
        scratch: &mut ShadeScratch,
    ) -> Rgb {
        let kd = self.world.bsdf_at(hit).diffuse_reflectance();
        let Some(map) = &self.maps.global else {
            return Rgb::ZERO;
        };
        if kd == Rgb::ZERO {
            return Rgb::ZERO;
        }
        let frame = Frame::from_normal(n);
        let m = self.settings.final_gather;
        let mut sum = Rgb::ZERO;
        let d = dims::eye_depth(depth, self.lights()) + dims::gather(self.lights());
        for j in 0..m {
            // Cosine-distributed: f cos θ / pdf = (kd / π) cos θ / (cos θ / π) = kd.
            let u = sampler.get_2d_array(d, j, m);
            let wi = frame.to_world(sample_cosine_hemisphere(u));
            observe!(self.obs.eye_enter(EyeStep::GatherRay, kd / m as f32));
            let g = self.gathered(map, hit.spawn(wi), depth + 1, sampler, scratch);
            observe!(self.obs.eye_term(EyeTerm::Gathered, g));
            observe!(self.obs.eye_leave());
            sum += g;
        }
        kd * (sum / m as f32)
    }
    // ANCHOR_END: final_gather

    /// What one final-gather ray sees: the global map's estimate at the first diffuse surface
    /// it reaches, following one sampled branch through mirrors and glass.
    fn gathered(
        &self,
        map: &crate::photon::PhotonMap,
        mut ray: Ray,
        mut depth: u32,
        sampler: &mut Sampler,
        scratch: &mut ShadeScratch,
    ) -> Rgb {
        let s = self.settings;
        let mut throughput = Rgb::ONE;
        loop {
            let Some(hit) = self.world.geometry.intersect(&ray) else {
                return Rgb::ZERO;
            };
            let bsdf = self.world.bsdf_at(&hit);
            let bsdf = &*bsdf;
            let frame = Frame::from_normal(hit.ns);
            let wo = frame.to_local(-ray.dir);
            if bsdf.is_specular() {
                depth += 1;
                if depth >= s.depth_limit() {
                    return Rgb::ZERO;
                }
                // Past the first bounce of a gather ray: the independent stream (see the sampler).
                let Some(smp) = bsdf.sample(wo, sampler.rng().next_2d(), Mode::Radiance) else {
                    return Rgb::ZERO;
                };
                throughput *= smp.weight;
                ray = hit.spawn(frame.to_world(smp.wi));
                continue;
            }
            let front = ray.dir.dot(hit.ng) < 0.0;
            if !front && !bsdf.has_back() {
                return Rgb::ZERO;
            }
            let n = if front { hit.ns } else { -hit.ns };
            let q =
                GatherQuery::with_settings(s, hit.p, n, -ray.dir, None, self.world.global_radius());
            if let Some(cache) = self.irradiance
                && let Some(e) = cache.lookup(hit.p, n, q.max_d2, &mut scratch.nearest)
            {
                let f = bsdf.eval_diffuse(Frame::from_normal(n).to_local(q.wo), Vec3::Z);
                return throughput * f * e;
            }
            // Gather rays scatter, so the previous estimate's radius is no guess for this one.
            let l = estimate_radiance(map, bsdf, &q, self.obs, &mut scratch.nearest, &mut 0.0);
            return throughput * l;
        }
    }
}
