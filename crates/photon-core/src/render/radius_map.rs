//! The radius map: per pixel, the gather radius the global map's indirect estimate used there, for the
//! debugger's radius heat map (where the adaptive radius widened and where it narrowed).
//!
//! Like the pixel inspector it traces nothing of its own: it renders the image's samples
//! through the same eye pass ([`Shader::li`]) with an observer that keeps the radius of each
//! camera path's first global-map estimate, so each pixel's value is the mean of the radii
//! its own estimates used, and the inspector replaying the same samples reports the same.

use super::camera::CameraRays;
use super::inspect::EyeSamples;
use super::shade::{ShadeScratch, Shader};
use super::{PixelSamples, TILE, tile_corners, tile_samples};
use crate::estimate::GatherQuery;
use crate::integrator::photon_mapper::irradiance_cache;
use crate::math::Rgb;
use crate::observe::Observer;
use crate::photon::{MapKind, PathKind, PhotonMaps};
use crate::scene::Component;
use crate::world::World;
use glam::Vec3;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};

/// Per pixel, the mean gather radius of its samples' first global-map estimates.
#[derive(Clone, Debug, PartialEq)]
pub struct RadiusMap {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row by row; NaN where no sample made a global-map estimate (light sources, the sky,
    /// pixels that see only mirrors into nothing).
    pub radius: Vec<f32>,
}

impl RadiusMap {
    /// The radius at pixel `(x, y)` (NaN where none was used).
    pub fn at(&self, x: u32, y: u32) -> f32 {
        self.radius[(y * self.width + x) as usize]
    }

    /// The smallest and largest radius in the map (`None` if no pixel has one).
    pub fn range(&self) -> Option<(f32, f32)> {
        self.radius
            .iter()
            .filter(|r| r.is_finite())
            .fold(None, |acc, &r| match acc {
                None => Some((r, r)),
                Some((lo, hi)) => Some((lo.min(r), hi.max(r))),
            })
    }
}

/// Keeps the squared radius of the first global-map estimate since [`FirstRadius::begin`].
/// One per tile, used by that tile's thread only; an atomic only because the eye pass takes
/// its observer by `&` and observers are `Sync`.
struct FirstRadius {
    /// The radius's bits, or [`NONE`].
    r2: AtomicU32,
    /// Whether the query being answered is the indirect estimate's (not the caustic photons a
    /// global map holds when the scene has no caustic map).
    indirect: AtomicBool,
}

/// No estimate yet (a NaN's bits, which no radius has).
const NONE: u32 = u32::MAX;

impl FirstRadius {
    fn begin(&self) {
        self.r2.store(NONE, Ordering::Relaxed);
    }

    fn get(&self) -> Option<f32> {
        let bits = self.r2.load(Ordering::Relaxed);
        (bits != NONE).then(|| f32::from_bits(bits))
    }
}

impl Observer for FirstRadius {
    fn gather_query(&self, map: MapKind, q: &GatherQuery, _: f32) {
        let indirect = map == MapKind::Global && q.kind == Some(PathKind::Indirect);
        self.indirect.store(indirect, Ordering::Relaxed);
    }
    fn estimate(&self, _: MapKind, _: Vec3, r2: f32, _: usize, _: Rgb) {
        if self.indirect.swap(false, Ordering::Relaxed) && self.get().is_none() {
            self.r2.store(r2.to_bits(), Ordering::Relaxed);
        }
    }
}

/// The radius map of a `width × height` render of `world` over `maps`, its samples taken as
/// `samples` says.
pub fn radius_map(
    world: &World,
    maps: &PhotonMaps,
    (width, height): (u32, u32),
    samples: &EyeSamples,
) -> RadiusMap {
    let s = &world.scene.settings;
    let cache = irradiance_cache(world, maps);
    let camera = CameraRays::new(&world.scene.camera, width, height);
    let spp = samples.spp.max(1);
    let mut sum = vec![0.0f64; (width * height) as usize];
    let mut count = vec![0u32; (width * height) as usize];
    for pass in 0..samples.passes.max(1) {
        let pixels = PixelSamples {
            seed: samples.seed,
            kind: s.sampler,
            first: pass * spp,
        };
        let sampler = pixels.pass();
        let tiles: Vec<Vec<(u32, f32)>> = tile_corners(width, height)
            .par_iter()
            .map(|&(x0, y0)| {
                let (x1, y1) = ((x0 + TILE).min(width), (y0 + TILE).min(height));
                let obs = FirstRadius {
                    r2: AtomicU32::new(NONE),
                    indirect: AtomicBool::new(false),
                };
                let shader: Shader<FirstRadius> = Shader {
                    world,
                    maps,
                    settings: s,
                    obs: &obs,
                    irradiance: cache.as_ref(),
                };
                let mut scratch = ShadeScratch::new(s.lookup_size);
                let mut found = Vec::new();
                tile_samples(
                    &camera,
                    &pixels,
                    &sampler,
                    width,
                    (x0, y0, x1, y1),
                    spp,
                    &mut scratch,
                    |_, ray, smp, scratch| {
                        obs.begin();
                        let l = shader.li(ray, 0, Component::All, true, smp, scratch);
                        (l, obs.get())
                    },
                    |px, py, _, _, _, _, r2| {
                        if let Some(r2) = r2 {
                            found.push((py * width + px, r2.sqrt()));
                        }
                    },
                );
                found
            })
            .collect();
        for (i, r) in tiles.into_iter().flatten() {
            sum[i as usize] += r as f64;
            count[i as usize] += 1;
        }
    }
    RadiusMap {
        width,
        height,
        radius: sum
            .iter()
            .zip(&count)
            .map(|(&s, &n)| {
                if n > 0 {
                    (s / n as f64) as f32
                } else {
                    f32::NAN
                }
            })
            .collect(),
    }
}
