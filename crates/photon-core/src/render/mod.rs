//! Pass 2, the eye pass, and the whole render: photon maps, then camera rays shaded per pixel.

pub mod budget;
mod camera;
mod film;
pub mod inspect;
pub mod mask;
pub mod shade;
pub mod sppm;

pub use camera::CameraRays;

use crate::estimate::irradiance::IrradianceCache;

use crate::image::Image;
use crate::math::{Rgb, Rng};
use crate::observe::Observer;
use crate::photon::map::build_photon_maps_with;
use crate::photon::{MapKind, PhotonMaps};
use crate::sampler::{PassSampler, Sampler, SamplerKind, dims};
use crate::scene::Component;
use crate::world::World;
use film::{TileFilm, resolve};
use rayon::prelude::*;
use shade::{ShadeScratch, Shader};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Side of a square render tile in pixels.
const TILE: u32 = 16;

/// Receives progress of long work (the CLI draws bars with it).
pub trait Progress: Sync {
    /// A phase with `total` units of work begins.
    fn begin(&self, _phase: &str, _total: u64) {}
    /// `done` units of the current phase are finished (absolute).
    fn set(&self, _done: u64) {}
    /// The current phase ended.
    fn end(&self) {}
}

/// No progress reporting.
pub struct NoProgress;
impl Progress for NoProgress {}

/// How to render: image size, samples and which part of the light.
#[derive(Clone, Debug)]
pub struct RenderOptions {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// The light-transport component to render.
    pub component: Component,
}

/// Figures of one render, for `--json` and the debugger.
#[derive(Clone, Debug, Default)]
pub struct RenderStats {
    /// Seconds tracing photons (both maps).
    pub emit_s: f64,
    /// Seconds balancing kd-trees.
    pub build_s: f64,
    /// Seconds in the eye pass.
    pub render_s: f64,
    /// Photons stored in the global map (0 if not built).
    pub global_stored: usize,
    /// Photon paths emitted for the global map.
    pub global_emitted: u64,
    /// Photons stored in the caustic map (0 if not built).
    pub caustic_stored: usize,
    /// Photon paths emitted for the caustic map.
    pub caustic_emitted: u64,
    /// Photons stored in the volume map (0 if not built).
    pub volume_stored: usize,
    /// Photons stored in the volume caustic map (0 if not built).
    pub volume_caustic_stored: usize,
    /// Whether each map was built.
    pub built: Vec<MapKind>,
    /// Samples that were NaN or infinite and were dropped.
    pub nan_count: u64,
    /// Photons dropped for non-finite positions or power.
    pub photons_rejected: usize,
    /// Maps whose tracing stopped at the emission cap.
    pub capped: Vec<MapKind>,
}

/// Why the photon mapper cannot render `world` with its settings, if it cannot: final
/// gathering and progressive photon mapping do not follow light through participating media
/// (their gather rays and visible points would need ray marching too), so with a medium they
/// are refused rather than rendered wrong.
pub fn unsupported(world: &World) -> Option<String> {
    let s = &world.scene.settings;
    if !world.has_media {
        return None;
    }
    if s.final_gather > 0 {
        return Some(format!(
            "final gathering (final_gather {}) does not follow light through participating media yet; this scene has a medium: use final_gather 0",
            s.final_gather
        ));
    }
    if s.sppm_passes > 0 {
        return Some(format!(
            "progressive photon mapping (sppm_passes {}) does not follow light through participating media yet; this scene has a medium: use sppm_passes 0",
            s.sppm_passes
        ));
    }
    None
}

/// Pass 1: builds the photon maps the scene needs, filling the timing fields of `stats`.
pub fn photon_pass<O: Observer>(
    world: &World,
    obs: &O,
    progress: &dyn Progress,
    stats: &mut RenderStats,
) -> PhotonMaps {
    photon_pass_with::<O, true>(world, obs, progress, stats)
}

/// [`photon_pass`] with the media code compiled in (`MEDIA = true`) or out ([`media_free`]).
fn photon_pass_with<O: Observer, const MEDIA: bool>(
    world: &World,
    obs: &O,
    progress: &dyn Progress,
    stats: &mut RenderStats,
) -> PhotonMaps {
    let settings = &world.scene.settings;
    let total = settings.global_photons as u64
        + if world.has_specular() {
            settings.caustic_photons as u64
        } else {
            0
        };
    progress.begin("photons", total);
    let global_done = AtomicU64::new(0);
    let maps = build_photon_maps_with::<O, MEDIA>(world, settings, 0, obs, &|kind, n| {
        let base = if kind == MapKind::Caustic {
            global_done.load(Ordering::Relaxed)
        } else {
            0
        };
        if kind == MapKind::Global {
            global_done.store(n as u64, Ordering::Relaxed);
        }
        progress.set(base + n as u64);
    });
    progress.end();
    for map in [
        &maps.global,
        &maps.caustic,
        &maps.volume,
        &maps.volume_caustic,
    ]
    .into_iter()
    .flatten()
    {
        stats.emit_s += map.trace_s;
        stats.build_s += map.build_s;
        stats.built.push(map.kind);
        stats.photons_rejected += map.rejected_nonfinite();
        if map.hit_emission_cap {
            stats.capped.push(map.kind);
        }
        match map.kind {
            MapKind::Global => {
                stats.global_stored = map.len();
                stats.global_emitted = map.emitted;
            }
            MapKind::Caustic => {
                stats.caustic_stored = map.len();
                stats.caustic_emitted = map.emitted;
            }
            // Traced with the surface map of their pass: its time and paths, counted once.
            MapKind::Volume | MapKind::VolumeCaustic => {
                stats.emit_s -= map.trace_s;
                if map.kind == MapKind::Volume {
                    stats.volume_stored = map.len();
                } else {
                    stats.volume_caustic_stored = map.len();
                }
            }
        }
    }
    maps
}

/// Pass 2: renders the image from the maps. Deterministic: pixel `i` always uses random stream
/// `(seed, eye, i)` and tiles are merged in order.
pub fn eye_pass<O: Observer>(
    world: &World,
    maps: &PhotonMaps,
    opts: &RenderOptions,
    obs: &O,
    progress: &dyn Progress,
    stats: &mut RenderStats,
) -> Image {
    eye_pass_seeded(
        world,
        maps,
        opts,
        world.scene.settings.seed,
        obs,
        progress,
        stats,
    )
}

/// [`eye_pass`] with the eye rays' seed given apart from the scene's.
#[allow(clippy::too_many_arguments)]
pub fn eye_pass_seeded<O: Observer>(
    world: &World,
    maps: &PhotonMaps,
    opts: &RenderOptions,
    seed: u64,
    obs: &O,
    progress: &dyn Progress,
    stats: &mut RenderStats,
) -> Image {
    eye_pass_with::<O, true>(world, maps, opts, seed, 0, obs, progress, stats)
}

/// [`eye_pass_seeded`] rendering samples `first_sample .. first_sample + opts.spp` of every
/// pixel: the app renders one sample per pixel at a time over the same photon maps, and with a
/// low-discrepancy sampler those passes are successive points of each pixel's sequence, as the
/// samples of one render would be (not an independent one-sample image each). The numbers past
/// the sequences' dimensions, and the independent sampler's, come from pixel streams that
/// start from `seed + first_sample`.
#[allow(clippy::too_many_arguments)]
pub fn eye_pass_samples<O: Observer>(
    world: &World,
    maps: &PhotonMaps,
    opts: &RenderOptions,
    seed: u64,
    first_sample: u32,
    obs: &O,
    progress: &dyn Progress,
    stats: &mut RenderStats,
) -> Image {
    eye_pass_with::<O, true>(world, maps, opts, seed, first_sample, obs, progress, stats)
}

/// [`eye_pass_seeded`] with the media code compiled in (`MEDIA = true`) or out ([`media_free`]).
#[allow(clippy::too_many_arguments)]
fn eye_pass_with<O: Observer, const MEDIA: bool>(
    world: &World,
    maps: &PhotonMaps,
    opts: &RenderOptions,
    seed: u64,
    first_sample: u32,
    obs: &O,
    progress: &dyn Progress,
    stats: &mut RenderStats,
) -> Image {
    let settings = &world.scene.settings;
    // Final gathering reads precomputed irradiance; building it is part of the eye pass's
    // preparation (it depends on k, radius and filter, which the app changes without new maps).
    let t_cache = Instant::now();
    let cache = match &maps.global {
        Some(g) if settings.final_gather > 0 => {
            Some(IrradianceCache::build(g, settings, world.global_radius()))
        }
        _ => None,
    };
    stats.build_s += t_cache.elapsed().as_secs_f64();
    let shader: Shader<O, MEDIA> = Shader {
        world,
        maps,
        settings,
        obs,
        irradiance: cache.as_ref(),
    };
    let pixels = PixelSamples {
        seed,
        kind: settings.sampler,
        first: first_sample,
    };
    render_image(
        world,
        opts,
        &pixels,
        progress,
        stats,
        || ShadeScratch::new(settings.lookup_size),
        |ray, sampler, scratch| shader.li(ray, 0, opts.component, true, sampler, scratch),
    )
}

/// Which samples of which sampler an image loop takes in every pixel.
pub(crate) struct PixelSamples {
    /// The seed of the pixels' streams and scrambling.
    pub seed: u64,
    /// The sampler.
    pub kind: SamplerKind,
    /// The first sample's number (the samples are `first .. first + spp`).
    pub first: u32,
}

/// The eye pass's domain of random streams.
const EYE_DOMAIN: u64 = 3;

impl PixelSamples {
    /// The sampler set up for the pass.
    pub fn pass(&self) -> PassSampler {
        PassSampler::new(self.kind, self.seed, EYE_DOMAIN)
    }

    /// Pixel `pixel`'s sampler: its independent stream is `(seed + first, 3, pixel)`.
    pub fn pixel<'a>(&self, pass: &'a PassSampler, pixel: u64) -> Sampler<'a> {
        let rng = Rng::stream(self.seed.wrapping_add(self.first as u64), EYE_DOMAIN, pixel);
        pass.pixel(pixel, rng)
    }
}

/// The image loop every integrator shares: tiles in parallel, `opts.spp` samples per pixel
/// (each pixel its own sampler, [`PixelSamples::pixel`]), the
/// film's pixel filter, the NaN/Inf guard (counted in `stats.nan_count`), tiles merged in a
/// fixed order — so a seed gives the same image for any number of threads. `scratch` makes each
/// tile's working memory, `li` the radiance along one camera ray.
pub(crate) fn render_image<S>(
    world: &World,
    opts: &RenderOptions,
    pixels: &PixelSamples,
    progress: &dyn Progress,
    stats: &mut RenderStats,
    scratch: impl Fn() -> S + Sync,
    li: impl Fn(&crate::geometry::Ray, &mut Sampler, &mut S) -> Rgb + Sync,
) -> Image {
    let pass = pixels.pass();
    let t0 = Instant::now();
    let (w, h) = (opts.width, opts.height);
    let camera = CameraRays::new(&world.scene.camera, w, h);
    let filter = world.scene.film.filter;
    let tiles: Vec<(u32, u32)> = (0..h.div_ceil(TILE))
        .flat_map(|ty| (0..w.div_ceil(TILE)).map(move |tx| (tx * TILE, ty * TILE)))
        .collect();
    let nan = AtomicU64::new(0);
    let done = AtomicU64::new(0);
    progress.begin("render", tiles.len() as u64);
    let spp = opts.spp.max(1);
    let films: Vec<TileFilm> = tiles
        .par_iter()
        .map(|&(x0, y0)| {
            let (x1, y1) = ((x0 + TILE).min(w), (y0 + TILE).min(h));
            let mut film = TileFilm::new(x0, y0, x1, y1, filter);
            let mut scratch = scratch();
            let mut bad = 0;
            for py in y0..y1 {
                for px in x0..x1 {
                    let mut sampler = pixels.pixel(&pass, py as u64 * w as u64 + px as u64);
                    for s in 0..spp {
                        sampler.start_sample((pixels.first + s) as u64);
                        let (x, y) = sample_position(px, py, s, spp, &mut sampler);
                        let l = li(&camera.ray(x, y), &mut sampler, &mut scratch);
                        // Guard: a NaN or infinity never reaches the image; it is counted instead.
                        if l.is_finite() && l.min_element() >= 0.0 {
                            film.splat(px, py, x, y, l);
                        } else {
                            bad += 1;
                            film.splat(px, py, x, y, Rgb::ZERO);
                        }
                    }
                }
            }
            nan.fetch_add(bad, Ordering::Relaxed);
            progress.set(done.fetch_add(1, Ordering::Relaxed) + 1);
            film
        })
        .collect();
    progress.end();
    let mut sum = vec![Rgb::ZERO; (w * h) as usize];
    let mut weight = vec![0.0f32; (w * h) as usize];
    for f in &films {
        f.merge_into(&mut sum, &mut weight, w, h);
    }
    stats.nan_count += nan.load(Ordering::Relaxed);
    stats.render_s = t0.elapsed().as_secs_f64();
    resolve(&sum, &weight, w, h)
}

/// Where sample `s` of `spp` in pixel `(px, py)` lies. The independent sampler's jitter is
/// stratified on a √spp × √spp grid when spp is a square (jittered otherwise); a
/// low-discrepancy sampler's samples are spread evenly already and are taken as they are.
pub(crate) fn sample_position(
    px: u32,
    py: u32,
    s: u32,
    spp: u32,
    sampler: &mut Sampler,
) -> (f32, f32) {
    let strata = (spp as f64).sqrt() as u32;
    let j = sampler.get_2d(dims::PIXEL);
    let (ox, oy) = if sampler.kind() != SamplerKind::Independent {
        (j.x, j.y)
    } else if strata * strata == spp {
        (
            ((s % strata) as f32 + j.x) / strata as f32,
            ((s / strata) as f32 + j.y) / strata as f32,
        )
    } else {
        (j.x, j.y)
    };
    (px as f32 + ox, py as f32 + oy)
}

// ANCHOR: two_passes
/// Both passes: the photon maps, then the image.
pub fn render<O: Observer>(
    world: &World,
    opts: &RenderOptions,
    obs: &O,
    progress: &dyn Progress,
) -> (Image, RenderStats) {
    let mut stats = RenderStats::default();
    let maps = photon_pass(world, obs, progress, &mut stats);
    let image = eye_pass(world, &maps, opts, obs, progress, &mut stats);
    (image, stats)
}
// ANCHOR_END: two_passes

/// Both passes with the media code compiled out: every medium is vacuum, shadow rays are plain
/// occlusion tests and `null` boundaries ordinary (black) surfaces — the renderer as it was
/// before participating media. Nothing renders with it; `benches/media.rs` runs it beside
/// [`photon_pass`] and [`eye_pass`] on scenes without media to show that supporting media costs
/// those scenes nothing.
pub mod media_free {
    use super::*;

    /// [`super::photon_pass`] without the media code.
    pub fn photon_pass<O: Observer>(
        world: &World,
        obs: &O,
        progress: &dyn Progress,
        stats: &mut RenderStats,
    ) -> PhotonMaps {
        photon_pass_with::<O, false>(world, obs, progress, stats)
    }

    /// [`super::eye_pass`] without the media code.
    pub fn eye_pass<O: Observer>(
        world: &World,
        maps: &PhotonMaps,
        opts: &RenderOptions,
        obs: &O,
        progress: &dyn Progress,
        stats: &mut RenderStats,
    ) -> Image {
        let seed = world.scene.settings.seed;
        eye_pass_with::<O, false>(world, maps, opts, seed, 0, obs, progress, stats)
    }
}
