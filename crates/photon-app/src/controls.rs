//! The parameter panel's controls for photon settings, made from the settings schema
//! ([`photon_core::scene::schema`]): each control's range is its setting's range, its hover text
//! the setting's doc line, and it writes through the schema.

use photon_core::scene::PhotonSettings;
use photon_core::scene::schema::{self, Setting, Value};

/// The setting `name` of the schema, and the closed range its control offers.
fn numeric(name: &str) -> Option<(&'static Setting, f64, f64)> {
    let s = schema::setting(name)?;
    let (lo, hi) = s.kind.closed_range()?;
    Some((s, lo, hi))
}

/// What the panel shows for a name that is not a numeric setting: a bug in the panel, shown
/// in it rather than hidden.
fn missing(ui: &mut egui::Ui, name: &str) -> egui::Response {
    ui.colored_label(egui::Color32::RED, format!("no numeric setting {name}"))
}

/// A drag value for the numeric setting `name` of `st`, labelled `prefix`, moving by `speed`
/// per pixel; its response says whether it changed the setting.
pub fn drag(
    ui: &mut egui::Ui,
    st: &mut PhotonSettings,
    name: &str,
    prefix: &str,
    speed: f64,
) -> egui::Response {
    let Some((s, lo, hi)) = numeric(name) else {
        return missing(ui, name);
    };
    match s.get(st) {
        Value::Int(mut v) => {
            let r = ui.add(
                egui::DragValue::new(&mut v)
                    .range(lo as i64..=hi as i64)
                    .speed(speed)
                    .prefix(prefix),
            );
            if r.changed() {
                // In range by construction; the schema checks all the same.
                let _ = s.set(st, Value::Int(v));
            }
            r.on_hover_text(s.doc)
        }
        Value::Float(mut v) => {
            let r = ui.add(
                egui::DragValue::new(&mut v)
                    .range(lo..=hi)
                    .speed(speed)
                    .prefix(prefix),
            );
            if r.changed() {
                let _ = s.set(st, Value::Float(v));
            }
            r.on_hover_text(s.doc)
        }
        _ => missing(ui, name),
    }
}

/// [`drag`] for a setting that may be `auto` (derived from the scene): an `auto` checkbox,
/// beside the value the render uses (`derived`) while it is on, a drag value once it is off
/// (starting from `derived`). The response says whether either changed the setting.
pub fn drag_or_auto(
    ui: &mut egui::Ui,
    st: &mut PhotonSettings,
    name: &str,
    prefix: &str,
    speed: f64,
    derived: f32,
) -> bool {
    let Some(s) = schema::setting(name) else {
        missing(ui, name);
        return false;
    };
    let mut auto = s.get(st) == Value::Auto;
    let mut changed = false;
    ui.horizontal(|ui| {
        if auto {
            ui.label(format!("{prefix}{derived:.4}"))
                .on_hover_text(s.doc);
        } else {
            changed |= drag(ui, st, name, prefix, speed).changed();
        }
        if ui
            .checkbox(&mut auto, "auto")
            .on_hover_text(s.doc)
            .changed()
        {
            let v = if auto {
                Value::Auto
            } else {
                Value::Float(derived as f64)
            };
            changed |= s.set(st, v).is_ok();
        }
    });
    changed
}

/// A slider over the whole range of the float setting `name` of `st`.
pub fn slider(
    ui: &mut egui::Ui,
    st: &mut PhotonSettings,
    name: &str,
    text: &str,
) -> egui::Response {
    let Some((s, lo, hi)) = numeric(name) else {
        return missing(ui, name);
    };
    let Value::Float(mut v) = s.get(st) else {
        return missing(ui, name);
    };
    let r = ui.add(egui::Slider::new(&mut v, lo..=hi).text(text));
    if r.changed() {
        let _ = s.set(st, Value::Float(v));
    }
    r.on_hover_text(s.doc)
}

/// A drag value for samples per pixel (a sensor property; its range is the schema's
/// [`schema::SPP`]); true if it changed.
pub fn spp(ui: &mut egui::Ui, spp: &mut u32) -> egui::Response {
    ui.add(
        egui::DragValue::new(spp)
            .range(schema::SPP.0..=schema::SPP.1)
            .prefix("spp "),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use photon_core::scene::schema::Kind;

    #[test]
    fn every_numeric_control_spans_exactly_what_the_schema_allows() {
        for s in schema::SETTINGS {
            let Some((lo, hi)) = s.kind.closed_range() else {
                continue;
            };
            let value = |x: f64| match s.kind {
                Kind::Int { .. } => Value::Int(x as i64),
                _ => Value::Float(x),
            };
            assert_eq!(s.check(value(lo)), Ok(()), "{} at {lo}", s.name);
            assert_eq!(s.check(value(hi)), Ok(()), "{} at {hi}", s.name);
            if let Kind::Int { min, max } = s.kind {
                assert_eq!((lo as i64, hi as i64), (min, max), "{}", s.name);
            }
        }
    }
}
