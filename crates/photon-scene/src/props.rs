//! Typed reading of an object's properties, with every unused one reported as an error.

use crate::spectrum::{Meaning, Spectrum};
use crate::transform::parse_transform;
use crate::xml::{Node, Source};
use crate::{ErrorKind, LoadError};
use glam::{DMat4, DVec3, Vec3};
use std::cell::Cell;

/// The property tags (Mitsuba's names).
pub const PROPERTY_TAGS: &[&str] = &[
    "integer",
    "float",
    "boolean",
    "string",
    "rgb",
    "spectrum",
    "point",
    "vector",
    "transform",
];

/// One property an object read while loading, with the default the loader's code gives it
/// when the file does not: what the book's table of every element's properties is made from.
#[derive(Clone, Debug, PartialEq)]
pub struct PropertyRead {
    /// The object, as messages name it: `<shape type="sphere">`.
    pub object: String,
    /// The property's name.
    pub name: String,
    /// The property tags it may be given as: `float`, `rgb`, …
    pub tags: &'static str,
    /// The default, as text; `None` where there is none (or it is derived from other values).
    pub default: Option<String>,
}

thread_local! {
    /// The reads being recorded on this thread, if any ([`record_property_reads`]).
    static READS: std::cell::RefCell<Option<Vec<PropertyRead>>> = const { std::cell::RefCell::new(None) };
}

/// Runs `f` (a load) and returns what it returned and every property read on the way, in order.
pub fn record_property_reads<T>(f: impl FnOnce() -> T) -> (T, Vec<PropertyRead>) {
    READS.with(|r| *r.borrow_mut() = Some(Vec::new()));
    let out = f();
    let reads = READS.with(|r| r.borrow_mut().take()).unwrap_or_default();
    (out, reads)
}

/// A colour default as the book writes it: one number for a grey.
fn colour_text(c: Vec3) -> String {
    if c.x == c.y && c.y == c.z {
        format!("{}", c.x)
    } else {
        format!("{}, {}, {}", c.x, c.y, c.z)
    }
}

/// The properties of one object element, read by name and type.
pub struct Props<'a> {
    pub src: &'a Source<'a>,
    pub node: &'a Node,
    /// What the object is called in messages, e.g. `<shape type="sphere">`.
    pub what: String,
    /// Accepted property names, for error messages.
    accepted: Vec<&'static str>,
    used: Vec<Cell<bool>>,
}

pub fn parse_floats(s: &str) -> Option<Vec<f32>> {
    Some(parse_doubles(s)?.into_iter().map(|v| v as f32).collect())
}

/// Numbers of a list in f64: positions and transforms are composed in double precision so a
/// scene far from the origin keeps its small details until it is recentred (see `build`).
pub fn parse_doubles(s: &str) -> Option<Vec<f64>> {
    s.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| t.parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect()
}

impl<'a> Props<'a> {
    pub fn new(
        src: &'a Source<'a>,
        node: &'a Node,
        what: String,
        accepted: &[&'static str],
    ) -> Self {
        let used = node
            .children
            .iter()
            .map(|c| Cell::new(!PROPERTY_TAGS.contains(&c.tag.as_str())))
            .collect();
        Self {
            src,
            node,
            what,
            accepted: accepted.to_vec(),
            used,
        }
    }

    fn err(&self, pos: usize, kind: ErrorKind, msg: String) -> LoadError {
        self.src.error(pos, kind, msg)
    }

    /// Marks property `name` used whatever its type, without reading it: where it is, if given
    /// (for properties read but not modelled).
    pub fn take(&self, name: &str) -> Option<usize> {
        self.note(name, "any", Some("read, not modelled".into()));
        let (i, c) = self.node.children.iter().enumerate().find(|(_, c)| {
            PROPERTY_TAGS.contains(&c.tag.as_str())
                && c.attr("name").map(|a| a.value.as_str()) == Some(name)
        })?;
        self.used[i].set(true);
        Some(c.pos)
    }

    /// The property node named `name`, marked used; checks its tag is one of `tags`.
    fn find(&self, name: &str, tags: &[&str]) -> Result<Option<&'a Node>, LoadError> {
        let mut found = None;
        for (i, c) in self.node.children.iter().enumerate() {
            if !PROPERTY_TAGS.contains(&c.tag.as_str())
                || c.attr("name").map(|a| a.value.as_str()) != Some(name)
            {
                continue;
            }
            if found.is_some() {
                return Err(self.err(
                    c.pos,
                    ErrorKind::Duplicate,
                    format!("property '{name}' of {} is given twice", self.what),
                ));
            }
            if !tags.contains(&c.tag.as_str()) {
                return Err(self.err(
                    c.pos,
                    ErrorKind::WrongType,
                    format!(
                        "property '{name}' of {} must be {}, not <{}>",
                        self.what,
                        tags.iter()
                            .map(|t| format!("<{t}>"))
                            .collect::<Vec<_>>()
                            .join(" or "),
                        c.tag
                    ),
                ));
            }
            self.used[i].set(true);
            found = Some(c);
        }
        Ok(found)
    }

    fn value_of(&self, n: &'a Node) -> Result<&'a crate::xml::Attr, LoadError> {
        n.attr("value").ok_or_else(|| {
            self.err(
                n.pos,
                ErrorKind::Structure,
                format!(
                    "<{}> property '{}' needs a value attribute",
                    n.tag,
                    n.attr("name").map_or("", |a| &a.value)
                ),
            )
        })
    }

    /// Where property `name`'s value is written (its `value` attribute, else its element; the
    /// object's own position if it is not given): what an error about its value points at.
    pub fn at(&self, name: &str) -> usize {
        self.node
            .children
            .iter()
            .find(|c| {
                PROPERTY_TAGS.contains(&c.tag.as_str())
                    && c.attr("name").map(|a| a.value.as_str()) == Some(name)
            })
            .map_or(self.node.pos, |c| c.attr("value").map_or(c.pos, |a| a.pos))
    }

    /// Records a read while [`record_property_reads`] runs (nothing otherwise).
    fn note(&self, name: &str, tags: &'static str, default: Option<String>) {
        READS.with(|r| {
            if let Some(v) = r.borrow_mut().as_mut() {
                v.push(PropertyRead {
                    object: self.what.clone(),
                    name: name.to_string(),
                    tags,
                    default,
                });
            }
        });
    }

    /// The tag of property `name`, if present (without marking it used).
    pub fn tag_of(&self, name: &str) -> Option<&'a str> {
        self.node
            .children
            .iter()
            .find(|c| {
                PROPERTY_TAGS.contains(&c.tag.as_str())
                    && c.attr("name").map(|a| a.value.as_str()) == Some(name)
            })
            .map(|c| c.tag.as_str())
    }

    pub fn float(&self, name: &str, default: f32) -> Result<f32, LoadError> {
        self.note(name, "float", Some(default.to_string()));
        Ok(self.read_float(name)?.unwrap_or(default))
    }

    pub fn float_opt(&self, name: &str) -> Result<Option<f32>, LoadError> {
        self.note(name, "float", None);
        self.read_float(name)
    }

    fn read_float(&self, name: &str) -> Result<Option<f32>, LoadError> {
        let Some(n) = self.find(name, &["float", "integer"])? else {
            return Ok(None);
        };
        let v = self.value_of(n)?;
        match v.value.trim().parse::<f32>() {
            Ok(x) if x.is_finite() => Ok(Some(x)),
            // NaN, infinity, or a number too large for f32: a number, but not a usable one.
            Ok(_) => Err(self.err(
                v.pos,
                ErrorKind::InvalidValue,
                format!(
                    "'{name}' of {}: '{}' is not a finite number",
                    self.what, v.value
                ),
            )),
            Err(_) => Err(self.err(
                v.pos,
                ErrorKind::WrongType,
                format!("'{name}' of {}: '{}' is not a number", self.what, v.value),
            )),
        }
    }

    pub fn int(&self, name: &str, default: i64) -> Result<i64, LoadError> {
        self.note(name, "integer", Some(default.to_string()));
        self.read_int(name, default)
    }

    fn read_int(&self, name: &str, default: i64) -> Result<i64, LoadError> {
        let Some(n) = self.find(name, &["integer"])? else {
            return Ok(default);
        };
        let v = self.value_of(n)?;
        v.value.trim().parse::<i64>().map_err(|_| {
            self.err(
                v.pos,
                ErrorKind::WrongType,
                format!("'{name}' of {}: '{}' is not an integer", self.what, v.value),
            )
        })
    }

    /// An integer within `lo..=hi`.
    pub fn int_in(&self, name: &str, default: i64, lo: i64, hi: i64) -> Result<i64, LoadError> {
        self.note(name, "integer", Some(default.to_string()));
        let v = self.read_int(name, default)?;
        if v < lo || v > hi {
            let pos = self
                .find(name, &["integer"])?
                .map_or(self.node.pos, |n| n.pos);
            return Err(self.err(
                pos,
                ErrorKind::InvalidValue,
                format!("'{name}' of {} is {v}; allowed: {lo} to {hi}", self.what),
            ));
        }
        Ok(v)
    }

    pub fn boolean(&self, name: &str, default: bool) -> Result<bool, LoadError> {
        self.note(name, "boolean", Some(default.to_string()));
        let Some(n) = self.find(name, &["boolean"])? else {
            return Ok(default);
        };
        let v = self.value_of(n)?;
        match v.value.trim() {
            "true" => Ok(true),
            "false" => Ok(false),
            other => Err(self.err(
                v.pos,
                ErrorKind::WrongType,
                format!(
                    "'{name}' of {}: '{other}' is not a boolean (allowed: true, false)",
                    self.what
                ),
            )),
        }
    }

    pub fn string(&self, name: &str) -> Result<Option<(String, usize)>, LoadError> {
        self.note(name, "string", None);
        let Some(n) = self.find(name, &["string"])? else {
            return Ok(None);
        };
        let v = self.value_of(n)?;
        Ok(Some((v.value.clone(), v.pos)))
    }

    /// A colour: `<rgb value="r, g, b">` (or one number for grey), or a `<float>` grey.
    fn read_rgb(&self, name: &str, default: Vec3) -> Result<Vec3, LoadError> {
        let Some(n) = self.find(name, &["rgb", "float", "spectrum"])? else {
            return Ok(default);
        };
        let v = self.value_of(n)?;
        if n.tag == "spectrum" {
            let s = Spectrum::parse(&v.value).map_err(|why| {
                let msg = format!(
                    "'{name}' of {}: {why} (allowed: one value, or wavelength:value pairs in nm)",
                    self.what
                );
                self.err(v.pos, ErrorKind::WrongType, msg)
            })?;
            return Ok(s.to_rgb(self.spectrum_meaning(name)));
        }
        match parse_floats(&v.value).as_deref() {
            Some([g]) => Ok(Vec3::splat(*g)),
            Some([r, g, b]) => Ok(Vec3::new(*r, *g, *b)),
            _ => Err(self.err(v.pos, ErrorKind::WrongType, format!("'{name}' of {}: '{}' is not a colour (allowed: three numbers \"r, g, b\" or one grey value)", self.what, v.value))),
        }
    }

    /// How a `<spectrum>` given as `name` becomes RGB: as emission inside an emitter, as a
    /// coefficient without bound for a medium's σ, else as a fraction (Mitsuba's rule).
    fn spectrum_meaning(&self, name: &str) -> Meaning {
        if self.what.starts_with("<emitter") {
            Meaning::Emission
        } else if name.starts_with("sigma_") || name == "eta" || name == "k" {
            // Unbounded, as Mitsuba's `get_unbounded_texture` reads them.
            Meaning::Coefficient
        } else {
            Meaning::Fraction
        }
    }

    /// A non-negative colour.
    pub fn rgb_nonneg(&self, name: &str, default: Vec3) -> Result<Vec3, LoadError> {
        self.note(name, "rgb, spectrum", Some(colour_text(default)));
        let c = self.read_rgb(name, default)?;
        if c.min_element() < 0.0 {
            let pos = self
                .find(name, &["rgb", "float", "spectrum"])?
                .map_or(self.node.pos, |n| n.pos);
            return Err(self.err(
                pos,
                ErrorKind::InvalidValue,
                format!("'{name}' of {} must not be negative", self.what),
            ));
        }
        Ok(c)
    }

    /// A `<point>` or `<vector>`: `x`, `y`, `z` attributes or `value="x, y, z"`.
    pub fn point(&self, name: &str) -> Result<Option<DVec3>, LoadError> {
        self.note(name, "point", None);
        let Some(n) = self.find(name, &["point", "vector"])? else {
            return Ok(None);
        };
        point_of(self.src, n).map(Some)
    }

    /// A `<transform name=...>`.
    pub fn transform(&self, name: &str) -> Result<Option<DMat4>, LoadError> {
        self.note(name, "transform", None);
        let Some(n) = self.find(name, &["transform"])? else {
            return Ok(None);
        };
        parse_transform(self.src, n).map(Some)
    }

    /// Errors on any property that nothing read.
    // ANCHOR: finish
    pub fn finish(&self) -> Result<(), LoadError> {
        let accepted = if self.accepted.is_empty() {
            "none".to_string()
        } else {
            self.accepted.join(", ")
        };
        // Every unused property, not just the first: each is its own mistake.
        let unused = self
            .node
            .children
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.used[*i].get());
        let errors = unused.map(|(_, c)| {
            let name = c.attr("name").map_or("", |a| a.value.as_str());
            self.err(
                c.pos,
                ErrorKind::UnknownProperty,
                format!(
                    "unused property '{name}' (<{}>) in {}; accepted: {accepted}",
                    c.tag, self.what
                ),
            )
        });
        LoadError::join(errors.collect()).map_or(Ok(()), Err)
    }
    // ANCHOR_END: finish
}

/// Reads a point from `x`/`y`/`z` attributes (missing ones are 0) or a `value` list.
pub fn point_of(src: &Source, n: &Node) -> Result<DVec3, LoadError> {
    if let Some(v) = n.attr("value") {
        return match parse_doubles(&v.value).as_deref() {
            Some([x, y, z]) => Ok(DVec3::new(*x, *y, *z)),
            Some([s]) => Ok(DVec3::splat(*s)),
            _ => Err(src.error(
                v.pos,
                ErrorKind::WrongType,
                format!("'{}' is not three numbers \"x, y, z\"", v.value),
            )),
        };
    }
    xyz_of(src, n, 0.0)
}

/// Reads `x`, `y`, `z` attributes with a default for missing ones.
pub fn xyz_of(src: &Source, n: &Node, default: f64) -> Result<DVec3, LoadError> {
    let mut out = [default; 3];
    for (i, k) in ["x", "y", "z"].iter().enumerate() {
        if let Some(a) = n.attr(k) {
            out[i] = a
                .value
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    src.error(
                        a.pos,
                        ErrorKind::InvalidValue,
                        format!(
                            "attribute {k}='{}' of <{}> is not a finite number",
                            a.value, n.tag
                        ),
                    )
                })?;
        }
    }
    Ok(DVec3::from_array(out))
}

/// Rejects attributes of `n` other than `allowed`.
pub fn check_attrs(src: &Source, n: &Node, allowed: &[&str]) -> Result<(), LoadError> {
    for a in &n.attrs {
        if !allowed.contains(&a.name.as_str()) {
            return Err(src.error(
                a.pos,
                ErrorKind::UnknownProperty,
                format!(
                    "unknown attribute '{}' of <{}>; accepted: {}",
                    a.name,
                    n.tag,
                    allowed.join(", ")
                ),
            ));
        }
    }
    Ok(())
}
