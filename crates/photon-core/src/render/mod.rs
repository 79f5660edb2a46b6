//! What every integrator's image shares: the camera rays, the image loop over tiles (pixel
//! samplers, the film's pixel filter, the NaN guard), progress, options and figures; and the
//! photon mapper's eye side — shading ([`shade`]), the pixel inspector ([`inspect`]), the
//! memory budget and the corner mask.

pub mod budget;
mod camera;
pub(crate) mod film;
mod final_gather;
pub mod inspect;
mod march;
pub mod mask;
pub mod radius_map;
pub mod shade;

pub use camera::CameraRays;

use crate::image::Image;
use crate::math::{Rgb, Rng};
use crate::photon::MapKind;
use crate::sampler::{PassSampler, Sampler, SamplerKind, dims};
use crate::scene::Component;
use crate::world::World;
use film::{TileFilm, resolve};
use rayon::prelude::*;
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
    /// True once the work is no longer wanted (the app's user changed a setting): the eye
    /// pass then skips the tiles it has not begun, and its image is not meant to be shown.
    fn cancelled(&self) -> bool {
        false
    }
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
    /// Seconds finding what the camera sees (adaptive photon tracing's first step).
    pub visible_s: f64,
    /// How each map's paths were chosen, and the share of its photons the camera reads.
    pub tracing: Vec<MapTracing>,
}

/// How one map's photon paths were chosen, for reports.
#[derive(Clone, Debug, PartialEq)]
pub struct MapTracing {
    /// The map.
    pub kind: MapKind,
    /// Adaptive tracing's chain tallies (`None`: uniform emission).
    pub chain: Option<crate::photon::chain::ChainStats>,
    /// The share of its photons where the camera's estimates read them, if measured.
    pub visible_share: Option<f64>,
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
    let tiles = tile_corners(w, h);
    let nan = AtomicU64::new(0);
    let done = AtomicU64::new(0);
    progress.begin("render", tiles.len() as u64);
    let spp = opts.spp.max(1);
    let films: Vec<TileFilm> = tiles
        .par_iter()
        .map(|&(x0, y0)| {
            let (x1, y1) = ((x0 + TILE).min(w), (y0 + TILE).min(h));
            let mut film = TileFilm::new(x0, y0, x1, y1, filter);
            if progress.cancelled() {
                return film;
            }
            let mut scratch = scratch();
            let bad = tile_samples(
                &camera,
                pixels,
                &pass,
                w,
                (x0, y0, x1, y1),
                spp,
                &mut scratch,
                |_, ray, sampler, scratch| (li(ray, sampler, scratch), ()),
                |px, py, _, x, y, l, ()| film.splat(px, py, x, y, l),
            );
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

/// The tiles of a `width × height` image, as `(x0, y0)` corners in the order their films are
/// merged (row by row).
pub(crate) fn tile_corners(width: u32, height: u32) -> Vec<(u32, u32)> {
    (0..height.div_ceil(TILE))
        .flat_map(|ty| (0..width.div_ceil(TILE)).map(move |tx| (tx * TILE, ty * TILE)))
        .collect()
}

/// The samples of one tile, `spp` per pixel: the pixel's sampler ([`PixelSamples::pixel`]),
/// the sample's position in the pixel, `li(pixel, ray, sampler, scratch)` the radiance along
/// its camera ray and what the caller keeps of the sample (`T`: the inspector's recorded path,
/// the heat map's radius), and `each(px, py, s, x, y, l, t)` with that radiance after the NaN
/// guard (a NaN, infinite or negative sample becomes black). Returns how many the guard dropped. The image
/// loop and the pixel inspector both render through it, so the inspector replays a tile
/// exactly as the render did.
///
/// The pixels are shaded in Z order ([`z_order`]), so that pixels shaded one after another
/// lie close in both directions and their gathers reuse each other's photon lists
/// ([`crate::estimate::reuse`]); `each` is still called in scan order, pixel by pixel, so the
/// film adds the samples in the order it always did. Neither the order nor the lists change
/// a sample's value: every pixel has its own random stream, and a reused gather is the plain
/// one, bit for bit.
#[allow(clippy::too_many_arguments)]
pub(crate) fn tile_samples<S, T>(
    camera: &CameraRays,
    pixels: &PixelSamples,
    pass: &PassSampler,
    width: u32,
    (x0, y0, x1, y1): (u32, u32, u32, u32),
    spp: u32,
    scratch: &mut S,
    mut li: impl FnMut((u32, u32, u32), &crate::geometry::Ray, &mut Sampler, &mut S) -> (Rgb, T),
    mut each: impl FnMut(u32, u32, u32, f32, f32, Rgb, T),
) -> u64 {
    let mut bad = 0;
    let tw = x1 - x0;
    let mut done: Vec<Option<(f32, f32, Rgb, T)>> =
        (0..(x1 - x0) * (y1 - y0) * spp).map(|_| None).collect();
    for (px, py) in z_order(x0, y0, x1, y1) {
        let mut sampler = pixels.pixel(pass, py as u64 * width as u64 + px as u64);
        let at = (((py - y0) * tw + (px - x0)) * spp) as usize;
        for s in 0..spp {
            sampler.start_sample((pixels.first + s) as u64);
            let (x, y) = sample_position(px, py, s, spp, &mut sampler);
            let (l, t) = li((px, py, s), &camera.ray(x, y), &mut sampler, scratch);
            // Guard: a NaN or infinity never reaches the image; it is counted instead.
            let l = if l.is_finite() && l.min_element() >= 0.0 {
                l
            } else {
                bad += 1;
                Rgb::ZERO
            };
            done[at + s as usize] = Some((x, y, l, t));
        }
    }
    for (i, d) in done.into_iter().enumerate() {
        let (pixel, s) = (i as u32 / spp, i as u32 % spp);
        if let Some((x, y, l, t)) = d {
            each(x0 + pixel % tw, y0 + pixel / tw, s, x, y, l, t);
        }
    }
    bad
}

/// The pixels of the tile `[x0, x1) × [y0, y1)` in Z (Morton) order: each 2 × 2 block, then
/// each 4 × 4 block of those, and so on. A tile at the image's edge skips what lies outside.
pub(crate) fn z_order(x0: u32, y0: u32, x1: u32, y1: u32) -> impl Iterator<Item = (u32, u32)> {
    let side = (x1 - x0).max(y1 - y0).next_power_of_two();
    // The bits of i alternate between x (even) and y (odd).
    let half = |i: u32| (0..16).fold(0, |v, b| v | ((i >> (2 * b)) & 1) << b);
    (0..side * side)
        .map(move |i| (x0 + half(i), y0 + half(i >> 1)))
        .filter(move |&(x, y)| x < x1 && y < y1)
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

#[cfg(test)]
mod tests {
    use super::z_order;

    #[test]
    fn z_order_visits_every_pixel_of_a_tile_once() {
        for (x0, y0, x1, y1) in [(0, 0, 16, 16), (32, 16, 41, 19), (5, 7, 6, 8)] {
            let mut seen: Vec<(u32, u32)> = z_order(x0, y0, x1, y1).collect();
            assert_eq!(seen.len() as u32, (x1 - x0) * (y1 - y0));
            seen.sort_unstable();
            seen.dedup();
            assert_eq!(seen.len() as u32, (x1 - x0) * (y1 - y0));
            assert!(
                seen.iter()
                    .all(|&(x, y)| (x0..x1).contains(&x) && (y0..y1).contains(&y))
            );
        }
        // The first four are one 2 × 2 block.
        let first: Vec<_> = z_order(0, 0, 16, 16).take(4).collect();
        assert_eq!(first, [(0, 0), (1, 0), (0, 1), (1, 1)]);
    }
}
