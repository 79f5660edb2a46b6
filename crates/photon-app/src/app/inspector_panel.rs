//! The pixel inspector's panel (right): the render's own value and components for the
//! clicked pixel, its first camera path, the media on it and the estimates at its shaded point.

use super::*;
use photon_core::render::inspect::EstimateReport;

impl PhotonApp {
    /// The pixel inspector: the eye path and, at its diffuse hit, each estimate broken down.
    pub(super) fn inspector_panel(&mut self, ui: &mut egui::Ui) {
        let Some(ins) = &self.inspection else { return };
        let mut copy = false;
        let mut out = Lines::new(ui);
        let ui = &mut out;
        let heading = format!("pixel {}, {}", ins.pixel.0, ins.pixel.1);
        ui.text.push_str(&heading);
        ui.text.push('\n');
        ui.ui.horizontal(|ui| {
            ui.heading(heading);
            copy = ui
                .button("copy")
                .on_hover_text("copy this breakdown as text (Ctrl+C)")
                .clicked();
        });
        let c = |v: glam::Vec3| format!("{:.4} {:.4} {:.4}", v.x, v.y, v.z);
        ui.label(format!("value as rendered: {}", c(ins.value)));
        if let Some(sp) = &ins.sppm {
            // A progressive render: what its own pixel state holds after the last pass.
            ui.label(format!(
                "SPPM after {} passes: N {:.1} photons, radius {:.4}",
                sp.passes, sp.photons, sp.radius
            ));
            ui.label(format!(
                "  seen by the eye paths (direct, mirrors, glass) {}",
                c(sp.eye)
            ));
            ui.label(format!(
                "  brought by photons τ / (passes π R²)       {}",
                c(sp.photon)
            ));
            let (close, text) = (ui.ui.button("close").clicked(), out.text);
            self.finish_inspector(close, copy, text);
            return;
        }
        for (k, v) in ins.components.iter().skip(1) {
            ui.label(format!("  {:<9} {}", k.name(), c(*v)));
        }
        ui.label(format!(
            "eye path (sample 1 of {}, the render's own):",
            ins.sample_values.len()
        ));
        for (i, h) in ins.hits.iter().enumerate() {
            ui.label(format!(
                "{}. {} ({}) at ({:.3}, {:.3}, {:.3}): {}",
                i + 1,
                h.shape,
                h.material,
                h.point.x,
                h.point.y,
                h.point.z,
                h.event
            ));
            if h.textured {
                // The texel the shading used: the texture's (filtered) value at the hit's uv.
                ui.label(format!(
                    "   texture at uv ({:.3}, {:.3}): {}",
                    h.uv.x,
                    h.uv.y,
                    c(h.albedo)
                ));
            }
        }
        for (i, seg) in ins.media.iter().enumerate() {
            ui.ui.separator();
            medium_breakdown(
                &mut *ui,
                i,
                seg,
                ins.hits.get(seg.before_hit).map(|h| &h.shape[..]),
            );
        }
        let mut pick: Option<MapKind> = None;
        if ins.hits.last().is_some_and(|h| h.event == "shade") {
            ui.ui.separator();
            if !ins.media.is_empty() {
                ui.label(format!(
                    "the shaded surface, seen through transmittance {}:",
                    c(ins.surface_transmittance)
                ));
            }
            ui.label(format!("direct (shadow rays): {}", c(ins.direct)));
            if let Some((rays, l)) = ins.final_gather {
                ui.label(format!(
                    "final gathering: {rays} rays, indirect {} (each reads the global map where it lands)",
                    c(l)
                ));
            }
            if ins.glossy != glam::Vec3::ZERO {
                ui.label(format!("glossy lobe (traced): {}", c(ins.glossy)));
            }
            for e in &ins.estimates {
                ui.ui.separator();
                if estimate_block(&mut *ui, e, self.sphere_of == e.map) {
                    pick = Some(e.map);
                }
            }
        } else {
            ui.label("the eye ray left the scene");
        }
        let px = ins.pixel;
        let (close, text) = (ui.ui.button("close").clicked(), out.text);
        if let Some(m) = pick {
            self.sphere_of = m;
            self.inspect(px.0, px.1);
        }
        self.finish_inspector(close, copy, text);
    }

    /// Keeps the breakdown's text (for Ctrl+C), copies it if asked, closes if asked.
    fn finish_inspector(&mut self, close: bool, copy: bool, text: String) {
        if copy {
            self.copy_requested = true;
        }
        self.inspector_text = text;
        if close {
            self.inspection = None;
            self.view3d.set_sphere(None);
        }
    }
}

/// One medium segment of the inspected pixel's ray: what it adds (single and multiple
/// scattering, volume caustics) and, plotted along the ray, where it adds it. Segment `i`
/// ends at the surface `end` (none: the ray leaves the scene).
fn medium_breakdown(
    ui: &mut Lines<'_>,
    i: usize,
    seg: &photon_core::render::inspect::MediumReport,
    end: Option<&str>,
) {
    use egui_plot::{Legend, Line, Plot, PlotPoints};
    use photon_core::math::luminance;
    let c = |v: glam::Vec3| format!("{:.4} {:.4} {:.4}", v.x, v.y, v.z);
    ui.strong(format!(
        "medium {}: {:.3} to {} in {} steps of {:.3}",
        seg.medium,
        seg.length,
        end.unwrap_or("the scene's end"),
        seg.steps.len(),
        seg.step
    ));
    ui.label(format!(
        "transmittance across {}, from the camera to here {}",
        c(seg.transmittance),
        c(seg.eye_transmittance)
    ));
    let parts = [
        ("single scattering (shadow rays) ", seg.single()),
        ("multiple scattering (volume map)", seg.multiple()),
        ("volume caustics (beam estimate) ", seg.caustic()),
        ("reaching the camera             ", seg.at_camera()),
    ];
    for (name, value) in parts {
        ui.label(format!("  {name} {}", c(value)));
    }
    // Per unit length, so the curves do not depend on the step length.
    let curve = |f: fn(&photon_core::render::inspect::MarchStep) -> glam::Vec3| {
        PlotPoints::from(
            seg.steps
                .iter()
                .map(|s| [s.t as f64, (luminance(f(s)) / seg.step) as f64])
                .collect::<Vec<_>>(),
        )
    };
    Plot::new(("march", i))
        .height(110.0)
        .legend(Legend::default())
        .x_axis_label("distance along the ray")
        .allow_scroll(false)
        .show(ui.ui, |p| {
            p.line(Line::new("single", curve(|s| s.single)));
            p.line(Line::new("multiple", curve(|s| s.multiple)));
            p.line(Line::new("caustic", curve(|s| s.caustic)));
        })
        .response
        .on_hover_text(
            "light added per unit length along the ray toward the camera (luminance), \
             already attenuated back to the segment's start",
        );
}

/// One estimate the render made at the shaded point: k, radius, the search's counts, the
/// sphere's verdicts and the estimate four ways. `shown`: its sphere is the one the 3D view
/// draws. True if *show sphere* was clicked.
fn estimate_block(ui: &mut Lines<'_>, e: &EstimateReport, shown: bool) -> bool {
    use photon_core::estimate::Verdict;
    let c = |v: glam::Vec3| format!("{:.4} {:.4} {:.4}", v.x, v.y, v.z);
    let mut picked = false;
    ui.text.push_str(&format!("{}\n", e.label()));
    ui.ui.horizontal(|ui| {
        ui.strong(e.label());
        picked = ui
            .selectable_label(shown, "show sphere")
            .on_hover_text("draw this estimate's gather sphere in the 3D view")
            .clicked();
    });
    ui.label(format!("k found {} within radius {:.4}", e.found, e.radius));
    if let Some(a) = &e.adaptive {
        ui.label(adaptive_line(a)).on_hover_text(
            "the adaptive radius: of the photons gathered, the nearest k whose estimated \
             bias (ΔL r²/8, from the photons' Laplacian) and noise (their Poisson variance) \
             give the least error",
        );
    }
    ui.label(format!(
        "visited {}, candidates {}, rejected by the corner fix {}",
        e.visited, e.candidates, e.rejected_normal
    ));
    let s = &e.sphere;
    ui.label(format!(
        "accepted {} (used {}, wrong side {}, behind a wall {})",
        s.count(Verdict::Used) + s.count(Verdict::WrongSide) + s.count(Verdict::BehindWall),
        s.count(Verdict::Used),
        s.count(Verdict::WrongSide),
        s.count(Verdict::BehindWall)
    ));
    let r2 = s.radius * s.radius;
    let normal_inside = s
        .photons
        .iter()
        .filter(|p| p.verdict == Verdict::NormalDisagrees && p.d2 <= r2)
        .count();
    ui.label(format!(
        "rejected inside the radius: normal disagrees {}, other path kind {}",
        normal_inside,
        s.photons
            .iter()
            .filter(|p| p.verdict == Verdict::OtherKind && p.d2 <= r2)
            .count()
    ));
    ui.label(format!(
        "outside the radius (to {:.4}): {}",
        s.extent,
        s.count(Verdict::OutsideRadius)
    ));
    ui.label(format!("estimate {}", c(e.value)));
    ui.label(format!("  no filter, no exclusion   {}", c(e.variants[0])));
    ui.label(format!("  weighting only            {}", c(e.variants[1])));
    ui.label(format!("  normal exclusion only     {}", c(e.variants[2])));
    ui.label(format!("  both                      {}", c(e.variants[3])));
    picked
}

/// The adaptive radius's choice in one line: k of the gathered, the radius, and the estimated
/// bias and noise beside each other.
pub fn adaptive_line(a: &photon_core::estimate::adaptive::Choice) -> String {
    format!(
        "adaptive: k {} of {} gathered, radius {:.4}; estimated bias {:+.1} %, noise {:.1} %",
        a.k,
        a.gathered,
        a.r2.sqrt(),
        a.bias * 100.0,
        a.noise * 100.0
    )
}

/// The inspector's lines as drawn, and the same lines as text, so that *copy* and Ctrl+C copy
/// exactly what the panel shows.
struct Lines<'u> {
    /// Where the lines are drawn.
    ui: &'u mut egui::Ui,
    /// Every line drawn so far, one per line.
    text: String,
}

impl<'u> Lines<'u> {
    fn new(ui: &'u mut egui::Ui) -> Self {
        Self {
            ui,
            text: String::new(),
        }
    }

    /// Draws and keeps one line.
    fn label(&mut self, line: impl Into<String>) -> egui::Response {
        let line = line.into();
        self.text.push_str(&line);
        self.text.push('\n');
        self.ui.label(line)
    }

    /// Draws (in bold) and keeps one line.
    fn strong(&mut self, line: impl Into<String>) -> egui::Response {
        let line = line.into();
        self.text.push_str(&line);
        self.text.push('\n');
        self.ui.strong(line)
    }
}
