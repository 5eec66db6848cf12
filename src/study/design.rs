//! Design expansion: grid × zip × samples × replicates → one [`RunSpec`] per run.
//!
//! * **Cases** (`case_id`): the cartesian product of `design.grid` (keys in sorted
//!   order, the last key varying fastest, like nested loops), times the `design.zip`
//!   lists taken together: `case_id = grid_point · zip_len + zip_index`.
//! * **Samples**: `design.sample.n` draws of `design.sample.params`, the same draws for
//!   every case (see `sampling.rs`).
//! * **Replicates**: new random fissures and heterogeneity, same parameters.
//!
//! Ordering is case-major, replicate fastest:
//! `run_index = ((case_id · n_samples) + sample) · replicates + replicate`,
//! so the replicates of one parameter set are neighbours and `--shard I/N` spreads
//! every case over the shards.
//!
//! Every run is deserialized and validated exactly like a single study before any run
//! starts; an error names the run, its parameters, and the line of the design entry.

use serde_json::Value;
use sha2::{Digest, Sha256};

use crate::study::checker::{B, Checker};
use crate::study::error::{ErrorKind, Location, Placer, Problem, Source, StudyError, is_within};
use crate::study::overrides::{get_path, segments, set_path};
use crate::study::schema::{Design, Study};
use crate::study::seeds::{MAX_REPLICATES, MAX_SAMPLES, run_seed};
use crate::study::validate_material::check_random;
use crate::study::{LoadedStudy, sampling, typed, validate};

/// A design may expand to at most this many runs; more is almost certainly a mistake
/// (and would not fit in memory as `RunSpec`s).
pub const MAX_RUNS: u64 = 1_000_000;

/// One run of a study: where it sits in the design, its parameters, seed and the
/// resolved study (overrides and parameters applied, `design` removed, validated).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    pub run_index: u64,
    /// The grid × zip point.
    pub case_id: u64,
    pub replicate: u64,
    /// The design sample, if the design has a `sample` section.
    pub sample: Option<u64>,
    /// Dotted key → value for every design parameter (grid, zip, then sampled).
    pub params: Vec<(String, Value)>,
    pub seed: u64,
    pub study: Study,
}

/// The sections of `design` whose keys name study keys.
const SECTIONS: [&str; 3] = ["grid", "zip", "sample.params"];

/// Keys a design may not vary: the name names the output folder, the seed is the root
/// of every run seed (vary `replicates` for new draws), and a design cannot design itself.
const FIXED: [&str; 3] = ["name", "seed", "design"];

/// Checks the `design` section on its own (lists, counts, keys, distributions).
pub(crate) fn check_design(d: &Design) -> Vec<Problem> {
    let mut c = Checker::default();
    if d.replicates == 0 || d.replicates > MAX_REPLICATES {
        c.fail(
            "design.replicates",
            format!("design.replicates = {} is out of range: allowed 1 ≤ replicates ≤ 2^32", d.replicates),
        );
    }
    for (key, list) in &d.grid {
        if list.is_empty() {
            let p = format!("design.grid.{key}");
            c.fail(&p, format!("{p} is an empty list; give at least one value"));
        }
    }
    let mut zip_len: Option<(&str, usize)> = None;
    for (key, list) in &d.zip {
        let p = format!("design.zip.{key}");
        if list.is_empty() {
            c.fail(&p, format!("{p} is an empty list; give at least one value"));
        } else if let Some((first, n)) = zip_len {
            if n != list.len() {
                c.fail(
                    &p,
                    format!(
                        "{p} has {} values but design.zip.{first} has {n}; zip lists vary \
                         together, so they must have equal length",
                        list.len()
                    ),
                );
            }
        } else {
            zip_len = Some((key, list.len()));
        }
    }
    if let Some(s) = &d.sample {
        if s.n == 0 || s.n > MAX_SAMPLES {
            c.fail("design.sample.n", format!("design.sample.n = {} is out of range: allowed 1 ≤ n ≤ 2^31", s.n));
        }
        if s.params.is_empty() {
            c.fail("design.sample.params", "design.sample.params is empty: name at least one key to sample".into());
        }
        for (key, dist) in &s.params {
            check_random(&mut c, &format!("design.sample.params.{key}"), dist, false, B::Free, B::Free);
        }
    }
    check_keys(&mut c, d);
    if c.problems.is_empty()
        && let Err(n) = count(d)
    {
        c.fail("design", format!("design expands to {n} runs; at most {MAX_RUNS} are allowed"));
    }
    c.problems
}

/// Every design key is a well-formed dotted key, not a fixed one, and appears once: not
/// twice, and not inside another (`fissures.length` and `fissures.length.normal.mean`
/// would overwrite each other).
fn check_keys(c: &mut Checker, d: &Design) {
    let mut all: Vec<(String, String)> = Vec::new(); // (key, its path in the design)
    let sections = [
        ("grid", d.grid.keys().collect::<Vec<_>>()),
        ("zip", d.zip.keys().collect()),
        ("sample.params", d.sample.iter().flat_map(|s| s.params.keys()).collect()),
    ];
    for (section, keys) in sections {
        for key in keys {
            let p = format!("design.{section}.{key}");
            if let Err(m) = segments(key) {
                c.fail(&p, format!("{p}: {m}"));
            } else if let Some(f) = FIXED.iter().find(|f| is_within(key, f)) {
                c.fail(&p, format!("{p}: the design cannot vary `{f}`"));
            } else if let Some((other, op)) = all.iter().find(|(o, _)| is_within(key, o) || is_within(o, key)) {
                let how = if other == key { "is also varied by" } else { "overlaps" };
                c.fail(&p, format!("{p}: {key} {how} {op}; a key may be varied in one place only"));
            } else {
                all.push((key.clone(), p));
            }
        }
    }
}

/// (grid points, zip length, samples, replicates), or the run count if above MAX_RUNS.
fn count(d: &Design) -> Result<(u64, u64, u64, u64), u128> {
    let grid: u128 = d.grid.values().map(|l| l.len() as u128).product();
    let zip = d.zip.values().next().map_or(1, |l| l.len() as u128);
    let samples = d.sample.as_ref().map_or(1, |s| s.n as u128);
    let total = grid * zip * samples * d.replicates as u128;
    if total > MAX_RUNS as u128 {
        return Err(total);
    }
    Ok((grid as u64, zip as u64, samples as u64, d.replicates))
}

/// Expands a loaded study into its runs; see the module docs for the order.
pub fn expand(loaded: &LoadedStudy) -> Result<Vec<RunSpec>, StudyError> {
    let origin = loaded.path.display().to_string();
    let override_sources: Vec<Source> = loaded
        .overrides
        .iter()
        .map(|o| {
            let key = o.split_once('=').map_or(o.as_str(), |(k, _)| k).trim().to_string();
            Source { location: Location::Set(key.clone()), key }
        })
        .collect();
    let mut placer = Placer { origin: &origin, lines: &loaded.lines, sources: override_sources };
    let mut base = loaded.value.clone();
    if let Value::Object(m) = &mut base {
        m.remove("design");
    }
    let seed = loaded.study.seed;
    let Some(design) = &loaded.study.design else {
        let study = resolve(&base).map_err(|p| placer.error(p))?;
        return Ok(vec![RunSpec {
            run_index: 0,
            case_id: 0,
            replicate: 0,
            sample: None,
            params: Vec::new(),
            seed: run_seed(seed, 0, 0),
            study,
        }]);
    };
    let problems = check_design(design);
    if !problems.is_empty() {
        return Err(placer.error(problems));
    }
    // A problem inside a design parameter is reported at its design entry.
    for section in SECTIONS {
        for key in section_keys(design, section) {
            let location = placer.locate(&format!("design.{section}.{key}"));
            placer.sources.push(Source { key, location });
        }
    }
    let (n_grid, n_zip, n_samples, replicates) = count(design).expect("checked by check_design");
    let draws = design.sample.as_ref().map(|s| sampling::draw(s, seed));
    let mut runs = Vec::with_capacity((n_grid * n_zip * n_samples * replicates) as usize);
    for case_id in 0..n_grid * n_zip {
        let case_params = case_params(design, case_id / n_zip, (case_id % n_zip) as usize);
        for s in 0..n_samples {
            let mut params = case_params.clone();
            if let (Some(sample), Some(draws)) = (&design.sample, &draws) {
                for (key, v) in sample.params.keys().zip(&draws[s as usize]) {
                    params.push((key.clone(), Value::from(*v)));
                }
            }
            let first = (case_id * n_samples + s) * replicates;
            let sample = design.sample.as_ref().map(|_| s);
            let context = run_context(first, case_id, sample, &params);
            let mut value = base.clone();
            for (key, v) in &params {
                if let Err(m) = set_path(&mut value, key, v.clone()) {
                    let p = Problem::new(ErrorKind::Design, key.clone(), format!("cannot set {key}: {m}"));
                    return Err(placer.error_in_run(vec![p], Some(first), &context));
                }
            }
            let study = resolve(&value).map_err(|p| placer.error_in_run(p, Some(first), &context))?;
            for r in 0..replicates {
                runs.push(RunSpec {
                    run_index: first + r,
                    case_id,
                    replicate: r,
                    sample,
                    params: params.clone(),
                    seed: run_seed(seed, s, r),
                    study: study.clone(),
                });
            }
        }
    }
    Ok(runs)
}

/// The template with every key that only the design gives filled in (the first grid
/// or zip value, a distribution's mean or midpoint), so that a study may leave out a
/// required key that its design varies (e.g. `material.density` given only in the
/// grid). Only keys inside sections that the template has are filled. Returns the filled tree and the filled keys with their design entries.
pub(crate) fn fill_template(value: &Value) -> (Value, Vec<(String, String)>) {
    let mut out = value.clone();
    let mut filled = Vec::new();
    let Some(design) = value.get("design") else {
        return (out, filled);
    };
    let mut candidates: Vec<(String, String, Option<Value>)> = Vec::new();
    for section in ["grid", "zip"] {
        if let Some(Value::Object(m)) = design.get(section) {
            for (key, list) in m {
                let first = list.as_array().and_then(|l| l.first()).cloned();
                candidates.push((key.clone(), format!("design.{section}.{key}"), first));
            }
        }
    }
    if let Some(Value::Object(m)) = design.get("sample").and_then(|s| s.get("params")) {
        for (key, dist) in m {
            let typical = dist.as_object().and_then(|d| d.iter().next()).and_then(|(kind, p)| match kind.as_str() {
                "uniform" => Some((p.get("min")?.as_f64()? + p.get("max")?.as_f64()?) / 2.0),
                _ => p.get("mean")?.as_f64(),
            });
            let path = format!("design.sample.params.{key}");
            candidates.push((key.clone(), path, typical.map(Value::from)));
        }
    }
    for (key, path, v) in candidates {
        // Only inside sections the template has: a design does not invent a section.
        let parent = crate::study::load::parent_path(&key).unwrap_or("");
        if let Some(v) = v
            && get_path(value, &key).is_none()
            && (parent.is_empty() || get_path(value, parent).is_some_and(Value::is_object))
            && set_path(&mut out, &key, v).is_ok()
        {
            filled.push((key, path));
        }
    }
    (out, filled)
}

/// A run's study: typed and validated.
fn resolve(value: &Value) -> Result<Study, Vec<Problem>> {
    let study = typed::to_study(value).map_err(|p| vec![p])?;
    let problems = validate::validate(&study);
    if problems.is_empty() { Ok(study) } else { Err(problems) }
}

fn section_keys(d: &Design, section: &str) -> Vec<String> {
    match section {
        "grid" => d.grid.keys().cloned().collect(),
        "zip" => d.zip.keys().cloned().collect(),
        _ => d.sample.iter().flat_map(|s| s.params.keys().cloned()).collect(),
    }
}

/// The grid values of grid point `g` (last key fastest) and the zip values at `z`.
fn case_params(d: &Design, mut g: u64, z: usize) -> Vec<(String, Value)> {
    let mut grid: Vec<(String, Value)> = Vec::with_capacity(d.grid.len());
    for (key, list) in d.grid.iter().rev() {
        let n = list.len() as u64;
        grid.push((key.clone(), list[(g % n) as usize].clone()));
        g /= n;
    }
    grid.reverse();
    grid.extend(d.zip.iter().map(|(k, l)| (k.clone(), l[z].clone())));
    grid
}

fn run_context(run: u64, case: u64, sample: Option<u64>, params: &[(String, Value)]) -> String {
    let mut s = format!("run {run} (case {case}");
    if let Some(k) = sample {
        s.push_str(&format!(", sample {k}"));
    }
    if !params.is_empty() {
        let list: Vec<String> = params.iter().map(|(k, v)| format!("{k} = {}", show(v))).collect();
        s.push_str(&format!("; {}", list.join(", ")));
    }
    s.push_str("): ");
    s
}

/// A parameter value as the user would write it (`1e8`, not `100000000.0`).
fn show(v: &Value) -> String {
    match v {
        Value::Number(n) if n.is_f64() => crate::study::checker::num(n.as_f64().unwrap_or(f64::NAN)),
        other => other.to_string(),
    }
}

/// SHA-256 (hex) of the canonical JSON of the resolved study: typed (so defaults are
/// filled in and `2500` equals `2500.0`), overrides applied, design included, object
/// keys sorted. Two studies with the same hash expand to the same runs with the same
/// seeds; any change that can change a result (a value, a `--set`, the design) changes
/// it. A version prefix lets the format evolve without silent collisions.
pub fn design_hash(loaded: &LoadedStudy) -> String {
    let value = serde_json::to_value(&loaded.study).expect("a Study always serializes");
    let mut text = String::from("iksph-study-v1\n");
    canonical(&value, &mut text);
    let digest = Sha256::digest(text.as_bytes());
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

/// JSON with sorted keys and no whitespace, independent of serde_json's map ordering
/// (which a `preserve_order` feature elsewhere in the build could switch).
fn canonical(v: &Value, out: &mut String) {
    match v {
        Value::Array(items) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                canonical(item, out);
            }
            out.push(']');
        }
        Value::Object(map) => {
            let mut keys: Vec<&String> = map.keys().collect();
            keys.sort();
            out.push('{');
            for (i, k) in keys.into_iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String(k.clone()).to_string());
                out.push(':');
                canonical(&map[k], out);
            }
            out.push('}');
        }
        scalar => out.push_str(&scalar.to_string()),
    }
}
