//! Line drawing for the 3D view's layers: segments, crosses, circles, spheres, boxes and kd-tree
//! split planes, appended to a vertex list.

use super::gpu::FlatVertex;
use super::srgb_byte;
use glam::Vec3;
use photon_core::math::Rgb;

pub(super) fn rgb_bytes(c: Rgb) -> [u8; 4] {
    [srgb_byte(c.x), srgb_byte(c.y), srgb_byte(c.z), 255]
}

/// Appends segment a–b.
pub(crate) fn line(out: &mut Vec<FlatVertex>, a: Vec3, b: Vec3, color: [u8; 4]) {
    out.push(FlatVertex {
        pos: a.to_array(),
        color,
    });
    out.push(FlatVertex {
        pos: b.to_array(),
        color,
    });
}

/// Appends a three-axis cross of half-size `s` at `p`.
pub(crate) fn cross(out: &mut Vec<FlatVertex>, p: Vec3, s: f32, color: [u8; 4]) {
    for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
        line(out, p - axis * s, p + axis * s, color);
    }
}

/// Appends a circle of radius `r` around `c` in the plane of `u`, `v`.
pub(crate) fn circle(out: &mut Vec<FlatVertex>, c: Vec3, u: Vec3, v: Vec3, r: f32, color: [u8; 4]) {
    let n = 48;
    for i in 0..n {
        let a = i as f32 / n as f32 * std::f32::consts::TAU;
        let b = (i + 1) as f32 / n as f32 * std::f32::consts::TAU;
        line(
            out,
            c + (u * a.cos() + v * a.sin()) * r,
            c + (u * b.cos() + v * b.sin()) * r,
            color,
        );
    }
}

/// Appends a sphere of radius `r` around `c` as three great circles, one in the plane
/// perpendicular to `n`.
pub(crate) fn sphere_circles(out: &mut Vec<FlatVertex>, c: Vec3, n: Vec3, r: f32, color: [u8; 4]) {
    let f = photon_core::math::Frame::from_normal(n);
    for (u, v) in [(f.s, f.t), (f.s, f.n), (f.t, f.n)] {
        circle(out, c, u, v, r, color);
    }
}

/// Appends the split plane of kd-tree cell `cell` (if it has one), clipped to the cell: a
/// rectangle.
pub(crate) fn split_plane(
    out: &mut Vec<FlatVertex>,
    cell: &photon_core::kdtree::KdCell,
    color: [u8; 4],
) {
    let Some((axis, value, _)) = cell.split else {
        return;
    };
    let (lo, hi) = cell.bounds;
    let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
    let corner = |sa: f32, sb: f32| {
        let mut p = Vec3::ZERO;
        p[axis] = value;
        p[a] = sa;
        p[b] = sb;
        p
    };
    let q = [
        corner(lo[a], lo[b]),
        corner(hi[a], lo[b]),
        corner(hi[a], hi[b]),
        corner(lo[a], hi[b]),
    ];
    for i in 0..4 {
        line(out, q[i], q[(i + 1) % 4], color);
    }
}

/// Appends the twelve edges of the box `lo`–`hi`.
pub(crate) fn box_lines(out: &mut Vec<FlatVertex>, lo: Vec3, hi: Vec3, color: [u8; 4]) {
    let corner = |i: usize| {
        Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    };
    for i in 0..8 {
        for bit in [1, 2, 4] {
            if i & bit == 0 {
                line(out, corner(i), corner(i | bit), color);
            }
        }
    }
}
