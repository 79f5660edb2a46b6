//! No default length is absolute: the same scene modelled at another scale (every position,
//! size, clip distance and the camera times s; point and spot intensities times s², so the
//! light reaching each surface is the same) renders, with default settings, within the noise
//! of the scene at scale 1. With a fixed default radius, a scene 555 units across renders as
//! sparse bright dots and one 10⁻³ across as a blur.

use glam::Mat4;
use photon_core::World;
use photon_core::image::{Image, rel_mse};
use photon_core::integrator::{Integrator, PhotonMapper};
use photon_core::observe::NoObserver;
use photon_core::render::{NoProgress, RenderOptions};
use photon_core::scene::{Component, Light, PhotonSettings, Scene, ShapeGeometry};
use std::path::Path;

/// `scene` with everything in it `s` times as large and the same light on every surface.
fn scaled(mut scene: Scene, s: f32) -> Scene {
    let move_by = |m: &mut Mat4| m.w_axis = (m.w_axis.truncate() * s).extend(1.0);
    for shape in &mut scene.shapes {
        match &mut shape.geometry {
            ShapeGeometry::Mesh(m) => m.positions.iter_mut().for_each(|p| *p *= s),
            ShapeGeometry::Sphere { center, radius, .. } => {
                *center *= s;
                *radius *= s;
            }
        }
    }
    for light in &mut scene.lights {
        match light {
            Light::Point {
                position,
                intensity,
                ..
            } => {
                *position *= s;
                *intensity *= s * s;
            }
            Light::Spot {
                to_world,
                intensity,
                ..
            } => {
                move_by(to_world);
                *intensity *= s * s;
            }
            Light::Projector {
                to_world, scale, ..
            } => {
                move_by(to_world);
                *scale *= s * s;
            }
            // Radiance from infinity lights a scene of any size alike.
            Light::Environment { .. } | Light::Directional { .. } => {}
        }
    }
    for m in &mut scene.media {
        m.sigma_t /= s;
    }
    let cam = &mut scene.camera;
    move_by(&mut cam.to_world);
    cam.near_clip *= s;
    cam.far_clip *= s;
    scene
}

/// The scene file `name` of `scenes/` with the default photon settings (only the photon
/// counts and the seed given), rendered at scale `s`.
fn render(name: &str, s: f32, seed: u64) -> Image {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scene = photon_scene::load_file(&root.join("scenes").join(name), &[]).unwrap();
    scene.settings = PhotonSettings {
        global_photons: 60_000,
        caustic_photons: 15_000,
        seed,
        ..PhotonSettings::default()
    };
    let world = World::new(scaled(scene, s));
    let opts = RenderOptions {
        width: 48,
        height: 48,
        spp: 4,
        // The global map's estimate: what a gather radius shapes (a light seen directly
        // would make relMSE measure pixel coverage of its edge).
        component: Component::Indirect,
    };
    PhotonMapper
        .render(&world, &opts, &NoObserver, &NoProgress)
        .image
}

#[test]
fn a_scene_at_any_scale_renders_within_the_noise_of_scale_one() {
    for name in ["corner.xml", "cornell-box.xml"] {
        let reference = render(name, 1.0, 1);
        let noise = rel_mse(&render(name, 1.0, 2), &reference).unwrap();
        assert!(noise > 0.0, "{name}: two seeds gave the same image");
        for s in [1e-3, 555.0] {
            let image = render(name, s, 2);
            assert!(
                image.data.iter().all(|v| v.is_finite()),
                "{name} at {s}: NaN/Inf"
            );
            let err = rel_mse(&image, &reference).unwrap();
            println!("{name}: scale {s}: relMSE {err:.5} against scale 1 (two seeds: {noise:.5})");
            assert!(
                err <= 2.0 * noise,
                "{name} at scale {s}: relMSE {err} > 2 × {noise}"
            );
        }
    }
}
