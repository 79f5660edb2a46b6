//! Files the app reads and writes: scenes, the reference image, saved renders and screenshots.

use super::*;

impl PhotonApp {
    /// Loads a scene file (or the default one); on error keeps the previous scene.
    pub(super) fn load(&mut self, path: Option<&Path>) {
        let opts = load_options();
        let loaded = match path {
            Some(p) => photon_scene::load_file_with(p, &opts),
            None => photon_scene::load_str_with(
                photon_scene::DEFAULT_SCENE,
                "<default scene: cornell-glass>",
                Path::new("."),
                &opts,
            )
            .map(|mut s| {
                s.name = "default (cornell-glass)".into();
                s
            }),
        };
        match loaded {
            Ok(s) => {
                self.scene = Some(s);
                self.scene_path = path.map(Path::to_path_buf);
                self.error = None;
                self.serial += 1;
                self.prepared = None;
                self.inspection = None;
                self.pinned = None;
                if self.compare == Compare::Pinned {
                    self.compare = Compare::Off;
                }
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    pub(super) fn open(&mut self, path: Option<&Path>, ctx: &egui::Context) {
        self.load(path);
        if self.error.is_none() {
            self.start(ctx);
        }
    }

    /// Loads `path` as the reference image (its error shows in the settings panel).
    pub fn set_reference(&mut self, path: &Path) {
        self.reference_input = path.display().to_string();
        self.load_reference();
    }

    /// The loaded reference image.
    pub fn reference(&self) -> Option<&Image> {
        self.reference.as_ref()
    }

    pub(super) fn load_reference(&mut self) {
        let p = self.reference_input.trim().to_string();
        self.heat_texture = None;
        if p.is_empty() {
            self.reference = None;
            self.reference_error = None;
            return;
        }
        match Image::read(Path::new(&p)) {
            Ok(img) => {
                self.reference = Some(img);
                self.reference_error = None;
                self.heatmap = true;
            }
            Err(e) => {
                self.reference = None;
                self.reference_error = Some(format!("{p}: {e}"));
            }
        }
    }

    pub(super) fn save_image(&mut self) {
        let Some(img) = &self.main.image else {
            self.status = Some("nothing rendered yet".into());
            return;
        };
        let path = PathBuf::from(self.save_input.trim());
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        // PNG is what the user sees (exposure applied); EXR keeps the linear radiance.
        let scale = if ext.as_deref() == Some("png") {
            2f32.powf(self.exposure)
        } else {
            1.0
        };
        let out = Image {
            width: img.width,
            height: img.height,
            data: img.data.iter().map(|c| *c * scale).collect(),
        };
        self.status = Some(match out.write(&path) {
            Ok(()) => format!("saved {}", path.display()),
            Err(e) => format!("cannot save {}: {e}", path.display()),
        });
    }

    pub(super) fn screenshot(&mut self, ctx: &egui::Context) {
        let path = PathBuf::from(self.save_input.trim()).with_file_name("photon-screenshot.png");
        let path = if self.save_input.trim().is_empty() {
            PathBuf::from("photon-screenshot.png")
        } else {
            path
        };
        self.status = Some(format!("screenshot saved to {}", path.display()));
        ctx.request_screenshot(move |img| {
            if let Err(e) = crate::persist::write_screenshot(&img, &path) {
                eprintln!(
                    "photon: cannot write the screenshot {}: {e}",
                    path.display()
                );
            }
        });
    }
}
