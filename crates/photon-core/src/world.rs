//! The scene together with what the passes need to trace it: BVH and light sampler.

use crate::bsdf::Bsdf;
use crate::geometry::Geometry;
use crate::light::Lights;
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
}

impl World {
    /// Builds the BVH and the light sampler for `scene`.
    pub fn new(scene: Scene) -> Self {
        let geometry = Geometry::build(&scene);
        let lights = Lights::build(&scene);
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
        Self {
            scene,
            geometry,
            lights,
            specular_bounds,
            diffuse_area,
        }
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

    /// The BSDF of shape `shape`.
    #[inline]
    pub fn bsdf(&self, shape: u32) -> &Bsdf {
        &self.scene.bsdfs[self.scene.shapes[shape as usize].bsdf]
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
