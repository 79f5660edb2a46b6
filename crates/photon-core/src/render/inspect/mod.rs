//! Inspect: one pixel of the render, as the render computed it, broken down for the debugger's
//! pixel inspector.
//!
//! The inspector does not trace a path of its own. It replays the tiles that make the pixel —
//! the same samples, in the same order, through the same eye pass ([`Shader::li`]) over the
//! same photon maps — with an observer that records what the eye pass reports through its hooks
//! (the surfaces each camera path meets, the parts it branches into and their weights, every
//! term it adds: emission, direct light, each estimate, final-gather rays, each ray-marching
//! step). The pixel's value is then the film's own sum for that pixel, so it equals the image's
//! pixel bit for bit, and the recorded terms, weighted along their paths and splatted with the
//! same filter weights, add up to it: there is nothing to keep in step with the render.

mod record;
mod report;

use super::camera::CameraRays;
use super::film::{TileFilm, resolve_one};
use super::shade::{ShadeScratch, Shader};
use super::{PixelSamples, TILE, tile_corners, tile_samples};
use crate::estimate::{GatherQuery, GatherSphere};
use crate::integrator::SppmStats;
use crate::integrator::photon_mapper::irradiance_cache;
use crate::math::Rgb;
use crate::photon::{MapKind, PathKind, PhotonMaps};
use crate::scene::Component;
use crate::world::World;
use glam::{DVec3, Vec3};
use record::{EyeRecorder, Path, components};
use report::describe_path;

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
    /// The surface coordinates there (what textures are looked up by).
    pub uv: glam::Vec2,
    /// The diffuse colour there: a texture's value (the texel, filtered) where it is textured.
    pub albedo: crate::math::Rgb,
    /// True if the BSDF's colour comes from a texture.
    pub textured: bool,
    /// What the eye pass did there: "reflect", "refract", "shade", "cross" (a medium boundary)
    /// or "back face".
    pub event: &'static str,
}

/// One radiance estimate the eye pass made at the shaded point, as it made it.
#[derive(Clone, Debug)]
pub struct EstimateReport {
    /// Which map.
    pub map: MapKind,
    /// The query the eye pass gathered for (point, normal, k, radius, path kind, corner fix,
    /// filter, gather shape, boundary correction).
    pub query: GatherQuery,
    /// The squared radius the search started from: the previous nearby search's, which the eye
    /// pass tries first ([`crate::estimate::gather_with_hint`]; 0 for none).
    pub hint: f32,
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
    /// What the adaptive radius chose and why (estimated bias and noise; `None` with a fixed k).
    pub adaptive: Option<crate::estimate::adaptive::Choice>,
    /// Every photon out to 1.5 × the gather radius (at most the largest radius) with its
    /// verdict: the debugger's gather sphere.
    pub sphere: GatherSphere,
}

impl EstimateReport {
    /// What it estimates: the caustic map, the global map's caustic photons (the fallback when
    /// no caustic map was built) or its indirect photons.
    pub fn label(&self) -> &'static str {
        match (self.map, self.query.kind) {
            (MapKind::Caustic, _) => "caustic map",
            (MapKind::Global, Some(PathKind::Caustic)) => "global map, caustic photons",
            (MapKind::Global, _) => "global map",
            (MapKind::Volume, _) => "volume map",
            (MapKind::VolumeCaustic, _) => "volume caustic map",
        }
    }
}

/// One ray-marching step through a medium (see [`MediumReport`]). Each value is the light the
/// eye pass added for this step toward the segment's start: what scatters toward the viewer
/// there, times the transmittance back to the start and the step's length.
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
    /// Multiple scattering: the volume map's estimate (photons after more than one bounce),
    /// read every few steps.
    pub multiple: Rgb,
    /// Volume caustics: the beam estimate's photons (L S+ V) along this step.
    pub caustic: Rgb,
}

/// The part of the eye path that runs through a participating medium, as the eye pass marched
/// it, step by step.
#[derive(Clone, Debug)]
pub struct MediumReport {
    /// The medium's name (its id in the scene file).
    pub medium: String,
    /// The index in [`PixelInspection::hits`] of the surface that ends the segment; equal to
    /// the number of hits if the ray leaves the scene in the medium.
    pub before_hit: usize,
    /// Where the segment starts (the camera or the last surface).
    pub start: Vec3,
    /// How far it is marched (to the surface, or at most four times the scene's size).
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

/// How the render being inspected took its samples: `passes` eye passes over the same photon
/// maps, each of `spp` samples per pixel, pass `p` taking samples `p · spp …` of every pixel's
/// sequence with eye seed `seed`; the image is the mean of the passes' images.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EyeSamples {
    /// The eye pass's seed.
    pub seed: u64,
    /// Samples per pixel of each pass.
    pub spp: u32,
    /// Passes.
    pub passes: u32,
}

impl EyeSamples {
    /// `photon render`'s: one pass of `spp` samples with the scene's seed.
    pub fn render(world: &World, spp: u32) -> Self {
        Self {
            seed: world.scene.settings.seed,
            spp,
            passes: 1,
        }
    }
}

/// Everything the inspector shows for one pixel.
#[derive(Clone, Debug, Default)]
pub struct PixelInspection {
    /// The pixel.
    pub pixel: (u32, u32),
    /// The pixel's value in the image, exactly as the render computed it (its own and its
    /// neighbours' samples through the film's pixel filter, averaged over the passes).
    pub value: Rgb,
    /// The value split by the part of the light transport: `[all, direct, specular, caustic,
    /// indirect]`, each through the same filter weights; the four parts add up to `all`.
    pub components: Vec<(Component, Rgb)>,
    /// The radiance of each of the pixel's own samples, as the render splatted them (pass by
    /// pass).
    pub sample_values: Vec<Rgb>,
    /// The surfaces along the pixel's first camera path, following its heaviest branch through
    /// mirrors and glass: "cross" for a medium boundary.
    pub hits: Vec<HitReport>,
    /// The segments of that path inside media, in order.
    pub media: Vec<MediumReport>,
    /// Transmittance through the media from the camera to the shaded surface (one if no medium
    /// lies between; the mirrors' and glass's own weights are not in it).
    pub surface_transmittance: Rgb,
    /// Direct light the first camera path's shadow rays found at the shaded point.
    pub direct: Rgb,
    /// The radiance estimates the first camera path made at the shaded point.
    pub estimates: Vec<EstimateReport>,
    /// Final gathering at the shaded point, if the render gathered there: the rays and the
    /// indirect light they brought.
    pub final_gather: Option<(u32, Rgb)>,
    /// Light the first camera path brought back along a Phong surface's glossy lobe.
    pub glossy: Rgb,
    /// For a pixel of a progressive (SPPM) render: its state after the last pass.
    pub sppm: Option<SppmPixel>,
}

/// A pixel of a progressive photon mapping render, read from the render's own state.
#[derive(Clone, Copy, Debug)]
pub struct SppmPixel {
    /// Passes rendered.
    pub passes: u32,
    /// Its photon count N (α of each pass's photons kept).
    pub photons: f32,
    /// Its gather radius after the last pass.
    pub radius: f32,
    /// What its eye paths saw themselves: light sources seen directly and through mirrors and
    /// glass, and direct light at the visible points, averaged over the passes.
    pub eye: Rgb,
    /// What the photons brought: `τ / (passes · π R²)`.
    pub photon: Rgb,
}

impl PixelInspection {
    /// The value of component `c` ([`PixelInspection::components`]).
    pub fn component(&self, c: Component) -> Rgb {
        self.components
            .iter()
            .find(|(k, _)| *k == c)
            .map_or(Rgb::ZERO, |(_, v)| *v)
    }
}

/// Replays the render of the pixel `(px, py)` of a `width × height` image with the photon
/// mapper over `maps`, its samples taken as `samples` says, and reports it: the pixel's value
/// and components through the film, and its first camera path's surfaces, media, direct light
/// and estimates at the shaded point (see the module's documentation).
pub fn inspect_pixel(
    world: &World,
    maps: &PhotonMaps,
    (width, height): (u32, u32),
    (px, py): (u32, u32),
    samples: &EyeSamples,
) -> PixelInspection {
    let s = &world.scene.settings;
    let recorder = EyeRecorder::default();
    let cache = irradiance_cache(world, maps);
    let shader: Shader<EyeRecorder> = Shader {
        world,
        maps,
        settings: s,
        obs: &recorder,
        irradiance: cache.as_ref(),
    };
    let camera = CameraRays::new(&world.scene.camera, width, height);
    let filter = world.scene.film.filter;
    let spp = samples.spp.max(1);
    let passes = samples.passes.max(1);
    let mut value = Rgb::ZERO;
    let mut parts = [DVec3::ZERO; 4];
    let mut sample_values = Vec::new();
    let mut first_path: Option<Path> = None;
    for pass in 0..passes {
        let pixels = PixelSamples {
            seed: samples.seed,
            kind: s.sampler,
            first: pass * spp,
        };
        let sampler = pixels.pass();
        let (mut sum, mut weight) = (Rgb::ZERO, 0.0f32);
        let (mut part_sum, mut part_weight) = ([DVec3::ZERO; 4], 0.0f64);
        // Only the tiles whose films reach the pixel add to it; merged in the render's order.
        for (x0, y0) in tile_corners(width, height) {
            let (x1, y1) = ((x0 + TILE).min(width), (y0 + TILE).min(height));
            let mut film = TileFilm::new(x0, y0, x1, y1, filter);
            if !film.reaches(px, py) {
                continue;
            }
            let mut scratch = ShadeScratch::new(s.lookup_size);
            tile_samples(
                &camera,
                &pixels,
                &sampler,
                width,
                (x0, y0, x1, y1),
                spp,
                &mut scratch,
                |_, ray, smp, scratch| {
                    recorder.begin();
                    let l = shader.li(ray, 0, Component::All, true, smp, scratch);
                    (l, recorder.take())
                },
                |qx, qy, _, x, y, l, path| {
                    film.splat(qx, qy, x, y, l);
                    // The guard made a bad sample black: its terms count for nothing.
                    let c = if l == Rgb::ZERO {
                        [DVec3::ZERO; 4]
                    } else {
                        components(&path)
                    };
                    let w = film.splat_weight(qx, qy, x, y, px, py) as f64;
                    for (a, b) in part_sum.iter_mut().zip(c) {
                        *a += w * b;
                    }
                    part_weight += w;
                    if (qx, qy) == (px, py) {
                        sample_values.push(l);
                        if first_path.is_none() {
                            first_path = Some(path);
                        }
                    }
                },
            );
            let (s, w) = film.at(px, py);
            sum += s;
            weight += w;
        }
        // As the app averages its passes' images: a running sum, then one division.
        value += resolve_one(sum, weight);
        if part_weight > 0.0 {
            for (a, b) in parts.iter_mut().zip(part_sum) {
                *a += b / part_weight;
            }
        }
    }
    let value = value / passes as f32;
    let rgb = |d: DVec3| Rgb::new(d.x as f32, d.y as f32, d.z as f32) / passes as f32;
    let mut report = PixelInspection {
        pixel: (px, py),
        value,
        components: vec![
            (Component::All, value),
            (Component::Direct, rgb(parts[0])),
            (Component::Specular, rgb(parts[1])),
            (Component::Caustic, rgb(parts[2])),
            (Component::Indirect, rgb(parts[3])),
        ],
        sample_values,
        surface_transmittance: Rgb::ONE,
        ..Default::default()
    };
    if let Some(path) = first_path {
        describe_path(world, maps, &path, &mut report);
    }
    report
}

/// Pixel `(px, py)` of a progressive photon mapping render of width `width`, read from the
/// render's own state after its last pass (`sppm`): its value is the image's pixel, computed
/// by the same expression, and is exactly the sum of its two parts. `None` outside the image.
pub fn inspect_sppm_pixel(
    sppm: &SppmStats,
    width: u32,
    (px, py): (u32, u32),
) -> Option<PixelInspection> {
    let state = sppm
        .pixels
        .get(py as usize * width as usize + px as usize)?;
    let passes = sppm.passes.max(1) as f32;
    let value = state.value(passes);
    Some(PixelInspection {
        pixel: (px, py),
        value,
        components: vec![(Component::All, value)],
        surface_transmittance: Rgb::ONE,
        sppm: Some(SppmPixel {
            passes: sppm.passes,
            photons: state.n,
            radius: state.r2.sqrt(),
            eye: state.eye_part(passes),
            photon: state.photon_part(passes),
        }),
        ..Default::default()
    })
}
