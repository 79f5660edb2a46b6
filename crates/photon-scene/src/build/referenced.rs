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

/// Refuses an id given to two objects of different kinds (a `<bsdf id="floor">` and a
/// `<shape id="floor">`), or to a nested object and another: Mitsuba 3 keeps one namespace of
/// ids for the whole file and refuses such a scene, so photon does too, before it could render
/// what Mitsuba will not. Two scene-level objects of one kind are refused where they are built.
pub(super) fn check_unique_ids(ctx: &Ctx, root: &Node) {
    // id → (tag, position of the id, at scene level)
    let mut seen: HashMap<&str, (&str, usize, bool)> = HashMap::new();
    let mut stack: Vec<(&Node, bool)> = root.children.iter().map(|c| (c, true)).collect();
    while let Some((n, top)) = stack.pop() {
        stack.extend(n.children.iter().map(|c| (c, false)));
        // `<ref id>` names an object; it defines none.
        let Some(id) = n.attr("id").filter(|_| n.tag != "ref") else {
            continue;
        };
        match seen.get(id.value.as_str()) {
            None => {
                seen.insert(&id.value, (&n.tag, id.pos, top));
            }
            Some(&(tag, first, first_top)) => {
                let same_kind = tag == n.tag
                    && top
                    && first_top
                    && matches!(tag, "texture" | "bsdf" | "medium" | "emitter");
                if same_kind {
                    continue;
                }
                let (file, line, col) = ctx.src.locate(first);
                // The later one in the file is the one reported.
                let (pos, other) = if first < id.pos {
                    (id.pos, format!("<{tag}> at {file}:{line}:{col}"))
                } else {
                    let (f, l, c) = ctx.src.locate(id.pos);
                    (first, format!("<{}> at {f}:{l}:{c}", n.tag))
                };
                ctx.keep::<()>(Err(ctx.src.error(
                    pos,
                    ErrorKind::Duplicate,
                    format!(
                        "id '{}' is defined twice, first by the {other}; every object's id must be unique in the file (as Mitsuba 3 requires)",
                        id.value
                    ),
                )));
            }
        }
    }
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
