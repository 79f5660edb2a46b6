//! `photon sweep`: speed against error. Renders a scene over a grid of settings, measures each
//! run's time per phase and its error against a reference, writes a CSV (and a Markdown table),
//! and plots error against time on log-log axes beside a path tracer's curve.
//!
//! | step | file |
//! |---|---|
//! | the swept settings' flags, made from the settings schema | `axes.rs` |
//! | the grid of settings, one run spec per combination | `grid.rs` |
//! | rendering and measuring each run (photon mapper, SPPM, path tracer), the masks | `runs.rs` |
//! | the CSV, the table and the summary | `report.rs` |
//! | the log-log plot | `plot.rs` |
//! | time to a target error, convergence slopes | `fit.rs` |

mod axes;
mod fit;
mod grid;
mod plot;
mod report;
mod runs;

use super::load_scene;
use super::progress::Bars;
use anyhow::{Context, Result, bail};
use clap::Args;
use photon_core::image::Image;
use std::path::PathBuf;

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
    /// The settings swept, every combination of their values (the scene's own value where a
    /// flag is not given).
    #[command(flatten)]
    pub axes: axes::Axes,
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
    #[arg(long, value_delimiter = ',', default_values_t = vec![1, 4, 16], value_parser = super::spp_parser())]
    pub spp: Vec<u32>,
    /// Also run stochastic progressive photon mapping for this many passes (each tracing
    /// `--photons` photons, the first value), recording the error after passes 1, 2, 4, ….
    #[arg(long, value_name = "PASSES")]
    pub sppm: Option<u32>,
    /// Record the SPPM series' error after every pass, not only after passes 1, 2, 4, ….
    #[arg(long, requires = "sppm")]
    pub every_pass: bool,
    /// SPPM's α.
    #[arg(long, default_value_t = 2.0 / 3.0)]
    pub alpha: f32,
    /// Also path trace at these sample counts (our reference path tracer's curve).
    #[arg(long, value_delimiter = ',', value_parser = super::spp_parser())]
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

/// Refuses any axis value the settings schema does not allow (with the range), before any work.
fn check_axes(a: &SweepArgs) -> Result<()> {
    use photon_core::scene::schema::{Value, setting};
    a.axes.check()?;
    let (lo, hi) = photon_core::scene::schema::SPP;
    for &spp in a.spp.iter().chain(&a.path_tracer_spp) {
        if !(lo..=hi).contains(&spp) {
            bail!("--spp {spp} is not allowed (allowed: {lo} to {hi})");
        }
    }
    if let Some(p) = a.sppm {
        setting("sppm_passes")
            .with_context(|| "no setting sppm_passes")?
            .check(Value::Int(p as i64))
            .map_err(|e| anyhow::anyhow!("--sppm {e}"))?;
    }
    setting("sppm_alpha")
        .with_context(|| "no setting sppm_alpha")?
        .check(Value::Float(a.alpha as f64))
        .map_err(|e| anyhow::anyhow!("--alpha {e}"))?;
    Ok(())
}

/// Runs `photon sweep`.
pub fn run(a: SweepArgs) -> Result<()> {
    check_axes(&a)?;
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
    let grid = grid::Grid::new(&a, &base)?;
    let mask = runs::Mask::make(&a, &base)?;
    let bars = Bars::new(true);
    let sweep = runs::Sweep {
        base: &base,
        reference: &reference,
        mask: &mask,
        bars: &bars,
    };
    let total = grid.len() + a.path_tracer_spp.len();
    let mut runs = Vec::new();
    for spec in grid.specs() {
        let r = sweep.photon(&spec)?;
        if !a.json {
            eprintln!(
                "[{}/{total}] photons {}, {}, {} spp: {:.2} s, relMSE {:.5}{}",
                runs.len() + 1,
                spec.photons,
                r.series(),
                spec.spp,
                r.total_s,
                r.rel_mse,
                if mask.pixels.is_some() {
                    format!(", {}s {:.5}", mask.name, r.corner_rel_mse)
                } else {
                    String::new()
                }
            );
        }
        runs.push(r);
    }
    if let Some(passes) = a.sppm {
        runs.extend(sweep.sppm(
            grid.first_photons(),
            passes,
            (a.alpha, grid.first_radius(), grid.first_tracing()),
            (a.every_pass, a.json),
        )?);
    }
    for &spp in &a.path_tracer_spp {
        let r = sweep.path(spp)?;
        if !a.json {
            eprintln!(
                "[{}/{total}] path tracer {spp} spp: {:.2} s, relMSE {:.5}",
                runs.len() + 1,
                r.total_s,
                r.rel_mse
            );
        }
        runs.push(r);
    }
    report::report(&a, &runs, &mask)
}
