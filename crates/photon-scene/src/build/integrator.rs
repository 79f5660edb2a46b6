//! `<integrator>`: `photon_mapper`, its properties read from the settings schema, or one of
//! Mitsuba's (`path`, `volpath`, `direct`, `moment`, …), accepted so its scenes load unchanged:
//! rendered by photon mapping with the depth limit carried over, saying so.

use super::*;

/// Mitsuba's integrators a scene may name, rendered by photon mapping with what carries over.
const MITSUBA_INTEGRATORS: &str = "path, volpath, volpathmis, ptracer, direct, moment";

pub(super) fn build_integrator(ctx: &Ctx, n: &Node) -> Result<PhotonSettings, LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let accepted = format!("photon_mapper, {MITSUBA_INTEGRATORS}");
    let ty = ctx.type_of(n, &accepted)?;
    let what = format!("<integrator type=\"{ty}\">");
    match ty {
        "photon_mapper" => {
            ctx.only_properties(n, &what)?;
            photon_mapper(ctx, n, what)
        }
        "moment" => {
            // It renders the integrators it wraps and their squares; the image is the first's.
            ctx.only_children(n, &what, &["integrator"], "the integrators it wraps")?;
            let inner = n.children.iter().find(|c| c.tag == "integrator");
            let Some(inner) = inner else {
                let msg = format!("{what} wraps no <integrator>");
                return Err(ctx.err(n.pos, ErrorKind::Structure, msg));
            };
            ctx.note(n.pos, what, "the image of the first integrator it wraps");
            build_integrator(ctx, inner)
        }
        "path" | "volpath" | "volpathmis" | "ptracer" | "direct" => {
            ctx.only_properties(n, &what)?;
            mitsuba(ctx, n, ty, what)
        }
        other => Err(ctx.unknown_type(n, "integrator", other, &accepted)),
    }
}

/// `photon_mapper`: every property, its type, range and default from the settings schema.
fn photon_mapper(ctx: &Ctx, n: &Node, what: String) -> Result<PhotonSettings, LoadError> {
    let names: Vec<&str> = schema::SETTINGS
        .iter()
        .filter(|s| s.source == schema::Source::Integrator)
        .map(|s| s.name)
        .collect();
    let p = Props::new(ctx.src, n, what, &names);
    let mut s = PhotonSettings::default();
    for setting in schema::SETTINGS
        .iter()
        .filter(|s| s.source == schema::Source::Integrator)
    {
        let value = read_setting(&p, setting)?;
        setting.set(&mut s, value).map_err(|why| {
            ctx.err(
                p.at(setting.name),
                ErrorKind::InvalidValue,
                format!("'{}' of {}: {why}", setting.name, p.what),
            )
        })?;
    }
    // A radius the file gives is meant: it switches the automatic one off unless the file
    // asks for that too (as `--radius R` does on the command line).
    if p.tag_of("global_lookup_radius").is_some() && p.tag_of("auto_radius").is_none() {
        s.auto_radius = false;
    }
    p.finish()?;
    Ok(s)
}

/// One of Mitsuba's own integrators, accepted so its scenes load unchanged: the scene is
/// rendered by photon mapping with the default settings, and the depth limit carries over
/// (`direct` has none: the scene gets all its light, not only the direct light Mitsuba's
/// `direct` shows). What does not carry over is noted, with what is used instead.
fn mitsuba(ctx: &Ctx, n: &Node, ty: &str, what: String) -> Result<PhotonSettings, LoadError> {
    let direct = ty == "direct";
    let accepted: &[&str] = if direct {
        &[
            "shading_samples",
            "emitter_samples",
            "bsdf_samples",
            "hide_emitters",
        ]
    } else {
        &["max_depth", "rr_depth", "hide_emitters", "samples_per_pass"]
    };
    let p = Props::new(ctx.src, n, what.clone(), accepted);
    // `direct` has no depth of its own: the scene is rendered with all its light, as the
    // references (Mitsuba's path tracer, unlimited depth) show it.
    let depth = if direct {
        None
    } else {
        u32::try_from(p.int_in("max_depth", -1, -1, 100_000)?).ok()
    };
    let unmodelled = [
        (
            "rr_depth",
            "Jensen's Russian roulette on photon paths (rr_depth 0)",
        ),
        ("hide_emitters", "emitters stay visible to the camera"),
        ("samples_per_pass", "the sensor's sample count"),
        ("shading_samples", "one shadow ray per light a sample"),
        ("emitter_samples", "one shadow ray per light a sample"),
        ("bsdf_samples", "one shadow ray per light a sample"),
    ];
    // Only those this integrator takes in Mitsuba: another is unused there too, an error.
    for (name, instead) in unmodelled.into_iter().filter(|(n, _)| accepted.contains(n)) {
        ctx.not_modelled(&p, name, instead);
    }
    p.finish()?;
    let carried = match depth {
        Some(d) => format!("max_depth {d}"),
        None if direct => "all the light (direct shows direct light only)".into(),
        None => "unlimited depth".into(),
    };
    let instead = format!("rendered by photon mapping, default settings, {carried}");
    ctx.note(n.pos, what, &instead);
    Ok(PhotonSettings {
        max_depth: depth,
        ..PhotonSettings::default()
    })
}

/// Reads `setting` from `p` with the reader its type needs; the default is the schema's.
fn read_setting(p: &Props, setting: &schema::Setting) -> Result<schema::Value, LoadError> {
    use schema::{Kind, Value};
    let name = setting.name;
    let default = setting.default_value();
    Ok(match setting.kind {
        Kind::Int { min, max } => {
            let d = match default {
                Value::Int(i) => i,
                _ => 0,
            };
            Value::Int(p.int_in(name, d, min, max)?)
        }
        Kind::Float { .. } => {
            if setting.auto == schema::Auto::Word && p.tag_of(name) == Some("string") {
                let (word, pos) = p.string(name)?.unwrap_or_default();
                setting.parse(&word).map_err(|why| {
                    p.src.error(
                        pos,
                        ErrorKind::InvalidValue,
                        format!("'{name}' of {}: {why}", p.what),
                    )
                })?
            } else {
                match default {
                    Value::Float(d) => Value::Float(p.float(name, d as f32)? as f64),
                    // No number to default to (`auto`): given or not.
                    d => p.float_opt(name)?.map_or(d, |x| Value::Float(x as f64)),
                }
            }
        }
        Kind::Bool => Value::Bool(p.boolean(name, default == Value::Bool(true))?),
        Kind::Choice(_) => match p.string(name)? {
            None => default,
            Some((word, pos)) => setting.parse(&word).map_err(|why| {
                p.src.error(
                    pos,
                    ErrorKind::InvalidValue,
                    format!("'{name}' of {}: {why}", p.what),
                )
            })?,
        },
    })
}
