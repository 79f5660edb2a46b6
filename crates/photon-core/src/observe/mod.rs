//! The observer: how the passes tell a debugger what they do, at no cost when nobody listens.
//!
//! Every pass is generic over an [`Observer`]. The default methods do nothing and
//! [`NoObserver`] sets [`Observer::ENABLED`] to false, so after monomorphisation the calls and the
//! work of preparing their arguments (guarded by `if O::ENABLED`) vanish from headless builds.
//! The `observer` benchmark measures this. The app's recorder implements this trait and fills
//! plain data structures; there is never a second copy of an algorithm for display.

use crate::math::Rgb;
use crate::photon::{MapKind, Photon};
use glam::Vec3;

/// What happened to a photon at a surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BounceEvent {
    /// Diffusely (or glossily) reflected after surviving Russian roulette.
    Diffuse,
    /// Mirror reflection or Fresnel reflection (including total internal reflection).
    Reflect,
    /// Refracted through a dielectric interface.
    Refract,
    /// Absorbed by Russian roulette.
    Absorb,
    /// Scattered by a participating medium (the phase function picked the new direction).
    Scatter,
    /// Hit the black back of a one-sided surface.
    BackFace,
    /// Left the scene.
    Escape,
    /// Reached the depth limit.
    MaxDepth,
}

/// A random choice on a photon's path: its probabilities and the uniform number drawn, so a
/// debugger can show why the path went where it went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Decision {
    /// Russian roulette at a diffuse or Phong surface: with `u` < `diffuse` the photon goes on
    /// diffusely, with `u` < `diffuse + glossy` glossily, otherwise it is absorbed.
    Roulette {
        /// Probability of a diffuse bounce (the mean diffuse albedo).
        diffuse: f32,
        /// Probability of a glossy bounce (the mean specular albedo of a Phong surface).
        glossy: f32,
        /// The uniform draw in [0, 1).
        u: f32,
    },
    /// Fresnel at a glass surface: with `u` < `reflectance` the photon is reflected, otherwise
    /// refracted.
    Fresnel {
        /// Fresnel reflectance for this angle (1 under total internal reflection).
        reflectance: f32,
        /// The uniform draw in [0, 1).
        u: f32,
        /// No refracted direction exists: every photon is reflected.
        total_internal: bool,
    },
}

/// Why a photon inside the gather sphere was not used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rejection {
    /// Its stored normal disagrees with the query normal (the corner fix).
    Normal,
    /// A surface crosses the line from the query point to it (the visibility test).
    Wall,
}

/// Why the eye pass follows a camera path into a part of it whose radiance counts some weight
/// times toward the part it branches from ([`Observer::eye_enter`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EyeStep {
    /// A mirror's or glass's reflection.
    Reflect,
    /// Glass's refraction.
    Refract,
    /// A Phong surface's glossy lobe.
    Glossy,
    /// The surface beyond a stretch of medium, or a medium boundary crossed: the weight is the
    /// transmittance to it.
    Transmit,
    /// One final-gather ray from the shaded point: the weight is the diffuse reflectance over
    /// the number of rays.
    GatherRay,
}

/// What the eye pass does where its ray meets a surface ([`Observer::eye_hit`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EyeEvent {
    /// A mirror or glass: the reflected and refracted rays are followed.
    Specular,
    /// A diffuse or Phong surface: direct light and the photon maps are read there.
    Shade,
    /// A medium boundary (a `null` surface): the ray goes on into the medium beyond.
    Cross,
    /// The back of a one-sided surface: black.
    BackFace,
}

/// A part of the radiance the eye pass adds ([`Observer::eye_term`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EyeTerm {
    /// A light source seen along the ray.
    Emitted,
    /// Direct light at a surface, by shadow rays to every light.
    Direct,
    /// The caustic map's estimate (or, without a caustic map, the global map's caustic photons).
    Caustic,
    /// The global map's estimate of the indirect light, read where the ray landed.
    Indirect,
    /// What one final-gather ray read of the global map where it landed (times its throughput
    /// through mirrors and glass).
    Gathered,
    /// Single scattering toward the eye at distance `t` along the ray in a medium (times the
    /// transmittance back to the ray's start and the step's length).
    Single {
        /// Distance along the ray.
        t: f32,
    },
    /// Multiple scattering (the volume map) at distance `t`, likewise.
    Multiple {
        /// Distance along the ray.
        t: f32,
    },
    /// One volume-caustic photon of the beam estimate, `t` along the ray.
    VolumeCaustic {
        /// Distance along the ray.
        t: f32,
    },
}

/// Hooks for every step of both passes; all default to nothing.
pub trait Observer: Sync {
    /// False lets passes skip even preparing the arguments of hook calls.
    const ENABLED: bool = true;

    /// A photon path `path` left light `light`.
    fn emit(&self, _path: u64, _light: usize, _origin: Vec3, _dir: Vec3, _power: Rgb) {}
    /// Photon path `path` reached `point` and `event` happened there.
    fn bounce(&self, _path: u64, _point: Vec3, _event: BounceEvent) {}
    /// Photon path `path` made a random choice at `point` (reported before the `bounce` it led
    /// to).
    fn decide(&self, _path: u64, _point: Vec3, _decision: Decision) {}
    /// Photon path `path` stored `photon` in map `map`.
    fn store(&self, _path: u64, _map: MapKind, _photon: &Photon) {}
    /// Adaptive photon tracing's chain made a proposal for map `map` (traced as photon path
    /// `step.path`, whose events came just before) and decided on it.
    fn chain_step(&self, _map: MapKind, _step: &crate::photon::chain::ChainStep) {}
    /// The kd-tree build put the median `median` at index `node`, splitting on `axis` the
    /// photons bounded by `bounds`.
    fn split(&self, _node: usize, _axis: usize, _median: Vec3, _bounds: (Vec3, Vec3)) {}
    /// A query visited the photon at index `node` (map-wide), at squared distance `d2`.
    fn visit(&self, _node: usize, _d2: f32) {}
    /// A query skipped the subtree of `len` photons whose run starts at index `node`: its
    /// splitting plane is `plane_d2` away, beyond the current search radius `r2`.
    fn prune(&self, _node: usize, _len: usize, _plane_d2: f32, _r2: f32) {}
    /// A query took the photon at `node` as a candidate; the search radius is now `r2` (it
    /// shrinks when the candidate buffer is cut back to the k nearest).
    fn accept(&self, _node: usize, _d2: f32, _r2: f32) {}
    /// A query found the photon at `node` inside its radius but did not use it.
    fn reject(&self, _node: usize, _reason: Rejection) {}
    /// A radiance estimate from map `map` at `point` used `count` photons in radius² `r2` and
    /// gave `value`.
    fn estimate(&self, _map: MapKind, _point: Vec3, _r2: f32, _count: usize, _value: Rgb) {}
    /// A radiance estimate from map `map` is about to gather for `query`, its search starting
    /// from the squared radius `hint` ([`crate::estimate::gather_with_hint`]; 0 for none). The
    /// [`Observer::estimate`] that follows reports its result.
    fn gather_query(&self, _map: MapKind, _query: &crate::estimate::GatherQuery, _hint: f32) {}

    /// The eye pass starts camera sample `sample` of pixel `pixel` (`y · width + x`).
    fn eye_sample(&self, _pixel: u64, _sample: u32) {}
    /// The eye pass follows the camera path into a part whose radiance counts `weight` times
    /// toward the part it branches from, because of `step`; [`Observer::eye_leave`] ends it.
    fn eye_enter(&self, _step: EyeStep, _weight: Rgb) {}
    /// The part of the camera path entered last ends.
    fn eye_leave(&self) {}
    /// The eye ray of the current part met shape `shape` at `point`, arriving from `wo`, and
    /// `event` happens there.
    fn eye_hit(&self, _shape: u32, _point: Vec3, _uv: glam::Vec2, _wo: Vec3, _event: EyeEvent) {}
    /// The eye ray of the current part runs through medium `medium` from `origin` along `dir`,
    /// marched to `t_end` in `steps` steps, with transmittance `transmittance` to the surface
    /// that ends it (zero if none does).
    fn eye_medium(
        &self,
        _medium: u32,
        _origin: Vec3,
        _dir: Vec3,
        _t_end: f32,
        _steps: u32,
        _transmittance: Rgb,
    ) {
    }
    /// The current part of the camera path adds `value` of kind `term` (before the weights of
    /// the parts it lies in).
    fn eye_term(&self, _term: EyeTerm, _value: Rgb) {}
}

/// The observer of headless runs: nothing, compiled away.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    const ENABLED: bool = false;
}

/// An observer that counts events (used in tests and the overhead benchmark).
#[derive(Debug, Default)]
pub struct CountingObserver {
    /// Counters: emit, bounce, store, split, visit, prune, accept, reject, estimate.
    pub counts: [std::sync::atomic::AtomicU64; 9],
}

impl CountingObserver {
    fn bump(&self, i: usize) {
        self.counts[i].fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }

    /// The count of event `i` (order as in [`CountingObserver::counts`]).
    pub fn get(&self, i: usize) -> u64 {
        self.counts[i].load(std::sync::atomic::Ordering::Relaxed)
    }
}

impl Observer for CountingObserver {
    fn emit(&self, _: u64, _: usize, _: Vec3, _: Vec3, _: Rgb) {
        self.bump(0)
    }
    fn bounce(&self, _: u64, _: Vec3, _: BounceEvent) {
        self.bump(1)
    }
    fn store(&self, _: u64, _: MapKind, _: &Photon) {
        self.bump(2)
    }
    fn split(&self, _: usize, _: usize, _: Vec3, _: (Vec3, Vec3)) {
        self.bump(3)
    }
    fn visit(&self, _: usize, _: f32) {
        self.bump(4)
    }
    fn prune(&self, _: usize, _: usize, _: f32, _: f32) {
        self.bump(5)
    }
    fn accept(&self, _: usize, _: f32, _: f32) {
        self.bump(6)
    }
    fn reject(&self, _: usize, _: Rejection) {
        self.bump(7)
    }
    fn estimate(&self, _: MapKind, _: Vec3, _: f32, _: usize, _: Rgb) {
        self.bump(8)
    }
}
