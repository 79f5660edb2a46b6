//! Wavefront OBJ meshes: the subset a renderer needs (`v`, `vn`, `f`), every mistake reported at
//! its `file:line:col` in the OBJ file.
//!
//! Faces are polygons of `v`, `v/vt`, `v//vn` or `v/vt/vn` corners, 1-based or negative
//! (relative to the end) indices, fanned into triangles. Texture coordinates, groups, objects,
//! materials, smoothing groups, lines and points are read past: they change nothing here.
//! Each distinct (position, normal) pair becomes one vertex, so normals given per corner survive.

use crate::{ErrorKind, LoadError};
use glam::{Vec2, Vec3};
use std::collections::HashMap;

/// A triangle mesh read from an OBJ file, in the file's coordinates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// One normal per vertex, if every face corner gave one.
    pub normals: Option<Vec<Vec3>>,
    /// One texture coordinate per vertex, if every face corner gave one, as the file gives it
    /// (the shape flips `v` if `flip_tex_coords` says so).
    pub uvs: Option<Vec<Vec2>>,
    /// Triangles, as indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
}

impl ObjMesh {
    /// True if every triangle indexes a vertex, every vertex is finite and the per-vertex
    /// lists hold one entry per vertex: what every mesh reader must return (the fuzz targets
    /// check it on whatever they are fed).
    pub fn is_consistent(&self) -> bool {
        let n = self.positions.len();
        self.triangles.iter().flatten().all(|&i| (i as usize) < n)
            && self.positions.iter().all(|p| p.is_finite())
            && self.normals.as_ref().is_none_or(|v| v.len() == n)
            && self.uvs.as_ref().is_none_or(|v| v.len() == n)
    }
}

/// The most vertices or triangles a mesh may have (indices are 32-bit).
const MAX_ELEMENTS: usize = u32::MAX as usize - 1;

/// Parses OBJ text; `file` names it in errors.
pub fn parse_obj(text: &str, file: &str) -> Result<ObjMesh, LoadError> {
    let mut r = ObjReader::default();
    // Lines may continue with a trailing backslash; columns stay those of the physical line.
    for (i, raw) in text.lines().enumerate() {
        let at = Line {
            file,
            line: i + 1,
            end: raw.len() + 1,
        };
        let content = raw.split('#').next().unwrap_or("");
        let mut words = tokens(content);
        let Some((_, keyword)) = words.next() else {
            continue;
        };
        match keyword {
            "v" | "vn" | "vt" => r.vertex(keyword, &mut words, &at)?,
            "f" => r.face(&mut words, &at)?,
            // Read past: parameter-space vertices, grouping, materials, smoothing, and lines,
            // points and curves (nothing a surface renderer draws).
            "vp" | "o" | "g" | "s" | "mtllib" | "usemtl" | "l" | "p" | "cstype" | "deg"
            | "curv" | "curv2" | "surf" | "parm" | "trim" | "hole" | "end" | "mg" | "lod"
            | "bevel" | "c_interp" | "d_interp" | "shadow_obj" | "trace_obj" => {}
            other => {
                return Err(at.err(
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
    let mut mesh = r.mesh;
    if mesh.triangles.is_empty() {
        let message = "the mesh has no faces".to_string();
        return Err(LoadError::at(file, (1, 1), ErrorKind::Mesh, message));
    }
    if r.all_have_normals {
        mesh.normals = Some(r.mesh_normals);
    }
    if r.all_have_uvs {
        mesh.uvs = Some(r.mesh_uvs);
    }
    Ok(mesh)
}

/// The line being read, for errors: the file, its number, and the column past its end.
struct Line<'a> {
    file: &'a str,
    line: usize,
    end: usize,
}

impl Line<'_> {
    /// An error at column `col` of this line.
    fn err(&self, col: usize, kind: ErrorKind, message: String) -> LoadError {
        LoadError::at(self.file, (self.line, col), kind, message)
    }
}

/// What the reader has seen so far.
struct ObjReader {
    /// The file's `v`, `vn` and `vt` lists.
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    /// The mesh: one vertex per distinct (position, normal, uv) triple the faces use.
    mesh: ObjMesh,
    mesh_normals: Vec<Vec3>,
    mesh_uvs: Vec<Vec2>,
    /// True while every face corner has a normal.
    all_have_normals: bool,
    /// True while every face corner has a texture coordinate.
    all_have_uvs: bool,
    vertex_of: HashMap<(u32, u32, u32), u32>,
    /// The current face's corners (reused).
    corners: Vec<u32>,
}

impl Default for ObjReader {
    fn default() -> Self {
        Self {
            positions: Vec::new(),
            normals: Vec::new(),
            uvs: Vec::new(),
            mesh: ObjMesh::default(),
            mesh_normals: Vec::new(),
            mesh_uvs: Vec::new(),
            all_have_normals: true,
            all_have_uvs: true,
            vertex_of: HashMap::new(),
            corners: Vec::new(),
        }
    }
}

impl ObjReader {
    /// A `v` (position) or `vn` (normal) line: three finite numbers; a `vt` line: two.
    fn vertex<'w>(
        &mut self,
        keyword: &str,
        words: &mut impl Iterator<Item = (usize, &'w str)>,
        at: &Line,
    ) -> Result<(), LoadError> {
        let mut xyz = [0.0f32; 3];
        let wanted = if keyword == "vt" { 2 } else { 3 };
        for (k, c) in xyz.iter_mut().take(wanted).enumerate() {
            let Some((col, w)) = words.next() else {
                let count = if wanted == 2 { "two" } else { "three" };
                return Err(at.err(
                    at.end,
                    ErrorKind::Mesh,
                    format!("'{keyword}' needs {count} numbers, found {k}"),
                ));
            };
            *c = match w.parse::<f32>() {
                Ok(v) if v.is_finite() => v,
                Ok(_) => {
                    return Err(at.err(
                        col,
                        ErrorKind::Mesh,
                        format!("'{w}' is not a finite number (a NaN or infinite vertex)"),
                    ));
                }
                Err(_) => {
                    return Err(at.err(col, ErrorKind::Mesh, format!("'{w}' is not a number")));
                }
            };
        }
        // A fourth number (w, or a vertex colour's start) is allowed and ignored.
        let v = Vec3::from(xyz);
        if keyword == "vt" {
            if self.uvs.len() >= MAX_ELEMENTS {
                return Err(at.err(1, ErrorKind::Limit, "more than 2³² − 2 vertices".into()));
            }
            self.uvs.push(Vec2::new(v.x, v.y));
            return Ok(());
        }
        let list = if keyword == "v" {
            &mut self.positions
        } else {
            &mut self.normals
        };
        if list.len() >= MAX_ELEMENTS {
            return Err(at.err(1, ErrorKind::Limit, "more than 2³² − 2 vertices".into()));
        }
        list.push(v);
        Ok(())
    }

    /// An `f` line: three or more corners (`v`, `v/vt`, `v//vn`, `v/vt/vn`, indices from 1 or
    /// negative from the end), fanned into triangles.
    fn face<'w>(
        &mut self,
        words: &mut impl Iterator<Item = (usize, &'w str)>,
        at: &Line,
    ) -> Result<(), LoadError> {
        self.corners.clear();
        for (col, w) in words {
            let mut parts = w.split('/');
            let v = parts.next().unwrap_or("");
            // A file without `vt` lines has nothing to refer to: its corners' vt are ignored.
            let vt = parts
                .next()
                .filter(|s| !s.is_empty() && !self.uvs.is_empty());
            let vn = parts.next().filter(|s| !s.is_empty());
            if parts.next().is_some() {
                return Err(at.err(
                    col,
                    ErrorKind::Mesh,
                    format!(
                        "face corner '{w}' has more than three parts (allowed: v, v/vt, v//vn, v/vt/vn)"
                    ),
                ));
            }
            // Each part of the corner by the same rule, its error naming which part it was.
            let lookup = |text: &str, len: usize, part: &str| {
                index(text, len).map_err(|m| {
                    at.err(
                        col,
                        ErrorKind::Mesh,
                        format!("face corner '{w}'{part}: {m}"),
                    )
                })
            };
            let vi = lookup(v, self.positions.len(), "")?;
            let ni = vn
                .map(|n| lookup(n, self.normals.len(), " normal"))
                .transpose()?;
            let ti = vt
                .map(|t| lookup(t, self.uvs.len(), " texture coordinate"))
                .transpose()?;
            self.all_have_normals &= ni.is_some();
            self.all_have_uvs &= ti.is_some();
            let key = (vi, ni.map_or(u32::MAX, |n| n), ti.map_or(u32::MAX, |t| t));
            let next = self.mesh.positions.len() as u32;
            let id = *self.vertex_of.entry(key).or_insert(next);
            if id == next {
                if self.mesh.positions.len() >= MAX_ELEMENTS {
                    return Err(at.err(col, ErrorKind::Limit, "more than 2³² − 2 vertices".into()));
                }
                self.mesh.positions.push(self.positions[vi as usize]);
                self.mesh_normals
                    .push(ni.map_or(Vec3::ZERO, |n| self.normals[n as usize]));
                self.mesh_uvs
                    .push(ti.map_or(Vec2::ZERO, |t| self.uvs[t as usize]));
            }
            self.corners.push(id);
        }
        if self.corners.len() < 3 {
            return Err(at.err(
                1,
                ErrorKind::Mesh,
                format!(
                    "a face needs at least three corners, found {}",
                    self.corners.len()
                ),
            ));
        }
        for k in 1..self.corners.len() - 1 {
            if self.mesh.triangles.len() >= MAX_ELEMENTS {
                return Err(at.err(1, ErrorKind::Limit, "more than 2³² − 2 triangles".into()));
            }
            self.mesh
                .triangles
                .push([self.corners[0], self.corners[k], self.corners[k + 1]]);
        }
        Ok(())
    }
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
