//! The `photon` command end to end.

mod common;
use common::*;

#[test]
fn render_default_scene_png_and_json() {
    let d = tmp("default");
    let out = d.join("out.png");
    let v = photon_json(&[
        "render",
        "-o",
        s(&out),
        "--size",
        "48x40",
        "--spp",
        "2",
        "--photons",
        "20000",
        "--caustic-photons",
        "5000",
    ]);
    for key in [
        "emit_s",
        "build_s",
        "render_s",
        "total_s",
        "bytes_per_photon",
        "nan_count",
        "width",
        "height",
        "settings",
    ] {
        assert!(v.get(key).is_some(), "missing {key} in {v}");
    }
    assert_eq!(v["width"], 48);
    assert_eq!(v["height"], 40);
    assert_eq!(v["nan_count"], 0);
    assert_eq!(v["bytes_per_photon"], 24);
    assert!(v["photons"]["global"]["stored"].as_u64().unwrap() >= 20000);
    assert_eq!(v["photons"]["caustic"]["built"], true);
    let img = image::open(&out).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (48, 40));
    let mean: f64 = img
        .pixels()
        .map(|p| p[0] as f64 + p[1] as f64 + p[2] as f64)
        .sum::<f64>()
        / (3.0 * 48.0 * 40.0);
    assert!(mean > 30.0 && mean < 200.0, "mean byte value {mean}");
    // Written atomically: nothing but the image is left in the directory.
    let names: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
}

#[test]
fn info_says_what_a_scene_needs() {
    let v = photon_json(&["info", "scenes/cornell-box.xml"]);
    assert_eq!(v["maps"]["global"]["build"], true);
    assert_eq!(v["maps"]["caustic"]["build"], false);
    assert_eq!(v["specular_paths"], false);
    let v = photon_json(&["info", "scenes/cornell-glass.xml"]);
    assert_eq!(v["maps"]["caustic"]["build"], true);
    assert_eq!(v["lights"]["area"], 1);
    assert!(v["photon_memory_bytes"].as_u64().unwrap() == 24 * 500_000);
    let v = photon_json(&["info", "scenes/phong.xml"]);
    assert_eq!(v["lights"]["point"], 1);
    assert_eq!(v["lights"]["spot"], 1);
    assert_eq!(v["bsdfs"]["phong"], 2);
    let text = photon_ok(&["info"]);
    assert!(text.contains("caustic map  built"), "{text}");
}

#[test]
fn diffuse_scene_builds_no_caustic_map() {
    let d = tmp("nocaustic");
    let v = photon_json(&[
        "render",
        "scenes/cornell-box.xml",
        "-o",
        s(&d.join("a.exr")),
        "--size",
        "16x16",
        "--spp",
        "1",
        "--photons",
        "5000",
    ]);
    assert_eq!(v["photons"]["caustic"]["built"], false);
    assert_eq!(v["photons"]["global"]["built"], true);
    // No medium, so no volume data: the render built the global map and nothing else.
    let built: Vec<&String> = v["photons"].as_object().unwrap().keys().collect();
    assert_eq!(built, ["caustic", "global"], "maps reported: {built:?}");
    let info = photon_json(&["info", "scenes/cornell-box.xml"]);
    assert_eq!(info["features"]["media"], false);
    assert!(
        info["features"]["volume_data"]
            .as_str()
            .unwrap()
            .contains("no volume photon map"),
        "{info}"
    );
}

#[test]
fn render_takes_the_image_quality_settings() {
    let d = tmp("quality");
    let out = d.join("a.exr");
    let base = [
        "render",
        "scenes/cornell-box.xml",
        "-o",
        s(&out),
        "--size",
        "16x16",
        "--spp",
        "1",
        "--photons",
        "20000",
    ];
    let mut a = base.to_vec();
    a.extend([
        "--radius",
        "auto",
        "--gather",
        "disc",
        "--final-gather",
        "4",
    ]);
    let v = photon_json(&a);
    let st = &v["settings"];
    assert_eq!(st["auto_radius"], true);
    assert_eq!(st["gather"], "disc");
    assert_eq!(st["final_gather"], 4);
    // 2 √(k A / (π N)) with k 120, N 20 000 and the box's diffuse area of 25.96.
    let expect = 2.0 * (120.0 * 25.96 / (std::f64::consts::PI * 20_000.0)).sqrt();
    let r = st["global_lookup_radius"].as_f64().unwrap();
    assert!(
        (r / expect - 1.0).abs() < 0.01,
        "auto radius {r}, expected {expect}"
    );
    assert_eq!(v["nan_count"], 0);
    for (flag, bad, says) in [
        ("--radius", "big", "allowed: auto, adaptive, or more than 0"),
        ("--gather", "cube", "allowed: sphere, disc"),
        ("--final-gather", "5000", "allowed: 0 to 4096"),
    ] {
        let mut a = base.to_vec();
        a.extend([flag, bad]);
        let o = photon(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(says),
            "{flag} {bad}: {err}"
        );
    }
}

#[test]
fn sweep_measures_error_on_a_mask() {
    let d = tmp("sweep-mask");
    let csv = d.join("c.csv");
    photon_ok(&[
        "sweep",
        "scenes/cornell-glass.xml",
        "--reference",
        "tests/data/refs/cornell-glass.exr",
        "-o",
        s(&csv),
        "--photons",
        "5000",
        "--spp",
        "1",
        "--caustic-photons",
        "0,5000",
        "--caustic-mask",
        "0.05",
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|c| *c == "caustic_rel_mse")
        .expect("masked column");
    for line in text.lines().skip(1) {
        let v: f64 = line.split(',').nth(col).unwrap().parse().unwrap();
        assert!(v > 0.0 && v.is_finite(), "{line}");
    }
    let mask = photon_core::image::Image::read(&d.join("c.caustics.png")).unwrap();
    let lit = mask.data.iter().filter(|c| c.x > 0.5).count();
    assert!(
        lit > 50 && lit < mask.data.len() / 10,
        "{lit} caustic pixels"
    );
    // Both masks at once make no sense and are refused.
    let out = photon(&[
        "sweep",
        "scenes/cornell-glass.xml",
        "--reference",
        "tests/data/refs/cornell-glass.exr",
        "-o",
        s(&csv),
        "--caustic-mask",
        "0.05",
        "--corner-mask",
        "0.3",
    ]);
    assert!(!out.status.success());
}

#[test]
fn info_states_light_samplers_and_recentring() {
    let v = photon_json(&["info", "scenes/phong.xml"]);
    let lights = v["light_sampling"]["lights"].as_array().unwrap();
    assert_eq!(lights.len(), 2, "{v}");
    assert!(
        v["light_sampling"]["photons"]
            .as_str()
            .unwrap()
            .contains("power")
    );
    let spot = lights.iter().find(|l| l["kind"] == "spot").unwrap();
    assert!(
        spot["sampler"]
            .as_str()
            .unwrap()
            .contains("shadow rays only")
    );
    let v = photon_json(&["info", "scenes/cornell-glass.xml"]);
    let area = &v["light_sampling"]["lights"][0];
    assert_eq!(area["kind"], "area");
    assert!(
        area["sampler"]
            .as_str()
            .unwrap()
            .contains("2 triangles, points uniform by area")
    );
    assert!(v["recentred_by"].is_null());
    // The hard case far from the origin says it was moved next to it.
    let v = photon_json(&[
        "info",
        "scenes/hard/cornell-transformed.xml",
        "-D",
        "t=100000",
    ]);
    let by = v["recentred_by"].as_array().expect("recentred");
    assert!((by[0].as_f64().unwrap() - 1e5).abs() < 1e-6, "{v}");
    let text = photon_ok(&["info", "scenes/hard/degenerate-mesh.xml"]);
    assert!(text.contains("4 of zero area never sampled"), "{text}");
}

#[test]
fn bad_input_is_a_located_error_not_a_panic() {
    let d = tmp("bad");
    let scene = d.join("bad.xml");
    std::fs::write(
        &scene,
        "<scene version=\"3.0.0\">\n  <shape type=\"teapot\"/>\n</scene>\n",
    )
    .unwrap();
    let out = photon(&["render", s(&scene), "-o", s(&d.join("x.png"))]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.xml:2:10: unknown shape type 'teapot'"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
    assert!(!d.join("x.png").exists());
    // Refused values are usage errors (exit status 2), found while parsing; what only the
    // run can find (a file, a limit) is a runtime error (1).
    for (args, code) in [
        (vec!["render", "-o", "x.jpg"], 1),
        (vec!["render", "-o", "x.png", "--size", "0x10"], 2),
        (vec!["render", "-o", "x.png", "--filter", "box"], 2),
        (vec!["render", "-o", "x.png", "--component", "glossy"], 2),
        (
            vec!["render", "-o", "x.png", "--normal-exclusion", "maybe"],
            2,
        ),
        (vec!["render", "-o", "x.png", "--spp", "0"], 2),
        (vec!["render", "-o", "x.png", "--threads", "0"], 2),
        (vec!["render", "-o", "x.png", "--photons", "10000000000"], 1),
        (vec!["render", "-o", "x.png", "--memory-limit", "lots"], 2),
        (vec!["render", "-o", "/nonexistent-dir/x.png"], 1),
        (vec!["render", "missing.xml", "-o", "x.png"], 1),
    ] {
        let out = photon(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn components_add_up_to_the_whole() {
    let d = tmp("components");
    // 48 × 48: at 24 × 24 the few pixels that see the light through glass or the mirror make
    // one seed's whole image 5 % off its parts, by noise alone.
    let common = [
        "--size",
        "48x48",
        "--spp",
        "16",
        "--photons",
        "30000",
        "--caustic-photons",
        "10000",
    ];
    let mut means = std::collections::HashMap::new();
    for c in ["all", "direct", "caustic", "indirect", "specular"] {
        let out = d.join(format!("{c}.exr"));
        let mut a = vec!["render", "-o", s(&out), "--component", c];
        a.extend(common);
        photon_ok(&a);
        means.insert(c, photon_core::image::Image::read(&out).unwrap().mean());
    }
    let parts = means["direct"] + means["caustic"] + means["indirect"] + means["specular"];
    assert!((parts / means["all"] - 1.0).abs() < 0.03, "{means:?}");
    for c in ["direct", "caustic", "indirect", "specular"] {
        assert!(means[c] > 0.0, "{c} is black: {means:?}");
    }
}

#[test]
fn a_scene_without_lights_or_shapes_renders_black() {
    let d = tmp("empty");
    let scene = d.join("empty.xml");
    std::fs::write(&scene, "<scene version=\"3.0.0\"><sensor type=\"perspective\"><film type=\"hdrfilm\"><integer name=\"width\" value=\"8\"/><integer name=\"height\" value=\"8\"/></film></sensor></scene>").unwrap();
    let v = photon_json(&["render", s(&scene), "-o", s(&d.join("e.exr"))]);
    assert_eq!(v["photons"]["global"]["built"], false);
    assert_eq!(v["nan_count"], 0);
    let img = photon_core::image::Image::read(&d.join("e.exr")).unwrap();
    assert_eq!(img.mean(), 0.0);
    let info = photon_ok(&["info", s(&scene)]);
    assert!(info.contains("lights       none"), "{info}");
}

#[cfg(feature = "flip")]
#[test]
fn compare_reports_flip_and_writes_its_map() {
    use photon_core::image::Image;
    use photon_core::math::Rgb;
    let d = tmp("flip");
    let grey = Image {
        width: 32,
        height: 32,
        data: vec![Rgb::splat(0.2); 32 * 32],
    };
    let mut spot = grey.clone();
    for y in 12..20 {
        for x in 12..20 {
            spot.data[y * 32 + x] = Rgb::new(1.0, 0.1, 0.1);
        }
    }
    let (g, sp, map) = (d.join("g.exr"), d.join("s.exr"), d.join("flip.png"));
    grey.write(&g).unwrap();
    spot.write(&sp).unwrap();
    let v = photon_json(&["compare", s(&g), s(&g)]);
    assert_eq!(v["flip"].as_f64().unwrap(), 0.0, "identical images: {v}");
    let v = photon_json(&["compare", s(&sp), s(&g), "--flip-map", s(&map)]);
    let f = v["flip"].as_f64().unwrap();
    assert!(f > 0.01 && f < 1.0, "a red square on grey: FLIP {f}");
    let m = Image::read(&map).unwrap();
    let (inside, corner) = (m.get(16, 16), m.get(1, 1));
    assert!(
        inside.element_sum() > 4.0 * corner.element_sum(),
        "the map is bright on the square ({inside}) and dark away from it ({corner})"
    );
    // A black reference: the mean ratio is undefined and says so (null), not a huge number.
    let black = d.join("black.exr");
    Image::new(32, 32).write(&black).unwrap();
    let v = photon_json(&["compare", s(&g), s(&black)]);
    assert!(v["mean_ratio"].is_null(), "{v}");
}

#[test]
fn compare_reports_metrics_masks_and_writes_a_heat_map() {
    use photon_core::image::Image;
    use photon_core::math::Rgb;
    let d = tmp("compare");
    let img = |v: &[f32]| Image {
        width: 2,
        height: 1,
        data: v.iter().map(|x| Rgb::splat(*x)).collect(),
    };
    let (a, r, m) = (d.join("a.exr"), d.join("r.exr"), d.join("m.exr"));
    img(&[0.5, 2.0]).write(&a).unwrap();
    img(&[0.5, 1.0]).write(&r).unwrap();
    img(&[0.0, 1.0]).write(&m).unwrap();
    let heat = d.join("heat.png");
    let v = photon_json(&["compare", s(&a), s(&r), "--heatmap", s(&heat)]);
    // Pixel 2: (2 − 1)² / (1 + 0.01) per channel; pixel 1 exact.
    let expect = (1.0 / 1.01) / 2.0;
    assert!((v["relmse"].as_f64().unwrap() - expect).abs() < 1e-6, "{v}");
    assert!((v["mae"].as_f64().unwrap() - 0.5).abs() < 1e-6);
    assert!((v["max_error"].as_f64().unwrap() - 1.0).abs() < 1e-6);
    assert!((v["mean_ratio"].as_f64().unwrap() - 2.5 / 1.5).abs() < 1e-5);
    let h = Image::read(&heat).unwrap();
    assert_eq!((h.width, h.height), (2, 1));
    assert!(
        h.data[0].max_element() < 0.01 && h.data[1].x > 0.9,
        "black where exact, bright where off"
    );
    // Masked to the second pixel only.
    let v = photon_json(&["compare", s(&a), s(&r), "--mask", s(&m)]);
    assert_eq!(v["pixels"], 1);
    assert!((v["relmse"].as_f64().unwrap() - 1.0 / 1.01).abs() < 1e-6);
    // Different sizes: a clear error, not a panic.
    let small = d.join("small.exr");
    Image::new(1, 1).write(&small).unwrap();
    let out = photon(&["compare", s(&a), s(&small)]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("the reference") && err.contains("is 1x1, the image 2x1"),
        "{err}"
    );
}

#[test]
fn sweep_writes_csv_table_and_plot() {
    let d = tmp("sweep");
    let (csv, table, plot) = (d.join("r.csv"), d.join("r.md"), d.join("p.svg"));
    let v = photon_json(&[
        "sweep",
        "tests/data/scenes/point-spot.xml",
        "--reference",
        "tests/data/refs/point-spot.exr",
        "-o",
        s(&csv),
        "--table",
        s(&table),
        "--plot",
        s(&plot),
        "--photons",
        "5000,20000",
        "--spp",
        "1",
        "--path-tracer-spp",
        "1",
        "--target",
        "10",
    ]);
    assert_eq!(v["runs"], 3);
    // relMSE 10 is reached by the first run of each.
    assert!(v["photon_mapper_s"].as_f64().unwrap() > 0.0);
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("integrator,photons,") && lines[0].contains("total_s,rel_mse"));
    assert_eq!(lines.len(), 4);
    assert!(lines[1].starts_with("photon,5000,1250,") && lines[3].starts_with("path,"));
    let col = lines[0].split(',').position(|c| c == "rel_mse").unwrap();
    let err: Vec<f64> = lines[1..]
        .iter()
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    assert!(err.iter().all(|e| *e > 0.0 && e.is_finite()), "{err:?}");
    assert_eq!(std::fs::read_to_string(&table).unwrap().lines().count(), 5);
    assert!(std::fs::read_to_string(&plot).unwrap().contains("<svg"));
    // The SPPM series is measured after passes 1, 2, 4 and the last, or after every pass.
    for (every, passes) in [(false, vec![1, 2, 4, 5]), (true, vec![1, 2, 3, 4, 5])] {
        let mut args = vec![
            "sweep",
            "tests/data/scenes/point-spot.xml",
            "--reference",
            "tests/data/refs/point-spot.exr",
            "-o",
            s(&csv),
            "--photons",
            "2000",
            "--spp",
            "1",
            "--sppm",
            "5",
        ];
        if every {
            args.push("--every-pass");
        }
        photon_ok(&args);
        let text = std::fs::read_to_string(&csv).unwrap();
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let spp = header.iter().position(|c| *c == "spp").unwrap();
        let got: Vec<u32> = text
            .lines()
            .filter(|l| l.starts_with("sppm,"))
            .map(|l| l.split(',').nth(spp).unwrap().parse().unwrap())
            .collect();
        assert_eq!(got, passes, "--every-pass {every}");
    }
    // A reference of the wrong size is refused before any work.
    let out = photon(&[
        "sweep",
        "tests/data/scenes/point-spot.xml",
        "--reference",
        "tests/data/refs/cornell-box.exr",
        "-o",
        s(&csv),
    ]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("is 256x256 but the scene renders 128x128")
    );
}

/// Limits before work: absurd photon counts and films are refused with the estimate, and a
/// smaller `--memory-limit` refuses what would otherwise render.
#[test]
fn renders_beyond_the_memory_limit_are_refused_before_they_start() {
    let d = tmp("limits");
    let out_png = d.join("x.png");
    let refused = |args: &[&str]| {
        let out = photon(args);
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(!out_png.exists(), "{args:?} wrote an image");
        err
    };
    let o = s(&out_png);
    let err = refused(&["render", "-o", o, "--photons", "10000000000"]);
    assert!(
        err.contains("photons are more than a photon map can index"),
        "{err}"
    );
    assert!(err.contains("the render would need ≈ "), "{err}");
    let err = refused(&["render", "-o", o, "--size", "1000000x1000000"]);
    assert!(
        err.contains("1 000 000 000 000 pixels are more than an image can hold"),
        "{err}"
    );
    let err = refused(&["render", "-o", o, "--memory-limit", "1M"]);
    assert!(
        err.contains("more than the memory limit of 1.0 MiB (as given)"),
        "{err}"
    );
    // The same from the scene file itself, located at the film.
    let scene = d.join("huge.xml");
    std::fs::write(
        &scene,
        "<scene version=\"3.0.0\">\n  <sensor type=\"perspective\">\n    <film type=\"hdrfilm\">\n      <integer name=\"width\" value=\"1000000\"/>\n      <integer name=\"height\" value=\"1000000\"/>\n    </film>\n  </sensor>\n</scene>\n",
    )
    .unwrap();
    let err = refused(&["info", s(&scene)]);
    assert!(
        err.contains("huge.xml:3:5: 1 000 000 000 000 pixels"),
        "{err}"
    );
    // And `info` states the estimate and the limit.
    let v = photon_json(&["info", "scenes/cornell-box.xml", "--memory-limit", "4G"]);
    assert_eq!(v["memory_limit_bytes"], 4u64 << 30);
    assert!(v["render_memory_estimate_bytes"].as_u64().unwrap() > 0);
}

/// A handed-out scene may not read the student's files: mesh paths that leave the scene's
/// folder are refused unless `--allow-outside-paths` is given.
#[test]
fn scenes_may_not_read_files_outside_their_folder() {
    let d = tmp("outside");
    let inner = d.join("scene");
    std::fs::create_dir_all(&inner).unwrap();
    std::fs::write(d.join("tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let scene = inner.join("s.xml");
    let text = |mesh: &str| {
        format!(
            "<scene version=\"3.0.0\">\n  <sensor type=\"perspective\"><film type=\"hdrfilm\"><integer name=\"width\" value=\"8\"/><integer name=\"height\" value=\"8\"/></film></sensor>\n  <shape type=\"obj\"><string name=\"filename\" value=\"{mesh}\"/></shape>\n</scene>\n"
        )
    };
    for mesh in ["../tri.obj", "../../../../../../etc/passwd"] {
        std::fs::write(&scene, text(mesh)).unwrap();
        let out = photon(&["info", s(&scene)]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains("s.xml:3:"), "{err}");
        assert!(
            err.contains(&format!(
                "mesh file '{mesh}' lies outside the scene's folder"
            )),
            "{err}"
        );
        assert!(err.contains("--allow-outside-paths"), "{err}");
    }
    // Allowed, the mesh outside loads.
    std::fs::write(&scene, text("../tri.obj")).unwrap();
    photon_ok(&["info", s(&scene), "--allow-outside-paths"]);
    // A symbolic link inside that points outside is outside too.
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(d.join("tri.obj"), inner.join("link.obj")).unwrap();
        std::fs::write(&scene, text("link.obj")).unwrap();
        let out = photon(&["info", s(&scene)]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("lies outside the scene's folder"), "{err}");
    }
}

/// Outputs never replace the inputs: a render written over its own scene file is refused.
#[test]
fn an_output_may_not_overwrite_the_input() {
    let d = tmp("overwrite");
    let scene = d.join("scene.png");
    std::fs::copy(root().join("scenes/cornell-box.xml"), &scene).unwrap();
    let before = std::fs::read(&scene).unwrap();
    let out = photon(&["render", s(&scene), "-o", s(&scene), "--size", "8x8"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("refusing to overwrite it"), "{err}");
    assert_eq!(std::fs::read(&scene).unwrap(), before);
}

/// A scene with a medium reports its volume maps too: the global and volume maps together hold
/// the photons asked for.
#[test]
fn render_json_reports_the_volume_maps() {
    let d = tmp("volume-json");
    let out = d.join("smoke.exr");
    let mut args: Vec<&str> =
        "render scenes/smoke-cornell.xml --size 16x16 --spp 1 --photons 20000 -o"
            .split(' ')
            .collect();
    args.push(s(&out));
    let v = photon_json(&args);
    let p = &v["photons"];
    assert_eq!(p["volume"]["built"], true, "{p}");
    let (global, volume) = (
        p["global"]["stored"].as_u64().unwrap(),
        p["volume"]["stored"].as_u64().unwrap(),
    );
    assert!(volume > 0 && global + volume >= 20_000, "{p}");
    assert!(p["volume_caustic"].is_object(), "{p}");
}

/// The command line's conventions: a refused value is a usage error (exit status 2) naming
/// what is allowed; `--version` works on every subcommand; with `--json` a usage error is one
/// JSON object too; `--help` documents the exit statuses.
#[test]
fn usage_errors_exit_2_and_name_the_allowed_values() {
    let out = photon(&["render", "-o", "x.png", "--filter", "bogus"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("'bogus'") && err.contains("none, cone, gaussian"),
        "{err}"
    );
    let out = photon(&["render", "-o", "x.png", "--component", "glossy"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("all, direct, caustic, indirect, specular"),
        "{err}"
    );
    // A sweep axis checks each of its values the same way.
    let out = photon(&[
        "sweep",
        "--reference",
        "r.exr",
        "-o",
        "x.csv",
        "--k",
        "10,0",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("1 to 10000"), "{err}");
    for sub in [
        "render",
        "info",
        "reference",
        "compare",
        "check",
        "sweep",
        "view",
        "completions",
    ] {
        let out = photon(&[sub, "--version"]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{sub} --version: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(text.contains(env!("CARGO_PKG_VERSION")), "{sub}: {text}");
    }
    let help = String::from_utf8_lossy(&photon(&["--help"]).stdout).into_owned();
    assert!(
        help.contains("Exit status") && help.contains("3 `photon check`"),
        "{help}"
    );
}

#[test]
fn json_usage_errors_are_one_json_object() {
    for args in [
        vec!["render", "-o", "x.png", "--k", "0", "--json"],
        vec!["render", "--json", "--no-such-flag"],
        vec!["info", "--json", "--filter"],
    ] {
        let out = photon(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        let last = err.lines().last().unwrap_or_default();
        let v: serde_json::Value = serde_json::from_str(last)
            .unwrap_or_else(|e| panic!("{args:?}: the last line is not JSON ({e}): {err}"));
        assert_eq!(v["error"]["kind"], "usage", "{v}");
        assert!(!v["error"]["message"].as_str().unwrap().is_empty(), "{v}");
        assert_eq!(
            err.lines().filter(|l| l.starts_with('{')).count(),
            1,
            "{err}"
        );
    }
}

#[test]
fn completions_generate_for_bash_and_zsh() {
    for shell in ["bash", "zsh"] {
        let out = photon(&["completions", shell]);
        assert!(out.status.success(), "{shell}");
        let text = String::from_utf8_lossy(&out.stdout);
        // Subcommands, flags and the words of an enumerated setting are all offered.
        for word in ["render", "--caustic-photons", "gaussian", "specular"] {
            assert!(text.contains(word), "{shell} completion lacks {word}");
        }
    }
    let out = photon(&["completions", "tcsh"]);
    assert_eq!(out.status.code(), Some(2));
}

/// Another renderer's curve as a spreadsheet saves it — a byte-order mark, quoted cells, CRLF
/// — is read by `sweep --compare-csv` (the app's chart reads it with the same reader).
#[test]
fn sweep_reads_a_compared_csv_with_quotes_and_a_bom() {
    let d = tmp("sweep-bom");
    let other = d.join("other.csv");
    std::fs::write(
        &other,
        "\u{feff}\"renderer\",\"spp\",\"total_s\",\"rel_mse\"\r\n\"mitsuba, path\",1,\"0.001\",\"50\"\r\n\"mitsuba, path\",4,0.002,0.5\r\n",
    )
    .unwrap();
    let csv = d.join("r.csv");
    let sweep = [
        "sweep",
        "tests/data/scenes/point-spot.xml",
        "--reference",
        "tests/data/refs/point-spot.exr",
        "-o",
        s(&csv),
        "--photons",
        "2000",
        "--spp",
        "1",
        "--compare-csv",
        s(&other),
    ];
    let v = photon_json(&[&sweep[..], &["--target", "1"]].concat());
    // Between (1 ms, 50) and (2 ms, 0.5) in log-log: relMSE 1 at 2^(log 50 / log 100) ≈ 1.8 ms.
    let t = v["compare_s"]
        .as_f64()
        .expect("the compared curve reaches relMSE 1");
    assert!(t > 0.001 && t < 0.002, "{v}");
    std::fs::write(&other, "total_s,rel_mse\n\"0.5,0.1\n").unwrap();
    let out = photon(&sweep);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("other.csv:2:"), "{err}");
}

/// Built headless (`--no-default-features`), plain `photon` says how to get the app and how to
/// render without it, and `compare` works without FLIP.
#[cfg(not(feature = "gui"))]
#[test]
fn a_headless_build_says_how_to_get_the_app() {
    let out = photon(&[]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("without the app") && err.contains("photon render"),
        "{err}"
    );
}

#[cfg(not(feature = "flip"))]
#[test]
fn compare_without_flip_reports_the_rest_and_refuses_a_flip_map() {
    let refs = "tests/data/refs/point-spot.exr";
    let v = photon_json(&["compare", refs, refs]);
    assert_eq!(v["relmse"].as_f64(), Some(0.0), "{v}");
    assert!(v["flip"].is_null(), "{v}");
    let d = tmp("noflip");
    let out = photon(&["compare", refs, refs, "--flip-map", s(&d.join("f.png"))]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("`flip` feature"), "{err}");
}
