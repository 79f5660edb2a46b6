//! Media: `<medium type="homogeneous">` with its `<phase>`, and the references to media that
//! shapes (`interior`, `exterior`), the sensor and point and spot emitters make.

use crate::build::Ctx;
use crate::props::Props;
use crate::xml::Node;
use crate::{ErrorKind, LoadError};
use glam::Vec3;
use photon_core::medium::{Medium, Phase};

pub const MEDIUM_TYPES: &str = "homogeneous";
const PHASE_TYPES: &str = "isotropic, hg";

/// Largest extinction coefficient accepted (per unit length): denser than this, a scene unit
/// holds 10⁶ mean free paths and nothing but the first millionth of it would be visible.
const MAX_SIGMA_T: f32 = 1e6;

/// Builds a `<medium type="homogeneous">`: `sigma_t` and `albedo` (Mitsuba 3's form), or
/// `sigma_a` and `sigma_s` (Mitsuba 0.6's; Mitsuba 3 rejects them), times `scale`, with an
/// optional `<phase>` (isotropic by default).
pub fn build_medium(ctx: &Ctx, n: &Node, name: String) -> Result<Medium, LoadError> {
    ctx.only_type(n, "medium", MEDIUM_TYPES)?;
    let what = "<medium type=\"homogeneous\">".to_string();
    let mut phase = Phase::Isotropic;
    let mut seen_phase = false;
    for c in &n.children {
        match c.tag.as_str() {
            "phase" => {
                ctx.once(
                    &mut seen_phase,
                    c,
                    format!("{what} has more than one <phase>"),
                )?;
                phase = build_phase(ctx, c)?;
            }
            t if crate::props::PROPERTY_TAGS.contains(&t) => {}
            _ => return Err(ctx.unexpected(c, &what, "phase and properties")),
        }
    }
    let p = Props::new(
        ctx.src,
        n,
        what.clone(),
        &[
            "sigma_t",
            "albedo",
            "sigma_a",
            "sigma_s",
            "scale",
            "sample_emitters",
        ],
    );
    let has = |name: &str| p.tag_of(name).is_some();
    let (sigma_t, albedo) = if has("sigma_a") || has("sigma_s") {
        if has("sigma_t") || has("albedo") {
            return Err(ctx.err(
                n.pos,
                ErrorKind::InvalidValue,
                format!("{what} takes sigma_t and albedo, or sigma_a and sigma_s, not both pairs"),
            ));
        }
        let a = p.rgb_nonneg("sigma_a", Vec3::ZERO)?;
        let s = p.rgb_nonneg("sigma_s", Vec3::ZERO)?;
        let t = a + s;
        let albedo = Vec3::from_array(std::array::from_fn(|i| {
            if t[i] > 0.0 { s[i] / t[i] } else { 0.0 }
        }));
        (t, albedo)
    } else {
        let t = p.rgb_nonneg("sigma_t", Vec3::ONE)?;
        let albedo = p.rgb_nonneg("albedo", Vec3::splat(0.75))?;
        if albedo.max_element() > 1.0 {
            let pos = n
                .children
                .iter()
                .find(|c| c.attr("name").is_some_and(|a| a.value == "albedo"))
                .map_or(n.pos, |c| c.pos);
            return Err(ctx.err(
                pos,
                ErrorKind::InvalidValue,
                format!(
                    "albedo of {what} exceeds 1 (allowed: 0 to 1): the medium would create energy"
                ),
            ));
        }
        (t, albedo)
    };
    let scale = p.float("scale", 1.0)?;
    if !(scale >= 0.0 && scale.is_finite()) {
        return Err(ctx.err(
            p.at("scale"),
            ErrorKind::InvalidValue,
            format!("scale of {what} must be a finite number ≥ 0, got {scale}"),
        ));
    }
    let _ = p.boolean("sample_emitters", true)?;
    p.finish()?;
    let sigma_t = sigma_t * scale;
    if !sigma_t.is_finite() || sigma_t.max_element() > MAX_SIGMA_T {
        return Err(ctx.err(
            n.pos, ErrorKind::InvalidValue,
            format!("sigma_t × scale of {what} is {sigma_t}; allowed: at most {MAX_SIGMA_T:e} per unit length"),
        ));
    }
    Ok(Medium {
        name,
        sigma_t,
        albedo,
        phase,
    })
}

fn build_phase(ctx: &Ctx, n: &Node) -> Result<Phase, LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let ty = ctx.type_of(n, PHASE_TYPES)?;
    ctx.only_properties(n, &format!("<phase type=\"{ty}\">"))?;
    match ty {
        "isotropic" => {
            Props::new(ctx.src, n, "<phase type=\"isotropic\">".into(), &[]).finish()?;
            Ok(Phase::Isotropic)
        }
        "hg" => {
            let p = Props::new(ctx.src, n, "<phase type=\"hg\">".into(), &["g"]);
            let g = p.float("g", 0.8)?;
            p.finish()?;
            if !(g > -1.0 && g < 1.0) {
                return Err(ctx.err(
                    p.at("g"),
                    ErrorKind::InvalidValue,
                    format!("g of <phase type=\"hg\"> is {g}; allowed: strictly between -1 and 1"),
                ));
            }
            Ok(Phase::HenyeyGreenstein { g })
        }
        other => Err(ctx.err(
            n.attr("type").map_or(n.pos, |a| a.pos),
            ErrorKind::UnknownPlugin,
            format!("unknown phase function '{other}'; accepted: {PHASE_TYPES}"),
        )),
    }
}

/// The medium a `<ref>` names, or a located error listing the media defined.
pub fn medium_ref(ctx: &Ctx, r: &Node) -> Result<u32, LoadError> {
    ctx.check_attrs(r, &["id", "name"])?;
    let id = r
        .attr("id")
        .ok_or_else(|| ctx.err(r.pos, ErrorKind::Structure, "<ref> needs an id"))?;
    ctx.medium_ids.get(&id.value).copied().ok_or_else(|| {
        ctx.err(
            id.pos,
            ErrorKind::Unresolved,
            format!(
                "no medium with id '{}'; defined: {}",
                id.value,
                crate::build::defined_names(&ctx.medium_ids)
            ),
        )
    })
}

/// The medium a sensor or point/spot emitter sits in: at most one child `<ref>` to a medium
/// or nested `<medium>` (any name, as Mitsuba takes it). Other children are left to the caller.
pub fn endpoint_medium(ctx: &mut Ctx, n: &Node, what: &str) -> Result<Option<u32>, LoadError> {
    let mut found = None;
    for c in &n.children {
        // A named `<ref>` other than `medium` gives a texture (a spot's, a projector's).
        let named = c.attr("name").is_some_and(|a| a.value != "medium");
        let m = match c.tag.as_str() {
            "ref" if !named => medium_ref(ctx, c)?,
            "medium" => ctx.add_medium(c)?,
            _ => continue,
        };
        if found.is_some() {
            return Err(ctx.err(
                c.pos,
                ErrorKind::Duplicate,
                format!("{what} may sit in one medium only"),
            ));
        }
        found = Some(m);
    }
    Ok(found)
}
