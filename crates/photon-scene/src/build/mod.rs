//! Stages 2 and 3: `$name` substitution, then building scene objects from nodes, one file per
//! plugin kind as in Mitsuba 3:
//!
//! | element | file |
//! |---|---|
//! | `<default>` substitution | `defaults.rs` |
//! | what shapes refer to by id (textures, BSDFs, media, area emitters) | `referenced.rs` |
//! | `<integrator>` | `integrator.rs` |
//! | `<sensor>`, `<film>`, `<rfilter>`, `<sampler>` | `sensor.rs` |
//! | `<bsdf>` | `bsdf.rs` |
//! | `<emitter>` (point, spot) | `emitter.rs` |
//! | `<shape>` | `../shapes.rs` |
//! | `<medium>`, `<phase>` | `../media.rs` |

mod bsdf;
mod defaults;
mod emitter;
mod integrator;
mod referenced;
mod sensor;

pub use bsdf::build_bsdf;
use defaults::apply_defaults;
use emitter::build_emitter;
use integrator::build_integrator;
use referenced::{build_referenced, check_unique_ids, is_area_emitter_with_id};
use sensor::build_sensor;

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

/// Where textures may stand, for messages about one that stands elsewhere.
const TEXTURES_WHERE: &str = "textures give colour properties of BSDFs (reflectance, diffuse_reflectance, specular_reflectance), an area emitter's radiance, a spot light's texture and a projector's irradiance";

/// Largest image side accepted as a number; whether the image fits in memory is checked with
/// everything else the render needs (`check_budget`).
pub const MAX_RESOLUTION: i64 = 1 << 20;

/// The longest attribute value `$name` substitution may produce.
const MAX_ATTRIBUTE_LEN: usize = 1 << 20;

const SCENE_CHILDREN: &str =
    "default, include, path, integrator, sensor, bsdf, texture, medium, shape, emitter";
pub const BSDF_TYPES: &str = "diffuse, conductor, roughconductor, dielectric, thindielectric, roughdielectric, twosided, phong, plastic, roughplastic, null";
const EMITTER_TYPES: &str =
    "area (inside a shape), point, spot, projector, directional, constant, envmap";

pub struct Ctx<'a> {
    pub src: &'a Source<'a>,
    /// Where the files the scene names are looked up.
    pub files: crate::files::Files<'a>,
    pub bsdf_ids: HashMap<String, usize>,
    pub bsdfs: Vec<Bsdf>,
    pub default_bsdf: Option<usize>,
    /// Media by id (scene-level ones; nested ones get generated names).
    pub medium_ids: HashMap<String, u32>,
    /// Every medium, in the order built.
    pub media: Vec<Medium>,
    /// Area emitters defined at scene level, by id, for shapes to refer to: their radiance.
    pub area_emitters: HashMap<String, photon_core::texture::Colour>,
    /// Scene-level textures by id.
    pub texture_ids: HashMap<String, u32>,
    /// Every texture, in the order built.
    pub textures: std::cell::RefCell<Vec<photon_core::texture::Texture>>,
    /// Images already read, by real path and `raw`: a file several textures name is read once.
    pub images: std::cell::RefCell<
        HashMap<(std::path::PathBuf, bool), std::sync::Arc<photon_core::texture::Bitmap>>,
    >,
    /// Subtracted from every position before it is rounded to f32 (see [`recentre_shift`]).
    pub shift: DVec3,
    /// The errors found so far: an object that fails is reported here and left out, and
    /// loading goes on with the next, so one run reports every independent mistake.
    pub errors: std::cell::RefCell<Vec<LoadError>>,
    /// What was read but is not modelled, with what is used instead ([`Scene::unmodelled`]).
    pub unmodelled: std::cell::RefCell<Vec<String>>,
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

    /// Reads property `name` of `p`, if given, as one Mitsuba accepts but photon does not
    /// model, and notes it with `instead`, what is used in its place.
    pub fn not_modelled(&self, p: &crate::props::Props, name: &str, instead: &str) {
        if let Some(pos) = p.take(name) {
            self.note(pos, format!("{name} of {}", p.what), instead);
        }
    }

    /// Adds texture `t` and returns its index.
    pub fn add_texture(&self, t: photon_core::texture::Texture) -> u32 {
        let mut v = self.textures.borrow_mut();
        v.push(t);
        v.len() as u32 - 1
    }

    /// Notes that `what`, at `pos`, is read but not modelled: `instead` is used.
    pub fn note(&self, pos: usize, what: String, instead: &str) {
        let (file, line, col) = self.src.locate(pos);
        let line = format!("{what} ({file}:{line}:{col}): {instead}");
        self.unmodelled.borrow_mut().push(line);
    }

    /// `r`'s value, or `None` with its error kept for the report.
    pub fn keep<T>(&self, r: Result<T, LoadError>) -> Option<T> {
        match r {
            Ok(v) => Some(v),
            Err(e) => {
                let mut errors = self.errors.borrow_mut();
                if errors.len() < crate::MAX_ERRORS {
                    errors.push(e);
                }
                None
            }
        }
    }

    /// True once [`crate::MAX_ERRORS`] errors are kept: loading stops there.
    pub fn full(&self) -> bool {
        self.errors.borrow().len() >= crate::MAX_ERRORS
    }

    pub fn err(&self, pos: usize, kind: ErrorKind, msg: impl Into<String>) -> LoadError {
        self.src.error(pos, kind, msg)
    }

    /// The error for an object element `n` of an unknown type `ty`: `what` names the kind of
    /// object (`sensor`, `medium`), `accepted` the types allowed.
    pub fn unknown_type(&self, n: &Node, what: &str, ty: &str, accepted: &str) -> LoadError {
        self.err(
            n.attr("type").map_or(n.pos, |a| a.pos),
            ErrorKind::UnknownPlugin,
            format!("unknown {what} type '{ty}'; accepted: {accepted}"),
        )
    }

    /// The error for a child element `c` that does not belong inside `inside`; `accepted`
    /// says what does.
    pub fn unexpected(&self, c: &Node, inside: &str, accepted: &str) -> LoadError {
        // Textures are properties in Mitsuba: say what they are, not that they are misplaced.
        let name = c.attr("name").map_or("", |a| a.value.as_str());
        let id = c.attr("id").map_or("", |a| a.value.as_str());
        let (kind, msg) = match c.tag.as_str() {
            "texture" => (
                ErrorKind::UnknownProperty,
                format!(
                    "'{name}' of {inside} is a <texture>, which {inside} does not take; {TEXTURES_WHERE}"
                ),
            ),
            "ref" if !name.is_empty() => (
                ErrorKind::UnknownProperty,
                format!(
                    "'{name}' of {inside} refers to '{id}', which {inside} does not take; {TEXTURES_WHERE}"
                ),
            ),
            tag => (
                ErrorKind::Structure,
                format!("unexpected <{tag}> inside {inside}; accepted: {accepted}"),
            ),
        };
        self.err(c.pos, kind, msg)
    }

    /// The type of the object element `n` (its attributes checked) when it is the one type
    /// `only` this loader knows for a `what`; else why not.
    pub fn only_type<'n>(&self, n: &'n Node, what: &str, only: &str) -> Result<&'n str, LoadError> {
        self.check_attrs(n, &["type", "id", "name"])?;
        let ty = self.type_of(n, only)?;
        if ty != only {
            return Err(self.unknown_type(n, what, ty, only));
        }
        Ok(ty)
    }

    /// Marks the one child `c` allowed of its kind as seen; `duplicate` is the error if one
    /// was seen before.
    pub fn once(
        &self,
        seen: &mut bool,
        c: &Node,
        duplicate: impl Into<String>,
    ) -> Result<(), LoadError> {
        if std::mem::replace(seen, true) {
            return Err(self.err(c.pos, ErrorKind::Duplicate, duplicate));
        }
        Ok(())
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
        self.only_children(n, what, &[], "properties")
    }

    /// Rejects any child element that is neither a property nor tagged one of `also`;
    /// `accepted` says what is allowed, in words.
    pub fn only_children(
        &self,
        n: &Node,
        what: &str,
        also: &[&str],
        accepted: &str,
    ) -> Result<(), LoadError> {
        let tag_ok = |t: &str| crate::props::PROPERTY_TAGS.contains(&t) || also.contains(&t);
        match n.children.iter().find(|c| !tag_ok(&c.tag)) {
            Some(c) => Err(self.unexpected(c, what, accepted)),
            None => Ok(()),
        }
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

    /// A vacuum standing in for the scene-level medium `id` that failed to build, so what
    /// refers to it reports nothing more (the load fails anyway).
    pub fn stand_in_medium(&mut self, id: &str) -> u32 {
        self.media.push(Medium {
            name: id.to_string(),
            sigma_t: Vec3::ZERO,
            albedo: Vec3::ZERO,
            phase: photon_core::medium::Phase::Isotropic,
        });
        self.media.len() as u32 - 1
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

/// The root must be `<scene version="3.x">` (2.x is read as well).
fn check_root(src: &Source, root: &Node) -> Result<(), LoadError> {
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
    Ok(())
}

/// The `id` of a scene-level object `c` that needs one (`missing` says why), refused if
/// `taken` already has it.
pub fn build_scene(
    src: &Source,
    mut root: Node,
    base_dir: &Path,
    opts: &LoadOptions,
) -> Result<Scene, LoadError> {
    check_root(src, &root)?;
    let mut files = crate::files::Files {
        base_dir,
        allow_outside: opts.allow_outside_paths,
        search: Vec::new(),
    };
    crate::include::expand(src, &mut root, &mut files, &mut Vec::new())?;
    apply_defaults(src, &mut root, &opts.overrides)?;
    // Stage 3: objects.
    let shift = recentre_shift(src, &root);
    let mut ctx = Ctx {
        src,
        files,
        bsdf_ids: HashMap::new(),
        bsdfs: Vec::new(),
        default_bsdf: None,
        medium_ids: HashMap::new(),
        media: Vec::new(),
        area_emitters: HashMap::new(),
        texture_ids: HashMap::new(),
        textures: Default::default(),
        images: Default::default(),
        shift,
        errors: Default::default(),
        unmodelled: Default::default(),
    };
    check_unique_ids(&ctx, &root);
    build_referenced(&mut ctx, &root);
    let mut settings = PhotonSettings::default();
    let (mut integrator_seen, mut sensor_seen) = (false, false);
    let mut sensor = None;
    let mut shapes = Vec::new();
    let mut lights = Vec::new();
    for c in &root.children {
        if ctx.full() {
            break;
        }
        match c.tag.as_str() {
            // Built first, for what refers to them.
            "default" | "bsdf" | "medium" | "texture" => {}
            "integrator" => {
                let once = ctx.once(&mut integrator_seen, c, "only one <integrator> is allowed");
                if let Some(s) = ctx.keep(once.and_then(|()| build_integrator(&ctx, c))) {
                    settings = s;
                }
            }
            "sensor" => {
                let once = ctx.once(&mut sensor_seen, c, "only one <sensor> is supported");
                if ctx.keep(once).is_some() {
                    let built = build_sensor(&mut ctx, c);
                    sensor = ctx.keep(built).or(sensor);
                }
            }
            "shape" => {
                let built = build_shape(&mut ctx, c, shapes.len());
                shapes.extend(ctx.keep(built));
            }
            // Built above, for the shapes that refer to it.
            "emitter" if is_area_emitter_with_id(c) => {}
            "emitter" => {
                let built = build_emitter(&mut ctx, c).and_then(|l| {
                    // As Mitsuba: one light at infinity per scene.
                    let infinite = |l: &Light| matches!(l, Light::Environment { .. });
                    if infinite(&l) && lights.iter().any(infinite) {
                        let msg = "only one environment emitter (constant or envmap) is allowed per scene, as in Mitsuba";
                        return Err(src.error(c.pos, ErrorKind::Duplicate, msg));
                    }
                    Ok(l)
                });
                lights.extend(ctx.keep(built));
            }
            other => {
                ctx.keep::<()>(Err(src.error(
                    c.pos,
                    ErrorKind::Structure,
                    format!("unknown element <{other}> in <scene>; accepted: {SCENE_CHILDREN}"),
                )));
            }
        }
    }
    if let Some(e) = LoadError::join(ctx.errors.take()) {
        return Err(e);
    }
    // A sensor that failed was reported above; here only a scene without one.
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
        textures: ctx.textures.take(),
        settings,
        origin: shift,
        unmodelled: ctx.unmodelled.take(),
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
