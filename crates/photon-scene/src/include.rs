//! Stage 1b: `<include filename="…"/>` and `<path value="…"/>` at scene level, as Mitsuba 3
//! reads them. A `<path>` adds a folder file names are searched in (most recent first, before
//! the scene's own folder); an `<include>` puts the children of another file's `<scene>` in
//! its place, so its defaults, BSDFs and shapes are the scene's own. An included file's errors
//! name that file and its line; file names in it resolve as the main file's do.

use crate::files::Files;
use crate::xml::{Included, Node, Source, parse};
use crate::{ErrorKind, LoadError};
use std::path::PathBuf;

/// The deepest chain of files including each other.
const MAX_INCLUDE_DEPTH: usize = 16;

/// Adds `offset` to the position of `n`, its attributes and everything inside it.
fn shift(n: &mut Node, offset: usize) {
    n.pos += offset;
    for a in &mut n.attrs {
        a.pos += offset;
    }
    for c in &mut n.children {
        shift(c, offset);
    }
}

/// The value of attribute `name` of `n`, the only attribute it may have, and its position.
fn only_attr(src: &Source, n: &Node, name: &str) -> Result<(String, usize), LoadError> {
    crate::props::check_attrs(src, n, &[name])?;
    let a = n.attr(name).ok_or_else(|| {
        let msg = format!("<{}> needs a {name} attribute", n.tag);
        src.error(n.pos, ErrorKind::Structure, msg)
    })?;
    Ok((a.value.clone(), a.pos))
}

/// Replaces every `<include>` among `root`'s children by the children of the file it names
/// (and theirs, recursively), and takes every `<path>` into `files`. `chain` is the files
/// being included, outermost first, to refuse a file that includes itself.
pub fn expand(
    src: &Source,
    root: &mut Node,
    files: &mut Files,
    chain: &mut Vec<PathBuf>,
) -> Result<(), LoadError> {
    let mut children = Vec::with_capacity(root.children.len());
    for c in std::mem::take(&mut root.children) {
        match c.tag.as_str() {
            "path" => {
                let (folder, pos) = only_attr(src, &c, "value")?;
                files.check_search_folder(src, &folder, pos)?;
                files.search.insert(0, PathBuf::from(folder));
            }
            "include" => children.extend(include(src, &c, files, chain)?),
            _ => children.push(c),
        }
    }
    root.children = children;
    Ok(())
}

/// The children of the `<scene>` of the file `<include>` element `n` names, expanded.
fn include(
    src: &Source,
    n: &Node,
    files: &mut Files,
    chain: &mut Vec<PathBuf>,
) -> Result<Vec<Node>, LoadError> {
    let (file, pos) = only_attr(src, n, "filename")?;
    let path = files.resolve(src, &file, pos, "include file")?;
    if chain.contains(&path) {
        let msg = format!("'{file}' includes itself (through {} files)", chain.len());
        return Err(src.error(pos, ErrorKind::Cycle, msg));
    }
    if chain.len() >= MAX_INCLUDE_DEPTH {
        let msg = format!("includes nested deeper than {MAX_INCLUDE_DEPTH} files");
        return Err(src.error(pos, ErrorKind::Limit, msg));
    }
    // Named as the scene's own files are: from the scene's folder where it lies inside it.
    let inside = path
        .strip_prefix(files.root())
        .ok()
        .map(|rel| files.base_dir.join(rel));
    let name = inside.as_deref().unwrap_or(&path).display().to_string();
    let text = crate::read_scene_text(&path, &name)?;
    let mut root = parse(&Source::new(&name, &text))?;
    if root.tag != "scene" {
        let own = Source::new(&name, &text);
        let msg = format!(
            "an included file's root must be <scene>, not <{}>",
            root.tag
        );
        return Err(own.error(root.pos, ErrorKind::Structure, msg));
    }
    let base = src.next_base();
    shift(&mut root, base);
    src.included
        .borrow_mut()
        .push(Included { name, text, base });
    chain.push(path);
    let expanded = expand(src, &mut root, files, chain);
    chain.pop();
    expanded?;
    Ok(root.children)
}
