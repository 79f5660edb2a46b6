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
use crate::geometry::{Hit, Ray};
use crate::math::{Frame, sample_cosine_hemisphere};
use crate::medium::FreeFlight;
use crate::observe::{BounceEvent, Decision, Observer};
use crate::sampler::{PathNumbers, dims};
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
    sampler: &mut impl PathNumbers,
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
    sampler: &mut impl PathNumbers,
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
    let mut photon: PhotonPath<O, MEDIA> = PhotonPath {
        world,
        map,
        settings,
        path,
        obs,
        power: start.power,
        ray: Ray::new(start.origin, start.dir),
        medium: world.lights.media.get(start.light).copied().flatten(),
        only_specular: true,
        bounce: 0,
        crossings: 0,
        segments: 0,
    };
    // ANCHOR: trace_loop
    loop {
        // Every stretch of flight reads its own block of the sampler's dimensions.
        let seg = dims::segment(photon.segments);
        photon.segments += 1;
        let found = world.geometry.intersect(&photon.ray);
        match photon.fly(
            found.map_or(f32::INFINITY, |h| h.t),
            seg,
            sampler,
            out_volume,
        ) {
            Flight::Collided => continue,
            Flight::Ended => return,
            Flight::Reached => {}
        }
        let Some(hit) = found else {
            observe!(obs.bounce(
                path,
                photon.ray.origin + photon.ray.dir,
                BounceEvent::Escape
            ));
            return;
        };
        if photon.bounce == settings.depth_limit() {
            observe!(obs.bounce(path, hit.p, BounceEvent::MaxDepth));
            return;
        }
        match photon.cross(&hit) {
            Some(true) => continue,
            Some(false) => return,
            None => {}
        }
        if !photon.store_at(&hit, out) {
            return;
        }
        let Some(s) = photon.bounce(&hit, seg, sampler) else {
            return;
        };
        if !photon.follow(&hit, s) {
            return;
        }
    }
    // ANCHOR_END: trace_loop
}

/// What a stretch of flight through a medium ended in.
enum Flight {
    /// The photon collided in the medium and scattered: the path goes on from there.
    Collided,
    /// The path ended (stored for good, absorbed, or out of power).
    Ended,
    /// It reached the surface ahead (or flew through vacuum).
    Reached,
}

/// One photon on its way: where it is, what it carries and how it got there.
struct PhotonPath<'a, O: Observer, const MEDIA: bool> {
    world: &'a World,
    map: MapKind,
    settings: &'a PhotonSettings,
    path: u64,
    obs: &'a O,
    power: crate::math::Rgb,
    ray: Ray,
    /// The medium the photon travels in.
    medium: Option<u32>,
    /// True while every bounce so far was specular (a caustic path).
    only_specular: bool,
    bounce: u32,
    crossings: u32,
    segments: u32,
}

impl<O: Observer, const MEDIA: bool> PhotonPath<'_, O, MEDIA> {
    /// Free flight through the medium the photon is in, toward a surface `t_hit` away: a
    /// collision stores it in the volume map and Russian roulette on the medium's albedo decides
    /// whether it scatters (by the phase function) or is absorbed.
    fn fly(
        &mut self,
        t_hit: f32,
        seg: u32,
        sampler: &mut impl PathNumbers,
        out_volume: &mut Vec<Photon>,
    ) -> Flight {
        let Some(m) = (if MEDIA {
            self.world.medium(self.medium)
        } else {
            None
        }) else {
            return Flight::Reached;
        };
        let (obs, path, map) = (self.obs, self.path, self.map);
        // ANCHOR: free_flight
        let flight = sampler.get_2d(seg + dims::FREE_FLIGHT);
        match m.sample_distance(t_hit, flight.x, flight.y) {
            FreeFlight::Scatter { t, weight } => {
                self.power *= weight;
                let p = self.ray.origin + self.ray.dir * t;
                let kind = path_kind(self.bounce, self.only_specular);
                if map == MapKind::Global || kind == PathKind::Caustic {
                    let d = -self.ray.dir;
                    store(
                        path,
                        map,
                        p,
                        self.power,
                        d,
                        d,
                        kind,
                        self.bounce,
                        obs,
                        out_volume,
                    );
                }
                if map == MapKind::Caustic || self.bounce == self.settings.depth_limit() {
                    return Flight::Ended;
                }
                // Russian roulette on the albedo, as at a diffuse surface.
                let survive = m.albedo.element_sum() / 3.0;
                let u = sampler.get_1d(seg + dims::CHOICE);
                if u >= survive {
                    observe!(obs.bounce(path, p, BounceEvent::Absorb));
                    return Flight::Ended;
                }
                observe!(obs.bounce(path, p, BounceEvent::Scatter));
                self.power *= m.albedo / survive;
                self.only_specular = false;
                let dir = m
                    .phase
                    .sample(self.ray.dir, sampler.get_2d(seg + dims::DIRECTION));
                self.ray = Ray::new(p, dir);
                self.bounce += 1;
                return Flight::Collided;
            }
            FreeFlight::Pass { weight } => self.power *= weight,
        }
        // ANCHOR_END: free_flight
        if !self.power.is_finite() || self.power.max_element() <= 0.0 {
            return Flight::Ended;
        }
        Flight::Reached
    }

    /// At a `null` medium boundary: straight on into the medium beyond (`Some(true)`), or the
    /// path ends after too many crossings (`Some(false)`); `None` for any other surface.
    fn cross(&mut self, hit: &Hit) -> Option<bool> {
        if !(MEDIA && self.world.bsdf(hit.shape).is_null()) {
            return None;
        }
        self.medium = self.world.medium_across(hit, self.ray.dir);
        self.crossings += 1;
        if self.crossings > 4 * PhotonSettings::SAFETY_DEPTH {
            return Some(false);
        }
        self.ray = hit.spawn(self.ray.dir);
        Some(true)
    }

    /// Stores the photon at a diffuse surface it hit from the front (or a two-sided one's
    /// back); false if the path ends there: a caustic photon at its first diffuse surface, or
    /// any photon at the black back of a one-sided surface.
    fn store_at(&mut self, hit: &Hit, out: &mut Vec<Photon>) -> bool {
        let (obs, path, map) = (self.obs, self.path, self.map);
        let bsdf = self.world.bsdf(hit.shape);
        let front = self.ray.dir.dot(hit.ng) < 0.0;
        let diffuse = !bsdf.is_specular();
        // ANCHOR: store
        if bsdf.stores_photons() && (front || bsdf.has_back()) {
            let kind = path_kind(self.bounce, self.only_specular);
            if map == MapKind::Global || kind == PathKind::Caustic {
                let normal = if front { hit.ns } else { -hit.ns };
                let (power, incoming) = (self.power, -self.ray.dir);
                store(
                    path,
                    map,
                    hit.p,
                    power,
                    incoming,
                    normal,
                    kind,
                    self.bounce,
                    obs,
                    out,
                );
            }
        }
        // ANCHOR_END: store
        if diffuse && map == MapKind::Caustic {
            return false;
        }
        if diffuse && !front && !bsdf.has_back() {
            // The back of a one-sided surface is black, as in Mitsuba: the photon is absorbed.
            observe!(obs.bounce(path, hit.p, BounceEvent::BackFace));
            return false;
        }
        true
    }

    /// The photon's next direction at `hit` and its weight: Russian roulette at a diffuse or
    /// Phong surface, Fresnel's choice at glass, reflection at a mirror; `None` if absorbed.
    fn bounce(
        &mut self,
        hit: &Hit,
        seg: u32,
        sampler: &mut impl PathNumbers,
    ) -> Option<BsdfSample> {
        let (obs, path, settings) = (self.obs, self.path, self.settings);
        // The albedo where the photon scatters: a texture's value at the hit.
        let bsdf = self.world.bsdf_at(hit);
        let bsdf = &*bsdf;
        let frame = Frame::from_normal(hit.ns);
        let wo = frame.to_local(-self.ray.dir);
        let diffuse = !bsdf.is_specular();
        let bounce = self.bounce;
        // ANCHOR: bounce
        let (sample, event) = if bsdf.roulette_on_sample() && bounce >= settings.rr_depth {
            // A plastic's base is not Lambertian and its coat a mirror, a rough metal is all
            // glossy: sample the whole BSDF, then roulette on the sampled weight (survivors
            // carry weight / P(survive)).
            let u = sampler.get_1d(seg + dims::CHOICE);
            let s = bsdf
                .sample(wo, sampler.get_2d(seg + dims::DIRECTION), Mode::Power)
                .and_then(|mut s| {
                    let q = (s.weight.element_sum() / 3.0).min(1.0);
                    (u < q).then(|| {
                        s.weight /= q;
                        s
                    })
                });
            let ev = match &s {
                Some(s) if s.specular => BounceEvent::Reflect,
                Some(_) => BounceEvent::Diffuse,
                None => BounceEvent::Absorb,
            };
            (s, ev)
        } else if diffuse && bounce >= settings.rr_depth {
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
        sample
    }

    /// Goes on along the sampled direction with the power scaled by its weight; false if the
    /// photon has no usable power left.
    fn follow(&mut self, hit: &Hit, s: BsdfSample) -> bool {
        if !s.specular {
            self.only_specular = false;
        }
        self.power *= s.weight;
        if !self.power.is_finite() || self.power.max_element() <= 0.0 {
            return false;
        }
        let wi = Frame::from_normal(hit.ns).to_world(s.wi);
        if MEDIA && s.transmitted {
            self.medium = self.world.medium_across(hit, wi);
        }
        self.ray = hit.spawn(wi);
        self.bounce += 1;
        true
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
