//! The scene format's property tables, generated from the loader itself: for every element type,
//! a scene with one unknown property makes the loader say which properties that element accepts,
//! and the same load, recorded (`photon_scene::record_property_reads`), gives each property's
//! type and the default the loader's code uses when the file leaves it out.
//! The lists are written to `book/src/generated/scene-properties.md` (included by the chapter
//! "The scene format"), and every accepted property must also appear in that chapter's
//! hand-written tables, with its default — so the book cannot miss or keep a property the loader
//! does not have.
//!
//! `UPDATE_BOOK=1 cargo test --test scene_format_tables` rewrites the generated file.

use std::path::Path;

const PROBE: &str = r#"<float name="zz_probe" value="0"/>"#;
const FILM: &str = r#"<film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>"#;

/// (element as the book names it, scene text with `@` where the probe goes).
fn elements() -> Vec<(&'static str, String)> {
    let sensor = format!(r#"<sensor type="perspective">{FILM}</sensor>"#);
    let scene = |body: &str| format!("<scene version=\"3.0.0\">\n{sensor}\n{body}\n</scene>\n");
    let mut v = vec![
        (
            r#"<integrator type="photon_mapper">"#,
            scene(r#"<integrator type="photon_mapper">@</integrator>"#),
        ),
        (
            r#"<integrator type="path">"#,
            scene(r#"<integrator type="path">@</integrator>"#),
        ),
        (
            r#"<sensor type="perspective">"#,
            format!(
                "<scene version=\"3.0.0\">\n<sensor type=\"perspective\">@{FILM}</sensor>\n</scene>\n"
            ),
        ),
        (
            r#"<film type="hdrfilm">"#,
            "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><film type=\"hdrfilm\">@</film></sensor>\n</scene>\n"
                .to_string(),
        ),
        (
            r#"<rfilter type="gaussian">"#,
            "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><film type=\"hdrfilm\"><rfilter type=\"gaussian\">@</rfilter></film></sensor>\n</scene>\n"
                .to_string(),
        ),
    ];
    for (s, label) in [
        ("independent", r#"<sampler type="independent">"#),
        ("stratified", r#"<sampler type="stratified">"#),
        ("halton", r#"<sampler type="halton">"#),
        ("sobol", r#"<sampler type="sobol">"#),
        ("ldsampler", r#"<sampler type="ldsampler">"#),
    ] {
        v.push((
            label,
            format!("<scene version=\"3.0.0\">\n<sensor type=\"perspective\">{FILM}<sampler type=\"{s}\">@</sampler></sensor>\n</scene>\n"),
        ));
    }
    for (label, shape) in [
        (r#"<shape type="rectangle">"#, "rectangle"),
        (r#"<shape type="disk">"#, "disk"),
        (r#"<shape type="cube">"#, "cube"),
        (r#"<shape type="sphere">"#, "sphere"),
    ] {
        v.push((label, scene(&format!(r#"<shape type="{shape}">@</shape>"#))));
    }
    v.push((
        r#"<shape type="obj">"#,
        scene(r#"<shape type="obj"><string name="filename" value="degenerate.obj"/>@</shape>"#),
    ));
    for (label, bsdf) in [
        (
            r#"<bsdf type="diffuse">"#,
            r#"<bsdf type="diffuse" id="b">@</bsdf>"#,
        ),
        (
            r#"<bsdf type="conductor">"#,
            r#"<bsdf type="conductor" id="b"><string name="material" value="none"/>@</bsdf>"#,
        ),
        (
            r#"<bsdf type="dielectric">"#,
            r#"<bsdf type="dielectric" id="b">@</bsdf>"#,
        ),
        (
            r#"<bsdf type="phong">"#,
            r#"<bsdf type="phong" id="b">@</bsdf>"#,
        ),
        (
            r#"<bsdf type="null">"#,
            r#"<bsdf type="null" id="b">@</bsdf>"#,
        ),
    ] {
        v.push((label, scene(bsdf)));
    }
    v.push((
        r#"<emitter type="point">"#,
        scene(r#"<emitter type="point">@</emitter>"#),
    ));
    v.push((
        r#"<emitter type="spot">"#,
        scene(r#"<emitter type="spot">@</emitter>"#),
    ));
    v.push((
        r#"<emitter type="area">"#,
        scene(r#"<shape type="rectangle"><emitter type="area">@</emitter></shape>"#),
    ));
    v.push((
        r#"<medium type="homogeneous">"#,
        scene(r#"<medium type="homogeneous" id="m">@</medium>"#),
    ));
    v.push((
        r#"<phase type="hg">"#,
        scene(r#"<medium type="homogeneous" id="m"><phase type="hg">@</phase></medium>"#),
    ));
    v
}

/// What the loader says `label` accepts, and what it read of `label`'s properties (name →
/// (tags, default)).
fn accepted(label: &str, text: &str) -> (Vec<String>, Vec<photon_scene::PropertyRead>) {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/hard");
    let text = text.replace('@', PROBE);
    let (result, reads) = photon_scene::record_property_reads(|| {
        photon_scene::load_str(&text, "probe.xml", &base, &[])
    });
    let reads = reads.into_iter().filter(|r| r.object == label).collect();
    let err = result.expect_err(&format!("{label} took the probe property"));
    assert_eq!(
        err.kind,
        photon_scene::ErrorKind::UnknownProperty,
        "{label}: {err}"
    );
    let list = err
        .message
        .split("accepted: ")
        .nth(1)
        .unwrap_or_else(|| panic!("{label}: no accepted list in '{}'", err.message));
    // "accepted: none": an element that takes no property at all.
    let names = list
        .split(", ")
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty() && s != "none")
        .collect();
    (names, reads)
}

#[test]
fn the_books_property_tables_match_the_loader() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = String::from(
        "<!-- Generated by tests/scene_format_tables.rs from the loader's own lists and defaults: do not edit. -->\n\n| element | property | type | default |\n|---|---|---|---|\n",
    );
    // The chapter with the settings table it includes (generated from the settings schema).
    let chapter = std::fs::read_to_string(root.join("book/src/scene-format.md")).unwrap()
        + &std::fs::read_to_string(root.join("book/src/generated/integrator-settings.md"))
            .unwrap_or_default();
    let mut missing = Vec::new();
    for (label, text) in elements() {
        let (names, reads) = accepted(label, &text);
        if names.is_empty() {
            out.push_str(&format!("| `{label}` | (none) | | |\n"));
        }
        for (i, n) in names.iter().enumerate() {
            let read = reads.iter().find(|r| &r.name == n);
            let (tags, default) = match read {
                Some(r) => (
                    format!("`{}`", r.tags),
                    r.default.clone().unwrap_or_else(|| "—".into()),
                ),
                // Read in a way the recorder does not see (a nested element, a medium ref).
                None => ("".into(), "—".into()),
            };
            let element = if i == 0 {
                format!("`{label}`")
            } else {
                String::new()
            };
            out.push_str(&format!("| {element} | `{n}` | {tags} | {default} |\n"));
            if !chapter.contains(&format!("`{n}`")) {
                missing.push(format!("{label} {n}"));
            }
        }
    }
    let path = root.join("book/src/generated/scene-properties.md");
    if std::env::var_os("UPDATE_BOOK").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &out).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert_eq!(
        committed, out,
        "book/src/generated/scene-properties.md is stale: UPDATE_BOOK=1 cargo test --test scene_format_tables"
    );
    assert!(
        missing.is_empty(),
        "properties the loader accepts that the chapter's tables do not document: {missing:?}"
    );
}
