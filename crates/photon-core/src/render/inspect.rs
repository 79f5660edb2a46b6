//! Inspect: what the eye pass computes for one pixel, broken down for the debugger's pixel
//! inspector. It runs the same estimate code as the render, with a counting observer.

use super::CameraRays;
use super::shade::{ShadeScratch, Shader};
use crate::bsdf::{BsdfKind, dielectric_split};
use crate::estimate::{GatherQuery, GatherSphere, classify_gather, estimate_radiance};
use crate::kdtree::NearestPhotons;
use crate::math::{Frame, Rgb, Rng};
use crate::observe::{CountingObserver, NoObserver};
use crate::photon::{MapKind, PathKind, PhotonMap, PhotonMaps};
use crate::sampler::Sampler;
use crate::scene::{Component, FilterKind};
use crate::world::World;
use glam::Vec3;

/// One surface the pixel's eye ray met.
#[derive(Clone, Debug)]
pub struct HitReport {
    /// Where.
    pub point: Vec3,
    /// The shape's name.
    pub shape: String,
    /// The shape's index in the scene.
    pub shape_index: u32,
    /// Direction toward where the eye ray came from.
    pub wo: Vec3,
    /// The material kind.
    pub material: &'static str,
    /// What the eye pass did there: "reflect", "refract" or "shade".
    pub event: &'static str,
}

/// One radiance estimate at the shaded point, with the scene's settings.
#[derive(Clone, Debug)]
pub struct EstimateReport {
    /// Which map.
    pub map: MapKind,
    /// Photons used (k found, at most k).
    pub found: usize,
    /// The gather radius.
    pub radius: f32,
    /// Photons taken as candidates while searching (inside the shrinking radius, passed the fix).
    pub candidates: u64,
    /// Photons inside the radius rejected by the corner fix (stored normal disagrees).
    pub rejected_normal: u64,
    /// Photons whose distance was tested.
    pub visited: u64,
    /// The estimate.
    pub value: Rgb,
    /// The same estimate without and with weighting (the filter) and normal exclusion:
    /// `[neither, filter only, exclusion only, both]`.
    pub variants: [Rgb; 4],
    /// Every photon out to 1.5 × the gather radius (at most the largest radius) with its
    /// verdict: the debugger's gather sphere.
    pub sphere: GatherSphere,
}

/// One ray-marching step through a medium (see [`MediumReport`]). Each value is the light the
/// step adds toward the segment's start: what scatters toward the viewer there, times the
/// transmittance back to the start and the step's length.
#[derive(Clone, Copy, Debug)]
pub struct MarchStep {
    /// Distance from the segment's start to the step's midpoint.
    pub t: f32,
    /// The midpoint.
    pub point: Vec3,
    /// Transmittance from the segment's start to the midpoint.
    pub transmittance: Rgb,
    /// Single scattering: light from the lights by shadow rays (through the media between).
    pub single: Rgb,
    /// Multiple scattering: the volume map's estimate (photons after more than one bounce).
    pub multiple: Rgb,
    /// Volume caustics: the beam estimate's photons (L S+ V) projecting into this step.
    pub caustic: Rgb,
}

/// The part of the eye path that runs through a participating medium, marched as the eye pass
/// marches it and broken down step by step.
#[derive(Clone, Debug)]
pub struct MediumReport {
    /// The medium's name (its id in the scene file).
    pub medium: String,
    /// The index in [`PixelInspection::hits`] of the surface that ends the segment; equal to
    /// the number of hits if the ray leaves the scene in the medium.
    pub before_hit: usize,
    /// Where the segment starts (the camera or the last surface).
    pub start: Vec3,
    /// How far it is marched (to the surface, or at most twice the scene's size).
    pub length: f32,
    /// The step length.
    pub step: f32,
    /// Transmittance from the camera to the segment's start, through the media before it.
    pub eye_transmittance: Rgb,
    /// Transmittance across the segment, to the surface that ends it (zero if none does).
    pub transmittance: Rgb,
    /// The steps.
    pub steps: Vec<MarchStep>,
}

impl MediumReport {
    /// Single scattering over the segment, toward its start.
    pub fn single(&self) -> Rgb {
        self.steps.iter().map(|s| s.single).sum()
    }

    /// Multiple scattering over the segment, toward its start.
    pub fn multiple(&self) -> Rgb {
        self.steps.iter().map(|s| s.multiple).sum()
    }

    /// Volume caustics over the segment, toward its start.
    pub fn caustic(&self) -> Rgb {
        self.steps.iter().map(|s| s.caustic).sum()
    }

    /// All the segment's in-scattered light as it reaches the camera (times
    /// [`MediumReport::eye_transmittance`]).
    pub fn at_camera(&self) -> Rgb {
        self.eye_transmittance * (self.single() + self.multiple() + self.caustic())
    }
}

/// Everything the inspector shows for one pixel.
#[derive(Clone, Debug, Default)]
pub struct PixelInspection {
    /// The pixel.
    pub pixel: (u32, u32),
    /// The surfaces along the (most likely) eye path: "cross" for a medium boundary.
    pub hits: Vec<HitReport>,
    /// The segments of the eye path inside media, in order.
    pub media: Vec<MediumReport>,
    /// Transmittance through the media from the camera to the shaded surface (one if no medium
    /// lies between; the mirrors' and glass's own weights are not in it).
    pub surface_transmittance: Rgb,
    /// Direct light at the shaded point (64 shadow-ray samples per light).
    pub direct: Rgb,
    /// The caustic and indirect estimates at the shaded point.
    pub estimates: Vec<EstimateReport>,
}

fn material_name(kind: &BsdfKind) -> &'static str {
    match kind {
        BsdfKind::Diffuse { .. } => "diffuse",
        BsdfKind::Mirror => "mirror",
        BsdfKind::Dielectric { .. } => "glass",
        BsdfKind::Phong { .. } => "phong",
        BsdfKind::Null => "null (medium boundary)",
    }
}

/// Follows the centre ray of pixel `(px, py)` of a `width × height` image through mirrors and
/// glass (taking the likelier of reflection and refraction) and medium boundaries to its first
/// diffuse surface, and breaks down what the eye pass computes there and in the media on the
/// way (single and multiple scattering and volume caustics, step by step).
pub fn inspect_pixel(
    world: &World,
    maps: &PhotonMaps,
    width: u32,
    height: u32,
    px: u32,
    py: u32,
) -> PixelInspection {
    let mut report = PixelInspection {
        pixel: (px, py),
        surface_transmittance: Rgb::ONE,
        ..Default::default()
    };
    let camera = CameraRays::new(&world.scene.camera, width, height);
    let mut ray = camera.ray(px as f32 + 0.5, py as f32 + 0.5);
    let s = &world.scene.settings;
    let shader: Shader<_> = Shader {
        irradiance: None,
        world,
        maps,
        settings: s,
        obs: &NoObserver,
    };
    // The inspector's own averages (64 shadow rays, 16 per march step) use independent numbers.
    let mut sampler =
        Sampler::independent(Rng::stream(s.seed, 4, py as u64 * width as u64 + px as u64));
    let mut medium = world.scene.camera.medium;
    let mut eye_tr = Rgb::ONE;
    for _ in 0..16 {
        let found = world.geometry.intersect(&ray);
        if let Some(m) = world.medium(medium) {
            let t_hit = found.map_or(f32::INFINITY, |h| h.t);
            let mut scratch = ShadeScratch::new(s.volume_lookup_size);
            let steps = shader.march_steps(&ray, t_hit, m, medium, 16, sampler.rng(), &mut scratch);
            let (length, _, step) = shader.march_layout(t_hit);
            let tr = m.transmittance(t_hit);
            report.media.push(MediumReport {
                medium: m.name.clone(),
                before_hit: report.hits.len(),
                start: ray.origin,
                length,
                step,
                eye_transmittance: eye_tr,
                transmittance: tr,
                steps,
            });
            eye_tr *= tr;
        }
        let Some(hit) = found else {
            break;
        };
        let bsdf = world.bsdf(hit.shape);
        let hit_report = |event| HitReport {
            point: hit.p,
            shape: world.scene.shapes[hit.shape as usize].name.clone(),
            shape_index: hit.shape,
            wo: -ray.dir,
            material: material_name(&bsdf.kind),
            event,
        };
        if bsdf.is_null() {
            report.hits.push(hit_report("cross"));
            medium = world.medium_across(&hit, ray.dir);
            ray = hit.spawn(ray.dir);
            continue;
        }
        let frame = Frame::from_normal(hit.ns);
        let wo = frame.to_local(-ray.dir);
        let next_dir = match bsdf.kind {
            BsdfKind::Mirror => Some(Vec3::new(-wo.x, -wo.y, wo.z)),
            BsdfKind::Dielectric { eta } => {
                let [(r, wr), (t, wt)] = dielectric_split(wo, eta);
                Some(if wt > wr && t != Vec3::ZERO { t } else { r })
            }
            _ => None,
        };
        if let Some(local) = next_dir {
            let wi = frame.to_world(local);
            let refracted = wi.dot(hit.ng) * (-ray.dir).dot(hit.ng) < 0.0;
            report
                .hits
                .push(hit_report(if refracted { "refract" } else { "reflect" }));
            if refracted {
                medium = world.medium_across(&hit, wi);
            }
            ray = hit.spawn(wi);
            continue;
        }
        report.hits.push(hit_report("shade"));
        report.surface_transmittance = eye_tr;
        let n = if (-ray.dir).dot(hit.ng) >= 0.0 {
            hit.ns
        } else {
            -hit.ns
        };
        let samples = 64;
        for _ in 0..samples {
            report.direct +=
                shader.direct(&hit, n, &frame, wo, medium, 0, &mut sampler) / samples as f32;
        }
        let mut scratch = NearestPhotons::new(s.lookup_size);
        let mut estimate = |map: &PhotonMap, kind: Option<PathKind>, max_r: f32| {
            let q = GatherQuery {
                p: hit.p,
                n,
                wo: -ray.dir,
                k: s.lookup_size,
                max_d2: max_r * max_r,
                kind,
                normal_cos: s.normal_exclusion,
                filter: s.filter,
                shape: s.gather,
                boundary: s.boundary_correction,
            };
            let obs = CountingObserver::default();
            let value = estimate_radiance(map, bsdf, &q, &obs, &mut scratch, &mut 0.0);
            let r2 = scratch.gather_r2(q.max_d2);
            let found = scratch.len();
            let weighted = if s.filter == FilterKind::None {
                FilterKind::Cone { k: 1.1 }
            } else {
                s.filter
            };
            let threshold = s.normal_exclusion.unwrap_or(0.9);
            let mut variants = [Rgb::ZERO; 4];
            for (i, (f, ne)) in [
                (FilterKind::None, None),
                (weighted, None),
                (FilterKind::None, Some(threshold)),
                (weighted, Some(threshold)),
            ]
            .into_iter()
            .enumerate()
            {
                let qv = GatherQuery {
                    filter: f,
                    normal_cos: ne,
                    ..q
                };
                variants[i] =
                    estimate_radiance(map, bsdf, &qv, &NoObserver, &mut scratch, &mut 0.0);
            }
            let extent_d2 = if found == q.k {
                (r2 * 2.25).min(q.max_d2)
            } else {
                q.max_d2
            };
            EstimateReport {
                sphere: classify_gather(map, &q, extent_d2),
                map: map.kind,
                found,
                radius: r2.sqrt(),
                candidates: obs.get(6),
                rejected_normal: obs.get(7),
                visited: obs.get(4),
                value,
                variants,
            }
        };
        if let Some(m) = &maps.caustic {
            report
                .estimates
                .push(estimate(m, None, s.caustic_lookup_radius));
        }
        if let Some(m) = &maps.global {
            report
                .estimates
                .push(estimate(m, Some(PathKind::Indirect), world.global_radius()));
        }
        break;
    }
    report
}

/// The value of pixel `(px, py)` of a `width × height` image in each component (all, direct,
/// specular, caustic, indirect), over `spp` samples drawn exactly as the eye pass with eye seed
/// `seed` draws them, averaged within the pixel (the film's pixel filter, which also spreads
/// samples into neighbours, is left out). The components add up to "all".
pub fn pixel_components(
    world: &World,
    maps: &PhotonMaps,
    width: u32,
    height: u32,
    (px, py): (u32, u32),
    spp: u32,
    seed: u64,
) -> Vec<(Component, Rgb)> {
    let camera = CameraRays::new(&world.scene.camera, width, height);
    let shader: Shader<_> = Shader {
        irradiance: None,
        world,
        maps,
        settings: &world.scene.settings,
        obs: &NoObserver,
    };
    let spp = spp.max(1);
    let mut scratch = ShadeScratch::new(world.scene.settings.lookup_size);
    // The eye pass's own sampler for this pixel, so the numbers are the render's.
    let pixels = super::PixelSamples {
        seed,
        kind: world.scene.settings.sampler,
        first: 0,
    };
    let pass = pixels.pass();
    [
        Component::All,
        Component::Direct,
        Component::Specular,
        Component::Caustic,
        Component::Indirect,
    ]
    .into_iter()
    .map(|c| {
        let mut sampler = pixels.pixel(&pass, py as u64 * width as u64 + px as u64);
        scratch.hints = [0.0; 3];
        let mut sum = Rgb::ZERO;
        for s in 0..spp {
            sampler.start_sample(s as u64);
            let (x, y) = super::sample_position(px, py, s, spp, &mut sampler);
            let l = shader.li(&camera.ray(x, y), 0, c, true, &mut sampler, &mut scratch);
            // The eye pass's guard: a NaN, infinite or negative sample counts as black.
            if l.is_finite() && l.min_element() >= 0.0 {
                sum += l;
            }
        }
        (c, sum / spp as f32)
    })
    .collect()
}
