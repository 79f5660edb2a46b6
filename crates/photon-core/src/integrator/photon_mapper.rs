//! The photon mapper (Jensen's two passes): pass 1 traces photons from the lights into the
//! photon maps, pass 2 renders the image from camera rays, shading each visible point from the
//! maps ([`crate::render::shade`]).

use super::{EachPass, Integrator, Job, Rendered};
use crate::estimate::irradiance::IrradianceCache;
use crate::estimate::sight::{Blockers, Sight};
use crate::image::Image;
use crate::observe::Observer;
use crate::photon::map::build_photon_maps_with;
use crate::photon::visible::{Ball, Visible, VisibleRegions, VisibleSet};
use crate::photon::{MapKind, PhotonMaps};
use crate::render::shade::{ShadeScratch, Shader};
use crate::render::{
    MapTracing, NoProgress, PixelSamples, Progress, RenderOptions, RenderStats, render_image,
};
use crate::scene::{Component, PhotonTracing};
use crate::world::World;
use glam::Vec3;
use std::sync::Mutex;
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

/// [`photon_pass`] that also finds what the camera sees when uniform emission does not need
/// it (`measure`), so each map reports the share of its photons the eye pass can read
/// ([`crate::photon::PhotonMap::visible_share`]); adaptive tracing always finds it.
pub fn photon_pass_measured<O: Observer>(
    world: &World,
    obs: &O,
    progress: &dyn Progress,
    stats: &mut RenderStats,
    measure: bool,
) -> PhotonMaps {
    photon_pass_full::<O, true>(world, obs, progress, stats, measure)
}

/// [`photon_pass`] with the media code compiled in (`MEDIA = true`) or out ([`media_free`]).
fn photon_pass_with<O: Observer, const MEDIA: bool>(
    world: &World,
    obs: &O,
    progress: &dyn Progress,
    stats: &mut RenderStats,
) -> PhotonMaps {
    photon_pass_full::<O, MEDIA>(world, obs, progress, stats, false)
}

/// [`photon_pass_with`], finding what the camera sees first when adaptive tracing needs it or
/// `measure` asks.
fn photon_pass_full<O: Observer, const MEDIA: bool>(
    world: &World,
    obs: &O,
    progress: &dyn Progress,
    stats: &mut RenderStats,
    measure: bool,
) -> PhotonMaps {
    let settings = &world.scene.settings;
    let visible = (measure || settings.photon_tracing == PhotonTracing::Adaptive).then(|| {
        let t0 = Instant::now();
        let v = visible_regions(world);
        stats.visible_s += t0.elapsed().as_secs_f64();
        v
    });
    let total = settings.global_photons as u64
        + if world.has_specular() {
            settings.caustic_photons as u64
        } else {
            0
        };
    progress.begin("photons", total);
    let global_done = AtomicU64::new(0);
    let maps = build_photon_maps_with::<O, MEDIA>(
        world,
        settings,
        0,
        visible.as_ref(),
        obs,
        &|kind, n| {
            let base = if kind == MapKind::Caustic {
                global_done.load(Ordering::Relaxed)
            } else {
                0
            };
            if kind == MapKind::Global {
                global_done.store(n as u64, Ordering::Relaxed);
            }
            progress.set(base + n as u64);
        },
    );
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
        stats.tracing.push(MapTracing {
            kind: map.kind,
            chain: map.chain.clone(),
            visible_share: map.visible_share,
        });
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

/// Records where the eye pass reads the maps: every gather's point and largest radius, and
/// the box around every stretch of media it marches.
struct SightRecorder<'a> {
    /// The camera's position and the angle one pixel spans (at most): each ball grows by two
    /// pixels' footprint at its distance, so the render's own samples, which fall between
    /// this pass's one per pixel, stay inside.
    eye: Vec3,
    pixel_angle: f32,
    /// With the visibility test on, the geometry whose surfaces near each point could hide
    /// photons from it: a photon hidden from every point that reaches it is read by none.
    walls: Option<&'a crate::geometry::Geometry>,
    global: Mutex<Vec<Ball>>,
    caustic: Mutex<Vec<Ball>>,
    media: Mutex<Option<(Vec3, Vec3)>>,
}

impl Observer for SightRecorder<'_> {
    fn gather_query(&self, map: MapKind, q: &crate::estimate::GatherQuery, _hint: f32) {
        let footprint = 2.0 * (q.p - self.eye).length() * self.pixel_angle;
        let radius = q.max_d2.sqrt() + footprint;
        // Looked for twice as far as the ball reaches, so the balls of its cell can share its
        // sight lines ([`VisibleSet::with_walls`]).
        let walls = self.walls.map(|g| {
            let reach = 2.0 * radius;
            (q.n, Blockers::near(Sight::at(g, q.p, q.n), q, reach), reach)
        });
        let ball = Ball {
            centre: q.p,
            radius,
            walls,
        };
        let list = match map {
            MapKind::Caustic | MapKind::VolumeCaustic => &self.caustic,
            MapKind::Global | MapKind::Volume => &self.global,
        };
        list.lock().expect("no panics while held").push(ball);
    }

    fn eye_medium(
        &self,
        _m: u32,
        origin: Vec3,
        dir: Vec3,
        t_end: f32,
        _n: u32,
        _tr: crate::math::Rgb,
    ) {
        let end = origin + dir * t_end;
        if !(origin.is_finite() && end.is_finite()) {
            return;
        }
        let mut b = self.media.lock().expect("no panics while held");
        let (lo, hi) = b.unwrap_or((origin, origin));
        *b = Some((lo.min(origin).min(end), hi.max(origin).max(end)));
    }
}

/// Pixels of the eye pass that finds what the camera sees: the film's, at most this many
/// (a larger film is sampled on a coarser grid; every gather ball is already many pixels wide
/// where photons are as dense as the default radius assumes).
const SIGHT_PIXELS: u64 = 1 << 19;

// ANCHOR: visible_regions
/// What the camera sees, as the photon pass needs it: the render's own eye pass, one sample per
/// pixel over empty photon maps, recording where every estimate would gather and how far its
/// search may reach (the map's largest radius), and the media the eye rays march through
/// (grown by the volume and caustic radii). Only the eye pass decides where maps are read —
/// mirrors, glass, glossy lobes included — so no second copy of that logic can disagree.
pub fn visible_regions(world: &World) -> VisibleRegions {
    let s = &world.scene.settings;
    let film = &world.scene.film;
    let pixels = film.width as u64 * film.height as u64;
    let shrink = ((pixels as f64 / SIGHT_PIXELS as f64).sqrt()).max(1.0);
    let opts = RenderOptions {
        width: ((film.width as f64 / shrink) as u32).max(1),
        height: ((film.height as f64 / shrink) as u32).max(1),
        spp: 1,
        component: Component::All,
    };
    // The maps the photon pass will build, empty: the eye pass reads each where it would.
    let empty = |built: bool, kind| built.then(|| crate::photon::PhotonMap::empty(kind));
    let global = s.global_photons > 0;
    let caustic = s.caustic_photons > 0 && world.has_specular();
    let maps = PhotonMaps {
        global: empty(global, MapKind::Global),
        caustic: empty(caustic, MapKind::Caustic),
        volume: empty(global && world.has_media, MapKind::Volume),
        volume_caustic: empty(caustic && world.has_media, MapKind::VolumeCaustic),
        visible: None,
    };
    let rec = SightRecorder {
        eye: world.scene.camera.to_world.w_axis.truncate(),
        pixel_angle: world.scene.camera.fov_deg.to_radians() / opts.width.min(opts.height) as f32,
        walls: s.visibility_test.then_some(&world.geometry),
        global: Mutex::default(),
        caustic: Mutex::default(),
        media: Mutex::default(),
    };
    let mut stats = RenderStats::default();
    let seed = s.seed ^ 0x5197_0000;
    eye_pass_with::<SightRecorder<'_>, true>(
        world,
        &maps,
        &opts,
        (seed, 0),
        &rec,
        &NoProgress,
        &mut stats,
    );
    let media = rec.media.into_inner().expect("no panics while held");
    let grown = |r: f32| media.map(|(lo, hi)| (lo - Vec3::splat(r), hi + Vec3::splat(r)));
    let ball_set =
        |m: Mutex<Vec<Ball>>| VisibleSet::with_walls(m.into_inner().expect("no panics while held"));
    VisibleRegions {
        global: Visible {
            surface: ball_set(rec.global),
            volume: grown(world.volume_radius()),
            reads_direct: false,
            chain_size: None,
        },
        caustic: Visible {
            surface: ball_set(rec.caustic),
            volume: grown(world.caustic_radius().max(world.volume_radius())),
            reads_direct: false,
            chain_size: None,
        },
    }
}
// ANCHOR_END: visible_regions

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
