//! Malformed and unsupported scene files: each must give a specific error with its location.

use photon_scene::load_str;
use std::path::Path;

const HEAD: &str = r#"<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
"#;

/// Loads `body` after a valid header (lines 1–2) and checks the error's line, column and text.
fn expect(body: &str, line: usize, col: usize, needle: &str) {
    let text = format!("{HEAD}{body}\n</scene>\n");
    let err =
        load_str(&text, "bad.xml", Path::new("."), &[]).expect_err(&format!("should fail: {body}"));
    let msg = err.to_string();
    assert!(
        msg.starts_with(&format!("bad.xml:{line}:{col}: ")),
        "location of '{msg}', wanted {line}:{col}"
    );
    assert!(msg.contains(needle), "'{msg}' should mention '{needle}'");
}

fn expect_whole(text: &str, line: usize, col: usize, needle: &str) {
    let err = load_str(text, "bad.xml", Path::new("."), &[]).expect_err("should fail");
    let msg = err.to_string();
    assert!(
        msg.starts_with(&format!("bad.xml:{line}:{col}: ")),
        "location of '{msg}', wanted {line}:{col}"
    );
    assert!(msg.contains(needle), "'{msg}' should mention '{needle}'");
}

#[test]
fn unknown_things() {
    expect(
        r#"<shape type="teapot"/>"#,
        3,
        8,
        "unknown shape type 'teapot'; accepted: rectangle, cube, disk, sphere, obj",
    );
    expect(
        r#"<bsdf type="hair" id="a"/>"#,
        3,
        7,
        "unknown BSDF type 'hair'; accepted: diffuse",
    );
    expect(
        r#"<emitter type="directional_area"/>"#,
        3,
        10,
        "unknown emitter type 'directional_area'",
    );
    expect(
        r#"<integrator type="bdpt"/>"#,
        3,
        13,
        "unknown integrator type 'bdpt'; accepted: photon_mapper, path",
    );
    expect(
        r#"<volume type="gridvolume"/>"#,
        3,
        1,
        "unknown element <volume> in <scene>; accepted:",
    );
    expect(
        "<shape type=\"sphere\">\n  <float name=\"radius\" value=\"1\"/>\n  <float name=\"radiuss\" value=\"2\"/>\n</shape>",
        5,
        3,
        "unused property 'radiuss' (<float>) in <shape type=\"sphere\">; accepted: center, radius, to_world, flip_normals",
    );
    expect(
        r#"<shape type="cube"><transform name="to_world"><shear x="1"/></transform></shape>"#,
        3,
        47,
        "unknown transform step <shear>; accepted: translate, scale, rotate, lookat, matrix",
    );
    expect(
        r#"<shape type="cube" colour="red"/>"#,
        3,
        20,
        "unknown attribute 'colour' of <shape>",
    );
    expect(
        "<integrator type=\"photon_mapper\">\n<string name=\"filter\" value=\"box\"/>\n</integrator>",
        4,
        23,
        "'filter' of <integrator type=\"photon_mapper\">: 'box' is unknown (allowed: none, cone, gaussian)",
    );
    expect(
        "<integrator type=\"photon_mapper\">\n<string name=\"gather\" value=\"cube\"/>\n</integrator>",
        4,
        23,
        "'gather' of <integrator type=\"photon_mapper\">: 'cube' is unknown (allowed: sphere, disc)",
    );
}

#[test]
fn image_quality_settings_load() {
    let text = format!(
        "{HEAD}<integrator type=\"photon_mapper\"><string name=\"gather\" value=\"disc\"/>\
         <integer name=\"final_gather\" value=\"32\"/><boolean name=\"auto_radius\" value=\"true\"/>\
         <integer name=\"sppm_passes\" value=\"8\"/><float name=\"sppm_alpha\" value=\"0.7\"/></integrator></scene>"
    );
    let s = load_str(&text, "ok.xml", Path::new("."), &[])
        .unwrap()
        .settings;
    assert_eq!(s.gather, photon_core::scene::GatherShape::Disc);
    assert_eq!(
        (s.final_gather, s.auto_radius, s.sppm_passes),
        (32, true, 8)
    );
    assert!((s.sppm_alpha - 0.7).abs() < 1e-6);
    let bad = text.replace("0.7", "1.5");
    let err = load_str(&bad, "bad.xml", Path::new("."), &[]).unwrap_err();
    assert!(
        err.to_string()
            .contains("'sppm_alpha' of <integrator type=\"photon_mapper\">: 1.5 is not allowed (allowed: between 0 and 1, both excluded)"),
        "{err}"
    );
}

#[test]
fn bad_values() {
    expect(
        r#"<shape type="sphere"><float name="radius" value="big"/></shape>"#,
        3,
        43,
        "'radius' of <shape type=\"sphere\">: 'big' is not a number",
    );
    expect(
        r#"<shape type="sphere"><float name="radius" value="-1"/></shape>"#,
        3,
        43,
        "sphere radius must be > 0",
    );
    expect(
        r#"<bsdf type="diffuse" id="a"><rgb name="reflectance" value="0.5, 0.5"/></bsdf>"#,
        3,
        53,
        "is not a colour",
    );
    expect(
        r#"<bsdf type="diffuse" id="a"><rgb name="reflectance" value="1.5, 0.5, 0.5"/></bsdf>"#,
        3,
        53,
        "reflectance of <bsdf type=\"diffuse\"> exceeds 1",
    );
    expect(
        r#"<bsdf type="phong" id="a"><rgb name="diffuse_reflectance" value="0.8"/><rgb name="specular_reflectance" value="0.5"/></bsdf>"#,
        3,
        1,
        "energy-conserving Phong needs their sum ≤ 1",
    );
    expect(
        r#"<shape type="rectangle"><boolean name="flip_normals" value="yes"/></shape>"#,
        3,
        54,
        "'yes' is not a boolean (allowed: true, false)",
    );
    expect(
        r#"<shape type="sphere"><integer name="radius" value="2"/><float name="radius" value="3"/></shape>"#,
        3,
        56,
        "property 'radius' of <shape type=\"sphere\"> is given twice",
    );
    expect(
        r#"<shape type="sphere"><rgb name="radius" value="2"/></shape>"#,
        3,
        22,
        "must be <float> or <integer>, not <rgb>",
    );
    expect(
        r#"<bsdf type="conductor" id="m"><string name="material" value="Gold"/></bsdf>"#,
        3,
        55,
        "unknown conductor material 'Gold'; accepted: none, ",
    );
    expect(
        r#"<shape type="sphere"><transform name="to_world"><scale x="1" y="2" z="1"/></transform></shape>"#,
        3,
        1,
        "non-uniform scale or shear is not allowed",
    );
    expect(
        r#"<emitter type="spot"><float name="cutoff_angle" value="120"/></emitter>"#,
        3,
        49,
        "cutoff_angle 120 is out of range",
    );
    expect(
        r#"<shape type="cube"><transform name="to_world"><rotate angle="30"/></transform></shape>"#,
        3,
        47,
        "needs a non-zero axis",
    );
    expect(
        r#"<shape type="cube"><transform name="to_world"><matrix value="1 0 0"/></transform></shape>"#,
        3,
        55,
        "<matrix> value must be 16 (or 9) numbers",
    );
    expect(
        r#"<shape type="cube"><transform name="to_world"><scale value="0"/></transform></shape>"#,
        3,
        20,
        "transform is singular",
    );
}

#[test]
fn references_and_structure() {
    expect(
        r#"<shape type="cube"><ref id="nope"/></shape>"#,
        3,
        25,
        "no BSDF with id 'nope'; defined: none",
    );
    expect(
        r#"<bsdf type="diffuse"/>"#,
        3,
        1,
        "needs an id so shapes can refer to it",
    );
    expect(
        "<bsdf type=\"diffuse\" id=\"a\"/>\n<bsdf type=\"diffuse\" id=\"a\"/>",
        4,
        22,
        "id 'a' is defined twice",
    );
    expect(
        r#"<emitter type="area"/>"#,
        3,
        1,
        "an area emitter must be placed inside a <shape>",
    );
    expect(
        r#"<shape type="cube"><emitter type="point"/></shape>"#,
        3,
        29,
        "a shape can only carry an area emitter",
    );
    expect(
        r#"<shape type="cube"><bsdf type="diffuse"/><bsdf type="diffuse"/></shape>"#,
        3,
        42,
        "has more than one BSDF",
    );
    expect(
        r#"<shape type="obj"><string name="filename" value="missing.obj"/></shape>"#,
        3,
        43,
        "cannot read mesh file",
    );
    expect(
        r#"<shape type="obj"/>"#,
        3,
        1,
        "an obj shape needs <string name=\"filename\"",
    );
    expect(
        r#"<shape type="sphere"><float name="radius" value="$r"/></shape>"#,
        3,
        43,
        "'$r' has no <default>; defined: none",
    );
    expect(
        r#"<bsdf type="twosided" id="t"><bsdf type="dielectric"/></bsdf>"#,
        3,
        30,
        "twosided wraps diffuse, phong, plastic or conductor BSDFs",
    );
    expect(
        r#"<shape type="cube">hello</shape>"#,
        3,
        20,
        "unexpected text 'hello'",
    );
    expect(
        r#"<sensor type="perspective"/>"#,
        3,
        1,
        "only one <sensor> is supported",
    );
    expect(
        r#"<shape type="cube"><transform name="to_world"><lookat origin="0,0,0" target="0,0,0"/></transform></shape>"#,
        3,
        47,
        "origin equals target",
    );
}

#[test]
fn whole_file_problems() {
    expect_whole("", 1, 1, "empty document");
    expect_whole("<scene>\n</scene>", 1, 1, "needs a version attribute");
    expect_whole(
        "<scene version=\"0.5.0\"/>",
        1,
        8,
        "scene version '0.5.0' is not supported",
    );
    expect_whole(
        "<world version=\"3.0.0\"/>",
        1,
        1,
        "the root element must be <scene",
    );
    expect_whole(
        "<scene version=\"3.0.0\">\n<shape type=\"cube\"/>\n",
        1,
        1,
        "<scene> is never closed",
    );
    expect_whole(
        "<scene version=\"3.0.0\">\n</shape>\n</scene>",
        2,
        1,
        "XML syntax error",
    );
    expect_whole(
        "<scene version=\"3.0.0\"><shape type=\"cube\"/></scene>",
        1,
        1,
        "the scene has no <sensor",
    );
    expect_whole(
        "<scene version=\"3.0.0\">\n<sensor type=\"orthographic\"/></scene>",
        2,
        9,
        "unknown sensor type 'orthographic'; accepted: perspective",
    );
    expect_whole(
        "<scene version=\"3.0.0\"><sensor type=\"perspective\"><film type=\"hdrfilm\"><integer name=\"width\" value=\"2000000\"/></film></sensor></scene>",
        1,
        72,
        "'width' of <film type=\"hdrfilm\"> is 2000000; allowed: 1 to 1048576",
    );
}

#[test]
fn defaults_substitute_and_first_wins() {
    let text = r#"<scene version="3.0.0">
<default name="r" value="0.25"/>
<default name="r" value="9"/>
<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
<shape type="sphere"><float name="radius" value="$r"/></shape>
</scene>"#;
    let s = load_str(text, "ok.xml", Path::new("."), &[]).unwrap();
    let photon_core::scene::ShapeGeometry::Sphere { radius, .. } = s.shapes[0].geometry else {
        panic!()
    };
    assert_eq!(radius, 0.25);
    let s = load_str(text, "ok.xml", Path::new("."), &[("r".into(), "2".into())]).unwrap();
    let photon_core::scene::ShapeGeometry::Sphere { radius, .. } = s.shapes[0].geometry else {
        panic!()
    };
    assert_eq!(radius, 2.0);
}

/// Media: each mistake is located and says what is allowed.
#[test]
fn media_errors() {
    expect(
        r#"<medium type="heterogeneous" id="m"/>"#,
        3,
        9,
        "unknown medium type 'heterogeneous'; accepted: homogeneous",
    );
    expect(
        r#"<medium type="homogeneous"/>"#,
        3,
        1,
        "a <medium> at scene level needs an id",
    );
    expect(
        r#"<medium type="homogeneous" id="m"><rgb name="albedo" value="1.5"/></medium>"#,
        3,
        35,
        "albedo of <medium type=\"homogeneous\"> exceeds 1",
    );
    expect(
        r#"<medium type="homogeneous" id="m"><float name="sigma_t" value="-1"/></medium>"#,
        3,
        35,
        "'sigma_t' of <medium type=\"homogeneous\"> must not be negative",
    );
    expect(
        r#"<medium type="homogeneous" id="m"><float name="sigma_t" value="1"/><float name="sigma_s" value="1"/></medium>"#,
        3,
        1,
        "takes sigma_t and albedo, or sigma_a and sigma_s, not both pairs",
    );
    expect(
        r#"<medium type="homogeneous" id="m"><float name="density" value="1"/></medium>"#,
        3,
        35,
        "density",
    );
    expect(
        r#"<medium type="homogeneous" id="m"><phase type="hg"><float name="g" value="1"/></phase></medium>"#,
        3,
        68,
        "strictly between -1 and 1",
    );
    expect(
        r#"<medium type="homogeneous" id="m"><phase type="rayleigh"/></medium>"#,
        3,
        42,
        "unknown phase function 'rayleigh'; accepted: isotropic, hg",
    );
    expect(
        r#"<shape type="cube"><bsdf type="null"/><ref name="interior" id="fog"/></shape>"#,
        3,
        60,
        "no medium with id 'fog'; defined: none",
    );
    expect(
        r#"<shape type="cube"><bsdf type="null"/><medium type="homogeneous"/></shape>"#,
        3,
        39,
        "needs name=\"interior\" or name=\"exterior\"",
    );
    expect(
        r#"<shape type="cube"><bsdf type="null"/><emitter type="area"/></shape>"#,
        3,
        1,
        "a null BSDF and an area emitter",
    );
    expect(
        r#"<medium type="homogeneous" id="a"/><medium type="homogeneous" id="b"/><emitter type="point"><ref id="a"/><ref id="b"/></emitter>"#,
        3,
        106,
        "may sit in one medium only",
    );
}

/// Media load in Mitsuba 3's form: scene-level and nested, on shapes (interior, exterior), the
/// sensor and emitters; `scale` multiplies σ_t; sigma_a/sigma_s give the same medium.
#[test]
fn media_load() {
    let text = r#"<scene version="3.0.0">
<medium type="homogeneous" id="fog">
  <rgb name="sigma_t" value="0.5, 1, 2"/><float name="albedo" value="0.8"/><float name="scale" value="2"/>
  <phase type="hg"><float name="g" value="0.3"/></phase>
</medium>
<sensor type="perspective"><ref id="fog"/><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
<shape type="cube"><bsdf type="null"/><ref name="interior" id="fog"/></shape>
<shape type="sphere"><bsdf type="dielectric"/><ref name="exterior" id="fog"/>
  <medium type="homogeneous" name="interior"><float name="sigma_a" value="0.1"/><float name="sigma_s" value="0.3"/></medium>
</shape>
<emitter type="point"><ref id="fog"/></emitter>
</scene>"#;
    let s = load_str(text, "fog.xml", Path::new("."), &[]).unwrap();
    assert_eq!(s.media.len(), 2);
    let fog = &s.media[0];
    assert_eq!(fog.sigma_t, glam::Vec3::new(1.0, 2.0, 4.0));
    assert_eq!(fog.albedo, glam::Vec3::splat(0.8));
    assert_eq!(
        fog.phase,
        photon_core::medium::Phase::HenyeyGreenstein { g: 0.3 }
    );
    let inner = &s.media[1];
    assert!((inner.sigma_t - glam::Vec3::splat(0.4)).abs().max_element() < 1e-6);
    assert!((inner.albedo - glam::Vec3::splat(0.75)).abs().max_element() < 1e-6);
    assert_eq!(s.camera.medium, Some(0));
    assert_eq!(
        (s.shapes[0].interior, s.shapes[0].exterior),
        (Some(0), None)
    );
    assert_eq!(
        (s.shapes[1].interior, s.shapes[1].exterior),
        (Some(1), Some(0))
    );
    assert!(s.bsdfs[s.shapes[0].bsdf].is_null());
    assert!(matches!(
        s.lights[0],
        photon_core::scene::Light::Point {
            medium: Some(0),
            ..
        }
    ));
}
