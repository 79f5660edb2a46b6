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
}

impl World {
    /// Builds the BVH and the light sampler for `scene`.
    pub fn new(scene: Scene) -> Self {
        let geometry = Geometry::build(&scene);
        let lights = Lights::build(&scene);
        Self {
            scene,
            geometry,
            lights,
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
