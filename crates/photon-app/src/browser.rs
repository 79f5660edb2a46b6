//! A small file dialog drawn with egui: folders and the files that match, one click to open.
//!
//! Built in rather than a native dialog so it works the same under Xvfb, in tests and on
//! machines without a desktop portal.

use std::path::{Path, PathBuf};

/// An open file browser.
pub struct Browser {
    dir: PathBuf,
    /// Extensions (lower case, no dot) that are listed.
    extensions: &'static [&'static str],
    title: &'static str,
    entries: Vec<(String, PathBuf, bool)>,
    error: Option<String>,
}

impl Browser {
    /// A browser over `dir` listing folders and files ending in one of `extensions`.
    pub fn new(title: &'static str, dir: &Path, extensions: &'static [&'static str]) -> Self {
        let mut b = Self {
            dir: dir.to_path_buf(),
            extensions,
            title,
            entries: Vec::new(),
            error: None,
        };
        b.refresh();
        b
    }

    fn refresh(&mut self) {
        self.entries.clear();
        self.error = None;
        match std::fs::read_dir(&self.dir) {
            Ok(rd) => {
                for e in rd.flatten() {
                    let path = e.path();
                    let name = e.file_name().to_string_lossy().into_owned();
                    if name.starts_with('.') {
                        continue;
                    }
                    let is_dir = path.is_dir();
                    let wanted = path.extension().and_then(|x| x.to_str()).is_some_and(|x| {
                        self.extensions.contains(&x.to_ascii_lowercase().as_str())
                    });
                    if is_dir || wanted {
                        self.entries.push((name, path, is_dir));
                    }
                }
                // Folders first, then files, each alphabetically.
                self.entries
                    .sort_by(|a, b| b.2.cmp(&a.2).then_with(|| a.0.cmp(&b.0)));
            }
            Err(e) => self.error = Some(format!("cannot list {}: {e}", self.dir.display())),
        }
    }

    /// Draws the dialog; returns `Some(Some(path))` when a file was chosen, `Some(None)` when
    /// the dialog was closed, `None` while it stays open.
    pub fn show(&mut self, ctx: &egui::Context) -> Option<Option<PathBuf>> {
        let mut result = None;
        let mut open = true;
        let mut go: Option<PathBuf> = None;
        egui::Window::new(self.title)
            .open(&mut open)
            .collapsible(false)
            .default_size([420.0, 360.0])
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    if ui.button("up").clicked()
                        && let Some(p) = self.dir.parent()
                    {
                        go = Some(p.to_path_buf());
                    }
                    ui.label(self.dir.display().to_string());
                });
                if let Some(e) = &self.error {
                    ui.colored_label(egui::Color32::from_rgb(220, 80, 60), e);
                }
                ui.separator();
                egui::ScrollArea::vertical().show(ui, |ui| {
                    for (name, path, is_dir) in &self.entries {
                        let label = if *is_dir {
                            format!("{name}/")
                        } else {
                            name.clone()
                        };
                        if ui.selectable_label(false, label).clicked() {
                            if *is_dir {
                                go = Some(path.clone());
                            } else {
                                result = Some(Some(path.clone()));
                            }
                        }
                    }
                    if self.entries.is_empty() {
                        ui.label(format!(
                            "no folders or .{} files here",
                            self.extensions.join(", .")
                        ));
                    }
                });
            });
        if let Some(d) = go {
            self.dir = d;
            self.refresh();
        }
        if !open {
            result = Some(None);
        }
        result
    }
}
