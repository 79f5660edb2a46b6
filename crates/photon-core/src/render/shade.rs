//! Shade: the eye pass at one surface point — Whitted recursion through mirrors and glass, and
//! at diffuse and Phong surfaces the sum of direct light (shadow rays), the caustic-map estimate
//! and the global-map estimate of indirect light (direct visualisation of the global map).

use super::inspect::MarchStep;
use crate::bsdf::{BsdfKind, Mode, dielectric_split};
use crate::estimate::irradiance::IrradianceCache;
use crate::estimate::volume::{beam_contributions, beam_estimate, estimate_volume};
use crate::estimate::{GatherQuery, estimate_radiance};
use crate::geometry::{Hit, Ray};
use crate::kdtree::NearestPhotons;
use crate::math::{Frame, Rgb, Rng, sample_cosine_hemisphere};
use crate::medium::Medium;
use crate::observe::Observer;
use crate::photon::{PathKind, PhotonMaps};
use crate::reference::scatter_nee;
use crate::sampler::{Sampler, dims};
use crate::scene::{Component, PhotonSettings};
use crate::world::World;
use glam::Vec3;

/// Depth below which a glass hit traces both the reflected and the refracted ray (less noise);
/// deeper, one of them is chosen with the Fresnel probability.
const SPLIT_DEPTH: u32 = 2;

/// Ray-marching steps per volume-map reading (see [`Shader::march`]).
const MAP_STRIDE: u32 = 4;

/// What the eye pass needs at every shading point.
///
/// `MEDIA = false` compiles the media code out (every medium is vacuum, shadow rays are plain
/// occlusion tests): [`crate::render::media_free`] renders that way only to measure what media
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
}

impl ShadeScratch {
    /// Fresh scratch space for gathers of `k` photons.
    pub fn new(k: usize) -> Self {
        Self {
            nearest: NearestPhotons::new(k),
            hints: [0.0; 3],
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
            return in_scattered;
        };
        if tr == Rgb::ZERO {
            return in_scattered;
        }
        let shape = &self.world.scene.shapes[hit.shape as usize];
        let bsdf = self.world.bsdf(hit.shape);
        if MEDIA && bsdf.is_null() {
            let beyond = self.world.medium_across(&hit, ray.dir);
            return in_scattered
                + tr * self.li_in(
                    &hit.spawn(ray.dir),
                    beyond,
                    depth,
                    want,
                    count_emission,
                    sampler,
                    scratch,
                );
        }
        in_scattered
            + tr * self.surface(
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
            Some(le)
                if front
                    && count_emission
                    && matches!(want, Component::All | Component::Direct) =>
            {
                le
            }
            _ => Rgb::ZERO,
        };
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
        if want == Component::Specular || (!front && !bsdf.twosided) {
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

    /// The in-scattered light from `map`'s photons of kind `kind` along `ray` up to `t_end`, at
    /// `n` stratified points (one jittered offset), each times the transmittance from the origin.
    #[allow(clippy::too_many_arguments)]
    fn march_map(
        &self,
        ray: &Ray,
        t_end: f32,
        m: &Medium,
        map: Option<&crate::photon::PhotonMap>,
        kind: PathKind,
        n: u32,
        rng: &mut Rng,
        scratch: &mut ShadeScratch,
    ) -> Rgb {
        let Some(map) = map.filter(|map| map.part(kind).is_some()) else {
            return Rgb::ZERO;
        };
        let s = self.settings;
        let dt = t_end / n as f32;
        let offset = rng.next_f32();
        let mut l = Rgb::ZERO;
        for i in 0..n {
            let t = (i as f32 + offset) * dt;
            let x = ray.origin + ray.dir * t;
            let source = estimate_volume(
                map,
                kind,
                m,
                x,
                -ray.dir,
                s.volume_lookup_size,
                s.volume_lookup_radius,
                self.obs,
                &mut scratch.nearest,
                &mut scratch.hints[2],
            );
            l += m.transmittance(t) * source * dt;
        }
        l
    }

    /// Ray marching through medium `m` (index `medium`) along `ray` up to the surface at
    /// `t_hit`: at stratified points (one jittered offset, steps of `volume_step`) the light
    /// scattered toward the origin — single scattering from shadow rays to every light, through
    /// the media on the way, and multiple scattering and volume caustics from the volume maps —
    /// times the transmittance from the origin, summed over the steps. Returns that and the
    /// transmittance to `t_hit`.
    #[allow(clippy::too_many_arguments)]
    fn march(
        &self,
        ray: &Ray,
        t_hit: f32,
        m: &Medium,
        medium: Option<u32>,
        want: Component,
        rng: &mut Rng,
        scratch: &mut ShadeScratch,
    ) -> (Rgb, Rgb) {
        let s = self.settings;
        let (t_end, n, dt) = self.march_layout(t_hit);
        let offset = rng.next_f32();
        let wants = |c: Component| want == Component::All || want == c;
        let sigma_s = m.sigma_s();
        let mut l = Rgb::ZERO;
        if wants(Component::Direct) {
            for i in 0..n {
                let t = (i as f32 + offset) * dt;
                let x = ray.origin + ray.dir * t;
                let single = sigma_s * scatter_nee(self.world, m, medium, x, ray.dir, false, rng);
                l += m.transmittance(t) * single * dt;
            }
        }
        if !(wants(Component::Indirect) || wants(Component::Caustic)) {
            return (l, m.transmittance(t_hit));
        }
        // Multiple scattering changes slowly along a ray (it is what is left after at least one
        // scattering): read every MAP_STRIDE steps. Volume caustics are as sharp as their lens
        // makes them: a marched ray would mostly step over a thin focused cone, so they are
        // gathered along the whole segment at once (the beam estimate), with the caustic radius.
        if wants(Component::Indirect) {
            l += self.march_map(
                ray,
                t_end,
                m,
                self.maps.volume.as_ref(),
                PathKind::Indirect,
                n.div_ceil(MAP_STRIDE),
                rng,
                scratch,
            );
        }
        if wants(Component::Caustic) {
            let (map, r) = match &self.maps.volume_caustic {
                Some(map) => (Some(map), s.caustic_lookup_radius),
                None => (self.maps.volume.as_ref(), s.volume_lookup_radius),
            };
            if let Some(map) = map {
                l += beam_estimate(map, PathKind::Caustic, m, ray.origin, ray.dir, t_end, r);
            }
        }
        (l, m.transmittance(t_hit))
    }

    /// Where ray marching toward a surface at `t_hit` ends, in how many steps of what length:
    /// steps of `volume_step` (auto: 1/12 of the scene's size), at most 256.
    pub(crate) fn march_layout(&self, t_hit: f32) -> (f32, u32, f32) {
        let size = self.world.geometry.scene_scale().max(1e-6);
        // A ray that leaves the scene in a medium: nothing beyond twice the scene's size lights it.
        let t_end = t_hit.min(4.0 * size);
        let step = self.settings.volume_step.unwrap_or(size / 12.0);
        let n = ((t_end / step).ceil() as u32).clamp(1, 256);
        (t_end, n, t_end / n as f32)
    }

    /// [`Shader::march`] step by step, for the pixel inspector: the same steps, each read at its
    /// midpoint; single scattering averaged over `samples` shadow-ray samples per step, multiple
    /// scattering read at every step (the render reads it every `MAP_STRIDE`-th, jittered), and
    /// each volume-caustic photon of the beam estimate given to the step it projects into. Every
    /// value is what the step adds toward the ray's origin (times the transmittance from the
    /// origin and the step's length), so the steps sum to what `march` estimates.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn march_steps(
        &self,
        ray: &Ray,
        t_hit: f32,
        m: &Medium,
        medium: Option<u32>,
        samples: u32,
        rng: &mut Rng,
        scratch: &mut ShadeScratch,
    ) -> Vec<MarchStep> {
        let s = self.settings;
        let (t_end, n, dt) = self.march_layout(t_hit);
        let sigma_s = m.sigma_s();
        let samples = samples.max(1);
        let mut steps: Vec<MarchStep> = (0..n)
            .map(|i| {
                let t = (i as f32 + 0.5) * dt;
                let x = ray.origin + ray.dir * t;
                let tr = m.transmittance(t);
                let mut single = Rgb::ZERO;
                for _ in 0..samples {
                    single += scatter_nee(self.world, m, medium, x, ray.dir, false, rng);
                }
                let multiple = match &self.maps.volume {
                    Some(map) => estimate_volume(
                        map,
                        PathKind::Indirect,
                        m,
                        x,
                        -ray.dir,
                        s.volume_lookup_size,
                        s.volume_lookup_radius,
                        self.obs,
                        &mut scratch.nearest,
                        &mut scratch.hints[2],
                    ),
                    None => Rgb::ZERO,
                };
                MarchStep {
                    t,
                    point: x,
                    transmittance: tr,
                    single: tr * sigma_s * single / samples as f32 * dt,
                    multiple: tr * multiple * dt,
                    caustic: Rgb::ZERO,
                }
            })
            .collect();
        let (map, r) = match &self.maps.volume_caustic {
            Some(map) => (Some(map), s.caustic_lookup_radius),
            None => (self.maps.volume.as_ref(), s.volume_lookup_radius),
        };
        if let Some(map) = map {
            let dir = ray.dir;
            beam_contributions(
                map,
                PathKind::Caustic,
                m,
                ray.origin,
                dir,
                t_end,
                r,
                |t, l| {
                    steps[((t / dt) as usize).min(n as usize - 1)].caustic += l;
                },
            );
        }
        steps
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
                s.weight * self.trace_next(hit, wi, next, depth, want, true, sampler, scratch)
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
        let bsdf = self.world.bsdf(hit.shape);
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
            l += self.direct(hit, n, &frame, wo, medium, depth, sampler);
        }
        let s = self.settings;
        let query = |kind, max_r: f32| GatherQuery {
            p: hit.p,
            n,
            wo: wo_world,
            k: s.lookup_size,
            max_d2: max_r * max_r,
            kind,
            normal_cos: s.normal_exclusion,
            filter: s.filter,
            shape: s.gather,
            boundary: s.boundary_correction,
        };
        if wants(Component::Caustic) {
            if let Some(map) = &self.maps.caustic {
                l += estimate_radiance(
                    map,
                    bsdf,
                    &query(None, s.caustic_lookup_radius),
                    self.obs,
                    &mut scratch.nearest,
                    &mut scratch.hints[0],
                );
            } else if let Some(map) = &self.maps.global
                && map.part(PathKind::Caustic).is_some()
            {
                // No caustic map (none asked for): the global map's own caustic photons, with
                // its k and radius — blurrier, but the light is not lost.
                l += estimate_radiance(
                    map,
                    bsdf,
                    &query(Some(PathKind::Caustic), self.world.global_radius()),
                    self.obs,
                    &mut scratch.nearest,
                    &mut scratch.hints[0],
                );
            }
        }
        if wants(Component::Indirect) {
            // Final gathering ignores media (its gather rays would need marching too); the
            // renderer refuses the combination (`unsupported`), so this only guards.
            if s.final_gather > 0 && first && depth + 1 < s.depth_limit() && !self.world.has_media {
                l += self.final_gather(hit, n, depth, sampler, scratch);
            } else if let Some(map) = &self.maps.global {
                // Without a caustic map (no specular surface), caustic-kind photons cannot exist.
                l += estimate_radiance(
                    map,
                    bsdf,
                    &query(Some(PathKind::Indirect), self.world.global_radius()),
                    self.obs,
                    &mut scratch.nearest,
                    &mut scratch.hints[1],
                );
            }
            if depth + 1 < s.depth_limit()
                && let Some(g) = bsdf.sample_glossy(
                    wo,
                    sampler.get_2d(
                        dims::eye_depth(depth, self.lights()) + dims::glossy(self.lights()),
                    ),
                )
            {
                l += g.weight
                    * self.trace_next(
                        hit,
                        frame.to_world(g.wi),
                        medium,
                        depth,
                        Component::All,
                        false,
                        sampler,
                        scratch,
                    );
            }
        }
        l
    }
    // ANCHOR_END: shade_diffuse

    /// Final gathering (Jensen): the indirect light at a first diffuse hit from `final_gather`
    /// cosine-distributed rays, each reading the whole global map (direct, caustic and indirect
    /// photons) where it lands. The map's blotches are then averaged over many estimates
    /// instead of seen directly. Light sources a gather ray reaches are not counted (shadow rays
    /// did), nor light that reaches them through mirrors and glass (the caustic map did).
    // ANCHOR: final_gather
    fn final_gather(
        &self,
        hit: &Hit,
        n: Vec3,
        depth: u32,
        sampler: &mut Sampler,
        scratch: &mut ShadeScratch,
    ) -> Rgb {
        let kd = self.world.bsdf(hit.shape).diffuse_reflectance();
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
            sum += self.gathered(map, hit.spawn(wi), depth + 1, sampler, scratch);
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
            let bsdf = self.world.bsdf(hit.shape);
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
            if !front && !bsdf.twosided {
                return Rgb::ZERO;
            }
            let n = if front { hit.ns } else { -hit.ns };
            let q = GatherQuery {
                p: hit.p,
                n,
                wo: -ray.dir,
                k: s.lookup_size,
                max_d2: self.world.global_radius().powi(2),
                kind: None,
                normal_cos: s.normal_exclusion,
                filter: s.filter,
                shape: s.gather,
                boundary: s.boundary_correction,
            };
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

    /// The number of lights, which sizes the sampler's blocks of dimensions ([`dims`]).
    #[inline]
    fn lights(&self) -> u32 {
        self.world.lights.sources.len() as u32
    }

    /// Direct light at eye depth `depth`: one shadow ray per light, attenuated by the media it
    /// crosses (starting in `medium`, the one the shaded ray arrived through).
    // ANCHOR: shade_direct
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn direct(
        &self,
        hit: &Hit,
        n: Vec3,
        frame: &Frame,
        wo: Vec3,
        medium: Option<u32>,
        depth: u32,
        sampler: &mut Sampler,
    ) -> Rgb {
        let bsdf = self.world.bsdf(hit.shape);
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
