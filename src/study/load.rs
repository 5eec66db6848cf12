//! YAML text → `serde_json::Value` plus a [`LineMap`].
//!
//! The study is parsed with `saphyr` (YAML 1.2, maintained; `serde_yaml` is deprecated)
//! into `MarkedYaml` nodes, which carry their source spans. We convert those nodes into a
//! plain JSON value, because overrides and design parameters are applied on a generic
//! tree before typed deserialization, and record the line of every key on the way, so
//! that later errors (types, ranges, design runs) can name the line.
//!
//! Scalars follow the YAML 1.2 core schema: `2000` is an integer, `1.0e8`, `2.5e6` and
//! `1e8` are floats, `true`/`null` what they say, and anything quoted a string.
//! `.inf` and `.nan` are rejected: no physical parameter of a study may be infinite.

use std::collections::BTreeMap;

use saphyr::{LoadableYamlNode, MarkedYaml, Scalar, YamlData};
use serde_json::{Map, Number, Value};

/// Dotted key path (`material.density`, `design.grid.material.density`,
/// `scene.polygon[2]`) → 1-based line of the key (of the item, for sequence items).
///
/// Paths use the same spelling as `serde_path_to_error`: `.` between map keys and `[i]`
/// for sequence items, so a deserialization error's path can be looked up directly.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LineMap {
    lines: BTreeMap<String, usize>,
}

impl LineMap {
    /// The line of exactly this key, if the file has it.
    pub fn get(&self, path: &str) -> Option<usize> {
        self.lines.get(path).copied()
    }

    /// The line of this key or, failing that, of its nearest enclosing key that the file
    /// has (a missing key is reported at its parent's line).
    pub fn nearest(&self, path: &str) -> Option<usize> {
        let mut cur = Some(path);
        while let Some(p) = cur {
            if let Some(l) = self.get(p) {
                return Some(l);
            }
            cur = parent_path(p);
        }
        None
    }

    /// All recorded keys and lines, in key order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, usize)> {
        self.lines.iter().map(|(k, v)| (k.as_str(), *v))
    }

    pub fn len(&self) -> usize {
        self.lines.len()
    }

    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }
}

/// A YAML problem: where (1-based line, 1-based column) and what.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct YamlError {
    pub line: usize,
    pub col: usize,
    pub message: String,
}

/// The enclosing key of a path: `a.b[2].c` → `a.b[2]` → `a.b` → `a` → ``.
pub(crate) fn parent_path(path: &str) -> Option<&str> {
    if path.is_empty() {
        return None;
    }
    Some(path.rfind(['.', '[']).map_or("", |i| &path[..i]))
}

/// Parses one YAML document into a JSON value and the lines of its keys.
///
/// An empty text gives `Value::Null`; more than one document is an error (a study is
/// one document, and a second one would be silently ignored otherwise).
pub(crate) fn parse_yaml(text: &str) -> Result<(Value, LineMap), YamlError> {
    let docs = MarkedYaml::load_from_str(text).map_err(|e| {
        let (line, col) = (e.marker().line(), e.marker().col() + 1);
        // saphyr refuses a repeated key itself, with a message that does not say which.
        let message = match e.info() {
            "duplicated key in mapping" => match duplicate_key_path(text, line, col) {
                Some(path) => format!("duplicate key {path}: a key may appear only once in a mapping"),
                None => "duplicate key: a key may appear only once in a mapping".to_string(),
            },
            info => format!("YAML syntax error: {info}"),
        };
        YamlError { line, col, message }
    })?;
    let mut lines = LineMap::default();
    let value = match docs.as_slice() {
        [] => Value::Null,
        [doc] => convert(doc, "", &mut lines)?,
        [_, second, ..] => {
            return Err(YamlError {
                line: second.span.start.line(),
                col: second.span.start.col() + 1,
                message: "a study file holds exactly one YAML document; found another".into(),
            });
        }
    };
    Ok((value, lines))
}

/// The key that starts at `line`:`col` (1-based) of `text`, with the keys of the
/// block mappings that enclose it (found by indentation), e.g. `material.cohesion`.
/// Only the key itself when it sits in a flow mapping (`{a: 1, a: 2}`) or a sequence.
fn duplicate_key_path(text: &str, line: usize, col: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let here = lines.get(line.checked_sub(1)?)?;
    let rest: String = here.chars().skip(col.checked_sub(1)?).collect();
    let (key, _) = key_at_start(&rest)?;
    let mut path = vec![key];
    let mut indent = here.chars().take_while(|c| *c == ' ').count();
    if indent + 1 == col {
        for above in lines[..line - 1].iter().rev() {
            if indent == 0 {
                break;
            }
            let trimmed = above.trim_start_matches(' ');
            let ind = above.len() - trimmed.len();
            if trimmed.is_empty() || trimmed.starts_with('#') || ind >= indent {
                continue;
            }
            // Only a `key:` line that opens a block mapping encloses the key.
            match key_at_start(trimmed) {
                Some((k, value)) if value.is_empty() || value.starts_with('#') => {
                    path.push(k);
                    indent = ind;
                }
                _ => break,
            }
        }
    }
    path.reverse();
    Some(path.join("."))
}

/// A mapping key at the start of `s` (plain or quoted) and what follows its `:`,
/// trimmed.
fn key_at_start(s: &str) -> Option<(String, &str)> {
    let (key, after) = match s.chars().next()? {
        q @ ('"' | '\'') => {
            let end = s[1..].find(q)? + 1;
            (&s[1..end], s[end + 1..].trim_start())
        }
        _ => {
            let end = s.find(':')?;
            (s[..end].trim_end(), &s[end..])
        }
    };
    let value = after.strip_prefix(':')?.trim_start();
    (!key.is_empty() && !key.starts_with(['-', '{', '[', '#'])).then(|| (key.to_string(), value))
}

fn node_error(node: &MarkedYaml, message: String) -> YamlError {
    YamlError { line: node.span.start.line(), col: node.span.start.col() + 1, message }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() { key.to_string() } else { format!("{path}.{key}") }
}

fn convert(node: &MarkedYaml, path: &str, lines: &mut LineMap) -> Result<Value, YamlError> {
    let what = if path.is_empty() { "the document" } else { path };
    match &node.data {
        YamlData::Value(s) => scalar(s).map_err(|m| node_error(node, format!("{what}: {m}"))),
        YamlData::Sequence(items) => {
            let mut out = Vec::with_capacity(items.len());
            for (i, item) in items.iter().enumerate() {
                let p = format!("{path}[{i}]");
                lines.lines.insert(p.clone(), item.span.start.line());
                out.push(convert(item, &p, lines)?);
            }
            Ok(Value::Array(out))
        }
        YamlData::Mapping(map) => {
            let mut out = Map::new();
            for (k, v) in map.iter() {
                let key = key_string(k)?;
                let p = join(path, &key);
                if out.contains_key(&key) {
                    return Err(node_error(k, format!("duplicate key {p}")));
                }
                lines.lines.insert(p.clone(), k.span.start.line());
                let value = convert(v, &p, lines)?;
                out.insert(key, value);
            }
            Ok(Value::Object(out))
        }
        YamlData::Tagged(tag, _) => {
            Err(node_error(node, format!("{what}: YAML tag {tag} is not supported in a study")))
        }
        YamlData::Alias(_) | YamlData::BadValue | YamlData::Representation(..) => {
            Err(node_error(node, format!("{what}: invalid value (a tag that does not fit it, or an unknown alias)")))
        }
    }
}

/// A mapping key as text. Plain scalars are keys by their text (`1: x` is key "1").
fn key_string(k: &MarkedYaml) -> Result<String, YamlError> {
    match &k.data {
        YamlData::Value(Scalar::String(s)) => Ok(s.to_string()),
        YamlData::Value(Scalar::Integer(i)) => Ok(i.to_string()),
        YamlData::Value(Scalar::Boolean(b)) => Ok(b.to_string()),
        YamlData::Value(Scalar::FloatingPoint(f)) => Ok(f.to_string()),
        _ => Err(node_error(k, "mapping keys must be plain words such as `density`".into())),
    }
}

fn scalar(s: &Scalar) -> Result<Value, String> {
    Ok(match s {
        Scalar::Null => Value::Null,
        Scalar::Boolean(b) => Value::Bool(*b),
        Scalar::Integer(i) => Value::Number((*i).into()),
        Scalar::FloatingPoint(f) => match Number::from_f64(f.into_inner()) {
            Some(n) => Value::Number(n),
            None => return Err(format!("{} is not a finite number", f.into_inner())),
        },
        Scalar::String(s) => Value::String(s.to_string()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_their_yaml_type() {
        let (v, _) = parse_yaml("a: 1.0e8\nb: 2.5e6\nc: 2000\nd: 1e8\ne: '12'\nf: -3\n").unwrap();
        assert!(v["a"].is_f64() && v["a"].as_f64() == Some(1.0e8));
        assert!(v["b"].is_f64() && v["b"].as_f64() == Some(2.5e6));
        assert!(v["c"].is_i64() && v["c"].as_i64() == Some(2000));
        assert!(v["d"].is_f64() && v["d"].as_f64() == Some(1.0e8));
        assert_eq!(v["e"], Value::String("12".into()));
        assert_eq!(v["f"].as_i64(), Some(-3));
    }

    #[test]
    fn lines_of_nested_keys_and_items() {
        let text = "name: x\nmaterial:\n  model: elastic\n\n  density: 2000\nscene:\n  polygon:\n    - [0, 0]\n    - [1, 0]\ndesign:\n  grid: {material.density: [1, 2]}\n";
        let (_, lines) = parse_yaml(text).unwrap();
        assert_eq!(lines.get("name"), Some(1));
        assert_eq!(lines.get("material"), Some(2));
        assert_eq!(lines.get("material.density"), Some(5));
        assert_eq!(lines.get("scene.polygon[1]"), Some(9));
        assert_eq!(lines.get("design.grid.material.density"), Some(11));
        assert_eq!(lines.nearest("material.youngs_modulus"), Some(2));
        assert_eq!(lines.nearest("gravity"), None);
    }

    #[test]
    fn duplicate_keys_are_named_with_their_path() {
        let text =
            "name: x\nmaterial:\n  model: elastic\n  # a comment\n\n  density: 1\n  nested:\n    k: 1\n  density: 2\n";
        let e = parse_yaml(text).unwrap_err();
        assert_eq!(
            (e.line, e.message.as_str()),
            (9, "duplicate key material.density: a key may appear only once in a mapping")
        );
        let e = parse_yaml("a:\n  b:\n    c: 1\n    \"c\": 2\n").unwrap_err();
        assert!(e.message.starts_with("duplicate key a.b.c:"), "{e:?}");
        let e = parse_yaml("gravity: 1\ngravity: 2\n").unwrap_err();
        assert!(e.message.starts_with("duplicate key gravity:"), "{e:?}");
        // A flow mapping: the key alone.
        let e = parse_yaml("a: {x: 1, x: 2}\n").unwrap_err();
        assert!(e.message.starts_with("duplicate key x:") || e.message.starts_with("duplicate key a.x:"), "{e:?}");
    }

    #[test]
    fn syntax_errors_and_duplicates_have_lines() {
        let e = parse_yaml("a: 1\nb: [1, 2\nc: 3\n").unwrap_err();
        assert!(e.message.starts_with("YAML syntax error"), "{e:?}");
        assert!(e.line >= 2, "{e:?}");
        let e = parse_yaml("a: 1\nb:\n  c: 1\n  c: 2\n").unwrap_err();
        assert_eq!(e.line, 4, "{e:?}");
        assert!(e.message.starts_with("duplicate key b.c:"), "{e:?}");
        let e = parse_yaml("a: 1\n---\nb: 2\n").unwrap_err();
        assert!(e.message.contains("exactly one YAML document"), "{e:?}");
        let e = parse_yaml("a:\n  b: .inf\n").unwrap_err();
        assert_eq!((e.line, e.message.as_str()), (2, "a.b: inf is not a finite number"));
        let e = parse_yaml("a: !!int abc\n").unwrap_err();
        assert!(e.message.contains("a: invalid value"), "{e:?}");
        let e = parse_yaml("a: !custom [1]\n").unwrap_err();
        assert!(e.message.contains("tag !custom is not supported"), "{e:?}");
    }
}
