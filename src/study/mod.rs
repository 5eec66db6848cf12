//! The study file: loading (YAML with line numbers), `--set` overrides, typed
//! deserialization, validation, and design expansion into seeded runs.
//!
//! The pipeline, and why it is in this order:
//!
//! 1. `load.rs` parses the YAML (saphyr, YAML 1.2) into a generic JSON tree and records
//!    the line of every key.
//! 2. `overrides.rs` applies `--set KEY=VALUE` on that tree, so an override is checked by
//!    exactly the same code as the file.
//! 3. `typed.rs` deserializes the tree into [`Study`] with `serde_path_to_error`, so a
//!    wrong type or unknown key names its key path, and through the line map its line.
//! 4. `validate.rs` (with `validate_scene.rs`, `validate_material.rs`) range-check every physical parameter and
//!    report all problems at once.
//! 5. `design.rs` expands `design` into [`RunSpec`]s and validates every run the same
//!    way; `seeds.rs` gives each run its seed.
//!
//! A study with a `design` is validated as a design at load time (its lists, keys and
//! distributions); its runs are validated by [`expand`], because the template's values
//! of the varied keys never run. A design may even supply keys the template lacks (a
//! sampled `material.cohesion`, a `material.density` given only in the grid): the typed
//! template then holds the first grid value, or the distribution's mean.

mod checker;
mod design;
mod error;
mod load;
mod overrides;
mod sampling;
pub mod schema;
pub mod seeds;
mod typed;
mod validate;
mod validate_material;
mod validate_scene;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_design;

use std::path::{Path, PathBuf};

pub use design::{MAX_RUNS, RunSpec, design_hash, expand};
pub use error::{Diagnostic, ErrorKind, Location, StudyError};
pub use load::LineMap;
pub use schema::*;
pub use seeds::run_seed;
pub use typed::SCENE_KINDS;

use error::{Placer, Problem, Source};

/// A study file as loaded: the typed study (validated when it has no design; a template
/// to [`expand`] when it has one, see the module docs), the JSON tree it came from with overrides applied, and
/// what is needed to report errors and to store the study with its results.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedStudy {
    pub study: Study,
    /// The document as JSON, overrides applied, design included.
    pub value: serde_json::Value,
    /// Key path → line of the file (not of overrides).
    pub lines: LineMap,
    /// The YAML text as read.
    pub source: String,
    /// The file's path (or the origin given to [`load_study_str`]).
    pub path: PathBuf,
    /// The `--set` arguments as given, in order.
    pub overrides: Vec<String>,
}

/// Reads, overrides, deserializes and validates a study file.
pub fn load_study(path: &Path, overrides: &[String]) -> Result<LoadedStudy, StudyError> {
    let origin = path.display().to_string();
    let source = std::fs::read_to_string(path).map_err(|e| {
        StudyError::single(ErrorKind::Io, &origin, Location::File, format!("cannot read the study file: {e}"))
    })?;
    load(source, path.to_path_buf(), overrides)
}

/// Like [`load_study`] for YAML text; `origin` names it in messages (and becomes `path`).
pub fn load_study_str(yaml: &str, origin: &str, overrides: &[String]) -> Result<LoadedStudy, StudyError> {
    load(yaml.to_string(), PathBuf::from(origin), overrides)
}

fn load(source: String, path: PathBuf, overrides: &[String]) -> Result<LoadedStudy, StudyError> {
    let origin = path.display().to_string();
    let (mut value, lines) = load::parse_yaml(&source)
        .map_err(|e| StudyError::single(ErrorKind::Syntax, &origin, Location::LineCol(e.line, e.col), e.message))?;
    if value.is_null() {
        return Err(StudyError::single(ErrorKind::Syntax, &origin, Location::File, "the study file is empty".into()));
    }

    let mut bad_overrides = Vec::new();
    let mut sources = Vec::new();
    for arg in overrides {
        let result = overrides::parse_override(arg).and_then(|o| {
            overrides::set_path(&mut value, &o.key, o.value)
                .map(|()| o.key.clone())
                .map_err(|m| (o.key.clone(), format!("cannot set {}: {m}", o.key)))
        });
        match result {
            Ok(key) => sources.push(Source { location: Location::Set(key.clone()), key }),
            Err((key, message)) => bad_overrides.push(Diagnostic {
                kind: ErrorKind::Override,
                origin: origin.clone(),
                location: Location::Set(key.clone()),
                key: Some(key),
                run_index: None,
                message,
            }),
        }
    }
    if !bad_overrides.is_empty() {
        return Err(StudyError::new(bad_overrides));
    }

    let mut placer = Placer { origin: &origin, lines: &lines, sources };
    let (template, filled) = design::fill_template(&value);
    for (key, entry) in filled {
        let location = placer.locate(&entry);
        placer.sources.push(Source { key, location });
    }
    let study = typed::to_study(&template).map_err(|p| placer.error(vec![p]))?;
    let problems: Vec<Problem> = match &study.design {
        None => validate::validate(&study),
        Some(d) => design::check_design(d),
    };
    if !problems.is_empty() {
        return Err(placer.error(problems));
    }
    Ok(LoadedStudy { study, value, lines, source, path, overrides: overrides.to_vec() })
}
