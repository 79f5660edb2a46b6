//! `<texture>`: `bitmap` (PNG, JPEG, BMP, EXR, HDR) and `checkerboard`, and the colour
//! properties they give (a `<texture name="…">` or `<ref name="…" id="…">` in place of an `<rgb>`).
//!
//! As Mitsuba 3 decides: 8-bit images (PNG, JPEG, BMP) are sRGB-encoded and decoded to linear
//! values unless `raw` is true; EXR and HDR are linear already.

use crate::build::Ctx;
use crate::props::Props;
use crate::xml::Node;
use crate::{ErrorKind, LoadError};
use glam::{Affine2, DMat4, Vec2, Vec3};
use photon_core::texture::{Bitmap, TexFilter, TexWrap, Texture};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// Texture types the loader builds.
pub const TEXTURE_TYPES: &str = "bitmap, checkerboard";

/// The most texels an image may have (2²⁵: an 8192 × 4096 environment map), checked from its
/// header before it is decoded.
pub const MAX_TEXELS: u64 = 1 << 25;

/// The colour properties given as textures inside one object: name → (texture index, where).
pub type TexturedProps = HashMap<String, (u32, usize)>;

/// sRGB's transfer function undone: an encoded value in [0, 1] to linear.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Reads the image `file` (named at `pos`), decoded to linear RGB unless `raw`; each file is
/// read once per scene however many textures name it.
pub fn load_image(ctx: &Ctx, file: &str, pos: usize, raw: bool) -> Result<Arc<Bitmap>, LoadError> {
    let path = ctx.files.resolve(ctx.src, file, pos, "image file")?;
    if let Some(b) = ctx.images.borrow().get(&(path.clone(), raw)) {
        return Ok(b.clone());
    }
    let b = Arc::new(decode(ctx, &path, file, pos, raw)?);
    ctx.images.borrow_mut().insert((path, raw), b.clone());
    Ok(b)
}

fn decode(ctx: &Ctx, path: &Path, file: &str, pos: usize, raw: bool) -> Result<Bitmap, LoadError> {
    let fail = |why: String| {
        let msg =
            format!("cannot read image file '{file}': {why} (readable: PNG, JPEG, BMP, EXR, HDR)");
        ctx.err(pos, ErrorKind::Io, msg)
    };
    let reader = image::ImageReader::open(path)
        .map_err(|e| fail(e.to_string()))?
        .with_guessed_format()
        .map_err(|e| fail(e.to_string()))?;
    let format = reader.format();
    let (w, h) = reader.into_dimensions().map_err(|e| fail(e.to_string()))?;
    if w as u64 * h as u64 > MAX_TEXELS || w == 0 || h == 0 {
        let msg = format!("image file '{file}' is {w} × {h}; at most {MAX_TEXELS} texels are read");
        return Err(ctx.err(pos, ErrorKind::Limit, msg));
    }
    let img = image::ImageReader::open(path)
        .map_err(|e| fail(e.to_string()))?
        .with_guessed_format()
        .map_err(|e| fail(e.to_string()))?
        .decode()
        .map_err(|e| fail(e.to_string()))?;
    let linear = matches!(
        format,
        Some(image::ImageFormat::OpenExr | image::ImageFormat::Hdr)
    );
    let rgb = img.to_rgb32f();
    let decode_srgb = !linear && !raw;
    let texels = rgb
        .pixels()
        .map(|p| {
            let c = Vec3::from(p.0);
            let c = if decode_srgb {
                Vec3::new(
                    srgb_to_linear(c.x),
                    srgb_to_linear(c.y),
                    srgb_to_linear(c.z),
                )
            } else {
                c
            };
            // A NaN or infinite texel would reach the image; it counts as black.
            if c.is_finite() { c } else { Vec3::ZERO }
        })
        .collect();
    Ok(Bitmap {
        width: w,
        height: h,
        texels,
    })
}

/// A 2D transform from a `to_uv` given as a 3D one: its upper 2 × 2 and its x, y translation
/// (Mitsuba drops the third row and column).
pub fn affine2_of(m: DMat4) -> Affine2 {
    let m = m.as_mat4();
    Affine2::from_cols(
        Vec2::new(m.x_axis.x, m.x_axis.y),
        Vec2::new(m.y_axis.x, m.y_axis.y),
        Vec2::new(m.w_axis.x, m.w_axis.y),
    )
}

/// Builds the `<texture>` element `n`.
pub fn build_texture(ctx: &Ctx, n: &Node) -> Result<Texture, LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let ty = ctx.type_of(n, TEXTURE_TYPES)?;
    let what = format!("<texture type=\"{ty}\">");
    if let Some(c) = n
        .children
        .iter()
        .find(|c| c.tag == "texture" || c.tag == "ref")
    {
        let msg = format!(
            "a texture inside {what}; its colours must be <rgb>, <float> or <spectrum> values"
        );
        return Err(ctx.err(c.pos, ErrorKind::Structure, msg));
    }
    ctx.only_properties(n, &what)?;
    let accepted: &[&str] = match ty {
        "bitmap" => &[
            "filename",
            "filter_type",
            "wrap_mode",
            "raw",
            "to_uv",
            "format",
        ],
        "checkerboard" => &["color0", "color1", "to_uv"],
        other => return Err(ctx.unknown_type(n, "texture", other, TEXTURE_TYPES)),
    };
    let p = Props::new(ctx.src, n, what.clone(), accepted);
    let to_uv = p.transform("to_uv")?.map_or(Affine2::IDENTITY, affine2_of);
    let t = if ty == "checkerboard" {
        Texture::Checkerboard {
            color0: p.rgb_nonneg("color0", Vec3::splat(0.4))?,
            color1: p.rgb_nonneg("color1", Vec3::splat(0.2))?,
            to_uv,
        }
    } else {
        let (file, pos) = p.string("filename")?.ok_or_else(|| {
            let msg = format!("{what} needs <string name=\"filename\" value=\"...\"/>");
            ctx.err(n.pos, ErrorKind::Structure, msg)
        })?;
        let filter = match p.string("filter_type")? {
            None => TexFilter::Bilinear,
            Some((s, _)) if s == "bilinear" => TexFilter::Bilinear,
            Some((s, _)) if s == "nearest" => TexFilter::Nearest,
            Some((s, at)) => {
                let msg = format!(
                    "filter_type '{s}' of {what} is not known (allowed: bilinear, nearest)"
                );
                return Err(ctx.err(at, ErrorKind::InvalidValue, msg));
            }
        };
        let wrap = match p.string("wrap_mode")? {
            None => TexWrap::Repeat,
            Some((s, at)) => match s.as_str() {
                "repeat" => TexWrap::Repeat,
                "mirror" => TexWrap::Mirror,
                "clamp" => TexWrap::Clamp,
                _ => {
                    let msg = format!(
                        "wrap_mode '{s}' of {what} is not known (allowed: repeat, mirror, clamp)"
                    );
                    return Err(ctx.err(at, ErrorKind::InvalidValue, msg));
                }
            },
        };
        let raw = p.boolean("raw", false)?;
        ctx.not_modelled(&p, "format", "the image is read as RGB in 32-bit floats");
        Texture::Bitmap {
            image: load_image(ctx, &file, pos, raw)?,
            filter,
            wrap,
            to_uv,
        }
    };
    p.finish()?;
    Ok(t)
}

/// The colour properties of object `n` (named `what`) given as textures, built or looked up;
/// `allowed` names the properties that may be. A `<texture>` or `<ref>` for anything else is an
/// error naming what may be textured.
pub fn textured_props(
    ctx: &Ctx,
    n: &Node,
    what: &str,
    allowed: &[&str],
) -> Result<TexturedProps, LoadError> {
    let mut out = TexturedProps::new();
    // In an emitter a `<ref>` without a name (or named `medium`) is its medium.
    let emitter = n.tag == "emitter";
    let medium_ref =
        |c: &Node| c.tag == "ref" && c.attr("name").is_none_or(|a| a.value == "medium");
    let textures = n
        .children
        .iter()
        .filter(|c| c.tag == "texture" || c.tag == "ref");
    for c in textures.filter(|c| !(emitter && medium_ref(c))) {
        let Some(name) = c.attr("name") else {
            let msg = format!(
                "a <{}> inside {what} needs name=\"…\": the colour property it gives (allowed: {})",
                c.tag,
                list(allowed)
            );
            return Err(ctx.err(c.pos, ErrorKind::Structure, msg));
        };
        if !allowed.contains(&name.value.as_str()) {
            let msg = format!(
                "'{}' of {what} cannot be a texture; textured properties here: {}",
                name.value,
                list(allowed)
            );
            return Err(ctx.err(name.pos, ErrorKind::UnknownProperty, msg));
        }
        if out.contains_key(&name.value) {
            let msg = format!("property '{}' of {what} is given twice", name.value);
            return Err(ctx.err(c.pos, ErrorKind::Duplicate, msg));
        }
        let index = if c.tag == "ref" {
            ctx.check_attrs(c, &["id", "name"])?;
            let id = c
                .attr("id")
                .ok_or_else(|| ctx.err(c.pos, ErrorKind::Structure, "<ref> needs an id"))?;
            *ctx.texture_ids.get(&id.value).ok_or_else(|| {
                let msg = format!(
                    "no texture with id '{}'; defined: {}",
                    id.value,
                    crate::build::defined_names(&ctx.texture_ids)
                );
                ctx.err(id.pos, ErrorKind::Unresolved, msg)
            })?
        } else {
            ctx.add_texture(build_texture(ctx, c)?)
        };
        out.insert(name.value.clone(), (index, c.pos));
    }
    Ok(out)
}

fn list(names: &[&str]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

/// A colour property `name` of `p` that may be textured (`textured` from [`textured_props`]):
/// `(value, texture)`, the value being the texture's mean when it is one (what the kind of
/// surface is judged by), the property or `default` otherwise. Both given is an error.
pub fn colour(
    ctx: &Ctx,
    p: &Props,
    textured: &TexturedProps,
    name: &str,
    default: Vec3,
) -> Result<(Vec3, Option<u32>), LoadError> {
    let Some(&(i, pos)) = textured.get(name) else {
        return Ok((p.rgb_nonneg(name, default)?, None));
    };
    if p.tag_of(name).is_some() {
        let msg = format!(
            "property '{name}' of {} is given twice (a value and a texture)",
            p.what
        );
        return Err(ctx.err(pos, ErrorKind::Duplicate, msg));
    }
    Ok((ctx.textures.borrow()[i as usize].mean(), Some(i)))
}
