//! JSON tree → typed [`Study`], with key paths in every error.
//!
//! `serde_path_to_error` records where deserialization failed. Two serde features would
//! lose that path: internally tagged enums (`scene` with `kind`) buffer their content
//! untracked, and untagged enums (`Dist`, `Monitor`) only say "did not match any
//! variant". So `scene` is deserialized here by reading `scene.kind` first and then the
//! matching variant struct with path tracking, and `Dist`/`Monitor` have hand-written
//! `Deserialize` impls in `schema.rs` with messages that list their forms.
//!
//! serde's own messages are reworded so that they name the whole key path, in the
//! user's terms ("unknown key material.densty; did you mean density?").

use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::study::error::{ErrorKind, Problem};
use crate::study::overrides::describe;
use crate::study::schema::{ColumnScene, PlateScene, SlopeScene, SpecimenScene, Study};

/// The scene kinds, as written in `scene.kind`.
pub const SCENE_KINDS: [&str; 4] = ["column", "plate", "specimen", "slope"];

/// Deserializes a study (template or resolved run) from its JSON tree.
pub(crate) fn to_study(value: &Value) -> Result<Study, Problem> {
    if !value.is_object() {
        return Err(Problem::new(
            ErrorKind::Schema,
            "",
            format!(
                "a study is a mapping of keys (name, seed, scene, material, gravity, ...), not {}",
                describe(value)
            ),
        ));
    }
    if let Some(scene) = value.get("scene") {
        check_scene(scene)?;
    }
    serde_path_to_error::deserialize::<_, Study>(value).map_err(|e| from_serde(&e, ""))
}

/// Checks `scene` with path tracking; the derived (internally tagged) deserializer then
/// accepts exactly what passes here.
fn check_scene(scene: &Value) -> Result<(), Problem> {
    let kinds = SCENE_KINDS.join(", ");
    let Value::Object(map) = scene else {
        return Err(Problem::new(
            ErrorKind::Schema,
            "scene",
            format!("scene must be a mapping with `kind: {kinds}` and its keys, not {}", describe(scene)),
        ));
    };
    let kind = match map.get("kind") {
        None => {
            return Err(Problem::new(
                ErrorKind::Schema,
                "scene.kind",
                format!("scene.kind is required: one of {kinds}"),
            ));
        }
        Some(Value::String(k)) if SCENE_KINDS.contains(&k.as_str()) => k.as_str(),
        Some(other) => {
            return Err(Problem::new(
                ErrorKind::Schema,
                "scene.kind",
                format!("scene.kind = {other} is not a scene kind: one of {kinds}"),
            ));
        }
    };
    let mut rest = map.clone();
    rest.remove("kind");
    let rest = Value::Object(rest);
    match kind {
        "column" => track::<ColumnScene>(&rest, "scene").map(drop),
        "plate" => track::<PlateScene>(&rest, "scene").map(drop),
        "specimen" => track::<SpecimenScene>(&rest, "scene").map(drop),
        _ => track::<SlopeScene>(&rest, "scene").map(drop),
    }
    .map_err(|mut p| {
        p.message = format!("{p} (scene kind {kind})", p = p.message);
        p
    })
}

fn track<T: DeserializeOwned>(v: &Value, prefix: &str) -> Result<T, Problem> {
    serde_path_to_error::deserialize::<_, T>(v).map_err(|e| from_serde(&e, prefix))
}

/// The dotted path of a serde error, in `LineMap` spelling.
fn path_string(path: &serde_path_to_error::Path, prefix: &str) -> String {
    use serde_path_to_error::Segment;
    let mut out = prefix.to_string();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Unknown => {}
        }
    }
    out
}

/// Rewords a serde error so that it names the full key path.
pub(crate) fn from_serde(e: &serde_path_to_error::Error<serde_json::Error>, prefix: &str) -> Problem {
    let path = path_string(e.path(), prefix);
    let msg = e.inner().to_string();
    let shown = if path.is_empty() { "the study" } else { path.as_str() };
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        let (field, expected) = rest.split_once('`').unwrap_or((rest, ""));
        let allowed = backticked(expected);
        let mut m = format!("unknown key {shown}");
        if let Some(s) = suggest(field, &allowed) {
            m.push_str(&format!(" (did you mean {s}?)"));
        }
        if allowed.is_empty() {
            m.push_str("; no keys are allowed here");
        } else {
            m.push_str(&format!("; allowed here: {}", allowed.join(", ")));
        }
        return Problem::new(ErrorKind::Schema, path, m);
    }
    if let Some(rest) = msg.strip_prefix("missing field `") {
        let field = rest.trim_end_matches('`');
        let full = if path.is_empty() { field.to_string() } else { format!("{path}.{field}") };
        return Problem::new(ErrorKind::Schema, full.clone(), format!("{full} is required"));
    }
    if let Some(rest) = msg.strip_prefix("unknown variant `") {
        let (variant, expected) = rest.split_once('`').unwrap_or((rest, ""));
        let allowed = backticked(expected);
        let mut m = format!("{shown} = {variant} is not allowed");
        if let Some(s) = suggest(variant, &allowed) {
            m.push_str(&format!(" (did you mean {s}?)"));
        }
        m.push_str(&format!("; one of: {}", allowed.join(", ")));
        return Problem::new(ErrorKind::Schema, path, m);
    }
    let msg = msg.replace("expected f64", "expected a number").replace("expected u64", "expected a whole number ≥ 0");
    Problem::new(ErrorKind::Schema, path.clone(), format!("{shown}: {msg}"))
}

/// The names between backticks in serde's "expected one of `a`, `b`".
fn backticked(s: &str) -> Vec<String> {
    s.split('`').skip(1).step_by(2).map(str::to_string).collect()
}

/// The allowed name closest to a misspelt one, if it is close (edit distance ≤ 2).
fn suggest(wrong: &str, allowed: &[String]) -> Option<String> {
    allowed
        .iter()
        .map(|a| (edit_distance(wrong, a), a))
        .filter(|(d, _)| *d <= 2)
        .min_by_key(|(d, _)| *d)
        .map(|(_, a)| a.clone())
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn minimal() -> Value {
        json!({
            "name": "t", "seed": 1, "gravity": 9.81,
            "scene": {"kind": "column", "width": 1.0, "height": 2.0, "spacing": 0.1},
            "material": {"model": "elastic", "density": 2000, "youngs_modulus": 1e8,
                         "poisson_ratio": 0.3}
        })
    }

    fn err(v: &Value) -> Problem {
        to_study(v).unwrap_err()
    }

    #[test]
    fn minimal_study_parses_with_defaults() {
        let s = to_study(&minimal()).unwrap();
        assert_eq!(s.scene.kind_name(), "column");
        assert_eq!(s.scene.resolution().smoothing_ratio, 1.3);
        assert_eq!(s.numerics.cfl, 0.25);
    }

    #[test]
    fn unknown_keys_name_the_path_and_suggest() {
        let mut v = minimal();
        v["material"]["densty"] = json!(1);
        let p = err(&v);
        assert_eq!(p.path, "material.densty");
        assert!(
            p.message.starts_with("unknown key material.densty (did you mean density?); allowed here: model, density"),
            "{}",
            p.message
        );
        let mut v = minimal();
        v["colour"] = json!("red");
        assert!(err(&v).message.starts_with("unknown key colour; allowed here: name, seed"));
        let mut v = minimal();
        v["scene"]["widht"] = json!(1);
        let p = err(&v);
        assert_eq!(p.path, "scene.widht");
        assert!(p.message.contains("did you mean width?"), "{}", p.message);
        assert!(p.message.ends_with("(scene kind column)"), "{}", p.message);
    }

    #[test]
    fn wrong_types_missing_keys_and_variants() {
        let mut v = minimal();
        v["material"]["density"] = json!("heavy");
        let p = err(&v);
        assert_eq!(p.path, "material.density");
        assert_eq!(p.message, "material.density: invalid type: string \"heavy\", expected a number");
        let mut v = minimal();
        v["material"].as_object_mut().unwrap().remove("youngs_modulus");
        assert_eq!(err(&v).message, "material.youngs_modulus is required");
        let mut v = minimal();
        v["material"]["model"] = json!("elastik");
        let m = err(&v).message;
        assert!(m.starts_with("material.model = elastik is not allowed (did you mean elastic?); one of: elastic, brittle, mohr_coulomb"), "{m}");
        let mut v = minimal();
        v["scene"]["kind"] = json!("cube");
        assert_eq!(err(&v).message, "scene.kind = \"cube\" is not a scene kind: one of column, plate, specimen, slope");
        let mut v = minimal();
        v["scene"].as_object_mut().unwrap().remove("spacing");
        assert_eq!(err(&v).message, "scene.spacing is required (scene kind column)");
    }

    #[test]
    fn dist_and_monitor_errors_list_the_forms() {
        let mut v = minimal();
        v["fissures"] = json!({"count": 3, "length": {"normal": {"mean": 20, "sdd": 2}}, "dip": 45, "friction_angle": 30, "cohesion": 0});
        let p = err(&v);
        assert_eq!(p.path, "fissures.length");
        assert!(p.message.contains("normal.sdd: unknown field `sdd`"), "{}", p.message);
        assert!(p.message.contains("{uniform: {min: .., max: ..}}"), "{}", p.message);
        v["fissures"]["length"] = json!("long");
        assert!(err(&v).message.contains("invalid distribution \"long\"; accepted: a number"));
        let mut v = minimal();
        v["monitors"] = json!(["top", "bottom"]);
        let p = err(&v);
        assert_eq!(p.path, "monitors[1]");
        assert!(p.message.contains("crest, tip, top, or {name: .., at: [x, y]}"), "{}", p.message);
        v["monitors"] = json!([{"name": "a", "at": [1, 2]}, "top"]);
        assert!(to_study(&v).is_ok());
    }

    #[test]
    fn serialized_studies_read_back_equal() {
        // Runs are stored as JSON with their results and read back by `reproduce`.
        let mut v = minimal();
        v["scene"] = json!({"kind": "slope", "spacing": 1, "polygon": [[0, 0], [30, 0], [0, 20]]});
        v["fissures"] = json!({"count": 3, "length": {"lognormal": {"mean": 5, "sd": 1}}, "dip": 30, "friction_angle": 30, "cohesion": 0});
        v["monitors"] = json!(["crest", {"name": "p", "at": [1, 2]}]);
        v["design"] = json!({"grid": {"material.density": [1, 2]}, "replicates": 2,
            "sample": {"method": "monte_carlo", "n": 2, "params": {"gravity": {"uniform": {"min": 9, "max": 10}}}}});
        let s = to_study(&v).unwrap();
        let back = to_study(&serde_json::to_value(&s).unwrap()).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn enums_with_data_parse() {
        let mut v = minimal();
        v["material"]["eos"] = json!({"mie_gruneisen": {"gamma": 1.5, "b0": 1e9, "c0": 0}});
        v["numerics"] = json!({"damping": {"viscous": {"coefficient": 2.0}}});
        v["run"] = json!({"until": {"end_time": 0.5}});
        let s = to_study(&v).unwrap();
        assert_eq!(s.run.until, crate::study::schema::Until::EndTime(0.5));
        v["material"]["eos"]["mie_gruneisen"]["gama"] = json!(1);
        let p = err(&v);
        assert_eq!(p.path, "material.eos.mie_gruneisen.gama");
    }
}
