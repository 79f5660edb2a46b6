//! The observer sees what the passes really do: its counts agree with the maps and trees built.

use glam::{Mat4, Vec3};
use photon_core::World;
use photon_core::bsdf::{Bsdf, BsdfKind};
use photon_core::integrator::photon_mapper::{eye_pass, photon_pass};
use photon_core::math::Rgb;
use photon_core::observe::{CountingObserver, NoObserver};
use photon_core::photon::LEAF_AXIS;
use photon_core::render::{NoProgress, RenderOptions, RenderStats};
use photon_core::scene::*;

fn scene() -> Scene {
    let room = ShapeGeometry::Sphere {
        center: Vec3::ZERO,
        radius: 2.0,
        flip_normals: true,
    };
    let glass = ShapeGeometry::Sphere {
        center: Vec3::new(0.0, -1.0, 1.0),
        radius: 0.4,
        flip_normals: false,
    };
    Scene {
        name: "observed".into(),
        camera: Camera {
            to_world: Mat4::IDENTITY,
            fov_deg: 70.0,
            fov_axis: FovAxis::X,
            near_clip: 0.0,
            far_clip: 1e4,
            medium: None,
        },
        film: Film {
            width: 16,
            height: 16,
            filter: PixelFilter::Box,
        },
        spp: 1,
        shapes: vec![
            Shape {
                name: "room".into(),
                geometry: room,
                bsdf: 0,
                emission: None,
                interior: None,
                exterior: None,
            },
            Shape {
                name: "glass".into(),
                geometry: glass,
                bsdf: 1,
                emission: None,
                interior: None,
                exterior: None,
            },
        ],
        bsdfs: vec![
            Bsdf::diffuse(Rgb::splat(0.6)),
            Bsdf {
                kind: BsdfKind::Dielectric { eta: 1.5 },
                twosided: false,
                textures: Default::default(),
            },
        ],
        media: Vec::new(),
        textures: Vec::new(),
        lights: vec![Light::Point {
            position: Vec3::new(0.0, 1.0, 0.5),
            intensity: Rgb::splat(3.0),
            medium: None,
        }],
        // A strict corner-fix threshold, so the curved wall makes the query reject some photons.
        settings: PhotonSettings {
            global_photons: 20_000,
            caustic_photons: 5_000,
            lookup_size: 30,
            normal_exclusion: true,
            normal_threshold: 0.9999,
            ..PhotonSettings::default()
        },
        origin: glam::DVec3::ZERO,
        unmodelled: Vec::new(),
    }
}

#[test]
fn counts_match_the_structures_built() {
    let world = World::new(scene());
    let obs = CountingObserver::default();
    let mut stats = RenderStats::default();
    let maps = photon_pass(&world, &obs, &NoProgress, &mut stats);
    let (emit, bounce, store, split) = (obs.get(0), obs.get(1), obs.get(2), obs.get(3));
    let global = maps.global.as_ref().unwrap();
    let caustic = maps.caustic.as_ref().unwrap();
    // Every path that reached the maps was emitted; tracing runs whole rounds, so more may be.
    assert!(emit >= global.emitted + caustic.emitted);
    assert!(store >= (global.len() + caustic.len()) as u64);
    assert!(bounce >= store);
    // One split per inner node of every kd-tree.
    let inner: usize = [global, caustic]
        .iter()
        .flat_map(|m| &m.parts)
        .map(|p| p.tree.iter().filter(|ph| ph.axis() != LEAF_AXIS).count())
        .sum();
    assert_eq!(split, inner as u64);
    // The eye pass: one estimate event per gather, with visits and accepts behind them.
    let opts = RenderOptions {
        width: 16,
        height: 16,
        spp: 1,
        component: Component::All,
    };
    let before = obs.get(8);
    let img = eye_pass(&world, &maps, &opts, &obs, &NoProgress, &mut stats);
    assert!(obs.get(8) > before);
    assert!(
        obs.get(4) >= obs.get(6),
        "visits {} accepts {}",
        obs.get(4),
        obs.get(6)
    );
    assert!(
        obs.get(6) > 0 && obs.get(7) > 0,
        "accepts and normal rejections happen"
    );
    // Observing does not change the image. An observed estimate always searches the tree; an
    // unobserved one is mostly served from reused lists (estimate/reuse.rs), so with several
    // samples per pixel this also checks that reuse gives the search's estimates exactly.
    let mut stats2 = RenderStats::default();
    let maps2 = photon_pass(&world, &NoObserver, &NoProgress, &mut stats2);
    let img2 = eye_pass(&world, &maps2, &opts, &NoObserver, &NoProgress, &mut stats2);
    assert_eq!(img, img2);
    let opts = RenderOptions { spp: 4, ..opts };
    let observed = eye_pass(&world, &maps, &opts, &obs, &NoProgress, &mut stats);
    let plain = eye_pass(&world, &maps2, &opts, &NoObserver, &NoProgress, &mut stats2);
    assert_eq!(observed, plain);
}
