//! SPPM's photon side of a pass: each pass's fresh photon map, and what that pass's visible
//! points see (adaptive tracing's guide, and the share of the photons they gather).

use super::sppm::{PixelStats, VisiblePoint};
use crate::estimate::GatherQuery;
use crate::estimate::sight::{Blockers, Sight};
use crate::observe::Observer;
use crate::photon::PhotonMaps;
use crate::photon::map::build_photon_maps_from;
use crate::photon::visible::{Ball, Visible, VisibleRegions, VisibleSet};
use crate::sampler::SamplerKind;
use crate::scene::PhotonTracing;
use crate::world::World;
use rayon::prelude::*;

/// Pass `pass`'s photon map: global photons only. With independent numbers a fresh seed per
/// pass; with a low-discrepancy sequence the same seed, this pass's paths continuing the
/// sequence after the `emitted` paths of the earlier passes.
pub(super) fn pass_photons<O: Observer>(
    world: &World,
    pass: u32,
    emitted: u64,
    sight: &VisibleRegions,
    obs: &O,
) -> PhotonMaps {
    let s = &world.scene.settings;
    let mut ps = s.clone();
    ps.caustic_photons = 0;
    // Adaptive tracing's chains draw independent numbers whatever the sampler: a fresh seed
    // per pass, or every pass would repeat the same chains.
    let fresh_seed =
        s.sampler == SamplerKind::Independent || s.photon_tracing == PhotonTracing::Adaptive;
    let first_path = if fresh_seed {
        ps.seed = s
            .seed
            .wrapping_mul(0x9e37_79b9_7f4a_7c15)
            .wrapping_add(pass as u64 + 1);
        0
    } else {
        emitted
    };
    build_photon_maps_from(world, &ps, first_path, Some(sight), obs, &|_, _| {})
}

/// What the camera sees this pass: every pixel's visible point with its current radius (SPPM
/// reads no other map, and refuses media); and per pixel the surfaces that could hide a photon
/// from its point, which the pass's gather tests its sight lines against too. `chain_size`:
/// where adaptive tracing's chains start their mutation size.
pub(super) fn pass_sight(
    world: &World,
    pixels: &[PixelStats],
    visible: &[Option<VisiblePoint>],
    chain_size: Option<f32>,
) -> (VisibleRegions, Vec<Option<Blockers>>) {
    let s = &world.scene.settings;
    // The gather's own visibility test: photons hidden from every point are read by none.
    // Found twice as far as the radius, so nearby balls can share them ([`VisibleSet::with_walls`]);
    // a surface beyond the radius crosses no sight line of the gather, so it may use them too.
    let walls: Vec<Option<Blockers>> = pixels
        .par_iter()
        .zip(visible.par_iter())
        .map(|(px, v)| {
            let v = v.as_ref().filter(|_| s.visibility_test)?;
            let r = px.r2.sqrt();
            let q = GatherQuery::with_settings(s, v.p, v.n, v.wo, None, r);
            let sight = Sight::at(&world.geometry, v.p, v.n);
            Some(Blockers::near(sight, &q, 2.0 * r))
        })
        .collect();
    let balls: Vec<Ball> = pixels
        .iter()
        .zip(visible)
        .zip(&walls)
        .filter_map(|((px, v), w)| {
            let v = v.as_ref()?;
            let r = px.r2.sqrt();
            Some(Ball {
                centre: v.p,
                radius: r,
                walls: w.clone().map(|w| (v.n, w, 2.0 * r)),
            })
        })
        .collect();
    let regions = VisibleRegions {
        global: Visible {
            surface: VisibleSet::with_walls(balls),
            volume: None,
            reads_direct: false,
            chain_size,
        },
        caustic: Visible::default(),
    };
    (regions, walls)
}
