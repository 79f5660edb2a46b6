//! `<integrator>`: `photon_mapper`, its properties read from the settings schema, or Mitsuba's
//! `path` (accepted so its scenes load, the depth limit carried over).

use super::*;

pub(super) fn build_integrator(ctx: &Ctx, n: &Node) -> Result<PhotonSettings, LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let ty = ctx.type_of(n, "photon_mapper, path")?;
    let what = format!("<integrator type=\"{ty}\">");
    ctx.only_properties(n, &what)?;
    let d = PhotonSettings::default();
    let depth = |v: i64| if v < 0 { None } else { Some(v as u32) };
    match ty {
        "photon_mapper" => {
            // Every property, its type, range and default come from the settings schema.
            let names: Vec<&str> = schema::SETTINGS
                .iter()
                .filter(|s| s.source == schema::Source::Integrator)
                .map(|s| s.name)
                .collect();
            let p = Props::new(ctx.src, n, what, &names);
            let mut s = d;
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
            p.finish()?;
            Ok(s)
        }
        "path" => {
            // Mitsuba's own path tracer element: accepted so its scenes load unchanged; the
            // photon settings take their defaults and the depth limit carries over.
            let p = Props::new(ctx.src, n, what, &["max_depth", "rr_depth"]);
            let s = PhotonSettings {
                max_depth: depth(p.int_in("max_depth", -1, -1, 100_000)?),
                ..d
            };
            let _ = p.int_in("rr_depth", 5, 0, 100_000)?;
            p.finish()?;
            Ok(s)
        }
        other => Err(ctx.unknown_type(n, "integrator", other, "photon_mapper, path")),
    }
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
