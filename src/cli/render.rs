//! `photon render`.

use super::progress::Bars;
use super::settings::SettingFlags;
use super::{
    check_image_ext, check_limits, ensure_parent, load_scene, parse_define, parse_size,
    refuse_overwriting, spp_parser, thread_pool, threads_parser,
};
use anyhow::Result;
use clap::Args;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use photon_core::World;
use photon_core::integrator::{Integrator, Rendered, for_scene};
use photon_core::observe::NoObserver;
use photon_core::photon::MapKind;
use photon_core::render::{RenderOptions, RenderStats};
use photon_core::scene::{Component, Scene};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `photon render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Scene file (Mitsuba 3 XML subset); the built-in Cornell box with glass if absent.
    pub scene: Option<PathBuf>,
    /// Output image: .png (tone-mapped sRGB) or .exr (linear float).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Image size, overriding the film's.
    #[arg(long, value_parser = parse_size, value_name = "WxH")]
    pub size: Option<(u32, u32)>,
    /// Samples per pixel, overriding the sampler's.
    #[arg(long, value_parser = spp_parser())]
    pub spp: Option<u32>,
    /// Render one component: all, direct (lights seen and direct light), caustic, indirect or
    /// specular (through mirrors and glass).
    #[arg(long, default_value = "all", value_parser = component_parser())]
    pub component: Component,
    /// Worker threads (default: all cores). The image does not depend on it.
    #[arg(long, value_parser = threads_parser())]
    pub threads: Option<usize>,
    /// Print one JSON object with timings and counts instead of text.
    #[arg(long)]
    pub json: bool,
    /// Override a scene `<default>`: -D name=value.
    #[arg(short = 'D', value_parser = parse_define, value_name = "NAME=VALUE")]
    pub define: Vec<(String, String)>,
    /// Also find what the camera sees with uniform emission, so `--json` reports each map's
    /// `visible_share` (adaptive tracing and SPPM always do): one more eye pass, one sample a
    /// pixel, over empty maps.
    #[arg(long)]
    pub measure_visible: bool,
    /// The photon settings, overriding the scene's (one flag per setting of the schema).
    #[command(flatten)]
    pub settings: SettingFlags,
}

/// Applies the command-line overrides to the scene's settings.
pub fn apply_overrides(scene: &mut Scene, a: &RenderArgs) -> Result<()> {
    a.settings.apply(&mut scene.settings)?;
    if let Some((w, h)) = a.size {
        scene.film.width = w;
        scene.film.height = h;
    }
    if let Some(spp) = a.spp {
        scene.spp = spp;
    }
    Ok(())
}

/// `--component`'s values: the core's component names, listed in `--help` and completions.
fn component_parser() -> impl TypedValueParser<Value = Component> {
    PossibleValuesParser::new(Component::EVERY.map(|c| c.name()))
        .map(|name| Component::parse(&name).expect("a name of Component::EVERY"))
}

/// Runs `photon render`.
pub fn run(a: RenderArgs) -> Result<()> {
    let t0 = Instant::now();
    let component = a.component;
    let mut scene = load_scene(a.scene.as_deref(), &a.define)?;
    apply_overrides(&mut scene, &a)?;
    check_image_ext(&a.output)?;
    ensure_parent(&a.output)?;
    refuse_overwriting(&a.output, &[a.scene.as_deref()])?;
    let (w, h, spp) = (scene.film.width, scene.film.height, scene.spp);
    check_limits(&scene, w, h, spp)?;
    let (pool, threads) = thread_pool(a.threads)?;
    let mut settings = scene.settings.clone();
    let name = scene.name.clone();
    let opts = RenderOptions {
        width: w,
        height: h,
        spp,
        component,
    };
    let bars = Bars::new(a.json);
    let world = pool.install(|| World::new(scene));
    let integrator = for_scene(&world, &opts)?;
    if !a.json {
        for line in &world.scene.unmodelled {
            eprintln!("note: read, not modelled: {line}");
        }
    }
    // Report the radius the render used (the derived one with `--radius auto`).
    settings.global_lookup_radius = world.global_radius();
    let Rendered { image, stats, sppm } = pool.install(|| {
        if a.measure_visible && world.scene.settings.sppm_passes == 0 {
            measured_render(&world, &opts, &bars)
        } else {
            integrator.render(&world, &opts, &NoObserver, &bars)
        }
    });
    image.write(&a.output)?;
    let total_s = t0.elapsed().as_secs_f64();
    if a.json {
        let mut v = report(&name, &a, &opts, &settings, &stats, threads, total_s);
        if world.has_media {
            // The volume maps are filled by the same paths as the surface map of their pass.
            let volume = |k: MapKind, stored: usize| json!({ "built": stats.built.contains(&k), "stored": stored });
            v["photons"]["volume"] = volume(MapKind::Volume, stats.volume_stored);
            v["photons"]["volume_caustic"] =
                volume(MapKind::VolumeCaustic, stats.volume_caustic_stored);
        }
        add_tracing(&mut v, &stats);
        v["visible_s"] = json!(stats.visible_s);
        v["unmodelled"] = json!(world.scene.unmodelled);
        v["warnings"] = json!(
            stats
                .capped
                .iter()
                .map(|k| cap_warning(*k, &settings, &stats))
                .collect::<Vec<_>>()
        );
        if let Some(sp) = &sppm {
            v["sppm"] = json!({
                "passes": sp.passes,
                "alpha": short(settings.sppm_alpha),
                "photons_emitted": sp.photons_emitted,
                "pixel_state_bytes": sp.pixel_state_bytes,
                "max_pass_map_bytes": sp.max_pass_map_bytes,
                "mean_radius": sp.mean_radius.last().copied().map(short),
                "tracing": settings.photon_tracing.name(),
                "visible_share": sp.visible_share,
                "chain": sp.chain.iter().map(chain_json).collect::<Vec<_>>(),
            });
        }
        println!("{v}");
    } else {
        if let Some(sp) = &sppm {
            eprintln!(
                "{name}: {w}x{h}, SPPM {} passes (α {}): {} photon paths, radius {:.4} -> {:.4} (mean); photons {:.2}s, kd-trees {:.2}s, eye passes and gathers {:.2}s, total {total_s:.2}s; {:.1} MiB per-pixel state, {:.1} MiB largest pass map -> {}",
                sp.passes,
                settings.sppm_alpha,
                sp.photons_emitted,
                settings.global_lookup_radius,
                sp.mean_radius.last().copied().unwrap_or(0.0),
                stats.emit_s,
                stats.build_s,
                stats.render_s,
                sp.pixel_state_bytes as f64 / (1 << 20) as f64,
                sp.max_pass_map_bytes as f64 / (1 << 20) as f64,
                a.output.display()
            );
            return Ok(());
        }
        eprintln!(
            "{name}: {w}x{h}, {spp} spp, component {}: photons {:.2}s (global {} stored, caustic {}), kd-tree {:.2}s, render {:.2}s, total {:.2}s{} -> {}",
            component.name(),
            stats.emit_s,
            stats.global_stored,
            if stats.built.contains(&MapKind::Caustic) {
                stats.caustic_stored.to_string()
            } else if settings.caustic_photons == 0 {
                "none asked for".into()
            } else {
                "not needed".into()
            },
            stats.build_s,
            stats.render_s,
            total_s,
            if stats.nan_count > 0 {
                format!(", {} NaN/Inf samples dropped", stats.nan_count)
            } else {
                String::new()
            },
            a.output.display()
        );
        print_tracing(&stats);
        for kind in &stats.capped {
            eprintln!("warning: {}", cap_warning(*kind, &settings, &stats));
        }
    }
    Ok(())
}

/// One line per adaptively traced map: how many uniform paths were visible and how the
/// chain's mutations and fresh tails went.
fn print_tracing(stats: &RenderStats) {
    for t in &stats.tracing {
        if let Some(c) = &t.chain {
            eprintln!(
                "{} map: adaptive photon tracing, {:.1} % of {} uniform paths visible, {} mutations ({:.0} % accepted, size {:.3} at the end), {} fresh tails ({:.0} % accepted)",
                t.kind.name(),
                100.0 * c.visible_fraction(),
                c.uniform,
                c.mutations,
                100.0 * c.acceptance(),
                c.rounds.last().map_or(1.0, |r| r.1),
                c.tails,
                100.0 * c.tail_acceptance()
            );
        }
    }
}

/// Both passes of the photon mapper, the photon pass also finding what the camera sees.
fn measured_render(world: &World, opts: &RenderOptions, bars: &Bars) -> Rendered {
    use photon_core::integrator::photon_mapper::{eye_pass, photon_pass_measured};
    let mut stats = RenderStats::default();
    let maps = photon_pass_measured(world, &NoObserver, bars, &mut stats, true);
    let image = eye_pass(world, &maps, opts, &NoObserver, bars, &mut stats);
    Rendered {
        image,
        stats,
        sppm: None,
    }
}

/// Each map's `tracing` (uniform or adaptive), its `visible_share` (the share of its photons
/// where the camera's estimates read them, when measured) and adaptive tracing's `chain`.
fn add_tracing(v: &mut serde_json::Value, stats: &RenderStats) {
    for t in &stats.tracing {
        let key = match t.kind {
            MapKind::Global => "global",
            MapKind::Caustic => "caustic",
            MapKind::Volume => "volume",
            MapKind::VolumeCaustic => "volume_caustic",
        };
        let m = &mut v["photons"][key];
        m["tracing"] = json!(if t.chain.is_some() {
            "adaptive"
        } else {
            "uniform"
        });
        m["visible_share"] = json!(t.visible_share);
        if let Some(c) = &t.chain {
            m["chain"] = chain_json(c);
        }
    }
}

/// Adaptive tracing's tallies of one map (one SPPM pass).
fn chain_json(c: &photon_core::photon::chain::ChainStats) -> serde_json::Value {
    json!({
        "uniform_paths": c.uniform,
        "visible_fraction": c.visible_fraction(),
        "steps": c.steps,
        "mutations": c.mutations,
        "acceptance": c.acceptance(),
        "mutation_size": c.rounds.last().map(|r| r.1),
        "tails": c.tails,
        "tail_acceptance": c.tail_acceptance(),
    })
}

/// Why map `kind` holds fewer photons than asked: it reached the emission cap, with the counts.
pub fn cap_warning(
    kind: MapKind,
    s: &photon_core::scene::PhotonSettings,
    st: &RenderStats,
) -> String {
    let (target, stored, emitted) = match kind {
        MapKind::Caustic => (s.caustic_photons, st.caustic_stored, st.caustic_emitted),
        _ => (s.global_photons, st.global_stored, st.global_emitted),
    };
    format!(
        "the {} map stopped at its emission cap: {emitted} paths emitted ({} per photon asked for) stored {stored} of its {target} photons; the lights barely reach the surfaces that store them (raise --emission-cap to trace on, or ask for fewer photons)",
        kind.name(),
        s.emission_cap
    )
}

/// An `f32` as the shortest decimal that reads back to it (0.9, not 0.8999999761581421).
fn short(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(x as f64)
}

fn report(
    name: &str,
    a: &RenderArgs,
    opts: &RenderOptions,
    s: &photon_core::scene::PhotonSettings,
    st: &RenderStats,
    threads: usize,
    total_s: f64,
) -> serde_json::Value {
    let map = |k: MapKind, stored: usize, emitted: u64| {
        let capped = st.capped.contains(&k);
        if st.built.contains(&k) {
            json!({ "built": true, "stored": stored, "emitted": emitted, "capped": capped })
        } else {
            json!({ "built": false, "stored": 0, "emitted": 0, "capped": false })
        }
    };
    json!({
        "scene": name,
        "output": a.output.display().to_string(),
        "width": opts.width,
        "height": opts.height,
        "spp": opts.spp,
        "component": opts.component.name(),
        "threads": threads,
        "emit_s": st.emit_s,
        "build_s": st.build_s,
        "render_s": st.render_s,
        "total_s": total_s,
        "photons": {
            "global": map(MapKind::Global, st.global_stored, st.global_emitted),
            "caustic": map(MapKind::Caustic, st.caustic_stored, st.caustic_emitted),
        },
        "bytes_per_photon": std::mem::size_of::<photon_core::photon::Photon>(),
        "nan_count": st.nan_count,
        "photons_rejected_nonfinite": st.photons_rejected,
        "settings": settings_json(s),
    })
}

/// Every photon setting of the schema as it was rendered, by its scene-file name.
fn settings_json(s: &photon_core::scene::PhotonSettings) -> serde_json::Value {
    use photon_core::scene::schema::{self, Value};
    let mut m = serde_json::Map::new();
    for setting in schema::SETTINGS {
        let v = match setting.get(s) {
            Value::Int(i) => json!(i),
            Value::Float(x) => json!(short(x as f32)),
            Value::Bool(b) => json!(b),
            Value::Choice(c) => json!(c),
            Value::Auto => json!(schema::AUTO),
        };
        m.insert(setting.name.to_string(), v);
    }
    serde_json::Value::Object(m)
}
