//! The sweep's outputs: the CSV, the Markdown table, the plot and the summary.

use super::SweepArgs;
use super::fit::{loglog_slope, photon_convergence, read_curve, time_to_reach};
use super::plot::plot;
use super::runs::{Mask, Run};
use anyhow::{Context, Result};
use serde_json::json;
use std::path::Path;

/// Writes the CSV and the table `a` asks for, then plots and summarises.
pub(super) fn report(a: &SweepArgs, runs: &[Run], mask: &Mask) -> Result<()> {
    write_atomic(&a.output, &csv(runs, mask))?;
    if let Some(t) = &a.table {
        write_atomic(t, &table(runs, mask))?;
    }
    summary(a, runs)
}

/// The CSV: one row per run (written by [`photon_scene::table::write_csv`], the writer the
/// sweep and chart readers read back).
fn csv(runs: &[Run], mask: &Mask) -> String {
    let masked_col = if mask.name.is_empty() {
        "corner_rel_mse".to_string()
    } else {
        format!("{}_rel_mse", mask.name)
    };
    let header = [
        "integrator",
        "photons",
        "caustic_photons",
        "k",
        "filter",
        "normal_exclusion",
        "gather",
        "boundary_correction",
        "final_gather",
        "radius",
        "photon_tracing",
        "spp",
        "emit_s",
        "build_s",
        "render_s",
        "total_s",
        "rel_mse",
        &masked_col,
        "mae",
        "mean_ratio",
    ];
    let opt = |v: f64| {
        if v.is_nan() {
            String::new()
        } else {
            format!("{v:.6}")
        }
    };
    let rows = runs.iter().map(|r| {
        let mut row = settings_cells(r, false);
        row.extend(r.times().map(|t| format!("{t:.4}")));
        row.extend([
            format!("{:.6}", r.rel_mse),
            opt(r.corner_rel_mse),
            format!("{:.6}", r.mae),
            format!("{:.5}", r.mean_ratio),
        ]);
        row
    });
    photon_scene::table::write_csv(&header, rows)
}

/// The runs as a Markdown table (for the book).
fn table(runs: &[Run], mask: &Mask) -> String {
    let corners = mask.pixels.is_some();
    let mut md = String::from(
        "| integrator | photons | caustic | k | filter | corner fix | gather | boundary | final gather | radius | tracing | spp | photon pass s | kd-tree s | render s | total s | relMSE |",
    );
    if corners {
        md += &format!(
            " {} relMSE |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
            mask.name
        );
    } else {
        md += "\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    }
    for r in runs {
        let times = r.times().map(|t| format!("{t:.2}")).join(" | ");
        let cells = settings_cells(r, true).join(" | ");
        md += &format!("| {cells} | {times} | {:.5} |", r.rel_mse);
        md += &if corners {
            format!(" {:.5} |\n", r.corner_rel_mse)
        } else {
            "\n".to_string()
        };
    }
    md
}

/// The plot and the summary: the time each renderer takes to reach the target error, and the
/// convergence slopes (one JSON object with `--json`).
fn summary(a: &SweepArgs, runs: &[Run]) -> Result<()> {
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
    let convergence = photon_convergence(runs);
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

/// A run's settings, one cell each in the CSV's and the table's order; boundary correction as
/// `on`/`off` with `on_off` (the table), else `true`/`false` (the CSV).
fn settings_cells(r: &Run, on_off: bool) -> Vec<String> {
    let boundary = match (on_off, r.boundary) {
        (true, true) => "on".to_string(),
        (true, false) => "off".to_string(),
        (false, b) => b.to_string(),
    };
    vec![
        r.integrator.to_string(),
        r.photons.to_string(),
        r.caustic_photons.to_string(),
        r.k.to_string(),
        r.filter.clone(),
        r.fix.clone(),
        r.gather.clone(),
        boundary,
        r.final_gather.to_string(),
        r.radius.clone(),
        r.tracing.to_string(),
        r.spp.to_string(),
    ]
}
