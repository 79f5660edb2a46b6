//! Stochastic progressive photon mapping (Hachisuka & Jensen 2009), pixel-centric as in pbrt.
//!
//! Ordinary photon mapping is biased for good: its gather radius never shrinks to zero. SPPM
//! alternates an eye pass and a photon pass many times. Every pass, each pixel's eye ray finds a
//! visible point (through mirrors and glass) where direct light is sampled as usual; then a fresh
//! photon map is traced and every photon within the pixel's radius of that point adds its
//! power. Between passes each pixel keeps only four numbers — its photon count N, radius R,
//! accumulated flux τ and direct light — and shrinks its radius by
//! `N' = N + α M`, `R'² = R² N' / (N + M)`, `τ' = (τ + Φ) R'² / R²`
//! (M photons found this pass, Φ their weighted power). The image `direct / passes +
//! τ / (passes · π R²)` converges to the right answer as passes grow (MSE ∝ passes^−2/3 at
//! α = 2/3), with memory that does not grow: each pass's photon map is dropped before the next.

use super::{EachPass, Integrator, Job, Rendered};
use crate::bsdf::Mode;
use crate::estimate::GatherQuery;
use crate::estimate::sight::Blockers;
use crate::geometry::Ray;
use crate::image::Image;
use crate::math::{Frame, Rgb, Rng, luminance};
use crate::observe::Observer;
use crate::photon::chain::ChainStats;
use crate::photon::{MapKind, PathKind, PhotonMap, PhotonMaps};
use crate::render::shade::Shader;
use crate::render::{CameraRays, Progress, RenderOptions, RenderStats};
use crate::sampler::{PassSampler, Sampler, dims};
use crate::scene::Component;
use crate::world::World;
use glam::Vec3;
use rayon::prelude::*;
use std::f32::consts::PI;
use std::time::Instant;

/// The random-stream domain of SPPM's eye rays (pass `p` uses `SPPM_EYE_DOMAIN + p`).
const SPPM_EYE_DOMAIN: u64 = 0x5_9900;

/// Stochastic progressive photon mapping with the scene's settings: `sppm_passes` passes of
/// `global_photons` photons each, radii shrinking by `sppm_alpha`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sppm;

impl Integrator for Sppm {
    const NAME: &'static str = "sppm";

    fn unsupported(&self, world: &World, opts: &RenderOptions) -> Option<String> {
        let passes = world.scene.settings.sppm_passes;
        if world.has_media {
            // Its visible points and photon gathers would need ray marching through media.
            return Some(format!(
                "progressive photon mapping (sppm_passes {passes}) does not follow light through participating media yet; this scene has a medium: use sppm_passes 0"
            ));
        }
        (opts.component != Component::All).then(|| {
            format!(
                "progressive photon mapping (sppm_passes {passes}) renders the whole image only: use component all, or sppm_passes 0 to render one component"
            )
        })
    }

    fn render_passes<O: Observer>(&self, job: &Job<'_, O>, each_pass: EachPass<'_>) -> Rendered {
        let mut stats = RenderStats::default();
        let (image, sppm) = render_sppm(
            job.world,
            job.opts,
            job.obs,
            job.progress,
            &mut stats,
            each_pass,
        );
        Rendered {
            image,
            stats,
            sppm: Some(sppm),
        }
    }
}

/// What a pixel keeps between passes.
#[derive(Clone, Copy, Debug)]
pub struct PixelStats {
    /// Current squared gather radius.
    pub r2: f32,
    /// Photon count N (fractional: α of each pass's photons is kept).
    pub n: f32,
    /// Accumulated weighted flux τ (already times the throughput to the eye).
    pub tau: Rgb,
    /// Sum over passes of the light seen directly or through specular surfaces plus direct
    /// light at the visible point.
    pub direct: Rgb,
    /// What the adaptive radius schedule has learnt of the pixel (see [`Learnt`]).
    pub learnt: Learnt,
}

/// What the adaptive radius schedule (Kaplanyan and Dachsbacher 2013) learns of a pixel over
/// the passes: sums of each pass's estimate of the Laplacian ΔL of its photon density and of
/// its photons' second moment, from which the radius that balances bias against noise follows.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Learnt {
    /// Passes that found photons.
    pub passes: u32,
    /// Σ over passes of ΔL, `48/(π r⁴) Σ y (u − ½)` with `u = d²/r²` (as in
    /// [`crate::estimate::adaptive`]), y each photon's luminance of `f Φ`.
    pub laplacian: f32,
    /// Σ over passes of ΔL².
    pub laplacian2: f32,
    /// Σ over passes of `Σ y² / (π r²)`: the photons' second moment per unit area, whose
    /// passes-th part is the variance a pass's estimate has per unit of disc area.
    pub moment2: f32,
}

impl Learnt {
    /// The least SPPM's α may become where bias dominates: the radius then shrinks with
    /// `(N + 0.1 M) / (N + M)` per pass at most, so a noisy bias estimate cannot collapse it.
    pub const ALPHA_MIN: f32 = 0.1;

    /// The Laplacian the passes are sure of: their mean less three standard deviations of it
    /// (zero if that leaves nothing), as [`crate::estimate::adaptive`] counts bias.
    pub fn sure_laplacian(&self) -> f32 {
        if self.passes < 2 {
            return 0.0;
        }
        let p = self.passes as f32;
        let mean = self.laplacian / p;
        let var = (self.laplacian2 / p - mean * mean).max(0.0) / (p - 1.0);
        (mean.abs() - 3.0 * var.sqrt()).max(0.0)
    }

    /// The squared radius with the least error after `passes` passes: minimising
    /// `(ΔL r²/8)² + m₂ / (passes π r²)` gives `r⁶ = 32 m₂ / (passes π ΔL²)`; infinite where no
    /// bias is sure (noise alone asks for the widest radius).
    pub fn best_r2(&self, passes: u32) -> f32 {
        let lap = self.sure_laplacian();
        if lap <= 0.0 || self.passes == 0 {
            return f32::INFINITY;
        }
        let m2 = self.moment2 / self.passes as f32;
        (32.0 * m2 / (passes as f32 * PI * lap * lap)).cbrt()
    }

    /// This pass's α for a pixel of count `n` that found `m` photons within `r2`: the setting's
    /// `alpha`, or less (down to [`Learnt::ALPHA_MIN`]) where the best radius is smaller than
    /// the one `alpha` would leave. Never more: the schedule may shrink the radius faster, never
    /// slower, so the estimate still converges.
    pub fn alpha(&self, alpha: f32, n: f32, m: f32, r2: f32, passes: u32) -> f32 {
        let target = self.best_r2(passes);
        if !target.is_finite() || m <= 0.0 {
            return alpha;
        }
        // r'² = r² (N + α M) / (N + M) = target.
        let a = (target / r2 * (n + m) - n) / m;
        a.clamp(Self::ALPHA_MIN, alpha)
    }
}

impl PixelStats {
    /// The pixel's estimate after `passes` passes: `direct / passes + τ / (passes · π R²)`.
    pub fn value(&self, passes: f32) -> Rgb {
        self.direct / passes + self.tau / (passes * PI * self.r2)
    }

    /// The part of [`PixelStats::value`] the eye paths saw themselves: light sources seen
    /// directly and through mirrors and glass, and direct light at the visible points.
    pub fn eye_part(&self, passes: f32) -> Rgb {
        self.direct / passes
    }

    /// The part of [`PixelStats::value`] the photons brought (caustic and indirect light).
    pub fn photon_part(&self, passes: f32) -> Rgb {
        self.tau / (passes * PI * self.r2)
    }
}

/// This pass's visible point of a pixel.
#[derive(Clone, Copy, Debug)]
pub(super) struct VisiblePoint {
    pub(super) p: Vec3,
    /// Shading normal on the viewer's side.
    pub(super) n: Vec3,
    /// Toward the eye, world space.
    pub(super) wo: Vec3,
    shape: u32,
    /// Surface coordinates, for the BSDF's textures.
    uv: glam::Vec2,
    /// Throughput from the eye to here.
    beta: Rgb,
}

/// Figures of an SPPM render.
#[derive(Clone, Debug, Default)]
pub struct SppmStats {
    /// Passes run.
    pub passes: u32,
    /// Mean radius over pixels with a visible point after each pass.
    pub mean_radius: Vec<f32>,
    /// Photon paths emitted over all passes.
    pub photons_emitted: u64,
    /// Bytes of per-pixel state (constant over passes).
    pub pixel_state_bytes: usize,
    /// The largest photon map of a pass, in bytes (one at a time is alive).
    pub max_pass_map_bytes: usize,
    /// Every pixel's state after the last pass, row by row (what the pixel inspector reads).
    pub pixels: Vec<PixelStats>,
    /// Per pass, adaptive tracing's chain tallies (empty with uniform emission).
    pub chain: Vec<ChainStats>,
    /// Per pass, the share of the pass's photons (direct ones left out) within some pixel's
    /// radius of its visible point.
    pub visible_share: Vec<f64>,
}

/// Renders `passes` SPPM passes of `world.scene.settings.global_photons` stored photons each,
/// α = `settings.sppm_alpha`, initial radius the global gather radius. `each_pass(pass, image)`
/// sees the estimate after every pass (the convergence curve is measured with it, the app shows
/// it) and returns false to stop early.
pub fn render_sppm<O: Observer>(
    world: &World,
    opts: &RenderOptions,
    obs: &O,
    progress: &dyn Progress,
    stats: &mut RenderStats,
    mut each_pass: impl FnMut(u32, &Image) -> bool,
) -> (Image, SppmStats) {
    let s = &world.scene.settings;
    let passes = s.sppm_passes.max(1);
    let (w, h) = (opts.width, opts.height);
    let r0 = world.global_radius();
    let mut pixels = vec![
        PixelStats {
            r2: r0 * r0,
            n: 0.0,
            tau: Rgb::ZERO,
            direct: Rgb::ZERO,
            learnt: Learnt::default(),
        };
        (w * h) as usize
    ];
    let mut visible: Vec<Option<VisiblePoint>> = vec![None; (w * h) as usize];
    let mut out = SppmStats {
        pixel_state_bytes: pixels.len()
            * (std::mem::size_of::<PixelStats>() + std::mem::size_of::<Option<VisiblePoint>>()),
        ..Default::default()
    };
    let no_maps = PhotonMaps::default();
    let eye = EyePass {
        world,
        camera: CameraRays::new(&world.scene.camera, w, h),
        shader: Shader {
            world,
            maps: &no_maps,
            settings: s,
            obs,
            irradiance: None,
        },
        // Pass `p`'s eye ray in a pixel is sample `p` of the pixel's sequence.
        sampler: PassSampler::new(s.sampler, s.seed, SPPM_EYE_DOMAIN),
        width: w,
    };
    let mut image = Image::new(w, h);
    progress.begin("sppm passes", passes as u64);
    for pass in 0..passes {
        let t0 = Instant::now();
        stats.nan_count += eye.visible_points(pass, &mut pixels, &mut visible);
        stats.render_s += t0.elapsed().as_secs_f64();
        // A fresh global map (its direct photons are skipped: shadow rays at the visible points
        // already counted that light); it is dropped before the next pass traces its own.
        // Adaptive tracing keeps to the paths whose photons this pass's visible points gather;
        // uniform emission reports the share of its photons they gather.
        // The chains start at the mutation size the last pass's ended with: the view barely moves.
        let size = out.chain.last().and_then(|c| c.end_size);
        let (sight, walls) = super::sppm_photons::pass_sight(world, &pixels, &visible, size);
        let maps = super::sppm_photons::pass_photons(world, pass, out.photons_emitted, &sight, obs);
        let t1 = Instant::now();
        if let Some(map) = &maps.global {
            stats.emit_s += map.trace_s;
            stats.build_s += map.build_s;
            out.photons_emitted += map.emitted;
            if let Some(c) = &map.chain {
                out.chain.push(c.clone());
            }
            if let Some(v) = map.visible_share {
                out.visible_share.push(v);
            }
            out.max_pass_map_bytes = out.max_pass_map_bytes.max(map.bytes());
            pixels
                .par_iter_mut()
                .zip(visible.par_iter().zip(walls.par_iter()))
                .for_each(|(px, (vp, w))| {
                    gather_and_shrink(world, map, px, (vp, w.as_ref()), pass + 1)
                });
        }
        stats.render_s += t1.elapsed().as_secs_f64();
        let done = (pass + 1) as f32;
        for (p, px) in image.data.iter_mut().zip(&pixels) {
            *p = px.value(done);
        }
        out.mean_radius.push(mean_radius(&pixels, &visible));
        out.passes = pass + 1;
        progress.set(pass as u64 + 1);
        if !each_pass(pass + 1, &image) {
            break;
        }
    }
    progress.end();
    stats.built = vec![MapKind::Global];
    stats.global_emitted = out.photons_emitted;
    out.pixels = pixels;
    (image, out)
}

/// What every pass's eye rays share.
struct EyePass<'a, O: Observer> {
    world: &'a World,
    camera: CameraRays,
    shader: Shader<'a, O>,
    sampler: PassSampler,
    width: u32,
}

impl<O: Observer> EyePass<'_, O> {
    /// Pass `pass`'s eye pass: one jittered ray per pixel, its own random stream per (pass,
    /// pixel), adding the light it sees to the pixel's direct sum and keeping its visible point.
    /// Returns how many samples the NaN guard dropped.
    fn visible_points(
        &self,
        pass: u32,
        pixels: &mut [PixelStats],
        visible: &mut [Option<VisiblePoint>],
    ) -> u64 {
        let s = &self.world.scene.settings;
        let w = self.width;
        pixels
            .par_iter_mut()
            .zip(visible.par_iter_mut())
            .enumerate()
            .map(|(i, (px, vp))| {
                let rng = Rng::stream(s.seed, SPPM_EYE_DOMAIN + pass as u64, i as u64);
                let mut sampler = self.sampler.pixel(i as u64, rng);
                sampler.start_sample(pass as u64);
                let (x, y) = ((i as u32 % w) as f32, (i as u32 / w) as f32);
                let u = sampler.get_2d(dims::PIXEL);
                let ray = self.camera.ray(x + u.x, y + u.y);
                let (l, point) = trace_eye(self.world, &self.shader, ray, &mut sampler);
                *vp = point;
                // The NaN guard of every integrator: a non-finite sample is dropped and counted.
                if l.is_finite() {
                    px.direct += l;
                    0
                } else {
                    1
                }
            })
            .sum()
    }
}

/// One pixel's photon gather at its visible point `vp` in this pass's `map` (the `passes`-th),
/// and the update of its count, radius and flux; with the adaptive radius, α is the pixel's
/// own ([`Learnt::alpha`]). `walls`: the surfaces that could hide a photon from the point
/// (the visibility test's, found by [`super::sppm_photons::pass_sight`]).
fn gather_and_shrink(
    world: &World,
    map: &PhotonMap,
    px: &mut PixelStats,
    (vp, walls): (&Option<VisiblePoint>, Option<&Blockers>),
    passes: u32,
) {
    let s = &world.scene.settings;
    let scale = map.power_scale;
    let Some(v) = vp else {
        return;
    };
    let bsdf = world.bsdf(v.shape).at(v.uv, &world.scene.textures);
    let frame = Frame::from_normal(v.n);
    let wo = frame.to_local(v.wo);
    // The visibility test, as the photon mapper's (no light through a thin wall from the room
    // beside), against the surfaces the pass found near the point.
    let q = GatherQuery::with_settings(s, v.p, v.n, v.wo, None, px.r2.sqrt());
    let walls = walls.filter(|b| !b.is_empty());
    let mut phi = Rgb::ZERO;
    let mut m = 0u32;
    // Σ y, Σ y u, Σ y² for the adaptive schedule (y: luminance of f Φ, u = d²/r²).
    let (mut y1, mut yu, mut y2) = (0.0f64, 0.0f64, 0.0f64);
    for part in &map.parts {
        if part.kind == PathKind::Direct {
            continue;
        }
        part.tree.locate_in_radius(v.p, px.r2, |j, d2| {
            let ph = part.tree.photon(j as usize);
            // Light from behind the surface, stored on another surface (corner fix), or
            // behind a wall (visibility test) is not this point's light.
            if !ph.arrives_from_front(v.n)
                || s.normal_cos().is_some_and(|c| !ph.normal_agrees(v.n, c))
                || walls
                    .as_ref()
                    .is_some_and(|b| !b.sees(&world.geometry, &q, &ph))
            {
                return;
            }
            let f = bsdf.eval(wo, frame.to_local(ph.incoming()));
            let c = f * ph.power();
            phi += c;
            m += 1;
            let y = luminance(c * scale) as f64;
            y1 += y;
            yu += y * (d2 / px.r2) as f64;
            y2 += y * y;
        });
    }
    // ANCHOR: sppm_alpha
    let alpha = if s.adaptive_radius && m > 0 {
        let area = PI as f64 * px.r2 as f64;
        let lap = (48.0 / (area * px.r2 as f64) * (yu - 0.5 * y1)) as f32;
        let l = &mut px.learnt;
        if lap.is_finite() {
            l.passes += 1;
            l.laplacian += lap;
            l.laplacian2 += lap * lap;
            l.moment2 += (y2 / area) as f32;
        }
        l.alpha(s.sppm_alpha, px.n, m as f32, px.r2, passes)
    } else {
        s.sppm_alpha
    };
    // ANCHOR_END: sppm_alpha
    // ANCHOR: sppm_update
    if m > 0 {
        let m = m as f32;
        let n_new = px.n + alpha * m;
        let shrink = n_new / (px.n + m);
        let add = v.beta * phi * scale;
        if add.is_finite() {
            px.tau = (px.tau + add) * shrink;
        } else {
            px.tau *= shrink;
        }
        px.r2 *= shrink;
        px.n = n_new;
    }
    // ANCHOR_END: sppm_update
}

/// The mean radius over the pixels with a visible point.
fn mean_radius(pixels: &[PixelStats], visible: &[Option<VisiblePoint>]) -> f32 {
    let (sum, cnt) = pixels
        .iter()
        .zip(visible)
        .filter(|(_, v)| v.is_some())
        .fold((0.0f64, 0usize), |(a, c), (px, _)| {
            (a + px.r2.sqrt() as f64, c + 1)
        });
    (sum / cnt.max(1) as f64) as f32
}

/// One eye path of a pass: the light it sees directly and through mirrors and glass plus the
/// direct light at its first diffuse or glossy hit, and that hit as the visible point.
fn trace_eye<O: Observer>(
    world: &World,
    shader: &Shader<'_, O>,
    mut ray: Ray,
    sampler: &mut Sampler,
) -> (Rgb, Option<VisiblePoint>) {
    let s = &world.scene.settings;
    let mut beta = Rgb::ONE;
    let mut l = Rgb::ZERO;
    let lights = world.lights.sources.len() as u32;
    for depth in 0..s.depth_limit() {
        let Some(hit) = world.geometry.intersect(&ray) else {
            return (l + beta * world.lights.escaped(ray.dir), None);
        };
        let bsdf = world.bsdf_at(&hit);
        let front = ray.dir.dot(hit.ng) < 0.0;
        if let Some(le) = world.emitted(hit.shape, hit.uv)
            && front
        {
            l += beta * le;
        }
        let frame = Frame::from_normal(hit.ns);
        let wo = frame.to_local(-ray.dir);
        if bsdf.is_specular() {
            let u = sampler.get_2d(dims::eye_depth(depth, lights) + dims::specular(lights));
            let Some(smp) = bsdf.sample(wo, u, Mode::Radiance) else {
                return (l, None);
            };
            beta *= smp.weight;
            ray = hit.spawn(frame.to_world(smp.wi));
            continue;
        }
        if !front && !bsdf.has_back() {
            return (l, None);
        }
        let n = if front { hit.ns } else { -hit.ns };
        l += beta * shader.direct(&hit, &bsdf, n, &frame, wo, None, depth, sampler);
        return (
            l,
            Some(VisiblePoint {
                p: hit.p,
                n,
                wo: -ray.dir,
                shape: hit.shape,
                uv: hit.uv,
                beta,
            }),
        );
    }
    (l, None)
}

#[cfg(test)]
mod tests {
    use super::Learnt;

    /// Passes that agree on a Laplacian make it sure and ask for a radius that shrinks as
    /// passes^−1/3 in r²; passes that scatter around zero ask for nothing, and α is only ever
    /// lowered, never below its floor.
    #[test]
    fn the_schedule_shrinks_only_where_the_passes_agree_on_bias() {
        let mut sure = Learnt::default();
        let mut noise = Learnt::default();
        for p in 0..16 {
            let wobble = if p % 2 == 0 { 1.0 } else { -1.0 };
            for (l, lap) in [(&mut sure, 10.0 + wobble), (&mut noise, 10.0 * wobble)] {
                l.passes += 1;
                l.laplacian += lap;
                l.laplacian2 += lap * lap;
                l.moment2 += 2.0;
            }
        }
        assert_eq!(noise.sure_laplacian(), 0.0);
        assert!(noise.best_r2(16).is_infinite());
        assert_eq!(noise.alpha(2.0 / 3.0, 100.0, 50.0, 0.01, 16), 2.0 / 3.0);
        let lap = sure.sure_laplacian();
        assert!(lap > 9.0 && lap < 10.0, "{lap}");
        let r2 = sure.best_r2(16);
        let want = (32.0 * 2.0 / (16.0 * std::f32::consts::PI * lap * lap)).cbrt();
        assert!((r2 - want).abs() < 1e-6 * want);
        assert!((sure.best_r2(128) / r2 - 0.5).abs() < 1e-5);
        // Far wider than the best radius: α drops to the floor; just at it: α as set.
        assert_eq!(
            sure.alpha(2.0 / 3.0, 100.0, 50.0, 100.0 * r2, 16),
            Learnt::ALPHA_MIN
        );
        let a = sure.alpha(2.0 / 3.0, 100.0, 50.0, r2 * 150.0 / 133.33, 16);
        assert!((a - 2.0 / 3.0).abs() < 1e-3, "{a}");
        let mid = sure.alpha(2.0 / 3.0, 100.0, 50.0, 1.2 * r2, 16);
        assert!(mid > Learnt::ALPHA_MIN && mid < 2.0 / 3.0, "{mid}");
    }
}
