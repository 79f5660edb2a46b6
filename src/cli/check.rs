//! `photon check`: the render-test mode. Renders each scene, compares it with its reference
//! under the scene's own tolerance, prints a table and fails if any scene does.
//!
//! A scene's tolerance lives beside it in `NAME.check` (key = value lines):
//!
//! ```text
//! relmse = 0.012        # largest relMSE against the reference
//! mean_ratio = 0.02     # largest |mean luminance ratio − 1|
//! spp = 16              # optional: samples per pixel (default: the scene's)
//! res = 128             # optional: the scene's `res` default (image size) for the check
//! reference = NAME.exr  # optional: the reference's file name in --references
//! ```
//!
//! `photon check --calibrate N` renders each scene with N seeds, measures the relMSE's mean and
//! spread and writes `relmse = mean + 4 σ` (and the mean ratio likewise): tolerances from
//! measured variance, not guesses.

use super::compare::{Metrics, metrics};
use super::load_scene;
use super::progress::Bars;
use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use photon_core::World;
use photon_core::image::{Image, error_heat_map};
use photon_core::integrator::{Integrator, Rendered, for_scene};
use photon_core::observe::NoObserver;
use photon_core::render::RenderOptions;
use photon_core::scene::Component;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `photon check`.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Scene files or folders of them (every `*.xml` directly inside).
    #[arg(required = true)]
    pub scenes: Vec<PathBuf>,
    /// The folder holding the references (`NAME.exr` unless the `.check` file says otherwise).
    #[arg(long)]
    pub references: PathBuf,
    /// Where renders and error heat-maps of failing scenes are written.
    #[arg(long, default_value = "photon-check")]
    pub out: PathBuf,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Also write the results as JUnit XML (for CI dashboards).
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Measure the tolerances instead: render each scene with N seeds and write its `.check`.
    #[arg(long, value_name = "N")]
    pub calibrate: Option<u32>,
    /// How every scene's photon paths are chosen, in place of its own setting: uniform, or
    /// adaptive (the scenes' tolerances were measured with their own).
    #[arg(long = "photon-tracing", value_name = "uniform|adaptive", value_parser = ["uniform", "adaptive"])]
    pub photon_tracing: Option<String>,
}

/// A scene's check settings.
#[derive(Clone, Debug, PartialEq)]
struct Tolerance {
    relmse: f64,
    mean_ratio: f64,
    spp: Option<u32>,
    res: Option<u32>,
    reference: Option<String>,
}

/// Reads `NAME.check`; errors name `file:line:col`.
fn read_tolerance(path: &Path) -> Result<Tolerance> {
    let text = std::fs::read_to_string(path).with_context(|| {
        format!(
            "{}: cannot read the scene's tolerance file (write one, or run `photon check --calibrate 4`)",
            path.display()
        )
    })?;
    let mut t = Tolerance {
        relmse: f64::NAN,
        mean_ratio: f64::NAN,
        spp: None,
        res: None,
        reference: None,
    };
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("");
        if line.trim().is_empty() {
            continue;
        }
        let at = |col: usize| format!("{}:{}:{}", path.display(), i + 1, col + 1);
        let Some((k, v)) = line.split_once('=') else {
            bail!("{}: expected `key = value`", at(0));
        };
        let (k, v) = (k.trim(), v.trim());
        // The value's column: after '=' and its spaces.
        let vcol = line.find('=').map_or(0, |e| {
            let after = &line[e + 1..];
            e + 1 + after.len() - after.trim_start().len()
        });
        let num = |v: &str| -> Result<f64> {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .with_context(|| format!("{}: '{v}' is not a non-negative number", at(vcol)))
        };
        match k {
            "relmse" => t.relmse = num(v)?,
            "mean_ratio" => t.mean_ratio = num(v)?,
            "spp" => {
                t.spp = Some(
                    v.parse::<u32>()
                        .ok()
                        .filter(|n| (1..=65536).contains(n))
                        .with_context(|| format!("{}: spp '{v}' must be 1 to 65536", at(vcol)))?,
                )
            }
            "res" => {
                t.res = Some(
                    v.parse::<u32>()
                        .ok()
                        .filter(|n| (1..=16384).contains(n))
                        .with_context(|| format!("{}: res '{v}' must be 1 to 16384", at(vcol)))?,
                )
            }
            "reference" => t.reference = Some(v.to_string()),
            _ => bail!(
                "{}: unknown key '{k}'; allowed: relmse, mean_ratio, spp, res, reference",
                at(line.len() - line.trim_start().len())
            ),
        }
    }
    if t.relmse.is_nan() || t.mean_ratio.is_nan() {
        bail!(
            "{}:1:1: needs both `relmse = …` and `mean_ratio = …`",
            path.display()
        );
    }
    Ok(t)
}

/// The scene files named by `paths` (folders expand to their `*.xml`, sorted).
fn scene_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut v: Vec<PathBuf> = std::fs::read_dir(p)
                .with_context(|| format!("cannot list {}", p.display()))?
                .flatten()
                .map(|e| e.path())
                .filter(|f| f.extension().is_some_and(|x| x == "xml"))
                .collect();
            v.sort();
            out.extend(v);
        } else if p.is_file() {
            out.push(p.clone());
        } else {
            bail!("{}: no such scene file or folder", p.display());
        }
    }
    if out.is_empty() {
        bail!("no scene files found in {:?}", paths);
    }
    Ok(out)
}

fn render_scene(
    file: &Path,
    (spp, res, seed): (Option<u32>, Option<u32>, Option<u64>),
    tracing: Option<&str>,
    bars: &Bars,
) -> Result<(Image, f64, &'static str)> {
    let defines: Vec<(String, String)> = res
        .map(|r| ("res".to_string(), r.to_string()))
        .into_iter()
        .collect();
    let mut scene = load_scene(Some(file), &defines)?;
    if let Some(s) = spp {
        scene.spp = s;
    }
    if let Some(s) = seed {
        scene.settings.seed = s;
    }
    if let Some(t) = tracing {
        photon_core::scene::schema::apply_flag(&mut scene.settings, "photon-tracing", t)
            .map_err(|e| anyhow!("--photon-tracing {e}"))?;
    }
    let opts = RenderOptions {
        width: scene.film.width,
        height: scene.film.height,
        spp: scene.spp,
        component: Component::All,
    };
    let t0 = Instant::now();
    let world = World::new(scene);
    let integrator = for_scene(&world, &opts).map_err(|e| anyhow!("{}: {e}", file.display()))?;
    let Rendered {
        image: img, stats, ..
    } = integrator.render(&world, &opts, &NoObserver, bars);
    if stats.nan_count > 0 {
        bail!("{}: {} NaN/Inf samples", file.display(), stats.nan_count);
    }
    Ok((img, t0.elapsed().as_secs_f64(), integrator.name()))
}

struct Row {
    scene: String,
    /// The integrator that rendered it.
    integrator: &'static str,
    seconds: f64,
    metrics: Option<Metrics>,
    tolerance: Option<Tolerance>,
    failure: Option<String>,
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Renders one scene and compares it with its reference under its tolerance: its row of the
/// table (a failure says why, and writes the render and its error map to `a.out`).
fn check_scene(file: &Path, a: &CheckArgs, bars: &Bars) -> Row {
    let stem = file
        .file_stem()
        .unwrap_or_default()
        .to_string_lossy()
        .into_owned();
    let mut row = Row {
        scene: stem.clone(),
        integrator: "",
        seconds: 0.0,
        metrics: None,
        tolerance: None,
        failure: None,
    };
    let result = (|| -> Result<()> {
        let tol = read_tolerance(&file.with_extension("check"))?;
        let ref_name = tol.reference.clone().unwrap_or(format!("{stem}.exr"));
        let reference = Image::read(&a.references.join(&ref_name))?;
        row.tolerance = Some(tol.clone());
        let (img, secs, integrator) = render_scene(
            file,
            (tol.spp, tol.res, None),
            a.photon_tracing.as_deref(),
            bars,
        )?;
        row.seconds = secs;
        row.integrator = integrator;
        if (img.width, img.height) != (reference.width, reference.height) {
            bail!(
                "render is {}x{}, the reference {ref_name} {}x{}",
                img.width,
                img.height,
                reference.width,
                reference.height
            );
        }
        let m = metrics(&img, &reference, |_| true);
        let ratio = m.mean_ratio();
        let mut why = Vec::new();
        if m.relmse > tol.relmse {
            why.push(format!("relMSE {:.5} > {:.5}", m.relmse, tol.relmse));
        }
        if (ratio - 1.0).abs() > tol.mean_ratio {
            why.push(format!(
                "mean ratio {ratio:.4} off by more than {}",
                tol.mean_ratio
            ));
        }
        if !why.is_empty() {
            let render_out = a.out.join(format!("{stem}.exr"));
            let heat_out = a.out.join(format!("{stem}.error.png"));
            img.write(&render_out)?;
            error_heat_map(&img, &reference).write(&heat_out)?;
            why.push(format!(
                "render {}, error map {}",
                render_out.display(),
                heat_out.display()
            ));
            row.failure = Some(why.join("; "));
        }
        row.metrics = Some(m);
        Ok(())
    })();
    if let Err(e) = result {
        row.failure = Some(format!("{e:#}"));
    }
    row
}

/// The results as JUnit XML (for CI dashboards), written atomically.
fn write_junit(path: &Path, rows: &[Row], failed: usize) -> Result<()> {
    let mut x = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuite name=\"photon check\" tests=\"{}\" failures=\"{failed}\">\n",
        rows.len()
    );
    for r in rows {
        x += &format!(
            "  <testcase classname=\"photon.check\" name=\"{}\" time=\"{:.3}\"",
            xml_escape(&r.scene),
            r.seconds
        );
        match &r.failure {
            Some(f) => {
                x += &format!(
                    ">\n    <failure message=\"{}\"/>\n  </testcase>\n",
                    xml_escape(f)
                )
            }
            None => x += "/>\n",
        }
    }
    x += "</testsuite>\n";
    let tmp = path.with_extension("xml.tmp");
    std::fs::write(&tmp, x).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// Runs `photon check`.
pub fn run(a: CheckArgs) -> Result<()> {
    let files = scene_files(&a.scenes)?;
    let bars = Bars::new(a.json);
    if let Some(n) = a.calibrate {
        return calibrate(
            &files,
            &a.references,
            (n.clamp(2, 64), a.photon_tracing.as_deref()),
            &bars,
        );
    }
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create the output folder {}", a.out.display()))?;
    let rows: Vec<Row> = files.iter().map(|f| check_scene(f, &a, &bars)).collect();
    let failed = rows.iter().filter(|r| r.failure.is_some()).count();
    if let Some(path) = &a.junit {
        write_junit(path, &rows, failed)?;
    }
    if a.json {
        let v: Vec<_> = rows
            .iter()
            .map(|r| {
                json!({
                    "scene": r.scene,
                    "integrator": r.integrator,
                    "seconds": r.seconds,
                    "relmse": r.metrics.as_ref().map(|m| m.relmse),
                    "mean_ratio": r.metrics.as_ref().map(|m| m.mean_ratio()),
                    "tolerance_relmse": r.tolerance.as_ref().map(|t| t.relmse),
                    "tolerance_mean_ratio": r.tolerance.as_ref().map(|t| t.mean_ratio),
                    "pass": r.failure.is_none(),
                    "failure": r.failure,
                })
            })
            .collect();
        println!("{}", json!({ "scenes": v, "failed": failed }));
    } else {
        println!(
            "{:<16} {:>8} {:>9} {:>9} {:>8}  result",
            "scene", "time s", "relMSE", "tol", "ratio"
        );
        for r in &rows {
            let (rel, ratio) = r
                .metrics
                .as_ref()
                .map_or((f64::NAN, f64::NAN), |m| (m.relmse, m.mean_ratio()));
            let tol = r.tolerance.as_ref().map_or(f64::NAN, |t| t.relmse);
            println!(
                "{:<16} {:>8.2} {:>9.5} {:>9.5} {:>8.4}  {}",
                r.scene,
                r.seconds,
                rel,
                tol,
                ratio,
                match &r.failure {
                    None => "pass".to_string(),
                    Some(f) => format!("FAIL: {f}"),
                }
            );
        }
    }
    if failed > 0 {
        // Exit status 3 (see `super::EXIT_STATUS`), not a runtime error's 1.
        return Err(super::CheckFailed(format!("{failed} of {} scenes failed", rows.len())).into());
    }
    Ok(())
}

/// Renders every scene with `n` seeds and writes its `.check` with measured tolerances.
fn calibrate(
    files: &[PathBuf],
    references: &Path,
    (n, tracing): (u32, Option<&str>),
    bars: &Bars,
) -> Result<()> {
    for file in files {
        let stem = file
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        let check = file.with_extension("check");
        let old = read_tolerance(&check).ok();
        let ref_name = old
            .as_ref()
            .and_then(|t| t.reference.clone())
            .unwrap_or(format!("{stem}.exr"));
        let reference = Image::read(&references.join(&ref_name))?;
        let spp = old.as_ref().and_then(|t| t.spp);
        let res = old.as_ref().and_then(|t| t.res);
        let (mut rel, mut dev) = (Vec::new(), Vec::new());
        for seed in 0..n as u64 {
            let (img, _, _) = render_scene(file, (spp, res, Some(1000 + seed)), tracing, bars)?;
            let m = metrics(&img, &reference, |_| true);
            rel.push(m.relmse);
            dev.push((m.mean_ratio() - 1.0).abs());
        }
        let stats = |v: &[f64]| {
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64;
            (mean, var.sqrt())
        };
        let (rm, rs) = stats(&rel);
        let (dm, ds) = stats(&dev);
        // Mean + 4 σ over seeds, with floors so a lucky calibration is not brittle.
        let tol_rel = (rm + 4.0 * rs).max(rm * 1.25);
        let tol_dev = (dm + 4.0 * ds).max(0.01);
        let mut text = format!(
            "# photon check tolerance for {stem}: measured with `photon check --calibrate {n}`\n\
             # relMSE over {n} seeds: mean {rm:.5}, std {rs:.5}; |mean ratio − 1|: mean {dm:.5}, std {ds:.5}\n\
             relmse = {tol_rel:.5}\nmean_ratio = {tol_dev:.4}\n"
        );
        if let Some(s) = spp {
            text += &format!("spp = {s}\n");
        }
        if let Some(r) = res {
            text += &format!("res = {r}\n");
        }
        if let Some(r) = old.and_then(|t| t.reference) {
            text += &format!("reference = {r}\n");
        }
        let tmp = check.with_extension("check.tmp");
        std::fs::write(&tmp, text)?;
        std::fs::rename(&tmp, &check)?;
        println!(
            "{stem}: relMSE {rm:.5} ± {rs:.5} over {n} seeds -> tolerance {tol_rel:.5} ({})",
            check.display()
        );
    }
    Ok(())
}
