//! What the 3D view draws of the scene itself: its surfaces (shaded, and as a wireframe), its
//! lights and the camera's frustum.

use super::draw::{circle, cross, line, rgb_bytes};
use super::gpu::{FlatVertex, MeshVertex};
use super::palette;
use glam::Vec3;
use photon_core::render::CameraRays;
use photon_core::scene::{Light, Scene, ShapeGeometry};

/// The scene's surfaces as triangles (medium boundaries left out: they would hide what is
/// inside) and every triangle's edges as a wireframe.
pub(super) fn surfaces(scene: &Scene) -> (Vec<MeshVertex>, Vec<FlatVertex>) {
    let mut mesh = Vec::new();
    let mut wire = Vec::new();
    for shape in &scene.shapes {
        let albedo = scene.bsdfs[shape.bsdf].diffuse_reflectance();
        // A medium's null boundary is no surface: not drawn as one (it would hide what is
        // inside); its edges show in the wireframe, in the volume photons' orange.
        let boundary = scene.bsdfs[shape.bsdf].is_null();
        let color = if boundary {
            palette::volume(photon_core::photon::MapKind::Volume)
        } else if shape.emission.is_some() {
            [255, 250, 200, 255]
        } else if albedo.max_element() > 0.0 {
            rgb_bytes(albedo)
        } else {
            // Mirrors and glass: a pale blue-grey so they read as "specular".
            [170, 190, 215, 255]
        };
        let mut tri = |a: Vec3, b: Vec3, c: Vec3, na: Vec3, nb: Vec3, nc: Vec3| {
            for (p, n) in [(a, na), (b, nb), (c, nc)] {
                if boundary {
                    break;
                }
                mesh.push(MeshVertex {
                    pos: p.to_array(),
                    normal: n.to_array(),
                    color,
                });
            }
            let wc = [
                color[0] / 2 + 100,
                color[1] / 2 + 100,
                color[2] / 2 + 100,
                255,
            ];
            line(&mut wire, a, b, wc);
            line(&mut wire, b, c, wc);
            line(&mut wire, c, a, wc);
        };
        match &shape.geometry {
            ShapeGeometry::Mesh(m) => {
                for (t, idx) in m.indices.iter().enumerate() {
                    let [a, b, c] = idx.map(|i| m.positions[i as usize]);
                    let ng = (b - a).cross(c - a).normalize_or_zero();
                    let [na, nb, nc] = match &m.normals {
                        Some(ns) => idx.map(|i| ns[i as usize]),
                        None => [ng; 3],
                    };
                    let _ = t;
                    tri(a, b, c, na, nb, nc);
                }
            }
            ShapeGeometry::Sphere {
                center,
                radius,
                flip_normals,
            } => {
                let (rings, segs) = (16, 32);
                let s = if *flip_normals { -1.0 } else { 1.0 };
                let at = |i: u32, j: u32| {
                    let th = i as f32 / rings as f32 * std::f32::consts::PI;
                    let ph = j as f32 / segs as f32 * std::f32::consts::TAU;
                    Vec3::new(th.sin() * ph.cos(), th.cos(), th.sin() * ph.sin())
                };
                for i in 0..rings {
                    for j in 0..segs {
                        let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                        let p = |v: Vec3| *center + v * *radius;
                        tri(p(a), p(b), p(c), a * s, b * s, c * s);
                        tri(p(a), p(c), p(d), a * s, c * s, d * s);
                    }
                }
            }
        }
    }
    (mesh, wire)
}

/// Point lights as stars, spot lights as cones and the camera's frustum (with a mark on the
/// image's top edge), for a scene `size` across; and the camera's up direction.
pub(super) fn lights_and_camera(scene: &Scene, size: f32) -> (Vec<FlatVertex>, Vec3) {
    // Lights and the camera: yellow stars for point lights, cones for spots, the frustum.
    let mut fix = Vec::new();
    let yellow = [255, 220, 60, 255];
    for l in &scene.lights {
        match l {
            Light::Point { position, .. } => cross(&mut fix, *position, size * 0.03, yellow),
            Light::Spot {
                to_world, cutoff, ..
            } => {
                let o = to_world.transform_point3(Vec3::ZERO);
                let z = to_world.transform_vector3(Vec3::Z).normalize();
                let x = to_world.transform_vector3(Vec3::X).normalize();
                let y = z.cross(x).normalize();
                let len = size * 0.15;
                let r = len * cutoff.tan();
                cross(&mut fix, o, size * 0.02, yellow);
                for k in 0..8 {
                    let a = k as f32 / 8.0 * std::f32::consts::TAU;
                    line(
                        &mut fix,
                        o,
                        o + z * len + (x * a.cos() + y * a.sin()) * r,
                        yellow,
                    );
                }
                circle(&mut fix, o + z * len, x, y, r, yellow);
            }
            Light::Projector {
                to_world,
                fov_x,
                aspect,
                ..
            } => {
                // A pyramid toward its image's four corners.
                let o = to_world.transform_point3(Vec3::ZERO);
                let len = size * 0.15;
                let (tx, ty) = ((fov_x * 0.5).tan(), (fov_x * 0.5).tan() / aspect);
                cross(&mut fix, o, size * 0.02, yellow);
                let corners = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)].map(|(a, b)| {
                    o + to_world
                        .transform_vector3(Vec3::new(a * tx, b * ty, 1.0))
                        .normalize()
                        * len
                });
                for (k, c) in corners.iter().enumerate() {
                    line(&mut fix, o, *c, yellow);
                    line(&mut fix, *c, corners[(k + 1) % 4], yellow);
                }
            }
            // Lights at infinity have no place in the scene to draw; their photons show where they enter.
            Light::Environment { .. } | Light::Directional { .. } => {}
        }
    }
    let (w, h) = (scene.film.width, scene.film.height);
    let rays = CameraRays::new(&scene.camera, w, h);
    let eye = scene.camera.to_world.transform_point3(Vec3::ZERO);
    let reach = size * 0.25;
    let corners: Vec<Vec3> = [
        (0.0, 0.0),
        (w as f32, 0.0),
        (w as f32, h as f32),
        (0.0, h as f32),
    ]
    .iter()
    .map(|&(x, y)| {
        let r = rays.ray(x, y);
        r.origin + r.dir * reach
    })
    .collect();
    let cam = [230, 230, 230, 255];
    for i in 0..4 {
        line(&mut fix, eye, corners[i], cam);
        line(&mut fix, corners[i], corners[(i + 1) % 4], cam);
    }
    // The image's top edge gets a marker, so which way is up is visible.
    let top = (corners[0] + corners[1]) * 0.5;
    let fwd = rays.ray(w as f32 * 0.5, h as f32 * 0.5).dir;
    let up = scene.camera.to_world.transform_vector3(Vec3::Y).normalize();
    line(&mut fix, top, top + up * reach * 0.15 + fwd * 0.0, cam);
    (fix, up)
}
