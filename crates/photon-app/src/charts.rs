//! Charts of the photon maps and the estimate (egui_plot): photon power, photons per bounce,
//! gather radii over the image, and speed against error from a sweep CSV.

use egui_plot::{Bar, BarChart, Legend, Line, Plot, PlotPoints, Points};
use photon_core::World;
use photon_core::integrator::photon_mapper::eye_pass_samples;
use photon_core::math::{Rgb, luminance};
use photon_core::observe::Observer;
use photon_core::photon::{MapKind, PhotonMap, PhotonMaps};
use photon_core::render::{NoProgress, RenderOptions, RenderStats};
use photon_core::scene::Component;
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, channel};

/// Radius histogram bins (over 0 … the largest radius).
const RADIUS_BINS: usize = 40;
/// Power histogram bins (over the decades the photons span).
const POWER_BINS: usize = 40;

/// A histogram: bin centres and counts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Histogram {
    /// Bin centres.
    pub x: Vec<f64>,
    /// Counts.
    pub count: Vec<u64>,
    /// Bin width.
    pub width: f64,
}

/// log₁₀ of photon power (luminance), per map.
pub fn power_histogram(map: &PhotonMap) -> Histogram {
    let logs: Vec<f64> = map
        .parts
        .iter()
        .flat_map(|p| p.tree.iter())
        .map(|ph| luminance(ph.power()) as f64)
        .filter(|l| *l > 0.0)
        .map(f64::log10)
        .collect();
    if logs.is_empty() {
        return Histogram::default();
    }
    let lo = logs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let width = ((hi - lo) / POWER_BINS as f64).max(1e-3);
    let mut count = vec![0u64; POWER_BINS];
    for l in logs {
        count[(((l - lo) / width) as usize).min(POWER_BINS - 1)] += 1;
    }
    Histogram {
        x: (0..POWER_BINS)
            .map(|i| lo + (i as f64 + 0.5) * width)
            .collect(),
        count,
        width,
    }
}

/// Photons per bounce count (index = bounces before the photon was stored), per map.
pub fn bounce_counts(map: &PhotonMap) -> Vec<u64> {
    let mut c = Vec::new();
    for ph in map.parts.iter().flat_map(|p| p.tree.iter()) {
        let b = ph.bounce() as usize;
        if c.len() <= b {
            c.resize(b + 1, 0);
        }
        c[b] += 1;
    }
    c
}

/// Counts every estimate's gather radius, per map, relative to the map's largest radius.
struct RadiusObserver {
    max_r: [f32; 2],
    bins: [[AtomicU64; RADIUS_BINS]; 2],
}

impl Observer for RadiusObserver {
    fn estimate(&self, map: MapKind, _: glam::Vec3, r2: f32, count: usize, _: Rgb) {
        if count == 0 {
            return;
        }
        let m = (map == MapKind::Caustic) as usize;
        let t = r2.sqrt() / self.max_r[m].max(1e-12);
        let b = ((t * RADIUS_BINS as f32) as usize).min(RADIUS_BINS - 1);
        self.bins[m][b].fetch_add(1, Ordering::Relaxed);
    }
}

/// Gather radii over one 1-sample image: for the global and the caustic map, a histogram of the
/// radius in the scene's units.
pub fn radius_histograms(
    world: &World,
    maps: &PhotonMaps,
    width: u32,
    height: u32,
) -> [Histogram; 2] {
    let s = &world.scene.settings;
    let obs = RadiusObserver {
        max_r: [world.global_radius(), world.caustic_radius()],
        bins: std::array::from_fn(|_| std::array::from_fn(|_| AtomicU64::new(0))),
    };
    let opts = RenderOptions {
        width,
        height,
        spp: 1,
        component: Component::All,
    };
    let _ = eye_pass_samples(
        world,
        maps,
        &opts,
        s.seed.wrapping_add(1),
        0,
        &obs,
        &NoProgress,
        &mut RenderStats::default(),
    );
    [0, 1].map(|m| {
        let w = obs.max_r[m] as f64 / RADIUS_BINS as f64;
        Histogram {
            x: (0..RADIUS_BINS).map(|i| (i as f64 + 0.5) * w).collect(),
            count: obs.bins[m]
                .iter()
                .map(|b| b.load(Ordering::Relaxed))
                .collect(),
            width: w,
        }
    })
}

pub use photon_scene::table::Sweep;

/// Reads a sweep CSV, as `photon sweep --compare-csv` does: [`photon_scene::table::read_sweep`]
/// (one reader for both, quoting and byte-order marks included).
pub fn parse_sweep(text: &str, file: &str) -> Result<Sweep, String> {
    photon_scene::table::read_sweep(text, file)
}

/// The charts window's state.
#[derive(Default)]
pub struct Charts {
    /// The window is open.
    pub open: bool,
    made_for: usize,
    power: Vec<(MapKind, Histogram)>,
    bounces: Vec<(MapKind, Vec<u64>)>,
    /// Adaptive tracing's rounds per map: acceptance rate and mean mutation size.
    chain: Vec<(MapKind, Vec<(f32, f32)>)>,
    radius: Option<[Histogram; 2]>,
    radius_job: Option<Receiver<[Histogram; 2]>>,
    sweep_input: String,
    sweep: Option<Sweep>,
    sweep_error: Option<String>,
}

/// Each adaptively traced map's rounds: the acceptance rate of its mutations and the mean
/// mutation size at the round's end.
pub fn chain_rounds(maps: &PhotonMaps) -> Vec<(MapKind, Vec<(f32, f32)>)> {
    [&maps.global, &maps.caustic]
        .into_iter()
        .flatten()
        .filter_map(|m| m.chain.as_ref().map(|c| (m.kind, c.rounds.clone())))
        .collect()
}

/// Adaptive tracing over the pass: per round, the mutations' acceptance rate (solid) and the
/// mutation size (dashed), which adapts toward the target rate (the grey line).
fn chain_plot(ui: &mut egui::Ui, chain: &[(MapKind, Vec<(f32, f32)>)], h: f32) {
    ui.strong("adaptive tracing: acceptance rate (solid) and mutation size (dashed) per round");
    Plot::new("chain")
        .height(h)
        .legend(Legend::default())
        .allow_scroll(false)
        .x_axis_label("round of the photon pass")
        .show(ui, |p| {
            let n = chain.iter().map(|(_, r)| r.len()).max().unwrap_or(1);
            let target = photon_core::photon::chain::TARGET_ACCEPTANCE as f64;
            p.line(
                Line::new(
                    "target 0.234",
                    PlotPoints::from(vec![[0.0, target], [n as f64, target]]),
                )
                .color(egui::Color32::GRAY),
            );
            for (kind, rounds) in chain {
                let pts = |f: fn(&(f32, f32)) -> f32| -> PlotPoints {
                    rounds
                        .iter()
                        .enumerate()
                        .map(|(i, r)| [i as f64 + 1.0, f(r) as f64])
                        .collect::<Vec<_>>()
                        .into()
                };
                let name = kind.name();
                p.line(
                    Line::new(format!("{name} acceptance"), pts(|r| r.0)).color(map_color(*kind)),
                );
                p.line(
                    Line::new(format!("{name} mutation size"), pts(|r| r.1))
                        .color(map_color(*kind))
                        .style(egui_plot::LineStyle::dashed_loose()),
                );
            }
        });
}

fn map_color(m: MapKind) -> egui::Color32 {
    match m {
        MapKind::Global => egui::Color32::from_rgb(110, 170, 255),
        MapKind::Caustic => egui::Color32::from_rgb(255, 80, 200),
        MapKind::Volume => egui::Color32::from_rgb(250, 170, 60),
        MapKind::VolumeCaustic => egui::Color32::from_rgb(255, 120, 60),
    }
}

impl Charts {
    /// Recomputes the map charts when the photon maps changed, and starts the radius pass.
    pub fn update(
        &mut self,
        world: &Arc<World>,
        maps: &Arc<PhotonMaps>,
        size: (u32, u32),
        ctx: &egui::Context,
    ) {
        let key = Arc::as_ptr(maps) as usize ^ Arc::as_ptr(world) as usize;
        if self.made_for == key {
            return;
        }
        self.made_for = key;
        self.power.clear();
        self.bounces.clear();
        self.chain = chain_rounds(maps);
        for (kind, map) in [
            (MapKind::Global, &maps.global),
            (MapKind::Caustic, &maps.caustic),
        ] {
            if let Some(m) = map {
                self.power.push((kind, power_histogram(m)));
                self.bounces.push((kind, bounce_counts(m)));
            }
        }
        self.radius = None;
        let (tx, rx) = channel();
        let (w, m, ctx) = (world.clone(), maps.clone(), ctx.clone());
        // Off the UI thread: one eye pass with an observer counting the radii.
        std::thread::spawn(move || {
            let _ = tx.send(radius_histograms(&w, &m, size.0, size.1));
            ctx.request_repaint();
        });
        self.radius_job = Some(rx);
    }

    /// Loads a sweep CSV.
    pub fn load_sweep(&mut self, path: &Path) {
        self.sweep_input = path.display().to_string();
        let file = path.display().to_string();
        match std::fs::read_to_string(path) {
            Ok(text) => match parse_sweep(&text, &file) {
                Ok(s) => {
                    self.sweep = Some(s);
                    self.sweep_error = None;
                }
                Err(e) => {
                    self.sweep = None;
                    self.sweep_error = Some(e);
                }
            },
            Err(e) => {
                self.sweep = None;
                self.sweep_error = Some(format!("{file}: cannot read: {e}"));
            }
        }
    }

    /// Adaptive tracing's rounds per map (empty with uniform emission).
    pub fn chain(&self) -> &[(MapKind, Vec<(f32, f32)>)] {
        &self.chain
    }

    /// The radius histograms, once computed.
    pub fn radius(&self) -> Option<&[Histogram; 2]> {
        self.radius.as_ref()
    }

    /// The loaded sweep.
    pub fn sweep(&self) -> Option<&Sweep> {
        self.sweep.as_ref()
    }

    /// The window's contents.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        if let Some(rx) = &self.radius_job
            && let Ok(r) = rx.try_recv()
        {
            self.radius = Some(r);
            self.radius_job = None;
        }
        let h = 130.0;
        ui.strong("photon power (log₁₀ of luminance)");
        Plot::new("power")
            .height(h)
            .legend(Legend::default())
            .allow_scroll(false)
            .show(ui, |p| {
                for (kind, hist) in &self.power {
                    let bars = hist
                        .x
                        .iter()
                        .zip(&hist.count)
                        .map(|(x, c)| Bar::new(*x, *c as f64).width(hist.width))
                        .collect();
                    p.bar_chart(BarChart::new(kind.name(), bars).color(map_color(*kind)));
                }
            });
        ui.strong("photons per bounce count");
        Plot::new("bounces")
            .height(h)
            .legend(Legend::default())
            .allow_scroll(false)
            .show(ui, |p| {
                for (i, (kind, counts)) in self.bounces.iter().enumerate() {
                    let off = i as f64 * 0.4 - 0.2;
                    let bars = counts
                        .iter()
                        .enumerate()
                        .map(|(b, c)| Bar::new(b as f64 + off, *c as f64).width(0.4))
                        .collect();
                    p.bar_chart(BarChart::new(kind.name(), bars).color(map_color(*kind)));
                }
            });
        if !self.chain.is_empty() {
            chain_plot(ui, &self.chain, h);
        }
        ui.strong("gather radius over the image (one sample per pixel)");
        match &self.radius {
            None => {
                ui.label("computing…");
            }
            Some(r) => {
                Plot::new("radius")
                    .height(h)
                    .legend(Legend::default())
                    .allow_scroll(false)
                    .show(ui, |p| {
                        for (m, kind) in [(0, MapKind::Global), (1, MapKind::Caustic)] {
                            let hist = &r[m];
                            if hist.count.iter().all(|c| *c == 0) {
                                continue;
                            }
                            let bars = hist
                                .x
                                .iter()
                                .zip(&hist.count)
                                .map(|(x, c)| Bar::new(*x, *c as f64).width(hist.width))
                                .collect();
                            p.bar_chart(BarChart::new(kind.name(), bars).color(map_color(kind)));
                        }
                    });
            }
        }
        ui.strong("speed against error (a sweep CSV)");
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.sweep_input).desired_width(220.0))
                .on_hover_text("a CSV with a time column (total_s) and an error column (rel_mse)");
            if ui.button("Load CSV").clicked() {
                let p = self.sweep_input.trim().to_string();
                self.load_sweep(Path::new(&p));
            }
        });
        if let Some(e) = &self.sweep_error {
            ui.colored_label(egui::Color32::from_rgb(255, 140, 120), e);
        }
        if let Some(s) = &self.sweep {
            let pts: Vec<[f64; 2]> = s
                .seconds
                .iter()
                .zip(&s.error)
                .map(|(t, e)| [*t, e.max(1e-12).log10()])
                .collect();
            Plot::new("sweep")
                .height(h)
                .x_axis_label(s.columns.0.clone())
                .y_axis_label(format!("log₁₀ {}", s.columns.1))
                .allow_scroll(false)
                .show(ui, |p| {
                    p.line(Line::new("runs", PlotPoints::from(pts.clone())));
                    p.points(Points::new("", PlotPoints::from(pts)).radius(3.0));
                });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The chart loads a sweep CSV as a spreadsheet saves it (byte-order mark, quoted cells,
    /// CRLF), and shows a located error for a bad one.
    #[test]
    fn the_chart_loads_a_csv_with_quotes_and_a_bom() {
        let dir = std::env::temp_dir().join(format!("photon-chart-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("s.csv");
        std::fs::write(
            &path,
            "\u{feff}\"label\",\"total_s\",\"rel_mse\"\r\n\"a, b\",\"0.5\",0.1\r\n\"c\",1.5,0.02\r\n",
        )
        .unwrap();
        let mut c = Charts::default();
        c.load_sweep(&path);
        assert_eq!(c.sweep_error, None);
        let s = c.sweep().unwrap();
        assert_eq!(
            (s.seconds.clone(), s.error.clone()),
            (vec![0.5, 1.5], vec![0.1, 0.02])
        );
        std::fs::write(&path, "total_s,rel_mse\n1,x\n").unwrap();
        c.load_sweep(&path);
        assert!(c.sweep.is_none());
        let e = c.sweep_error.clone().unwrap();
        assert!(
            e.ends_with("s.csv:2:3: 'x' is not a non-negative number (column 'rel_mse')"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}
