//! `photon reference`: the scene path traced, to measure the photon mapper against.

use super::progress::Bars;
use super::{
    check_image_ext, check_limits, ensure_parent, load_scene, parse_define, parse_size,
    refuse_overwriting, spp_parser, thread_pool, threads_parser,
};
use anyhow::Result;
use clap::Args;
use photon_core::World;
use photon_core::integrator::{Integrator, PathTracer, Rendered};
use photon_core::observe::NoObserver;
use photon_core::render::RenderOptions;
use photon_core::scene::Component;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `photon reference`.
#[derive(Args, Debug)]
pub struct ReferenceArgs {
    /// Scene file; the built-in Cornell box with glass if absent.
    pub scene: Option<PathBuf>,
    /// Output image: .exr (linear float, for comparisons) or .png.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Samples per pixel (default: the scene's sampler's).
    #[arg(long, value_parser = spp_parser())]
    pub spp: Option<u32>,
    /// Image size, overriding the film's.
    #[arg(long, value_parser = parse_size, value_name = "WxH")]
    pub size: Option<(u32, u32)>,
    /// Seed of the camera-path random streams.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Worker threads (default: all cores). The image does not depend on it.
    #[arg(long, value_parser = threads_parser())]
    pub threads: Option<usize>,
    /// Print one JSON object with the timing instead of text.
    #[arg(long)]
    pub json: bool,
    /// Override a scene `<default>`: -D name=value.
    #[arg(short = 'D', value_parser = parse_define, value_name = "NAME=VALUE")]
    pub define: Vec<(String, String)>,
}

/// Runs `photon reference`.
pub fn run(a: ReferenceArgs) -> Result<()> {
    let t0 = Instant::now();
    let mut scene = load_scene(a.scene.as_deref(), &a.define)?;
    if let Some((w, h)) = a.size {
        scene.film.width = w;
        scene.film.height = h;
    }
    if let Some(spp) = a.spp {
        scene.spp = spp;
    }
    check_image_ext(&a.output)?;
    ensure_parent(&a.output)?;
    refuse_overwriting(&a.output, &[a.scene.as_deref()])?;
    let (w, h, spp) = (scene.film.width, scene.film.height, scene.spp);
    // The path tracer stores no photons: only the image counts.
    let mut no_photons = scene.clone();
    (
        no_photons.settings.global_photons,
        no_photons.settings.caustic_photons,
    ) = (0, 0);
    check_limits(&no_photons, w, h, spp)?;
    let (pool, threads) = thread_pool(a.threads)?;
    let name = scene.name.clone();
    // Lights at infinity are reached by escaping rays too; point, spot and projector lights are not.
    let delta_lights = scene
        .lights
        .iter()
        .filter(|l| !matches!(l, photon_core::scene::Light::Environment { .. }))
        .count();
    let opts = RenderOptions {
        width: w,
        height: h,
        spp,
        component: Component::All,
    };
    let bars = Bars::new(a.json);
    let world = pool.install(|| World::new(scene));
    let integrator = PathTracer { seed: a.seed };
    integrator.check(&world, &opts)?;
    let Rendered { image, stats, .. } =
        pool.install(|| integrator.render(&world, &opts, &NoObserver, &bars));
    image.write(&a.output)?;
    let total_s = t0.elapsed().as_secs_f64();
    if a.json {
        println!(
            "{}",
            json!({
                "scene": name,
                "output": a.output.display().to_string(),
                "integrator": "path",
                "width": w,
                "height": h,
                "spp": spp,
                "seed": a.seed,
                "threads": threads,
                "render_s": stats.render_s,
                "total_s": total_s,
                "nan_count": stats.nan_count,
            })
        );
    } else {
        eprintln!(
            "{name}: path traced {w}x{h}, {spp} spp in {:.2}s (total {total_s:.2}s){} -> {}",
            stats.render_s,
            if stats.nan_count > 0 {
                format!(", {} NaN/Inf samples dropped", stats.nan_count)
            } else {
                String::new()
            },
            a.output.display()
        );
        if delta_lights > 0 {
            eprintln!(
                "note: {delta_lights} point, spot or projector light(s): seen only through shadow rays, so their caustics are missing from a path-traced reference"
            );
        }
    }
    Ok(())
}
