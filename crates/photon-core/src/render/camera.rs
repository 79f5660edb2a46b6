//! Camera rays in Mitsuba 3's convention: the camera looks along local +z, local x is
//! `up × dir`, so image right is local −x and image top is local +y; pixel row 0 is the top.

use crate::geometry::Ray;
use crate::scene::Camera;
use glam::{Mat4, Vec3};

/// Generates primary rays for an image of a given size.
#[derive(Clone, Debug)]
pub struct CameraRays {
    to_world: Mat4,
    origin: Vec3,
    tan_x: f32,
    tan_y: f32,
    width: f32,
    height: f32,
    near: f32,
}

impl CameraRays {
    /// Rays of `camera` for a `width × height` image.
    pub fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let aspect = width as f32 / height as f32;
        let tan_x = camera.tan_half_fov_x(aspect);
        Self {
            to_world: camera.to_world,
            origin: camera.to_world.transform_point3(Vec3::ZERO),
            tan_x,
            tan_y: tan_x / aspect,
            width: width as f32,
            height: height as f32,
            near: camera.near_clip,
        }
    }

    /// The ray through film position `(x, y)` in pixels (x right, y down, `(0, 0)` the top-left corner).
    pub fn ray(&self, x: f32, y: f32) -> Ray {
        let u = x / self.width;
        let v = y / self.height;
        let local = Vec3::new(
            -(2.0 * u - 1.0) * self.tan_x,
            (1.0 - 2.0 * v) * self.tan_y,
            1.0,
        );
        let dir_local = local.normalize();
        let dir = self.to_world.transform_vector3(dir_local).normalize();
        // Start on the near plane, as Mitsuba does.
        let origin = self.origin + dir * (self.near / dir_local.z);
        Ray::new(origin, dir)
    }
}
