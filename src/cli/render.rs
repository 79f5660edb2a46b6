//! `photon render`.

use super::progress::Bars;
use super::{
    check_image_ext, check_limits, ensure_parent, load_scene, parse_define, parse_filter,
    parse_gather, parse_normal_exclusion, parse_on_off, parse_radius, parse_size,
    refuse_overwriting, thread_pool,
};
use anyhow::{Context, Result, bail};
use clap::Args;
use photon_core::World;
use photon_core::observe::NoObserver;
use photon_core::photon::MapKind;
use photon_core::render::sppm::render_sppm;
use photon_core::render::{RenderOptions, RenderStats, render};
use photon_core::sampler::SamplerKind;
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
    #[arg(long)]
    pub spp: Option<u32>,
    /// Photons to store in the global map.
    #[arg(long)]
    pub photons: Option<usize>,
    /// Photons to store in the caustic map.
    #[arg(long)]
    pub caustic_photons: Option<usize>,
    /// k: photons per radiance estimate.
    #[arg(long)]
    pub k: Option<usize>,
    /// Largest gather radius of the global map (scene units), or `auto`: twice the radius
    /// that holds k photons on average over the scene's diffuse area.
    #[arg(long, value_name = "auto|R")]
    pub radius: Option<String>,
    /// Density filter: none, cone or gaussian.
    #[arg(long)]
    pub filter: Option<String>,
    /// The corner fix: on, off, or a cosine threshold (on = 0.9).
    #[arg(long, value_name = "on|off|COS")]
    pub normal_exclusion: Option<String>,
    /// The gather region: sphere, or disc (flattened along the normal to 1/5 of its radius).
    #[arg(long, value_name = "sphere|disc")]
    pub gather: Option<String>,
    /// Boundary correction: divide by the part of the gather disc the photons found cover.
    #[arg(long, value_name = "on|off")]
    pub boundary_correction: Option<String>,
    /// Final gathering: hemisphere rays per first diffuse hit (0 = off).
    #[arg(long, value_name = "N")]
    pub final_gather: Option<u32>,
    /// Stochastic progressive photon mapping: this many passes, each tracing `--photons`
    /// photons (0 = ordinary photon mapping).
    #[arg(long, value_name = "PASSES")]
    pub sppm: Option<u32>,
    /// SPPM's α in (0, 1): the share of each pass's photons a pixel keeps (radius reduction).
    #[arg(long, value_name = "A")]
    pub alpha: Option<f32>,
    /// Render one component: all, direct, caustic, indirect or specular.
    #[arg(long, default_value = "all")]
    pub component: String,
    /// Seed of every random stream.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Where the random numbers come from, overriding the sensor's `<sampler>`: independent,
    /// halton or sobol (photon paths and pixel samples alike).
    #[arg(long, value_name = "independent|halton|sobol")]
    pub sampler: Option<String>,
    /// Worker threads (default: all cores). The image does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print one JSON object with timings and counts instead of text.
    #[arg(long)]
    pub json: bool,
    /// Override a scene `<default>`: -D name=value.
    #[arg(short = 'D', value_parser = parse_define, value_name = "NAME=VALUE")]
    pub define: Vec<(String, String)>,
}

/// Applies the command-line overrides to the scene's settings.
pub fn apply_overrides(scene: &mut Scene, a: &RenderArgs) -> Result<()> {
    let s = &mut scene.settings;
    if let Some(n) = a.photons {
        s.global_photons = n;
    }
    if let Some(n) = a.caustic_photons {
        s.caustic_photons = n;
    }
    if let Some(k) = a.k {
        if k == 0 || k > 10_000 {
            bail!("--k {k} is out of range: 1 to 10000");
        }
        s.lookup_size = k;
    }
    if let Some(r) = &a.radius {
        match parse_radius(r)? {
            None => s.auto_radius = true,
            Some(v) => {
                s.global_lookup_radius = v;
                s.auto_radius = false;
            }
        }
    }
    if let Some(g) = &a.gather {
        s.gather = parse_gather(g)?;
    }
    if let Some(b) = &a.boundary_correction {
        s.boundary_correction = parse_on_off("--boundary-correction", b)?;
    }
    if let Some(n) = a.final_gather {
        if n > 4096 {
            bail!("--final-gather {n} is out of range: 0 (off) to 4096");
        }
        s.final_gather = n;
    }
    if let Some(f) = &a.filter {
        s.filter = parse_filter(f)?;
    }
    if let Some(ne) = &a.normal_exclusion {
        s.normal_exclusion = parse_normal_exclusion(ne)?;
    }
    if let Some(n) = a.sppm {
        if n > 100_000 {
            bail!("--sppm {n} is out of range: 0 (off) to 100000 passes");
        }
        s.sppm_passes = n;
    }
    if let Some(al) = a.alpha {
        if !(al > 0.0 && al < 1.0) {
            bail!("--alpha {al} must be in (0, 1)");
        }
        s.sppm_alpha = al;
    }
    if let Some(name) = &a.sampler {
        s.sampler = SamplerKind::parse(name).with_context(|| {
            format!(
                "--sampler {name}: unknown sampler; accepted: {}",
                SamplerKind::NAMES
            )
        })?;
    }
    if let Some(seed) = a.seed {
        s.seed = seed;
    }
    if let Some((w, h)) = a.size {
        scene.film.width = w;
        scene.film.height = h;
    }
    if let Some(spp) = a.spp {
        scene.spp = spp;
    }
    Ok(())
}

/// Runs `photon render`.
pub fn run(a: RenderArgs) -> Result<()> {
    let t0 = Instant::now();
    let component = Component::parse(&a.component).with_context(|| {
        format!(
            "--component '{}' is unknown; allowed: {}",
            a.component,
            Component::NAMES
        )
    })?;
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
    if settings.sppm_passes > 0 && component != Component::All {
        bail!("--sppm renders the whole image only: leave --component at all");
    }
    let world = pool.install(|| World::new(scene));
    if let Some(why) = photon_core::render::unsupported(&world) {
        bail!("{why}");
    }
    let (image, stats, sppm) = pool.install(|| {
        // Report the radius the render used (the derived one with `--radius auto`).
        settings.global_lookup_radius = world.global_radius();
        if settings.sppm_passes > 0 {
            let mut st = RenderStats::default();
            let (img, sp) = render_sppm(&world, &opts, &NoObserver, &bars, &mut st, |_, _| true);
            (img, st, Some(sp))
        } else {
            let (img, st) = render(&world, &opts, &NoObserver, &bars);
            (img, st, None)
        }
    });
    image.write(&a.output)?;
    let total_s = t0.elapsed().as_secs_f64();
    if a.json {
        let mut v = report(&name, &a, &opts, &settings, &stats, threads, total_s);
        if let Some(sp) = &sppm {
            v["sppm"] = json!({
                "passes": sp.passes,
                "alpha": short(settings.sppm_alpha),
                "photons_emitted": sp.photons_emitted,
                "pixel_state_bytes": sp.pixel_state_bytes,
                "max_pass_map_bytes": sp.max_pass_map_bytes,
                "mean_radius": sp.mean_radius.last().copied().map(short),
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
        for kind in &stats.capped {
            eprintln!(
                "warning: the {} map reached the emission cap before storing its target; few photon paths reach its surfaces",
                kind.name()
            );
        }
    }
    Ok(())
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
        if st.built.contains(&k) {
            json!({ "built": true, "stored": stored, "emitted": emitted })
        } else {
            json!({ "built": false, "stored": 0, "emitted": 0 })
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
        "settings": {
            "global_photons": s.global_photons,
            "caustic_photons": s.caustic_photons,
            "lookup_size": s.lookup_size,
            "global_lookup_radius": short(s.global_lookup_radius),
            "caustic_lookup_radius": short(s.caustic_lookup_radius),
            "filter": s.filter.name(),
            "normal_exclusion": s.normal_exclusion.map(short),
            "auto_radius": s.auto_radius,
            "gather": s.gather.name(),
            "boundary_correction": s.boundary_correction,
            "final_gather": s.final_gather,
            "max_depth": s.max_depth,
            "rr_depth": s.rr_depth,
            "seed": s.seed,
            "sampler": s.sampler.name(),
        },
    })
}
