//! photon-scene: loads photon's subset of Mitsuba 3's XML scene format into a
//! [`photon_core::scene::Scene`].
//!
//! Loading runs in stages, as in Mitsuba 3: the XML is parsed into nodes that keep their source
//! offsets ([`xml`]), `<default>` values are substituted for `$name`, then objects are built,
//! each reading typed properties with defaults and rejecting any it did not use. Every error
//! names `file:line:col`, what was wrong and what is allowed. The format is documented in
//! `book/src/scene-format.md`, one table per element type.

mod build;
mod media;
mod props;
mod shapes;
mod transform;
mod xml;

use photon_core::scene::Scene;
use std::path::Path;

/// The built-in default scene: the Cornell box with a glass and a mirror sphere
/// (`scenes/cornell-glass.xml`, embedded so the binary and the app need no files).
pub const DEFAULT_SCENE: &str = include_str!("../../../scenes/cornell-glass.xml");

/// A scene file error with its location (`file:line:col: message`; just `file: message` when
/// the file could not be read at all, line and column 0).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadError {
    /// The file (as given).
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub col: usize,
    /// What was wrong, and what is allowed.
    pub message: String,
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line == 0 {
            write!(f, "{}: {}", self.file, self.message)
        } else {
            write!(
                f,
                "{}:{}:{}: {}",
                self.file, self.line, self.col, self.message
            )
        }
    }
}

impl std::error::Error for LoadError {}

/// Loads a scene file; `overrides` replace `<default>` values (like Mitsuba's `-D name=value`).
pub fn load_file(path: &Path, overrides: &[(String, String)]) -> Result<Scene, LoadError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| LoadError {
        file: name.clone(),
        line: 0,
        col: 0,
        message: format!("cannot read scene file: {e}"),
    })?;
    let base = path.parent().unwrap_or(Path::new("."));
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut scene = load_str(&text, &name, base, overrides)?;
    scene.name = stem;
    Ok(scene)
}

/// Loads a scene from text; `name` is used in messages and `base_dir` resolves mesh file names.
pub fn load_str(
    text: &str,
    name: &str,
    base_dir: &Path,
    overrides: &[(String, String)],
) -> Result<Scene, LoadError> {
    let src = xml::Source { name, text };
    let root = xml::parse(&src)?;
    build::build_scene(&src, root, base_dir, overrides)
}
