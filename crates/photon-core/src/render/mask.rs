//! Masks of image regions, for measuring error where an artefact lives (the corner problem).

use super::CameraRays;
use crate::math::Frame;
use crate::world::World;
use glam::Vec3;

/// Directions around the tangent plane a corner probe tries.
const PROBES: usize = 12;

/// Which pixels of a `width × height` image see a diffuse surface within `dist` of a concave
/// edge — another surface rising on the side the camera sees, such as the wall above a floor.
/// Probes: from the surface point seen through the pixel centre, short rays in twelve directions
/// tilted 5° off the tangent plane toward the viewer's side; any hit within `dist` marks it.
/// Mirrors and glass seen directly are left out (their corners are other surfaces' corners).
pub fn corner_mask(world: &World, width: u32, height: u32, dist: f32) -> Vec<bool> {
    let camera = CameraRays::new(&world.scene.camera, width, height);
    let (c, s) = (5f32.to_radians().cos(), 5f32.to_radians().sin());
    let mut mask = Vec::with_capacity((width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            let ray = camera.ray(x as f32 + 0.5, y as f32 + 0.5);
            let near = world.geometry.intersect(&ray).is_some_and(|hit| {
                if world.bsdf(hit.shape).is_specular() {
                    return false;
                }
                let n = if ray.dir.dot(hit.ng) < 0.0 {
                    hit.ng
                } else {
                    -hit.ng
                };
                let frame = Frame::from_normal(n);
                (0..PROBES).any(|i| {
                    let phi = i as f32 * std::f32::consts::TAU / PROBES as f32;
                    let dir = frame.to_world(Vec3::new(c * phi.cos(), c * phi.sin(), s));
                    let mut probe = hit.spawn(dir);
                    probe.t_max = dist;
                    world.geometry.intersect(&probe).is_some()
                })
            });
            mask.push(near);
        }
    }
    mask
}
