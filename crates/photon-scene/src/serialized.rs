//! Mitsuba's `.serialized` meshes: a file of zlib-compressed triangle meshes.
//!
//! The layout (little-endian), as Mitsuba 3 reads it: each mesh starts with the header
//! `u16 0x041C`, `u16` version 3 or 4, then a zlib stream holding `u32` flags (0x1 vertex
//! normals, 0x2 texture coordinates, 0x8 vertex colours, 0x1000 f32 / 0x2000 f64 values),
//! in version 4 a NUL-terminated name, `u64` vertex and triangle counts, the positions,
//! normals, texture coordinates and colours (each present per its flag), then `u32` indices.
//! A file of several meshes ends with a table of where each starts (`u32` in version 3, `u64`
//! in version 4) and their `u32` count; `shape_index` picks one.
//!
//! Errors name the file and the byte (of the file, or of the mesh's decompressed data).

use crate::obj::ObjMesh;
use crate::{ErrorKind, LoadError};
use glam::{Vec2, Vec3};
use std::io::Read;

/// The format's magic number.
const MAGIC: u16 = 0x041C;
/// zlib expands data at most about 1032 times: a mesh claiming more than that many bytes per
/// compressed byte is refused before anything is allocated.
const MAX_RATIO: u64 = 1100;

fn err(file: &str, msg: String) -> LoadError {
    LoadError::at(file, (0, 0), ErrorKind::Mesh, msg)
}

fn u16_at(b: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_le_bytes(b.get(at..at + 2)?.try_into().ok()?))
}

fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_le_bytes(b.get(at..at + 4)?.try_into().ok()?))
}

fn u64_at(b: &[u8], at: usize) -> Option<u64> {
    Some(u64::from_le_bytes(b.get(at..at + 8)?.try_into().ok()?))
}

/// Where mesh `index` starts, and the file's version.
fn mesh_start(b: &[u8], file: &str, index: u32) -> Result<(usize, u16), LoadError> {
    let bad = |msg: String| err(file, msg);
    let magic =
        u16_at(b, 0).ok_or_else(|| bad("the file is shorter than its 4-byte header".into()))?;
    if magic != MAGIC {
        return Err(bad(format!(
            "at byte 0: not a Mitsuba serialized mesh (starts with 0x{magic:04X}, expected 0x041C)"
        )));
    }
    let version = u16_at(b, 2).unwrap_or(0);
    if version != 3 && version != 4 {
        return Err(bad(format!(
            "at byte 2: serialized format version {version} (readable: 3, 4)"
        )));
    }
    if index == 0 {
        return Ok((0, version));
    }
    let n = b.len();
    let count = n
        .checked_sub(4)
        .and_then(|at| u32_at(b, at))
        .ok_or_else(|| bad("the file has no table of meshes at its end".into()))?;
    if index >= count {
        return Err(bad(format!(
            "shape_index {index} is out of range: the file holds {count} meshes (0 to {})",
            count.saturating_sub(1)
        )));
    }
    let entry = if version == 4 { 8 } else { 4 };
    let table = (count as usize)
        .checked_mul(entry)
        .and_then(|t| n.checked_sub(4 + t))
        .ok_or_else(|| {
            bad(format!(
                "the table of {count} meshes is longer than the file"
            ))
        })?;
    let at = table + index as usize * entry;
    let start = if version == 4 {
        u64_at(b, at).unwrap_or(u64::MAX)
    } else {
        u32_at(b, at).map_or(u64::MAX, u64::from)
    };
    if start >= n as u64 {
        return Err(bad(format!(
            "at byte {at}: mesh {index} starts at byte {start}, past the file's end ({n} bytes)"
        )));
    }
    let start = start as usize;
    if u16_at(b, start) != Some(MAGIC) {
        return Err(bad(format!(
            "at byte {start}: mesh {index} has no header there"
        )));
    }
    Ok((start, version))
}

/// A reader of the decompressed stream that counts bytes for errors.
struct Stream<'a> {
    z: flate2::read::ZlibDecoder<&'a [u8]>,
    read: u64,
    file: &'a str,
    index: u32,
}

impl Stream<'_> {
    fn bytes(&mut self, out: &mut [u8], what: &str) -> Result<(), LoadError> {
        self.z.read_exact(out).map_err(|e| {
            err(
                self.file,
                format!(
                    "mesh {} at decompressed byte {}: reading {what}, the data ends early or is damaged ({e})",
                    self.index, self.read
                ),
            )
        })?;
        self.read += out.len() as u64;
        Ok(())
    }

    fn u32(&mut self, what: &str) -> Result<u32, LoadError> {
        let mut b = [0; 4];
        self.bytes(&mut b, what)?;
        Ok(u32::from_le_bytes(b))
    }

    fn u64(&mut self, what: &str) -> Result<u64, LoadError> {
        let mut b = [0; 8];
        self.bytes(&mut b, what)?;
        Ok(u64::from_le_bytes(b))
    }

    /// `n` values of `dim` numbers each, in f64 or f32.
    fn values(
        &mut self,
        n: usize,
        dim: usize,
        double: bool,
        what: &str,
    ) -> Result<Vec<f32>, LoadError> {
        let size = if double { 8 } else { 4 };
        let mut raw = vec![0u8; n * dim * size];
        self.bytes(&mut raw, what)?;
        Ok(raw
            .chunks_exact(size)
            .map(|c| match c.try_into() {
                Ok(d) if double => f64::from_le_bytes(d) as f32,
                _ => f32::from_le_bytes([c[0], c[1], c[2], c[3]]),
            })
            .collect())
    }
}

/// Reads mesh `index` of the serialized file `bytes`; `file` names it in errors.
pub fn parse_serialized(bytes: &[u8], file: &str, index: u32) -> Result<ObjMesh, LoadError> {
    let (start, version) = mesh_start(bytes, file, index)?;
    let compressed = &bytes[start + 4..];
    let mut s = Stream {
        z: flate2::read::ZlibDecoder::new(compressed),
        read: 0,
        file,
        index,
    };
    let flags = s.u32("the flags")?;
    let double = flags & 0x2000 != 0;
    if version == 4 {
        // The mesh's name, NUL-terminated (up to 64 KiB).
        let mut b = [0u8; 1];
        for _ in 0..65536 {
            s.bytes(&mut b, "the mesh's name")?;
            if b[0] == 0 {
                break;
            }
        }
    }
    let nv = s.u64("the vertex count")?;
    let nf = s.u64("the triangle count")?;
    let limit = u32::MAX as u64 - 1;
    if nv > limit || nf > limit || nv == 0 || nf == 0 {
        return Err(err(
            file,
            format!(
                "mesh {index} claims {nv} vertices and {nf} triangles (allowed: 1 to {limit} of each)"
            ),
        ));
    }
    let per_vertex = [(1, 3), (0x1, 3), (0x2, 2), (0x8, 3)]
        .iter()
        .filter(|(f, _)| *f == 1 || flags & f != 0)
        .map(|(_, d)| d)
        .sum::<u64>()
        * if double { 8 } else { 4 };
    let needed = nv * per_vertex + nf * 12;
    if needed > (compressed.len() as u64).saturating_mul(MAX_RATIO) {
        return Err(err(
            file,
            format!(
                "mesh {index} claims {nv} vertices and {nf} triangles ({needed} bytes), more than its {} compressed bytes can hold",
                compressed.len()
            ),
        ));
    }
    let (nv, nf) = (nv as usize, nf as usize);
    let (at, size) = (s.read, if double { 8 } else { 4 });
    let p = s.values(nv, 3, double, "the positions")?;
    let positions: Vec<Vec3> = p.chunks_exact(3).map(Vec3::from_slice).collect();
    if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        let at = at + (i * 3 * size) as u64;
        return Err(err(
            file,
            format!("mesh {index} at decompressed byte {at}: vertex {i} is not a finite position"),
        ));
    }
    let normals = (flags & 0x1 != 0)
        .then(|| s.values(nv, 3, double, "the normals"))
        .transpose()?
        .map(|n| n.chunks_exact(3).map(Vec3::from_slice).collect());
    let uvs = (flags & 0x2 != 0)
        .then(|| s.values(nv, 2, double, "the texture coordinates"))
        .transpose()?
        .map(|t| t.chunks_exact(2).map(Vec2::from_slice).collect());
    if flags & 0x8 != 0 {
        s.values(nv, 3, double, "the vertex colours")?;
    }
    let mut raw = vec![0u8; nf * 12];
    let at = s.read;
    s.bytes(&mut raw, "the triangles")?;
    let mut triangles = Vec::with_capacity(nf);
    for (t, c) in raw.chunks_exact(12).enumerate() {
        let tri = [0, 4, 8].map(|o| u32::from_le_bytes([c[o], c[o + 1], c[o + 2], c[o + 3]]));
        if let Some(&bad) = tri.iter().find(|&&i| i as usize >= nv) {
            let at = at + t as u64 * 12;
            return Err(err(
                file,
                format!(
                    "mesh {index} at decompressed byte {at}: triangle {t} refers to vertex {bad}; the mesh has {nv}"
                ),
            ));
        }
        triangles.push(tri);
    }
    Ok(ObjMesh {
        positions,
        normals,
        uvs,
        triangles,
    })
}

/// The bytes of a serialized file holding `meshes` (positions, normals?, uvs?, triangles), in
/// `version` 3 or 4: for tests and the malformed-file corpus.
pub fn write_serialized(meshes: &[ObjMesh], version: u16) -> Vec<u8> {
    use flate2::{Compression, write::ZlibEncoder};
    use std::io::Write;
    let mut out = Vec::new();
    let mut starts = Vec::new();
    for m in meshes {
        starts.push(out.len() as u64);
        out.extend(MAGIC.to_le_bytes());
        out.extend(version.to_le_bytes());
        let mut d = Vec::new();
        let flags =
            0x1000 | m.normals.as_ref().map_or(0, |_| 0x1) | m.uvs.as_ref().map_or(0, |_| 0x2);
        d.extend((flags as u32).to_le_bytes());
        if version == 4 {
            d.extend(b"mesh\0");
        }
        d.extend((m.positions.len() as u64).to_le_bytes());
        d.extend((m.triangles.len() as u64).to_le_bytes());
        let floats = |d: &mut Vec<u8>, v: &[f32]| v.iter().for_each(|x| d.extend(x.to_le_bytes()));
        for p in &m.positions {
            floats(&mut d, &p.to_array());
        }
        for n in m.normals.iter().flatten() {
            floats(&mut d, &n.to_array());
        }
        for t in m.uvs.iter().flatten() {
            floats(&mut d, &t.to_array());
        }
        for t in &m.triangles {
            t.iter().for_each(|i| d.extend(i.to_le_bytes()));
        }
        let mut z = ZlibEncoder::new(Vec::new(), Compression::default());
        z.write_all(&d).expect("writing to memory");
        out.extend(z.finish().expect("writing to memory"));
    }
    for s in &starts {
        if version == 4 {
            out.extend(s.to_le_bytes());
        } else {
            out.extend((*s as u32).to_le_bytes());
        }
    }
    out.extend((meshes.len() as u32).to_le_bytes());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(uv: bool) -> ObjMesh {
        ObjMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
            normals: Some(vec![Vec3::Z; 4]),
            uvs: uv.then(|| vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y]),
            triangles: vec![[0, 1, 2], [0, 2, 3]],
        }
    }

    #[test]
    fn every_mesh_of_both_versions_reads_back() {
        let tri = ObjMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Z],
            normals: None,
            uvs: None,
            triangles: vec![[0, 1, 2]],
        };
        for version in [3, 4] {
            let bytes = write_serialized(&[square(true), tri.clone(), square(false)], version);
            let a = parse_serialized(&bytes, "m.serialized", 0).unwrap();
            assert_eq!(a.positions, square(true).positions);
            assert_eq!(a.uvs, square(true).uvs);
            assert_eq!(a.normals, square(true).normals);
            let b = parse_serialized(&bytes, "m.serialized", 1).unwrap();
            assert_eq!(
                (b.positions.len(), b.triangles, b.normals),
                (3, vec![[0, 1, 2]], None)
            );
            assert!(
                parse_serialized(&bytes, "m.serialized", 2)
                    .unwrap()
                    .uvs
                    .is_none()
            );
            let e = parse_serialized(&bytes, "m.serialized", 3).unwrap_err();
            assert!(e.message.contains("out of range"), "{}", e.message);
        }
    }

    #[test]
    fn damaged_files_are_refused_with_where() {
        let good = write_serialized(&[square(true)], 4);
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (vec![0x1C], "shorter than"),
            (b"PLY mesh".to_vec(), "not a Mitsuba serialized mesh"),
            ([&good[..2], &[9, 0], &good[4..]].concat(), "version 9"),
            (good[..good.len() / 2].to_vec(), "ends early"),
            (
                {
                    let mut b = good.clone();
                    b[10] ^= 0xFF;
                    b
                },
                "damaged",
            ),
        ];
        for (bytes, want) in cases {
            let e = parse_serialized(&bytes, "m.serialized", 0).unwrap_err();
            assert!(
                e.message.contains(want) || e.message.contains("ends early"),
                "{want}: {}",
                e.message
            );
            assert_eq!(e.file, "m.serialized");
        }
    }
}
