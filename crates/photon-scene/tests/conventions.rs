//! Mitsuba 3's conventions, checked on loaded scenes (see shared MITSUBA-CONVENTIONS.md).

use glam::Vec3;
use photon_core::scene::{FovAxis, ShapeGeometry};
use photon_scene::load_str;
use std::path::Path;

fn scene(body: &str) -> photon_core::scene::Scene {
    let text = format!(
        r#"<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>{body}</scene>"#
    );
    load_str(&text, "t.xml", Path::new("."), &[]).unwrap()
}

fn mesh_normal(s: &photon_core::scene::Scene) -> Vec3 {
    let ShapeGeometry::Mesh(m) = &s.shapes[0].geometry else {
        panic!()
    };
    let [a, b, c] = m.indices[0].map(|i| m.positions[i as usize]);
    (b - a).cross(c - a).normalize()
}

#[test]
fn transform_order_is_document_order() {
    // translate x=1.5 then rotate y 90 puts the origin at (0, 0, -1.5).
    let s = scene(
        r#"<emitter type="point"><transform name="to_world"><translate x="1.5"/><rotate y="1" angle="90"/></transform></emitter>"#,
    );
    let photon_core::scene::Light::Point { position, .. } = s.lights[0] else {
        panic!()
    };
    assert!(
        (position - Vec3::new(0.0, 0.0, -1.5)).length() < 1e-5,
        "{position}"
    );
}

#[test]
fn rectangle_faces_plus_z_and_rotates_right_handed() {
    assert!((mesh_normal(&scene(r#"<shape type="rectangle"/>"#)) - Vec3::Z).length() < 1e-6);
    // rotate x by +90: +z goes to -y (the Cornell light faces down).
    let s = scene(
        r#"<shape type="rectangle"><transform name="to_world"><rotate x="1" angle="90"/></transform></shape>"#,
    );
    assert!((mesh_normal(&s) - Vec3::NEG_Y).length() < 1e-5);
    // A mirroring scale keeps the normal where the inverse transpose puts it.
    let s = scene(
        r#"<shape type="rectangle"><transform name="to_world"><scale z="-1"/></transform></shape>"#,
    );
    assert!((mesh_normal(&s) - Vec3::NEG_Z).length() < 1e-6);
    let s = scene(r#"<shape type="rectangle"><boolean name="flip_normals" value="true"/></shape>"#);
    assert!((mesh_normal(&s) - Vec3::NEG_Z).length() < 1e-6);
}

#[test]
fn cube_disk_sphere_extents() {
    let s = scene(
        r#"<shape type="cube"/><shape type="disk"/><shape type="sphere"><transform name="to_world"><scale value="2"/><translate y="1"/></transform></shape>"#,
    );
    let ShapeGeometry::Mesh(c) = &s.shapes[0].geometry else {
        panic!()
    };
    assert!(c.positions.iter().all(|p| p.abs().max_element() == 1.0));
    assert!((c.area() - 24.0).abs() < 1e-4);
    // Outward normals: every face's normal points away from the centre.
    for t in &c.indices {
        let [a, b, cc] = t.map(|i| c.positions[i as usize]);
        assert!((b - a).cross(cc - a).dot(a + b + cc) > 0.0);
    }
    let ShapeGeometry::Mesh(d) = &s.shapes[1].geometry else {
        panic!()
    };
    assert!((d.area() / std::f32::consts::PI - 1.0).abs() < 1e-3);
    let ShapeGeometry::Sphere { center, radius, .. } = s.shapes[2].geometry else {
        panic!()
    };
    assert_eq!((center, radius), (Vec3::new(0.0, 1.0, 0.0), 2.0));
}

#[test]
fn camera_lookat_and_fov() {
    let s = scene("");
    // No fov: Mitsuba's 50 mm lens, ≈ 38.18° horizontally on a 4:3 film.
    assert_eq!(s.camera.fov_axis, FovAxis::Diagonal);
    let fx = 2.0 * s.camera.tan_half_fov_x(4.0 / 3.0).atan().to_degrees();
    assert!((fx - 38.18).abs() < 0.05, "{fx}");
    let text = r#"<scene version="3.0.0"><sensor type="perspective"><float name="fov" value="40"/><string name="fov_axis" value="y"/>
        <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform></sensor></scene>"#;
    let s = load_str(text, "t.xml", Path::new("."), &[]).unwrap();
    let m = s.camera.to_world;
    // Looks along local +z toward the target; local x = up × dir = -x world.
    assert!((m.transform_vector3(Vec3::Z) - Vec3::NEG_Z).length() < 1e-6);
    assert!((m.transform_vector3(Vec3::X) - Vec3::NEG_X).length() < 1e-6);
    assert!((m.transform_point3(Vec3::ZERO) - Vec3::new(0.0, 0.0, 5.0)).length() < 1e-6);
    // fov on y with the default 768x576 film.
    let tx = s.camera.tan_half_fov_x(768.0 / 576.0);
    assert!((tx - 20f32.to_radians().tan() * 768.0 / 576.0).abs() < 1e-5);
}
