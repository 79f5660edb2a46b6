//! What real Mitsuba 3 files use, each in a small scene of our own: `<include>` and `<path>`,
//! `<spectrum>` values, the tent filter, a bare conductor, an area emitter by `<ref>`, Mitsuba's
//! own integrators, properties read but not modelled, and textures named for what they are.

use photon_core::bsdf::BsdfKind;
use photon_core::scene::{PixelFilter, Scene};
use photon_scene::spectrum::{Meaning, Spectrum};
use photon_scene::{ErrorKind, LoadError, LoadOptions, load_file_with, load_str};
use std::path::{Path, PathBuf};

const SENSOR: &str = r#"<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>"#;

fn scene(body: &str) -> Result<Scene, LoadError> {
    let text = format!(r#"<scene version="3.0.0">{SENSOR}{body}</scene>"#);
    load_str(&text, "t.xml", Path::new("."), &[])
}

/// A fresh folder with `files` (name, text) written into it.
fn folder(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "photon-mitsuba-files-{name}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    for (file, text) in files {
        let path = d.join(file);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    d
}

/// True if a line of what `s` reads but does not model says `text`.
fn noted(s: &Scene, text: &str) -> bool {
    s.unmodelled.iter().any(|l| l.contains(text))
}

const TRIANGLE_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

#[test]
fn includes_and_search_paths_bring_in_other_files() {
    let d = folder(
        "include",
        &[
            (
                "scene.xml",
                &format!(
                    r#"<scene version="3.0.0"><path value="meshes"/>{SENSOR}<include filename="parts/bsdfs.xml"/><include filename="parts/shapes.xml"/></scene>"#
                ),
            ),
            (
                "parts/bsdfs.xml",
                r#"<scene version="3.0.0"><default name="grey" value="0.25"/><bsdf type="diffuse" id="grey"><float name="reflectance" value="$grey"/></bsdf></scene>"#,
            ),
            (
                "parts/shapes.xml",
                r#"<scene version="3.0.0"><shape type="obj"><string name="filename" value="tri.obj"/><ref id="grey"/></shape></scene>"#,
            ),
            ("meshes/tri.obj", TRIANGLE_OBJ),
        ],
    );
    let s = load_file_with(&d.join("scene.xml"), &LoadOptions::default()).unwrap();
    assert_eq!(
        s.shapes.len(),
        1,
        "the included shape, its mesh found on the <path>"
    );
    let BsdfKind::Diffuse { reflectance } = s.bsdfs[s.shapes[0].bsdf].kind else {
        panic!("{:?}", s.bsdfs)
    };
    assert_eq!(
        reflectance,
        glam::Vec3::splat(0.25),
        "an included <default> applies"
    );
}

#[test]
fn an_included_files_mistakes_name_that_file_and_its_line() {
    let d = folder(
        "include-error",
        &[
            (
                "scene.xml",
                &format!(
                    r#"<scene version="3.0.0">{SENSOR}<include filename="parts/bad.xml"/><include filename="parts/loop.xml"/></scene>"#
                ),
            ),
            (
                "parts/bad.xml",
                "<scene version=\"3.0.0\">\n  <bsdf type=\"diffuse\" id=\"x\">\n    <float name=\"roughness\" value=\"1\"/>\n  </bsdf>\n</scene>",
            ),
            (
                "parts/loop.xml",
                r#"<scene version="3.0.0"><include filename="parts/loop.xml"/></scene>"#,
            ),
        ],
    );
    let e = load_file_with(&d.join("scene.xml"), &LoadOptions::default()).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Cycle, "{e}");
    assert!(e.message.contains("includes itself"), "{e}");
    let d = folder(
        "include-error2",
        &[
            (
                "scene.xml",
                &format!(
                    r#"<scene version="3.0.0">{SENSOR}<include filename="parts/bad.xml"/></scene>"#
                ),
            ),
            (
                "parts/bad.xml",
                "<scene version=\"3.0.0\">\n  <bsdf type=\"diffuse\" id=\"x\">\n    <float name=\"roughness\" value=\"1\"/>\n  </bsdf>\n</scene>",
            ),
        ],
    );
    let e = load_file_with(&d.join("scene.xml"), &LoadOptions::default()).unwrap_err();
    assert!(e.file.ends_with("parts/bad.xml"), "{e}");
    assert_eq!(
        (e.line, e.col, e.kind),
        (3, 5, ErrorKind::UnknownProperty),
        "{e}"
    );
    // A search folder above the scene's own is refused, as a mesh there would be.
    let e = scene(r#"<path value="../elsewhere"/>"#).unwrap_err();
    assert_eq!(e.kind, ErrorKind::OutsidePath, "{e}");
}

#[test]
fn spectra_become_the_colours_mitsuba_gives_them() {
    let ramp = "400:0.3, 500:0.5, 600:0.7, 700:0.2";
    let s = scene(&format!(
        r#"<bsdf type="diffuse" id="a"><spectrum name="reflectance" value="{ramp}"/></bsdf><shape type="sphere"><ref id="a"/><emitter type="area"><spectrum name="radiance" value="{ramp}"/></emitter></shape>"#
    ))
    .unwrap();
    let spectrum = Spectrum::parse(ramp).unwrap();
    let BsdfKind::Diffuse { reflectance } = s.bsdfs[s.shapes[0].bsdf].kind else {
        panic!()
    };
    assert_eq!(reflectance, spectrum.to_rgb(Meaning::Fraction));
    assert_eq!(
        s.shapes[0].emission,
        Some(photon_core::texture::Colour::Constant(
            spectrum.to_rgb(Meaning::Emission)
        ))
    );
    let e = scene(r#"<bsdf type="diffuse" id="a"><spectrum name="reflectance" value="500:0.5, 400:0.2"/></bsdf>"#)
        .unwrap_err();
    assert!(e.message.contains("does not increase"), "{e}");
}

#[test]
fn tent_filters_bare_conductors_and_area_emitters_by_reference_load() {
    let tent = |body: &str| {
        let text = format!(
            r#"<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>{body}</film></sensor></scene>"#
        );
        load_str(&text, "t.xml", Path::new("."), &[])
    };
    assert_eq!(
        tent(r#"<rfilter type="tent"/>"#).unwrap().film.filter,
        PixelFilter::Tent { radius: 1.0 }
    );
    // Mitchell's and Lanczos's filters, their weights integrating to 1 (negative lobes too).
    let mitchell = tent(r#"<rfilter type="mitchell"/>"#).unwrap().film.filter;
    let lanczos = tent(r#"<rfilter type="lanczos"><integer name="lobes" value="2"/></rfilter>"#)
        .unwrap()
        .film
        .filter;
    assert_eq!(
        mitchell,
        PixelFilter::Mitchell {
            b: 1.0 / 3.0,
            c: 1.0 / 3.0
        }
    );
    assert_eq!(lanczos, PixelFilter::Lanczos { lobes: 2 });
    for f in [mitchell, lanczos] {
        let n = 4000;
        let r = f.radius();
        let integral: f32 = (0..n)
            .map(|i| f.eval_1d(-r + (i as f32 + 0.5) / n as f32 * 2.0 * r) * 2.0 * r / n as f32)
            .sum();
        assert!((integral - 1.0).abs() < 0.02, "{f:?}: {integral}");
        assert!(f.eval_1d(r * 0.999).abs() < 0.01 && f.eval_1d(r + 0.1) == 0.0);
    }
    assert!(mitchell.eval_1d(1.5) < 0.0, "Mitchell's negative lobe");
    let e = tent(r#"<rfilter type="tent"><float name="radius" value="0"/></rfilter>"#).unwrap_err();
    assert!(
        e.message.contains("radius") && e.message.contains("(0, 4]"),
        "{e}"
    );
    let s = scene(
        r#"<bsdf type="conductor" id="m"/><emitter type="area" id="glow"><rgb name="radiance" value="2"/></emitter><shape type="sphere"><ref id="m"/><ref id="glow"/></shape>"#,
    )
    .unwrap();
    assert!(matches!(s.bsdfs[s.shapes[0].bsdf].kind, BsdfKind::Mirror));
    assert_eq!(
        s.shapes[0].emission,
        Some(photon_core::texture::Colour::Constant(glam::Vec3::splat(
            2.0
        )))
    );
    assert!(
        s.lights.is_empty(),
        "the area emitter lives on its shape only"
    );
}

#[test]
fn mitsubas_integrators_render_by_photon_mapping_and_say_so() {
    for (integrator, depth) in [
        (
            r#"<integrator type="path"><integer name="max_depth" value="6"/></integrator>"#,
            Some(6),
        ),
        (
            r#"<integrator type="direct"><integer name="emitter_samples" value="4"/></integrator>"#,
            None,
        ),
        (r#"<integrator type="volpath"/>"#, None),
        (
            r#"<integrator type="moment"><integrator type="ptracer"><integer name="max_depth" value="3"/><integer name="samples_per_pass" value="8"/></integrator></integrator>"#,
            Some(3),
        ),
    ] {
        let s = scene(integrator).unwrap();
        assert_eq!(s.settings.max_depth, depth, "{integrator}");
        assert!(
            noted(&s, "rendered by photon mapping"),
            "{:?}",
            s.unmodelled
        );
    }
    let direct =
        r#"<integrator type="direct"><integer name="emitter_samples" value="4"/></integrator>"#;
    let s = scene(direct).unwrap();
    let where_ = "emitter_samples of <integrator type=\"direct\"> (t.xml:1:";
    assert!(noted(&s, where_), "{:?}", s.unmodelled);
    // What Mitsuba itself would refuse stays an error.
    let e = scene(
        r#"<integrator type="path"><integer name="shading_samples" value="4"/></integrator>"#,
    )
    .unwrap_err();
    assert_eq!(e.kind, ErrorKind::UnknownProperty, "{e}");
}

#[test]
fn properties_read_but_not_modelled_are_listed_with_what_is_used_instead() {
    let text = r#"<scene version="3.0.0"><sensor type="perspective"><float name="focus_distance" value="1000"/><film type="hdrfilm"><string name="file_format" value="openexr"/><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor></scene>"#;
    let s = load_str(text, "t.xml", Path::new("."), &[]).unwrap();
    assert_eq!(s.unmodelled.len(), 2, "{:?}", s.unmodelled);
    let has = |a: &str, b: &str| s.unmodelled.iter().any(|l| l.contains(a) && l.contains(b));
    assert!(
        has("focus_distance", "pinhole") && has("file_format", "-o"),
        "{:?}",
        s.unmodelled
    );
    assert!(scene("").unwrap().unmodelled.is_empty());
}

#[test]
fn textures_where_none_is_taken_say_where_textures_are_taken() {
    let e = scene(
        r#"<bsdf type="dielectric" id="a"><texture type="checkerboard" name="specular_reflectance"/></bsdf>"#,
    )
    .unwrap_err();
    assert_eq!(e.kind, ErrorKind::UnknownProperty, "{e}");
    assert!(
        e.message
            .contains("'specular_reflectance' of <bsdf type=\"dielectric\"> is a <texture>"),
        "{e}"
    );
    assert!(
        e.message
            .contains("textures give colour properties of BSDFs"),
        "{e}"
    );
    let e = scene(r#"<bsdf type="diffuse" id="a"><ref name="reflectance" id="checks"/></bsdf>"#)
        .unwrap_err();
    assert_eq!(e.kind, ErrorKind::Unresolved, "{e}");
    assert!(e.message.contains("no texture with id 'checks'"), "{e}");
    let e =
        scene(r#"<bsdf type="diffuse" id="a"><texture type="checkerboard" name="albedo"/></bsdf>"#)
            .unwrap_err();
    assert!(e.message.contains("'albedo' of <bsdf type=\"diffuse\"> cannot be a texture; textured properties here: reflectance"), "{e}");
}
