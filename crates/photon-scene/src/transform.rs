//! `<transform>`: translate, scale, rotate, lookat and matrix, composed in Mitsuba's order (each
//! child is applied after the ones before it).

use crate::props::{check_attrs, parse_doubles, point_of, xyz_of};
use crate::xml::{Node, Source};
use crate::{ErrorKind, LoadError};
use glam::{DMat3, DMat4, DVec3, DVec4};

const CHILDREN: &str = "translate, scale, rotate, lookat, matrix";

/// Mitsuba's look-at: columns are left = up × dir, up' = dir × left, dir, origin.
pub fn look_at(origin: DVec3, target: DVec3, up: DVec3) -> Option<DMat4> {
    let dir = (target - origin).normalize_or_zero();
    let left = up.normalize_or_zero().cross(dir).normalize_or_zero();
    if dir == DVec3::ZERO || left == DVec3::ZERO {
        return None;
    }
    let new_up = dir.cross(left);
    Some(DMat4::from_cols(
        left.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        origin.extend(1.0),
    ))
}

/// Parses a `<transform>` element into a matrix, in f64: a scene translated far from the origin
/// keeps its small offsets (a light 0.01 below a ceiling at 10⁵) until `build` recentres it.
pub fn parse_transform(src: &Source, node: &Node) -> Result<DMat4, LoadError> {
    check_attrs(src, node, &["name"])?;
    let mut m = DMat4::IDENTITY;
    for c in &node.children {
        let step = match c.tag.as_str() {
            "translate" => {
                check_attrs(src, c, &["x", "y", "z", "value"])?;
                DMat4::from_translation(point_of(src, c)?)
            }
            "scale" => {
                check_attrs(src, c, &["x", "y", "z", "value"])?;
                let s = match c.attr("value") {
                    Some(_) => point_of(src, c)?,
                    None => xyz_of(src, c, 1.0)?,
                };
                DMat4::from_scale(s)
            }
            "rotate" => rotate(src, c)?,
            "lookat" => lookat(src, c)?,
            "matrix" => matrix(src, c)?,
            other => {
                return Err(src.error(
                    c.pos,
                    ErrorKind::Structure,
                    format!("unknown transform step <{other}>; accepted: {CHILDREN}"),
                ));
            }
        };
        if !c.children.is_empty() {
            return Err(src.error(
                c.children[0].pos,
                ErrorKind::Structure,
                format!("<{}> takes no child elements", c.tag),
            ));
        }
        m = step * m;
    }
    if !m.is_finite() || m.determinant().abs() < 1e-30 {
        return Err(src.error(
            node.pos,
            ErrorKind::Transform,
            "transform is singular or not finite",
        ));
    }
    Ok(m)
}

/// `<rotate x|y|z|axis angle>`: a right-handed rotation by `angle` degrees about the axis.
fn rotate(src: &Source, c: &Node) -> Result<DMat4, LoadError> {
    check_attrs(src, c, &["x", "y", "z", "axis", "angle"])?;
    let axis = match c.attr("axis") {
        Some(a) => match parse_doubles(&a.value).as_deref() {
            Some([x, y, z]) => DVec3::new(*x, *y, *z),
            _ => {
                return Err(src.error(
                    a.pos,
                    ErrorKind::WrongType,
                    format!("rotate axis '{}' is not three numbers", a.value),
                ));
            }
        },
        None => xyz_of(src, c, 0.0)?,
    };
    let angle = c.attr("angle").ok_or_else(|| {
        src.error(
            c.pos,
            ErrorKind::Structure,
            "<rotate> needs an angle (degrees)",
        )
    })?;
    let deg: f64 = angle
        .value
        .trim()
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or_else(|| {
            src.error(
                angle.pos,
                ErrorKind::WrongType,
                format!("rotate angle '{}' is not a number", angle.value),
            )
        })?;
    let axis = axis.normalize_or_zero();
    if axis == DVec3::ZERO {
        return Err(src.error(
            c.pos,
            ErrorKind::Transform,
            "<rotate> needs a non-zero axis (x, y, z or axis=\"x, y, z\")",
        ));
    }
    Ok(DMat4::from_axis_angle(axis, deg.to_radians()))
}

/// `<lookat origin target up>`: local +z toward the target, local x = up × dir.
fn lookat(src: &Source, c: &Node) -> Result<DMat4, LoadError> {
    check_attrs(src, c, &["origin", "target", "up"])?;
    let get = |k: &str, default: Option<DVec3>| -> Result<DVec3, LoadError> {
        match c.attr(k) {
            Some(a) => match parse_doubles(&a.value).as_deref() {
                Some([x, y, z]) => Ok(DVec3::new(*x, *y, *z)),
                _ => Err(src.error(
                    a.pos,
                    ErrorKind::WrongType,
                    format!("lookat {k} '{}' is not three numbers", a.value),
                )),
            },
            None => default.ok_or_else(|| {
                src.error(c.pos, ErrorKind::Structure, format!("<lookat> needs '{k}'"))
            }),
        }
    };
    let (o, t, u) = (
        get("origin", None)?,
        get("target", None)?,
        get("up", Some(DVec3::Y))?,
    );
    look_at(o, t, u).ok_or_else(|| {
        src.error(
            c.pos,
            ErrorKind::Transform,
            "<lookat>: origin equals target, or up is parallel to the view direction",
        )
    })
}

/// `<matrix value>`: 16 numbers (or 9) row by row.
fn matrix(src: &Source, c: &Node) -> Result<DMat4, LoadError> {
    check_attrs(src, c, &["value"])?;
    let v = c.attr("value").ok_or_else(|| {
        src.error(
            c.pos,
            ErrorKind::Structure,
            "<matrix> needs value=\"16 numbers, row by row\"",
        )
    })?;
    Ok(match parse_doubles(&v.value) {
        Some(f) if f.len() == 16 => {
            let row = |i: usize| DVec4::new(f[4 * i], f[4 * i + 1], f[4 * i + 2], f[4 * i + 3]);
            DMat4::from_cols(row(0), row(1), row(2), row(3)).transpose()
        }
        Some(f) if f.len() == 9 => {
            let m3 =
                DMat3::from_cols_array(&[f[0], f[3], f[6], f[1], f[4], f[7], f[2], f[5], f[8]]);
            DMat4::from_mat3(m3)
        }
        // Numbers, but NaN or infinite: a degenerate transform, not a typo.
        None if v
            .value
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|t| !t.is_empty())
            .all(|t| t.parse::<f64>().is_ok()) =>
        {
            return Err(src.error(
                v.pos,
                ErrorKind::Transform,
                "<matrix> has a NaN or infinite entry; a transform must be finite",
            ));
        }
        _ => {
            return Err(src.error(
                v.pos,
                ErrorKind::WrongType,
                "<matrix> value must be 16 (or 9) numbers, row by row",
            ));
        }
    })
}
