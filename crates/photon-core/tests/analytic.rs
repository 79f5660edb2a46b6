//! Scenes with known answers.

use glam::{Mat4, Vec3};
use photon_core::World;
use photon_core::bsdf::Bsdf;
use photon_core::estimate::{GatherQuery, estimate_flux_density};
use photon_core::integrator::photon_mapper::render;
use photon_core::kdtree::NearestPhotons;
use photon_core::math::{Rgb, Rng};
use photon_core::observe::NoObserver;
use photon_core::photon::{MapKind, PathKind, Photon, PhotonMap};
use photon_core::render::{NoProgress, RenderOptions, RenderStats};
use photon_core::scene::{
    Camera, Component, Film, FilterKind, FovAxis, GatherShape, Light, PhotonSettings, PixelFilter,
    Scene, Shape, ShapeGeometry,
};

fn furnace_scene(rho: f32, intensity: f32) -> Scene {
    Scene {
        name: "furnace".into(),
        // Camera at the centre of the unit sphere, looking along +z.
        camera: Camera {
            to_world: Mat4::IDENTITY,
            fov_deg: 60.0,
            fov_axis: FovAxis::X,
            near_clip: 0.0,
            far_clip: 1e4,
            medium: None,
        },
        film: Film {
            width: 32,
            height: 32,
            filter: PixelFilter::Box,
        },
        spp: 4,
        shapes: vec![Shape {
            name: "sphere".into(),
            geometry: ShapeGeometry::Sphere {
                center: Vec3::ZERO,
                radius: 1.0,
                flip_normals: true,
            },
            bsdf: 0,
            emission: None,
            interior: None,
            exterior: None,
        }],
        bsdfs: vec![Bsdf::diffuse(Rgb::splat(rho))],
        media: Vec::new(),
        textures: Vec::new(),
        lights: vec![Light::Point {
            position: Vec3::new(0.0, 0.0, 0.0),
            intensity: Rgb::splat(intensity),
            medium: None,
        }],
        settings: PhotonSettings {
            global_photons: 200_000,
            caustic_photons: 0,
            lookup_size: 200,
            global_lookup_radius: 0.5,
            filter: FilterKind::None,
            ..PhotonSettings::default()
        },
        origin: glam::DVec3::ZERO,
        unmodelled: Vec::new(),
    }
}

/// SPPM in the furnace: L = 1 after a few passes, the error falls with passes, and the state
/// it keeps does not grow with them.
#[test]
fn sppm_furnace_converges_to_one_with_flat_memory() {
    use photon_core::integrator::sppm::render_sppm;
    let mut scene = furnace_scene(0.5, std::f32::consts::PI);
    scene.settings.global_photons = 20_000;
    scene.settings.sppm_passes = 16;
    let world = World::new(scene);
    let opts = RenderOptions {
        width: 24,
        height: 24,
        spp: 1,
        component: Component::All,
    };
    let mut err = Vec::new();
    let mut st = RenderStats::default();
    let (img, sp) = render_sppm(&world, &opts, &NoObserver, &NoProgress, &mut st, |_, im| {
        let e: f64 = im
            .data
            .iter()
            .map(|c| ((c.x - 1.0) as f64).powi(2))
            .sum::<f64>()
            / im.data.len() as f64;
        err.push(e);
        true
    });
    assert_eq!(st.nan_count, 0);
    let mean = img.mean();
    assert!((mean - 1.0).abs() < 0.03, "SPPM furnace mean {mean}");
    assert!(
        err[15] < 0.5 * err[1],
        "MSE after 16 passes {} vs after 2 {}",
        err[15],
        err[1]
    );
    assert!(sp.mean_radius[15] < sp.mean_radius[0], "the radius shrinks");
    // The state is per pixel, fixed at the start; each pass's map is dropped.
    let mut scene = furnace_scene(0.5, std::f32::consts::PI);
    scene.settings.global_photons = 20_000;
    scene.settings.sppm_passes = 2;
    let (_, short) = render_sppm(
        &World::new(scene),
        &opts,
        &NoObserver,
        &NoProgress,
        &mut RenderStats::default(),
        |_, _| true,
    );
    assert_eq!(short.pixel_state_bytes, sp.pixel_state_bytes);
    assert!(sp.max_pass_map_bytes <= 2 * short.max_pass_map_bytes);
}

/// The furnace with final gathering and with the disc-shaped gather: each must still give
/// L = 1 (direct 0.5, indirect 0.5), with no more noise than the plain estimate allows.
#[test]
fn furnace_with_final_gathering_and_disc_gather_is_one() {
    for (fg, shape) in [
        (16, GatherShape::Sphere),
        (0, GatherShape::Disc),
        (8, GatherShape::Disc),
    ] {
        let mut scene = furnace_scene(0.5, std::f32::consts::PI);
        scene.settings.final_gather = fg;
        scene.settings.gather = shape;
        let world = World::new(scene);
        let opts = RenderOptions {
            width: 32,
            height: 32,
            spp: 4,
            component: Component::Indirect,
        };
        let (img, stats) = render(&world, &opts, &NoObserver, &NoProgress);
        assert_eq!(stats.nan_count, 0);
        let mean = img.mean();
        // The disc's distance counts the offset along the normal five times over, and inside a
        // sphere the surface curves away along the normal (ρ²/2R), so the k-th photon looks a
        // little farther than it lies and the disc reads this curved surface ≈ 4 % low
        // (measured over eight seeds: 0.475–0.486); the sphere gather has no such bias.
        let bound = match shape {
            GatherShape::Disc => 0.035,
            GatherShape::Sphere => 0.02,
        };
        assert!(
            (mean - 0.5).abs() < bound,
            "final gather {fg}, {shape:?}: indirect {mean}, expected 0.5"
        );
    }
}

/// pbrt's analytic scene: inside a closed diffuse sphere of albedo ρ with an isotropic point
/// light of intensity I at its centre, E = (I/R²)/(1 − ρ) everywhere and L = ρE/π; for
/// ρ = 0.5, I = π, R = 1 that is L = 1.
#[test]
fn closed_sphere_furnace_radiance_is_one() {
    let world = World::new(furnace_scene(0.5, std::f32::consts::PI));
    let opts = RenderOptions {
        width: 32,
        height: 32,
        spp: 4,
        component: Component::All,
    };
    let (img, stats) = render(&world, &opts, &NoObserver, &NoProgress);
    assert_eq!(stats.nan_count, 0);
    let mean = img.mean();
    assert!(
        (mean - 1.0).abs() < 0.03,
        "mean radiance {mean}, expected 1 within 3%"
    );
    let worst = img
        .data
        .iter()
        .map(|c| (c.x - 1.0).abs())
        .fold(0.0f32, f32::max);
    // k = 200: one estimate's relative noise is about 1/√200 ≈ 7 % of the indirect half; the
    // worst of 1024 pixels measured 0.09–0.15 over eight seeds.
    assert!(worst < 0.2, "worst pixel off by {worst}");
    // The two halves of the answer separately: direct ρ/π · I/R² = 0.5, indirect the rest.
    let (direct, _) = render(
        &world,
        &RenderOptions {
            component: Component::Direct,
            ..opts.clone()
        },
        &NoObserver,
        &NoProgress,
    );
    assert!(
        (direct.mean() - 0.5).abs() < 0.005,
        "direct {}",
        direct.mean()
    );
    let (indirect, _) = render(
        &world,
        &RenderOptions {
            component: Component::Indirect,
            ..opts
        },
        &NoObserver,
        &NoProgress,
    );
    assert!(
        (indirect.mean() - 0.5).abs() < 0.02,
        "indirect {}",
        indirect.mean()
    );
}

#[test]
fn furnace_scales_with_albedo() {
    // ρ = 0.8: L = ρ I / (π R² (1 − ρ)) = 0.8 · π / (π · 0.2) = 4.
    let world = World::new(furnace_scene(0.8, std::f32::consts::PI));
    let opts = RenderOptions {
        width: 16,
        height: 16,
        spp: 2,
        component: Component::All,
    };
    let (img, _) = render(&world, &opts, &NoObserver, &NoProgress);
    assert!((img.mean() / 4.0 - 1.0).abs() < 0.03, "mean {}", img.mean());
}

/// A uniformly lit plane: photons spread uniformly over a 10 × 10 square with total power Φ;
/// far from the edges every estimate must give the irradiance Φ / A, whatever the filter.
#[test]
fn uniformly_lit_plane() {
    let mut rng = Rng::stream(11, 0, 0);
    let n = 400_000;
    let total_power = 50.0f32;
    let photons: Vec<Photon> = (0..n)
        .map(|_| {
            let p = Vec3::new(rng.next_f32() * 10.0, rng.next_f32() * 10.0, 0.0);
            Photon::new(
                p,
                Rgb::splat(total_power),
                Vec3::Z,
                Vec3::Z,
                PathKind::Indirect,
                1,
            )
        })
        .collect();
    let map = PhotonMap::of_photons(MapKind::Global, photons, n);
    let exact = total_power / 100.0;
    for shape in [GatherShape::Sphere, GatherShape::Disc] {
        for filter in [
            FilterKind::None,
            FilterKind::Cone { k: 1.1 },
            FilterKind::Gaussian,
        ] {
            let mut scratch = NearestPhotons::new(200);
            let mut sum = 0.0f64;
            let mut count = 0;
            for i in 0..10 {
                for j in 0..10 {
                    let p = Vec3::new(2.0 + 0.6 * i as f32, 2.0 + 0.6 * j as f32, 0.0);
                    let q = GatherQuery {
                        p,
                        n: Vec3::Z,
                        wo: Vec3::Z,
                        k: 200,
                        max_d2: 1.0,
                        kind: None,
                        normal_cos: Some(0.9),
                        filter,
                        shape,
                        boundary: false,
                        adaptive: None,
                    };
                    let e = estimate_flux_density(&map, &q, &NoObserver, &mut scratch).x;
                    assert!(
                        (e / exact - 1.0).abs() < 0.35,
                        "{filter:?} {shape:?} at {p}: {e} vs {exact}"
                    );
                    sum += e as f64;
                    count += 1;
                }
            }
            let mean = sum / count as f64;
            assert!(
                (mean / exact as f64 - 1.0).abs() < 0.02,
                "{filter:?}: mean {mean} vs exact {exact}"
            );
        }
    }
}

/// The reference path tracer in the same furnace: next-event estimation toward the point light
/// plus Russian roulette must give L = 1 (ρ = 0.5) and L = 4 (ρ = 0.8).
#[test]
fn path_tracer_furnace_with_a_point_light() {
    for (rho, expected) in [(0.5, 1.0), (0.8, 4.0)] {
        let world = World::new(furnace_scene(rho, std::f32::consts::PI));
        let opts = RenderOptions {
            width: 16,
            height: 16,
            spp: 16,
            component: Component::All,
        };
        let mut stats = photon_core::render::RenderStats::default();
        let img = photon_core::integrator::path_tracer::path_trace(
            &world,
            &opts,
            3,
            &NoProgress,
            &mut stats,
        );
        assert_eq!(stats.nan_count, 0);
        let m = img.mean();
        assert!(
            (m / expected - 1.0).abs() < 0.03,
            "ρ {rho}: mean {m}, expected {expected}"
        );
    }
}

/// A closed sphere glowing with radiance Le on its inside, albedo ρ: L = Le / (1 − ρ)
/// everywhere. Light arrives both by shadow rays to the sphere and by BSDF-sampled rays hitting
/// it, so this checks that multiple importance sampling counts it exactly once.
#[test]
fn path_tracer_emissive_furnace_counts_light_once() {
    let mut scene = furnace_scene(0.5, 0.0);
    scene.lights.clear();
    scene.shapes[0].emission = Some(photon_core::texture::Colour::Constant(Rgb::splat(1.0)));
    let world = World::new(scene);
    let opts = RenderOptions {
        width: 16,
        height: 16,
        spp: 16,
        component: Component::All,
    };
    let mut stats = photon_core::render::RenderStats::default();
    let img =
        photon_core::integrator::path_tracer::path_trace(&world, &opts, 5, &NoProgress, &mut stats);
    let m = img.mean();
    assert!((m / 2.0 - 1.0).abs() < 0.02, "mean {m}, expected 2");
}

/// The emissive furnace filled with a medium that scatters without absorbing (albedo 1,
/// forward Henyey–Greenstein, one mean free path to the wall), seen from inside it:
/// the radiance is Le / (1 − ρ) everywhere, as without the medium — scattering only moves
/// light between directions of a field that is already the same in all of them. Both the
/// path tracer and the photon mapper must give it, and the photon pass must lose no power:
/// each emitted unit reaches the walls 1 / (1 − ρ) times on average (the medium only delays
/// it), so the stored surface power is Φ / (1 − ρ) up to Russian roulette's variance.
#[test]
fn a_non_absorbing_medium_keeps_the_furnace_at_its_radiance() {
    use photon_core::medium::{Medium, Phase};
    let rho = 0.5;
    let mut scene = furnace_scene(rho, 0.0);
    scene.lights.clear();
    scene.shapes[0].emission = Some(photon_core::texture::Colour::Constant(Rgb::splat(1.0)));
    scene.media.push(Medium {
        name: "fog".into(),
        sigma_t: Rgb::splat(1.0),
        albedo: Rgb::ONE,
        phase: Phase::HenyeyGreenstein { g: 0.5 },
    });
    scene.shapes[0].interior = Some(0);
    scene.shapes[0].exterior = Some(0);
    scene.camera.medium = Some(0);
    scene.settings.global_photons = 400_000;
    scene.settings.volume_lookup_radius = Some(0.3);
    let expected = 1.0 / (1.0 - rho as f64);
    let world = World::new(scene);
    assert!(world.has_media);
    let opts = RenderOptions {
        width: 16,
        height: 16,
        spp: 16,
        component: Component::All,
    };
    let mut st = RenderStats::default();
    let pt =
        photon_core::integrator::path_tracer::path_trace(&world, &opts, 5, &NoProgress, &mut st)
            .mean();
    let (img, st) = render(&world, &opts, &NoObserver, &NoProgress);
    assert_eq!(st.nan_count, 0);
    let pm = img.mean();
    // The photon pass: surface power per emitted path against the light's power / (1 − ρ).
    let maps = photon_core::integrator::photon_mapper::photon_pass(
        &world,
        &NoObserver,
        &NoProgress,
        &mut RenderStats::default(),
    );
    let g = maps.global.as_ref().unwrap();
    let stored: f64 = g
        .parts
        .iter()
        .flat_map(|p| p.tree.iter())
        .map(|ph| ph.power().x as f64)
        .sum::<f64>()
        * g.power_scale as f64;
    let phi = world.lights.total_power.x as f64;
    let volume = maps.volume.as_ref().map_or(0, |v| v.len());
    println!(
        "furnace in fog: path tracer {pt:.4}, photon map {pm:.4} (expected {expected}); \
         surface power stored {:.4} of Φ/(1−ρ); {volume} volume photons",
        stored / (phi / (1.0 - rho as f64))
    );
    assert!(volume > 0);
    assert!((pt / expected - 1.0).abs() < 0.02, "path tracer {pt}");
    assert!((pm / expected - 1.0).abs() < 0.03, "photon map {pm}");
    assert!(
        (stored / (phi / (1.0 - rho as f64)) - 1.0).abs() < 0.01,
        "stored {stored}"
    );
}

/// Adaptive photon tracing in the closed-sphere furnace: the camera sees a cap of the sphere
/// only, the chain keeps to paths whose photons land there and stores only those, and the
/// chain's normalisation (visible share of the uniform chain over its steps) must still give
/// L = 1 — the light's power stays exact.
#[test]
fn adaptive_tracing_keeps_the_furnace_at_one() {
    use photon_core::scene::PhotonTracing;
    let mut scene = furnace_scene(0.5, std::f32::consts::PI);
    scene.settings.photon_tracing = PhotonTracing::Adaptive;
    let world = World::new(scene);
    let opts = RenderOptions {
        width: 32,
        height: 32,
        spp: 4,
        component: Component::Indirect,
    };
    let (img, stats) = render(&world, &opts, &NoObserver, &NoProgress);
    assert_eq!(stats.nan_count, 0);
    let t = &stats.tracing[0];
    let chain = t
        .chain
        .as_ref()
        .expect("the global map was traced by the chain");
    // The cap is a small part of the sphere, and half the paths end at their first bounce.
    let f = chain.visible_fraction();
    assert!(f > 0.02 && f < 0.5, "visible fraction {f}");
    // Fresh tails share their first photons with the path before: the image below checks
    // that those are counted once per step, neither dropped nor stored twice.
    assert!(
        chain.tails > 0 && chain.tails_accepted > 0,
        "the chain tried fresh tails: {chain:?}"
    );
    assert_eq!(
        t.visible_share,
        Some(1.0),
        "only photons the camera reads are stored"
    );
    let mean = img.mean();
    assert!(
        (mean - 0.5).abs() < 0.02,
        "indirect {mean}, expected 0.5 within 4 %"
    );
}

/// SPPM with adaptive photon tracing in the furnace: every pass's chain keeps to the photons
/// that pass's visible points gather, and the image converges to L = 1, its error falling
/// pass after pass (checked over blocks of passes, which per-pass noise cannot reorder).
#[test]
fn sppm_with_adaptive_tracing_converges_in_the_furnace() {
    use photon_core::integrator::sppm::render_sppm;
    use photon_core::scene::PhotonTracing;
    let mut scene = furnace_scene(0.5, std::f32::consts::PI);
    scene.settings.global_photons = 20_000;
    scene.settings.sppm_passes = 16;
    scene.settings.photon_tracing = PhotonTracing::Adaptive;
    let world = World::new(scene);
    let opts = RenderOptions {
        width: 24,
        height: 24,
        spp: 1,
        component: Component::All,
    };
    let mut err = Vec::new();
    let mut st = RenderStats::default();
    let (img, sp) = render_sppm(&world, &opts, &NoObserver, &NoProgress, &mut st, |_, im| {
        let e: f64 = im
            .data
            .iter()
            .map(|c| ((c.x - 1.0) as f64).powi(2))
            .sum::<f64>()
            / im.data.len() as f64;
        err.push(e);
        true
    });
    assert_eq!(sp.chain.len(), 16, "every pass ran the chain");
    let mean = img.mean();
    assert!(
        (mean - 1.0).abs() < 0.03,
        "SPPM adaptive furnace mean {mean}"
    );
    let block = |i: usize| err[i..i + 4].iter().sum::<f64>();
    assert!(
        block(0) > block(4) && block(4) > block(8) && block(8) > block(12),
        "the error falls: {err:?}"
    );
}

/// The uniformly lit plane, traced: a directional light of irradiance E straight down onto a
/// 10 × 10 plane alone in the scene (what it reflects leaves for good, so every photon stored
/// is direct). Adaptive
/// tracing is told the camera reads only nine small discs of it (4 % of the light's beam), so
/// its chain keeps to the paths that land there; the irradiance each disc's estimate gives
/// must still be E — the chain's normalisation, not the share of paths, sets the power.
#[test]
fn adaptive_tracing_keeps_the_uniformly_lit_planes_irradiance() {
    use photon_core::photon::map::build_photon_maps_from;
    use photon_core::photon::visible::{Visible, VisibleRegions, VisibleSet};
    use photon_core::scene::{PhotonTracing, TriMesh};
    let e = 3.0f32;
    let mut scene = furnace_scene(0.5, 1.0);
    scene.shapes = vec![Shape {
        name: "plane".into(),
        geometry: ShapeGeometry::Mesh(TriMesh {
            positions: vec![
                Vec3::new(-5.0, 0.0, -5.0),
                Vec3::new(5.0, 0.0, -5.0),
                Vec3::new(5.0, 0.0, 5.0),
                Vec3::new(-5.0, 0.0, 5.0),
            ],
            normals: None,
            uvs: None,
            indices: vec![[0, 2, 1], [0, 3, 2]],
        }),
        bsdf: 0,
        emission: None,
        interior: None,
        exterior: None,
    }];
    scene.lights = vec![Light::Directional {
        direction: -Vec3::Y,
        irradiance: Rgb::splat(e),
    }];
    scene.settings.global_photons = 60_000;
    scene.settings.photon_tracing = PhotonTracing::Adaptive;
    let world = World::new(scene);
    let centres: Vec<Vec3> = (0..9)
        .map(|i| {
            Vec3::new(
                -3.0 + 3.0 * (i % 3) as f32,
                0.0,
                -3.0 + 3.0 * (i / 3) as f32,
            )
        })
        .collect();
    let balls: Vec<(Vec3, f32)> = centres.iter().map(|&c| (c, 0.6)).collect();
    let sight = VisibleRegions {
        global: Visible {
            surface: VisibleSet::new(&balls),
            volume: None,
            reads_direct: true,
            chain_size: None,
        },
        caustic: Visible::default(),
    };
    let maps = build_photon_maps_from(
        &world,
        &world.scene.settings,
        0,
        Some(&sight),
        &NoObserver,
        &|_, _| {},
    );
    let map = maps.global.expect("a global map");
    let chain = map.chain.as_ref().expect("traced by the chain");
    assert!(
        chain.visible_fraction() < 0.1,
        "{}",
        chain.visible_fraction()
    );
    assert_eq!(map.visible_share, Some(1.0));
    let mut scratch = NearestPhotons::new(400);
    let mut sum = 0.0;
    for &c in &centres {
        let q = GatherQuery {
            p: c,
            n: Vec3::Y,
            wo: Vec3::Y,
            k: 400,
            max_d2: 0.25,
            kind: None,
            normal_cos: None,
            filter: FilterKind::None,
            shape: GatherShape::Sphere,
            boundary: false,
            adaptive: None,
        };
        let got = estimate_flux_density(&map, &q, &NoObserver, &mut scratch).x;
        // 400 photons: about 5 % noise per disc (more where the chain repeats a path).
        assert!((got / e - 1.0).abs() < 0.2, "at {c}: {got} vs {e}");
        sum += got;
    }
    let mean = sum / 9.0;
    assert!((mean / e - 1.0).abs() < 0.05, "mean {mean} vs {e}");
}

/// What the debugger replays is the pass itself: chain 0's decisions during a real (observed)
/// photon pass are, one for one, those `replay_chain` makes alone; and observing changes
/// nothing (the observed pass's map is the unobserved one's).
#[test]
fn the_replayed_chain_is_the_passs_chain_zero() {
    use photon_core::integrator::photon_mapper::{photon_pass, visible_regions};
    use photon_core::photon::chain::{ChainStep, replay_chain};
    use photon_core::scene::PhotonTracing;
    use std::sync::Mutex;
    #[derive(Default)]
    struct Chain0(Mutex<Vec<ChainStep>>);
    impl photon_core::observe::Observer for Chain0 {
        fn chain_step(&self, map: MapKind, s: &ChainStep) {
            if map == MapKind::Global && s.chain == 0 {
                self.0.lock().unwrap().push(*s);
            }
        }
    }
    let mut scene = furnace_scene(0.5, std::f32::consts::PI);
    scene.settings.global_photons = 20_000;
    scene.settings.photon_tracing = PhotonTracing::Adaptive;
    let world = World::new(scene);
    let seen = Chain0::default();
    let observed = photon_pass(&world, &seen, &NoProgress, &mut RenderStats::default());
    let plain = photon_pass(
        &world,
        &NoObserver,
        &NoProgress,
        &mut RenderStats::default(),
    );
    let (a, b) = (observed.global.unwrap(), plain.global.unwrap());
    assert_eq!(a.len(), b.len());
    assert_eq!(a.power_scale, b.power_scale);
    let pass = seen.0.into_inner().unwrap();
    assert!(pass.len() > 50, "{} proposals of chain 0", pass.len());
    let replayed = Chain0::default();
    let visible = visible_regions(&world);
    let n = pass.last().unwrap().path - (1 << 40) + 1;
    replay_chain(
        &world,
        (
            MapKind::Global,
            a.chain.as_ref().expect("the pass ran chains"),
        ),
        &world.scene.settings,
        &visible.global,
        n,
        &replayed,
    );
    assert_eq!(replayed.0.into_inner().unwrap(), pass);
}
