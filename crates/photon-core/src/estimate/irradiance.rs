//! Precomputed irradiance for final gathering (Christensen, "Faster photon map global
//! illumination", 1999).
//!
//! A final gather reads the global map at hundreds of points per pixel; a full k-nearest
//! estimate at each would cost as much as the rest of the render many times over. Instead the
//! irradiance is estimated once at every fourth stored photon (with that photon's surface
//! normal), and a gather ray's estimate is the nearest such point whose normal agrees, times
//! the diffuse BRDF there: a 1-nearest search instead of a k-nearest one. The estimates are
//! smoother than the map read directly, which is what a gather wants (it averages them anyway).

use super::{GatherQuery, estimate_flux_density};
use crate::kdtree::{KdTree, NearestPhotons};
use crate::math::Rgb;
use crate::observe::{NoObserver, Rejection};
use crate::photon::{PathKind, Photon, PhotonMap};
use crate::scene::PhotonSettings;
use glam::Vec3;
use rayon::prelude::*;

/// Every how many stored photons an irradiance point is placed (Christensen uses 4).
pub const EVERY: usize = 4;
/// Least cosine between a gather point's normal and an irradiance point's.
const NORMAL_COS: f32 = 0.9;

/// Irradiance estimates at a subset of the global map's photons, in their own kd-tree.
pub struct IrradianceCache {
    /// The points: position, normal, and the irradiance in the power field.
    tree: KdTree,
}

impl IrradianceCache {
    /// Estimates the irradiance at every [`EVERY`]-th photon of `map` with the global map's
    /// settings (k, radius, filter, corner fix, gather shape). Deterministic: each point is an
    /// independent estimate and the points are kept in photon order.
    pub fn build(map: &PhotonMap, s: &PhotonSettings, radius: f32) -> Self {
        let n = map.len();
        let points: Vec<Photon> = (0..n.div_ceil(EVERY))
            .into_par_iter()
            .map_init(
                || NearestPhotons::new(s.lookup_size),
                |scratch, j| {
                    let ph = map.photon((j * EVERY) as u32);
                    let (p, normal) = (ph.pos(), ph.normal());
                    let q = GatherQuery::with_settings(s, p, normal, normal, None, radius);
                    let e = estimate_flux_density(map, &q, &NoObserver, scratch);
                    Photon::new(p, e, normal, normal, PathKind::Indirect, 0)
                },
            )
            .collect();
        Self {
            tree: KdTree::balance(points, &NoObserver),
        }
    }

    /// Irradiance points held.
    pub fn len(&self) -> usize {
        self.tree.len()
    }

    /// True if there are none.
    pub fn is_empty(&self) -> bool {
        self.tree.is_empty()
    }

    /// The irradiance at `p` on a surface with normal `n`: the nearest point within
    /// `sqrt(max_d2)` whose normal agrees; `None` if there is none.
    pub fn lookup(
        &self,
        p: Vec3,
        n: Vec3,
        max_d2: f32,
        scratch: &mut NearestPhotons,
    ) -> Option<Rgb> {
        self.tree.locate_nearest(
            p,
            1,
            max_d2,
            |ph| {
                if ph.normal().dot(n) >= NORMAL_COS {
                    Ok(())
                } else {
                    Err(Rejection::Normal)
                }
            },
            &NoObserver,
            scratch,
        );
        scratch
            .found_unsorted
            .first()
            .map(|f| self.tree.photon(f.index as usize).power())
    }
}
