//! Shapes: rectangle, cube, disk, sphere and OBJ, PLY and Mitsuba `serialized` meshes, with
//! their BSDF and area emitter.

use crate::build::{BSDF_TYPES, Ctx, build_bsdf};
use crate::props::Props;
use crate::xml::Node;
use crate::{ErrorKind, LoadError};
use glam::{DMat4, DVec3, Mat3, Mat4, Vec2, Vec3};
use photon_core::scene::{Shape, ShapeGeometry, TriMesh};
use photon_core::texture::Colour;

const SHAPE_TYPES: &str = "rectangle, cube, disk, sphere, obj, ply, serialized";
/// Segments of the triangulated disk: its area is within 0.04% of the true disk's.
const DISK_SEGMENTS: u32 = 128;

fn transform_mesh(mut m: TriMesh, to_world: Mat4, flip: bool) -> TriMesh {
    let normal_m = Mat3::from_mat4(to_world).inverse().transpose();
    for p in &mut m.positions {
        *p = to_world.transform_point3(*p);
    }
    if let Some(ns) = &mut m.normals {
        for n in ns.iter_mut() {
            *n = (normal_m * *n).normalize_or(Vec3::Z);
            if flip {
                *n = -*n;
            }
        }
    }
    // A mirroring transform reverses the winding: restore it so the front stays where the
    // inverse-transpose puts the normal.
    if (to_world.determinant() < 0.0) != flip {
        for t in &mut m.indices {
            t.swap(1, 2);
        }
    }
    m
}

/// Mitsuba's rectangle: [−1, 1]² in the z = 0 plane, `(u, v) = ((x + 1)/2, (y + 1)/2)`.
fn rectangle() -> TriMesh {
    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    TriMesh {
        positions: corners.map(|(x, y)| Vec3::new(x, y, 0.0)).to_vec(),
        normals: None,
        uvs: Some(
            corners
                .map(|(x, y)| Vec2::new((x + 1.0) / 2.0, (y + 1.0) / 2.0))
                .to_vec(),
        ),
        indices: vec![[0, 1, 2], [0, 2, 3]],
    }
}

fn cube() -> TriMesh {
    let mut m = TriMesh::default();
    // Each face: normal axis and sign; corners counter-clockwise seen from outside.
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let n = Vec3::from_array(std::array::from_fn(|i| if i == axis { sign } else { 0.0 }));
            let u = Vec3::from_array(std::array::from_fn(|i| {
                if i == (axis + 1) % 3 { 1.0 } else { 0.0 }
            }));
            let v = n.cross(u);
            let base = m.positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                m.positions.push(n + u * a + v * b);
            }
            m.indices.push([base, base + 1, base + 2]);
            m.indices.push([base, base + 2, base + 3]);
        }
    }
    m
}

fn disk() -> TriMesh {
    let mut m = TriMesh {
        positions: vec![Vec3::ZERO],
        normals: None,
        uvs: None,
        indices: Vec::new(),
    };
    for i in 0..DISK_SEGMENTS {
        let a = i as f32 / DISK_SEGMENTS as f32 * std::f32::consts::TAU;
        m.positions.push(Vec3::new(a.cos(), a.sin(), 0.0));
        m.indices.push([0, 1 + i, 1 + (i + 1) % DISK_SEGMENTS]);
    }
    m
}

/// Mesh files larger than this are refused before they are read (a text OBJ of this size holds
/// tens of millions of triangles).
const MAX_MESH_FILE_BYTES: u64 = 2 << 30;

/// An OBJ file's bytes as a mesh; `shown` names the file in errors.
fn parse_obj_bytes(bytes: &[u8], shown: &str) -> Result<crate::obj::ObjMesh, LoadError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let before = &bytes[..e.valid_up_to()];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let col = before.len() - before.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1) + 1;
        let message = "not a text OBJ file (bytes that are not UTF-8 text here; binary meshes such as PLY or serialized are not supported)";
        LoadError::at(shown, (line, col), ErrorKind::Mesh, message.into())
    })?;
    crate::obj::parse_obj(text, shown)
}

/// How a mesh file is read: its type, which of its shapes (`serialized`), whether to drop its
/// normals and flip its texture coordinates' v.
struct MeshOptions {
    face_normals: bool,
    flip_tex_coords: bool,
    shape_index: u32,
}

/// The mesh of an `obj`, `ply` or `serialized` shape (`ty`), from the file named `file` at `pos`.
fn load_mesh(
    ctx: &Ctx,
    ty: &str,
    file: &str,
    pos: usize,
    o: &MeshOptions,
) -> Result<TriMesh, LoadError> {
    let path = ctx.files.resolve(ctx.src, file, pos, "mesh file")?;
    let shown = path.display().to_string();
    let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    if size > MAX_MESH_FILE_BYTES {
        return Err(ctx.err(
            pos,
            ErrorKind::Limit,
            format!(
                "mesh file '{file}' is {}; at most {} is read",
                photon_core::render::budget::bytes(size),
                photon_core::render::budget::bytes(MAX_MESH_FILE_BYTES)
            ),
        ));
    }
    let bytes = std::fs::read(&path).map_err(|e| {
        ctx.err(
            pos,
            ErrorKind::Io,
            format!("cannot read mesh file '{shown}': {e}"),
        )
    })?;
    let obj = match ty {
        "ply" => crate::ply::parse_ply(&bytes, &shown)?,
        "serialized" => crate::serialized::parse_serialized(&bytes, &shown, o.shape_index)?,
        _ => parse_obj_bytes(&bytes, &shown)?,
    };
    let all_have_normals = obj.normals.is_some();
    let mut normals = obj.normals.unwrap_or_default();
    let mut uvs = obj.uvs;
    if o.flip_tex_coords {
        for t in uvs.iter_mut().flatten() {
            t.y = 1.0 - t.y;
        }
    }
    let mut m = TriMesh {
        positions: obj.positions,
        normals: None,
        uvs,
        indices: obj.triangles,
    };
    if !o.face_normals {
        if !all_have_normals {
            // As Mitsuba does for meshes without normals: area-weighted smooth vertex normals.
            normals = vec![Vec3::ZERO; m.positions.len()];
            for t in &m.indices {
                let [a, b, c] = t.map(|i| m.positions[i as usize]);
                let n = (b - a).cross(c - a);
                for &i in t {
                    normals[i as usize] += n;
                }
            }
        }
        for n in &mut normals {
            *n = n.normalize_or(Vec3::Z);
        }
        m.normals = Some(normals);
    }
    Ok(m)
}

pub fn build_shape(ctx: &mut Ctx, n: &Node, index: usize) -> Result<Shape, LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let ty = ctx.type_of(n, SHAPE_TYPES)?.to_string();
    let what = format!("<shape type=\"{ty}\">");
    let name = n
        .attr("id")
        .map_or_else(|| format!("{ty}_{index}"), |a| a.value.clone());
    let Nested {
        bsdf,
        emission,
        interior,
        exterior,
    } = nested(ctx, n, &what)?;
    let accepted: &[&str] = match ty.as_str() {
        "rectangle" | "cube" | "disk" => &["to_world", "flip_normals"],
        "sphere" => &["center", "radius", "to_world", "flip_normals"],
        "obj" | "ply" => &[
            "filename",
            "to_world",
            "flip_normals",
            "face_normals",
            "flip_tex_coords",
        ],
        "serialized" => &[
            "filename",
            "to_world",
            "flip_normals",
            "face_normals",
            "shape_index",
        ],
        other => return Err(ctx.unknown_type(n, "shape", other, SHAPE_TYPES)),
    };
    let p = Props::new(ctx.src, n, what.clone(), accepted);
    let geometry = geometry(ctx, n, &p, &ty)?;
    p.finish()?;
    let bsdf = bsdf.unwrap_or_else(|| ctx.default_bsdf());
    if ctx.bsdfs[bsdf].is_null() && emission.is_some() {
        let why = "a medium boundary cannot emit (give it a diffuse BSDF)";
        let msg = format!("{what} has a null BSDF and an area emitter; {why}");
        return Err(ctx.err(n.pos, ErrorKind::Structure, msg));
    }
    Ok(Shape {
        name,
        geometry,
        bsdf,
        emission,
        interior,
        exterior,
    })
}

/// What a `<shape>` holds inside: at most one BSDF (inline or `<ref>`), one area emitter and a
/// medium on each side.
struct Nested {
    bsdf: Option<usize>,
    emission: Option<Colour>,
    interior: Option<u32>,
    exterior: Option<u32>,
}

/// Reads the objects nested in shape `n` (named `what` in errors).
fn nested(ctx: &mut Ctx, n: &Node, what: &str) -> Result<Nested, LoadError> {
    let mut bsdf = None;
    let mut emission = None;
    let (mut interior, mut exterior) = (None, None);
    for c in &n.children {
        // A medium, referenced or nested, named for the side it fills.
        let side = c.attr("name").map(|a| a.value.as_str());
        let medium_side = match (c.tag.as_str(), side) {
            ("medium", _) | ("ref", Some("interior" | "exterior")) => Some(side),
            _ => None,
        };
        if let Some(side) = medium_side {
            let slot = match side {
                Some("interior") => &mut interior,
                Some("exterior") => &mut exterior,
                _ => {
                    return Err(ctx.err(
                        c.pos, ErrorKind::Structure,
                        format!("a <medium> inside {what} needs name=\"interior\" or name=\"exterior\" (the side of the surface it fills)"),
                    ));
                }
            };
            if slot.is_some() {
                return Err(ctx.err(
                    c.pos,
                    ErrorKind::Duplicate,
                    format!("{what} has more than one {} medium", side.unwrap_or("")),
                ));
            }
            *slot = Some(if c.tag == "ref" {
                crate::media::medium_ref(ctx, c)?
            } else {
                ctx.add_medium(c)?
            });
            continue;
        }
        // An area emitter defined at scene level and referred to by id.
        if c.tag == "ref"
            && let Some(r) = c.attr("id").and_then(|id| ctx.area_emitters.get(&id.value))
        {
            if emission.is_some() {
                let msg = format!("{what} has more than one emitter");
                return Err(ctx.err(c.pos, ErrorKind::Duplicate, msg));
            }
            emission = Some(*r);
            continue;
        }
        match c.tag.as_str() {
            "bsdf" | "ref" => {
                if bsdf.is_some() {
                    return Err(ctx.err(
                        c.pos,
                        ErrorKind::Duplicate,
                        format!("{what} has more than one BSDF"),
                    ));
                }
                bsdf = Some(if c.tag == "ref" {
                    ctx.check_attrs(c, &["id", "name"])?;
                    let id = c
                        .attr("id")
                        .ok_or_else(|| ctx.err(c.pos, ErrorKind::Structure, "<ref> needs an id"))?;
                    *ctx.bsdf_ids.get(&id.value).ok_or_else(|| {
                        ctx.err(
                            id.pos,
                            ErrorKind::Unresolved,
                            format!(
                                "no BSDF with id '{}'; defined: {}",
                                id.value,
                                crate::build::defined_names(&ctx.bsdf_ids)
                            ),
                        )
                    })?
                } else {
                    let b = build_bsdf(ctx, c)?;
                    ctx.bsdfs.push(b);
                    ctx.bsdfs.len() - 1
                });
            }
            "emitter" => {
                if emission.is_some() {
                    return Err(ctx.err(
                        c.pos,
                        ErrorKind::Duplicate,
                        format!("{what} has more than one emitter"),
                    ));
                }
                emission = Some(area_emission(ctx, c)?);
            }
            t if crate::props::PROPERTY_TAGS.contains(&t) => {}
            _ => {
                let accepted =
                    format!("bsdf, ref, emitter, medium and properties (BSDF types: {BSDF_TYPES})");
                return Err(ctx.unexpected(c, what, &accepted));
            }
        }
    }
    Ok(Nested {
        bsdf,
        emission,
        interior,
        exterior,
    })
}

/// An area emitter's radiance (constant or a texture): the `<emitter type="area">` `c`,
/// inside a shape or at scene level with an id.
pub fn area_emission(ctx: &Ctx, c: &Node) -> Result<Colour, LoadError> {
    ctx.check_attrs(c, &["type", "id", "name"])?;
    let et = ctx.type_of(c, "area")?;
    if et != "area" {
        return Err(ctx.err(c.attr("type").map_or(c.pos, |a| a.pos), ErrorKind::Structure, format!("a shape can only carry an area emitter, not '{et}'; put point and spot emitters at scene level")));
    }
    let what = "<emitter type=\"area\">";
    ctx.only_children(c, what, &["texture", "ref"], "properties")?;
    let textured = crate::textures::textured_props(ctx, c, what, &["radiance"])?;
    let p = Props::new(ctx.src, c, what.into(), &["radiance"]);
    let r = crate::textures::colour(ctx, &p, &textured, "radiance", Vec3::ONE)?;
    p.finish()?;
    Ok(match r {
        (_, Some(t)) => Colour::Texture(t),
        (v, None) => Colour::Constant(v),
    })
}

/// The shape's geometry of type `ty`, placed by its `to_world` (read from `p`).
fn geometry(ctx: &Ctx, n: &Node, p: &Props, ty: &str) -> Result<ShapeGeometry, LoadError> {
    let to_world_f64 = p.transform("to_world")?.unwrap_or(DMat4::IDENTITY);
    let to_world = ctx.place(to_world_f64);
    let flip = p.boolean("flip_normals", false)?;
    Ok(match ty {
        "rectangle" => ShapeGeometry::Mesh(transform_mesh(rectangle(), to_world, flip)),
        "cube" => ShapeGeometry::Mesh(transform_mesh(cube(), to_world, flip)),
        "disk" => ShapeGeometry::Mesh(transform_mesh(disk(), to_world, flip)),
        "sphere" => {
            let center = p.point("center")?.unwrap_or(DVec3::ZERO);
            let radius = p.float("radius", 1.0)?;
            if radius <= 0.0 {
                return Err(ctx.err(
                    p.at("radius"),
                    ErrorKind::InvalidValue,
                    format!("sphere radius must be > 0, got {radius}"),
                ));
            }
            // Mitsuba: to_world · translate(center) · scale(radius); only similarities keep it a sphere.
            let m3 = Mat3::from_mat4(to_world);
            let (a, b, c) = (m3.x_axis.length(), m3.y_axis.length(), m3.z_axis.length());
            let ortho = m3.x_axis.dot(m3.y_axis).abs()
                + m3.y_axis.dot(m3.z_axis).abs()
                + m3.x_axis.dot(m3.z_axis).abs();
            if (a - b).abs() > 1e-4 * a || (a - c).abs() > 1e-4 * a || ortho > 1e-4 * a * a {
                return Err(ctx.err(n.pos, ErrorKind::Transform, "a sphere's to_world may only rotate, translate and scale uniformly (non-uniform scale or shear is not allowed, as in Mitsuba)"));
            }
            ShapeGeometry::Sphere {
                center: ctx.place_point(to_world_f64.transform_point3(center)),
                radius: radius * a,
                flip_normals: flip,
            }
        }
        _ => {
            let (file, pos) = p.string("filename")?.ok_or_else(|| {
                let msg = format!("an {ty} shape needs <string name=\"filename\" value=\"...\"/>");
                ctx.err(n.pos, ErrorKind::Structure, msg)
            })?;
            // Mitsuba flips an OBJ's v by default (most OBJ files count it from the bottom).
            let o = MeshOptions {
                face_normals: p.boolean("face_normals", false)?,
                flip_tex_coords: ty == "obj" && p.boolean("flip_tex_coords", true)?
                    || ty == "ply" && p.boolean("flip_tex_coords", false)?,
                shape_index: if ty == "serialized" {
                    p.int_in("shape_index", 0, 0, u32::MAX as i64)? as u32
                } else {
                    0
                },
            };
            ShapeGeometry::Mesh(transform_mesh(
                load_mesh(ctx, ty, &file, pos, &o)?,
                to_world,
                flip,
            ))
        }
    })
}
