//! Pass 1, photon tracing: [`emit`] photons from the lights, [`trace`] them through the scene
//! and store them at diffuse surfaces, and build the [`map::PhotonMap`]s.

pub mod chain;
pub mod emit;
pub mod map;
pub mod primary;
mod record;
pub mod trace;
pub mod visible;

pub use map::{MapKind, PhotonMap, PhotonMaps, build_photon_maps};
pub use record::{LEAF_AXIS, PathKind, Photon, PhotonData, encode_normal_code};
