//! `<sensor type="perspective">`: the camera, its `<film>` and pixel filter, and its `<sampler>`.

use super::*;

pub(super) fn build_sensor(
    ctx: &mut Ctx,
    n: &Node,
) -> Result<(Camera, Film, u32, SamplerKind), LoadError> {
    ctx.only_type(n, "sensor", "perspective")?;
    let mut film = Film {
        width: 768,
        height: 576,
        filter: PixelFilter::Gaussian { stddev: 0.5 },
    };
    let mut spp = 4u32;
    let mut sampler = SamplerKind::Independent;
    let mut seen_film = false;
    let mut seen_sampler = false;
    for c in &n.children {
        match c.tag.as_str() {
            "film" => {
                ctx.once(&mut seen_film, c, "only one <film> per sensor")?;
                film = build_film(ctx, c)?;
            }
            "sampler" => {
                ctx.once(&mut seen_sampler, c, "only one <sampler> per sensor")?;
                (spp, sampler) = build_sampler(ctx, c)?;
            }
            "ref" | "medium" => {}
            t if crate::props::PROPERTY_TAGS.contains(&t) => {}
            _ => {
                return Err(ctx.unexpected(
                    c,
                    "<sensor>",
                    "film, sampler, a medium (ref or nested) and properties",
                ));
            }
        }
    }
    let p = Props::new(
        ctx.src,
        n,
        "<sensor type=\"perspective\">".into(),
        &["fov", "fov_axis", "to_world", "near_clip", "far_clip"],
    );
    let (fov, fov_axis) = fov_of(ctx, &p)?;
    // Mitsuba's perspective camera takes it and is a pinhole itself (its thinlens would use it).
    ctx.not_modelled(
        &p,
        "focus_distance",
        "a pinhole camera, everything in focus",
    );
    let to_world = ctx.place(p.transform("to_world")?.unwrap_or(DMat4::IDENTITY));
    let near_clip = p.float("near_clip", 0.01)?;
    let far_clip = p.float("far_clip", 10_000.0)?;
    if !(near_clip >= 0.0 && far_clip > near_clip) {
        return Err(ctx.err(
            p.at("near_clip"),
            ErrorKind::InvalidValue,
            "near_clip must be ≥ 0 and below far_clip",
        ));
    }
    p.finish()?;
    let medium = crate::media::endpoint_medium(ctx, n, "<sensor>")?;
    Ok((
        Camera {
            to_world,
            fov_deg: fov,
            fov_axis,
            near_clip,
            far_clip,
            medium,
        },
        film,
        spp,
        sampler,
    ))
}

/// `<sampler>`: its kind (Mitsuba's own read as ours, see [`SamplerKind::parse`]) and its
/// `sample_count`, the samples per pixel.
fn build_sampler(ctx: &Ctx, c: &Node) -> Result<(u32, SamplerKind), LoadError> {
    ctx.check_attrs(c, &["type", "id", "name"])?;
    let ty = ctx.type_of(c, "independent")?;
    let Some(kind) = SamplerKind::parse(ty) else {
        return Err(ctx.unknown_type(c, "sampler", ty, SamplerKind::NAMES));
    };
    ctx.only_properties(c, "<sampler>")?;
    let p = Props::new(
        ctx.src,
        c,
        format!("<sampler type=\"{ty}\">"),
        &["sample_count", "seed"],
    );
    let spp = p.int_in(
        "sample_count",
        4,
        schema::SPP.0 as i64,
        schema::SPP.1 as i64,
    )? as u32;
    let _ = p.int("seed", 0)?;
    p.finish()?;
    Ok((spp, kind))
}

/// The pixel filters, by Mitsuba's names.
const RFILTER_TYPES: &str = "box, gaussian, tent, mitchell, lanczos";

/// `<rfilter>`: box, gaussian (`stddev`), tent (`radius`), mitchell (`B`, `C`) or lanczos
/// (`lobes`), in pixels.
fn build_rfilter(ctx: &Ctx, c: &Node) -> Result<PixelFilter, LoadError> {
    ctx.check_attrs(c, &["type", "id", "name"])?;
    ctx.only_properties(c, "<rfilter>")?;
    let ty = ctx.type_of(c, RFILTER_TYPES)?;
    let accepted: &[&str] = match ty {
        "box" => &[],
        "gaussian" => &["stddev"],
        "tent" => &["radius"],
        "mitchell" => &["B", "C"],
        "lanczos" => &["lobes"],
        other => return Err(ctx.unknown_type(c, "rfilter", other, RFILTER_TYPES)),
    };
    let p = Props::new(ctx.src, c, format!("<rfilter type=\"{ty}\">"), accepted);
    // Wider than 4 pixels blurs more than any real use wants, and each sample would reach
    // that many pixels around it.
    let width = |name: &str, default: f32, max: f32| -> Result<f32, LoadError> {
        let w = p.float(name, default)?;
        if !(w > 0.0 && w <= max) {
            let msg = format!(
                "{} of {} must be in (0, {max}] pixels, got {w}",
                name, p.what
            );
            return Err(ctx.err(p.at(name), ErrorKind::InvalidValue, msg));
        }
        Ok(w)
    };
    let filter = match ty {
        "gaussian" => PixelFilter::Gaussian {
            stddev: width("stddev", 0.5, 4.0)?,
        },
        "tent" => PixelFilter::Tent {
            radius: width("radius", 1.0, 4.0)?,
        },
        "mitchell" => PixelFilter::Mitchell {
            b: p.float("B", 1.0 / 3.0)?,
            c: p.float("C", 1.0 / 3.0)?,
        },
        "lanczos" => PixelFilter::Lanczos {
            lobes: p.int_in("lobes", 3, 1, 4)? as u32,
        },
        _ => PixelFilter::Box,
    };
    p.finish()?;
    Ok(filter)
}

fn build_film(ctx: &Ctx, n: &Node) -> Result<Film, LoadError> {
    ctx.only_type(n, "film", "hdrfilm")?;
    let mut filter = PixelFilter::Gaussian { stddev: 0.5 };
    for c in &n.children {
        match c.tag.as_str() {
            "rfilter" => filter = build_rfilter(ctx, c)?,
            t if crate::props::PROPERTY_TAGS.contains(&t) => {}
            _ => return Err(ctx.unexpected(c, "<film>", "rfilter and properties")),
        }
    }
    let p = Props::new(
        ctx.src,
        n,
        "<film type=\"hdrfilm\">".into(),
        &["width", "height", "pixel_format", "component_format"],
    );
    let width = p.int_in("width", 768, 1, MAX_RESOLUTION)? as u32;
    let height = p.int_in("height", 576, 1, MAX_RESOLUTION)? as u32;
    let whole = "the whole image is rendered";
    let unmodelled = [
        (
            "file_format",
            "the format of the file given with -o (.exr or .png)",
        ),
        ("sample_border", "samples only inside the image"),
        ("compensate", "plain summation"),
        ("crop_offset_x", whole),
        ("crop_offset_y", whole),
        ("crop_width", whole),
        ("crop_height", whole),
    ];
    for (name, instead) in unmodelled {
        ctx.not_modelled(&p, name, instead);
    }
    // Mitsuba's output formats: we always write RGB float (EXR) or sRGB (PNG), so any of
    // these is fine, and an unknown one is a mistake worth naming.
    let formats: [(&str, &[&str], &str); 2] = [
        ("pixel_format", &["rgb", "rgba"], " (written as rgb)"),
        ("component_format", &["float16", "float32"], ""),
    ];
    for (name, accepted, note) in formats {
        if let Some((f, pos)) = p.string(name)?
            && !accepted.iter().any(|a| *a == f)
        {
            let accepted = accepted.join(", ");
            return Err(ctx.err(
                pos,
                ErrorKind::InvalidValue,
                format!("{name} '{f}' is not supported; accepted: {accepted}{note}"),
            ));
        }
    }
    p.finish()?;
    Ok(Film {
        width,
        height,
        filter,
    })
}

/// The field of view of a perspective camera or projector `p` and the axis it measures, as
/// Mitsuba reads `fov` and `fov_axis`.
pub(super) fn fov_of(ctx: &Ctx, p: &Props) -> Result<(f32, FovAxis), LoadError> {
    // Without fov, Mitsuba derives it from a 50 mm lens on a 36×24 mm film: diagonal 2·atan(43.27/100).
    let fov_given = p.float_opt("fov")?;
    let fov = fov_given.unwrap_or(46.793);
    if !(fov > 0.0 && fov < 180.0) {
        return Err(ctx.err(
            p.at("fov"),
            ErrorKind::InvalidValue,
            format!("fov {fov} is out of range (allowed: between 0 and 180 degrees)"),
        ));
    }
    let fov_axis = match p.string("fov_axis")? {
        None if fov_given.is_none() => FovAxis::Diagonal,
        None => FovAxis::X,
        Some((s, pos)) => match s.as_str() {
            "x" => FovAxis::X,
            "y" => FovAxis::Y,
            "diagonal" => FovAxis::Diagonal,
            "smaller" => FovAxis::Smaller,
            "larger" => FovAxis::Larger,
            _ => {
                return Err(ctx.err(
                    pos,
                    ErrorKind::InvalidValue,
                    format!("unknown fov_axis '{s}'; accepted: x, y, diagonal, smaller, larger"),
                ));
            }
        },
    };
    Ok((fov, fov_axis))
}
