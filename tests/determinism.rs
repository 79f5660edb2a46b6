//! Same seed, same image: bit for bit, whatever the number of threads.

mod common;
use common::*;

fn render(out: &std::path::Path, threads: &str, seed: &str) -> Vec<u8> {
    photon_ok(&[
        "render",
        "-o",
        s(out),
        "--size",
        "40x32",
        "--spp",
        "3",
        "--photons",
        "30000",
        "--caustic-photons",
        "10000",
        "--threads",
        threads,
        "--seed",
        seed,
    ]);
    std::fs::read(out).unwrap()
}

#[test]
fn same_seed_same_exr_for_one_and_two_threads() {
    let d = tmp("det");
    let a = render(&d.join("a.exr"), "1", "7");
    let b = render(&d.join("b.exr"), "2", "7");
    let c = render(&d.join("c.exr"), "3", "7");
    assert!(a == b && b == c, "images differ between thread counts");
    let other = render(&d.join("d.exr"), "2", "8");
    assert_ne!(a, other, "a different seed must give a different image");
}

#[test]
fn gaussian_filter_and_phong_are_deterministic_too() {
    // The Gaussian pixel filter splats across tile borders; tiles are merged in a fixed order.
    let d = tmp("det-phong");
    let run = |name: &str, threads: &str| {
        let out = d.join(name);
        photon_ok(&[
            "render",
            "scenes/phong.xml",
            "-o",
            s(&out),
            "--size",
            "40x40",
            "--spp",
            "2",
            "--photons",
            "20000",
            "--threads",
            threads,
        ]);
        std::fs::read(out).unwrap()
    };
    assert!(
        run("a.exr", "1") == run("b.exr", "2"),
        "phong scene differs between thread counts"
    );
}

/// Final gathering, the disc, the boundary correction and SPPM keep the promise too.
#[test]
fn image_quality_modes_are_deterministic() {
    let d = tmp("det-quality");
    let run = |name: &str, threads: &str, extra: &[&str]| {
        let out = d.join(name);
        let mut a = vec![
            "render",
            "-o",
            s(&out),
            "--size",
            "32x24",
            "--spp",
            "2",
            "--photons",
            "20000",
            "--threads",
            threads,
        ];
        a.extend_from_slice(extra);
        photon_ok(&a);
        std::fs::read(&out).unwrap()
    };
    for (i, extra) in [
        &[
            "--final-gather",
            "8",
            "--gather",
            "disc",
            "--boundary-correction",
            "on",
        ][..],
        &["--sppm", "3"][..],
    ]
    .iter()
    .enumerate()
    {
        let a = run(&format!("{i}-1.exr"), "1", extra);
        let b = run(&format!("{i}-2.exr"), "2", extra);
        assert!(a == b, "{extra:?}: images differ between 1 and 2 threads");
    }
}

/// Media too: free flights, volume photons and ray marching are drawn from the same
/// per-path and per-pixel streams, so both media scenes (haze with an area light; a spot
/// through glass, with a volume caustic map) are bit-identical for 1 and 2 threads, for the
/// photon mapper and the path tracer.
#[test]
fn media_scenes_are_deterministic() {
    let d = tmp("det-media");
    for scene in ["scenes/smoke-cornell.xml", "scenes/volume-caustic.xml"] {
        for command in ["render", "reference"] {
            let run = |name: &str, threads: &str| {
                let out = d.join(name);
                let mut args = vec![
                    command,
                    scene,
                    "-o",
                    s(&out),
                    "--size",
                    "32x32",
                    "--spp",
                    "2",
                    "--threads",
                    threads,
                ];
                if command == "render" {
                    args.extend(["--photons", "20000", "--caustic-photons", "20000"]);
                }
                photon_ok(&args);
                std::fs::read(out).unwrap()
            };
            assert!(
                run("a.exr", "1") == run("b.exr", "2"),
                "{command} {scene} differs between thread counts"
            );
        }
    }
}

/// `benches/media.rs` compares the renderer with and without its media code on scenes without
/// media; that only measures the price of media support if both do the same work.
#[test]
fn without_media_the_media_code_changes_nothing() {
    use photon_core::World;
    use photon_core::integrator::photon_mapper::{eye_pass, media_free, photon_pass};
    use photon_core::observe::NoObserver;
    use photon_core::render::{NoProgress, RenderOptions, RenderStats};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let defines = [("photons".to_string(), "20000".to_string())];
    let scene = photon_scene::load_file(&root.join("scenes/cornell-glass.xml"), &defines).unwrap();
    let world = World::new(scene);
    assert!(!world.has_media);
    let opts = RenderOptions {
        width: 32,
        height: 32,
        spp: 2,
        component: photon_core::scene::Component::All,
    };
    let st = &mut RenderStats::default();
    let maps = photon_pass(&world, &NoObserver, &NoProgress, st);
    let free = media_free::photon_pass(&world);
    let a = eye_pass(&world, &maps, &opts, &NoObserver, &NoProgress, st);
    let b = media_free::eye_pass(&world, &free, &opts);
    assert!(a.data == b.data, "the media-free build renders differently");
    assert!(a.mean() > 0.0);
}

/// Every sampler keeps the promise: independent, Halton and Sobol
/// images are bit-identical for 1, 2 and 3 threads — on the default scene (caustic map, glass),
/// with final gathering (its direction arrays), with SPPM (its passes continue one sequence) and
/// in a medium — and the samplers do give different images (the flag takes effect).
#[test]
fn every_sampler_is_deterministic_across_thread_counts() {
    let d = tmp("det-samplers");
    let cases: [&[&str]; 4] = [
        &[],
        &["--final-gather", "8"],
        &["--sppm", "3"],
        &["scenes/smoke-cornell.xml"],
    ];
    for (i, extra) in cases.iter().enumerate() {
        let mut by_sampler = Vec::new();
        for sampler in ["independent", "halton", "sobol"] {
            let run = |threads: &str| {
                let out = d.join(format!("{i}-{sampler}-{threads}.exr"));
                let mut a = vec!["render"];
                a.extend_from_slice(extra);
                a.extend([
                    "-o",
                    s(&out),
                    "--size",
                    "32x24",
                    "--spp",
                    "3",
                    "--photons",
                    "20000",
                    "--caustic-photons",
                    "10000",
                    "--sampler",
                    sampler,
                    "--threads",
                    threads,
                ]);
                photon_ok(&a);
                std::fs::read(&out).unwrap()
            };
            let one = run("1");
            assert!(
                one == run("2"),
                "{sampler} {extra:?}: 1 and 2 threads differ"
            );
            assert!(
                one == run("3"),
                "{sampler} {extra:?}: 1 and 3 threads differ"
            );
            by_sampler.push(one);
        }
        assert!(
            by_sampler[0] != by_sampler[1] && by_sampler[1] != by_sampler[2],
            "{extra:?}: the samplers gave the same image"
        );
    }
}

/// Adaptive photon tracing's chains have fixed seeds and run in rounds of equal steps, merged
/// in chain order: the image is the same for any number of threads, in plain photon mapping
/// (global and caustic maps) and in SPPM.
#[test]
fn adaptive_photon_tracing_is_deterministic_across_thread_counts() {
    let d = tmp("det-adaptive");
    let run = |name: &str, threads: &str, extra: &[&str]| {
        let out = d.join(name);
        let mut args = vec![
            "render",
            "-o",
            s(&out),
            "--size",
            "32x24",
            "--spp",
            "2",
            "--photons",
            "20000",
            "--caustic-photons",
            "5000",
            "--threads",
            threads,
        ];
        args.extend_from_slice(extra);
        if !args.contains(&"--photon-tracing") {
            args.extend_from_slice(&["--photon-tracing", "adaptive"]);
        }
        photon_ok(&args);
        std::fs::read(out).unwrap()
    };
    let a = run("a.exr", "1", &[]);
    let b = run("b.exr", "2", &[]);
    let c = run("c.exr", "3", &[]);
    assert!(
        a == b && b == c,
        "adaptive images differ between thread counts"
    );
    let u = run("u.exr", "2", &["--photon-tracing", "uniform"]);
    assert_ne!(a, u, "adaptive tracing must change the image");
    let p1 = run("p1.exr", "1", &["--sppm", "3"]);
    let p2 = run("p2.exr", "2", &["--sppm", "3"]);
    assert!(p1 == p2, "adaptive SPPM differs between thread counts");
}
