//! Stage 1: XML to a tree of nodes that remember where they came from.

use crate::{ErrorKind, LoadError};
use quick_xml::events::{BytesStart, Event};
use quick_xml::reader::Reader;

/// An attribute with its byte offset in the source.
#[derive(Clone, Debug)]
pub struct Attr {
    pub name: String,
    pub value: String,
    pub pos: usize,
}

/// An element with its attributes, children and byte offset of its `<`.
#[derive(Clone, Debug)]
pub struct Node {
    pub tag: String,
    pub attrs: Vec<Attr>,
    pub children: Vec<Node>,
    pub pos: usize,
}

impl Node {
    pub fn attr(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|a| a.name == name)
    }
}

/// Source text and its name, for turning offsets into `file:line:col`.
pub struct Source<'a> {
    pub name: &'a str,
    pub text: &'a str,
    /// The files `<include>`d into it, each with the offset its positions start at: past the
    /// end of `text` and of every file included before, so one position names one place in
    /// one file wherever the node came from.
    pub included: std::cell::RefCell<Vec<Included>>,
}

/// A file included into a [`Source`].
pub struct Included {
    /// Its name, as messages show it.
    pub name: String,
    /// Its text.
    pub text: String,
    /// The position its first byte has.
    pub base: usize,
}

/// Line and 1-based column of byte `pos` of `text`.
fn line_col(text: &str, pos: usize) -> (usize, usize) {
    let mut pos = pos.min(text.len());
    // A position from the XML reader may fall inside a multi-byte character.
    while !text.is_char_boundary(pos) {
        pos -= 1;
    }
    let before = &text[..pos];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

impl<'a> Source<'a> {
    /// The source `text`, named `name` in messages, with nothing included yet.
    pub fn new(name: &'a str, text: &'a str) -> Self {
        Source {
            name,
            text,
            included: Default::default(),
        }
    }

    /// The position the next included file starts at.
    pub fn next_base(&self) -> usize {
        let included = self.included.borrow();
        included
            .last()
            .map_or(self.text.len(), |i| i.base + i.text.len())
            + 1
    }

    /// The file, line and column of position `pos` (in this text or a file included into it).
    pub fn locate(&self, pos: usize) -> (String, usize, usize) {
        let included = self.included.borrow();
        let inside = included.iter().rev().find(|i| pos >= i.base);
        let (name, (line, col)) = match inside {
            Some(i) if pos > self.text.len() => (i.name.as_str(), line_col(&i.text, pos - i.base)),
            _ => (self.name, line_col(self.text, pos)),
        };
        (name.to_string(), line, col)
    }

    pub fn error(&self, pos: usize, kind: ErrorKind, msg: impl Into<String>) -> LoadError {
        let (name, line, col) = self.locate(pos);
        LoadError::at(&name, (line, col), kind, msg.into())
    }
}

fn node_from(src: &Source, e: &BytesStart, start: usize, end: usize) -> Result<Node, LoadError> {
    let tag = String::from_utf8_lossy(e.name().as_ref()).into_owned();
    // The reader's positions and ours (the `<` found after the previous event) agree for every
    // well-formed tag; for anything else an empty slice only loses attribute columns.
    let raw = src.text.get(start..end.min(src.text.len())).unwrap_or("");
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| {
            src.error(
                start,
                ErrorKind::Syntax,
                format!("malformed attribute in <{tag}>: {err}"),
            )
        })?;
        let name = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value = a
            .normalized_value(quick_xml::XmlVersion::Implicit1_0)
            .map_err(|err| {
                src.error(
                    start,
                    ErrorKind::Syntax,
                    format!("bad value of attribute '{name}' in <{tag}>: {err}"),
                )
            })?
            .into_owned();
        let pos = start + raw.find(&format!("{name}=")).unwrap_or(0);
        if attrs.iter().any(|x: &Attr| x.name == name) {
            return Err(src.error(
                pos,
                ErrorKind::Syntax,
                format!("attribute '{name}' given twice in <{tag}>"),
            ));
        }
        attrs.push(Attr { name, value, pos });
    }
    Ok(Node {
        tag,
        attrs,
        children: Vec::new(),
        pos: start,
    })
}

/// The deepest element nesting accepted.
const MAX_DEPTH: usize = 64;

/// Parses the whole document; returns the root element.
pub fn parse(src: &Source) -> Result<Node, LoadError> {
    let mut reader = Reader::from_str(src.text);
    reader.config_mut().trim_text(true);
    let mut stack: Vec<Node> = Vec::new();
    let mut root: Option<Node> = None;
    loop {
        let before = reader.buffer_position() as usize;
        let ev = reader.read_event().map_err(|e| {
            src.error(
                reader.error_position() as usize,
                ErrorKind::Syntax,
                format!("XML syntax error: {e}"),
            )
        })?;
        let after = reader.buffer_position() as usize;
        let start = before
            + src
                .text
                .get(before..)
                .and_then(|t| t.find('<'))
                .unwrap_or(0);
        match ev {
            Event::Start(e) => {
                // Scene files nest a few levels; a deep pile is an attack or an accident, and
                // every later stage walks the tree recursively.
                if stack.len() >= MAX_DEPTH {
                    return Err(src.error(
                        start,
                        ErrorKind::Limit,
                        format!("elements nested deeper than {MAX_DEPTH} levels"),
                    ));
                }
                stack.push(node_from(src, &e, start, after)?)
            }
            Event::Empty(e) => {
                let node = node_from(src, &e, start, after)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(node),
                    None if root.is_none() => root = Some(node),
                    None => {
                        return Err(src.error(
                            start,
                            ErrorKind::Syntax,
                            "more than one root element",
                        ));
                    }
                }
            }
            Event::End(_) => {
                let node = stack.pop().ok_or_else(|| {
                    src.error(
                        start,
                        ErrorKind::Syntax,
                        "closing tag without an opening tag",
                    )
                })?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(node),
                    None if root.is_none() => root = Some(node),
                    None => {
                        return Err(src.error(
                            start,
                            ErrorKind::Syntax,
                            "more than one root element",
                        ));
                    }
                }
            }
            Event::Text(t) => {
                let s = String::from_utf8_lossy(&t).trim().to_string();
                if !s.is_empty() {
                    return Err(src.error(
                        before
                            + src
                                .text
                                .get(before..)
                                .and_then(|t| t.find(|c: char| !c.is_whitespace()))
                                .unwrap_or(0),
                        ErrorKind::Syntax,
                        format!(
                            "unexpected text '{}': scene files hold only elements",
                            s.chars().take(20).collect::<String>()
                        ),
                    ));
                }
            }
            Event::CData(_) => {
                return Err(src.error(start, ErrorKind::Syntax, "unexpected CDATA section"));
            }
            Event::Eof => break,
            Event::Comment(_) | Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
            Event::GeneralRef(_) => {
                return Err(src.error(
                    start,
                    ErrorKind::Syntax,
                    "unexpected entity reference outside an attribute",
                ));
            }
        }
    }
    if let Some(open) = stack.last() {
        return Err(src.error(
            open.pos,
            ErrorKind::Syntax,
            format!("<{}> is never closed", open.tag),
        ));
    }
    root.ok_or_else(|| {
        src.error(
            0,
            ErrorKind::Syntax,
            "empty document: expected <scene version=\"3.0.0\">",
        )
    })
}
