//! Wavefront OBJ meshes: the subset a renderer needs (`v`, `vn`, `f`), every mistake reported at
//! its `file:line:col` in the OBJ file.
//!
//! Faces are polygons of `v`, `v/vt`, `v//vn` or `v/vt/vn` corners, 1-based or negative
//! (relative to the end) indices, fanned into triangles. Texture coordinates, groups, objects,
//! materials, smoothing groups, lines and points are read past: they change nothing here.
//! Each distinct (position, normal) pair becomes one vertex, so normals given per corner survive.

use crate::{ErrorKind, LoadError};
use glam::Vec3;
use std::collections::HashMap;

/// A triangle mesh read from an OBJ file, in the file's coordinates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// One normal per vertex, if every face corner gave one.
    pub normals: Option<Vec<Vec3>>,
    /// Triangles, as indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
}

/// The most vertices or triangles a mesh may have (indices are 32-bit).
const MAX_ELEMENTS: usize = u32::MAX as usize - 1;

/// Parses OBJ text; `file` names it in errors.
pub fn parse_obj(text: &str, file: &str) -> Result<ObjMesh, LoadError> {
    let mut positions: Vec<Vec3> = Vec::new();
    let mut normals: Vec<Vec3> = Vec::new();
    let mut mesh = ObjMesh::default();
    let mut mesh_normals: Vec<Vec3> = Vec::new();
    let mut all_have_normals = true;
    let mut vertex_of: HashMap<(u32, u32), u32> = HashMap::new();
    let mut corners: Vec<u32> = Vec::new();
    // Lines may continue with a trailing backslash; columns stay those of the physical line.
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let err = |col: usize, kind: ErrorKind, msg: String| LoadError {
            file: file.to_string(),
            line,
            col,
            kind,
            message: msg,
        };
        let content = raw.split('#').next().unwrap_or("");
        let mut words = tokens(content);
        let Some((_, keyword)) = words.next() else {
            continue;
        };
        match keyword {
            "v" | "vn" => {
                let mut xyz = [0.0f32; 3];
                for (k, c) in xyz.iter_mut().enumerate() {
                    let Some((col, w)) = words.next() else {
                        return Err(err(
                            raw.len() + 1,
                            ErrorKind::Mesh,
                            format!("'{keyword}' needs three numbers, found {k}"),
                        ));
                    };
                    *c = match w.parse::<f32>() {
                        Ok(v) if v.is_finite() => v,
                        Ok(_) => {
                            return Err(err(
                                col,
                                ErrorKind::Mesh,
                                format!("'{w}' is not a finite number (a NaN or infinite vertex)"),
                            ));
                        }
                        Err(_) => {
                            return Err(err(
                                col,
                                ErrorKind::Mesh,
                                format!("'{w}' is not a number"),
                            ));
                        }
                    };
                }
                // A fourth number (w, or a vertex colour's start) is allowed and ignored.
                let v = Vec3::from(xyz);
                let list = if keyword == "v" {
                    &mut positions
                } else {
                    &mut normals
                };
                if list.len() >= MAX_ELEMENTS {
                    return Err(err(
                        1,
                        ErrorKind::Limit,
                        "more than 2³² − 2 vertices".into(),
                    ));
                }
                list.push(v);
            }
            "f" => {
                corners.clear();
                for (col, w) in words.by_ref() {
                    let mut parts = w.split('/');
                    let v = parts.next().unwrap_or("");
                    let _vt = parts.next();
                    let vn = parts.next().filter(|s| !s.is_empty());
                    if parts.next().is_some() {
                        return Err(err(
                            col,
                            ErrorKind::Mesh,
                            format!(
                                "face corner '{w}' has more than three parts (allowed: v, v/vt, v//vn, v/vt/vn)"
                            ),
                        ));
                    }
                    let vi = index(v, positions.len()).map_err(|m| {
                        err(col, ErrorKind::Mesh, format!("face corner '{w}': {m}"))
                    })?;
                    let ni = match vn {
                        Some(n) => Some(index(n, normals.len()).map_err(|m| {
                            err(
                                col,
                                ErrorKind::Mesh,
                                format!("face corner '{w}' normal: {m}"),
                            )
                        })?),
                        None => None,
                    };
                    all_have_normals &= ni.is_some();
                    let key = (vi, ni.map_or(u32::MAX, |n| n));
                    let next = mesh.positions.len() as u32;
                    let id = *vertex_of.entry(key).or_insert(next);
                    if id == next {
                        if mesh.positions.len() >= MAX_ELEMENTS {
                            return Err(err(
                                col,
                                ErrorKind::Limit,
                                "more than 2³² − 2 vertices".into(),
                            ));
                        }
                        mesh.positions.push(positions[vi as usize]);
                        mesh_normals.push(ni.map_or(Vec3::ZERO, |n| normals[n as usize]));
                    }
                    corners.push(id);
                }
                if corners.len() < 3 {
                    return Err(err(
                        1,
                        ErrorKind::Mesh,
                        format!(
                            "a face needs at least three corners, found {}",
                            corners.len()
                        ),
                    ));
                }
                for k in 1..corners.len() - 1 {
                    if mesh.triangles.len() >= MAX_ELEMENTS {
                        return Err(err(
                            1,
                            ErrorKind::Limit,
                            "more than 2³² − 2 triangles".into(),
                        ));
                    }
                    mesh.triangles
                        .push([corners[0], corners[k], corners[k + 1]]);
                }
            }
            // Read past: texture coordinates, parameter-space vertices, grouping, materials,
            // smoothing, and lines, points and curves (nothing a surface renderer draws).
            "vt" | "vp" | "o" | "g" | "s" | "mtllib" | "usemtl" | "l" | "p" | "cstype" | "deg"
            | "curv" | "curv2" | "surf" | "parm" | "trim" | "hole" | "end" | "mg" | "lod"
            | "bevel" | "c_interp" | "d_interp" | "shadow_obj" | "trace_obj" => {}
            other => {
                return Err(err(
                    content.find(other).map_or(1, |c| c + 1),
                    ErrorKind::Mesh,
                    format!(
                        "unknown OBJ statement '{}' (allowed: v, vn, vt, f and grouping or material lines)",
                        other.chars().take(20).collect::<String>()
                    ),
                ));
            }
        }
    }
    if mesh.triangles.is_empty() {
        return Err(LoadError {
            file: file.to_string(),
            line: 1,
            col: 1,
            kind: ErrorKind::Mesh,
            message: "the mesh has no faces".into(),
        });
    }
    if all_have_normals {
        mesh.normals = Some(mesh_normals);
    }
    Ok(mesh)
}

/// The whitespace-separated words of a line, each with its 1-based column.
fn tokens(line: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut rest = line;
    let mut offset = 0;
    std::iter::from_fn(move || {
        let start = rest.find(|c: char| !c.is_whitespace())?;
        let tail = &rest[start..];
        let len = tail.find(char::is_whitespace).unwrap_or(tail.len());
        let word = &tail[..len];
        let col = line[..offset + start].chars().count() + 1;
        offset += start + len;
        rest = &tail[len..];
        Some((col, word))
    })
}

/// An OBJ index (1-based, or negative counting back from the last of `count` so far) as a
/// 0-based one.
fn index(s: &str, count: usize) -> Result<u32, String> {
    let i: i64 = s.parse().map_err(|_| format!("'{s}' is not an index"))?;
    let resolved = if i > 0 {
        i - 1
    } else if i < 0 {
        count as i64 + i
    } else {
        return Err("index 0 (OBJ indices start at 1)".into());
    };
    if resolved < 0 || resolved >= count as i64 {
        return Err(format!(
            "index {i} refers to no vertex (there are {count} so far)"
        ));
    }
    Ok(resolved as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_faces_with_every_corner_form() {
        let m = parse_obj(
            "# a quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n",
            "q.obj",
        )
        .unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(m.normals.as_ref().unwrap().len(), 4);
        let m = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3/1 -2/2 -1/3\n", "t.obj").unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2]]);
        assert!(m.normals.is_none());
    }

    #[test]
    fn every_mistake_is_located_in_the_obj_file() {
        let at = |text: &str| {
            let e = parse_obj(text, "m.obj").unwrap_err();
            (e.line, e.col, e.kind, e.message)
        };
        let (l, c, k, m) = at("v 0 0 0\nv 1 nan 0\n");
        assert_eq!((l, c, k), (2, 5, ErrorKind::Mesh));
        assert!(m.contains("'nan' is not a finite number"), "{m}");
        let (l, c, k, m) = at("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
        assert_eq!((l, c, k), (4, 7, ErrorKind::Mesh));
        assert!(
            m.contains("index 7 refers to no vertex (there are 3 so far)"),
            "{m}"
        );
        let (l, _, _, m) = at("v 0 0 0\nf 1 1\n");
        assert_eq!(l, 2);
        assert!(m.contains("at least three corners"), "{m}");
        let (_, _, _, m) = at("v 0 0 0\n");
        assert!(m.contains("no faces"), "{m}");
        let (l, c, _, m) = at("v 0 0 0\n  frobnicate 1\n");
        assert_eq!((l, c), (2, 3));
        assert!(m.contains("unknown OBJ statement 'frobnicate'"), "{m}");
        let (_, _, _, m) = at("v 0 0 0\nf 0 1 1\n");
        assert!(m.contains("index 0"), "{m}");
    }
}
