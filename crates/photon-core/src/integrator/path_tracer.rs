//! The path tracer: an unbiased reference over the same scene, lights and BSDFs as the photon
//! mapper — what `photon reference` renders and the photon mapper's error is measured against.
//!
//! At every non-delta surface it takes one shadow-ray sample per light (next-event estimation)
//! and samples the BSDF for the next direction; a BSDF-sampled ray that hits an area light adds
//! that light's emission too, and the two estimates are combined with the power heuristic
//! (multiple importance sampling), so neither small bright lights nor glossy lobes make noise.
//! Delta lights are reached only by shadow rays, delta BSDFs (mirror, glass) only by sampling.
//! Russian roulette on the path throughput ends long paths without bias.

use super::{EachPass, Integrator, Job, Rendered};
use crate::bsdf::Mode;
use crate::geometry::{Ray, shadow_ray_from};
use crate::image::Image;
use crate::math::{Frame, Rgb, Rng};
use crate::medium::{FreeFlight, Medium};
use crate::observe::Observer;
use crate::render::{PixelSamples, Progress, RenderOptions, RenderStats, render_image};
use crate::sampler::{Sampler, SamplerKind};
use crate::scene::Component;
use crate::scene::PhotonSettings;
use crate::world::World;
use glam::Vec3;

/// The reference path tracer, its camera paths seeded by `seed` (apart from the scene's seed,
/// so a reference's noise is independent of the photon mapper's).
#[derive(Clone, Copy, Debug, Default)]
pub struct PathTracer {
    /// Seed of the camera paths' random streams.
    pub seed: u64,
}

impl Integrator for PathTracer {
    const NAME: &'static str = "path";

    fn unsupported(&self, _world: &World, opts: &RenderOptions) -> Option<String> {
        // Its paths do not tell the photon mapper's components apart.
        (opts.component != Component::All)
            .then(|| "the path tracer renders the whole image only: use component all".to_string())
    }

    fn render_passes<O: Observer>(&self, job: &Job<'_, O>, each_pass: EachPass<'_>) -> Rendered {
        let mut stats = RenderStats::default();
        let image = path_trace(job.world, job.opts, self.seed, job.progress, &mut stats);
        each_pass(1, &image);
        Rendered {
            image,
            stats,
            sppm: None,
        }
    }
}

/// Bounces before Russian roulette may end a path.
const RR_START: u32 = 3;

/// The power heuristic (β = 2) weight of a sample drawn with density `a` against one with `b`.
fn power_heuristic(a: f32, b: f32) -> f32 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 > 0.0 { a2 / (a2 + b2) } else { 0.0 }
}

/// Radiance arriving along `ray`, by path tracing. The ray starts at the camera, so in the
/// camera's medium.
///
/// In a medium the distance to the next interaction is sampled (free flight, [`Medium::sample_distance`]):
/// a collision before the next surface scatters there — one shadow ray per light, attenuated by
/// the media it crosses, and a new direction from the phase function, weighted against the
/// lights by MIS like a BSDF sample — and otherwise the path reaches the surface with the
/// transmittance accounted for. `null` surfaces are crossed without counting as a bounce.
pub fn path_radiance(world: &World, ray: &Ray, rng: &mut Rng) -> Rgb {
    let depth_limit = world
        .scene
        .settings
        .max_depth
        .map_or(PhotonSettings::SAFETY_DEPTH, |d| {
            d.min(PhotonSettings::SAFETY_DEPTH)
        });
    let mut l = Rgb::ZERO;
    let mut beta = Rgb::ONE;
    let mut ray = *ray;
    let mut medium = world.scene.camera.medium;
    // How the current ray was sampled: `None` from the camera or a delta lobe (emission counts
    // in full), else the BSDF or phase density (emission is weighted against the shadow rays).
    let mut last_pdf: Option<f32> = None;
    let mut last_p = ray.origin;
    let mut depth = 0;
    let mut crossings = 0;
    loop {
        let hit = world.geometry.intersect(&ray);
        if let Some(m) = world.medium(medium) {
            let t_hit = hit.map_or(f32::INFINITY, |h| h.t);
            match m.sample_distance(t_hit, rng.next_f32(), rng.next_f32()) {
                FreeFlight::Scatter { t, weight } => {
                    beta *= weight * m.albedo;
                    let p = ray.origin + ray.dir * t;
                    l += beta * scatter_nee(world, m, medium, p, ray.dir, true, rng);
                    if depth == depth_limit {
                        break;
                    }
                    let wi = m.phase.sample(ray.dir, rng.next_2d());
                    last_pdf = Some(m.phase.eval(ray.dir, wi));
                    last_p = p;
                    depth += 1;
                    if !roulette(&mut beta, depth, rng) {
                        break;
                    }
                    ray = Ray::new(p, wi);
                    continue;
                }
                FreeFlight::Pass { weight } => beta *= weight,
            }
        }
        let Some(hit) = hit else {
            // Leaving the scene: the light at infinity, weighted against its shadow rays.
            if let Some((_, env)) = world.lights.environment() {
                let w = last_pdf.map_or(1.0, |pdf| power_heuristic(pdf, env.pdf(ray.dir)));
                l += beta * env.eval(ray.dir) * w;
            }
            break;
        };
        let shape = &world.scene.shapes[hit.shape as usize];
        let bsdf = world.bsdf_at(&hit);
        if bsdf.is_null() {
            // A medium boundary: straight on, into the medium beyond; MIS keeps the last
            // scattering point and density.
            medium = shape.medium_toward(ray.dir, hit.ng);
            crossings += 1;
            if crossings > 4 * PhotonSettings::SAFETY_DEPTH {
                break;
            }
            ray = hit.spawn(ray.dir);
            continue;
        }
        let front = ray.dir.dot(hit.ng) < 0.0;
        if let Some(le) = world.emitted(hit.shape, hit.uv)
            && front
        {
            let w = match last_pdf {
                None => 1.0,
                Some(pdf_bsdf) => {
                    let pdf_light = world.lights.direct_pdf(hit.shape, last_p, hit.p, hit.ng);
                    power_heuristic(pdf_bsdf, pdf_light)
                }
            };
            l += beta * le * w;
        }
        if depth == depth_limit {
            break;
        }
        let frame = Frame::from_normal(hit.ns);
        let wo = frame.to_local(-ray.dir);
        if !bsdf.is_specular() {
            next_event(world, &hit, &frame, wo, medium, beta, rng, &mut l);
        }
        let Some(s) = bsdf.sample(wo, rng.next_2d(), Mode::Radiance) else {
            break;
        };
        beta *= s.weight;
        last_pdf = (!s.specular).then(|| bsdf.pdf(wo, s.wi));
        last_p = hit.p;
        let wi = frame.to_world(s.wi);
        if s.transmitted {
            medium = shape.medium_toward(wi, hit.ng);
        }
        depth += 1;
        if !roulette(&mut beta, depth, rng) {
            break;
        }
        ray = hit.spawn(wi);
    }
    l
}

/// Next-event estimation at the non-delta surface `hit` (shading frame `frame`, `wo` toward
/// the viewer, in `medium`): one shadow-ray sample per light, through the media on the way,
/// weighted against BSDF sampling by MIS for area lights; each added to `l` times `beta`.
#[allow(clippy::too_many_arguments)]
fn next_event(
    world: &World,
    hit: &crate::geometry::Hit,
    frame: &Frame,
    wo: Vec3,
    medium: Option<u32>,
    beta: Rgb,
    rng: &mut Rng,
    l: &mut Rgb,
) {
    let bsdf = world.bsdf_at(hit);
    for light in &world.lights.sources {
        let Some(ds) = light.sample_direct(hit.p, rng.next_2d()) else {
            continue;
        };
        let wi = frame.to_local(ds.wi);
        let f = bsdf.eval(wo, wi);
        if f == Rgb::ZERO {
            continue;
        }
        let tr = world.transmittance(&hit.shadow_ray_to(ds.point, ds.light_normal), medium);
        if tr == Rgb::ZERO {
            continue;
        }
        let w = if light.is_delta() {
            1.0
        } else {
            power_heuristic(shadow_pdf(light, &ds), bsdf.pdf(wo, wi))
        };
        *l += beta * f * ds.value * tr * (wi.z.abs() * w);
    }
}

/// The solid-angle density of the shadow-ray sample `ds` of the non-delta `light`: the
/// environment's own, an area light's uniform-area density turned into solid angle.
fn shadow_pdf(light: &crate::light::LightSource, ds: &crate::light::DirectSample) -> f32 {
    if let Some(env) = light.environment() {
        return env.pdf(ds.wi);
    }
    let cos_l = -ds.wi.dot(ds.light_normal);
    let area = light.area().unwrap_or(0.0);
    ds.dist * ds.dist / (cos_l.max(1e-12) * area)
}

/// Russian roulette past [`RR_START`] bounces on the throughput (which it rescales); false
/// when the path ends, or when the throughput is no longer a finite positive number.
fn roulette(beta: &mut Rgb, depth: u32, rng: &mut Rng) -> bool {
    if depth > RR_START {
        let q = beta.max_element().min(0.95);
        if rng.next_f32() >= q {
            return false;
        }
        *beta /= q;
    }
    beta.is_finite() && beta.max_element() > 0.0
}

/// Next-event estimation at a scattering point `p` in medium `m` (index `medium`) for light
/// that travelled along `travel`: one shadow ray per light, through the media on the way, with
/// the phase function in place of the BSDF. With `mis`, weighted against phase sampling for
/// area lights (the path tracer also counts the lights its phase samples hit); without, in
/// full (the photon mapper's eye pass, where nothing else counts direct light).
pub(crate) fn scatter_nee(
    world: &World,
    m: &Medium,
    medium: Option<u32>,
    p: Vec3,
    travel: Vec3,
    mis: bool,
    rng: &mut Rng,
) -> Rgb {
    let mut l = Rgb::ZERO;
    for light in &world.lights.sources {
        let Some(ds) = light.sample_direct(p, rng.next_2d()) else {
            continue;
        };
        // Light arrives travelling along −wi and leaves toward where `travel` came from.
        let ph = m.phase.eval(-ds.wi, -travel);
        if ph <= 0.0 {
            continue;
        }
        let shadow = shadow_ray_from(p, ds.point, ds.light_normal, world.geometry.scene_scale());
        let tr = world.transmittance(&shadow, medium);
        if tr == Rgb::ZERO {
            continue;
        }
        let w = if light.is_delta() || !mis {
            1.0
        } else {
            power_heuristic(shadow_pdf(light, &ds), ph)
        };
        l += ds.value * tr * (ph * w);
    }
    l
}

/// Renders the reference image: `opts.spp` path-traced samples per pixel with eye seed `seed`,
/// through the same image loop, film filter and NaN guard as the photon mapper. Always with
/// independent numbers (a reference's many bounces would outrun any sequence's dimensions).
pub fn path_trace(
    world: &World,
    opts: &RenderOptions,
    seed: u64,
    progress: &dyn Progress,
    stats: &mut RenderStats,
) -> Image {
    let pixels = PixelSamples {
        seed,
        kind: SamplerKind::Independent,
        first: 0,
    };
    // No scratch: a path carries its state on the stack.
    let radiance =
        |ray: &Ray, sampler: &mut Sampler, _: &mut ()| path_radiance(world, ray, sampler.rng());
    render_image(world, opts, &pixels, progress, stats, || (), radiance)
}
