//! photon-core: Jensen's two-pass photon mapping, step by step.
//!
//! One home per step of the algorithm, named as the book names it:
//!
//! | step | where |
//! |---|---|
//! | emit photons from the lights | [`photon::emit`] |
//! | trace them through the scene | [`photon::trace`] |
//! | store them in maps | [`photon::map`] |
//! | balance the kd-tree | [`kdtree::KdTree::balance`] |
//! | locate the k nearest | [`kdtree::locate`] |
//! | estimate radiance | [`estimate`] |
//! | filter (cone, Gaussian) | [`estimate::filter`] |
//! | gather at a pixel and shade | [`render::shade`] |
//! | render an image (photon mapper, SPPM, path tracer) | [`integrator`] |
//!
//! No UI, GPU or XML dependency: the scene loader (`photon-scene`), the app and the `photon`
//! binary depend on this crate, never the reverse. Every pass takes an [`observe::Observer`].

/// Calls an observer hook, `observe!(obs.visit(node, d2))`, only when the observer type is
/// enabled; with the `strip-observer` feature the call is not even compiled (for the benchmark
/// that shows the no-op observer already costs nothing).
macro_rules! observe {
    ($call:expr) => {
        // Stripped, the call is still type-checked (so variables count as used) but never run.
        if !cfg!(feature = "strip-observer") && O::ENABLED {
            $call;
        }
    };
}

pub mod bsdf;
pub mod estimate;
pub mod geometry;
pub mod image;
pub mod integrator;
pub mod kdtree;
pub mod light;
pub mod math;
pub mod medium;
pub mod observe;
pub mod photon;
pub mod render;
pub mod sampler;
pub mod scene;
pub mod texture;
pub mod world;

pub use world::World;
