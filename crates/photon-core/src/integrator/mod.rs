//! Integrators: what turns a scene into an image. One interface (pbrt's shape), three
//! implementations, each in its own file:
//!
//! | integrator | file | what it is |
//! |---|---|---|
//! | [`PhotonMapper`] | [`photon_mapper`] | Jensen's two passes: photon maps, then the eye pass |
//! | [`Sppm`] | [`sppm`] | stochastic progressive photon mapping: many passes, shrinking radii |
//! | [`PathTracer`] | [`path_tracer`] | the unbiased reference (volumetric when the scene has media) |
//!
//! Everything that renders — `photon render`, `check`, `sweep`, `reference`, the app's worker,
//! the benchmarks — asks [`for_scene`] (or names [`PathTracer`]) and renders through
//! [`Integrator`], so a combination one of them cannot render is refused by all of them, with
//! the same reason ([`Integrator::unsupported`]).

pub mod path_tracer;
pub mod photon_mapper;
pub mod sppm;
mod sppm_photons;

pub use path_tracer::PathTracer;
pub use photon_mapper::PhotonMapper;
pub use sppm::{Sppm, SppmStats};

use crate::image::Image;
use crate::observe::Observer;
use crate::render::{Progress, RenderOptions, RenderStats};
use crate::world::World;

/// What a render produced.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// The image.
    pub image: Image,
    /// Timings and counts.
    pub stats: RenderStats,
    /// SPPM's own figures, when SPPM rendered it.
    pub sppm: Option<SppmStats>,
}

/// What one render is of: the world, as `opts` ask, watched by `obs`, reporting to `progress`.
pub struct Job<'a, O: Observer> {
    /// The scene, ready for tracing.
    pub world: &'a World,
    /// Image size, samples and component.
    pub opts: &'a RenderOptions,
    /// The observer of every step.
    pub obs: &'a O,
    /// Where progress goes.
    pub progress: &'a dyn Progress,
}

/// Called after each progressive pass with the passes done and the image so far; false stops.
pub type EachPass<'a> = &'a mut dyn FnMut(u32, &Image) -> bool;

/// An integrator: renders a [`World`] as [`RenderOptions`] ask.
pub trait Integrator: Sync {
    /// The name reports and errors give it.
    const NAME: &'static str;

    /// The name reports and errors give it ([`Integrator::NAME`]).
    fn name(&self) -> &'static str {
        Self::NAME
    }

    /// Why this integrator cannot render `world` as `opts` ask, if it cannot. Checked by
    /// [`for_scene`] and [`Integrator::check`] before any work starts.
    fn unsupported(&self, world: &World, opts: &RenderOptions) -> Option<String>;

    /// Renders `job`'s image, calling `each_pass` after every progressive pass (once, at the
    /// end, for an integrator that renders in one pass); `each_pass` returning false stops the
    /// render after that pass.
    fn render_passes<O: Observer>(&self, job: &Job<'_, O>, each_pass: EachPass<'_>) -> Rendered;

    /// Renders the whole image.
    fn render<O: Observer>(
        &self,
        world: &World,
        opts: &RenderOptions,
        obs: &O,
        progress: &dyn Progress,
    ) -> Rendered {
        let job = Job {
            world,
            opts,
            obs,
            progress,
        };
        self.render_passes(&job, &mut |_, _| true)
    }

    /// `Ok` if this integrator can render `world` as `opts` ask, else the reason.
    fn check(&self, world: &World, opts: &RenderOptions) -> Result<(), Unsupported> {
        match self.unsupported(world, opts) {
            None => Ok(()),
            Some(reason) => Err(Unsupported {
                integrator: self.name(),
                reason,
            }),
        }
    }
}

/// A combination of scene and settings an integrator cannot render, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unsupported {
    /// The integrator that would have rendered it.
    pub integrator: &'static str,
    /// Why it cannot, and what to change.
    pub reason: String,
}

impl std::fmt::Display for Unsupported {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.reason)
    }
}

impl std::error::Error for Unsupported {}

/// The photon-mapping integrator a scene's settings ask for: SPPM when `sppm_passes > 0`,
/// else the two-pass photon mapper.
#[derive(Clone, Copy, Debug)]
pub enum SceneIntegrator {
    /// Jensen's two passes.
    PhotonMapper(PhotonMapper),
    /// Stochastic progressive photon mapping.
    Sppm(Sppm),
}

/// The integrator `world`'s settings ask for, checked against `opts`: the one place that
/// decides what renders a scene and what is refused.
pub fn for_scene(world: &World, opts: &RenderOptions) -> Result<SceneIntegrator, Unsupported> {
    let chosen = if world.scene.settings.sppm_passes > 0 {
        SceneIntegrator::Sppm(Sppm)
    } else {
        SceneIntegrator::PhotonMapper(PhotonMapper)
    };
    chosen.check(world, opts)?;
    Ok(chosen)
}

impl Integrator for SceneIntegrator {
    // Which one renders is chosen per scene: `name` says.
    const NAME: &'static str = "photon mapping";

    fn name(&self) -> &'static str {
        match self {
            Self::PhotonMapper(i) => i.name(),
            Self::Sppm(i) => i.name(),
        }
    }

    fn unsupported(&self, world: &World, opts: &RenderOptions) -> Option<String> {
        match self {
            Self::PhotonMapper(i) => i.unsupported(world, opts),
            Self::Sppm(i) => i.unsupported(world, opts),
        }
    }

    fn render_passes<O: Observer>(&self, job: &Job<'_, O>, each_pass: EachPass<'_>) -> Rendered {
        match self {
            Self::PhotonMapper(i) => i.render_passes(job, each_pass),
            Self::Sppm(i) => i.render_passes(job, each_pass),
        }
    }
}
