//! What real scenes light and colour themselves with, each in a small scene of our own:
//! `bitmap` and `checkerboard` textures (by `<ref>` too), `plastic`, `constant` and `envmap`
//! lights, a spot's texture, a projector, textured area lights, and the meshes' texture
//! coordinates (OBJ `vt`, PLY `u v`, Mitsuba `.serialized`).

use glam::{Vec2, Vec3};
use photon_core::bsdf::BsdfKind;
use photon_core::scene::{Light, Scene, ShapeGeometry};
use photon_core::texture::{Colour, TexFilter, TexWrap, Texture};
use photon_scene::{ErrorKind, LoadError, load_file};
use std::path::PathBuf;

const SENSOR: &str = r#"<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>"#;

/// A fresh folder with `files` written into it; `scene.xml` gets `body` inside a scene.
fn folder(name: &str, body: &str, files: &[(&str, Vec<u8>)]) -> PathBuf {
    let d = std::env::temp_dir().join(format!("photon-textures-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for (file, bytes) in files {
        std::fs::write(d.join(file), bytes).unwrap();
    }
    let text = format!(r#"<scene version="3.0.0">{SENSOR}{body}</scene>"#);
    std::fs::write(d.join("scene.xml"), text).unwrap();
    d
}

fn load(d: &std::path::Path) -> Result<Scene, LoadError> {
    load_file(&d.join("scene.xml"), &[])
}

/// A 2 × 1 PNG: an sRGB grey of 188 (linear 0.5029) and pure red.
fn png() -> Vec<u8> {
    let img = image::RgbImage::from_raw(2, 1, vec![188, 188, 188, 255, 0, 0]).unwrap();
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

/// A 2 × 2 linear EXR whose texels are (0.5, 2, 8) times their index + 1.
fn exr() -> Vec<u8> {
    let px: Vec<f32> = (0..4)
        .flat_map(|i| [0.5, 2.0, 8.0].map(|c| c * (i + 1) as f32))
        .collect();
    let img = image::Rgb32FImage::from_raw(2, 2, px).unwrap();
    let mut out = std::io::Cursor::new(Vec::new());
    image::DynamicImage::ImageRgb32F(img)
        .write_to(&mut out, image::ImageFormat::OpenExr)
        .unwrap();
    out.into_inner()
}

const QUAD: &str = r#"<shape type="rectangle"><ref id="floor"/></shape>"#;

#[test]
fn bitmaps_decode_as_mitsuba_decides_and_textures_colour_bsdfs() {
    let body = format!(
        r#"<texture type="bitmap" id="img"><string name="filename" value="t.png"/><string name="filter_type" value="nearest"/><string name="wrap_mode" value="clamp"/></texture>
        <bsdf type="diffuse" id="floor"><ref name="reflectance" id="img"/></bsdf>
        <bsdf type="diffuse" id="raw"><texture type="bitmap" name="reflectance"><string name="filename" value="t.png"/><boolean name="raw" value="true"/></texture></bsdf>
        <bsdf type="plastic" id="checks"><texture type="checkerboard" name="diffuse_reflectance"><transform name="to_uv"><scale x="4" y="4"/></transform></texture></bsdf>
        {QUAD}<shape type="rectangle"><ref id="raw"/></shape><shape type="rectangle"><ref id="checks"/></shape>"#
    );
    let s = load(&folder("bitmap", &body, &[("t.png", png())])).unwrap();
    let floor = &s.bsdfs[s.shapes[0].bsdf];
    let Some(t) = floor.textures.diffuse else {
        panic!("{floor:?}")
    };
    let tex = &s.textures[t as usize];
    let grey = tex.eval(Vec2::new(0.25, 0.5));
    assert!((grey.x - 0.5029).abs() < 1e-3, "sRGB decoded: {grey}");
    assert_eq!(tex.eval(Vec2::new(0.9, 0.5)), Vec3::X);
    assert_eq!(tex.eval(Vec2::new(7.0, 0.5)), Vec3::X, "clamped");
    let Texture::Bitmap { filter, wrap, .. } = tex else {
        panic!()
    };
    assert_eq!((*filter, *wrap), (TexFilter::Nearest, TexWrap::Clamp));
    // The BSDF's own colour is the texture's mean (what kind of surface it is).
    assert!((floor.diffuse_reflectance() - (grey + Vec3::X) / 2.0).length() < 1e-5);
    // raw: the bytes as they are.
    let raw = &s.bsdfs[s.shapes[1].bsdf];
    let v = s.textures[raw.textures.diffuse.unwrap() as usize].eval(Vec2::new(0.25, 0.5));
    assert!((v.x - 188.0 / 255.0).abs() < 1e-5, "{v}");
    // A checkerboard behind to_uv, on a plastic.
    let checks = &s.bsdfs[s.shapes[2].bsdf];
    assert!(matches!(checks.kind, BsdfKind::Plastic(_)));
    let c = &s.textures[checks.textures.diffuse.unwrap() as usize];
    assert_eq!(c.eval(Vec2::new(0.05, 0.05)), Vec3::splat(0.4));
    assert_eq!(c.eval(Vec2::new(0.2, 0.05)), Vec3::splat(0.2));
}

#[test]
fn a_rectangles_uv_spans_it_as_mitsubas_does() {
    let s = load(&folder(
        "rect",
        &format!(r#"<bsdf type="diffuse" id="floor"/>{QUAD}"#),
        &[],
    ))
    .unwrap();
    let ShapeGeometry::Mesh(m) = &s.shapes[0].geometry else {
        panic!()
    };
    let uvs = m.uvs.as_ref().unwrap();
    for (p, uv) in m.positions.iter().zip(uvs) {
        assert_eq!(*uv, Vec2::new((p.x + 1.0) / 2.0, (p.y + 1.0) / 2.0));
    }
}

#[test]
fn plastic_takes_mitsubas_parameters_and_defaults() {
    let s = load(&folder(
        "plastic",
        r#"<bsdf type="plastic" id="floor"><rgb name="diffuse_reflectance" value="0.9, 0.2, 0.3"/><float name="int_ior" value="1.9"/><boolean name="nonlinear" value="true"/></bsdf><shape type="rectangle"><ref id="floor"/></shape><shape type="rectangle"><bsdf type="plastic"/></shape>"#,
        &[],
    ))
    .unwrap();
    let BsdfKind::Plastic(p) = s.bsdfs[s.shapes[0].bsdf].kind else {
        panic!()
    };
    assert!((p.eta - 1.9 / 1.000277).abs() < 1e-6 && p.nonlinear);
    assert_eq!(p.diffuse, Vec3::new(0.9, 0.2, 0.3));
    let BsdfKind::Plastic(q) = s.bsdfs[s.shapes[1].bsdf].kind else {
        panic!()
    };
    // Polypropylene in air, a diffuse base of 0.5, a physical coat.
    assert!((q.eta - 1.49 / 1.000277).abs() < 1e-6 && !q.nonlinear);
    assert_eq!((q.diffuse, q.specular), (Vec3::splat(0.5), Vec3::ONE));
    assert!((q.specular_weight - 1.0 / 1.5).abs() < 1e-6);
}

#[test]
fn constant_and_envmap_lights_load_with_their_scale_and_turn() {
    let s = load(&folder(
        "env",
        r#"<emitter type="envmap"><string name="filename" value="sky.exr"/><float name="scale" value="3"/><transform name="to_world"><rotate y="1" angle="90"/></transform></emitter>"#,
        &[("sky.exr", exr())],
    ))
    .unwrap();
    let c = load(&folder(
        "constant",
        r#"<emitter type="constant"><rgb name="radiance" value="0.25"/></emitter>"#,
        &[],
    ))
    .unwrap();
    let Light::Environment {
        radiance,
        map: Some(map),
        to_world,
    } = &s.lights[0]
    else {
        panic!("{:?}", s.lights[0])
    };
    assert_eq!(*radiance, Vec3::splat(3.0));
    assert_eq!((map.width, map.height), (2, 2));
    assert_eq!(
        map.texel(1, 1),
        Vec3::new(2.0, 8.0, 32.0),
        "linear, unscaled"
    );
    assert!((to_world.transform_vector3(Vec3::Z) - Vec3::X).length() < 1e-6);
    let Light::Environment {
        radiance,
        map: None,
        ..
    } = &c.lights[0]
    else {
        panic!()
    };
    assert_eq!(*radiance, Vec3::splat(0.25));
    let w = photon_core::World::new(c);
    assert_eq!(w.lights.sources[0].kind_name(), "constant");
    assert_eq!(
        photon_core::World::new(s).lights.sources[0].kind_name(),
        "envmap"
    );
    // As Mitsuba: one light at infinity per scene.
    let e = load(&folder(
        "two-env",
        r#"<emitter type="constant"/><emitter type="constant"/>"#,
        &[],
    ))
    .unwrap_err();
    assert_eq!(e.kind, ErrorKind::Duplicate, "{e}");
    assert!(e.message.contains("only one environment emitter"), "{e}");
}

#[test]
fn a_spot_projects_its_texture_and_a_projector_its_image() {
    let s = load(&folder(
        "spot",
        r#"<emitter type="spot"><rgb name="intensity" value="2"/><float name="cutoff_angle" value="30"/><texture name="texture" type="bitmap"><string name="filename" value="t.png"/></texture></emitter>
        <emitter type="projector"><float name="scale" value="5"/><float name="fov" value="60"/><texture name="irradiance" type="bitmap"><string name="filename" value="t.png"/></texture></emitter>"#,
        &[("t.png", png())],
    ))
    .unwrap();
    let Light::Spot {
        texture: Some(_), ..
    } = s.lights[0]
    else {
        panic!("{:?}", s.lights[0])
    };
    let Light::Projector {
        aspect,
        fov_x,
        scale,
        ..
    } = s.lights[1]
    else {
        panic!()
    };
    assert_eq!((aspect, scale), (2.0, 5.0));
    assert!((fov_x - 60f32.to_radians()).abs() < 1e-6);
    let w = photon_core::World::new(s);
    // The spot: its axis (+z) sees the image's centre, between the grey and the red texel.
    let spot = &w.lights.sources[0];
    let centre = spot.intensity_toward(Vec3::Z);
    assert!(
        (centre - 2.0 * (Vec3::splat(0.5029) + Vec3::X) / 2.0).length() < 1e-3,
        "{centre}"
    );
    // The projector: π s E straight ahead; nothing outside its image.
    let proj = &w.lights.sources[1];
    let ahead = proj.intensity_toward(Vec3::Z);
    assert!(
        (ahead.x - std::f32::consts::PI * 5.0 * (0.5029 + 1.0) / 2.0).abs() < 1e-2,
        "{ahead}"
    );
    assert_eq!(
        proj.intensity_toward(Vec3::new(0.0, 0.9, 0.1).normalize()),
        Vec3::ZERO
    );
}

#[test]
fn area_lights_take_a_radiance_texture() {
    let s = load(&folder(
        "area",
        r#"<shape type="rectangle"><emitter type="area"><texture name="radiance" type="bitmap"><string name="filename" value="t.png"/></texture></emitter></shape>"#,
        &[("t.png", png())],
    ))
    .unwrap();
    let Some(Colour::Texture(t)) = s.shapes[0].emission else {
        panic!("{:?}", s.shapes[0].emission)
    };
    let w = photon_core::World::new(s);
    // The rectangle's corner (−1, −1) has uv (0, 0): the grey texel; (1, 1) the red one.
    assert!((w.emitted(0, Vec2::new(0.25, 0.5)).unwrap().x - 0.5029).abs() < 1e-3);
    assert_eq!(w.emitted(0, Vec2::new(0.75, 0.5)).unwrap(), Vec3::X);
    assert_eq!(t, 0);
}

#[test]
fn meshes_bring_their_texture_coordinates() {
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 0.25\nf 1/1 2/2 3/3\n";
    let ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty float u\nproperty float v\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 0.25\n3 0 1 2\n";
    let mesh = photon_scene::obj::ObjMesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        normals: None,
        uvs: Some(vec![Vec2::ZERO, Vec2::X, Vec2::new(0.0, 0.25)]),
        triangles: vec![[0, 1, 2]],
    };
    let serialized = photon_scene::serialized::write_serialized(&[mesh.clone(), mesh], 4);
    let s = load(&folder(
        "meshes",
        r#"<shape type="obj"><string name="filename" value="m.obj"/></shape><shape type="ply"><string name="filename" value="m.ply"/></shape><shape type="serialized"><string name="filename" value="m.serialized"/><integer name="shape_index" value="1"/></shape><shape type="obj"><string name="filename" value="m.obj"/><boolean name="flip_tex_coords" value="false"/></shape>"#,
        &[
            ("m.obj", obj.into()),
            ("m.ply", ply.into()),
            ("m.serialized", serialized),
        ],
    ))
    .unwrap();
    let uv = |i: usize| match &s.shapes[i].geometry {
        ShapeGeometry::Mesh(m) => m.uvs.clone().unwrap()[2],
        _ => panic!(),
    };
    // OBJ flips v by default (Mitsuba's flip_tex_coords); PLY and serialized keep it.
    assert_eq!(uv(0), Vec2::new(0.0, 0.75));
    assert_eq!(uv(1), Vec2::new(0.0, 0.25));
    assert_eq!(uv(2), Vec2::new(0.0, 0.25));
    assert_eq!(uv(3), Vec2::new(0.0, 0.25));
}

#[test]
fn images_that_cannot_be_read_are_located() {
    let d = folder(
        "bad-image",
        r#"<bsdf type="diffuse" id="floor"><texture type="bitmap" name="reflectance"><string name="filename" value="t.png"/></texture></bsdf><emitter type="envmap"><string name="filename" value="none.exr"/></emitter>"#,
        &[("t.png", b"not an image".to_vec())],
    );
    let e = load(&d).unwrap_err();
    let all: Vec<&LoadError> = e.all().collect();
    assert_eq!(all.len(), 2, "{e}");
    assert_eq!(all[0].kind, ErrorKind::Io);
    assert!(
        all[0].message.contains("cannot read image file 't.png'"),
        "{}",
        all[0]
    );
    assert!(all[1].message.contains("none.exr"), "{}", all[1]);
    assert!(
        all.iter()
            .all(|e| e.line > 0 && e.file.ends_with("scene.xml"))
    );
}

#[test]
fn a_directional_light_shines_along_its_direction_with_its_irradiance() {
    let s = load(&folder(
        "directional",
        r#"<emitter type="directional"><vector name="direction" value="0, -2, 0"/><rgb name="irradiance" value="3"/></emitter><shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/></transform></shape>"#,
        &[],
    ))
    .unwrap();
    let Light::Directional {
        direction,
        irradiance,
    } = s.lights[0]
    else {
        panic!("{:?}", s.lights[0])
    };
    assert_eq!((direction, irradiance), (Vec3::NEG_Y, Vec3::splat(3.0)));
    let w = photon_core::World::new(s);
    // A shadow ray from the floor goes straight up, carrying the irradiance.
    let ds = w.lights.sources[0]
        .sample_direct(Vec3::ZERO, Vec2::splat(0.5))
        .unwrap();
    assert_eq!((ds.wi, ds.value), (Vec3::Y, Vec3::splat(3.0)));
    // Its photons carry E π r² in all across the bounding disc, heading down.
    let e = w.lights.sources[0].emit(Vec2::splat(0.3), Vec2::splat(0.7));
    assert_eq!(e.dir, Vec3::NEG_Y);
    assert!(e.origin.y > 0.9, "{}", e.origin);
    let e = load(&folder(
        "directional-bad",
        r#"<emitter type="directional"><vector name="direction" value="0, 0, 0"/></emitter>"#,
        &[],
    ))
    .unwrap_err();
    assert!(e.message.contains("non-zero vector"), "{e}");
}

#[test]
fn rough_and_thin_materials_load_as_mitsuba_names_them() {
    let s = load(&folder(
        "materials",
        r#"<shape type="rectangle"><bsdf type="roughconductor"><string name="material" value="Au"/><string name="distribution" value="ggx"/><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.3"/></bsdf></shape>
        <shape type="rectangle"><bsdf type="conductor"><rgb name="eta" value="0.2, 0.9, 1.1"/><rgb name="k" value="3.9, 2.4, 2.1"/></bsdf></shape>
        <shape type="rectangle"><bsdf type="conductor"/></shape>
        <shape type="rectangle"><bsdf type="thindielectric"><float name="int_ior" value="1.5"/></bsdf></shape>
        <shape type="rectangle"><bsdf type="roughplastic"><float name="alpha" value="0.2"/></bsdf></shape>
        <shape type="rectangle"><bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="alpha" value="0.05"/><string name="int_ior" value="water"/></bsdf></shape>"#,
        &[],
    ))
    .unwrap();
    let kind = |i: usize| s.bsdfs[s.shapes[i].bsdf].kind.clone();
    let BsdfKind::Conductor(gold) = kind(0) else {
        panic!("{:?}", kind(0))
    };
    let d = gold.distribution.unwrap();
    assert_eq!((d.alpha_x, d.alpha_y), (0.1, 0.3));
    assert!((gold.eta.x - 0.143).abs() < 1e-3 && (gold.k.x - 3.983).abs() < 1e-3);
    let BsdfKind::Conductor(copper) = kind(1) else {
        panic!()
    };
    assert!(copper.distribution.is_none() && copper.eta == Vec3::new(0.2, 0.9, 1.1));
    // A bare conductor is Mitsuba's perfect mirror.
    assert_eq!(kind(2), BsdfKind::Mirror);
    assert!(
        matches!(kind(3), BsdfKind::ThinDielectric { eta } if (eta - 1.5 / 1.000277).abs() < 1e-6)
    );
    let BsdfKind::RoughPlastic(rp) = kind(4) else {
        panic!("{:?}", kind(4))
    };
    assert_eq!(rp.distribution.alpha_x, 0.2);
    assert!(rp.distribution.kind == photon_core::bsdf::MicrofacetKind::Beckmann);
    let BsdfKind::RoughDielectric(g) = kind(5) else {
        panic!("{:?}", kind(5))
    };
    assert!((g.eta - 1.333 / 1.000277).abs() < 1e-3 && g.distribution.alpha_x == 0.05);
    let e = load(&folder(
        "bad-material",
        r#"<shape type="rectangle"><bsdf type="conductor"><string name="material" value="Unobtainium"/></bsdf></shape>"#,
        &[],
    ))
    .unwrap_err();
    assert!(
        e.message
            .contains("unknown conductor material 'Unobtainium'; accepted: none, "),
        "{e}"
    );
}
