//! Stanford PLY meshes, as Mitsuba 3's `ply` shape reads them: ASCII or binary (either byte
//! order), a `vertex` element with `x`, `y`, `z` (and `nx`, `ny`, `nz` if every vertex has
//! them), and a `face` element whose `vertex_indices` (or `vertex_index`) lists are polygons,
//! fanned into triangles. Other elements and properties (colours, texture coordinates) are
//! read past. Every mistake is located: `file:line:col` in the header and in ASCII data, the
//! byte offset in binary data. Counts are checked against the file's size before anything is
//! allocated, so a header cannot ask for more memory than its file could fill.

use crate::obj::ObjMesh;
use crate::{ErrorKind, LoadError};
use glam::Vec3;

/// The most vertices or faces a mesh may have (indices are 32-bit).
const MAX_ELEMENTS: u64 = u32::MAX as u64 - 1;

/// A scalar type of the format, by its size in bytes and how to read it.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    /// The value of `b` (exactly [`Scalar::size`] bytes) in this type.
    fn read(self, b: &[u8], big: bool) -> f64 {
        macro_rules! num {
            ($t:ty) => {{
                let a = b.try_into().expect("sized by Scalar::size");
                (if big {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }) as f64
            }};
        }
        match self {
            Scalar::I8 => b[0] as i8 as f64,
            Scalar::U8 => b[0] as f64,
            Scalar::I16 => num!(i16),
            Scalar::U16 => num!(u16),
            Scalar::I32 => num!(i32),
            Scalar::U32 => num!(u32),
            Scalar::F32 => num!(f32),
            Scalar::F64 => num!(f64),
        }
    }
}

/// One property of an element: a scalar, or a list (its count's type, its items' type).
#[derive(Clone, Debug)]
struct Property {
    name: String,
    kind: Scalar,
    list: Option<Scalar>,
}

/// An element of the header: its name, count and properties.
#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: u64,
    properties: Vec<Property>,
    /// The header line that declares it (for errors about it).
    line: usize,
}

/// The data's encoding.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Format {
    Ascii,
    Binary { big: bool },
}

/// Where the reader is, for errors.
struct At<'a> {
    file: &'a str,
}

impl At<'_> {
    fn err(&self, line: usize, col: usize, msg: impl Into<String>) -> LoadError {
        LoadError::at(self.file, (line, col), ErrorKind::Mesh, msg.into())
    }
}

/// The header: format, elements, and the byte offset where the data starts.
struct Header {
    format: Format,
    elements: Vec<Element>,
    data_start: usize,
    /// The line the data starts on (ASCII data is located by line).
    data_line: usize,
}

/// Reads the header of `bytes`.
fn header(bytes: &[u8], at: &At) -> Result<Header, LoadError> {
    let mut pos = 0;
    let mut line_no = 0;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some(len) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err(at.err(line_no + 1, 1, "the PLY header has no end_header line"));
        };
        line_no += 1;
        let raw = &bytes[pos..pos + len];
        pos += len + 1;
        let line = std::str::from_utf8(raw)
            .map_err(|_| at.err(line_no, 1, "the PLY header is not text"))?
            .trim_end_matches('\r');
        let words: Vec<&str> = line.split_whitespace().collect();
        let col = |i: usize| line.find(words[i]).map_or(1, |c| c + 1);
        if line_no == 1 {
            if line.trim() != "ply" {
                return Err(at.err(1, 1, "not a PLY file: the first line must be 'ply'"));
            }
            continue;
        }
        match words.first().copied() {
            None | Some("comment") | Some("obj_info") => {}
            Some("format") => format = Some(match words.get(1).copied() {
                Some("ascii") => Format::Ascii,
                Some("binary_little_endian") => Format::Binary { big: false },
                Some("binary_big_endian") => Format::Binary { big: true },
                _ => return Err(at.err(
                    line_no,
                    col(0),
                    "unknown PLY format (allowed: ascii, binary_little_endian, binary_big_endian)",
                )),
            }),
            Some("element") => {
                let count = words.get(2).and_then(|c| c.parse::<u64>().ok());
                let (Some(name), Some(count)) = (words.get(1), count) else {
                    return Err(at.err(line_no, col(0), "an element line is 'element NAME COUNT'"));
                };
                if count > MAX_ELEMENTS {
                    let msg = format!("element {name} has {count} entries; at most {MAX_ELEMENTS}");
                    return Err(LoadError {
                        kind: ErrorKind::Limit,
                        ..at.err(line_no, col(2), msg)
                    });
                }
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    properties: Vec::new(),
                    line: line_no,
                });
            }
            Some("property") => {
                let Some(element) = elements.last_mut() else {
                    return Err(at.err(line_no, col(0), "a property before any element"));
                };
                let types =
                    "char, uchar, short, ushort, int, uint, float, double (or int8 … float64)";
                let scalar = |i: usize| {
                    words.get(i).and_then(|w| Scalar::parse(w)).ok_or_else(|| {
                        at.err(
                            line_no,
                            if i < words.len() {
                                col(i)
                            } else {
                                line.len() + 1
                            },
                            format!("unknown PLY type (allowed: {types})"),
                        )
                    })
                };
                let property = if words.get(1) == Some(&"list") {
                    let (count, item) = (scalar(2)?, scalar(3)?);
                    if matches!(count, Scalar::F32 | Scalar::F64) {
                        return Err(at.err(
                            line_no,
                            col(2),
                            "a list's count must be an integer type",
                        ));
                    }
                    Property {
                        name: words.get(4).unwrap_or(&"").to_string(),
                        kind: item,
                        list: Some(count),
                    }
                } else {
                    Property {
                        name: words.get(2).unwrap_or(&"").to_string(),
                        kind: scalar(1)?,
                        list: None,
                    }
                };
                element.properties.push(property);
            }
            Some("end_header") => break,
            Some(other) => {
                let msg = format!(
                    "unknown PLY header line '{other}' (allowed: format, element, property, comment, end_header)"
                );
                return Err(at.err(line_no, col(0), msg));
            }
        }
    }
    let format = format.ok_or_else(|| at.err(2, 1, "the PLY header has no format line"))?;
    Ok(Header {
        format,
        elements,
        data_start: pos,
        data_line: line_no + 1,
    })
}

/// Reads the values of the data, one element entry at a time, in either encoding.
struct Data<'a> {
    bytes: &'a [u8],
    pos: usize,
    format: Format,
    /// ASCII: the words of the current line, its number, and the next word's index.
    words: Vec<&'a str>,
    line: usize,
    next: usize,
    at: At<'a>,
}

impl<'a> Data<'a> {
    /// The error for data that ends early or is not a number, where the reader is.
    fn err(&self, msg: impl Into<String>) -> LoadError {
        match self.format {
            Format::Ascii => self.at.err(self.line, 1, msg),
            Format::Binary { .. } => LoadError::at(
                self.at.file,
                (0, 0),
                ErrorKind::Mesh,
                format!("at byte {}: {}", self.pos, msg.into()),
            ),
        }
    }

    /// Starts the next entry (ASCII: one entry a line).
    fn begin(&mut self, what: &str) -> Result<(), LoadError> {
        if self.format != Format::Ascii {
            return Ok(());
        }
        loop {
            // The rest of the data, one line of it an entry.
            let rest = self.bytes.get(self.pos..).unwrap_or_default();
            if rest.is_empty() {
                return Err(self.err(format!("the file ends before {what}")));
            }
            let end = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
            let raw = &rest[..end];
            self.pos += (end + 1).min(rest.len());
            self.line += 1;
            let text =
                std::str::from_utf8(raw).map_err(|_| self.err("the PLY data is not text"))?;
            self.words = text.split_whitespace().collect();
            self.next = 0;
            if !self.words.is_empty() {
                return Ok(());
            }
        }
    }

    /// The next value, of type `kind`.
    fn value(&mut self, kind: Scalar, what: &str) -> Result<f64, LoadError> {
        match self.format {
            Format::Ascii => {
                let Some(word) = self.words.get(self.next) else {
                    return Err(self.err(format!("too few values for {what}")));
                };
                self.next += 1;
                word.parse::<f64>()
                    .map_err(|_| self.err(format!("'{word}' is not a number ({what})")))
            }
            Format::Binary { big } => {
                let n = kind.size();
                let Some(b) = self.bytes.get(self.pos..self.pos + n) else {
                    return Err(self.err(format!("the file ends inside {what}")));
                };
                self.pos += n;
                Ok(kind.read(b, big))
            }
        }
    }

    /// Ends an entry: an ASCII line must hold nothing more.
    fn end(&mut self, what: &str) -> Result<(), LoadError> {
        if self.format == Format::Ascii && self.next < self.words.len() {
            return Err(self.err(format!("more values than {what} has")));
        }
        Ok(())
    }
}

/// Parses a PLY file's bytes; `file` names it in errors.
pub fn parse_ply(bytes: &[u8], file: &str) -> Result<ObjMesh, LoadError> {
    let at = At { file };
    let h = header(bytes, &at)?;
    let vertex = h.elements.iter().position(|e| e.name == "vertex");
    let Some(vertex) = vertex else {
        return Err(at.err(1, 1, "the PLY file has no vertex element"));
    };
    // Nothing is allocated for more entries than the data could hold (a byte or a line each).
    let room = (bytes.len() - h.data_start) as u64;
    for e in &h.elements {
        if e.count > room {
            let msg = format!(
                "element {} claims {} entries but the file holds only {room} bytes after its header",
                e.name, e.count
            );
            return Err(at.err(e.line, 1, msg));
        }
    }
    let find = |e: &Element, name: &str| {
        e.properties
            .iter()
            .position(|p| p.name == name && p.list.is_none())
    };
    let v = &h.elements[vertex];
    let [x, y, z] = ["x", "y", "z"].map(|n| find(v, n));
    let (Some(x), Some(y), Some(z)) = (x, y, z) else {
        return Err(at.err(v.line, 1, "the vertex element needs x, y and z properties"));
    };
    let normal = match ["nx", "ny", "nz"].map(|n| find(v, n)) {
        [Some(a), Some(b), Some(c)] => Some([a, b, c]),
        _ => None,
    };
    // Mitsuba's names for texture coordinates, in the order it looks for them.
    let uv = [["u", "v"], ["texture_u", "texture_v"], ["s", "t"]]
        .iter()
        .find_map(|[a, b]| Some([find(v, a)?, find(v, b)?]));
    let mut mesh = ObjMesh {
        positions: Vec::with_capacity(v.count as usize),
        normals: normal.map(|_| Vec::with_capacity(v.count as usize)),
        uvs: uv.map(|_| Vec::with_capacity(v.count as usize)),
        triangles: Vec::new(),
    };
    let mut data = Data {
        bytes,
        pos: h.data_start,
        format: h.format,
        words: Vec::new(),
        line: h.data_line - 1,
        next: 0,
        at: At { file },
    };
    for (ei, e) in h.elements.iter().enumerate() {
        let is_face = e.name == "face";
        let indices = e.properties.iter().position(|p| {
            p.list.is_some() && (p.name == "vertex_indices" || p.name == "vertex_index")
        });
        let mut values = vec![0.0f64; e.properties.len()];
        for i in 0..e.count {
            let what = format!("{} {i}", e.name);
            data.begin(&what)?;
            for (pi, p) in e.properties.iter().enumerate() {
                let Some(count_type) = p.list else {
                    values[pi] = data.value(p.kind, &what)?;
                    continue;
                };
                let n = data.value(count_type, &what)?;
                if !(0.0..=1024.0).contains(&n) || n.fract() != 0.0 {
                    return Err(data.err(format!("{what} lists {n} items (allowed: 0 to 1024)")));
                }
                let mut polygon = Vec::with_capacity(n as usize);
                for _ in 0..n as usize {
                    polygon.push(data.value(p.kind, &what)?);
                }
                if is_face && Some(pi) == indices {
                    face(&mut mesh, &polygon, v.count, &data, &what)?;
                }
            }
            data.end(&what)?;
            if ei == vertex {
                let get = |k: usize| values[k] as f32;
                let p = Vec3::new(get(x), get(y), get(z));
                if !p.is_finite() {
                    return Err(data.err(format!("{what} is not a finite position")));
                }
                mesh.positions.push(p);
                if let (Some(n), Some([a, b, c])) = (&mut mesh.normals, normal) {
                    n.push(Vec3::new(get(a), get(b), get(c)));
                }
                if let (Some(t), Some([a, b])) = (&mut mesh.uvs, uv) {
                    t.push(glam::Vec2::new(get(a), get(b)));
                }
            }
        }
    }
    if mesh.triangles.is_empty() {
        return Err(at.err(1, 1, "the mesh has no faces"));
    }
    Ok(mesh)
}

/// Adds the polygon `corners` (vertex indices) of entry `what` to `mesh`, fanned into triangles.
fn face(
    mesh: &mut ObjMesh,
    corners: &[f64],
    vertices: u64,
    data: &Data,
    what: &str,
) -> Result<(), LoadError> {
    let mut idx = Vec::with_capacity(corners.len());
    for &c in corners {
        if !(c >= 0.0 && c < vertices as f64 && c.fract() == 0.0) {
            return Err(data.err(format!(
                "{what} refers to vertex {c}; the file has {vertices}"
            )));
        }
        idx.push(c as u32);
    }
    if idx.len() < 3 {
        return Err(data.err(format!(
            "{what} has {} corners; a face needs at least 3",
            idx.len()
        )));
    }
    for k in 1..idx.len() - 1 {
        mesh.triangles.push([idx[0], idx[k], idx[k + 1]]);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square (one quad) and a triangle over it, as an ASCII PLY with normals.
    const ASCII: &str = "ply\nformat ascii 1.0\ncomment a quad and a triangle\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n0.5 0.5 1 0 0 1\n4 0 1 2 3\n3 0 1 4\n";

    /// The same mesh in binary, `big`-endian or not.
    fn binary(big: bool) -> Vec<u8> {
        let order = if big {
            "binary_big_endian"
        } else {
            "binary_little_endian"
        };
        let head = ASCII.replace("format ascii 1.0", &format!("format {order} 1.0"));
        let end = head.find("end_header\n").unwrap() + 11;
        let mut out = head.as_bytes()[..end].to_vec();
        let f32s = |v: &[f32], out: &mut Vec<u8>| {
            for x in v {
                out.extend(if big {
                    x.to_be_bytes()
                } else {
                    x.to_le_bytes()
                });
            }
        };
        for p in [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.5, 0.5, 1.0],
        ] {
            f32s(&p, &mut out);
            f32s(&[0.0, 0.0, 1.0], &mut out);
        }
        for face in [&[0i32, 1, 2, 3][..], &[0, 1, 4]] {
            out.push(face.len() as u8);
            for i in face {
                out.extend(if big {
                    i.to_be_bytes()
                } else {
                    i.to_le_bytes()
                });
            }
        }
        out
    }

    #[test]
    fn ascii_and_both_binary_orders_read_the_same_mesh() {
        let a = parse_ply(ASCII.as_bytes(), "a.ply").unwrap();
        assert_eq!(a.positions.len(), 5);
        assert_eq!(
            a.triangles,
            [[0, 1, 2], [0, 2, 3], [0, 1, 4]],
            "the quad fanned"
        );
        assert_eq!(a.normals.as_ref().unwrap()[4], Vec3::Z);
        assert_eq!(parse_ply(&binary(false), "le.ply").unwrap(), a);
        assert_eq!(parse_ply(&binary(true), "be.ply").unwrap(), a);
    }

    #[test]
    fn other_elements_and_properties_are_read_past() {
        let text = ASCII
            .replace(
                "property float nz\n",
                "property float nz\nproperty uchar red\nproperty list uchar float uvs\n",
            )
            .replace(" 0 0 1\n", " 0 0 1 255 2 0.5 0.5\n")
            .replace(
                "end_header\n",
                "element edge 1\nproperty int a\nproperty int b\nend_header\n",
            )
            + "0 1\n";
        let m = parse_ply(text.as_bytes(), "x.ply").unwrap();
        assert_eq!((m.positions.len(), m.triangles.len()), (5, 3));
    }

    #[test]
    fn mistakes_are_located() {
        let bad = |text: String, line: usize, words: &str| {
            let e = parse_ply(text.as_bytes(), "m.ply").unwrap_err();
            assert_eq!((e.kind, e.line), (ErrorKind::Mesh, line), "{e}");
            assert!(e.message.contains(words), "{e}");
        };
        bad("obj\n".into(), 1, "first line must be 'ply'");
        // Each a one-word change to the good file, the line it breaks and what the error says.
        let broken = [
            ("format ascii", "format utf16", 2, "unknown PLY format"),
            ("property float y", "property real y", 6, "unknown PLY type"),
            ("3 0 1 4", "3 0 1 9", 20, "refers to vertex 9"),
            (
                "0.5 0.5 1 0 0 1",
                "0.5 nope 1 0 0 1",
                18,
                "'nope' is not a number",
            ),
            (
                "element face 2",
                "element face 900000",
                11,
                "claims 900000 entries",
            ),
            ("end_header\n", "", 13, "unknown PLY header line '0'"),
        ];
        for (from, to, line, words) in broken {
            bad(ASCII.replace(from, to), line, words);
        }
        bad("ply\nformat ascii 1.0\n".into(), 3, "no end_header");
        let mut cut = binary(false);
        cut.truncate(cut.len() - 3);
        let e = parse_ply(&cut, "cut.ply").unwrap_err();
        assert!(
            e.message.contains("at byte") && e.message.contains("ends inside face 1"),
            "{e}"
        );
    }
}
