//! The sweep's plot: relMSE against time on log-log axes (SVG).

use anyhow::{Context, Result, bail};
use plotters::prelude::*;
use std::path::Path;

/// A log axis's tick label with two significant digits (0.0099999 printed in full is noise).
fn tick(v: f64) -> String {
    if v <= 0.0 || !v.is_finite() {
        return String::new();
    }
    let digits = (1 - v.log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

/// relMSE against time, log-log: every photon-mapper series, SPPM's, the path tracers' curves
/// and another renderer's, written as SVG to `path` (atomically).
// Each curve is its own argument so the legend's order is fixed here.
#[allow(clippy::too_many_arguments)]
pub(super) fn plot(
    path: &Path,
    series: &[(String, Vec<(f64, f64)>)],
    sppm_pts: &[(f64, f64)],
    path_pts: &[(f64, f64)],
    other: Option<&[(f64, f64)]>,
    other_label: &str,
    target: f64,
) -> Result<()> {
    let points = series
        .iter()
        .flat_map(|(_, v)| v.iter())
        .chain(sppm_pts)
        .chain(path_pts)
        .chain(other.unwrap_or(&[]));
    let Some(((tmin, tmax), (emin, emax))) = extent(points) else {
        bail!("nothing to plot");
    };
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
        let curves = [
            (
                sppm_pts,
                RGBColor(30, 30, 30),
                "progressive photon mapping (SPPM, by pass)",
            ),
            (
                path_pts,
                RGBColor(220, 120, 30),
                "path tracing (photon reference)",
            ),
            (other.unwrap_or(&[]), RGBColor(200, 40, 60), other_label),
        ];
        for (pts, color, name) in curves {
            if !pts.is_empty() {
                curve(pts, color, name)?;
            }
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

/// The ranges of time and error over the points with both positive (a log axis can show
/// those only); `None` if there is none.
fn extent<'a>(points: impl Iterator<Item = &'a (f64, f64)>) -> Option<((f64, f64), (f64, f64))> {
    let all: Vec<(f64, f64)> = points
        .copied()
        .filter(|(t, e)| *t > 0.0 && *e > 0.0)
        .collect();
    if all.is_empty() {
        return None;
    }
    let t = all
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let e = all
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), p| (a.min(p.1), b.max(p.1)));
    Some((t, e))
}
