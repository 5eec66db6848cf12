//! A sweep's runs table as the pictures need it: one record per run, the cases with
//! their design values, and the numeric inputs a rank correlation can use.

use crate::solver::RunStatus;
use anyhow::{Context, Result, bail};
use polars::prelude::{DataFrame, DataType};
use std::collections::BTreeMap;

/// Columns of the runs table that are per-run inputs besides the design keys: the
/// fissure statistics of each run (README, `runs.parquet` columns).
pub const RUN_INPUTS: [&str; 3] = ["fissure_count", "fissure_length_mean", "fissure_dip_mean"];

/// One run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunPoint {
    pub run_index: u64,
    pub case_id: u64,
    pub status: RunStatus,
    pub sf: Option<f64>,
    pub sf_high: Option<f64>,
    pub cracks_total: Option<f64>,
    pub cracks_tensile: Option<f64>,
    pub cracks_shear: Option<f64>,
    /// How deep the cracks reach below a slope's free surface (m; `crack_depth_median`).
    pub crack_depth: Option<f64>,
    /// Where the run sits among its case's draws, (design sample, replicate): runs of
    /// two cases with the same place share their seed (common random numbers).
    /// `None` when the table has no `replicate` column.
    pub draw: Option<(Option<i64>, u64)>,
}

impl RunPoint {
    /// The run gave a stability answer (`ok`, `no_failure`, `unstable_at_start`).
    pub fn answered(&self) -> bool {
        matches!(self.status, RunStatus::Ok | RunStatus::NoFailure | RunStatus::UnstableAtStart)
    }

    /// Below the threshold, as `summarize` counts it (`None`: no answer).
    pub fn below(&self, threshold: f64) -> Option<bool> {
        match self.status {
            RunStatus::Ok | RunStatus::NoFailure => Some(self.sf.is_some_and(|s| s < threshold)),
            RunStatus::UnstableAtStart => Some(self.sf_high.is_some_and(|s| s <= threshold)),
            _ => None,
        }
    }

    /// The value that orders runs by SF for a rank correlation: the SF of `ok` and
    /// `no_failure` runs (the latter at its bound), −∞ for `unstable_at_start` (below
    /// every other run; they tie among themselves), `None` without an answer.
    pub fn sf_rank_value(&self) -> Option<f64> {
        match self.status {
            RunStatus::Ok | RunStatus::NoFailure => self.sf,
            RunStatus::UnstableAtStart => Some(f64::NEG_INFINITY),
            _ => None,
        }
    }
}

/// A case: its id, the values of the design keys that define it, and its runs in
/// run_index order (indices into [`SweepRuns::runs`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub case_id: u64,
    pub values: Vec<(String, String)>,
    /// The numeric value of the plotted key, when the x axis is numeric.
    pub x: Option<f64>,
    pub runs: Vec<usize>,
}

impl Case {
    /// "key = value, …", or "case N" without design keys.
    pub fn label(&self) -> String {
        if self.values.is_empty() {
            return format!("case {}", self.case_id);
        }
        self.values.iter().map(|(k, v)| format!("{k} = {v}")).collect::<Vec<_>>().join(", ")
    }
}

/// Everything the pictures read from a runs table.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRuns {
    pub runs: Vec<RunPoint>,
    pub cases: Vec<Case>,
    /// The design key on the x axis of the by-case charts when it alone tells the
    /// cases apart and is numeric; otherwise the cases are categories.
    pub x_key: Option<String>,
    /// Numeric per-run inputs (design keys, sampled parameters, fissure statistics),
    /// aligned with `runs`.
    pub inputs: Vec<(String, Vec<Option<f64>>)>,
}

pub(crate) fn f64_column(df: &DataFrame, name: &str) -> Result<Option<Vec<Option<f64>>>> {
    let Ok(c) = df.column(name) else { return Ok(None) };
    if !(c.dtype().is_primitive_numeric()) {
        return Ok(None);
    }
    let c = c.cast(&DataType::Float64).with_context(|| format!("column {name}"))?;
    Ok(Some(c.f64()?.iter().collect()))
}

/// A value as the case label shows it (`8.0` → "8").
fn show(v: &polars::prelude::AnyValue) -> String {
    use polars::prelude::AnyValue;
    match v {
        AnyValue::Float64(x) => format!("{x}"),
        AnyValue::String(s) => s.to_string(),
        AnyValue::StringOwned(s) => s.to_string(),
        other => format!("{other}"),
    }
}

impl SweepRuns {
    /// Reads a runs table; `keys` are the design keys that define a case (the grid and
    /// zip keys; columns that are missing are skipped) and `sampled` the sampled ones.
    pub fn from_frame(df: &DataFrame, keys: &[String], sampled: &[String]) -> Result<SweepRuns> {
        let u = |name: &str| -> Result<Vec<u64>> {
            let c = df.column(name).with_context(|| format!("runs table has no `{name}`"))?;
            Ok(c.cast(&DataType::UInt64)?.u64()?.iter().map(|x| x.unwrap_or(0)).collect())
        };
        let (run_index, case_id) = (u("run_index")?, u("case_id")?);
        let mut status = Vec::with_capacity(df.height());
        for (row, name) in df.column("status").context("runs table has no `status`")?.str()?.iter().enumerate() {
            let name = name.unwrap_or("");
            match RunStatus::parse(name) {
                Some(s) => status.push(s),
                None => bail!(
                    "runs table row {row}: unknown status `{name}` (known: {})",
                    RunStatus::ALL.map(RunStatus::as_str).join(", ")
                ),
            }
        }
        let col = |name: &str| -> Result<Vec<Option<f64>>> {
            Ok(f64_column(df, name)?.unwrap_or_else(|| vec![None; df.height()]))
        };
        let (sf, sf_high, cracks) = (col("sf")?, col("sf_high")?, col("cracks_total")?);
        let (tensile, shear, depth) = (col("cracks_tensile")?, col("cracks_shear")?, col("crack_depth_median")?);
        let replicate = match df.column("replicate") {
            Ok(_) => Some(u("replicate")?),
            Err(_) => None,
        };
        let sample: Vec<Option<i64>> = match df.column("sample") {
            Ok(c) => c.cast(&DataType::Int64)?.i64()?.iter().collect(),
            Err(_) => vec![None; df.height()],
        };
        let mut order: Vec<usize> = (0..df.height()).collect();
        order.sort_by_key(|&i| run_index[i]);
        let runs: Vec<RunPoint> = order
            .iter()
            .map(|&i| RunPoint {
                run_index: run_index[i],
                case_id: case_id[i],
                status: status[i],
                sf: sf[i],
                sf_high: sf_high[i],
                cracks_total: cracks[i],
                cracks_tensile: tensile[i],
                cracks_shear: shear[i],
                crack_depth: depth[i],
                draw: replicate.as_ref().map(|r| (sample[i], r[i])),
            })
            .collect();
        let keys: Vec<&String> = keys.iter().filter(|k| df.column(k.as_str()).is_ok()).collect();
        let mut by_case: BTreeMap<u64, Case> = BTreeMap::new();
        for (k, &i) in order.iter().enumerate() {
            let case = by_case.entry(case_id[i]).or_insert_with(|| {
                let values = keys
                    .iter()
                    .map(|key| {
                        let v = df.column(key.as_str()).ok().and_then(|c| c.get(i).ok());
                        (key.to_string(), v.map_or_else(String::new, |v| show(&v)))
                    })
                    .collect();
                Case { case_id: case_id[i], values, x: None, runs: Vec::new() }
            });
            case.runs.push(k);
        }
        let mut cases: Vec<Case> = by_case.into_values().collect();
        // A numeric x axis when one key varies and is numeric.
        let varying: Vec<&String> = keys
            .iter()
            .copied()
            .filter(|k| {
                let idx = keys.iter().position(|q| q == k).unwrap_or(0);
                cases.iter().any(|c| c.values[idx].1 != cases[0].values[idx].1)
            })
            .collect();
        let mut x_key = None;
        if let [key] = varying.as_slice()
            && let Some(values) = f64_column(df, key)?
        {
            for c in &mut cases {
                c.x = values[order[c.runs[0]]];
            }
            if cases.iter().all(|c| c.x.is_some()) {
                x_key = Some(key.to_string());
            }
        }
        let mut inputs = Vec::new();
        let names = keys.iter().map(|k| k.as_str()).chain(sampled.iter().map(String::as_str)).chain(RUN_INPUTS);
        let mut seen = std::collections::BTreeSet::new();
        for name in names {
            if !seen.insert(name) {
                continue;
            }
            if let Some(v) = f64_column(df, name)? {
                inputs.push((name.to_string(), order.iter().map(|&i| v[i]).collect()));
            }
        }
        Ok(SweepRuns { runs, cases, x_key, inputs })
    }

    /// The runs of a case.
    pub fn of<'a>(&'a self, case: &'a Case) -> impl Iterator<Item = &'a RunPoint> + 'a {
        case.runs.iter().map(|&k| &self.runs[k])
    }

    /// Whether any `ok` run has cracks: the crack charts apply.
    pub fn has_cracks(&self) -> bool {
        self.runs.iter().any(|r| r.status == RunStatus::Ok && r.cracks_total.is_some_and(|c| c > 0.0))
    }
}
