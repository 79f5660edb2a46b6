//! `<emitter>`: point and spot lights at scene level (area lights live inside shapes).

use super::*;

pub(super) fn build_emitter(ctx: &mut Ctx, n: &Node) -> Result<Light, LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let ty = ctx.type_of(n, EMITTER_TYPES)?.to_string();
    let ty = ty.as_str();
    let what = format!("<emitter type=\"{ty}\">");
    let accepted = "properties and a medium (ref or nested)";
    ctx.only_children(n, &what, &["ref", "medium"], accepted)?;
    let medium = crate::media::endpoint_medium(ctx, n, &what)?;
    match ty {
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
                &["intensity", "cutoff_angle", "beam_width", "to_world"],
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
