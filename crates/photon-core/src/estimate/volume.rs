//! The volume radiance estimate (Jensen and Christensen, 1998): in-scattered radiance in a
//! medium from the k nearest volume photons, `α Σ p(ω_p, ω) Φ_p / (4/3 π r³)`.
//!
//! Photons are stored where they collide with the medium, so their power per volume is σ_t
//! times the fluence; the share σ_s / σ_t = α of it scatters, and the phase function sends the
//! part p(ω_p, ω) toward the viewer. The result is σ_s L_i, the radiance added per unit length
//! along the eye ray, which the eye pass integrates by ray marching.

use super::{GatherQuery, gather_with_hint};
use crate::kdtree::NearestPhotons;
use crate::math::Rgb;
use crate::medium::Medium;
use crate::observe::Observer;
use crate::photon::{PathKind, PhotonMap};
use crate::scene::{FilterKind, GatherShape};
use glam::Vec3;
use std::f32::consts::PI;

/// σ_s L_i at `x` toward `to_eye` (the direction light leaves toward the viewer) in medium `m`,
/// from the `k` nearest photons of path kind `kind` within `max_r` in `map`; `hint` is the
/// radius guess of [`gather_with_hint`].
#[allow(clippy::too_many_arguments)]
pub fn estimate_volume<O: Observer>(
    map: &PhotonMap,
    kind: PathKind,
    m: &Medium,
    x: Vec3,
    to_eye: Vec3,
    k: usize,
    max_r: f32,
    obs: &O,
    scratch: &mut NearestPhotons,
    hint: &mut f32,
) -> Rgb {
    if map.part(kind).is_none() {
        return Rgb::ZERO;
    }
    let q = GatherQuery {
        p: x,
        n: Vec3::Z,
        wo: to_eye,
        k,
        max_d2: max_r * max_r,
        kind: Some(kind),
        normal_cos: None,
        filter: FilterKind::None,
        shape: GatherShape::Sphere,
        boundary: false,
        adaptive: None,
    };
    // A hint that was set for another map or kind only costs a retry.
    gather_with_hint(map, &q, obs, scratch, hint);
    if scratch.is_empty() {
        return Rgb::ZERO;
    }
    // ANCHOR: volume_estimate
    let r2 = scratch.gather_r2(q.max_d2);
    let mut sum = Rgb::ZERO;
    for found in &scratch.found_unsorted {
        let ph = map.photon(found.index);
        // The photon travelled along −incoming.
        sum += ph.power() * m.phase.eval(-ph.incoming(), to_eye);
    }
    let volume = 4.0 / 3.0 * PI * r2 * r2.sqrt();
    sum * m.albedo * (map.power_scale / volume)
    // ANCHOR_END: volume_estimate
}

/// The beam radiance estimate (Jarosz, Zwicker and Jensen, 2008): the light that photons of
/// kind `kind` scatter toward the origin of the ray segment from `origin` along `dir` to
/// `t_max` in medium `m`, all at once: `Σ T(t_p) α p(ω_p, −dir) Φ_p / (π r²)` over the photons
/// within `r` of the segment, `t_p` each one's distance along it. Marching would read a thin
/// beam (a volume caustic's focused cone) only when a step happened to land in it — one pixel
/// bright, its neighbours dark; every ray that crosses the beam collects all of it here.
#[allow(clippy::too_many_arguments)]
pub fn beam_estimate(
    map: &PhotonMap,
    kind: PathKind,
    m: &Medium,
    origin: Vec3,
    dir: Vec3,
    t_max: f32,
    r: f32,
) -> Rgb {
    let mut sum = Rgb::ZERO;
    beam_contributions(map, kind, m, origin, dir, t_max, r, |_, l| sum += l);
    sum
}

/// [`beam_estimate`] photon by photon: `each(t_p, contribution)` for every photon within `r`
/// of the segment, `t_p` its distance along it (the eye pass reports each to its observer; the
/// pixel inspector bins them by march step).
#[allow(clippy::too_many_arguments)]
pub fn beam_contributions(
    map: &PhotonMap,
    kind: PathKind,
    m: &Medium,
    origin: Vec3,
    dir: Vec3,
    t_max: f32,
    r: f32,
    mut each: impl FnMut(f32, Rgb),
) {
    let Some(part) = map.part(kind) else {
        return;
    };
    // ANCHOR: beam_estimate
    let scale = m.albedo * (map.power_scale / (PI * r * r));
    part.tree
        .locate_near_segment(origin, dir, t_max, r, |i, t| {
            let ph = part.tree.photon(i as usize);
            let p = m.phase.eval(-ph.incoming(), -dir);
            each(t, ph.power() * m.transmittance(t) * p * scale);
        });
    // ANCHOR_END: beam_estimate
}
