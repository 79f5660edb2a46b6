//! Trace: follow one photon through the scene, storing it at diffuse surfaces.
//!
//! Mirrors and glass scatter it specularly (Fresnel decides reflection or refraction, total
//! internal reflection included); diffuse and Phong surfaces store it, then Russian roulette on
//! the surface's albedo decides whether it goes on, so the power of survivors stays unbiased.
//! In participating media it collides after a sampled free flight, is stored in the volume
//! map there, and scatters or is absorbed by the same roulette on the medium's albedo.

use super::emit::{emit, emit_toward_specular};
use super::map::MapKind;
use super::record::{PathKind, Photon};
use crate::bsdf::{BsdfKind, BsdfSample, Mode, fresnel_dielectric};
use crate::geometry::Ray;
use crate::math::{Frame, sample_cosine_hemisphere};
use crate::medium::FreeFlight;
use crate::observe::{BounceEvent, Decision, Observer};
use crate::sampler::{Sampler, dims};
use crate::scene::PhotonSettings;
use crate::world::World;

/// Traces photon path number `path` for map `map`, appending what it stores at surfaces to
/// `out` and in media to `out_volume`.
///
/// For the global map every diffuse hit and every collision in a medium is stored, flagged by
/// [`PathKind`]. For the caustic map only L S+ D and L S+ V interactions are, and the path ends
/// at its first diffuse surface or medium collision. In a medium the distance to the next
/// collision is sampled (free flight); at a collision the photon is stored, then Russian
/// roulette on the albedo decides whether it scatters (by the phase function) or is absorbed.
/// `null` medium boundaries are crossed without a bounce.
// The streams a path writes to (surface and volume photons) and what it reads are all needed.
#[allow(clippy::too_many_arguments)]
pub fn trace<O: Observer>(
    world: &World,
    map: MapKind,
    settings: &PhotonSettings,
    path: u64,
    sampler: &mut Sampler,
    obs: &O,
    out: &mut Vec<Photon>,
    out_volume: &mut Vec<Photon>,
) {
    trace_with::<O, true>(world, map, settings, path, sampler, obs, out, out_volume);
}

/// [`trace`] with the media code compiled in (`MEDIA = true`) or out (`false`: every medium is
/// vacuum and `null` boundaries are ordinary surfaces — the tracer as it was before media,
/// kept so `benches/media.rs` can show that media support costs nothing without media).
#[allow(clippy::too_many_arguments)]
pub(crate) fn trace_with<O: Observer, const MEDIA: bool>(
    world: &World,
    map: MapKind,
    settings: &PhotonSettings,
    path: u64,
    sampler: &mut Sampler,
    obs: &O,
    out: &mut Vec<Photon>,
    out_volume: &mut Vec<Photon>,
) {
    let start = if map == MapKind::Caustic && settings.aim_caustics {
        emit_toward_specular(world, sampler)
    } else {
        emit(world, sampler)
    };
    let Some(start) = start else {
        return;
    };
    observe!(obs.emit(path, start.light, start.origin, start.dir, start.power));
    let mut power = start.power;
    let mut ray = Ray::new(start.origin, start.dir);
    let mut medium = world.lights.media.get(start.light).copied().flatten();
    let mut only_specular = true;
    let depth_limit = settings.depth_limit();
    let mut bounce = 0;
    let mut crossings = 0;
    // Every stretch of flight reads its own block of the sampler's dimensions.
    let mut segments = 0;
    loop {
        let seg = dims::segment(segments);
        segments += 1;
        let found = world.geometry.intersect(&ray);
        if let Some(m) = if MEDIA { world.medium(medium) } else { None } {
            let t_hit = found.map_or(f32::INFINITY, |h| h.t);
            // ANCHOR: free_flight
            let flight = sampler.get_2d(seg + dims::FREE_FLIGHT);
            match m.sample_distance(t_hit, flight.x, flight.y) {
                FreeFlight::Scatter { t, weight } => {
                    power *= weight;
                    let p = ray.origin + ray.dir * t;
                    let kind = path_kind(bounce, only_specular);
                    if map == MapKind::Global || kind == PathKind::Caustic {
                        store(
                            path, map, p, power, -ray.dir, -ray.dir, kind, bounce, obs, out_volume,
                        );
                    }
                    if map == MapKind::Caustic || bounce == depth_limit {
                        return;
                    }
                    // Russian roulette on the albedo, as at a diffuse surface.
                    let survive = m.albedo.element_sum() / 3.0;
                    let u = sampler.get_1d(seg + dims::CHOICE);
                    if u >= survive {
                        observe!(obs.bounce(path, p, BounceEvent::Absorb));
                        return;
                    }
                    observe!(obs.bounce(path, p, BounceEvent::Scatter));
                    power *= m.albedo / survive;
                    only_specular = false;
                    let dir = m
                        .phase
                        .sample(ray.dir, sampler.get_2d(seg + dims::DIRECTION));
                    ray = Ray::new(p, dir);
                    bounce += 1;
                    continue;
                }
                FreeFlight::Pass { weight } => power *= weight,
            }
            // ANCHOR_END: free_flight
            if !power.is_finite() || power.max_element() <= 0.0 {
                return;
            }
        }
        let Some(hit) = found else {
            observe!(obs.bounce(path, ray.origin + ray.dir, BounceEvent::Escape));
            return;
        };
        if bounce == depth_limit {
            observe!(obs.bounce(path, hit.p, BounceEvent::MaxDepth));
            return;
        }
        let bsdf = world.bsdf(hit.shape);
        if MEDIA && bsdf.is_null() {
            // A medium boundary: straight on, into the medium beyond.
            medium = world.medium_across(&hit, ray.dir);
            crossings += 1;
            if crossings > 4 * PhotonSettings::SAFETY_DEPTH {
                return;
            }
            ray = hit.spawn(ray.dir);
            continue;
        }
        let front = ray.dir.dot(hit.ng) < 0.0;
        let frame = Frame::from_normal(hit.ns);
        let wo = frame.to_local(-ray.dir);
        let diffuse = !bsdf.is_specular();
        // ANCHOR: store
        if diffuse && (front || bsdf.twosided) {
            let kind = path_kind(bounce, only_specular);
            if map == MapKind::Global || kind == PathKind::Caustic {
                store(
                    path,
                    map,
                    hit.p,
                    power,
                    -ray.dir,
                    if front { hit.ns } else { -hit.ns },
                    kind,
                    bounce,
                    obs,
                    out,
                );
            }
        }
        // ANCHOR_END: store
        if diffuse && map == MapKind::Caustic {
            return;
        }
        if diffuse && !front && !bsdf.twosided {
            // The back of a one-sided surface is black, as in Mitsuba: the photon is absorbed.
            observe!(obs.bounce(path, hit.p, BounceEvent::BackFace));
            return;
        }
        // ANCHOR: bounce
        let (sample, event) = if diffuse && bounce >= settings.rr_depth {
            // Russian roulette on the albedo: survivors carry power · albedo / P(survive).
            let (kd, ks, _) = bsdf.phong_parts();
            let (pd, ps) = (kd.element_sum() / 3.0, ks.element_sum() / 3.0);
            let u = sampler.get_1d(seg + dims::CHOICE);
            let uv = sampler.get_2d(seg + dims::DIRECTION);
            observe!(obs.decide(
                path,
                hit.p,
                Decision::Roulette {
                    diffuse: pd,
                    glossy: ps,
                    u
                }
            ));
            if u < pd {
                // Cosine-distributed on the side the photon arrived from.
                let mut wi = sample_cosine_hemisphere(uv);
                wi.z = wi.z.copysign(wo.z);
                (
                    Some(BsdfSample {
                        wi,
                        weight: kd / pd,
                        specular: false,
                        transmitted: false,
                    }),
                    BounceEvent::Diffuse,
                )
            } else if u < pd + ps {
                (
                    bsdf.sample_glossy(wo, uv).map(|mut s| {
                        s.weight /= ps;
                        s
                    }),
                    BounceEvent::Diffuse,
                )
            } else {
                (None, BounceEvent::Absorb)
            }
        } else {
            // A glass surface's reflect-or-refract choice is the first of the two numbers.
            let u = sampler.get_2d(seg + dims::DIRECTION);
            if let BsdfKind::Dielectric { eta } = bsdf.kind {
                // The same reflectance the sampler compares `u.x` with.
                observe!({
                    let (reflectance, _, _) = fresnel_dielectric(wo.z, eta);
                    obs.decide(
                        path,
                        hit.p,
                        Decision::Fresnel {
                            reflectance,
                            u: u.x,
                            total_internal: reflectance >= 1.0,
                        },
                    )
                });
            }
            let s = bsdf.sample(wo, u, Mode::Power);
            let ev = match &s {
                Some(s) if s.transmitted => BounceEvent::Refract,
                Some(s) if s.specular => BounceEvent::Reflect,
                Some(_) => BounceEvent::Diffuse,
                None => BounceEvent::BackFace,
            };
            (s, ev)
        };
        // ANCHOR_END: bounce
        observe!(obs.bounce(path, hit.p, event));
        let Some(s) = sample else { return };
        if !s.specular {
            only_specular = false;
        }
        power *= s.weight;
        if !power.is_finite() || power.max_element() <= 0.0 {
            return;
        }
        let wi = frame.to_world(s.wi);
        if MEDIA && s.transmitted {
            medium = world.medium_across(&hit, wi);
        }
        ray = hit.spawn(wi);
        bounce += 1;
    }
}

/// The path kind of an interaction after `bounce` earlier ones, all specular if `only_specular`.
#[inline]
fn path_kind(bounce: u32, only_specular: bool) -> PathKind {
    if bounce == 0 {
        PathKind::Direct
    } else if only_specular {
        PathKind::Caustic
    } else {
        PathKind::Indirect
    }
}

/// Store: append the photon record at a diffuse hit (non-finite ones are dropped, and counted,
/// when the kd-tree is balanced).
#[allow(clippy::too_many_arguments)]
fn store<O: Observer>(
    path: u64,
    map: MapKind,
    p: glam::Vec3,
    power: crate::math::Rgb,
    incoming: glam::Vec3,
    normal: glam::Vec3,
    kind: PathKind,
    bounce: u32,
    obs: &O,
    out: &mut Vec<Photon>,
) {
    let photon = Photon::new(p, power, incoming, normal, kind, bounce);
    observe!(obs.store(path, map, &photon));
    out.push(photon);
}
