//! photon-scene: loads photon's subset of Mitsuba 3's XML scene format into a
//! [`photon_core::scene::Scene`].
//!
//! Loading runs in stages, as in Mitsuba 3: the XML is parsed into nodes that keep their source
//! offsets (`xml.rs`), `<default>` values are substituted for `$name`, then objects are built,
//! each reading typed properties with defaults and rejecting any it did not use. Every error
//! names `file:line:col`, what was wrong and what is allowed. The format is documented in
//! `book/src/scene-format.md`, one table per element type.

mod build;
mod cie;
mod conductors;
mod files;
mod include;
mod media;
pub mod obj;
pub mod ply;
mod props;
pub use props::{PropertyRead, record_property_reads};
pub mod serialized;
mod shapes;
pub mod spectrum;
pub mod table;
mod textures;
mod transform;
mod xml;

use photon_core::render::budget::MemoryLimit;
use photon_core::scene::Scene;
use std::path::Path;

/// The built-in default scene: the Cornell box with a glass and a mirror sphere
/// (`scenes/cornell-glass.xml`, embedded so the binary and the app need no files).
pub const DEFAULT_SCENE: &str = include_str!("../../../scenes/cornell-glass.xml");

/// What kind of mistake a [`LoadError`] reports: for scripts and tests (the message says it
/// for people).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// A file (the scene or a mesh) could not be read, or is too large to read.
    Io,
    /// Not well-formed XML, or not text.
    Syntax,
    /// An element or attribute missing, in the wrong place, or one too many of its kind.
    Structure,
    /// An unknown `type` of shape, BSDF, emitter, medium, phase function, sensor, film or
    /// integrator.
    UnknownPlugin,
    /// A property or attribute the object does not take.
    UnknownProperty,
    /// A property of the wrong type (`<string>` for a float), or text that is not the type's.
    WrongType,
    /// A value of the right type that is not allowed: NaN, negative, out of range, unknown name.
    InvalidValue,
    /// The same id, property or attribute given twice.
    Duplicate,
    /// A `$name` without a `<default>`, or a `<ref id>` to nothing.
    Unresolved,
    /// `<default>` values that refer to each other in a circle.
    Cycle,
    /// A degenerate transform: singular (scale 0), not finite, or not allowed for the shape.
    Transform,
    /// A mesh file that is not a usable mesh (NaN vertices, no faces, not OBJ).
    Mesh,
    /// More photons or pixels than fit in memory, or more than a photon map can index.
    Limit,
    /// A file outside the scene file's folder tree (allowed with `--allow-outside-paths`).
    OutsidePath,
}

impl ErrorKind {
    /// The kind's name as scripts see it (`photon ... --json`): `unknown-property` etc.
    pub fn name(self) -> &'static str {
        match self {
            ErrorKind::Io => "io",
            ErrorKind::Syntax => "syntax",
            ErrorKind::Structure => "structure",
            ErrorKind::UnknownPlugin => "unknown-plugin",
            ErrorKind::UnknownProperty => "unknown-property",
            ErrorKind::WrongType => "wrong-type",
            ErrorKind::InvalidValue => "invalid-value",
            ErrorKind::Duplicate => "duplicate",
            ErrorKind::Unresolved => "unresolved",
            ErrorKind::Cycle => "cycle",
            ErrorKind::Transform => "transform",
            ErrorKind::Mesh => "mesh",
            ErrorKind::Limit => "limit",
            ErrorKind::OutsidePath => "outside-path",
        }
    }

    /// Every kind, for listing.
    pub const ALL: [ErrorKind; 14] = [
        ErrorKind::Io,
        ErrorKind::Syntax,
        ErrorKind::Structure,
        ErrorKind::UnknownPlugin,
        ErrorKind::UnknownProperty,
        ErrorKind::WrongType,
        ErrorKind::InvalidValue,
        ErrorKind::Duplicate,
        ErrorKind::Unresolved,
        ErrorKind::Cycle,
        ErrorKind::Transform,
        ErrorKind::Mesh,
        ErrorKind::Limit,
        ErrorKind::OutsidePath,
    ];
}

/// A scene file error with its location (`file:line:col: message`; just `file: message` when
/// the file could not be read at all, line and column 0), and the file's other errors: a load
/// goes on past a broken object to report every independent mistake at once, up to
/// [`MAX_ERRORS`].
#[derive(Debug, Clone, PartialEq)]
pub struct LoadError {
    /// The file (as given): the scene, or the mesh file the error is in.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub col: usize,
    /// What kind of mistake it is.
    pub kind: ErrorKind,
    /// What was wrong, and what is allowed.
    pub message: String,
    /// The errors found after this one, in the order of the file.
    pub also: Vec<LoadError>,
}

/// The most errors one load reports; past them it stops, saying there are more.
pub const MAX_ERRORS: usize = 20;

impl LoadError {
    /// One error at `line`:`col` of `file` (1-based; 0 and 0 when the file could not be read).
    pub fn at(file: &str, (line, col): (usize, usize), kind: ErrorKind, message: String) -> Self {
        LoadError {
            file: file.to_string(),
            line,
            col,
            kind,
            message,
            also: Vec::new(),
        }
    }

    /// This error and the ones found after it, in order.
    pub fn all(&self) -> impl Iterator<Item = &LoadError> {
        std::iter::once(self).chain(self.also.iter())
    }

    /// The errors of `errors` as one: the first, with the rest as [`LoadError::also`];
    /// `None` for none.
    pub fn join(errors: Vec<LoadError>) -> Option<LoadError> {
        let mut errors = errors.into_iter().flat_map(|mut e| {
            let also = std::mem::take(&mut e.also);
            std::iter::once(e).chain(also)
        });
        let mut first = errors.next()?;
        first.also = errors.collect();
        Some(first)
    }

    /// The message line of this error alone.
    fn line(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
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

/// One line an error; with more than one, a last line that counts them.
impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.line(f)?;
        for e in &self.also {
            writeln!(f)?;
            e.line(f)?;
        }
        match self.also.len() + 1 {
            1 => Ok(()),
            n if n >= MAX_ERRORS => write!(
                f,
                "\n{n} errors shown, the first {MAX_ERRORS} (the file may have more)"
            ),
            n => write!(f, "\n{n} errors"),
        }
    }
}

impl std::error::Error for LoadError {}

/// How to load a scene: `<default>` overrides and the guards a handed-out file must pass.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// Replace `<default>` values (like Mitsuba's `-D name=value`).
    pub overrides: Vec<(String, String)>,
    /// Let mesh files lie outside the scene file's folder tree (`--allow-outside-paths`).
    pub allow_outside_paths: bool,
    /// The memory the render the scene asks for may plan to use; `None`: the default
    /// ([`MemoryLimit::from_env`], half of physical memory).
    pub memory_limit: Option<MemoryLimit>,
}

impl LoadOptions {
    /// Options with these overrides and the default guards.
    pub fn with_overrides(overrides: &[(String, String)]) -> Self {
        Self {
            overrides: overrides.to_vec(),
            ..Default::default()
        }
    }
}

/// Loads a scene file; `overrides` replace `<default>` values (like Mitsuba's `-D name=value`).
pub fn load_file(path: &Path, overrides: &[(String, String)]) -> Result<Scene, LoadError> {
    load_file_with(path, &LoadOptions::with_overrides(overrides))
}

/// [`load_file`] with all the options.
pub fn load_file_with(path: &Path, opts: &LoadOptions) -> Result<Scene, LoadError> {
    let name = path.display().to_string();
    let text = read_scene_text(path, &name)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let base = if base.as_os_str().is_empty() {
        Path::new(".")
    } else {
        base
    };
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut scene = load_str_with(&text, &name, base, opts)?;
    scene.name = stem;
    Ok(scene)
}

/// The text of the scene file (or included file) at `path`, named `name` in messages: refused
/// if it is a folder, larger than [`MAX_SCENE_FILE_BYTES`], or not UTF-8 text (located where
/// the text stops being text).
pub(crate) fn read_scene_text(path: &Path, name: &str) -> Result<String, LoadError> {
    let io = |message: String| LoadError {
        file: name.to_string(),
        line: 0,
        col: 0,
        kind: ErrorKind::Io,
        message,
        also: Vec::new(),
    };
    let meta = std::fs::metadata(path).map_err(|e| io(format!("cannot read scene file: {e}")))?;
    if meta.is_dir() {
        return Err(io("is a folder, not a scene file".into()));
    }
    if meta.len() > MAX_SCENE_FILE_BYTES {
        return Err(LoadError {
            kind: ErrorKind::Limit,
            ..io(format!(
                "the scene file is {}; at most {} is read (meshes belong in OBJ files)",
                photon_core::render::budget::bytes(meta.len()),
                photon_core::render::budget::bytes(MAX_SCENE_FILE_BYTES)
            ))
        });
    }
    let bytes = std::fs::read(path).map_err(|e| io(format!("cannot read scene file: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let valid = e.utf8_error().valid_up_to();
        let before = String::from_utf8_lossy(&e.as_bytes()[..valid]).into_owned();
        let src = xml::Source::new(name, &before);
        src.error(
            valid,
            ErrorKind::Syntax,
            "not a text file: the bytes here are not UTF-8 (a scene file is XML text)",
        )
    })?;
    Ok(text)
}

/// Scene files larger than this are refused before they are read.
const MAX_SCENE_FILE_BYTES: u64 = 64 << 20;

/// Loads a scene from text; `name` is used in messages and `base_dir` resolves mesh file names.
pub fn load_str(
    text: &str,
    name: &str,
    base_dir: &Path,
    overrides: &[(String, String)],
) -> Result<Scene, LoadError> {
    load_str_with(
        text,
        name,
        base_dir,
        &LoadOptions::with_overrides(overrides),
    )
}

/// [`load_str`] with all the options.
pub fn load_str_with(
    text: &str,
    name: &str,
    base_dir: &Path,
    opts: &LoadOptions,
) -> Result<Scene, LoadError> {
    let src = xml::Source::new(name, text);
    let root = xml::parse(&src)?;
    build::build_scene(&src, root, base_dir, opts)
}
