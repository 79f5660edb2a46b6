//! `photon info`.

use super::{load_scene, parse_define};
use anyhow::Result;
use clap::Args;
use photon_core::World;
use photon_core::light::LightSource;
use photon_core::scene::ShapeGeometry;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Arguments of `photon info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// Scene file; the built-in default scene if absent.
    pub scene: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Override a scene `<default>`: -D name=value.
    #[arg(short = 'D', value_parser = parse_define, value_name = "NAME=VALUE")]
    pub define: Vec<(String, String)>,
}

/// How photon emission chooses a light.
const LIGHT_PICK: &str = "lights picked in proportion to their power (luminance)";
/// How the eye pass samples direct light.
const SHADOW_RAYS: &str = "one per light at every diffuse or glossy shading point";
/// Why no volume data is built when a scene has no medium.
const NO_MEDIA: &str =
    "no participating media in the scene, so no volume photon map or medium data is built";

/// What the scene's media are and what is built for them (one line each, or why nothing is).
fn media_lines(world: &World) -> Vec<String> {
    let sc = &world.scene;
    if !world.has_media {
        return vec![NO_MEDIA.to_string()];
    }
    let s = &sc.settings;
    let mut out: Vec<String> = sc
        .media
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let i = i as u32;
            let mut users: Vec<String> = Vec::new();
            if sc.camera.medium == Some(i) {
                users.push("the camera".into());
            }
            for sh in &sc.shapes {
                if sh.interior == Some(i) {
                    users.push(format!("inside {}", sh.name));
                }
                if sh.exterior == Some(i) {
                    users.push(format!("around {}", sh.name));
                }
            }
            let lights = world.lights.media.iter().filter(|l| **l == Some(i)).count();
            if lights > 0 {
                users.push(format!("{lights} light(s)"));
            }
            let phase = match m.phase {
                photon_core::medium::Phase::Isotropic => "isotropic".to_string(),
                photon_core::medium::Phase::HenyeyGreenstein { g } => format!("Henyey–Greenstein g {g}"),
            };
            format!(
                "{}: homogeneous, σ_t ({:.4}, {:.4}, {:.4}) per unit (mean free path {:.3}), albedo ({:.3}, {:.3}, {:.3}), {phase}; {}",
                m.name,
                m.sigma_t.x,
                m.sigma_t.y,
                m.sigma_t.z,
                1.0 / m.sigma_t.max_element().max(1e-30),
                m.albedo.x,
                m.albedo.y,
                m.albedo.z,
                if users.is_empty() { "used by nothing".to_string() } else { users.join(", ") }
            )
        })
        .collect();
    let caustic = world.has_specular() && s.caustic_photons > 0;
    out.push(format!(
        "volume photon map built from the global pass{}: k {}, radius {:.4}; ray-marching step {}; single scattering by shadow rays at every step",
        if caustic { ", a volume caustic map from the caustic pass" } else { "" },
        s.volume_lookup_size,
        world.volume_radius(),
        s.volume_step.map_or("auto (1/24 of the scene's size)".to_string(), |v| format!("{v}"))
    ));
    out
}

/// Each light's name, kind and how it is sampled, in the order of the light list.
fn light_samplers(world: &World) -> Vec<(String, &'static str, String)> {
    world
        .lights
        .sources
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let (name, how) = match l {
                LightSource::AreaMesh { shape, tris, .. } => {
                    let sh = &world.scene.shapes[*shape as usize];
                    let total = match &sh.geometry {
                        ShapeGeometry::Mesh(m) => m.indices.len(),
                        ShapeGeometry::Sphere { .. } => 0,
                    };
                    let skipped = total.saturating_sub(tris.len());
                    (
                        sh.name.clone(),
                        format!(
                            "{} triangles, points uniform by area{}; photons cosine-distributed",
                            tris.len(),
                            if skipped > 0 {
                                format!(" ({skipped} of zero area never sampled)")
                            } else {
                                String::new()
                            }
                        ),
                    )
                }
                LightSource::AreaSphere { shape, .. } => (
                    world.scene.shapes[*shape as usize].name.clone(),
                    "points uniform over the sphere's area; photons cosine-distributed".into(),
                ),
                LightSource::Point { .. } => (
                    format!("light {i}"),
                    "a point (delta): reached by shadow rays only; photons uniform over all directions".into(),
                ),
                LightSource::Spot { cutoff, .. } => (
                    format!("light {i}"),
                    format!(
                        "a point (delta): reached by shadow rays only; photons uniform in its {:.4}° cone",
                        cutoff.to_degrees()
                    ),
                ),
                LightSource::Projector(_) => (
                    format!("light {i}"),
                    "a point (delta) casting an image: reached by shadow rays only; photons uniform over its image".into(),
                ),
                LightSource::Directional { radius, .. } => (
                    format!("light {i}"),
                    format!("one direction (delta): reached by shadow rays only; photons from a disc of the scene's radius {radius:.4}"),
                ),
                LightSource::Environment(e) => (
                    format!("light {i}"),
                    match &e.map {
                        Some(m) => format!(
                            "at infinity, a {} × {} map: shadow rays by its luminance × sin θ; photons from a disc of the scene's radius {:.4}",
                            m.image.width, m.image.height, e.radius
                        ),
                        None => format!(
                            "at infinity, uniform: shadow rays uniform over the sphere; photons from a disc of the scene's radius {:.4}",
                            e.radius
                        ),
                    },
                ),
            };
            (name, l.kind_name(), how)
        })
        .collect()
}

/// Runs `photon info`.
pub fn run(a: InfoArgs) -> Result<()> {
    let scene = load_scene(a.scene.as_deref(), &a.define)?;
    let world = World::new(scene);
    let f = Facts::of(&world);
    if a.json {
        println!("{}", f.json(&world));
    } else {
        f.print(&world);
    }
    Ok(())
}

/// What `photon info` says of a scene, computed once for the text and the JSON.
struct Facts<'a> {
    triangles: usize,
    spheres: usize,
    bsdfs: BTreeMap<&'static str, usize>,
    lights: BTreeMap<&'a str, usize>,
    lit: bool,
    global: bool,
    specular: bool,
    caustic: bool,
    caustic_why: String,
    delta_through_glass: bool,
    bytes: usize,
    estimate: photon_core::render::budget::MemoryEstimate,
    limit: photon_core::render::budget::MemoryLimit,
    samplers: Vec<(String, &'static str, String)>,
    shift: glam::DVec3,
    recentred: bool,
    /// The integrator that would render it, or why none can.
    integrator: Result<&'static str, String>,
}

impl<'a> Facts<'a> {
    fn of(world: &'a World) -> Self {
        let sc = &world.scene;
        let (mut triangles, mut spheres) = (0usize, 0usize);
        for s in &sc.shapes {
            match &s.geometry {
                ShapeGeometry::Mesh(m) => triangles += m.indices.len(),
                ShapeGeometry::Sphere { .. } => spheres += 1,
            }
        }
        let mut bsdfs: BTreeMap<&str, usize> = BTreeMap::new();
        for s in &sc.shapes {
            let b = &sc.bsdfs[s.bsdf];
            let name = b.kind.name();
            *bsdfs.entry(name).or_default() += 1;
        }
        let mut lights: BTreeMap<&str, usize> = BTreeMap::new();
        for l in &world.lights.sources {
            *lights.entry(l.kind_name()).or_default() += 1;
        }
        let lit = world.lights.total_luminance() > 0.0;
        let global = lit && world.has_diffuse() && sc.settings.global_photons > 0;
        let specular = world.has_specular();
        let caustic = global && specular && sc.settings.caustic_photons > 0;
        let caustic_why = if !specular {
            "no mirror or glass surface: no L S+ D paths".to_string()
        } else if !caustic {
            "specular surfaces present, but no photons requested or nothing to store them"
                .to_string()
        } else {
            "mirror or glass surfaces present: L S+ D paths".to_string()
        };
        let delta_through_glass = specular && world.lights.sources.iter().any(|l| l.is_delta());
        let photons = if global {
            sc.settings.global_photons
        } else {
            0
        } + if caustic {
            sc.settings.caustic_photons
        } else {
            0
        };
        let bytes = photons * std::mem::size_of::<photon_core::photon::Photon>();
        let estimate = photon_core::render::budget::MemoryEstimate::of(
            &sc.settings,
            sc.film.width,
            sc.film.height,
        );
        let limit = super::guards().memory_limit;
        let samplers = light_samplers(world);
        let shift = sc.origin;
        let recentred = shift.length_squared() > 0.0;
        let opts = photon_core::render::RenderOptions {
            width: sc.film.width,
            height: sc.film.height,
            spp: sc.spp,
            component: photon_core::scene::Component::All,
        };
        let integrator = photon_core::integrator::for_scene(world, &opts)
            .map(|i| photon_core::integrator::Integrator::name(&i))
            .map_err(|e| e.to_string());
        Self {
            triangles,
            spheres,
            bsdfs,
            lights,
            lit,
            global,
            specular,
            caustic,
            caustic_why,
            delta_through_glass,
            bytes,
            estimate,
            limit,
            samplers,
            shift,
            recentred,
            integrator,
        }
    }

    /// The facts as one JSON object.
    fn json(&self, world: &World) -> serde_json::Value {
        let sc = &world.scene;
        let s = &sc.settings;
        json!({
            "scene": sc.name,
            "integrator": self.integrator.as_ref().ok(),
            "refused": self.integrator.as_ref().err(),
            "film": { "width": sc.film.width, "height": sc.film.height, "spp": sc.spp, "sampler": s.sampler.name() },
            "shapes": sc.shapes.len(),
            "triangles": self.triangles,
            "spheres": self.spheres,
            "bsdfs": self.bsdfs,
            "lights": self.lights,
            "total_light_power_w": world.lights.total_power.to_array(),
            "specular_paths": self.specular,
            "maps": {
                "global": { "build": self.global, "photons": if self.global { s.global_photons } else { 0 }, "max_paths": s.max_paths(s.global_photons) },
                "caustic": { "build": self.caustic, "photons": if self.caustic { s.caustic_photons } else { 0 }, "max_paths": s.max_paths(s.caustic_photons), "why": self.caustic_why },
                "emission_cap": s.emission_cap,
            },
            "light_sampling": {
                "photons": LIGHT_PICK,
                "shadow_rays": SHADOW_RAYS,
                "lights": self.samplers.iter().map(|(name, kind, how)| json!({"name": name, "kind": kind, "sampler": how})).collect::<Vec<_>>(),
            },
            "features": {
                "direct_light": self.lit,
                "specular_paths": self.specular,
                "global_map": self.global,
                "caustic_map": self.caustic,
                "media": world.has_media,
                "volume_data": media_lines(world).join("; "),
                "gather": s.gather.name(),
                "boundary_correction": s.boundary_correction,
                "final_gather": s.final_gather,
                "sppm_passes": s.sppm_passes,
                "global_lookup_radius": world.global_radius(),
                "auto_radius": s.auto_radius,
            },
            "recentred_by": if self.recentred { Some(self.shift.to_array()) } else { None },
            "photon_memory_bytes": self.bytes,
            "render_memory_estimate_bytes": self.estimate.total(),
            "memory_limit_bytes": self.limit.bytes,
            "bytes_per_photon": std::mem::size_of::<photon_core::photon::Photon>(),
            "unmodelled": sc.unmodelled,
            "notes": if self.delta_through_glass { vec!["point/spot light with self.specular surfaces: a path-traced reference cannot show its caustics"] } else { vec![] },
        })
    }

    /// The facts as text, a line each.
    fn print(&self, world: &World) {
        let sc = &world.scene;
        let s = &sc.settings;
        let Facts {
            triangles,
            spheres,
            bsdfs,
            lights,
            global,
            specular,
            caustic,
            caustic_why,
            samplers,
            ..
        } = self;
        let (global, specular, caustic) = (*global, *specular, *caustic);
        println!("scene        {}", sc.name);
        println!(
            "film         {}x{}, {} spp, {} sampler",
            sc.film.width,
            sc.film.height,
            sc.spp,
            s.sampler.name()
        );
        println!(
            "geometry     {} shapes: {triangles} triangles, {spheres} spheres",
            sc.shapes.len()
        );
        println!(
            "bsdfs        {}",
            bsdfs
                .iter()
                .map(|(k, n)| format!("{n} {k}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        println!(
            "lights       {}",
            if lights.is_empty() {
                "none (the image will be black)".into()
            } else {
                lights
                    .iter()
                    .map(|(k, n)| format!("{n} {k}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        );
        if !lights.is_empty() {
            println!("  sampling   photons: {LIGHT_PICK}; shadow rays: {SHADOW_RAYS}");
            for (name, kind, how) in samplers {
                println!("  {kind:<9}  {name}: {how}");
            }
        }
        println!(
            "specular     {}",
            if specular {
                "yes: mirror/glass paths present"
            } else {
                "no"
            }
        );
        let built = |yes: bool, photons: usize, no: &str| match yes {
            true => format!("built, {photons} photons"),
            false => format!("not built{no}"),
        };
        let global_map = built(global, s.global_photons, " (nothing diffuse is lit)");
        println!("global map   {global_map}");
        let caustic_map = built(caustic, s.caustic_photons, "");
        println!("caustic map  {caustic_map} ({caustic_why})");
        println!(
            "emission cap {} paths per photon: a map stops (with a warning) after {} paths for the global map{}",
            s.emission_cap,
            s.max_paths(s.global_photons),
            if caustic {
                format!(", {} for the caustic map", s.max_paths(s.caustic_photons))
            } else {
                String::new()
            }
        );
        self.print_rendering(world);
    }

    /// The text's second half: how the scene will be rendered, and what it needs.
    fn print_rendering(&self, world: &World) {
        let sc = &world.scene;
        let s = &sc.settings;
        let (estimate, limit) = (&self.estimate, &self.limit);
        println!(
            "estimate     k {}, radius {:.4}{}, filter {}, corner fix {}, {} gather{}{}",
            s.lookup_size,
            world.global_radius(),
            if s.auto_radius { " (auto)" } else { "" },
            s.filter.name(),
            s.normal_cos()
                .map_or("off".to_string(), |c| format!("cos ≥ {c}")),
            s.gather.name(),
            if s.boundary_correction {
                ", boundary correction"
            } else {
                ""
            },
            match (s.final_gather, s.sppm_passes) {
                (_, p) if p > 0 =>
                    format!(", progressive: {p} SPPM passes (α {:.3})", s.sppm_alpha),
                (0, _) => String::new(),
                (n, _) => format!(", final gathering with {n} rays"),
            }
        );
        if world.has_media {
            for (i, line) in media_lines(world).iter().enumerate() {
                println!(
                    "{}{line}",
                    if i == 0 {
                        "media        "
                    } else {
                        "             "
                    }
                );
            }
        } else {
            println!("media        none: {NO_MEDIA}");
        }
        if self.recentred {
            println!(
                "origin       moved by ({:.6}, {:.6}, {:.6}): the camera is far from the file's origin, so coordinates are taken relative to it (f32 keeps its precision there)",
                self.shift.x, self.shift.y, self.shift.z
            );
        }
        println!(
            "memory       {:.1} MiB of photons ({} bytes each, kd-tree included); the render needs {estimate} at its peak, limit {limit}",
            self.bytes as f64 / (1 << 20) as f64,
            std::mem::size_of::<photon_core::photon::Photon>()
        );
        if self.delta_through_glass {
            println!(
                "note         point/spot light with specular surfaces: a path-traced reference cannot show its caustics"
            );
        }
        match &self.integrator {
            Ok(name) => println!("integrator   {name}"),
            Err(why) => println!("integrator   refused: {why}"),
        }
        print_unmodelled(&sc.unmodelled);
    }
}

/// The file's properties and elements read but not modelled, a line each, with what is used
/// instead (`photon render` prints them too).
pub fn print_unmodelled(lines: &[String]) {
    for (i, line) in lines.iter().enumerate() {
        let head = if i == 0 { "read, not modelled" } else { "" };
        println!("{head:<18} {line}");
    }
}
