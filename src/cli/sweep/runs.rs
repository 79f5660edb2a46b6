//! The sweep's runs: the photon mapper over the grid, SPPM's passes as one series, and the
//! path tracer at a few sample counts — each timed and measured against the reference, on the
//! whole image and on the mask's pixels.

use super::SweepArgs;
use super::grid::{RadiusChoice, RunSpec};
use crate::cli::compare::metrics;
use crate::cli::progress::Bars;
use anyhow::{Result, bail};
use photon_core::World;
use photon_core::image::Image;
use photon_core::integrator::{Integrator, Job, PathTracer, PhotonMapper, Rendered, Sppm};
use photon_core::math::{Rgb, luminance};
use photon_core::observe::NoObserver;
use photon_core::render::mask::corner_mask;
use photon_core::render::{RenderOptions, RenderStats};
use photon_core::scene::{Component, PhotonTracing, Scene};
use std::time::Instant;

/// One run of the sweep.
#[derive(Clone, Debug)]
pub(super) struct Run {
    pub(super) integrator: &'static str,
    pub(super) photons: usize,
    pub(super) caustic_photons: usize,
    pub(super) k: usize,
    pub(super) filter: String,
    pub(super) fix: String,
    /// The caustic setting when the sweep varies it ("" otherwise).
    pub(super) caustic: String,
    pub(super) gather: String,
    pub(super) boundary: bool,
    pub(super) final_gather: u32,
    pub(super) radius: String,
    /// How the photon paths were chosen ("-" for other integrators).
    pub(super) tracing: &'static str,
    pub(super) spp: u32,
    pub(super) emit_s: f64,
    pub(super) build_s: f64,
    pub(super) render_s: f64,
    pub(super) total_s: f64,
    pub(super) rel_mse: f64,
    /// relMSE over the corner mask's pixels (NaN without a mask).
    pub(super) corner_rel_mse: f64,
    pub(super) mae: f64,
    pub(super) mean_ratio: f64,
}

impl Run {
    /// A run of an integrator other than the photon mapper, at `spp` (or pass) `spp`: the
    /// photon mapper's columns blank, its figures zero until set.
    fn other(integrator: &'static str, spp: u32) -> Self {
        Self {
            integrator,
            photons: 0,
            caustic_photons: 0,
            caustic: String::new(),
            k: 0,
            filter: "-".into(),
            fix: "-".into(),
            gather: "-".into(),
            boundary: false,
            final_gather: 0,
            radius: "-".into(),
            tracing: "-",
            spp,
            emit_s: 0.0,
            build_s: 0.0,
            render_s: 0.0,
            total_s: 0.0,
            rel_mse: 0.0,
            corner_rel_mse: f64::NAN,
            mae: 0.0,
            mean_ratio: 0.0,
        }
    }

    /// Its phases' seconds: photon pass, kd-tree, render, and all together.
    pub(super) fn times(&self) -> [f64; 4] {
        [self.emit_s, self.build_s, self.render_s, self.total_s]
    }

    /// The settings other than photons and spp: runs that share it form one curve.
    pub(super) fn series(&self) -> String {
        format!(
            "{}k {}, {}, fix {}, {}{}, fg {}, r {}{}",
            self.caustic,
            self.k,
            self.filter,
            self.fix,
            self.gather,
            if self.boundary { ", boundary" } else { "" },
            self.final_gather,
            self.radius,
            if self.tracing == "adaptive" {
                ", adaptive tracing"
            } else {
                ""
            }
        )
    }
}

/// The pixels whose error is measured apart: near concave edges (`--corner-mask`) or in
/// caustics (`--caustic-mask`); `name` says which ("" without a mask).
pub(super) struct Mask {
    pub pixels: Option<Vec<bool>>,
    pub name: &'static str,
}

impl Mask {
    /// The mask `a` asks for over scene `base`, written beside the CSV.
    pub fn make(a: &SweepArgs, base: &Scene) -> Result<Self> {
        let (pixels, name) = match (a.corner_mask, a.caustic_mask) {
            (Some(d), _) if !(d > 0.0 && d.is_finite()) => {
                bail!("--corner-mask {d} must be positive")
            }
            (_, Some(t)) if !(t > 0.0 && t.is_finite()) => {
                bail!("--caustic-mask {t} must be positive")
            }
            (Some(d), _) => {
                let world = World::new(base.clone());
                let m = corner_mask(&world, base.film.width, base.film.height, d);
                let what = format!("within {d} of a concave edge");
                (Some(write_mask(a, base, m, "corners", &what)?), "corner")
            }
            (_, Some(t)) => {
                let mut scene = base.clone();
                scene.settings.caustic_photons = scene.settings.caustic_photons.max(25_000) * 4;
                let world = World::new(scene);
                let opts = RenderOptions {
                    width: base.film.width,
                    height: base.film.height,
                    spp: 4,
                    component: Component::Caustic,
                };
                PhotonMapper.check(&world, &opts)?;
                let img = PhotonMapper
                    .render(&world, &opts, &NoObserver, &Bars::new(true))
                    .image;
                let m = img.data.iter().map(|c| luminance(*c) > t).collect();
                let what = format!("with caustic light above {t}");
                (Some(write_mask(a, base, m, "caustics", &what)?), "caustic")
            }
            _ => (None, ""),
        };
        Ok(Self { pixels, name })
    }

    /// The relMSE of `img` against `reference` over the mask's pixels (NaN without a mask).
    fn error(&self, img: &Image, reference: &Image) -> f64 {
        self.pixels
            .as_ref()
            .map_or(f64::NAN, |m| metrics(img, reference, |i| m[i]).relmse)
    }
}

/// Writes a mask beside the CSV as NAME.SUFFIX.png and reports its size; refuses an empty one.
fn write_mask(
    a: &SweepArgs,
    base: &Scene,
    m: Vec<bool>,
    suffix: &str,
    what: &str,
) -> Result<Vec<bool>> {
    let n = m.iter().filter(|b| **b).count();
    if n == 0 {
        bail!("the {suffix} mask is empty: no pixel {what}");
    }
    let mut img = Image::new(base.film.width, base.film.height);
    for (p, b) in img.data.iter_mut().zip(&m) {
        *p = if *b { Rgb::ONE } else { Rgb::ZERO };
    }
    let out = a.output.with_extension(format!("{suffix}.png"));
    img.write(&out)?;
    if !a.json {
        eprintln!("{suffix} mask: {n} pixels {what} -> {}", out.display());
    }
    Ok(m)
}

/// What every run of one sweep shares.
pub(super) struct Sweep<'a> {
    pub base: &'a Scene,
    pub reference: &'a Image,
    pub mask: &'a Mask,
    pub bars: &'a Bars,
}

impl Sweep<'_> {
    fn opts(&self, spp: u32) -> RenderOptions {
        RenderOptions {
            width: self.base.film.width,
            height: self.base.film.height,
            spp,
            component: Component::All,
        }
    }

    /// Renders `world` with `integrator` at `spp` (refused as the integrator refuses it) and
    /// measures it: its figures, and a run of it with the time since `t0` and the errors filled
    /// in (whole image and mask), the other columns blank.
    fn measure(
        &self,
        t0: Instant,
        integrator: &impl Integrator,
        world: &World,
        spp: u32,
    ) -> Result<(RenderStats, Run)> {
        let opts = self.opts(spp);
        integrator.check(world, &opts)?;
        let Rendered { image, stats, .. } = integrator.render(world, &opts, &NoObserver, self.bars);
        let total_s = t0.elapsed().as_secs_f64();
        let m = metrics(&image, self.reference, |_| true);
        let run = Run {
            render_s: stats.render_s,
            total_s,
            rel_mse: m.relmse,
            corner_rel_mse: self.mask.error(&image, self.reference),
            mae: m.mae,
            mean_ratio: m.mean_ratio(),
            ..Run::other(integrator.name(), spp)
        };
        Ok((stats, run))
    }

    /// One run of the grid, by the photon mapper (SPPM is its own series).
    pub fn photon(&self, spec: &RunSpec) -> Result<Run> {
        let scene = spec.scene(self.base);
        let (w, h) = (self.base.film.width, self.base.film.height);
        crate::cli::check_limits(&scene, w, h, spec.spp)?;
        let t0 = Instant::now();
        let world = World::new(scene);
        let (st, measured) = self.measure(t0, &PhotonMapper, &world, spec.spp)?;
        Ok(Run {
            integrator: "photon",
            photons: spec.photons,
            caustic_photons: spec.caustic_photons(),
            caustic: spec.caustic.label.clone(),
            k: spec.k,
            filter: spec.filter.name().into(),
            fix: spec.fix.map_or("off".into(), |c| c.to_string()),
            gather: spec.gather.name().into(),
            boundary: spec.boundary,
            final_gather: spec.final_gather,
            radius: radius_label(&world, spec.radius),
            tracing: spec.tracing.name(),
            spp: spec.spp,
            emit_s: st.emit_s,
            build_s: st.build_s,
            ..measured
        })
    }

    /// SPPM over `passes` passes of `photons` photons each with α `alpha`, the radius
    /// `radius` (adaptive: the adaptive schedule) and photon tracing `tracing`, measured after passes 1, 2, 4, … and the last,
    /// or after every pass with `every` (the time spent measuring is taken out of the clock);
    /// with `quiet` off, its memory is reported.
    pub fn sppm(
        &self,
        photons: usize,
        passes: u32,
        (alpha, radius, tracing): (f32, RadiusChoice, PhotonTracing),
        (every, quiet): (bool, bool),
    ) -> Result<Vec<Run>> {
        if passes == 0 {
            bail!("--sppm 0: the SPPM series needs at least one pass");
        }
        let mut scene = self.base.clone();
        scene.settings.global_photons = photons;
        scene.settings.sppm_passes = passes;
        scene.settings.sppm_alpha = alpha;
        scene.settings.photon_tracing = tracing;
        radius.apply(&mut scene.settings);
        let (w, h) = (self.base.film.width, self.base.film.height);
        crate::cli::check_limits(&scene, w, h, 1)?;
        let world = World::new(scene);
        let opts = self.opts(1);
        Sppm.check(&world, &opts)?;
        let label = radius_label(&world, radius);
        let t0 = Instant::now();
        let mut measuring = 0.0f64;
        let mut rows = Vec::new();
        let job = Job {
            world: &world,
            opts: &opts,
            obs: &NoObserver,
            progress: self.bars,
        };
        let rendered = Sppm.render_passes(&job, &mut |pass, img| {
            if every || pass.is_power_of_two() || pass == passes {
                let tm = Instant::now();
                let m = metrics(img, self.reference, |_| true);
                let corner = self.mask.error(img, self.reference);
                let t = t0.elapsed().as_secs_f64() - measuring;
                rows.push((pass, t, m.relmse, corner, m.mae, m.mean_ratio()));
                measuring += tm.elapsed().as_secs_f64();
            }
            true
        });
        let fix = self
            .base
            .settings
            .normal_cos()
            .map_or("off".into(), |c| c.to_string());
        let runs = rows
            .into_iter()
            .map(|(pass, total_s, rel, corner, mae, ratio)| {
                if !quiet {
                    eprintln!("SPPM pass {pass}: {total_s:.2} s, relMSE {rel:.5}");
                }
                Run {
                    photons: photons * pass as usize,
                    fix: fix.clone(),
                    radius: label.clone(),
                    render_s: total_s,
                    total_s,
                    rel_mse: rel,
                    corner_rel_mse: corner,
                    mae,
                    mean_ratio: ratio,
                    tracing: tracing.name(),
                    ..Run::other("sppm", pass)
                }
            })
            .collect();
        if let (false, Some(sp)) = (quiet, &rendered.sppm) {
            eprintln!(
                "SPPM: {:.1} MiB per-pixel state and at most {:.1} MiB of photons alive, whatever the pass count",
                sp.pixel_state_bytes as f64 / (1 << 20) as f64,
                sp.max_pass_map_bytes as f64 / (1 << 20) as f64
            );
        }
        Ok(runs)
    }

    /// Our path tracer at `spp` samples per pixel.
    pub fn path(&self, spp: u32) -> Result<Run> {
        let t0 = Instant::now();
        let world = World::new(self.base.clone());
        let (_, run) = self.measure(t0, &PathTracer { seed: 1 }, &world, spp)?;
        Ok(run)
    }
}

/// How a run's radius is reported: the radius `world` searches within, and whether it is
/// automatic or adaptive. From the settings rendered with, so an adaptive scene file swept
/// without `--radius` says so too.
fn radius_label(world: &World, choice: RadiusChoice) -> String {
    let r = world.global_radius();
    match (world.scene.settings.adaptive_radius, choice) {
        (true, _) => format!("adaptive {r:.4}"),
        (false, RadiusChoice::Auto) => format!("auto {r:.4}"),
        _ => format!("{r}"),
    }
}
