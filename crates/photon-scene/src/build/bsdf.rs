//! `<bsdf>`: diffuse, conductor and roughconductor, dielectric, twosided, phong, plastic and
//! null.

use super::*;
use crate::textures::{colour, textured_props};
use photon_core::bsdf::{
    BsdfTextures, Conductor, Microfacet, MicrofacetKind, Plastic, RoughDielectric, RoughPlastic,
};

pub fn build_bsdf(ctx: &Ctx, n: &Node) -> Result<Bsdf, LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let ty = ctx.type_of(n, BSDF_TYPES)?;
    let what = format!("<bsdf type=\"{ty}\">");
    if ty == "twosided" {
        return twosided(ctx, n, &what);
    }
    // Colour properties that may be textures.
    let (accepted, texturable): (&[&str], &[&str]) = match ty {
        "diffuse" => (&["reflectance"], &["reflectance"]),
        "conductor" => (CONDUCTOR, &["specular_reflectance"]),
        "roughconductor" => (ROUGH_CONDUCTOR, &["specular_reflectance"]),
        "dielectric" | "thindielectric" => (&["int_ior", "ext_ior"], &[]),
        "roughdielectric" => (ROUGH_DIELECTRIC, &[]),
        "null" => (&[], &[]),
        "phong" => (
            &["diffuse_reflectance", "specular_reflectance", "exponent"],
            &["diffuse_reflectance", "specular_reflectance"],
        ),
        "plastic" => (PLASTIC, &["diffuse_reflectance", "specular_reflectance"]),
        "roughplastic" => (
            ROUGH_PLASTIC,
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
    let colour = |name: &str, default: Vec3| colour(ctx, &p, &textured, name, default);
    let kind = match ty {
        "diffuse" => {
            let (r, t) = colour("reflectance", Vec3::splat(0.5))?;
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
        "conductor" | "roughconductor" => {
            let (ks, t) = colour("specular_reflectance", Vec3::ONE)?;
            textures.specular = t;
            conductor(ctx, &p, ty == "roughconductor", ks)?
        }
        "null" => BsdfKind::Null,
        "dielectric" | "thindielectric" => {
            let int = ior(&p, "int_ior", 1.5046)?;
            let ext = ior(&p, "ext_ior", 1.000277)?;
            let eta = int / ext;
            if ty == "thindielectric" {
                BsdfKind::ThinDielectric { eta }
            } else {
                BsdfKind::Dielectric { eta }
            }
        }
        "roughdielectric" => {
            let int = ior(&p, "int_ior", 1.5046)?;
            let ext = ior(&p, "ext_ior", 1.000277)?;
            BsdfKind::RoughDielectric(RoughDielectric {
                distribution: microfacet(ctx, &p)?,
                eta: int / ext,
            })
        }
        "plastic" | "roughplastic" => {
            // Mitsuba's plastic: polypropylene in air by default.
            let int = ior(&p, "int_ior", 1.49)?;
            let ext = ior(&p, "ext_ior", 1.000277)?;
            let (kd, td) = colour("diffuse_reflectance", Vec3::splat(0.5))?;
            let given = p.tag_of("specular_reflectance").is_some()
                || textured.contains_key("specular_reflectance");
            let (ks, ts) = colour("specular_reflectance", Vec3::ONE)?;
            let nonlinear = p.boolean("nonlinear", false)?;
            (textures.diffuse, textures.specular) = (td, ts);
            let ks = given.then_some(ks);
            if ty == "roughplastic" {
                // Isotropic only, as Mitsuba's.
                let d = microfacet(ctx, &p)?;
                let r = RoughPlastic::new(kd, ks, int / ext, nonlinear, d, (kd, ks));
                BsdfKind::RoughPlastic(r)
            } else {
                BsdfKind::Plastic(Plastic::new(kd, ks, int / ext, nonlinear, (kd, ks)))
            }
        }
        _ => {
            let (kd, td) = colour("diffuse_reflectance", Vec3::splat(0.5))?;
            let (ks, ts) = colour("specular_reflectance", Vec3::splat(0.2))?;
            (textures.diffuse, textures.specular) = (td, ts);
            phong(ctx, &p, kd, ks)?
        }
    };
    p.finish()?;
    Ok(Bsdf {
        kind,
        twosided: false,
        textures,
    })
}

/// A `twosided` around one nested BSDF.
fn twosided(ctx: &Ctx, n: &Node, what: &str) -> Result<Bsdf, LoadError> {
    let inner: Vec<&Node> = n.children.iter().filter(|c| c.tag == "bsdf").collect();
    if let Some(c) = n.children.iter().find(|c| c.tag != "bsdf") {
        return Err(ctx.unexpected(c, what, "exactly one <bsdf>"));
    }
    let [inner] = inner.as_slice() else {
        return Err(ctx.err(
            n.pos,
            ErrorKind::Structure,
            format!("{what} wraps exactly one <bsdf>, found {}", inner.len()),
        ));
    };
    let mut b = build_bsdf(ctx, inner)?;
    if matches!(
        b.kind,
        BsdfKind::Dielectric { .. } | BsdfKind::RoughDielectric(_)
    ) || b.is_null()
    {
        return Err(ctx.err(
            inner.pos,
            ErrorKind::Structure,
            "twosided wraps diffuse, phong, plastic or conductor BSDFs (glass and null surfaces have no back to mirror)",
        ));
    }
    b.twosided = true;
    Ok(b)
}

/// Phong's exponent, and the energy check of its two colours.
fn phong(ctx: &Ctx, p: &Props, kd: Vec3, ks: Vec3) -> Result<BsdfKind, LoadError> {
    let e = p.float("exponent", 30.0)?;
    if e < 0.0 {
        return Err(ctx.err(
            p.node.pos,
            ErrorKind::InvalidValue,
            "phong exponent must be ≥ 0",
        ));
    }
    if (kd + ks).max_element() > 1.0 + 1e-6 {
        return Err(ctx.err(p.node.pos, ErrorKind::InvalidValue, format!("{}: diffuse_reflectance + specular_reflectance exceeds 1 in some channel; energy-conserving Phong needs their sum ≤ 1", p.what)));
    }
    Ok(BsdfKind::Phong {
        diffuse: kd,
        specular: ks,
        exponent: e,
    })
}

const ROUGH_DIELECTRIC: &[&str] = &[
    "int_ior",
    "ext_ior",
    "distribution",
    "alpha",
    "alpha_u",
    "alpha_v",
    "sample_visible",
];
const PLASTIC: &[&str] = &[
    "diffuse_reflectance",
    "specular_reflectance",
    "int_ior",
    "ext_ior",
    "nonlinear",
];
const ROUGH_PLASTIC: &[&str] = &[
    "diffuse_reflectance",
    "specular_reflectance",
    "int_ior",
    "ext_ior",
    "nonlinear",
    "distribution",
    "alpha",
    "sample_visible",
];
const CONDUCTOR: &[&str] = &["material", "eta", "k", "specular_reflectance"];
const ROUGH_CONDUCTOR: &[&str] = &[
    "material",
    "eta",
    "k",
    "specular_reflectance",
    "distribution",
    "alpha",
    "alpha_u",
    "alpha_v",
    "sample_visible",
];

/// A `conductor` or `roughconductor` (`rough`): its complex index from `eta` and `k` or a named
/// `material` (Mitsuba's presets; `none`, the default, reflects everything), its roughness.
/// A bare conductor is the perfect mirror it is in Mitsuba.
fn conductor(ctx: &Ctx, p: &Props, rough: bool, ks: Vec3) -> Result<BsdfKind, LoadError> {
    let material = p.string("material")?;
    let given = p.tag_of("eta").is_some() || p.tag_of("k").is_some();
    let (eta, k) = match (&material, given) {
        (Some((m, _)), false) if m != "none" => {
            let Some((_, e, k)) = crate::conductors::CONDUCTORS.iter().find(|c| c.0 == m) else {
                let names: Vec<&str> = crate::conductors::CONDUCTORS.iter().map(|c| c.0).collect();
                let msg = format!(
                    "unknown conductor material '{m}'; accepted: none, {}",
                    names.join(", ")
                );
                return Err(ctx.err(
                    material.as_ref().map_or(p.node.pos, |m| m.1),
                    ErrorKind::InvalidValue,
                    msg,
                ));
            };
            (Vec3::from(*e), Vec3::from(*k))
        }
        // Mitsuba's `none`: η = 0, k = 1, which reflects all light at every angle.
        _ => (
            p.rgb_nonneg("eta", Vec3::ZERO)?,
            p.rgb_nonneg("k", Vec3::ONE)?,
        ),
    };
    let distribution = if rough {
        Some(microfacet(ctx, p)?)
    } else {
        None
    };
    if distribution.is_none()
        && !given
        && material.is_none_or(|(m, _)| m == "none")
        && ks == Vec3::ONE
    {
        return Ok(BsdfKind::Mirror);
    }
    Ok(BsdfKind::Conductor(Conductor {
        distribution,
        eta,
        k,
        specular: ks,
    }))
}

/// Mitsuba's microfacet parameters: `distribution` (beckmann, the default, or ggx), `alpha`
/// (0.1) or both `alpha_u` and `alpha_v`; `sample_visible` is read (GGX always samples its
/// visible normals, Beckmann its normals by D cos θ: the same BSDF either way).
fn microfacet(ctx: &Ctx, p: &Props) -> Result<Microfacet, LoadError> {
    let kind = match p.string("distribution")? {
        None => MicrofacetKind::Beckmann,
        Some((d, pos)) => match d.to_lowercase().as_str() {
            "beckmann" => MicrofacetKind::Beckmann,
            "ggx" => MicrofacetKind::Ggx,
            _ => {
                let msg = format!(
                    "unknown distribution '{d}' of {}; accepted: beckmann, ggx",
                    p.what
                );
                return Err(ctx.err(pos, ErrorKind::InvalidValue, msg));
            }
        },
    };
    let alpha = p.float_opt("alpha")?;
    let (au, av) = (p.float_opt("alpha_u")?, p.float_opt("alpha_v")?);
    let (ax, ay) = match (alpha, au, av) {
        (Some(a), None, None) => (a, a),
        (None, Some(u), Some(v)) => (u, v),
        (None, None, None) => (0.1, 0.1),
        _ => {
            let msg = format!("{}: give either alpha or both alpha_u and alpha_v", p.what);
            return Err(ctx.err(p.node.pos, ErrorKind::InvalidValue, msg));
        }
    };
    for (name, a) in [("alpha", ax), ("alpha_v", ay)] {
        if !(a.is_finite() && a >= 0.0) {
            let msg = format!(
                "{name} of {} is {a}; a roughness must be a finite number ≥ 0",
                p.what
            );
            return Err(ctx.err(p.at(name), ErrorKind::InvalidValue, msg));
        }
    }
    let _ = p.boolean("sample_visible", true)?;
    // As Mitsuba: a roughness of 0 is clamped to 10⁻⁴ (use the smooth model for a mirror).
    Ok(Microfacet {
        kind,
        alpha_x: ax.max(1e-4),
        alpha_y: ay.max(1e-4),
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
