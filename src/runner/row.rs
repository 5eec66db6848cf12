//! The `runs.parquet` row of one run, and the metadata every file of a sweep carries.
//!
//! Columns, in order (a public interface, see README "Running sweeps"):
//!
//! | column | type | null when |
//! |---|---|---|
//! | `run_index`, `case_id`, `replicate` | u64 | never |
//! | `sample` | i64 | the design has no `sample` section |
//! | `seed` | string, 16 hex digits | never |
//! | `seed_u64` | u64, the same seed | never |
//! | `status` | string | never |
//! | `error` | string: why the status is not `ok` | status `ok` |
//! | `sf`, `sf_low`, `sf_high` | f64 | no stability analysis, or no value |
//! | `cracks_tensile`, `cracks_shear`, `cracks_total`, `fissure_particles`, `n_particles`, `steps` | i64 | the run errored |
//! | `period` (s), `peak_stress` (Pa) | f64: the oscillating plate's period, the specimen's peak stress | another scene, or no value |
//! | `fissure_count` | i64: the run's pre-existing fissures | the run errored |
//! | `fissure_length_mean` (m), `fissure_dip_mean` (°) | f64: their mean length and dip | no fissures, or the run errored |
//! | `wall_seconds` | f64 | never (nullable for uniformity) |
//! | one per design key, e.g. `fissures.length.normal.mean` | f64 if every value is a number, else string | never |
//!
//! The seed is stored twice on purpose: the hex string is what messages and
//! `reproduce` print, and the u64 spares readers a hex parse (pandas, polars and
//! DuckDB all read UInt64). Statuses: `ok`, `no_failure`, `unstable_at_start`,
//! `diverged`, `not_converged` (from the run), `error` (the run returned an error)
//! and `panic` (a bug in iksph: please report it with the `reproduce` command).

use anyhow::Result;
use serde_json::Value;

use crate::output::provenance::study_provenance;
use crate::output::table::{Column, ColumnData, Table};
use crate::run::RunResult;
use crate::solver::RunStatus;
use crate::study::{LoadedStudy, RunSpec, design_hash};

/// Statuses that mean the run gave no stability answer: they count as failed in
/// progress and summaries, and stop a `--fail-fast` sweep.
pub fn failure_status(status: &str) -> bool {
    RunStatus::parse(status).is_some_and(RunStatus::is_failure)
}

/// A run that did not produce a result.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// `Error` or `Panic`.
    pub status: RunStatus,
    pub message: String,
}

/// How a design parameter is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    /// Every value of the key in the design is a number: an f64 column.
    Number,
    /// Anything else: a string column (strings as they are, other values as JSON).
    Text,
}

/// The design-parameter columns, decided from the whole design so that every part
/// of every shard has the same schema.
#[derive(Debug, Clone, PartialEq)]
pub struct RowSchema {
    pub params: Vec<(String, ParamKind)>,
}

impl RowSchema {
    pub fn of(specs: &[RunSpec]) -> RowSchema {
        let keys = specs.first().map(|s| s.params.as_slice()).unwrap_or(&[]);
        let params = keys
            .iter()
            .enumerate()
            .map(|(k, (key, _))| {
                let numeric = specs.iter().all(|s| s.params.get(k).is_some_and(|(_, v)| v.is_number()));
                let kind = if numeric { ParamKind::Number } else { ParamKind::Text };
                (key.clone(), kind)
            })
            .collect();
        RowSchema { params }
    }
}

/// A design value as text: strings as they are, anything else as JSON.
pub fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The seed as a row stores it.
pub fn seed_hex(seed: u64) -> String {
    format!("{seed:016x}")
}

/// The identity columns (`run_index` … `seed_u64`) of some runs.
fn identity(specs: &[&RunSpec]) -> Vec<(&'static str, ColumnData)> {
    let u = |f: fn(&RunSpec) -> u64| ColumnData::U64(specs.iter().map(|s| f(s)).collect());
    vec![
        ("run_index", u(|s| s.run_index)),
        ("case_id", u(|s| s.case_id)),
        ("replicate", u(|s| s.replicate)),
        ("sample", ColumnData::OptI64(specs.iter().map(|s| s.sample.map(|x| x as i64)).collect())),
        ("seed", ColumnData::Str(specs.iter().map(|s| seed_hex(s.seed)).collect())),
        ("seed_u64", u(|s| s.seed)),
    ]
}

/// The design-parameter columns of some runs.
fn params(schema: &RowSchema, specs: &[&RunSpec]) -> Vec<(String, ColumnData)> {
    let value = |s: &RunSpec, key: &str| -> Value {
        s.params.iter().find(|(k, _)| k == key).map_or(Value::Null, |(_, v)| v.clone())
    };
    schema
        .params
        .iter()
        .map(|(key, kind)| {
            let data = match kind {
                ParamKind::Number => {
                    ColumnData::F64(specs.iter().map(|s| value(s, key).as_f64().unwrap_or(f64::NAN)).collect())
                }
                ParamKind::Text => ColumnData::Str(specs.iter().map(|s| value_text(&value(s, key))).collect()),
            };
            (key.clone(), data)
        })
        .collect()
}

/// The table `iksph expand` shows: identity and parameter columns, a row per run.
pub fn expand_table(schema: &RowSchema, specs: &[&RunSpec]) -> Result<Table> {
    let mut t = Table::from_columns(identity(specs))?;
    for (name, data) in params(schema, specs) {
        t.add(name, data)?;
    }
    Ok(t)
}

/// The row of one run and what the progress display needs of it.
#[derive(Debug, Clone)]
pub struct RunRecord {
    pub run_index: u64,
    pub status: String,
    pub message: Option<String>,
    pub sf: Option<f64>,
    /// One row: the `runs/<run_index>.parquet` part.
    pub row: Table,
    /// The `histories/<run_index>.parquet` part; `None` when the run errored.
    pub history: Option<Table>,
}

/// The record of a run that finished (any status) or failed to run.
pub fn record(
    schema: &RowSchema,
    spec: &RunSpec,
    outcome: Result<&RunResult, &Failure>,
    wall_seconds: f64,
) -> Result<RunRecord> {
    let fissures = outcome.ok().map(|r| fissure_stats(&r.solver.model.fissures));
    let (status, message, summary, history) = match outcome {
        Ok(r) => {
            let summary = r.summary(&spec.study);
            let message = r.message();
            let history = with_run_index(spec.run_index, crate::run::tables::run_history(r)?);
            (r.status().to_string(), message, summary, Some(history))
        }
        Err(f) => (f.status.to_string(), f.message.clone(), Value::Null, None),
    };
    let message = (!message.is_empty() && status != RunStatus::Ok.as_str()).then_some(message);
    let f = |k: &str| ColumnData::OptF64(vec![summary.get(k).and_then(Value::as_f64)]);
    let i = |k: &str| {
        let v = summary.get(k).and_then(Value::as_u64).map(|x| x as i64);
        ColumnData::OptI64(vec![v])
    };
    let sf = summary.get("sf").and_then(Value::as_f64);
    let mut row = Table::from_columns(identity(&[spec]))?;
    row.add("status", ColumnData::Str(vec![status.clone()]))?;
    row.add("error", ColumnData::OptStr(vec![message.clone()]))?;
    for k in ["sf", "sf_low", "sf_high"] {
        row.add(k, f(k))?;
    }
    for k in
        ["cracks_tensile", "cracks_shear", "cracks_total", "fissure_particles", "n_particles", "steps", "steps_run"]
    {
        row.add(k, i(k))?;
    }
    // The answers of the validation scenes that are not a safety factor (the accuracy
    // sweeps compare them, `summarize --accuracy`).
    let figure = |k: &str| summary.get("figures").and_then(|f| f.get(k)).and_then(Value::as_f64);
    row.add("period", ColumnData::OptF64(vec![figure("period")]))?;
    row.add("peak_stress", ColumnData::OptF64(vec![figure("peak_stress")]))?;
    row.add("crack_depth_median", ColumnData::OptF64(vec![figure("crack_depth_median")]))?;
    row.add("crack_depth_p90", ColumnData::OptF64(vec![figure("crack_depth_p90")]))?;
    row.add("fissure_count", ColumnData::OptI64(vec![fissures.map(|f| f.0)]))?;
    row.add("fissure_length_mean", ColumnData::OptF64(vec![fissures.and_then(|f| f.1)]))?;
    row.add("fissure_dip_mean", ColumnData::OptF64(vec![fissures.and_then(|f| f.2)]))?;
    row.add("wall_seconds", ColumnData::OptF64(vec![Some(wall_seconds)]))?;
    for (name, data) in params(schema, &[spec]) {
        row.add(name, data)?;
    }
    Ok(RunRecord { run_index: spec.run_index, status, message, sf, row, history })
}

/// Count, mean length and mean dip of a run's fissures (the inputs a sensitivity
/// analysis correlates the SF with); the means are `None` without fissures.
fn fissure_stats(f: &[crate::random::Fissure]) -> (i64, Option<f64>, Option<f64>) {
    let n = f.len();
    let mean = |g: fn(&crate::random::Fissure) -> f64| (n > 0).then(|| f.iter().map(g).sum::<f64>() / n as f64);
    (n as i64, mean(|x| x.length), mean(|x| x.dip))
}

/// A history table with a leading `run_index` column, so merged histories can be
/// joined to `runs.parquet`.
fn with_run_index(run_index: u64, history: Table) -> Table {
    let n = history.n_rows();
    let mut columns = vec![Column { name: "run_index".into(), data: ColumnData::U64(vec![run_index; n]) }];
    columns.extend(history.columns.into_iter().filter(|c| c.name != "run_index"));
    Table { columns }
}

/// The metadata of every file of a sweep: provenance, the design hash and the
/// `--set` overrides, so a single part is enough to rebuild its run. It holds no
/// time or host, so reruns write identical metadata.
pub fn metadata(loaded: &LoadedStudy) -> Vec<(String, String)> {
    study_provenance(&loaded.source, &design_hash(loaded), &loaded.overrides)
}
