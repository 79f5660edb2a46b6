//! Settings kept between runs (eframe's storage): the scene, its photon settings, the view.
//!
//! Stored as `key=value` lines rather than a serde derive, so photon-core needs no serde. A
//! value that does not parse is ignored: an old or hand-edited file never stops the app.

use crate::app::PhotonApp;
use crate::view3d::PhotonColor;
use photon_core::scene::{Component, schema};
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
            // Every photon setting, by its scene-file name, as the schema writes it.
            for setting in schema::SETTINGS {
                put(setting.name, setting.text(&s.settings));
            }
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
        put("view3d_place", f.placement().name().to_string());
        Saved {
            scene: f.scene_path.clone(),
            values: v,
        }
    }

    /// Reads what its `Display` (`to_string`) wrote.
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
    /// saved with; the view settings always do. Returns the saved photon settings the schema
    /// refused (not restored), each with the reason.
    pub(crate) fn apply(&self, app: &mut PhotonApp) -> Vec<String> {
        let mut refused = Vec::new();
        let same_scene = app.scene_path() == self.scene.as_deref();
        let f = app;
        if same_scene && let Some(scene) = &mut f.scene {
            for setting in schema::SETTINGS {
                let Some(text) = self.values.get(setting.name) else {
                    continue;
                };
                // A value the schema refuses (an old or hand-edited file) is not restored, and
                // the app says so; it never stops the app, and nothing is clamped.
                if let Err(why) = setting
                    .parse(text)
                    .and_then(|v| setting.set(&mut scene.settings, v))
                {
                    refused.push(format!("{} {why}", setting.name));
                }
            }
            match self.get::<u32>("spp") {
                Some(v) if (schema::SPP.0..=schema::SPP.1).contains(&v) => scene.spp = v,
                Some(v) => refused.push(format!(
                    "spp {v} is not allowed (allowed: {} to {})",
                    schema::SPP.0,
                    schema::SPP.1
                )),
                None => {}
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
        if let Some(p) = self
            .values
            .get("view3d_place")
            .and_then(|v| crate::app::Placement::parse(v))
        {
            f.set_placement(p);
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
        refused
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
