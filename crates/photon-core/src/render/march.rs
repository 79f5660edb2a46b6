//! Ray marching through participating media along the eye pass's rays: single scattering from
//! shadow rays at every step, multiple scattering from the volume map every few steps, and
//! volume caustics from the beam estimate, each told to the observer as the eye pass adds it.

use super::shade::{ShadeScratch, Shader};
use crate::estimate::volume::{beam_contributions, estimate_volume};
use crate::geometry::Ray;
use crate::integrator::path_tracer::scatter_nee;
use crate::math::{Rgb, Rng};
use crate::medium::Medium;
use crate::observe::{EyeTerm, Observer};
use crate::photon::PathKind;
use crate::scene::Component;

/// Ray-marching steps per volume-map reading (see [`Shader::march`]).
const MAP_STRIDE: u32 = 4;

impl<O: Observer, const MEDIA: bool> Shader<'_, O, MEDIA> {
    /// The in-scattered light from `map`'s photons of kind `kind` along `ray` up to `t_end`, at
    /// `n` stratified points (one jittered offset), each times the transmittance from the origin.
    #[allow(clippy::too_many_arguments)]
    fn march_map(
        &self,
        ray: &Ray,
        t_end: f32,
        m: &Medium,
        map: Option<&crate::photon::PhotonMap>,
        kind: PathKind,
        n: u32,
        rng: &mut Rng,
        scratch: &mut ShadeScratch,
    ) -> Rgb {
        let Some(map) = map.filter(|map| map.part(kind).is_some()) else {
            return Rgb::ZERO;
        };
        let s = self.settings;
        let dt = t_end / n as f32;
        let offset = rng.next_f32();
        let mut l = Rgb::ZERO;
        for i in 0..n {
            let t = (i as f32 + offset) * dt;
            let x = ray.origin + ray.dir * t;
            let source = estimate_volume(
                map,
                kind,
                m,
                x,
                -ray.dir,
                s.volume_lookup_size,
                self.world.volume_radius(),
                self.obs,
                &mut scratch.nearest,
                &mut scratch.hints[2],
            );
            let v = m.transmittance(t) * source * dt;
            observe!(self.obs.eye_term(EyeTerm::Multiple { t }, v));
            l += v;
        }
        l
    }

    /// Ray marching through medium `m` (index `medium`) along `ray` up to the surface at
    /// `t_hit`: at stratified points (one jittered offset, steps of `volume_step`) the light
    /// scattered toward the origin — single scattering from shadow rays to every light, through
    /// the media on the way, and multiple scattering and volume caustics from the volume maps —
    /// times the transmittance from the origin, summed over the steps. Returns that and the
    /// transmittance to `t_hit`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn march(
        &self,
        ray: &Ray,
        t_hit: f32,
        m: &Medium,
        medium: Option<u32>,
        want: Component,
        rng: &mut Rng,
        scratch: &mut ShadeScratch,
    ) -> (Rgb, Rgb) {
        let (t_end, n, dt) = self.march_layout(t_hit);
        let offset = rng.next_f32();
        let wants = |c: Component| want == Component::All || want == c;
        let sigma_s = m.sigma_s();
        observe!(self.obs.eye_medium(
            medium.unwrap_or(u32::MAX),
            ray.origin,
            ray.dir,
            t_end,
            n,
            m.transmittance(t_hit)
        ));
        let mut l = Rgb::ZERO;
        if wants(Component::Direct) {
            for i in 0..n {
                let t = (i as f32 + offset) * dt;
                let x = ray.origin + ray.dir * t;
                let single = sigma_s * scatter_nee(self.world, m, medium, x, ray.dir, false, rng);
                let v = m.transmittance(t) * single * dt;
                observe!(self.obs.eye_term(EyeTerm::Single { t }, v));
                l += v;
            }
        }
        if !(wants(Component::Indirect) || wants(Component::Caustic)) {
            return (l, m.transmittance(t_hit));
        }
        // Multiple scattering changes slowly along a ray (it is what is left after at least one
        // scattering): read every MAP_STRIDE steps. Volume caustics are as sharp as their lens
        // makes them: a marched ray would mostly step over a thin focused cone, so they are
        // gathered along the whole segment at once (the beam estimate), with the caustic radius.
        if wants(Component::Indirect) {
            l += self.march_map(
                ray,
                t_end,
                m,
                self.maps.volume.as_ref(),
                PathKind::Indirect,
                n.div_ceil(MAP_STRIDE),
                rng,
                scratch,
            );
        }
        if wants(Component::Caustic) {
            let (map, r) = match &self.maps.volume_caustic {
                Some(map) => (Some(map), self.world.caustic_radius()),
                None => (self.maps.volume.as_ref(), self.world.volume_radius()),
            };
            if let Some(map) = map {
                // The beam estimate photon by photon, each told to the observer.
                let mut beam = Rgb::ZERO;
                beam_contributions(
                    map,
                    PathKind::Caustic,
                    m,
                    ray.origin,
                    ray.dir,
                    t_end,
                    r,
                    |t, c| {
                        observe!(self.obs.eye_term(EyeTerm::VolumeCaustic { t }, c));
                        beam += c;
                    },
                );
                l += beam;
            }
        }
        (l, m.transmittance(t_hit))
    }

    /// Where ray marching toward a surface at `t_hit` ends, in how many steps of what length:
    /// steps of `volume_step` (auto: 1/12 of the scene's largest coordinate, about 1/24 of its
    /// size), at most 256.
    fn march_layout(&self, t_hit: f32) -> (f32, u32, f32) {
        let size = self.world.geometry.scene_scale().max(1e-6);
        // A ray that leaves the scene in a medium: nothing beyond twice the scene's size lights it.
        let t_end = t_hit.min(4.0 * size);
        let step = self.settings.volume_step.unwrap_or(size / 12.0);
        let n = ((t_end / step).ceil() as u32).clamp(1, 256);
        (t_end, n, t_end / n as f32)
    }
}
