//! `<bsdf>`: diffuse, conductor (a mirror), dielectric, twosided, phong, plastic and null.

use super::*;
use crate::textures::{colour, textured_props};
use photon_core::bsdf::{BsdfTextures, Plastic};

pub fn build_bsdf(ctx: &Ctx, n: &Node) -> Result<Bsdf, LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let ty = ctx.type_of(n, BSDF_TYPES)?;
    let what = format!("<bsdf type=\"{ty}\">");
    if ty == "twosided" {
        let inner: Vec<&Node> = n.children.iter().filter(|c| c.tag == "bsdf").collect();
        if let Some(c) = n.children.iter().find(|c| c.tag != "bsdf") {
            return Err(ctx.unexpected(c, &what, "exactly one <bsdf>"));
        }
        let [inner] = inner.as_slice() else {
            return Err(ctx.err(
                n.pos,
                ErrorKind::Structure,
                format!("{what} wraps exactly one <bsdf>, found {}", inner.len()),
            ));
        };
        let mut b = build_bsdf(ctx, inner)?;
        if matches!(b.kind, BsdfKind::Dielectric { .. }) || b.is_null() {
            return Err(ctx.err(
                inner.pos,
                ErrorKind::Structure,
                "twosided wraps diffuse, phong, plastic or conductor BSDFs (glass and null surfaces have no back to mirror)",
            ));
        }
        b.twosided = true;
        return Ok(b);
    }
    // Colour properties that may be textures.
    let (accepted, texturable): (&[&str], &[&str]) = match ty {
        "diffuse" => (&["reflectance"], &["reflectance"]),
        "conductor" => (&["material"], &[]),
        "dielectric" => (&["int_ior", "ext_ior"], &[]),
        "null" => (&[], &[]),
        "phong" => (
            &["diffuse_reflectance", "specular_reflectance", "exponent"],
            &["diffuse_reflectance", "specular_reflectance"],
        ),
        "plastic" => (
            &[
                "diffuse_reflectance",
                "specular_reflectance",
                "int_ior",
                "ext_ior",
                "nonlinear",
            ],
            &["diffuse_reflectance", "specular_reflectance"],
        ),
        other => return Err(ctx.unknown_type(n, "BSDF", other, BSDF_TYPES)),
    };
    let tags: &[&str] = if texturable.is_empty() {
        &[]
    } else {
        &["texture", "ref"]
    };
    ctx.only_children(n, &what, tags, "properties")?;
    let textured = textured_props(ctx, n, &what, texturable)?;
    let mut textures = BsdfTextures::default();
    let p = Props::new(ctx.src, n, what.clone(), accepted);
    let kind = match ty {
        "diffuse" => {
            let (r, t) = colour(ctx, &p, &textured, "reflectance", Vec3::splat(0.5))?;
            textures.diffuse = t;
            if r.max_element() > 1.0 && t.is_none() {
                return Err(ctx.err(
                    p.at("reflectance"),
                    ErrorKind::InvalidValue,
                    format!("reflectance of {what} exceeds 1: the surface would create energy"),
                ));
            }
            BsdfKind::Diffuse { reflectance: r }
        }
        "conductor" => {
            // Mitsuba's default material is `none`: a perfect mirror, which is all photon models.
            if let Some((m, pos)) = p.string("material")?
                && m != "none"
            {
                let msg = format!(
                    "conductor material '{m}' is not supported; accepted: none (a perfect mirror, the default)"
                );
                return Err(ctx.err(pos, ErrorKind::InvalidValue, msg));
            }
            BsdfKind::Mirror
        }
        "null" => BsdfKind::Null,
        "dielectric" => {
            let int = ior(&p, "int_ior", 1.5046)?;
            let ext = ior(&p, "ext_ior", 1.000277)?;
            BsdfKind::Dielectric { eta: int / ext }
        }
        "plastic" => {
            // Mitsuba's plastic: polypropylene in air by default.
            let int = ior(&p, "int_ior", 1.49)?;
            let ext = ior(&p, "ext_ior", 1.000277)?;
            let (kd, td) = colour(ctx, &p, &textured, "diffuse_reflectance", Vec3::splat(0.5))?;
            let given = p.tag_of("specular_reflectance").is_some()
                || textured.contains_key("specular_reflectance");
            let (ks, ts) = colour(ctx, &p, &textured, "specular_reflectance", Vec3::ONE)?;
            let nonlinear = p.boolean("nonlinear", false)?;
            (textures.diffuse, textures.specular) = (td, ts);
            let ks = given.then_some(ks);
            BsdfKind::Plastic(Plastic::new(kd, ks, int / ext, nonlinear, (kd, ks)))
        }
        _ => {
            let (kd, td) = colour(ctx, &p, &textured, "diffuse_reflectance", Vec3::splat(0.5))?;
            let (ks, ts) = colour(ctx, &p, &textured, "specular_reflectance", Vec3::splat(0.2))?;
            (textures.diffuse, textures.specular) = (td, ts);
            let e = p.float("exponent", 30.0)?;
            if e < 0.0 {
                return Err(ctx.err(n.pos, ErrorKind::InvalidValue, "phong exponent must be ≥ 0"));
            }
            if (kd + ks).max_element() > 1.0 + 1e-6 {
                return Err(ctx.err(n.pos, ErrorKind::InvalidValue, format!("{what}: diffuse_reflectance + specular_reflectance exceeds 1 in some channel; energy-conserving Phong needs their sum ≤ 1")));
            }
            BsdfKind::Phong {
                diffuse: kd,
                specular: ks,
                exponent: e,
            }
        }
    };
    p.finish()?;
    Ok(Bsdf {
        kind,
        twosided: false,
        textures,
    })
}

fn ior(p: &Props, name: &str, default: f32) -> Result<f32, LoadError> {
    let named = if p.tag_of(name) == Some("string") {
        p.string(name)?
    } else {
        None
    };
    let v = if let Some((s, pos)) = named {
        match s.as_str() {
            "vacuum" => 1.0,
            "air" => 1.000277,
            "water" => 1.3330,
            "bk7" => 1.5046,
            "acrylic glass" => 1.49,
            "diamond" => 2.419,
            _ => return Err(p.src.error(pos, ErrorKind::InvalidValue, format!("unknown IOR name '{s}'; accepted: a number, vacuum, air, water, bk7, acrylic glass, diamond"))),
        }
    } else {
        p.float(name, default)?
    };
    if !(1.0..=10.0).contains(&v) {
        return Err(p.src.error(
            p.node.pos,
            ErrorKind::InvalidValue,
            format!("{name} = {v} is out of range (allowed: 1 to 10)"),
        ));
    }
    Ok(v)
}
