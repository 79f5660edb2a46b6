//! The photon mapper (Jensen's two passes): pass 1 traces photons from the lights into the
//! photon maps, pass 2 renders the image from camera rays, shading each visible point from the
//! maps ([`crate::render::shade`]).

use super::{EachPass, Integrator, Job, Rendered};
use crate::estimate::irradiance::IrradianceCache;
use crate::image::Image;
use crate::observe::Observer;
use crate::photon::map::build_photon_maps_with;
use crate::photon::{MapKind, PhotonMaps};
use crate::render::shade::{ShadeScratch, Shader};
use crate::render::{PixelSamples, Progress, RenderOptions, RenderStats, render_image};
use crate::world::World;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Jensen's two-pass photon mapper with the scene's settings: the photon maps, then the eye
/// pass (direct light, mirrors and glass, the caustic map, the global map read directly or by
/// final gathering).
#[derive(Clone, Copy, Debug, Default)]
pub struct PhotonMapper;

impl Integrator for PhotonMapper {
    const NAME: &'static str = "photon_mapper";

    fn unsupported(&self, world: &World, _opts: &RenderOptions) -> Option<String> {
        let s = &world.scene.settings;
        // Final gathering's rays would need ray marching through media too.
        (world.has_media && s.final_gather > 0).then(|| {
            format!(
                "final gathering (final_gather {}) does not follow light through participating media yet; this scene has a medium: use final_gather 0",
                s.final_gather
            )
        })
    }

    fn render_passes<O: Observer>(&self, job: &Job<'_, O>, each_pass: EachPass<'_>) -> Rendered {
        let (image, stats) = render(job.world, job.opts, job.obs, job.progress);
        each_pass(1, &image);
        Rendered {
            image,
            stats,
            sppm: None,
        }
    }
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
    let seed = world.scene.settings.seed;
    eye_pass_with::<O, true>(world, maps, opts, (seed, 0), obs, progress, stats)
}

/// [`eye_pass`] with the eye rays' seed given apart from the scene's, rendering samples
/// `first_sample .. first_sample + opts.spp` of every pixel (`0 ..` for one whole render): the app renders one sample per pixel at a time over the same photon maps, and with a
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
    let samples = (seed, first_sample);
    eye_pass_with::<O, true>(world, maps, opts, samples, obs, progress, stats)
}

/// Final gathering's precomputed irradiance, when the settings ask for final gathering. Building
/// it is part of the eye pass's preparation (it depends on k, radius and filter, which the app
/// changes without new maps); the pixel inspector builds it the same way.
pub(crate) fn irradiance_cache(world: &World, maps: &PhotonMaps) -> Option<IrradianceCache> {
    let settings = &world.scene.settings;
    match &maps.global {
        Some(g) if settings.final_gather > 0 => {
            Some(IrradianceCache::build(g, settings, world.global_radius()))
        }
        _ => None,
    }
}

/// [`eye_pass_samples`] with the media code compiled in (`MEDIA = true`) or out ([`media_free`]);
/// `samples` is the eye rays' seed and the first sample to render.
fn eye_pass_with<O: Observer, const MEDIA: bool>(
    world: &World,
    maps: &PhotonMaps,
    opts: &RenderOptions,
    (seed, first_sample): (u64, u32),
    obs: &O,
    progress: &dyn Progress,
    stats: &mut RenderStats,
) -> Image {
    let settings = &world.scene.settings;
    let t_cache = Instant::now();
    let cache = irradiance_cache(world, maps);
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
    use crate::observe::NoObserver;
    use crate::render::NoProgress;

    /// [`super::photon_pass`] without the media code, unobserved (all a benchmark needs).
    pub fn photon_pass(world: &World) -> PhotonMaps {
        let stats = &mut RenderStats::default();
        photon_pass_with::<NoObserver, false>(world, &NoObserver, &NoProgress, stats)
    }

    /// [`super::eye_pass`] without the media code, unobserved, with the scene's seed.
    pub fn eye_pass(world: &World, maps: &PhotonMaps, opts: &RenderOptions) -> Image {
        let stats = &mut RenderStats::default();
        let seed = world.scene.settings.seed;
        eye_pass_with::<NoObserver, false>(
            world,
            maps,
            opts,
            (seed, 0),
            &NoObserver,
            &NoProgress,
            stats,
        )
    }
}
