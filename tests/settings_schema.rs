//! One settings schema (`photon_core::scene::schema`): the loader, the command line and the
//! book take exactly its names and ranges; a value outside a range is refused with the range,
//! wherever it comes from. (The app's controls, saved settings and demo `set` are checked in
//! photon-app's tests; `photon render`'s flags against the schema in the binary's unit tests.)

mod common;
use common::*;
use photon_core::scene::PhotonSettings;
use photon_core::scene::schema::{self, Kind, Source, Value};
use std::path::Path;

/// A minimal scene whose integrator holds `props`.
fn scene_with(props: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
<integrator type="photon_mapper">
{props}
</integrator>
<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
</scene>
"#
    )
}

/// The property element that writes `v` for `setting`.
fn property(setting: &schema::Setting, v: &str) -> String {
    let tag = match setting.kind {
        Kind::Int { .. } => "integer",
        Kind::Float { .. } => "float",
        Kind::Bool => "boolean",
        Kind::Choice(_) => "string",
    };
    format!(r#"<{tag} name="{}" value="{v}"/>"#, setting.name)
}

fn load(text: &str) -> Result<photon_core::scene::Scene, photon_scene::LoadError> {
    photon_scene::load_str(text, "s.xml", Path::new("."), &[])
}

/// Values just inside and just outside each end of `kind`'s range, as text.
fn edges(kind: Kind) -> (Vec<String>, Vec<String>) {
    match kind {
        Kind::Int { min, max } => {
            let mut ok = vec![min.to_string(), max.to_string()];
            ok.dedup();
            let mut bad = Vec::new();
            if min > i64::MIN {
                bad.push((min - 1).to_string());
            }
            if max < i64::MAX {
                bad.push((max + 1).to_string());
            }
            (ok, bad)
        }
        Kind::Float { min, max, .. } => {
            // Inside: the ends a control offers; outside: just past each end, or the end itself
            // where it is excluded (the control's end then lies inside it).
            let (lo, hi) = kind.closed_range().unwrap();
            let step = (max - min) * 1e-3;
            let below = if lo > min { min } else { min - step };
            let above = if hi < max { max } else { max + step };
            (
                vec![lo.to_string(), hi.to_string()],
                vec![below.to_string(), above.to_string()],
            )
        }
        Kind::Bool => (vec!["true".into(), "false".into()], vec!["yes".into()]),
        Kind::Choice(names) => (
            names.iter().map(|n| n.to_string()).collect(),
            vec!["nonsense".into()],
        ),
    }
}

#[test]
fn the_loader_takes_exactly_the_schemas_properties_and_ranges() {
    let integrator: Vec<&schema::Setting> = schema::SETTINGS
        .iter()
        .filter(|s| s.source == Source::Integrator)
        .collect();
    // The names: an unknown property lists what is accepted.
    let err = load(&scene_with(r#"<float name="zz" value="1"/>"#)).unwrap_err();
    let listed: Vec<&str> = err
        .message
        .split("accepted: ")
        .nth(1)
        .unwrap()
        .split(", ")
        .collect();
    let names: Vec<&str> = integrator.iter().map(|s| s.name).collect();
    assert_eq!(listed, names);
    // Defaults: an empty integrator is the schema's defaults.
    let scene = load(&scene_with("")).unwrap();
    assert_eq!(scene.settings, PhotonSettings::default());
    for s in integrator {
        let (ok, bad) = edges(s.kind);
        for v in ok {
            match load(&scene_with(&property(s, &v))) {
                Ok(scene) => {
                    // Compared as stored (through f32).
                    let want = s.parse(&v).map(schema::show);
                    assert_eq!(Ok(s.text(&scene.settings)), want, "{} = {v}", s.name)
                }
                // In range, but more photons than a map can index: refused by the memory
                // budget, a separate check, with its own kind.
                Err(e) if e.kind == photon_scene::ErrorKind::Limit => {
                    assert!(s.name.ends_with("_photons"), "{} = {v}: {e}", s.name)
                }
                Err(e) => panic!("{} = {v} refused: {e}", s.name),
            }
        }
        for v in bad {
            let e = load(&scene_with(&property(s, &v)))
                .err()
                .unwrap_or_else(|| panic!("{} = {v} was taken", s.name));
            assert!(
                e.to_string().contains("s.xml:3:") && e.message.contains(&s.allowed()),
                "{} = {v}: {e}",
                s.name
            );
        }
    }
}

#[test]
fn settings_round_trip_through_their_text_and_flags() {
    let s = PhotonSettings {
        normal_exclusion: false,
        normal_threshold: 0.5,
        auto_radius: true,
        volume_step: Some(0.125),
        max_depth: Some(7),
        sampler: photon_core::sampler::SamplerKind::Sobol,
        ..Default::default()
    };
    for setting in schema::SETTINGS {
        let mut t = PhotonSettings::default();
        let v = setting.parse(&setting.text(&s)).unwrap();
        setting.set(&mut t, v).unwrap();
        assert_eq!(setting.get(&t), setting.get(&s), "{}", setting.name);
    }
    // Flags read back what they write, including the two that set a second setting.
    let mut t = PhotonSettings::default();
    for setting in schema::flagged() {
        schema::apply_flag(
            &mut t,
            setting.flag.unwrap(),
            &schema::flag_text(&s, setting),
        )
        .unwrap();
    }
    for setting in schema::flagged() {
        assert_eq!(
            schema::flag_text(&t, setting),
            schema::flag_text(&s, setting),
            "--{}",
            setting.flag.unwrap()
        );
    }
    assert_eq!(
        schema::setting("volume_step").unwrap().parse("auto"),
        Ok(Value::Auto)
    );
}

#[test]
fn same_photon_pass_follows_the_schemas_passes() {
    let base = PhotonSettings::default();
    for setting in schema::SETTINGS {
        let mut changed = base.clone();
        // Another allowed value.
        let (ok, _) = edges(setting.kind);
        let other = ok
            .iter()
            .map(|v| setting.parse(v).unwrap())
            .find(|v| *v != setting.get(&base))
            .unwrap();
        setting.set(&mut changed, other).unwrap();
        assert_ne!(changed, base, "{}", setting.name);
        assert_eq!(
            base.same_photon_pass(&changed),
            setting.pass == schema::Pass::Estimate,
            "{}",
            setting.name
        );
    }
}

#[test]
fn the_books_settings_table_is_generated_from_the_schema() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = format!(
        "<!-- Generated by tests/settings_schema.rs from photon_core::scene::schema: do not edit. -->\n\n{}",
        schema::markdown_table()
    );
    let path = root.join("book/src/generated/integrator-settings.md");
    if std::env::var_os("UPDATE_BOOK").is_some() {
        std::fs::write(&path, &out).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert_eq!(
        committed, out,
        "book/src/generated/integrator-settings.md is stale: UPDATE_BOOK=1 cargo test --test settings_schema"
    );
    let chapter = std::fs::read_to_string(root.join("book/src/scene-format.md")).unwrap();
    assert!(chapter.contains("{{#include generated/integrator-settings.md}}"));
}

#[test]
fn the_command_line_refuses_out_of_range_settings_with_the_range() {
    for (flag, bad, says) in [
        ("--k", "0", "allowed: 1 to 10000"),
        ("--alpha", "1", "between 0 and 1, both excluded"),
        ("--sppm", "-2", "allowed: 0 to 100000"),
        ("--normal-exclusion", "1.5", "a normal_threshold of -1 to 1"),
        (
            "--sampler",
            "stratified",
            "allowed: independent, halton, sobol",
        ),
    ] {
        let o = photon(&["render", "-o", "/tmp/never.png", flag, bad]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(says),
            "{flag} {bad}: {err}"
        );
    }
    // Sweep axes too.
    let o = photon(&[
        "sweep",
        "--reference",
        "tests/data/refs/cornell-glass.exr",
        "-o",
        "/tmp/never.csv",
        "--k",
        "0",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("allowed: 1 to 10000"),
        "{err}"
    );
}
