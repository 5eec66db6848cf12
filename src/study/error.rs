//! Errors of loading, overriding, validating and expanding a study.
//!
//! Every problem becomes a [`Diagnostic`] that says where it comes from (the file and
//! line, or the `--set` key that introduced the value) and what is wrong, with the key
//! path, the value and the allowed range in the message. A [`StudyError`] holds one or
//! more diagnostics so that validation can report every bad key at once instead of
//! making the user fix them one run at a time.

use std::fmt;

use crate::study::load::{LineMap, parent_path};

/// What kind of problem a diagnostic reports; lets callers (exit codes, tests) tell a
/// missing file from a bad value without parsing the message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The study file could not be read.
    Io,
    /// The text is not valid YAML (or uses YAML features the study does not accept).
    Syntax,
    /// A `--set` argument is malformed or cannot be applied.
    Override,
    /// A key is unknown, missing, or has the wrong type.
    Schema,
    /// A value is out of its allowed range or inconsistent with another key.
    Range,
    /// The `design` section is malformed or expands to an invalid run.
    Design,
}

/// Where a problem comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Location {
    /// No better place than the file as a whole (e.g. a missing top-level key).
    File,
    /// A 1-based line of the study file.
    Line(usize),
    /// A 1-based line and column (YAML syntax errors).
    LineCol(usize, usize),
    /// The value was given on the command line with `--set KEY=...`.
    Set(String),
}

/// One problem, with everything needed to print it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    pub kind: ErrorKind,
    /// The study file's path (or the origin given to `load_study_str`).
    pub origin: String,
    pub location: Location,
    /// The dotted key path the problem is about, when there is one.
    pub key: Option<String>,
    /// The design run the problem was found in, when it is specific to one.
    pub run_index: Option<u64>,
    /// The message proper: key, value and allowed range.
    pub message: String,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.location {
            Location::File => write!(f, "{}: ", self.origin)?,
            Location::Line(l) => write!(f, "{}:{l}: ", self.origin)?,
            Location::LineCol(l, c) => write!(f, "{}:{l}:{c}: ", self.origin)?,
            Location::Set(k) => write!(f, "{}: --set {k}: ", self.origin)?,
        }
        f.write_str(&self.message)
    }
}

/// A study that cannot be loaded, overridden, validated or expanded. `Display` is the
/// whole user-facing message: one line per problem.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StudyError {
    diagnostics: Vec<Diagnostic>,
}

impl StudyError {
    pub(crate) fn new(diagnostics: Vec<Diagnostic>) -> Self {
        debug_assert!(!diagnostics.is_empty());
        StudyError { diagnostics }
    }

    pub(crate) fn single(kind: ErrorKind, origin: &str, location: Location, msg: String) -> Self {
        StudyError::new(vec![Diagnostic {
            kind,
            origin: origin.to_string(),
            location,
            key: None,
            run_index: None,
            message: msg,
        }])
    }

    /// Every problem found, in file order where that is known.
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }

    /// The kind of the first problem.
    pub fn kind(&self) -> ErrorKind {
        self.diagnostics[0].kind
    }
}

impl fmt::Display for StudyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.diagnostics.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{d}")?;
        }
        Ok(())
    }
}

impl std::error::Error for StudyError {}

/// A problem before it is placed: the key path it is about and the full message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Problem {
    pub kind: ErrorKind,
    pub path: String,
    pub message: String,
}

impl Problem {
    pub fn new(kind: ErrorKind, path: impl Into<String>, message: impl Into<String>) -> Self {
        Problem { kind, path: path.into(), message: message.into() }
    }
}

/// Whether `path` is `key` or lies inside it (`material.density` is inside `material`,
/// `monitors[0].at` inside `monitors`, but `materials` is not inside `material`).
pub(crate) fn is_within(path: &str, key: &str) -> bool {
    key.is_empty() || path == key || (path.starts_with(key) && matches!(path.as_bytes()[key.len()], b'.' | b'['))
}

/// A value that did not come from the file's own text: a `--set` override or a design
/// parameter. A problem inside such a key is reported where the value was written.
#[derive(Debug, Clone)]
pub(crate) struct Source {
    /// The dotted key the value was written to.
    pub key: String,
    pub location: Location,
}

/// Places problems: finds the line or `--set` that a key path comes from.
pub(crate) struct Placer<'a> {
    pub origin: &'a str,
    pub lines: &'a LineMap,
    /// Later entries win (a later `--set` replaces an earlier one).
    pub sources: Vec<Source>,
}

impl Placer<'_> {
    /// Where the value at `path` was written.
    ///
    /// A key set from outside the file (or a key inside one) is reported there. Otherwise
    /// the nearest enclosing key that the file has gives the line, unless an override
    /// created a deeper part of the path (e.g. `--set fissures.count=5` made the whole
    /// `fissures` section, so a key missing from it is that override's fault).
    pub fn locate(&self, path: &str) -> Location {
        if let Some(s) = self.sources.iter().rev().find(|s| is_within(path, &s.key)) {
            return s.location.clone();
        }
        let mut cur = Some(path);
        while let Some(p) = cur {
            if p.is_empty() {
                break;
            }
            if let Some(line) = self.lines.get(p) {
                return Location::Line(line);
            }
            if let Some(s) = self.sources.iter().rev().find(|s| is_within(&s.key, p)) {
                return s.location.clone();
            }
            cur = parent_path(p);
        }
        Location::File
    }

    pub fn place(&self, p: Problem, run_index: Option<u64>, prefix: &str) -> Diagnostic {
        Diagnostic {
            kind: p.kind,
            origin: self.origin.to_string(),
            location: self.locate(&p.path),
            key: (!p.path.is_empty()).then(|| p.path.clone()),
            run_index,
            message: format!("{prefix}{}", p.message),
        }
    }

    /// All problems as one error, sorted by where they are (file lines first, in order).
    pub fn error(&self, problems: Vec<Problem>) -> StudyError {
        self.error_in_run(problems, None, "")
    }

    pub fn error_in_run(&self, problems: Vec<Problem>, run: Option<u64>, prefix: &str) -> StudyError {
        let mut diags: Vec<Diagnostic> = problems.into_iter().map(|p| self.place(p, run, prefix)).collect();
        diags.sort_by_key(|d| match &d.location {
            Location::Line(l) | Location::LineCol(l, _) => (1, *l),
            Location::Set(_) => (2, 0),
            Location::File => (0, 0),
        });
        StudyError::new(diags)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn within_and_parent() {
        assert!(is_within("material.density", "material"));
        assert!(is_within("monitors[0].at", "monitors"));
        assert!(!is_within("materials", "material"));
        assert!(is_within("anything", ""));
        assert_eq!(parent_path("a.b[2].c"), Some("a.b[2]"));
        assert_eq!(parent_path("a.b[2]"), Some("a.b"));
        assert_eq!(parent_path("a"), Some(""));
        assert_eq!(parent_path(""), None);
    }
}
