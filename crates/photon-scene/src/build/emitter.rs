//! `<emitter>`: point, spot, projector, constant and envmap lights at scene level (area lights
//! live inside shapes).

use super::*;
use crate::textures::{load_image, textured_props};

pub(super) fn build_emitter(ctx: &mut Ctx, n: &Node) -> Result<Light, LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let ty = ctx.type_of(n, EMITTER_TYPES)?.to_string();
    let ty = ty.as_str();
    let what = format!("<emitter type=\"{ty}\">");
    let accepted = "properties, textures and a medium (ref or nested)";
    ctx.only_children(n, &what, &["ref", "medium", "texture"], accepted)?;
    let texturable: &[&str] = match ty {
        "spot" => &["texture"],
        "projector" => &["irradiance"],
        _ => &[],
    };
    let textured = textured_props(ctx, n, &what, texturable)?;
    let medium = crate::media::endpoint_medium(ctx, n, &what)?;
    match ty {
        "constant" | "envmap" => environment(ctx, n, what, ty),
        "directional" => directional(ctx, n, what),
        "projector" => projector(ctx, n, what, &textured, medium),
        "point" => {
            let p = Props::new(ctx.src, n, what, &["intensity", "position", "to_world"]);
            let intensity = p.rgb_nonneg("intensity", Vec3::ONE)?;
            let pos = p.point("position")?;
            let tw = p.transform("to_world")?;
            let position = match (pos, tw) {
                (Some(_), Some(_)) => {
                    return Err(ctx.err(
                        n.pos,
                        ErrorKind::InvalidValue,
                        "a point emitter takes position or to_world, not both",
                    ));
                }
                (Some(x), None) => ctx.place_point(x),
                (None, Some(m)) => ctx.place_point(m.transform_point3(DVec3::ZERO)),
                (None, None) => ctx.place_point(DVec3::ZERO),
            };
            p.finish()?;
            Ok(Light::Point {
                position,
                intensity,
                medium,
            })
        }
        "spot" => {
            let p = Props::new(
                ctx.src,
                n,
                what,
                &["intensity", "cutoff_angle", "beam_width", "to_world", "texture"],
            );
            let intensity = p.rgb_nonneg("intensity", Vec3::ONE)?;
            let cutoff = p.float("cutoff_angle", 20.0)?;
            let beam = p.float("beam_width", cutoff * 0.75)?;
            if !(cutoff > 0.0 && cutoff <= 90.0) {
                return Err(ctx.err(
                    p.at("cutoff_angle"),
                    ErrorKind::InvalidValue,
                    format!("cutoff_angle {cutoff} is out of range (allowed: (0, 90] degrees)"),
                ));
            }
            if !(beam >= 0.0 && beam <= cutoff) {
                return Err(ctx.err(
                    p.at("beam_width"),
                    ErrorKind::InvalidValue,
                    format!("beam_width {beam} must be between 0 and cutoff_angle ({cutoff})"),
                ));
            }
            let to_world = ctx.place(p.transform("to_world")?.unwrap_or(DMat4::IDENTITY));
            p.finish()?;
            Ok(Light::Spot {
                to_world,
                intensity,
                cutoff: cutoff.to_radians(),
                beam_width: beam.to_radians(),
                texture: textured.get("texture").map(|t| t.0),
                medium,
            })
        }
        "area" => Err(ctx.err(
            n.pos,
            ErrorKind::Structure,
            "an area emitter must be placed inside a <shape>, or given an id for shapes to refer to with <ref id=\"…\"/>",
        )),
        other => Err(ctx.unknown_type(n, "emitter", other, EMITTER_TYPES)),
    }
}

/// A light at infinity: `constant` (uniform `radiance`) or `envmap` (an image `filename`,
/// times `scale`).
fn environment(ctx: &Ctx, n: &Node, what: String, ty: &str) -> Result<Light, LoadError> {
    let accepted: &[&str] = if ty == "constant" {
        &["radiance"]
    } else {
        &["filename", "scale", "to_world", "mis_compensation"]
    };
    let p = Props::new(ctx.src, n, what.clone(), accepted);
    let light = if ty == "constant" {
        Light::Environment {
            to_world: Mat4::IDENTITY,
            radiance: p.rgb_nonneg("radiance", Vec3::ONE)?,
            map: None,
        }
    } else {
        let (file, pos) = p.string("filename")?.ok_or_else(|| {
            let msg = format!("{what} needs <string name=\"filename\" value=\"...\"/>");
            ctx.err(n.pos, ErrorKind::Structure, msg)
        })?;
        let scale = p.float("scale", 1.0)?;
        if !(scale >= 0.0 && scale.is_finite()) {
            let msg = format!("scale {scale} of {what} must be a finite number ≥ 0");
            return Err(ctx.err(p.at("scale"), ErrorKind::InvalidValue, msg));
        }
        ctx.not_modelled(
            &p,
            "mis_compensation",
            "plain importance sampling by the map's luminance",
        );
        let to_world = p
            .transform("to_world")?
            .unwrap_or(DMat4::IDENTITY)
            .as_mat4();
        if !to_world.is_finite() || glam::Mat3::from_mat4(to_world).determinant().abs() < 1e-12 {
            let msg = format!("the to_world of {what} does not turn directions (it is singular)");
            return Err(ctx.err(n.pos, ErrorKind::Transform, msg));
        }
        Light::Environment {
            to_world,
            radiance: Vec3::splat(scale),
            map: Some(load_image(ctx, &file, pos, false)?),
        }
    };
    p.finish()?;
    Ok(light)
}

/// A `projector`: a pinhole casting its `irradiance` image over its field of view.
fn projector(
    ctx: &Ctx,
    n: &Node,
    what: String,
    textured: &crate::textures::TexturedProps,
    medium: Option<u32>,
) -> Result<Light, LoadError> {
    let p = Props::new(
        ctx.src,
        n,
        what.clone(),
        &["irradiance", "scale", "fov", "fov_axis", "to_world"],
    );
    let Some(&(texture, _)) = textured.get("irradiance") else {
        let msg = format!(
            "{what} needs an irradiance image: <texture name=\"irradiance\" type=\"bitmap\">"
        );
        return Err(ctx.err(n.pos, ErrorKind::Structure, msg));
    };
    let aspect = match &ctx.textures.borrow()[texture as usize] {
        photon_core::texture::Texture::Bitmap { image, .. } => {
            image.width as f32 / image.height as f32
        }
        _ => 1.0,
    };
    let scale = p.float("scale", 1.0)?;
    let (fov, axis) = super::sensor::fov_of(ctx, &p)?;
    let camera = Camera {
        to_world: Mat4::IDENTITY,
        fov_deg: fov,
        fov_axis: axis,
        near_clip: 0.0,
        far_clip: 0.0,
        medium: None,
    };
    let fov_x = 2.0 * camera.tan_half_fov_x(aspect).atan();
    let to_world = ctx.place(p.transform("to_world")?.unwrap_or(DMat4::IDENTITY));
    p.finish()?;
    Ok(Light::Projector {
        to_world,
        texture,
        aspect,
        fov_x,
        scale,
        medium,
    })
}

/// A `directional` light: `irradiance` travelling along `direction`, or along the local +z
/// of `to_world` (one of them; +z by default).
fn directional(ctx: &Ctx, n: &Node, what: String) -> Result<Light, LoadError> {
    let p = Props::new(
        ctx.src,
        n,
        what.clone(),
        &["irradiance", "direction", "to_world"],
    );
    let irradiance = p.rgb_nonneg("irradiance", Vec3::ONE)?;
    let direction = match (p.point("direction")?, p.transform("to_world")?) {
        (Some(_), Some(_)) => {
            let msg = format!("{what} takes direction or to_world, not both");
            return Err(ctx.err(n.pos, ErrorKind::InvalidValue, msg));
        }
        (Some(d), None) => d,
        (None, Some(m)) => m.transform_vector3(DVec3::Z),
        (None, None) => DVec3::Z,
    };
    if !(direction.is_finite() && direction.length() > 0.0) {
        let msg = format!("the direction of {what} must be a non-zero vector");
        return Err(ctx.err(p.at("direction"), ErrorKind::InvalidValue, msg));
    }
    p.finish()?;
    Ok(Light::Directional {
        direction: direction.normalize().as_vec3(),
        irradiance,
    })
}
