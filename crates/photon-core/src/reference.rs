//! Reference: an unbiased path tracer over the same scene, lights and BSDFs as the photon
//! mapper — what `photon reference` renders and the photon mapper's error is measured against.
//!
//! At every non-delta surface it takes one shadow-ray sample per light (next-event estimation)
//! and samples the BSDF for the next direction; a BSDF-sampled ray that hits an area light adds
//! that light's emission too, and the two estimates are combined with the power heuristic
//! (multiple importance sampling), so neither small bright lights nor glossy lobes make noise.
//! Delta lights are reached only by shadow rays, delta BSDFs (mirror, glass) only by sampling.
//! Russian roulette on the path throughput ends long paths without bias.

use crate::bsdf::Mode;
use crate::geometry::Ray;
use crate::image::Image;
use crate::math::{Frame, Rgb, Rng};
use crate::render::{Progress, RenderOptions, RenderStats, render_image};
use crate::scene::PhotonSettings;
use crate::world::World;

/// Bounces before Russian roulette may end a path.
const RR_START: u32 = 3;

/// The power heuristic (β = 2) weight of a sample drawn with density `a` against one with `b`.
fn power_heuristic(a: f32, b: f32) -> f32 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 > 0.0 { a2 / (a2 + b2) } else { 0.0 }
}

/// Radiance arriving along `ray`, by path tracing.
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
    // How the current ray was sampled: `None` from the camera or a delta lobe (emission counts
    // in full), else the BSDF density (emission is weighted against the shadow rays).
    let mut last_pdf: Option<f32> = None;
    let mut last_p = ray.origin;
    for depth in 0..=depth_limit {
        let Some(hit) = world.geometry.intersect(&ray) else {
            break;
        };
        let shape = &world.scene.shapes[hit.shape as usize];
        let front = ray.dir.dot(hit.ng) < 0.0;
        if let Some(le) = shape.emission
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
        let bsdf = world.bsdf(hit.shape);
        let frame = Frame::from_normal(hit.ns);
        let wo = frame.to_local(-ray.dir);
        if !bsdf.is_specular() {
            // Next-event estimation: one sample per light.
            for light in &world.lights.sources {
                let u = [rng.next_f32(), rng.next_f32(), rng.next_f32()];
                let Some(ds) = light.sample_direct(hit.p, u) else {
                    continue;
                };
                let wi = frame.to_local(ds.wi);
                let f = bsdf.eval(wo, wi);
                if f == Rgb::ZERO {
                    continue;
                }
                if !world
                    .geometry
                    .unoccluded(&hit.shadow_ray_to(ds.point, ds.light_normal))
                {
                    continue;
                }
                let w = if light.is_delta() {
                    1.0
                } else {
                    let cos_l = -ds.wi.dot(ds.light_normal);
                    let area = light.area().unwrap_or(0.0);
                    let pdf_light = ds.dist * ds.dist / (cos_l.max(1e-12) * area);
                    power_heuristic(pdf_light, bsdf.pdf(wo, wi))
                };
                l += beta * f * ds.value * (wi.z.abs() * w);
            }
        }
        let Some(s) = bsdf.sample(wo, rng.next_2d(), Mode::Radiance) else {
            break;
        };
        beta *= s.weight;
        last_pdf = (!s.specular).then(|| bsdf.pdf(wo, s.wi));
        last_p = hit.p;
        if depth >= RR_START {
            let q = beta.max_element().min(0.95);
            if rng.next_f32() >= q {
                break;
            }
            beta /= q;
        }
        if !beta.is_finite() || beta.max_element() <= 0.0 {
            break;
        }
        let wi = frame.to_world(s.wi);
        ray = hit.spawn(wi);
    }
    l
}

/// Renders the reference image: `opts.spp` path-traced samples per pixel with eye seed `seed`,
/// through the same image loop, film filter and NaN guard as the photon mapper.
pub fn path_trace(
    world: &World,
    opts: &RenderOptions,
    seed: u64,
    progress: &dyn Progress,
    stats: &mut RenderStats,
) -> Image {
    render_image(
        world,
        opts,
        seed,
        progress,
        stats,
        || (),
        |ray, rng, _| path_radiance(world, ray, rng),
    )
}
