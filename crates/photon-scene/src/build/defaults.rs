//! Stage 2: `<default>` values substituted for `$name` in attribute values (recursively,
//! with cycles and runaway expansion refused, each error located).

use super::*;

/// Stage 2 over the whole scene: every `<default>` (the first of a name wins), `overrides`
/// (`-D name=value`, taken literally) over them, then `$name` substituted in every attribute.
pub(super) fn apply_defaults(
    src: &Source,
    root: &mut Node,
    overrides: &[(String, String)],
) -> Result<(), LoadError> {
    // Stage 2: defaults. A default's value may itself use `$other` defaults (expanded here,
    // with cycles refused); `-D` overrides are taken literally and win.
    let mut vars: HashMap<String, String> = HashMap::new();
    let mut at: HashMap<String, usize> = HashMap::new();
    for c in &root.children {
        if c.tag == "default" {
            let (Some(n), Some(v)) = (c.attr("name"), c.attr("value")) else {
                return Err(src.error(
                    c.pos,
                    ErrorKind::Structure,
                    "<default> needs name and value attributes",
                ));
            };
            if !vars.contains_key(&n.value) {
                vars.insert(n.value.clone(), v.value.clone());
                at.insert(n.value.clone(), v.pos);
            }
        }
    }
    for (k, v) in overrides {
        vars.insert(k.clone(), v.clone());
        at.remove(k);
    }
    // In file order, so the same file always reports the same default of a cycle.
    let mut names: Vec<String> = at.keys().cloned().collect();
    names.sort_by_key(|n| at[n]);
    for name in names {
        let mut path = Vec::new();
        expand_default(src, &name, &mut vars, &at, &mut path)?;
    }
    substitute(src, root, &vars)?;
    Ok(())
}

/// Expands the `$other` references in default `name`'s value, depth first; `path` holds the
/// defaults being expanded, so a reference back into it is a cycle.
pub(super) fn expand_default(
    src: &Source,
    name: &str,
    vars: &mut HashMap<String, String>,
    at: &HashMap<String, usize>,
    path: &mut Vec<String>,
) -> Result<(), LoadError> {
    let Some(&pos) = at.get(name) else {
        return Ok(()); // An override: literal.
    };
    if !vars[name].contains('$') {
        return Ok(());
    }
    if let Some(i) = path.iter().position(|p| p == name) {
        let cycle: Vec<&str> = path[i..].iter().map(String::as_str).chain([name]).collect();
        return Err(src.error(
            pos,
            ErrorKind::Cycle,
            format!(
                "<default> '{name}' refers to itself: {} (allowed: defaults that use other defaults without a circle)",
                cycle.join(" → ")
            ),
        ));
    }
    path.push(name.to_string());
    let value = vars[name].clone();
    for r in references(&value) {
        if vars.contains_key(r) {
            expand_default(src, r, vars, at, path)?;
        }
    }
    path.pop();
    let mut node = Node {
        tag: "default".into(),
        attrs: vec![crate::xml::Attr {
            name: "value".into(),
            value,
            pos,
        }],
        children: Vec::new(),
        pos,
    };
    substitute(src, &mut node, vars)?;
    vars.insert(name.to_string(), node.attrs.remove(0).value);
    Ok(())
}

/// The `$name`s a value refers to.
fn references(value: &str) -> Vec<&str> {
    value
        .split('$')
        .skip(1)
        .map(|t| {
            let end = t
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(t.len());
            &t[..end]
        })
        .collect()
}

/// Replaces `$name` in every attribute value (defaults first-wins, overrides win over defaults).
pub(super) fn substitute(
    src: &Source,
    node: &mut Node,
    vars: &HashMap<String, String>,
) -> Result<(), LoadError> {
    for a in &mut node.attrs {
        if !a.value.contains('$') {
            continue;
        }
        let mut out = String::new();
        let mut rest = a.value.as_str();
        while let Some(i) = rest.find('$') {
            out.push_str(&rest[..i]);
            let tail = &rest[i + 1..];
            let end = tail
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(tail.len());
            let name = &tail[..end];
            match vars.get(name) {
                // Defaults that use defaults can grow exponentially ("$b$b", b = "$c$c", …):
                // stop before the text gets absurd, not after.
                Some(v) if out.len() + v.len() > MAX_ATTRIBUTE_LEN => {
                    return Err(src.error(
                        a.pos,
                        ErrorKind::Limit,
                        format!(
                            "substituting '${name}' makes this value longer than {MAX_ATTRIBUTE_LEN} characters"
                        ),
                    ));
                }
                Some(v) => out.push_str(v),
                None => {
                    let known = defined_names(vars);
                    return Err(src.error(
                        a.pos,
                        ErrorKind::Unresolved,
                        format!("'${name}' has no <default>; defined: {known}"),
                    ));
                }
            }
            rest = &tail[end..];
        }
        out.push_str(rest);
        a.value = out;
    }
    for c in &mut node.children {
        substitute(src, c, vars)?;
    }
    Ok(())
}
