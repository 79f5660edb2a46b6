//! The scene together with what the passes need to trace it: BVH and light sampler.

use crate::bsdf::Bsdf;
use crate::geometry::{Geometry, Hit, Ray};
use crate::light::Lights;
use crate::math::Rgb;
use crate::medium::Medium;
use crate::scene::Scene;

/// A scene ready for tracing. Cloning copies the BVH (the app re-estimates with new settings
/// over the same geometry this way, without rebuilding it).
#[derive(Clone)]
pub struct World {
    /// The scene description.
    pub scene: Scene,
    /// Its geometry in a BVH.
    pub geometry: Geometry,
    /// Its lights.
    pub lights: Lights,
    /// Bounding spheres (centre, radius) of the mirrors and glass, which caustic photons are
    /// aimed at.
    pub specular_bounds: Vec<(glam::Vec3, f32)>,
    /// Total area of the surfaces that store photons (those with a diffuse part), for the
    /// automatic gather radius.
    pub diffuse_area: f32,
    /// True if anything sits in or bounds a medium that attenuates: only then do the passes
    /// sample media and build a volume photon map.
    pub has_media: bool,
    /// True if some surface is a `null` medium boundary, which shadow rays must cross.
    pub has_null: bool,
}

impl World {
    /// Builds the BVH and the light sampler for `scene`.
    pub fn new(scene: Scene) -> Self {
        let geometry = Geometry::build(&scene);
        let (lo, hi) = geometry.bounds;
        let lights = Lights::build(&scene, ((lo + hi) * 0.5, (hi - lo).length() * 0.5));
        let diffuse_area = scene
            .shapes
            .iter()
            .filter(|s| scene.bsdfs[s.bsdf].diffuse_reflectance().max_element() > 0.0)
            .map(|s| s.geometry.area())
            .sum();
        let specular_bounds = scene
            .shapes
            .iter()
            .filter(|s| scene.bsdfs[s.bsdf].is_specular())
            .filter_map(|s| s.geometry.bounding_sphere())
            .collect();
        let has_media = scene.has_media();
        let has_null = scene.shapes.iter().any(|s| scene.bsdfs[s.bsdf].is_null());
        Self {
            scene,
            geometry,
            lights,
            specular_bounds,
            diffuse_area,
            has_media,
            has_null,
        }
    }

    /// The medium with index `m`, if it attenuates (a medium with σ_t = 0 is vacuum).
    #[inline]
    pub fn medium(&self, m: Option<u32>) -> Option<&Medium> {
        m.map(|i| &self.scene.media[i as usize])
            .filter(|m| m.sigma_t.max_element() > 0.0)
    }

    /// How much of the light travelling along the shadow ray `ray` (up to its `t_max`) arrives,
    /// per channel, starting in `medium`: zero if a surface blocks it; through `null` medium
    /// boundaries it continues (into the medium beyond) and every medium's transmittance
    /// multiplies in. Without media or null surfaces it is the plain occlusion test.
    pub fn transmittance(&self, ray: &Ray, medium: Option<u32>) -> Rgb {
        if !self.has_media && !self.has_null {
            return if self.geometry.unoccluded(ray) {
                Rgb::ONE
            } else {
                Rgb::ZERO
            };
        }
        let mut tr = Rgb::ONE;
        let mut ray = *ray;
        let mut medium = medium;
        // A closed boundary is crossed twice per shape; the cap only stops a degenerate loop.
        for _ in 0..64 {
            let Some(hit) = self.geometry.intersect(&ray) else {
                if let Some(m) = self.medium(medium) {
                    tr *= m.transmittance(ray.t_max);
                }
                return tr;
            };
            if !self.bsdf(hit.shape).is_null() {
                return Rgb::ZERO;
            }
            if let Some(m) = self.medium(medium) {
                tr *= m.transmittance(hit.t);
            }
            medium = self.scene.shapes[hit.shape as usize].medium_toward(ray.dir, hit.ng);
            let next = hit.spawn(ray.dir);
            let left = ray.t_max - (next.origin - ray.origin).dot(ray.dir);
            if left <= 0.0 {
                return tr;
            }
            ray = Ray {
                origin: next.origin,
                dir: ray.dir,
                t_max: left,
            };
        }
        tr
    }

    /// The medium a ray crossing the surface of `hit` along `dir` enters.
    #[inline]
    pub fn medium_across(&self, hit: &Hit, dir: glam::Vec3) -> Option<u32> {
        self.scene.shapes[hit.shape as usize].medium_toward(dir, hit.ng)
    }

    /// The global map's largest gather radius: the setting, or with `auto_radius` the one
    /// [`crate::scene::PhotonSettings::auto_radius_for`] derives from the diffuse area.
    pub fn global_radius(&self) -> f32 {
        let s = &self.scene.settings;
        if s.auto_radius {
            s.auto_radius_for(self.diffuse_area)
        } else {
            s.global_lookup_radius
        }
    }

    /// The caustic map's largest gather radius ([`crate::scene::PhotonSettings::caustic_radius_for`]).
    pub fn caustic_radius(&self) -> f32 {
        self.scene.settings.caustic_radius_for(self.global_radius())
    }

    /// The volume maps' largest gather radius ([`crate::scene::PhotonSettings::volume_radius_for`]).
    pub fn volume_radius(&self) -> f32 {
        self.scene.settings.volume_radius_for(self.global_radius())
    }

    /// The BSDF of shape `shape`, its textured colours as the file gives them (their means):
    /// for what kind of surface it is. What it does at a point is [`World::bsdf_at`].
    #[inline]
    pub fn bsdf(&self, shape: u32) -> &Bsdf {
        &self.scene.bsdfs[self.scene.shapes[shape as usize].bsdf]
    }

    /// The BSDF at the surface point `hit`, with its textures' values there (borrowed, no copy,
    /// when it has none).
    #[inline]
    pub fn bsdf_at(&self, hit: &Hit) -> std::borrow::Cow<'_, Bsdf> {
        self.bsdf(hit.shape).at(hit.uv, &self.scene.textures)
    }

    /// The radiance shape `shape` emits from its front at surface coordinates `uv` (`None` if
    /// it is no emitter).
    #[inline]
    pub fn emitted(&self, shape: u32, uv: glam::Vec2) -> Option<Rgb> {
        self.scene.shapes[shape as usize]
            .emission
            .map(|c| c.at(uv, &self.scene.textures))
    }

    /// True if any surface is a mirror or glass that lights could reach: the caustic map is only
    /// built then.
    pub fn has_specular(&self) -> bool {
        self.scene
            .shapes
            .iter()
            .any(|s| self.scene.bsdfs[s.bsdf].is_specular())
    }

    /// True if any surface stores photons (has a diffuse part).
    pub fn has_diffuse(&self) -> bool {
        self.scene
            .shapes
            .iter()
            .any(|s| self.scene.bsdfs[s.bsdf].diffuse_reflectance().max_element() > 0.0)
    }
}
