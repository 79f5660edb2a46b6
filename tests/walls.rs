//! No light through walls: the gather's visibility test (`estimate::sight`).
//!
//! Two rooms share one floor and one ceiling that run on beneath a closed dividing wall; only
//! the left room has a light. The right room then receives no light at all, exactly, and every
//! photon mapper's gather sphere beside the wall reaches the left room's photons. With the
//! test the right room must render black; without it, the wall's feet glow (which shows the
//! scene does test what it claims). A second test checks the test's short cuts (which surfaces
//! it tests sight lines against) against the whole scene's BVH, line by line.

use glam::Vec3;
use photon_core::World;
use photon_core::estimate::GatherQuery;
use photon_core::estimate::sight::{Blockers, Sight, sight_line};
use photon_core::geometry::{Ray, offset_ray_origin};
use photon_core::integrator::photon_mapper::render;
use photon_core::math::{Rgb, Rng, luminance, sample_uniform_sphere};
use photon_core::observe::NoObserver;
use photon_core::photon::{PathKind, Photon};
use photon_core::render::{NoProgress, RenderOptions};
use photon_core::scene::Component;
use std::path::Path;

/// Two rooms, x in [-2, 0] (lit) and [0, 2] (dark), 2 high, 2 deep; the camera in the dark one
/// looks at the wall. `$vis` switches the visibility test.
const TWO_ROOMS: &str = r#"<scene version="3.0.0">
    <default name="vis" value="true"/>
    <integrator type="photon_mapper">
        <integer name="global_photons" value="40000"/>
        <boolean name="visibility_test" value="$vis"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="80"/>
        <transform name="to_world"><lookat origin="1.9, 1, 0" target="0, 0.8, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="2"/></sampler>
        <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="30"/></film>
    </sensor>
    <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8"/></bsdf>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.3" y="0.3"/><rotate x="1" angle="90"/><translate x="-1" y="1.99"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="2" y="1"/><rotate x="1" angle="-90"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="2" y="1"/><rotate x="1" angle="90"/><translate y="2"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="2" y="1"/><translate y="1" z="-1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="2" y="1"/><rotate y="1" angle="180"/><translate y="1" z="1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1" y="1"/><rotate y="1" angle="90"/><translate x="-2" y="1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1" y="1"/><rotate y="1" angle="-90"/><translate x="2" y="1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale x="0.04" y="1" z="1"/><translate y="1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.3" y="0.25" z="0.5"/><float name="radius" value="0.25"/>
        <ref id="white"/>
    </shape>
</scene>"#;

fn two_rooms(vis: bool) -> World {
    let defines = [("vis".to_string(), vis.to_string())];
    let scene = photon_scene::load_str(TWO_ROOMS, "two-rooms.xml", Path::new("."), &defines)
        .expect("the two rooms load");
    World::new(scene)
}

fn render_sum(world: &World) -> (f32, f32) {
    let (w, h) = (world.scene.film.width, world.scene.film.height);
    let opts = RenderOptions {
        width: w,
        height: h,
        spp: world.scene.spp,
        component: Component::All,
    };
    let (img, stats) = render(world, &opts, &NoObserver, &NoProgress);
    assert_eq!(stats.nan_count, 0);
    let lum: Vec<f32> = img.data.iter().map(|&c| luminance(c)).collect();
    (
        lum.iter().sum::<f32>() / lum.len() as f32,
        lum.iter().fold(0.0, |a: f32, &b| a.max(b)),
    )
}

#[test]
fn no_light_reaches_the_closed_room() {
    let (mean_on, max_on) = render_sum(&two_rooms(true));
    let (mean_off, max_off) = render_sum(&two_rooms(false));
    println!(
        "dark room: mean {mean_on:e} (max {max_on:e}) with the test, {mean_off:e} (max {max_off:e}) without"
    );
    // Without the test the wall's feet glow: the scene does reach the leak.
    assert!(
        mean_off > 1e-3 && max_off > 0.05,
        "no leak to stop: {mean_off} {max_off}"
    );
    // With it, nothing of the lit room counts: the dark room is black.
    assert_eq!(max_on, 0.0, "light leaked through the wall");
}

/// Every sight line the test draws, judged by its own short list of blockers, against the
/// same line traced through the whole scene (leaving out only the shaded point's own plane,
/// which the test leaves out by design). Photons and shading points are hits of random rays
/// from inside both rooms, with the photon pass's rule for the side a photon is stored on.
#[test]
fn blockers_agree_with_the_whole_scene() {
    let world = two_rooms(true);
    let g = &world.geometry;
    let mut rng = Rng::stream(7, 0, 0);
    // Front hits of random rays from random points within `r` of `c` inside the rooms:
    // (point, geometric normal, shading normal), as a photon or an eye ray would find them.
    let inside = |o: Vec3| {
        o.x.abs() > 0.045
            && o.x.abs() < 1.99
            && o.y > 0.01
            && o.y < 1.99
            && o.z.abs() < 0.99
            && o.distance(Vec3::new(0.3, 0.25, 0.5)) > 0.26
    };
    let hit = |rng: &mut Rng, c: Vec3, r: f32| loop {
        let u = sample_uniform_sphere(glam::Vec2::new(rng.next_f32(), rng.next_f32()));
        let o = c + u * r * rng.next_f32().cbrt();
        if !inside(o) {
            continue;
        }
        let d = sample_uniform_sphere(glam::Vec2::new(rng.next_f32(), rng.next_f32()));
        if let Some(h) = g.intersect(&Ray::new(o, d))
            && h.ng.dot(d) < 0.0
        {
            return (h.p, h.ng, h.ns);
        }
    };
    let (mut judged, mut hidden) = (0, 0);
    for _ in 0..300 {
        let (p, ng, n) = hit(&mut rng, Vec3::new(0.0, 1.0, 0.0), 2.5);
        let r = 0.05 + rng.next_f32() * 0.4;
        let q = GatherQuery {
            p,
            n,
            wo: n,
            k: 1,
            max_d2: r * r,
            kind: None,
            normal_cos: None,
            filter: photon_core::scene::FilterKind::None,
            shape: photon_core::scene::GatherShape::Sphere,
            boundary: false,
            adaptive: None,
        };
        let blockers = Blockers::near(Sight { geometry: g, ng }, &q, r);
        for _ in 0..60 {
            let (x, _, nx) = hit(&mut rng, p, r);
            if x.distance(p) > r {
                continue;
            }
            let ph = Photon::new(x, Rgb::ONE, nx, nx, PathKind::Indirect, 1);
            let (a, b) = sight_line(&q, &ph);
            let truth = crossed(&world, a, b, p, ng);
            assert_eq!(
                !blockers.sees(g, &q, &ph),
                truth,
                "point {p} (normal {n}) to photon {x} (normal {nx}): {} blockers",
                blockers.len()
            );
            judged += 1;
            hidden += truth as u32;
        }
    }
    println!("{judged} sight lines, {hidden} hidden");
    assert!(
        judged > 2000 && hidden > 50,
        "too few lines or none hidden: {judged} {hidden}"
    );
}

/// True if a surface other than the plane through `p` with normal `ng` crosses segment a–b.
fn crossed(world: &World, a: Vec3, b: Vec3, p: Vec3, ng: Vec3) -> bool {
    let g = &world.geometry;
    let (mut from, len) = (a, a.distance(b));
    let dir = (b - a) / len;
    let mut left = len;
    while left > 0.0 {
        let Some(h) = g.intersect(&Ray {
            origin: from,
            dir,
            t_max: left,
        }) else {
            return false;
        };
        let own = (h.p - p).dot(ng).abs() < 1e-4 && h.ng.dot(ng).abs() > 1.0 - 1e-5;
        if !own {
            return true;
        }
        from = offset_ray_origin(
            h.p,
            if dir.dot(h.ng) > 0.0 { h.ng } else { -h.ng },
            g.scene_scale(),
        );
        left = len - from.distance(a);
    }
    false
}

/// What the camera sees respects the walls: in the two rooms, none of the lit room's photons
/// lies where an estimate of the dark room would read it unhidden — though the gather balls
/// beside the wall reach through it (without the visibility test the same balls take some).
/// So adaptive tracing finds (all but) no visible path there, and the dark room stays black.
#[test]
fn what_the_camera_sees_stops_at_the_wall() {
    use photon_core::integrator::photon_mapper::photon_pass_measured;
    use photon_core::render::RenderStats;
    use photon_core::scene::PhotonTracing;
    let share = |vis: bool| {
        let world = two_rooms(vis);
        let mut st = RenderStats::default();
        let maps = photon_pass_measured(&world, &NoObserver, &NoProgress, &mut st, true);
        maps.global.unwrap().visible_share.unwrap()
    };
    // A photon in the very corner of the wall and the back wall can slip past a sight line
    // from the corner's other side (the test's own rounding, as in the render); otherwise none.
    let (with, without) = (share(true), share(false));
    eprintln!(
        "share of lit-room photons seen from the dark room: {with} with the test, {without} without"
    );
    assert!(
        with < 1e-4,
        "lit-room photons seen from the dark room: {with}"
    );
    assert!(
        without > 100.0 * with.max(1e-5),
        "the balls reach through the wall: {without}"
    );
    let mut world = two_rooms(true);
    let mut scene = world.scene.clone();
    scene.settings.photon_tracing = PhotonTracing::Adaptive;
    world = World::new(scene);
    let opts = RenderOptions {
        width: 40,
        height: 30,
        spp: 2,
        component: Component::Indirect,
    };
    let (img, st) = render(&world, &opts, &NoObserver, &NoProgress);
    let chain = st.tracing[0].chain.as_ref().expect("traced by the chain");
    assert!(
        chain.visible_fraction() < 1e-3,
        "{}",
        chain.visible_fraction()
    );
    let mean = img.mean();
    assert!(mean < 1e-4, "the dark room stays (all but) black: {mean}");
}

/// A wall that hides photons hides the floor they lie on too: beside the two rooms' wall an
/// evenly lit floor must read what it reads in the open. The gather disc of a point beside
/// the wall reaches under it into the next room, whose photons are hidden; dividing the near
/// side's photons by the whole disc read the floor within a third of a radius of it 0.58 of its value.
/// The estimate divides by the part of the disc its counted photons cover instead.
#[test]
fn an_evenly_lit_floor_reads_the_same_beside_the_wall() {
    use photon_core::bsdf::Bsdf;
    use photon_core::estimate::reuse::GatherCache;
    use photon_core::estimate::sight::{Walls, estimate_radiance_in_sight};
    use photon_core::kdtree::NearestPhotons;
    use photon_core::photon::{MapKind, PhotonMap};
    let world = two_rooms(true);
    let mut rng = Rng::stream(21, 22, 23);
    // 20 000 photons on the floor of both rooms, none under the wall (|x| < 0.04): with
    // k = 120 the gather radius is about 0.12, wider than the wall.
    let (n, area) = (20_000usize, 4.0 * 2.0 - 0.08 * 2.0);
    let mut photons = Vec::with_capacity(n);
    while photons.len() < n {
        let p = Vec3::new(rng.next_f32() * 4.0 - 2.0, 0.0, rng.next_f32() * 2.0 - 1.0);
        if p.x.abs() > 0.04 {
            photons.push(Photon::new(
                p,
                Rgb::ONE,
                Vec3::Y,
                Vec3::Y,
                PathKind::Indirect,
                1,
            ));
        }
    }
    let map = PhotonMap::of_photons(MapKind::Global, photons, 1);
    let bsdf = Bsdf::diffuse(Rgb::splat(0.8));
    // L = f_r E = (0.8 / π) (n / area).
    let exact = 0.8 / std::f32::consts::PI * n as f32 / area;
    let settings = &world.scene.settings;
    let mean_at = |x: f32| {
        let mut sum = 0.0;
        let mut near = Vec::new();
        for i in 0..60 {
            let p = Vec3::new(x, 0.0, -0.6 + i as f32 * 0.02);
            let q = GatherQuery::with_settings(settings, p, Vec3::Y, Vec3::Y, None, 1.0);
            let walls = Walls {
                sight: Sight {
                    geometry: &world.geometry,
                    ng: Vec3::Y,
                },
                near: &mut near,
            };
            let mut scratch = NearestPhotons::new(q.k);
            let v = estimate_radiance_in_sight(
                Some(walls),
                &map,
                &bsdf,
                &q,
                &NoObserver,
                &mut scratch,
                &mut 0.0,
                &mut GatherCache::new(),
            );
            sum += luminance(v);
        }
        sum / 60.0 / exact
    };
    let open = mean_at(1.0);
    assert!((open - 1.0).abs() < 0.06, "the open floor reads {open}");
    // Within a third of a gather radius of the wall's face (x = 0.04).
    let beside = (mean_at(0.045) + mean_at(0.06) + mean_at(0.08)) / 3.0;
    eprintln!("evenly lit floor over the exact value: open {open:.3}, beside the wall {beside:.3}");
    assert!(
        (beside - 1.0).abs() < 0.06,
        "beside the wall the floor reads {beside} of its value"
    );
}
