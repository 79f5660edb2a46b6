//! The objects shapes and BSDFs refer to by id, built before the shapes: scene-level
//! textures, BSDFs, media and area emitters.

use super::*;

/// What stands in for a scene-level BSDF that failed to build, so the shapes that use it
/// report nothing more (the load fails anyway).
fn stand_in_bsdf() -> Bsdf {
    Bsdf::diffuse(Vec3::splat(0.5))
}

/// A scene-level `<emitter type="area" id="…">`: shapes carry it by `<ref id="…"/>`.
pub(super) fn is_area_emitter_with_id(c: &Node) -> bool {
    c.tag == "emitter"
        && c.attr("type").is_some_and(|t| t.value == "area")
        && c.attr("id").is_some()
}

/// Why a scene-level `<medium>` needs an id.
const MEDIUM_NEEDS_ID: &str =
    "a <medium> at scene level needs an id so shapes, the sensor and emitters can refer to it";
/// Why a scene-level `<bsdf>` needs an id.
const BSDF_NEEDS_ID: &str = "a <bsdf> at scene level needs an id so shapes can refer to it";

fn scene_id<V>(
    ctx: &Ctx,
    c: &Node,
    missing: &str,
    taken: &HashMap<String, V>,
) -> Result<String, LoadError> {
    let id = c
        .attr("id")
        .ok_or_else(|| ctx.src.error(c.pos, ErrorKind::Structure, missing))?;
    if taken.contains_key(&id.value) {
        return Err(ctx.src.error(
            id.pos,
            ErrorKind::Duplicate,
            format!("id '{}' is defined twice", id.value),
        ));
    }
    Ok(id.value.clone())
}

/// The objects shapes refer to by id, built first so a shape may come before them: scene-level
/// media, BSDFs and area emitters. One that fails still takes its id (with a stand-in), so
/// the shapes that use it report nothing more; its error is kept in `ctx`.
pub(super) fn build_referenced(ctx: &mut Ctx, root: &Node) {
    // Textures first: BSDFs and emitters refer to them.
    for c in root.children.iter().filter(|c| c.tag == "texture") {
        const NEEDS_ID: &str =
            "a <texture> at scene level needs an id so BSDFs and emitters can refer to it";
        let Some(id) = ctx.keep(scene_id(ctx, c, NEEDS_ID, &ctx.texture_ids)) else {
            continue;
        };
        let t = ctx.keep(crate::textures::build_texture(ctx, c));
        // A stand-in keeps the id, so what refers to it reports nothing more.
        let t = t.unwrap_or(photon_core::texture::Texture::Checkerboard {
            color0: Vec3::splat(0.5),
            color1: Vec3::splat(0.5),
            to_uv: glam::Affine2::IDENTITY,
        });
        let i = ctx.add_texture(t);
        ctx.texture_ids.insert(id, i);
    }
    for c in &root.children {
        if is_area_emitter_with_id(c) {
            let id = ctx.keep(scene_id(ctx, c, "", &ctx.area_emitters));
            let radiance = ctx.keep(crate::shapes::area_emission(ctx, c));
            if let Some(id) = id {
                let black = photon_core::texture::Colour::Constant(Vec3::ZERO);
                ctx.area_emitters.insert(id, radiance.unwrap_or(black));
            }
            continue;
        }
        let (missing, is_medium) = match c.tag.as_str() {
            "medium" => (MEDIUM_NEEDS_ID, true),
            "bsdf" => (BSDF_NEEDS_ID, false),
            _ => continue,
        };
        if is_medium {
            let Some(id) = ctx.keep(scene_id(ctx, c, missing, &ctx.medium_ids)) else {
                continue;
            };
            let m = ctx.add_medium(c);
            let m = ctx.keep(m).unwrap_or_else(|| ctx.stand_in_medium(&id));
            ctx.medium_ids.insert(id, m);
        } else {
            let Some(id) = ctx.keep(scene_id(ctx, c, missing, &ctx.bsdf_ids)) else {
                continue;
            };
            let b = ctx.keep(build_bsdf(ctx, c));
            ctx.bsdfs.push(b.unwrap_or_else(stand_in_bsdf));
            ctx.bsdf_ids.insert(id, ctx.bsdfs.len() - 1);
        }
    }
}
