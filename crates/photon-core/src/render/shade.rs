//! Shade: the eye pass at one surface point — Whitted recursion through mirrors and glass, and
//! at diffuse and Phong surfaces the sum of direct light (shadow rays), the caustic-map estimate
//! and the global-map estimate of indirect light (read directly, or by final gathering:
//! `final_gather.rs`); through media, ray marching (`march.rs`). Every term it adds
//! is told to the observer, which is how the pixel inspector sees the render's own paths.

use crate::bsdf::{BsdfKind, Mode, dielectric_split};
use crate::estimate::GatherQuery;
use crate::estimate::irradiance::IrradianceCache;
use crate::estimate::reuse::GatherCache;
use crate::estimate::sight::{Sight, Walls, estimate_radiance_in_sight};
use crate::geometry::{Hit, Ray};
use crate::kdtree::NearestPhotons;
use crate::math::{Frame, Rgb};
use crate::medium::Medium;
use crate::observe::{EyeEvent, EyeStep, EyeTerm, Observer};
use crate::photon::{PathKind, PhotonMaps};
use crate::sampler::{Sampler, dims};
use crate::scene::{Component, PhotonSettings};
use crate::world::World;
use glam::Vec3;

/// Depth below which a glass hit traces both the reflected and the refracted ray (less noise);
/// deeper, one of them is chosen with the Fresnel probability.
const SPLIT_DEPTH: u32 = 2;

/// What the eye pass needs at every shading point.
///
/// `MEDIA = false` compiles the media code out (every medium is vacuum, shadow rays are plain
/// occlusion tests): [`crate::integrator::photon_mapper::media_free`] renders that way only to measure what media
/// support costs scenes without media.
pub struct Shader<'a, O: Observer, const MEDIA: bool = true> {
    /// The scene.
    pub world: &'a World,
    /// The photon maps.
    pub maps: &'a PhotonMaps,
    /// Settings (k, radii, filter, corner fix, depth).
    pub settings: &'a PhotonSettings,
    /// The observer.
    pub obs: &'a O,
    /// Precomputed irradiance for final gathering (built when `final_gather > 0`).
    pub irradiance: Option<&'a IrradianceCache>,
}

/// Per-thread scratch space.
pub struct ShadeScratch {
    /// The k-nearest heap, reused.
    pub nearest: NearestPhotons,
    /// Squared gather radii of the last caustic and global estimates: the next search's first
    /// guess (see [`crate::estimate::gather_with_hint`]), and of the last volume estimate.
    /// Reset at every tile.
    pub hints: [f32; 3],
    /// The caustic and global estimates' candidate lists ([`GatherCache`]), also per tile.
    pub caches: [GatherCache; 2],
    /// The visibility test's list of nearby surfaces ([`crate::estimate::sight`]).
    pub near: Vec<crate::geometry::Blocker>,
}

impl ShadeScratch {
    /// Fresh scratch space for gathers of `k` photons.
    pub fn new(k: usize) -> Self {
        Self {
            nearest: NearestPhotons::new(k),
            hints: [0.0; 3],
            caches: Default::default(),
            near: Vec::new(),
        }
    }
}

impl<O: Observer, const MEDIA: bool> Shader<'_, O, MEDIA> {
    /// The medium with index `m` if it attenuates ([`World::medium`]); none with `MEDIA` off.
    #[inline]
    fn medium(&self, m: Option<u32>) -> Option<&Medium> {
        if MEDIA { self.world.medium(m) } else { None }
    }

    /// What arrives along the shadow ray `ray` ([`World::transmittance`]); with `MEDIA` off the
    /// plain occlusion test.
    #[inline]
    fn transmittance(&self, ray: &Ray, medium: Option<u32>) -> Rgb {
        if MEDIA {
            self.world.transmittance(ray, medium)
        } else if self.world.geometry.unoccluded(ray) {
            Rgb::ONE
        } else {
            Rgb::ZERO
        }
    }

    /// Radiance arriving along the camera ray `ray` (toward its origin), restricted to `want`.
    ///
    /// `count_emission` is false on rays sampled from a glossy lobe: light sources are already
    /// counted by that surface's shadow rays.
    pub fn li(
        &self,
        ray: &Ray,
        depth: u32,
        want: Component,
        count_emission: bool,
        sampler: &mut Sampler,
        scratch: &mut ShadeScratch,
    ) -> Rgb {
        let medium = self.world.scene.camera.medium;
        self.li_in(ray, medium, depth, want, count_emission, sampler, scratch)
    }

    /// [`Shader::li`] for a ray travelling through `medium`: what the medium scatters toward
    /// the ray's origin before the next surface (ray marched, [`Shader::march`]), plus that
    /// surface's radiance attenuated by the medium. `null` boundaries are crossed.
    #[allow(clippy::too_many_arguments)]
    fn li_in(
        &self,
        ray: &Ray,
        medium: Option<u32>,
        depth: u32,
        want: Component,
        count_emission: bool,
        sampler: &mut Sampler,
        scratch: &mut ShadeScratch,
    ) -> Rgb {
        let found = self.world.geometry.intersect(ray);
        let (in_scattered, tr) = match self.medium(medium) {
            Some(m) => {
                let t_hit = found.map_or(f32::INFINITY, |h| h.t);
                self.march(ray, t_hit, m, medium, want, sampler.rng(), scratch)
            }
            None => (Rgb::ZERO, Rgb::ONE),
        };
        let Some(hit) = found else {
            // Leaving the scene: the light at infinity, counted as emission is.
            if count_emission && matches!(want, Component::All | Component::Direct) {
                let le = self.world.lights.escaped(ray.dir);
                if le != Rgb::ZERO {
                    observe!(self.obs.eye_term(EyeTerm::Emitted, tr * le));
                }
                return in_scattered + tr * le;
            }
            return in_scattered;
        };
        if tr == Rgb::ZERO {
            return in_scattered;
        }
        let shape = &self.world.scene.shapes[hit.shape as usize];
        let bsdf = self.world.bsdf(hit.shape);
        // Past a stretch of medium, what lies beyond counts times its transmittance.
        let through = self.medium(medium).is_some();
        if through {
            observe!(self.obs.eye_enter(EyeStep::Transmit, tr));
        }
        let beyond = if MEDIA && bsdf.is_null() {
            observe!(
                self.obs
                    .eye_hit(hit.shape, hit.p, hit.uv, -ray.dir, EyeEvent::Cross)
            );
            let next = self.world.medium_across(&hit, ray.dir);
            self.li_in(
                &hit.spawn(ray.dir),
                next,
                depth,
                want,
                count_emission,
                sampler,
                scratch,
            )
        } else {
            self.surface(
                ray,
                &hit,
                shape,
                medium,
                depth,
                want,
                count_emission,
                sampler,
                scratch,
            )
        };
        if through {
            observe!(self.obs.eye_leave());
        }
        in_scattered + tr * beyond
    }

    /// The radiance leaving the surface point `hit` toward the ray's origin.
    #[allow(clippy::too_many_arguments)]
    fn surface(
        &self,
        ray: &Ray,
        hit: &Hit,
        shape: &crate::scene::Shape,
        medium: Option<u32>,
        depth: u32,
        want: Component,
        count_emission: bool,
        sampler: &mut Sampler,
        scratch: &mut ShadeScratch,
    ) -> Rgb {
        let hit = *hit;
        let bsdf = self.world.bsdf(hit.shape);
        let front = ray.dir.dot(hit.ng) < 0.0;
        let emitted = match shape.emission {
            Some(_)
                if front
                    && count_emission
                    && matches!(want, Component::All | Component::Direct) =>
            {
                self.world.emitted(hit.shape, hit.uv).unwrap_or(Rgb::ZERO)
            }
            _ => Rgb::ZERO,
        };
        if O::ENABLED {
            let event = if bsdf.is_specular() {
                EyeEvent::Specular
            } else if !front && !bsdf.has_back() {
                EyeEvent::BackFace
            } else {
                EyeEvent::Shade
            };
            observe!(self.obs.eye_hit(hit.shape, hit.p, hit.uv, -ray.dir, event));
            if emitted != Rgb::ZERO {
                observe!(self.obs.eye_term(EyeTerm::Emitted, emitted));
            }
        }
        if bsdf.is_specular() {
            let sub = match want {
                Component::All | Component::Specular => Component::All,
                _ => return emitted,
            };
            if depth + 1 >= self.settings.depth_limit() {
                return emitted;
            }
            return emitted + self.specular(ray, &hit, medium, depth, sub, sampler, scratch);
        }
        if want == Component::Specular || (!front && !bsdf.has_back()) {
            return emitted;
        }
        emitted
            + self.diffuse(
                ray,
                &hit,
                medium,
                depth,
                want,
                count_emission,
                sampler,
                scratch,
            )
    }

    // The recursion state (depth, component, emission flag) travels with the ray; bundling it
    // into a struct would only rename these arguments.
    #[allow(clippy::too_many_arguments)]
    fn trace_next(
        &self,
        hit: &Hit,
        wi: Vec3,
        medium: Option<u32>,
        depth: u32,
        want: Component,
        count_emission: bool,
        sampler: &mut Sampler,
        scratch: &mut ShadeScratch,
    ) -> Rgb {
        let next = hit.spawn(wi);
        self.li_in(
            &next,
            medium,
            depth + 1,
            want,
            count_emission,
            sampler,
            scratch,
        )
    }

    /// The medium a ray leaving `hit` along `wi` travels in, given that the ray arriving along
    /// `dir` travelled in `medium`: the same on the side it came from, the one beyond if it
    /// crossed the surface.
    #[inline]
    fn medium_after(&self, hit: &Hit, dir: Vec3, wi: Vec3, medium: Option<u32>) -> Option<u32> {
        if !MEDIA {
            None
        } else if (dir.dot(hit.ng) < 0.0) == (wi.dot(hit.ng) < 0.0) {
            self.world.medium_across(hit, wi)
        } else {
            medium
        }
    }

    /// Mirror and glass: follow the reflected and refracted rays.
    #[allow(clippy::too_many_arguments)]
    // ANCHOR: shade_specular
    fn specular(
        &self,
        ray: &Ray,
        hit: &Hit,
        medium: Option<u32>,
        depth: u32,
        want: Component,
        sampler: &mut Sampler,
        scratch: &mut ShadeScratch,
    ) -> Rgb {
        let bsdf = self.world.bsdf(hit.shape);
        let frame = Frame::from_normal(hit.ns);
        let wo = frame.to_local(-ray.dir);
        if let BsdfKind::Dielectric { eta } = bsdf.kind
            && depth < SPLIT_DEPTH
        {
            let mut l = Rgb::ZERO;
            for (wi, w) in dielectric_split(wo, eta) {
                if w > 0.0 && wi != Vec3::ZERO {
                    let step = if wi.z * wo.z < 0.0 {
                        EyeStep::Refract
                    } else {
                        EyeStep::Reflect
                    };
                    observe!(self.obs.eye_enter(step, Rgb::splat(w)));
                    let wi = frame.to_world(wi);
                    l += w * self.trace_next(
                        hit,
                        wi,
                        self.medium_after(hit, ray.dir, wi, medium),
                        depth,
                        want,
                        true,
                        sampler,
                        scratch,
                    );
                    observe!(self.obs.eye_leave());
                }
            }
            return l;
        }
        let block = dims::eye_depth(depth, self.lights());
        match bsdf.sample(
            wo,
            sampler.get_2d(block + dims::specular(self.lights())),
            Mode::Radiance,
        ) {
            Some(s) => {
                let wi = frame.to_world(s.wi);
                let next = self.medium_after(hit, ray.dir, wi, medium);
                let step = if s.transmitted {
                    EyeStep::Refract
                } else {
                    EyeStep::Reflect
                };
                observe!(self.obs.eye_enter(step, s.weight));
                let l =
                    s.weight * self.trace_next(hit, wi, next, depth, want, true, sampler, scratch);
                observe!(self.obs.eye_leave());
                l
            }
            None => Rgb::ZERO,
        }
    }
    // ANCHOR_END: shade_specular

    /// Diffuse and Phong: direct + caustic + indirect (+ the glossy lobe, traced).
    ///
    /// `first` is false past a glossy bounce: final gathering happens at the first diffuse or
    /// glossy surface an eye path reaches (through mirrors and glass), never deeper, or its cost
    /// would multiply at every bounce.
    // The recursion state travels with the ray, as in `trace_next`.
    #[allow(clippy::too_many_arguments)]
    // ANCHOR: shade_diffuse
    fn diffuse(
        &self,
        ray: &Ray,
        hit: &Hit,
        medium: Option<u32>,
        depth: u32,
        want: Component,
        first: bool,
        sampler: &mut Sampler,
        scratch: &mut ShadeScratch,
    ) -> Rgb {
        let bsdf = self.world.bsdf_at(hit);
        let bsdf = &*bsdf;
        let wo_world = -ray.dir;
        // Shading normal on the viewer's side (two-sided surfaces can be seen from behind).
        let n = if wo_world.dot(hit.ng) >= 0.0 {
            hit.ns
        } else {
            -hit.ns
        };
        let frame = Frame::from_normal(hit.ns);
        let wo = frame.to_local(wo_world);
        let wants = |c: Component| want == Component::All || want == c;
        let mut l = Rgb::ZERO;
        if wants(Component::Direct) {
            let d = self.direct(hit, bsdf, n, &frame, wo, medium, depth, sampler);
            observe!(self.obs.eye_term(EyeTerm::Direct, d));
            l += d;
        }
        let s = self.settings;
        let query =
            |kind, max_r: f32| GatherQuery::with_settings(s, hit.p, n, wo_world, kind, max_r);
        if wants(Component::Caustic) {
            if let Some(map) = &self.maps.caustic {
                let c = estimate_radiance_in_sight(
                    self.walls(hit, &mut scratch.near),
                    map,
                    bsdf,
                    &query(None, self.world.caustic_radius()),
                    self.obs,
                    &mut scratch.nearest,
                    &mut scratch.hints[0],
                    &mut scratch.caches[0],
                );
                observe!(self.obs.eye_term(EyeTerm::Caustic, c));
                l += c;
            } else if let Some(map) = &self.maps.global
                && map.part(PathKind::Caustic).is_some()
            {
                // No caustic map (none asked for): the global map's own caustic photons, with
                // its k and radius — blurrier, but the light is not lost.
                let c = estimate_radiance_in_sight(
                    self.walls(hit, &mut scratch.near),
                    map,
                    bsdf,
                    &query(Some(PathKind::Caustic), self.world.global_radius()),
                    self.obs,
                    &mut scratch.nearest,
                    &mut scratch.hints[0],
                    &mut scratch.caches[0],
                );
                observe!(self.obs.eye_term(EyeTerm::Caustic, c));
                l += c;
            }
        }
        if wants(Component::Indirect) {
            // Final gathering ignores media (its gather rays would need marching too); the
            // renderer refuses the combination (`unsupported`), so this only guards.
            if s.final_gather > 0 && first && depth + 1 < s.depth_limit() && !self.world.has_media {
                l += self.final_gather(hit, n, depth, sampler, scratch);
            } else if let Some(map) = &self.maps.global {
                // Without a caustic map (no specular surface), caustic-kind photons cannot exist.
                let v = estimate_radiance_in_sight(
                    self.walls(hit, &mut scratch.near),
                    map,
                    bsdf,
                    &query(Some(PathKind::Indirect), self.world.global_radius()),
                    self.obs,
                    &mut scratch.nearest,
                    &mut scratch.hints[1],
                    &mut scratch.caches[1],
                );
                observe!(self.obs.eye_term(EyeTerm::Indirect, v));
                l += v;
            }
            if depth + 1 < s.depth_limit()
                && let Some(g) = bsdf.sample_glossy(
                    wo,
                    sampler.get_2d(
                        dims::eye_depth(depth, self.lights()) + dims::glossy(self.lights()),
                    ),
                )
            {
                // A glossy lobe's lights are in the direct term already (its `eval`); a
                // plastic's mirror coat is not, nor light through rough glass (the shadow rays
                // stay on the viewer's side), so those rays count the lights they reach.
                observe!(self.obs.eye_enter(EyeStep::Glossy, g.weight));
                l += g.weight
                    * self.trace_next(
                        hit,
                        frame.to_world(g.wi),
                        medium,
                        depth,
                        Component::All,
                        g.specular || g.transmitted,
                        sampler,
                        scratch,
                    );
                observe!(self.obs.eye_leave());
            }
        }
        l
    }
    // ANCHOR_END: shade_diffuse

    /// The visibility test's part of an estimate at `hit` (none with the test off).
    #[inline]
    pub(super) fn walls<'s>(
        &self,
        hit: &Hit,
        near: &'s mut Vec<crate::geometry::Blocker>,
    ) -> Option<Walls<'_, 's>> {
        self.settings.visibility_test.then_some(Walls {
            sight: Sight {
                geometry: &self.world.geometry,
                ng: hit.ng,
            },
            near,
        })
    }

    /// The number of lights, which sizes the sampler's blocks of dimensions ([`dims`]).
    #[inline]
    pub(super) fn lights(&self) -> u32 {
        self.world.lights.sources.len() as u32
    }

    /// Direct light at eye depth `depth` on `bsdf` (the one at `hit`, textures looked up): one
    /// shadow ray per light, attenuated by the media it crosses (starting in `medium`, the one
    /// the shaded ray arrived through).
    // ANCHOR: shade_direct
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn direct(
        &self,
        hit: &Hit,
        bsdf: &crate::bsdf::Bsdf,
        n: Vec3,
        frame: &Frame,
        wo: Vec3,
        medium: Option<u32>,
        depth: u32,
        sampler: &mut Sampler,
    ) -> Rgb {
        let mut l = Rgb::ZERO;
        let block = dims::eye_depth(depth, self.lights());
        for (i, light) in self.world.lights.sources.iter().enumerate() {
            let u = sampler.get_2d(block + dims::shadow(i as u32));
            let Some(ds) = light.sample_direct(hit.p, u) else {
                continue;
            };
            let cos = ds.wi.dot(n);
            if cos <= 0.0 {
                continue;
            }
            let f = bsdf.eval(wo, frame.to_local(ds.wi));
            if f == Rgb::ZERO {
                continue;
            }
            let tr = self.transmittance(&hit.shadow_ray_to(ds.point, ds.light_normal), medium);
            l += f * ds.value * tr * cos;
        }
        l
    }
    // ANCHOR_END: shade_direct
}
