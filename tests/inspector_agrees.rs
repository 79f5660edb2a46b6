//! The debugger never disagrees with the render: over pixels of every scene in `scenes/` and
//! every mode (plain, each filter, the corner fix off, the disc, boundary correction, final
//! gathering, SPPM, no caustic map, each sampler; media where the scene has them), the pixel
//! inspector's value is the rendered pixel, bit for bit, and its components add up to it.
//!
//! The components are the render's own terms (emission, direct light, each estimate, each
//! final-gather ray, each ray-marching step) times the weights along their camera paths, summed
//! in another order than the render sums them and splatted with the film's weights: they may
//! differ from the pixel by rounding, and are checked to 1e-6 of it.

use photon_core::World;
use photon_core::image::Image;
use photon_core::integrator::photon_mapper::{eye_pass, eye_pass_samples, photon_pass};
use photon_core::integrator::{Integrator, Sppm};
use photon_core::math::{Rgb, Rng};
use photon_core::observe::NoObserver;
use photon_core::render::inspect::{
    EyeSamples, PixelInspection, inspect_pixel, inspect_sppm_pixel,
};
use photon_core::render::{NoProgress, RenderOptions, RenderStats};
use photon_core::sampler::SamplerKind;
use photon_core::scene::{Component, FilterKind, GatherShape, PhotonSettings, Scene};
use std::path::Path;

const W: u32 = 40;
const H: u32 = 30;
const SPP: u32 = 2;

fn scene(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(format!("{name}.xml"));
    let mut s = photon_scene::load_file(&path, &[]).unwrap();
    s.film.width = W;
    s.film.height = H;
    s.spp = SPP;
    s.settings.global_photons = 20_000;
    s.settings.caustic_photons = 5_000;
    s.settings.seed = 11;
    s
}

/// A mode: its name and the change it makes to the scene's settings.
type Mode = (&'static str, Box<dyn Fn(&mut PhotonSettings)>);

/// The modes.
fn modes(media: bool) -> Vec<Mode> {
    let mut v: Vec<Mode> = vec![
        ("plain", Box::new(|_| {})),
        (
            "cone filter",
            Box::new(|s| s.filter = FilterKind::Cone { k: 1.1 }),
        ),
        (
            "gaussian filter",
            Box::new(|s| s.filter = FilterKind::Gaussian),
        ),
        ("corner fix off", Box::new(|s| s.normal_exclusion = false)),
        ("disc", Box::new(|s| s.gather = GatherShape::Disc)),
        (
            "boundary correction",
            Box::new(|s| s.boundary_correction = true),
        ),
        ("no caustic map", Box::new(|s| s.caustic_photons = 0)),
        ("halton", Box::new(|s| s.sampler = SamplerKind::Halton)),
        ("sobol", Box::new(|s| s.sampler = SamplerKind::Sobol)),
    ];
    if !media {
        // Neither follows light through media (both are refused there).
        v.push(("final gathering", Box::new(|s| s.final_gather = 4)));
        v.push(("sppm", Box::new(|s| s.sppm_passes = 3)));
    }
    v
}

/// Pixels to inspect: corners of tiles (where several tiles' films add up) and random ones.
fn pixels(seed: u64) -> Vec<(u32, u32)> {
    let mut rng = Rng::stream(seed, 77, 0);
    let mut v = vec![(0, 0), (15, 15), (16, 16), (W - 1, H - 1)];
    for _ in 0..4 {
        let x = (rng.next_f32() * W as f32) as u32;
        let y = (rng.next_f32() * H as f32) as u32;
        v.push((x.min(W - 1), y.min(H - 1)));
    }
    v
}

/// The largest relative difference, over the channels, between the parts' sum and the value.
fn parts_error(ins: &PixelInspection) -> f64 {
    let sum: Rgb = ins.components.iter().skip(1).map(|(_, v)| *v).sum();
    let mut worst = 0.0f64;
    for (a, b) in sum.to_array().into_iter().zip(ins.value.to_array()) {
        let (a, b) = (a as f64, b as f64);
        let e = (a - b).abs() / b.abs().max(1e-6);
        worst = worst.max(e);
    }
    worst
}

fn pixel(img: &Image, (x, y): (u32, u32)) -> Rgb {
    img.data[(y * img.width + x) as usize]
}

#[test]
fn the_inspector_equals_the_render_for_every_scene_and_mode() {
    let opts = RenderOptions {
        width: W,
        height: H,
        spp: SPP,
        component: Component::All,
    };
    let mut worst = (0.0f64, String::new());
    let mut checked = 0;
    // Every scene in scenes/, by name.
    let mut names: Vec<String> =
        std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes"))
            .unwrap()
            .filter_map(|e| {
                let p = e.unwrap().path();
                (p.extension()? == "xml").then(|| p.file_stem()?.to_str().map(String::from))?
            })
            .collect();
    names.sort();
    assert!(names.len() >= 6, "{names:?}");
    for name in &names {
        let base = scene(name);
        for (mode, change) in modes(base.has_media()) {
            let mut sc = base.clone();
            change(&mut sc.settings);
            let world = World::new(sc);
            let what = format!("{name}, {mode}");
            if world.scene.settings.sppm_passes > 0 {
                let r = Sppm.render(&world, &opts, &NoObserver, &NoProgress);
                let state = r.sppm.expect("SPPM's state");
                for p in pixels(checked) {
                    let ins = inspect_sppm_pixel(&state, W, p).unwrap();
                    assert_eq!(ins.value, pixel(&r.image, p), "{what} {p:?}");
                    let sp = ins.sppm.unwrap();
                    assert_eq!(sp.eye + sp.photon, ins.value, "{what} {p:?}");
                    checked += 1;
                }
                continue;
            }
            let mut st = RenderStats::default();
            let maps = photon_pass(&world, &NoObserver, &NoProgress, &mut st);
            // `photon render`'s image: one pass of SPP samples with the scene's seed.
            let image = eye_pass(&world, &maps, &opts, &NoObserver, &NoProgress, &mut st);
            let samples = EyeSamples::render(&world, SPP);
            for p in pixels(checked) {
                let ins = inspect_pixel(&world, &maps, (W, H), p, &samples);
                assert_eq!(ins.value, pixel(&image, p), "{what} {p:?}");
                assert_eq!(ins.sample_values.len(), SPP as usize);
                let e = parts_error(&ins);
                assert!(e <= 1e-6, "{what} {p:?}: the parts are {e:e} off the value");
                if e > worst.0 {
                    worst = (e, format!("{what} {p:?}"));
                }
                checked += 1;
            }
        }
    }
    println!(
        "{checked} pixels: values bit-identical; parts' largest relative difference {:e} ({})",
        worst.0, worst.1
    );
}

/// The app renders one sample per pixel per pass over the same maps and shows the mean of the
/// passes: the inspector replays that too.
#[test]
fn the_inspector_equals_the_apps_progressive_image() {
    let world = World::new(scene("cornell-glass"));
    let mut st = RenderStats::default();
    let maps = photon_pass(&world, &NoObserver, &NoProgress, &mut st);
    let opts = RenderOptions {
        width: W,
        height: H,
        spp: 1,
        component: Component::All,
    };
    let seed = world.scene.settings.seed.wrapping_add(1);
    let passes = 3;
    // As the worker accumulates: a running sum of the passes' images, then one division.
    let mut sum = Image::new(W, H);
    for pass in 0..passes {
        let img = eye_pass_samples(
            &world,
            &maps,
            &opts,
            seed,
            pass,
            &NoObserver,
            &NoProgress,
            &mut st,
        );
        for (s, v) in sum.data.iter_mut().zip(&img.data) {
            *s += *v;
        }
    }
    let samples = EyeSamples {
        seed,
        spp: 1,
        passes,
    };
    for p in pixels(5) {
        let ins = inspect_pixel(&world, &maps, (W, H), p, &samples);
        assert_eq!(ins.value, pixel(&sum, p) / passes as f32, "{p:?}");
        assert_eq!(ins.sample_values.len(), passes as usize);
        assert!(parts_error(&ins) <= 1e-6);
    }
}
