//! Where the files a scene names lie (meshes, included fragments): searched in the folders its
//! `<path value="…"/>` elements add, most recent first, then in the scene file's own folder;
//! unless the user allows it, each must lie inside that folder's tree, so a handed-out scene
//! cannot read the rest of a student's files. Symbolic links are followed before the check.

use crate::xml::Source;
use crate::{ErrorKind, LoadError};
use std::path::{Component, Path, PathBuf};

/// The folders a scene's file names are looked up in, and whether they may leave its tree.
pub struct Files<'a> {
    /// The scene file's folder.
    pub base_dir: &'a Path,
    /// Files may lie outside `base_dir`'s tree (`--allow-outside-paths`).
    pub allow_outside: bool,
    /// Search folders from `<path>`, relative to `base_dir` or absolute, most recent first.
    pub search: Vec<PathBuf>,
}

/// True if the relative name `file` climbs above its starting folder (`../x`, `a/../../x`).
pub fn escapes(file: &Path) -> bool {
    let mut depth = 0i32;
    for c in file.components() {
        match c {
            Component::Prefix(_) | Component::RootDir => return true,
            Component::CurDir => {}
            Component::ParentDir => {
                depth -= 1;
                if depth < 0 {
                    return true;
                }
            }
            Component::Normal(_) => depth += 1,
        }
    }
    false
}

impl Files<'_> {
    /// The scene folder's real path (where the outside check measures from).
    pub fn root(&self) -> PathBuf {
        self.base_dir
            .canonicalize()
            .unwrap_or_else(|_| self.base_dir.to_path_buf())
    }

    /// The error for `file` (a `what`: "mesh file", …), named at `pos`, lying outside the tree.
    fn outside(&self, src: &Source, pos: usize, what: &str, file: &str) -> LoadError {
        let root = self.root();
        let msg = format!(
            "{what} '{file}' lies outside the scene's folder ({}); a scene may only read files in its own folder tree unless you pass --allow-outside-paths",
            root.display()
        );
        src.error(pos, ErrorKind::OutsidePath, msg)
    }

    /// True if the name `name`, as written, leaves the scene's tree.
    fn leaves(&self, name: &Path) -> bool {
        if name.is_absolute() {
            !name.starts_with(self.root())
        } else {
            escapes(name)
        }
    }

    /// Checks a `<path value="…"/>` search folder at `pos` before it is used.
    pub fn check_search_folder(
        &self,
        src: &Source,
        folder: &str,
        pos: usize,
    ) -> Result<(), LoadError> {
        if !self.allow_outside && self.leaves(Path::new(folder)) {
            return Err(self.outside(src, pos, "search folder", folder));
        }
        Ok(())
    }

    /// Where the `what` named `file` at `pos` lies: the first search folder that has it, else
    /// the scene's folder.
    pub fn resolve(
        &self,
        src: &Source,
        file: &str,
        pos: usize,
        what: &str,
    ) -> Result<PathBuf, LoadError> {
        // First by the name alone, so a file that does not exist is refused as outside too (the
        // answer must not tell a handed-out scene which of the student's files exist).
        let name = Path::new(file);
        if !self.allow_outside && self.leaves(name) {
            return Err(self.outside(src, pos, what, file));
        }
        let found = self
            .search
            .iter()
            .map(|dir| self.base_dir.join(dir).join(name))
            .find(|p| p.exists());
        let path = found.unwrap_or_else(|| self.base_dir.join(name));
        let real = path.canonicalize().map_err(|e| {
            let msg = format!("cannot read {what} '{}': {e}", path.display());
            src.error(pos, ErrorKind::Io, msg)
        })?;
        // Then where it really is: a symbolic link inside may point outside.
        if !self.allow_outside && !real.starts_with(self.root()) {
            return Err(self.outside(src, pos, what, file));
        }
        Ok(real)
    }
}
