//! `photon sweep`: speed against error. Renders a scene over a grid of settings, measures each
//! run's time per phase and its error against a reference, writes a CSV (and a Markdown table),
//! and plots error against time on log-log axes beside a path tracer's curve.

use super::compare::metrics;
use super::progress::Bars;
use super::{
    load_scene, parse_filter, parse_gather, parse_normal_exclusion, parse_on_off, parse_radius,
};
use anyhow::{Context, Result, bail};
use clap::Args;
use photon_core::World;
use photon_core::image::Image;
use photon_core::math::{Rgb, luminance};
use photon_core::observe::NoObserver;
use photon_core::reference::path_trace;
use photon_core::render::mask::corner_mask;
use photon_core::render::sppm::render_sppm;
use photon_core::render::{RenderOptions, RenderStats, render};
use photon_core::scene::Component;
use plotters::prelude::*;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `photon sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Scene file; the built-in Cornell box with glass if absent.
    pub scene: Option<PathBuf>,
    /// The reference image (EXR) errors are measured against.
    #[arg(long)]
    pub reference: PathBuf,
    /// Override a scene `<default>` (e.g. `-D res=128` to match a smaller reference).
    #[arg(short = 'D', value_parser = super::parse_define, value_name = "NAME=VALUE")]
    pub define: Vec<(String, String)>,
    /// The results, one row per run (CSV).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Plot relMSE against time, log-log (SVG).
    #[arg(long, value_name = "PLOT.svg")]
    pub plot: Option<PathBuf>,
    /// The results as a Markdown table too (for the book).
    #[arg(long, value_name = "TABLE.md")]
    pub table: Option<PathBuf>,
    /// Global photon counts (the caustic map gets a quarter as many).
    #[arg(long, value_delimiter = ',', default_values_t = vec![25_000, 50_000, 100_000, 200_000, 400_000])]
    pub photons: Vec<usize>,
    /// k values.
    #[arg(long, value_delimiter = ',', default_values_t = vec![120])]
    pub k: Vec<usize>,
    /// Filters (none, cone, gaussian); default the scene's.
    #[arg(long, value_delimiter = ',')]
    pub filter: Vec<String>,
    /// Corner fix settings (on, off, or a cosine threshold); default the scene's.
    #[arg(long, value_delimiter = ',')]
    pub normal_exclusion: Vec<String>,
    /// Caustic photon counts (0: no caustic map, the global map's caustic photons are used);
    /// default a quarter of each global count.
    #[arg(long, value_delimiter = ',')]
    pub caustic_photons: Vec<usize>,
    /// Caustic photons aimed at the mirrors and glass (on) or emitted everywhere (off);
    /// default the scene's.
    #[arg(long, value_delimiter = ',')]
    pub aim_caustics: Vec<String>,
    /// Gather shapes (sphere, disc); default the scene's.
    #[arg(long, value_delimiter = ',')]
    pub gather: Vec<String>,
    /// Boundary correction settings (on, off); default the scene's.
    #[arg(long, value_delimiter = ',')]
    pub boundary_correction: Vec<String>,
    /// Final-gather ray counts (0 = off); default the scene's.
    #[arg(long, value_delimiter = ',')]
    pub final_gather: Vec<u32>,
    /// Global gather radii (auto or a number); default the scene's.
    #[arg(long, value_delimiter = ',')]
    pub radius: Vec<String>,
    /// Also measure every run's error only on the pixels within DIST of a concave edge (the
    /// corner problem's pixels); the mask is written beside the CSV as NAME.corners.png.
    #[arg(long, value_name = "DIST")]
    pub corner_mask: Option<f32>,
    /// Also measure every run's error only on the caustics: the pixels where the scene's own
    /// caustic estimate (4× its caustic photons, 4 spp) is brighter than LUM; written beside
    /// the CSV as NAME.caustics.png.
    #[arg(long, value_name = "LUM", conflicts_with = "corner_mask")]
    pub caustic_mask: Option<f32>,
    /// Samples per pixel.
    #[arg(long, value_delimiter = ',', default_values_t = vec![1, 4, 16])]
    pub spp: Vec<u32>,
    /// Also run stochastic progressive photon mapping for this many passes (each tracing
    /// `--photons` photons, the first value), recording the error after passes 1, 2, 4, ….
    #[arg(long, value_name = "PASSES")]
    pub sppm: Option<u32>,
    /// SPPM's α.
    #[arg(long, default_value_t = 2.0 / 3.0)]
    pub alpha: f32,
    /// Also path trace at these sample counts (our reference path tracer's curve).
    #[arg(long, value_delimiter = ',')]
    pub path_tracer_spp: Vec<u32>,
    /// Another renderer's curve to plot beside (CSV with `total_s` and `rel_mse` columns, e.g.
    /// from tools/mitsuba_sweep.py).
    #[arg(long, value_name = "CSV")]
    pub compare_csv: Option<PathBuf>,
    /// The compared curve's name in the plot's legend.
    #[arg(long, default_value = "path tracing (compared CSV)")]
    pub compare_label: String,
    /// The error the summary reports the time to reach.
    #[arg(long, default_value_t = 0.01)]
    pub target: f64,
    /// Print one JSON object (the summary) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// One run of the sweep.
#[derive(Clone, Debug)]
struct Run {
    integrator: &'static str,
    photons: usize,
    caustic_photons: usize,
    k: usize,
    filter: String,
    fix: String,
    /// The caustic setting when the sweep varies it ("" otherwise).
    caustic: String,
    gather: String,
    boundary: bool,
    final_gather: u32,
    radius: String,
    spp: u32,
    emit_s: f64,
    build_s: f64,
    render_s: f64,
    total_s: f64,
    rel_mse: f64,
    /// relMSE over the corner mask's pixels (NaN without a mask).
    corner_rel_mse: f64,
    mae: f64,
    mean_ratio: f64,
}

impl Run {
    /// The settings other than photons and spp: runs that share it form one curve.
    fn series(&self) -> String {
        format!(
            "{}k {}, {}, fix {}, {}{}, fg {}, r {}",
            self.caustic,
            self.k,
            self.filter,
            self.fix,
            self.gather,
            if self.boundary { ", boundary" } else { "" },
            self.final_gather,
            self.radius
        )
    }
}

/// One axis of the grid: the scene's own `default` when the flag was not given, else every
/// value parsed.
fn grid<T>(values: &[String], default: T, parse: impl Fn(&str) -> Result<T>) -> Result<Vec<T>> {
    if values.is_empty() {
        return Ok(vec![default]);
    }
    values.iter().map(|v| parse(v)).collect()
}

/// Writes a mask beside the CSV as NAME.SUFFIX.png and reports its size; refuses an empty one.
fn write_mask(
    a: &SweepArgs,
    base: &photon_core::scene::Scene,
    m: Vec<bool>,
    suffix: &str,
    what: &str,
) -> Result<Vec<bool>> {
    let n = m.iter().filter(|b| **b).count();
    if n == 0 {
        bail!("the {suffix} mask is empty: no pixel {what}");
    }
    let mut img = Image::new(base.film.width, base.film.height);
    for (p, b) in img.data.iter_mut().zip(&m) {
        *p = if *b { Rgb::ONE } else { Rgb::ZERO };
    }
    let out = a.output.with_extension(format!("{suffix}.png"));
    img.write(&out)?;
    if !a.json {
        eprintln!("{suffix} mask: {n} pixels {what} -> {}", out.display());
    }
    Ok(m)
}

/// A gather-radius choice of the sweep.
#[derive(Clone, Copy, Debug)]
enum RadiusChoice {
    /// The scene's own setting.
    Scene,
    /// `--radius auto`.
    Auto,
    /// A given radius.
    Fixed(f32),
}

/// The time at which the best error reached so far first drops to `target`: along the Pareto
/// frontier (runs sorted by time, each better than every faster one), interpolated in log-log
/// between the two runs around the target. `None` if no run reaches it.
pub fn time_to_reach(points: &[(f64, f64)], target: f64) -> Option<f64> {
    let mut p: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(t, e)| *t > 0.0 && *e > 0.0)
        .collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut frontier: Vec<(f64, f64)> = Vec::new();
    for q in p {
        if frontier.last().is_none_or(|l| q.1 < l.1) {
            frontier.push(q);
        }
    }
    let first = frontier.first()?;
    if first.1 <= target {
        return Some(first.0);
    }
    for w in frontier.windows(2) {
        let ((t0, e0), (t1, e1)) = (w[0], w[1]);
        if e1 <= target {
            let f = (target.ln() - e0.ln()) / (e1.ln() - e0.ln());
            return Some((t0.ln() + f * (t1.ln() - t0.ln())).exp());
        }
    }
    None
}

/// The least-squares slope of `ln y` against `ln x` (the exponent `a` of `y ∝ xᵃ`), over the
/// points with both positive; `None` with fewer than three distinct `x`.
pub fn loglog_slope(points: &[(f64, f64)]) -> Option<f64> {
    let p: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    let mut xs: Vec<f64> = p.iter().map(|q| q.0).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    if xs.len() < 3 {
        return None;
    }
    let n = p.len() as f64;
    let (mx, my) = (
        p.iter().map(|q| q.0).sum::<f64>() / n,
        p.iter().map(|q| q.1).sum::<f64>() / n,
    );
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    let sxx: f64 = p.iter().map(|q| (q.0 - mx) * (q.0 - mx)).sum();
    Some(sxy / sxx)
}

/// The convergence of the photon runs with the most samples per pixel (the least eye noise) and
/// the first run's other settings: the fitted exponent of relMSE against the global
/// photon count, and what it was fitted on.
fn photon_convergence(runs: &[Run]) -> Option<(f64, u32, usize)> {
    let first = runs.iter().find(|r| r.integrator == "photon")?;
    let photon: Vec<&Run> = runs
        .iter()
        .filter(|r| r.integrator == "photon" && r.series() == first.series())
        .collect();
    let spp = photon.iter().map(|r| r.spp).max()?;
    let pts: Vec<(f64, f64)> = photon
        .iter()
        .filter(|r| r.spp == spp)
        .map(|r| (r.photons as f64, r.rel_mse))
        .collect();
    loglog_slope(&pts).map(|s| (s, spp, pts.len()))
}

/// Reads (total_s, rel_mse) pairs from a CSV with those columns.
fn read_curve(path: &Path) -> Result<Vec<(f64, f64)>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .with_context(|| format!("{}:1:1: empty file", path.display()))?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |name: &str| {
        cols.iter().position(|c| *c == name).with_context(|| {
            format!(
                "{}:1:1: no '{name}' column (the header needs total_s and rel_mse)",
                path.display()
            )
        })
    };
    let (ti, ei) = (find("total_s")?, find("rel_mse")?);
    let mut out = Vec::new();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let get = |c: usize| -> Result<f64> {
            cells
                .get(c)
                .and_then(|v| v.parse::<f64>().ok())
                .with_context(|| {
                    format!(
                        "{}:{}: column {} is not a number",
                        path.display(),
                        i + 1,
                        cols[c]
                    )
                })
        };
        out.push((get(ti)?, get(ei)?));
    }
    Ok(out)
}

/// Runs `photon sweep`.
pub fn run(a: SweepArgs) -> Result<()> {
    let base = load_scene(a.scene.as_deref(), &a.define)?;
    let inputs = [a.scene.as_deref(), Some(a.reference.as_path())];
    for out in [Some(&a.output), a.plot.as_ref(), a.table.as_ref()]
        .into_iter()
        .flatten()
    {
        super::refuse_overwriting(out, &inputs)?;
    }
    let reference = Image::read(&a.reference)?;
    if (reference.width, reference.height) != (base.film.width, base.film.height) {
        bail!(
            "the reference {} is {}x{} but the scene renders {}x{}",
            a.reference.display(),
            reference.width,
            reference.height,
            base.film.width,
            base.film.height
        );
    }
    let filters = grid(&a.filter, base.settings.filter, parse_filter)?;
    let fixes = grid(
        &a.normal_exclusion,
        base.settings.normal_exclusion,
        parse_normal_exclusion,
    )?;
    let gathers = grid(&a.gather, base.settings.gather, parse_gather)?;
    // (caustic photons or None for a quarter of the global count, aimed, label).
    let caustics: Vec<(Option<usize>, bool, String)> = {
        let aims = grid(&a.aim_caustics, base.settings.aim_caustics, |v| {
            parse_on_off("--aim-caustics", v)
        })?;
        let counts: Vec<Option<usize>> = if a.caustic_photons.is_empty() {
            vec![None]
        } else {
            a.caustic_photons.iter().map(|c| Some(*c)).collect()
        };
        let mut v = Vec::new();
        for c in &counts {
            for &aim in &aims {
                let mut label = String::new();
                if let Some(c) = c {
                    label += &format!("caustic {c}, ");
                }
                if !a.aim_caustics.is_empty() {
                    label += if aim { "aimed, " } else { "not aimed, " };
                }
                v.push((*c, aim, label));
            }
        }
        v
    };
    let boundaries = grid(
        &a.boundary_correction,
        base.settings.boundary_correction,
        |v| parse_on_off("--boundary-correction", v),
    )?;
    let final_gathers: Vec<u32> = if a.final_gather.is_empty() {
        vec![base.settings.final_gather]
    } else {
        a.final_gather.clone()
    };
    if let Some(n) = final_gathers.iter().find(|n| **n > 4096) {
        bail!("--final-gather {n} is out of range: 0 (off) to 4096");
    }
    let radii = grid(&a.radius, RadiusChoice::Scene, |v| {
        Ok(match parse_radius(v)? {
            None => RadiusChoice::Auto,
            Some(r) => RadiusChoice::Fixed(r),
        })
    })?;
    let (mask, mask_name) = match (a.corner_mask, a.caustic_mask) {
        (Some(d), _) if !(d > 0.0 && d.is_finite()) => {
            bail!("--corner-mask {d} must be positive")
        }
        (_, Some(t)) if !(t > 0.0 && t.is_finite()) => {
            bail!("--caustic-mask {t} must be positive")
        }
        (Some(d), _) => {
            let world = World::new(base.clone());
            let m = corner_mask(&world, base.film.width, base.film.height, d);
            (
                Some(write_mask(
                    &a,
                    &base,
                    m,
                    "corners",
                    &format!("within {d} of a concave edge"),
                )?),
                "corner",
            )
        }
        (_, Some(t)) => {
            let mut scene = base.clone();
            scene.settings.caustic_photons = scene.settings.caustic_photons.max(25_000) * 4;
            let world = World::new(scene);
            let opts = RenderOptions {
                width: base.film.width,
                height: base.film.height,
                spp: 4,
                component: Component::Caustic,
            };
            let (img, _) = render(&world, &opts, &NoObserver, &Bars::new(true));
            let m = img.data.iter().map(|c| luminance(*c) > t).collect();
            (
                Some(write_mask(
                    &a,
                    &base,
                    m,
                    "caustics",
                    &format!("with caustic light above {t}"),
                )?),
                "caustic",
            )
        }
        _ => (None, ""),
    };
    for &p in &a.photons {
        if p > 20_000_000 {
            bail!("--photons {p}: at most 20000000 per run");
        }
    }
    let bars = Bars::new(true);
    let mut runs: Vec<Run> = Vec::new();
    let opts_for = |spp: u32| RenderOptions {
        width: base.film.width,
        height: base.film.height,
        spp,
        component: Component::All,
    };
    // Every combination, photons outermost (the order of the CSV's rows).
    let mut grid = Vec::new();
    for &photons in &a.photons {
        for caustic in &caustics {
            for &k in &a.k {
                for &filter in &filters {
                    for &fix in &fixes {
                        for &gather in &gathers {
                            for &boundary in &boundaries {
                                for &fg in &final_gathers {
                                    for &radius in &radii {
                                        for &spp in &a.spp {
                                            grid.push((
                                                photons,
                                                caustic.clone(),
                                                k,
                                                filter,
                                                fix,
                                                gather,
                                                boundary,
                                                fg,
                                                radius,
                                                spp,
                                            ));
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    let total = grid.len() + a.path_tracer_spp.len();
    let corner_err = |img: &Image| {
        mask.as_ref()
            .map_or(f64::NAN, |m| metrics(img, &reference, |i| m[i]).relmse)
    };
    for (
        photons,
        (caustic, aim, caustic_label),
        k,
        filter,
        fix,
        gather,
        boundary,
        fg,
        radius,
        spp,
    ) in grid
    {
        let mut scene = base.clone();
        let st = &mut scene.settings;
        st.global_photons = photons;
        st.caustic_photons = caustic.unwrap_or(photons / 4);
        st.aim_caustics = aim;
        st.lookup_size = k;
        st.filter = filter;
        st.normal_exclusion = fix;
        st.gather = gather;
        st.boundary_correction = boundary;
        st.final_gather = fg;
        match radius {
            RadiusChoice::Scene => {}
            RadiusChoice::Auto => st.auto_radius = true,
            RadiusChoice::Fixed(r) => {
                st.auto_radius = false;
                st.global_lookup_radius = r;
            }
        }
        super::check_limits(&scene, base.film.width, base.film.height, spp)?;
        let t0 = Instant::now();
        let world = World::new(scene);
        if let Some(why) = photon_core::render::unsupported(&world) {
            bail!("{why}");
        }
        let radius_used = world.global_radius();
        let (img, st) = render(&world, &opts_for(spp), &NoObserver, &bars);
        let total_s = t0.elapsed().as_secs_f64();
        let m = metrics(&img, &reference, |_| true);
        runs.push(Run {
            integrator: "photon",
            photons,
            caustic_photons: caustic.unwrap_or(photons / 4),
            caustic: caustic_label,
            k,
            filter: filter.name().into(),
            fix: fix.map_or("off".into(), |c| c.to_string()),
            gather: gather.name().into(),
            boundary,
            final_gather: fg,
            radius: match radius {
                RadiusChoice::Auto => format!("auto {radius_used:.4}"),
                _ => format!("{radius_used}"),
            },
            spp,
            emit_s: st.emit_s,
            build_s: st.build_s,
            render_s: st.render_s,
            total_s,
            rel_mse: m.relmse,
            corner_rel_mse: corner_err(&img),
            mae: m.mae,
            mean_ratio: m.mean_ratio(),
        });
        if !a.json {
            let r = runs.last().unwrap();
            eprintln!(
                "[{}/{total}] photons {photons}, {}, {spp} spp: {total_s:.2} s, relMSE {:.5}{}",
                runs.len(),
                r.series(),
                m.relmse,
                if mask.is_some() {
                    format!(", {mask_name}s {:.5}", r.corner_rel_mse)
                } else {
                    String::new()
                }
            );
        }
    }
    if let Some(passes) = a.sppm {
        if passes == 0 || passes > 100_000 {
            bail!("--sppm {passes}: allowed 1 to 100000 passes");
        }
        if !(a.alpha > 0.0 && a.alpha < 1.0) {
            bail!("--alpha {} must be in (0, 1)", a.alpha);
        }
        let photons = a.photons[0];
        let mut scene = base.clone();
        scene.settings.global_photons = photons;
        scene.settings.sppm_passes = passes;
        scene.settings.sppm_alpha = a.alpha;
        super::check_limits(&scene, base.film.width, base.film.height, 1)?;
        let world = World::new(scene);
        if let Some(why) = photon_core::render::unsupported(&world) {
            bail!("{why}");
        }
        let radius = world.global_radius();
        let mut st = RenderStats::default();
        let t0 = Instant::now();
        // Time spent measuring is not the renderer's: it is taken out of the clock.
        let mut measuring = 0.0f64;
        let mut rows = Vec::new();
        let (_, sp) = render_sppm(
            &world,
            &opts_for(1),
            &NoObserver,
            &bars,
            &mut st,
            |pass, img| {
                if pass.is_power_of_two() || pass == passes {
                    let tm = Instant::now();
                    let m = metrics(img, &reference, |_| true);
                    rows.push((
                        pass,
                        t0.elapsed().as_secs_f64() - measuring,
                        m.relmse,
                        corner_err(img),
                        m.mae,
                        m.mean_ratio(),
                    ));
                    measuring += tm.elapsed().as_secs_f64();
                }
                true
            },
        );
        for (pass, total_s, rel, corner, mae, ratio) in rows {
            runs.push(Run {
                integrator: "sppm",
                photons: photons * pass as usize,
                caustic_photons: 0,
                caustic: String::new(),
                k: 0,
                filter: "-".into(),
                fix: base
                    .settings
                    .normal_exclusion
                    .map_or("off".into(), |c| c.to_string()),
                gather: "-".into(),
                boundary: false,
                final_gather: 0,
                radius: format!("{radius}"),
                spp: pass,
                emit_s: 0.0,
                build_s: 0.0,
                render_s: total_s,
                total_s,
                rel_mse: rel,
                corner_rel_mse: corner,
                mae,
                mean_ratio: ratio,
            });
            if !a.json {
                eprintln!("SPPM pass {pass}: {total_s:.2} s, relMSE {rel:.5}");
            }
        }
        if !a.json {
            eprintln!(
                "SPPM: {:.1} MiB per-pixel state and at most {:.1} MiB of photons alive, whatever the pass count",
                sp.pixel_state_bytes as f64 / (1 << 20) as f64,
                sp.max_pass_map_bytes as f64 / (1 << 20) as f64
            );
        }
    }
    for &spp in &a.path_tracer_spp {
        let t0 = Instant::now();
        let world = World::new(base.clone());
        let mut st = RenderStats::default();
        let img = path_trace(&world, &opts_for(spp), 1, &bars, &mut st);
        let total_s = t0.elapsed().as_secs_f64();
        let m = metrics(&img, &reference, |_| true);
        runs.push(Run {
            integrator: "path",
            photons: 0,
            caustic_photons: 0,
            caustic: String::new(),
            k: 0,
            filter: "-".into(),
            fix: "-".into(),
            gather: "-".into(),
            boundary: false,
            final_gather: 0,
            radius: "-".into(),
            spp,
            emit_s: 0.0,
            build_s: 0.0,
            render_s: st.render_s,
            total_s,
            rel_mse: m.relmse,
            corner_rel_mse: corner_err(&img),
            mae: m.mae,
            mean_ratio: m.mean_ratio(),
        });
        if !a.json {
            eprintln!(
                "[{}/{total}] path tracer {spp} spp: {total_s:.2} s, relMSE {:.5}",
                runs.len(),
                m.relmse
            );
        }
    }
    // The CSV.
    let masked_col = if mask_name.is_empty() {
        "corner".to_string()
    } else {
        mask_name.to_string()
    };
    let mut csv = format!(
        "integrator,photons,caustic_photons,k,filter,normal_exclusion,gather,boundary_correction,final_gather,radius,spp,emit_s,build_s,render_s,total_s,rel_mse,{masked_col}_rel_mse,mae,mean_ratio\n",
    );
    let opt = |v: f64| {
        if v.is_nan() {
            String::new()
        } else {
            format!("{v:.6}")
        }
    };
    for r in &runs {
        csv += &format!(
            "{},{},{},{},{},{},{},{},{},{},{},{:.4},{:.4},{:.4},{:.4},{:.6},{},{:.6},{:.5}\n",
            r.integrator,
            r.photons,
            r.caustic_photons,
            r.k,
            r.filter,
            r.fix,
            r.gather,
            r.boundary,
            r.final_gather,
            r.radius,
            r.spp,
            r.emit_s,
            r.build_s,
            r.render_s,
            r.total_s,
            r.rel_mse,
            opt(r.corner_rel_mse),
            r.mae,
            r.mean_ratio
        );
    }
    write_atomic(&a.output, &csv)?;
    if let Some(t) = &a.table {
        let corners = mask.is_some();
        let mut md = String::from(
            "| integrator | photons | caustic | k | filter | corner fix | gather | boundary | final gather | radius | spp | photon pass s | kd-tree s | render s | total s | relMSE |",
        );
        if corners {
            md += &format!(
                " {mask_name} relMSE |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
            );
        } else {
            md += "\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        }
        for r in &runs {
            md += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.5} |",
                r.integrator,
                r.photons,
                r.caustic_photons,
                r.k,
                r.filter,
                r.fix,
                r.gather,
                if r.boundary { "on" } else { "off" },
                r.final_gather,
                r.radius,
                r.spp,
                r.emit_s,
                r.build_s,
                r.render_s,
                r.total_s,
                r.rel_mse
            );
            md += &if corners {
                format!(" {:.5} |\n", r.corner_rel_mse)
            } else {
                "\n".to_string()
            };
        }
        write_atomic(t, &md)?;
    }
    let photon_pts: Vec<(f64, f64)> = runs
        .iter()
        .filter(|r| r.integrator == "photon")
        .map(|r| (r.total_s, r.rel_mse))
        .collect();
    // One series per combination of the settings other than photons and spp.
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for r in runs.iter().filter(|r| r.integrator == "photon") {
        let key = r.series();
        match series.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push((r.total_s, r.rel_mse)),
            None => series.push((key, vec![(r.total_s, r.rel_mse)])),
        }
    }
    let path_pts: Vec<(f64, f64)> = runs
        .iter()
        .filter(|r| r.integrator == "path")
        .map(|r| (r.total_s, r.rel_mse))
        .collect();
    let sppm_runs: Vec<&Run> = runs.iter().filter(|r| r.integrator == "sppm").collect();
    let sppm_pts: Vec<(f64, f64)> = sppm_runs.iter().map(|r| (r.total_s, r.rel_mse)).collect();
    // SPPM's convergence: relMSE against photons traced in all (theory: MSE ∝ N^−2/3 at α 2/3).
    let sppm_slope = loglog_slope(
        &sppm_runs
            .iter()
            .map(|r| (r.photons as f64, r.rel_mse))
            .collect::<Vec<_>>(),
    );
    let other = match &a.compare_csv {
        Some(p) => Some(read_curve(p)?),
        None => None,
    };
    if let Some(p) = &a.plot {
        plot(
            p,
            &series,
            &sppm_pts,
            &path_pts,
            other.as_deref(),
            &a.compare_label,
            a.target,
        )?;
    }
    let reach = |pts: &[(f64, f64)]| time_to_reach(pts, a.target);
    let (tp, tpt, to) = (
        reach(&photon_pts),
        reach(&path_pts),
        other.as_deref().and_then(reach),
    );
    let convergence = photon_convergence(&runs);
    if a.json {
        println!(
            "{}",
            json!({
                "runs": runs.len(),
                "photon_slope": convergence.map(|c| c.0),
                "sppm_slope": sppm_slope,
                "sppm_s": reach(&sppm_pts),
                "photon_slope_spp": convergence.map(|c| c.1),
                "target_relmse": a.target,
                "photon_mapper_s": tp,
                "path_tracer_s": tpt,
                "compare_s": to,
                "csv": a.output.display().to_string(),
            })
        );
    } else {
        let f = |t: Option<f64>| t.map_or("not reached".to_string(), |t| format!("{t:.2} s"));
        println!(
            "time to relMSE {}: photon mapper {}, our path tracer {}{}",
            a.target,
            f(tp),
            f(tpt),
            a.compare_csv
                .as_ref()
                .map_or(String::new(), |_| format!(", compared renderer {}", f(to)))
        );
        if let Some(sl) = sppm_slope {
            println!(
                "SPPM convergence: relMSE ∝ photons^{sl:.2} (least squares over {} measurements, log-log; theory for the photon part: −2/3){}",
                sppm_pts.len(),
                reach(&sppm_pts).map_or(String::new(), |t| format!(
                    ", relMSE {} after {t:.2} s",
                    a.target
                ))
            );
        }
        if let Some((slope, spp, n)) = convergence {
            println!(
                "convergence: relMSE ∝ photons^{slope:.2} at {spp} spp (least squares over {n} runs, log-log)"
            );
        }
    }
    Ok(())
}

fn write_atomic(path: &Path, text: &str) -> Result<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))
}

/// relMSE against time, log-log: every photon-mapper run, the path tracers' curves.
/// A log axis's tick label with two significant digits (0.0099999 printed in full is noise).
fn tick(v: f64) -> String {
    if v <= 0.0 || !v.is_finite() {
        return String::new();
    }
    let digits = (1 - v.log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

// Each curve is its own argument so the legend's order is fixed here.
#[allow(clippy::too_many_arguments)]
fn plot(
    path: &Path,
    series: &[(String, Vec<(f64, f64)>)],
    sppm_pts: &[(f64, f64)],
    path_pts: &[(f64, f64)],
    other: Option<&[(f64, f64)]>,
    other_label: &str,
    target: f64,
) -> Result<()> {
    let all: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|(_, v)| v.iter())
        .chain(sppm_pts)
        .chain(path_pts)
        .chain(other.unwrap_or(&[]))
        .copied()
        .filter(|(t, e)| *t > 0.0 && *e > 0.0)
        .collect();
    if all.is_empty() {
        bail!("nothing to plot");
    }
    let (tmin, tmax) = all
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (emin, emax) = all
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let tmp = path.with_extension("svg.tmp");
    {
        let root = SVGBackend::new(&tmp, (760, 520)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption("relMSE against time (log-log)", ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(
                (tmin * 0.8..tmax * 1.25).log_scale(),
                // From a power of ten, so even a narrow range has a labelled tick, and up to
                // past the target line.
                (10f64.powf((emin.min(target) * 0.8).log10().floor())..emax.max(target) * 1.25)
                    .log_scale(),
            )?;
        // Solid light greys rather than transparent black: some SVG viewers drop opacity.
        chart
            .configure_mesh()
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(RGBColor(238, 238, 238))
            .x_desc("seconds per image")
            .y_desc("relMSE")
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .draw()?;
        chart
            .draw_series(LineSeries::new(
                [(tmin * 0.8, target), (tmax * 1.25, target)],
                RGBColor(120, 120, 120).stroke_width(1),
            ))?
            .label(format!("relMSE {target}"))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(120, 120, 120)));
        // One colour per series; with a single series it is simply "photon mapping".
        const PALETTE: [RGBColor; 6] = [
            RGBColor(40, 100, 220),
            RGBColor(30, 150, 90),
            RGBColor(140, 60, 190),
            RGBColor(20, 160, 180),
            RGBColor(120, 120, 40),
            RGBColor(90, 90, 90),
        ];
        for (i, (name, pts)) in series.iter().enumerate() {
            let c = PALETTE[i % PALETTE.len()];
            let label = if series.len() == 1 {
                "photon mapping (each run)".to_string()
            } else {
                format!("photon mapping: {name}")
            };
            chart
                .draw_series(pts.iter().map(|p| Circle::new(*p, 3, c.filled())))?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, c.filled()));
        }
        let mut curve = |pts: &[(f64, f64)], color: RGBColor, name: &str| -> Result<()> {
            let mut v = pts.to_vec();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            chart
                .draw_series(LineSeries::new(v.clone(), color.stroke_width(2)))?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            chart.draw_series(v.into_iter().map(|p| Circle::new(p, 3, color.filled())))?;
            Ok(())
        };
        if !sppm_pts.is_empty() {
            curve(
                sppm_pts,
                RGBColor(30, 30, 30),
                "progressive photon mapping (SPPM, by pass)",
            )?;
        }
        if !path_pts.is_empty() {
            curve(
                path_pts,
                RGBColor(220, 120, 30),
                "path tracing (photon reference)",
            )?;
        }
        if let Some(o) = other {
            curve(o, RGBColor(200, 40, 60), other_label)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{loglog_slope, time_to_reach};

    #[test]
    fn loglog_slope_recovers_a_power_law() {
        let pts: Vec<(f64, f64)> = [1e4, 3e4, 1e5, 3e5]
            .iter()
            .map(|&x: &f64| (x, 2.0 * x.powf(-0.7)))
            .collect();
        assert!((loglog_slope(&pts).unwrap() + 0.7).abs() < 1e-9);
        assert_eq!(loglog_slope(&pts[..2]), None);
    }

    #[test]
    fn time_to_reach_follows_the_frontier() {
        // Errors 0.1 at 1 s, 0.02 at 2 s (and a slower, worse run), 0.005 at 8 s.
        let pts = [(1.0, 0.1), (2.0, 0.02), (3.0, 0.05), (8.0, 0.005)];
        let t = time_to_reach(&pts, 0.01).unwrap();
        // Between (2, 0.02) and (8, 0.005) in log-log: halfway in log error → √(2·8) = 4.
        assert!((t - 4.0).abs() < 1e-9, "{t}");
        assert_eq!(time_to_reach(&pts, 0.2), Some(1.0));
        assert_eq!(time_to_reach(&pts, 0.001), None);
    }
}
