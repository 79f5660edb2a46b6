//! Stages 2 and 3: `$name` substitution, then building scene objects from nodes.

use crate::props::Props;
use crate::shapes::build_shape;
use crate::xml::{Node, Source};
use crate::{ErrorKind, LoadError, LoadOptions};
use glam::{DMat4, DVec3, Mat4, Vec3};
use photon_core::bsdf::{Bsdf, BsdfKind};
use photon_core::medium::Medium;
use photon_core::render::budget::{MemoryEstimate, MemoryLimit, Overrun};
use photon_core::sampler::SamplerKind;
use photon_core::scene::{
    Camera, Film, FovAxis, Light, PhotonSettings, PixelFilter, Scene, schema,
};
use std::collections::HashMap;
use std::path::Path;

/// Largest image side accepted as a number; whether the image fits in memory is checked with
/// everything else the render needs (`check_budget`).
pub const MAX_RESOLUTION: i64 = 1 << 20;

/// The longest attribute value `$name` substitution may produce.
const MAX_ATTRIBUTE_LEN: usize = 1 << 20;

const SCENE_CHILDREN: &str = "default, integrator, sensor, bsdf, medium, shape, emitter";
pub const BSDF_TYPES: &str = "diffuse, conductor, dielectric, twosided, phong, null";
const EMITTER_TYPES: &str = "area (inside a shape), point, spot";

pub struct Ctx<'a> {
    pub src: &'a Source<'a>,
    pub base_dir: &'a Path,
    /// Mesh files may lie outside `base_dir`'s tree (`--allow-outside-paths`).
    pub allow_outside_paths: bool,
    pub bsdf_ids: HashMap<String, usize>,
    pub bsdfs: Vec<Bsdf>,
    pub default_bsdf: Option<usize>,
    /// Media by id (scene-level ones; nested ones get generated names).
    pub medium_ids: HashMap<String, u32>,
    /// Every medium, in the order built.
    pub media: Vec<Medium>,
    /// Subtracted from every position before it is rounded to f32 (see [`recentre_shift`]).
    pub shift: DVec3,
}

impl Ctx<'_> {
    /// A transform composed in f64, moved by `-shift` and only then rounded to f32.
    pub fn place(&self, m: DMat4) -> Mat4 {
        (DMat4::from_translation(-self.shift) * m).as_mat4()
    }

    /// A world position in f64, moved by `-shift` and rounded to f32.
    pub fn place_point(&self, p: DVec3) -> Vec3 {
        (p - self.shift).as_vec3()
    }

    pub fn err(&self, pos: usize, kind: ErrorKind, msg: impl Into<String>) -> LoadError {
        self.src.error(pos, kind, msg)
    }

    /// The `type` attribute of an object element.
    pub fn type_of<'n>(&self, n: &'n Node, allowed: &str) -> Result<&'n str, LoadError> {
        n.attr("type").map(|a| a.value.as_str()).ok_or_else(|| {
            self.err(
                n.pos,
                ErrorKind::Structure,
                format!("<{}> needs a type attribute (allowed: {allowed})", n.tag),
            )
        })
    }

    /// Rejects attributes other than `allowed` on an object element.
    pub fn check_attrs(&self, n: &Node, allowed: &[&str]) -> Result<(), LoadError> {
        crate::props::check_attrs(self.src, n, allowed)
    }

    /// Rejects any child element that is not a property (for objects without nested objects).
    pub fn only_properties(&self, n: &Node, what: &str) -> Result<(), LoadError> {
        for c in &n.children {
            if !crate::props::PROPERTY_TAGS.contains(&c.tag.as_str()) {
                return Err(self.err(
                    c.pos,
                    ErrorKind::Structure,
                    format!(
                        "unexpected <{}> inside {what}; only properties belong here",
                        c.tag
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Builds a nested `<medium>` and returns its index.
    pub fn add_medium(&mut self, n: &Node) -> Result<u32, LoadError> {
        let name = n.attr("id").map_or_else(
            || format!("medium_{}", self.media.len()),
            |a| a.value.clone(),
        );
        let m = crate::media::build_medium(self, n, name)?;
        self.media.push(m);
        Ok(self.media.len() as u32 - 1)
    }

    /// The index of Mitsuba's default BSDF (diffuse 0.5), created on first use.
    pub fn default_bsdf(&mut self) -> usize {
        if let Some(i) = self.default_bsdf {
            return i;
        }
        self.bsdfs.push(Bsdf::diffuse(Vec3::splat(0.5)));
        let i = self.bsdfs.len() - 1;
        self.default_bsdf = Some(i);
        i
    }
}

/// The names a map defines, sorted and comma-separated ("none" if empty): what an error about
/// an unknown `$name` or `<ref id>` lists as allowed.
pub fn defined_names<V>(names: &HashMap<String, V>) -> String {
    let mut known: Vec<&str> = names.keys().map(String::as_str).collect();
    known.sort_unstable();
    if known.is_empty() {
        "none".to_string()
    } else {
        known.join(", ")
    }
}

/// Refuses a scene whose render would not fit in memory (see
/// [`photon_core::render::budget`]), pointing at the film or the photon count, whichever needs
/// more.
fn check_budget(
    src: &Source,
    root: &Node,
    settings: &PhotonSettings,
    film: &photon_core::scene::Film,
    opts: &LoadOptions,
) -> Result<(), LoadError> {
    let limit = match opts.memory_limit {
        Some(l) => l,
        None => MemoryLimit::from_env().map_err(|e| src.error(0, ErrorKind::Limit, e))?,
    };
    let estimate = MemoryEstimate::of(settings, film.width, film.height);
    let Err(e) = estimate.check(&limit) else {
        return Ok(());
    };
    let child = |n: &'_ Node, tag: &str| n.children.iter().find(|c| c.tag == tag).map(|c| c.pos);
    let sensor = root.children.iter().find(|c| c.tag == "sensor");
    let film_pos = sensor
        .and_then(|s| child(s, "film"))
        .or(sensor.map(|s| s.pos));
    let integrator = root.children.iter().find(|c| c.tag == "integrator");
    let photons_pos = integrator.map(|n| {
        n.children
            .iter()
            .find(|c| {
                c.attr("name")
                    .is_some_and(|a| a.value == "global_photons" || a.value == "caustic_photons")
            })
            .map_or(n.pos, |c| c.pos)
    });
    let photons_first = match e.reason {
        Overrun::Photons => true,
        Overrun::Pixels => false,
        Overrun::Memory => estimate.photons >= estimate.image,
    };
    let pos = if photons_first {
        photons_pos.or(film_pos)
    } else {
        film_pos.or(photons_pos)
    };
    Err(src.error(pos.unwrap_or(root.pos), ErrorKind::Limit, e.to_string()))
}

/// Expands the `$other` references in default `name`'s value, depth first; `path` holds the
/// defaults being expanded, so a reference back into it is a cycle.
fn expand_default(
    src: &Source,
    name: &str,
    vars: &mut HashMap<String, String>,
    at: &HashMap<String, usize>,
    path: &mut Vec<String>,
) -> Result<(), LoadError> {
    let Some(&pos) = at.get(name) else {
        return Ok(()); // An override: literal.
    };
    if !vars[name].contains('$') {
        return Ok(());
    }
    if let Some(i) = path.iter().position(|p| p == name) {
        let cycle: Vec<&str> = path[i..].iter().map(String::as_str).chain([name]).collect();
        return Err(src.error(
            pos,
            ErrorKind::Cycle,
            format!(
                "<default> '{name}' refers to itself: {} (allowed: defaults that use other defaults without a circle)",
                cycle.join(" → ")
            ),
        ));
    }
    path.push(name.to_string());
    let value = vars[name].clone();
    for r in references(&value) {
        if vars.contains_key(r) {
            expand_default(src, r, vars, at, path)?;
        }
    }
    path.pop();
    let mut node = Node {
        tag: "default".into(),
        attrs: vec![crate::xml::Attr {
            name: "value".into(),
            value,
            pos,
        }],
        children: Vec::new(),
        pos,
    };
    substitute(src, &mut node, vars)?;
    vars.insert(name.to_string(), node.attrs.remove(0).value);
    Ok(())
}

/// The `$name`s a value refers to.
fn references(value: &str) -> Vec<&str> {
    value
        .split('$')
        .skip(1)
        .map(|t| {
            let end = t
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(t.len());
            &t[..end]
        })
        .collect()
}

/// Replaces `$name` in every attribute value (defaults first-wins, overrides win over defaults).
fn substitute(
    src: &Source,
    node: &mut Node,
    vars: &HashMap<String, String>,
) -> Result<(), LoadError> {
    for a in &mut node.attrs {
        if !a.value.contains('$') {
            continue;
        }
        let mut out = String::new();
        let mut rest = a.value.as_str();
        while let Some(i) = rest.find('$') {
            out.push_str(&rest[..i]);
            let tail = &rest[i + 1..];
            let end = tail
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(tail.len());
            let name = &tail[..end];
            match vars.get(name) {
                // Defaults that use defaults can grow exponentially ("$b$b", b = "$c$c", …):
                // stop before the text gets absurd, not after.
                Some(v) if out.len() + v.len() > MAX_ATTRIBUTE_LEN => {
                    return Err(src.error(
                        a.pos,
                        ErrorKind::Limit,
                        format!(
                            "substituting '${name}' makes this value longer than {MAX_ATTRIBUTE_LEN} characters"
                        ),
                    ));
                }
                Some(v) => out.push_str(v),
                None => {
                    let known = defined_names(vars);
                    return Err(src.error(
                        a.pos,
                        ErrorKind::Unresolved,
                        format!("'${name}' has no <default>; defined: {known}"),
                    ));
                }
            }
            rest = &tail[end..];
        }
        out.push_str(rest);
        a.value = out;
    }
    for c in &mut node.children {
        substitute(src, c, vars)?;
    }
    Ok(())
}

pub fn build_scene(
    src: &Source,
    mut root: Node,
    base_dir: &Path,
    opts: &LoadOptions,
) -> Result<Scene, LoadError> {
    let overrides = &opts.overrides;
    if root.tag != "scene" {
        return Err(src.error(
            root.pos,
            ErrorKind::Structure,
            format!(
                "the root element must be <scene version=\"3.0.0\">, not <{}>",
                root.tag
            ),
        ));
    }
    match root.attr("version") {
        None => {
            return Err(src.error(
                root.pos,
                ErrorKind::Structure,
                "<scene> needs a version attribute (e.g. version=\"3.0.0\")",
            ));
        }
        Some(v) if !v.value.starts_with("3.") && !v.value.starts_with("2.") => {
            return Err(src.error(
                v.pos,
                ErrorKind::InvalidValue,
                format!(
                    "scene version '{}' is not supported (allowed: 3.x)",
                    v.value
                ),
            ));
        }
        _ => {}
    }
    // Stage 2: defaults. A default's value may itself use `$other` defaults (expanded here,
    // with cycles refused); `-D` overrides are taken literally and win.
    let mut vars: HashMap<String, String> = HashMap::new();
    let mut at: HashMap<String, usize> = HashMap::new();
    for c in &root.children {
        if c.tag == "default" {
            let (Some(n), Some(v)) = (c.attr("name"), c.attr("value")) else {
                return Err(src.error(
                    c.pos,
                    ErrorKind::Structure,
                    "<default> needs name and value attributes",
                ));
            };
            if !vars.contains_key(&n.value) {
                vars.insert(n.value.clone(), v.value.clone());
                at.insert(n.value.clone(), v.pos);
            }
        }
    }
    for (k, v) in overrides {
        vars.insert(k.clone(), v.clone());
        at.remove(k);
    }
    // In file order, so the same file always reports the same default of a cycle.
    let mut names: Vec<String> = at.keys().cloned().collect();
    names.sort_by_key(|n| at[n]);
    for name in names {
        let mut path = Vec::new();
        expand_default(src, &name, &mut vars, &at, &mut path)?;
    }
    substitute(src, &mut root, &vars)?;

    // Stage 3: objects. BSDFs with ids first, so shapes may refer to ones defined later.
    let shift = recentre_shift(src, &root);
    let mut ctx = Ctx {
        src,
        base_dir,
        allow_outside_paths: opts.allow_outside_paths,
        bsdf_ids: HashMap::new(),
        bsdfs: Vec::new(),
        default_bsdf: None,
        medium_ids: HashMap::new(),
        media: Vec::new(),
        shift,
    };
    for c in &root.children {
        if c.tag == "medium" {
            let id = c.attr("id").ok_or_else(|| {
                src.error(
                    c.pos, ErrorKind::Structure,
                    "a <medium> at scene level needs an id so shapes, the sensor and emitters can refer to it",
                )
            })?;
            if ctx.medium_ids.contains_key(&id.value) {
                return Err(src.error(
                    id.pos,
                    ErrorKind::Duplicate,
                    format!("id '{}' is defined twice", id.value),
                ));
            }
            let m = ctx.add_medium(c)?;
            ctx.medium_ids.insert(id.value.clone(), m);
        }
    }
    for c in &root.children {
        if c.tag == "bsdf" {
            let id = c.attr("id").ok_or_else(|| {
                src.error(
                    c.pos,
                    ErrorKind::Structure,
                    "a <bsdf> at scene level needs an id so shapes can refer to it",
                )
            })?;
            if ctx.bsdf_ids.contains_key(&id.value) {
                return Err(src.error(
                    id.pos,
                    ErrorKind::Duplicate,
                    format!("id '{}' is defined twice", id.value),
                ));
            }
            let b = build_bsdf(&ctx, c)?;
            ctx.bsdfs.push(b);
            ctx.bsdf_ids.insert(id.value.clone(), ctx.bsdfs.len() - 1);
        }
    }
    let mut settings = PhotonSettings::default();
    let mut integrator_seen = false;
    let mut sensor = None;
    let mut shapes = Vec::new();
    let mut lights = Vec::new();
    for c in &root.children {
        match c.tag.as_str() {
            "default" | "bsdf" | "medium" => {}
            "integrator" => {
                if integrator_seen {
                    return Err(src.error(
                        c.pos,
                        ErrorKind::Duplicate,
                        "only one <integrator> is allowed",
                    ));
                }
                integrator_seen = true;
                settings = build_integrator(&ctx, c)?;
            }
            "sensor" => {
                if sensor.is_some() {
                    return Err(src.error(
                        c.pos,
                        ErrorKind::Duplicate,
                        "only one <sensor> is supported",
                    ));
                }
                sensor = Some(build_sensor(&mut ctx, c)?);
            }
            "shape" => shapes.push(build_shape(&mut ctx, c, shapes.len())?),
            "emitter" => lights.push(build_emitter(&mut ctx, c)?),
            other => {
                return Err(src.error(
                    c.pos,
                    ErrorKind::Structure,
                    format!("unknown element <{other}> in <scene>; accepted: {SCENE_CHILDREN}"),
                ));
            }
        }
    }
    let Some((camera, film, spp, sampler)) = sensor else {
        return Err(src.error(
            root.pos,
            ErrorKind::Structure,
            "the scene has no <sensor type=\"perspective\">",
        ));
    };
    settings.sampler = sampler;
    check_budget(src, &root, &settings, &film, opts)?;
    Ok(Scene {
        name: String::new(),
        camera,
        film,
        spp,
        shapes,
        bsdfs: ctx.bsdfs,
        lights,
        media: ctx.media,
        settings,
        origin: shift,
    })
}

/// Scenes whose camera lies within this distance of the origin (per axis) keep the file's
/// coordinates exactly, so what the inspector shows is what the file says.
const RECENTRE_BEYOND: f64 = 1024.0;

/// How far to move the whole scene before rounding it to f32: the camera's position, when it lies
/// more than 1024 units from the origin. f32 has 24 bits, so at 10⁵ its spacing is ~0.008 and a
/// light 0.01 below a ceiling would land on it; composing every transform in f64 and subtracting
/// the camera's position first gives what the camera sees the precision it has near the origin
/// (camera-relative coordinates, as game engines do for large worlds).
/// Errors in the sensor are reported later, where it is built; here they mean no shift.
fn recentre_shift(src: &Source, root: &Node) -> DVec3 {
    let Some(sensor) = root.children.iter().find(|c| c.tag == "sensor") else {
        return DVec3::ZERO;
    };
    let to_world = sensor
        .children
        .iter()
        .find(|c| c.tag == "transform" && c.attr("name").is_some_and(|a| a.value == "to_world"));
    let Some(Ok(m)) = to_world.map(|t| crate::transform::parse_transform(src, t)) else {
        return DVec3::ZERO;
    };
    let origin = m.transform_point3(DVec3::ZERO);
    if origin.abs().max_element() > RECENTRE_BEYOND {
        origin
    } else {
        DVec3::ZERO
    }
}

pub fn build_bsdf(ctx: &Ctx, n: &Node) -> Result<Bsdf, LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let ty = ctx.type_of(n, BSDF_TYPES)?;
    let what = format!("<bsdf type=\"{ty}\">");
    if ty == "twosided" {
        let inner: Vec<&Node> = n.children.iter().filter(|c| c.tag == "bsdf").collect();
        for c in &n.children {
            if c.tag != "bsdf" {
                return Err(ctx.err(
                    c.pos,
                    ErrorKind::Structure,
                    format!(
                        "unexpected <{}> in {what}; it wraps exactly one <bsdf>",
                        c.tag
                    ),
                ));
            }
        }
        let [inner] = inner.as_slice() else {
            return Err(ctx.err(
                n.pos,
                ErrorKind::Structure,
                format!("{what} wraps exactly one <bsdf>, found {}", inner.len()),
            ));
        };
        let mut b = build_bsdf(ctx, inner)?;
        if b.is_specular() || b.is_null() {
            return Err(ctx.err(
                inner.pos,
                ErrorKind::Structure,
                "twosided wraps diffuse or phong BSDFs (mirrors and glass are handled as they are)",
            ));
        }
        b.twosided = true;
        return Ok(b);
    }
    ctx.only_properties(n, &what)?;
    let (accepted, kind): (&[&str], _) = match ty {
        "diffuse" => (&["reflectance"], None),
        "conductor" => (&["material"], None),
        "dielectric" => (&["int_ior", "ext_ior"], None),
        "null" => (&[], None),
        "phong" => (
            &["diffuse_reflectance", "specular_reflectance", "exponent"],
            None,
        ),
        other => {
            return Err(ctx.err(
                n.attr("type").map_or(n.pos, |a| a.pos),
                ErrorKind::UnknownPlugin,
                format!("unknown BSDF type '{other}'; accepted: {BSDF_TYPES}"),
            ));
        }
    };
    let _: Option<()> = kind;
    let p = Props::new(ctx.src, n, what.clone(), accepted);
    let kind = match ty {
        "diffuse" => {
            let r = p.rgb_nonneg("reflectance", Vec3::splat(0.5))?;
            if r.max_element() > 1.0 {
                return Err(ctx.err(
                    p.at("reflectance"),
                    ErrorKind::InvalidValue,
                    format!("reflectance of {what} exceeds 1: the surface would create energy"),
                ));
            }
            BsdfKind::Diffuse { reflectance: r }
        }
        "conductor" => {
            match p.string("material")? {
                Some((m, _)) if m == "none" => {}
                Some((m, pos)) => return Err(ctx.err(pos, ErrorKind::InvalidValue, format!("conductor material '{m}' is not supported; accepted: none (a perfect mirror)"))),
                None => return Err(ctx.err(n.pos, ErrorKind::Structure, "a conductor needs <string name=\"material\" value=\"none\"/> (a perfect mirror; measured metals are not supported)")),
            }
            BsdfKind::Mirror
        }
        "null" => BsdfKind::Null,
        "dielectric" => {
            let int = ior(&p, "int_ior", 1.5046)?;
            let ext = ior(&p, "ext_ior", 1.000277)?;
            BsdfKind::Dielectric { eta: int / ext }
        }
        _ => {
            let kd = p.rgb_nonneg("diffuse_reflectance", Vec3::splat(0.5))?;
            let ks = p.rgb_nonneg("specular_reflectance", Vec3::splat(0.2))?;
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

fn build_integrator(ctx: &Ctx, n: &Node) -> Result<PhotonSettings, LoadError> {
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
        other => Err(ctx.err(
            n.attr("type").map_or(n.pos, |a| a.pos),
            ErrorKind::UnknownPlugin,
            format!("unknown integrator type '{other}'; accepted: photon_mapper, path"),
        )),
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

fn build_sensor(ctx: &mut Ctx, n: &Node) -> Result<(Camera, Film, u32, SamplerKind), LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let ty = ctx.type_of(n, "perspective")?;
    if ty != "perspective" {
        return Err(ctx.err(
            n.attr("type").map_or(n.pos, |a| a.pos),
            ErrorKind::UnknownPlugin,
            format!("unknown sensor type '{ty}'; accepted: perspective"),
        ));
    }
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
                if seen_film {
                    return Err(ctx.err(c.pos, ErrorKind::Duplicate, "only one <film> per sensor"));
                }
                seen_film = true;
                film = build_film(ctx, c)?;
            }
            "sampler" => {
                if seen_sampler {
                    return Err(ctx.err(c.pos, ErrorKind::Duplicate, "only one <sampler> per sensor"));
                }
                seen_sampler = true;
                ctx.check_attrs(c, &["type", "id", "name"])?;
                let ty = ctx.type_of(c, "independent")?;
                let Some(kind) = SamplerKind::parse(ty) else {
                    return Err(ctx.err(
                        c.attr("type").map_or(c.pos, |a| a.pos), ErrorKind::UnknownPlugin,
                        format!("unknown sampler type '{ty}'; accepted: {}", SamplerKind::NAMES),
                    ));
                };
                sampler = kind;
                ctx.only_properties(c, "<sampler>")?;
                let p = Props::new(
                    ctx.src,
                    c,
                    format!("<sampler type=\"{ty}\">"),
                    &["sample_count", "seed"],
                );
                spp = p.int_in(
                    "sample_count",
                    4,
                    schema::SPP.0 as i64,
                    schema::SPP.1 as i64,
                )? as u32;
                let _ = p.int("seed", 0)?;
                p.finish()?;
            }
            "ref" | "medium" => {}
            t if crate::props::PROPERTY_TAGS.contains(&t) => {}
            other => return Err(ctx.err(
                c.pos, ErrorKind::Structure,
                format!(
                    "unexpected <{other}> inside <sensor>; accepted: film, sampler, a medium (ref or nested) and properties"
                ),
            )),
        }
    }
    let p = Props::new(
        ctx.src,
        n,
        "<sensor type=\"perspective\">".into(),
        &["fov", "fov_axis", "to_world", "near_clip", "far_clip"],
    );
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

fn build_film(ctx: &Ctx, n: &Node) -> Result<Film, LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let ty = ctx.type_of(n, "hdrfilm")?;
    if ty != "hdrfilm" {
        return Err(ctx.err(
            n.attr("type").map_or(n.pos, |a| a.pos),
            ErrorKind::UnknownPlugin,
            format!("unknown film type '{ty}'; accepted: hdrfilm"),
        ));
    }
    let mut filter = PixelFilter::Gaussian { stddev: 0.5 };
    for c in &n.children {
        match c.tag.as_str() {
            "rfilter" => {
                ctx.check_attrs(c, &["type", "id", "name"])?;
                ctx.only_properties(c, "<rfilter>")?;
                let ty = ctx.type_of(c, "box, gaussian")?;
                let p = Props::new(
                    ctx.src,
                    c,
                    format!("<rfilter type=\"{ty}\">"),
                    if ty == "gaussian" { &["stddev"] } else { &[] },
                );
                filter = match ty {
                    "box" => PixelFilter::Box,
                    "gaussian" => {
                        let s = p.float("stddev", 0.5)?;
                        if !(s > 0.0 && s <= 4.0) {
                            return Err(ctx.err(
                                c.pos,
                                ErrorKind::InvalidValue,
                                "gaussian stddev must be in (0, 4] pixels",
                            ));
                        }
                        PixelFilter::Gaussian { stddev: s }
                    }
                    other => {
                        return Err(ctx.err(
                            c.attr("type").map_or(c.pos, |a| a.pos),
                            ErrorKind::UnknownPlugin,
                            format!("unknown rfilter type '{other}'; accepted: box, gaussian"),
                        ));
                    }
                };
                p.finish()?;
            }
            t if crate::props::PROPERTY_TAGS.contains(&t) => {}
            other => {
                return Err(ctx.err(
                    c.pos,
                    ErrorKind::Structure,
                    format!("unexpected <{other}> inside <film>; accepted: rfilter and properties"),
                ));
            }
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
    if let Some((f, pos)) = p.string("pixel_format")?
        && f != "rgb"
        && f != "rgba"
    {
        return Err(ctx.err(
            pos,
            ErrorKind::InvalidValue,
            format!("pixel_format '{f}' is not supported; accepted: rgb, rgba (written as rgb)"),
        ));
    }
    if let Some((f, pos)) = p.string("component_format")?
        && f != "float32"
        && f != "float16"
    {
        return Err(ctx.err(
            pos,
            ErrorKind::InvalidValue,
            format!("component_format '{f}' is not supported; accepted: float16, float32"),
        ));
    }
    p.finish()?;
    Ok(Film {
        width,
        height,
        filter,
    })
}

fn build_emitter(ctx: &mut Ctx, n: &Node) -> Result<Light, LoadError> {
    ctx.check_attrs(n, &["type", "id", "name"])?;
    let ty = ctx.type_of(n, EMITTER_TYPES)?.to_string();
    let ty = ty.as_str();
    let what = format!("<emitter type=\"{ty}\">");
    for c in &n.children {
        if !crate::props::PROPERTY_TAGS.contains(&c.tag.as_str())
            && !matches!(c.tag.as_str(), "ref" | "medium")
        {
            return Err(ctx.err(
                c.pos, ErrorKind::Structure,
                format!(
                    "unexpected <{}> inside {what}; accepted: properties and a medium (ref or nested)",
                    c.tag
                ),
            ));
        }
    }
    let medium = crate::media::endpoint_medium(ctx, n, &what)?;
    match ty {
        "point" => {
            let p = Props::new(ctx.src, n, what, &["intensity", "position", "to_world"]);
            let intensity = p.rgb_nonneg("intensity", Vec3::ONE)?;
            let pos = p.point("position")?;
            let tw = p.transform("to_world")?;
            let position = match (pos, tw) {
                (Some(_), Some(_)) => {
                    return Err(ctx.err(
                        n.pos,
                        ErrorKind::InvalidValue,
                        "a point emitter takes position or to_world, not both",
                    ));
                }
                (Some(x), None) => ctx.place_point(x),
                (None, Some(m)) => ctx.place_point(m.transform_point3(DVec3::ZERO)),
                (None, None) => ctx.place_point(DVec3::ZERO),
            };
            p.finish()?;
            Ok(Light::Point {
                position,
                intensity,
                medium,
            })
        }
        "spot" => {
            let p = Props::new(
                ctx.src,
                n,
                what,
                &["intensity", "cutoff_angle", "beam_width", "to_world"],
            );
            let intensity = p.rgb_nonneg("intensity", Vec3::ONE)?;
            let cutoff = p.float("cutoff_angle", 20.0)?;
            let beam = p.float("beam_width", cutoff * 0.75)?;
            if !(cutoff > 0.0 && cutoff <= 90.0) {
                return Err(ctx.err(
                    p.at("cutoff_angle"),
                    ErrorKind::InvalidValue,
                    format!("cutoff_angle {cutoff} is out of range (allowed: (0, 90] degrees)"),
                ));
            }
            if !(beam >= 0.0 && beam <= cutoff) {
                return Err(ctx.err(
                    p.at("beam_width"),
                    ErrorKind::InvalidValue,
                    format!("beam_width {beam} must be between 0 and cutoff_angle ({cutoff})"),
                ));
            }
            let to_world = ctx.place(p.transform("to_world")?.unwrap_or(DMat4::IDENTITY));
            p.finish()?;
            Ok(Light::Spot {
                to_world,
                intensity,
                cutoff: cutoff.to_radians(),
                beam_width: beam.to_radians(),
                medium,
            })
        }
        "area" => Err(ctx.err(
            n.pos,
            ErrorKind::Structure,
            "an area emitter must be placed inside a <shape>",
        )),
        other => Err(ctx.err(
            n.attr("type").map_or(n.pos, |a| a.pos),
            ErrorKind::UnknownPlugin,
            format!("unknown emitter type '{other}'; accepted: {EMITTER_TYPES}"),
        )),
    }
}
