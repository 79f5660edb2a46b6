//! Settings kept between runs (eframe's storage): the scene, its photon settings, the view.
//!
//! Stored as `key=value` lines rather than a serde derive, so photon-core needs no serde. A
//! value that does not parse is ignored: an old or hand-edited file never stops the app.

use crate::app::PhotonApp;
use crate::view3d::PhotonColor;
use photon_core::scene::{Component, FilterKind};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The storage key.
pub const KEY: &str = "photon.settings";

/// Saved settings.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Saved {
    /// The scene file of the last run (`None`: the default scene).
    pub scene: Option<PathBuf>,
    values: BTreeMap<String, String>,
}

impl Saved {
    /// What to keep of `app`.
    pub fn of(app: &PhotonApp) -> Self {
        let mut v = BTreeMap::new();
        let mut put = |k: &str, val: String| {
            v.insert(k.to_string(), val);
        };
        let f = app;
        if let Some(s) = &f.scene {
            let st = &s.settings;
            put("global_photons", st.global_photons.to_string());
            put("caustic_photons", st.caustic_photons.to_string());
            put("lookup_size", st.lookup_size.to_string());
            put("global_lookup_radius", st.global_lookup_radius.to_string());
            put(
                "caustic_lookup_radius",
                st.caustic_lookup_radius.to_string(),
            );
            put("filter", st.filter.name().to_string());
            put(
                "normal_exclusion",
                st.normal_exclusion.map_or("off".into(), |c| c.to_string()),
            );
            put("gather", st.gather.name().to_string());
            put("final_gather", st.final_gather.to_string());
            put("boundary_correction", st.boundary_correction.to_string());
            put("sppm_passes", st.sppm_passes.to_string());
            put("sppm_alpha", st.sppm_alpha.to_string());
            put("auto_radius", st.auto_radius.to_string());
            put("seed", st.seed.to_string());
            put("sampler", st.sampler.name().to_string());
            put("spp", s.spp.to_string());
        }
        put("component", f.component.name().to_string());
        put("exposure", f.exposure.to_string());
        put("save", f.save_input.clone());
        let v3 = &f.view3d;
        put("wireframe", v3.wireframe.to_string());
        put("show_photons", v3.show_photons.to_string());
        put("photon_color", v3.photon_color.name().to_string());
        put("photons_shown", v3.photons_shown.to_string());
        put("paths_shown", v3.paths_shown.to_string());
        put("kd_depth", v3.kd_depth.to_string());
        put("show_sphere", v3.show_sphere.to_string());
        Saved {
            scene: f.scene_path.clone(),
            values: v,
        }
    }

    /// Reads what [`Saved::to_string`] wrote.
    pub fn parse(text: &str) -> Self {
        let mut s = Saved::default();
        for line in text.lines() {
            if let Some((k, v)) = line.split_once('=') {
                if k == "scene" {
                    s.scene = (!v.is_empty()).then(|| PathBuf::from(v));
                } else {
                    s.values.insert(k.to_string(), v.to_string());
                }
            }
        }
        s
    }

    fn get<T: std::str::FromStr>(&self, k: &str) -> Option<T> {
        self.values.get(k).and_then(|v| v.parse().ok())
    }

    /// Restores these settings into `app`. Photon settings apply only to the scene they were
    /// saved with; the view settings always do.
    pub(crate) fn apply(&self, app: &mut PhotonApp) {
        let same_scene = app.scene_path() == self.scene.as_deref();
        let f = app;
        if same_scene && let Some(scene) = &mut f.scene {
            let st = &mut scene.settings;
            if let Some(v) = self.get("global_photons") {
                st.global_photons = v;
            }
            if let Some(v) = self.get("caustic_photons") {
                st.caustic_photons = v;
            }
            if let Some(v) = self.get::<usize>("lookup_size") {
                st.lookup_size = v.max(1);
            }
            if let Some(v) = self.get::<f32>("global_lookup_radius").filter(|v| *v > 0.0) {
                st.global_lookup_radius = v;
            }
            if let Some(v) = self
                .get::<f32>("caustic_lookup_radius")
                .filter(|v| *v > 0.0)
            {
                st.caustic_lookup_radius = v;
            }
            if let Some(v) = self.values.get("filter").and_then(|v| FilterKind::parse(v)) {
                st.filter = v;
            }
            match self.values.get("normal_exclusion").map(String::as_str) {
                Some("off") => st.normal_exclusion = None,
                Some(v) => {
                    if let Ok(c) = v.parse::<f32>() {
                        st.normal_exclusion = Some(c.clamp(0.0, 1.0));
                    }
                }
                None => {}
            }
            if let Some(v) = self
                .values
                .get("gather")
                .and_then(|v| photon_core::scene::GatherShape::parse(v))
            {
                st.gather = v;
            }
            if let Some(v) = self.get::<u32>("final_gather") {
                st.final_gather = v.min(1024);
            }
            if let Some(v) = self.get::<u32>("sppm_passes") {
                st.sppm_passes = v.min(100_000);
            }
            if let Some(v) = self
                .get::<f32>("sppm_alpha")
                .filter(|a| *a > 0.0 && *a < 1.0)
            {
                st.sppm_alpha = v;
            }
            if let Some(v) = self.get::<bool>("boundary_correction") {
                st.boundary_correction = v;
            }
            if let Some(v) = self.get::<bool>("auto_radius") {
                st.auto_radius = v;
            }
            if let Some(v) = self.get("seed") {
                st.seed = v;
            }
            if let Some(k) = self
                .values
                .get("sampler")
                .and_then(|v| photon_core::sampler::SamplerKind::parse(v))
            {
                st.sampler = k;
            }
            if let Some(v) = self.get::<u32>("spp") {
                scene.spp = v.clamp(1, 4096);
            }
        }
        if let Some(c) = self
            .values
            .get("component")
            .and_then(|v| Component::parse(v))
        {
            f.component = c;
        }
        if let Some(v) = self.get::<f32>("exposure").filter(|v| v.is_finite()) {
            f.exposure = v.clamp(-5.0, 5.0);
        }
        if let Some(v) = self.values.get("save") {
            f.save_input = v.clone();
        }
        let v3 = &mut f.view3d;
        if let Some(v) = self.get("wireframe") {
            v3.wireframe = v;
        }
        if let Some(v) = self.get("show_photons") {
            v3.show_photons = v;
        }
        v3.photon_color = match self.values.get("photon_color").map(String::as_str) {
            Some("map") => PhotonColor::Map,
            Some("bounce") => PhotonColor::Bounce,
            Some("power") => PhotonColor::Power,
            _ => v3.photon_color,
        };
        if let Some(v) = self.get("photons_shown") {
            v3.photons_shown = v;
        }
        if let Some(v) = self.get::<usize>("paths_shown") {
            v3.paths_shown = v.min(5000);
        }
        if let Some(v) = self.get::<u32>("kd_depth") {
            v3.kd_depth = v.min(12);
        }
        if let Some(v) = self.get("show_sphere") {
            v3.show_sphere = v;
        }
    }
}

impl std::fmt::Display for Saved {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "scene={}",
            self.scene
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default()
        )?;
        for (k, v) in &self.values {
            // Values never hold newlines (paths typed into one-line fields).
            writeln!(f, "{k}={}", v.replace('\n', " "))?;
        }
        Ok(())
    }
}

/// Writes an egui screenshot as PNG, atomically (temporary file, then rename).
pub fn write_screenshot(img: &egui::ColorImage, path: &Path) -> Result<(), String> {
    let [w, h] = img.size;
    let raw: Vec<u8> = img.pixels.iter().flat_map(|c| c.to_array()).collect();
    let buf = image::RgbaImage::from_raw(w as u32, h as u32, raw)
        .ok_or_else(|| "screenshot size does not match its pixels".to_string())?;
    let tmp = path.with_extension("png.tmp");
    buf.save_with_format(&tmp, image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    std::fs::rename(&tmp, path).map_err(|e| e.to_string())
}
