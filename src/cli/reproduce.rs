//! `iksph reproduce DIR RUN_INDEX`: one run of a sweep again, from the study, the
//! overrides and the seed stored in the folder, with its full snapshots.

use crate::output::atomic::write_json_atomic;
use crate::output::merge::{RUNS_FILE, run_part_path};
use crate::output::parquet_io::{read_parquet, write_parquet};
use crate::output::table::{ColumnData, Table};
use crate::runner::row::{self, RowSchema, seed_hex};
use crate::runner::stored_study;
use crate::runner::sweep::execute_caught;
use anyhow::{Context, bail};
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// A sweep folder (what `iksph run` wrote).
    pub dir: PathBuf,
    /// The run to redo (the run_index column).
    pub run_index: u64,
    /// Worker threads for the run (default: all cores); the result does not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Also write its final state for ParaView into DIR/reproduce/RUN_INDEX/vtk/ (and,
    /// for a stability search, every level's end state: levels/, levels.pvd).
    #[arg(long)]
    pub vtk: bool,
    /// A run without a stability search: also its state every STEPS steps (at the
    /// history rows, run.output_every) as a time series (steps/, steps.pvd); implies --vtk.
    #[arg(long, value_name = "STEPS", value_parser = clap::value_parser!(u64).range(1..))]
    pub vtk_every: Option<u64>,
}

/// The stored row of run `i`: its part, else its row of runs.parquet.
fn stored_row(dir: &Path, i: u64) -> anyhow::Result<(Table, PathBuf)> {
    let part = run_part_path(dir, i);
    if part.exists() {
        return Ok((read_parquet(&part)?.0, part));
    }
    let merged = dir.join(RUNS_FILE);
    let (t, _) =
        read_parquet(&merged).with_context(|| format!("run {i} has no {} and no {RUNS_FILE}", part.display()))?;
    let Some(ColumnData::U64(idx)) = t.column("run_index") else {
        bail!("{}: no u64 run_index column", merged.display());
    };
    let Some(r) = idx.iter().position(|&x| x == i) else {
        bail!("run {i} has not finished: it is neither in {} nor in {}", part.display(), merged.display());
    };
    Ok((t.slice(r, 1), merged))
}

/// The columns whose values differ, with both values, for the report.
fn differences(stored: &Table, now: &Table) -> Vec<String> {
    let mut out = Vec::new();
    for c in &stored.columns {
        match now.column(&c.name) {
            None => out.push(format!("{}: missing from the new row", c.name)),
            Some(d) if !d.bit_eq(&c.data) => {
                out.push(format!("{}: stored {:?}, now {:?}", c.name, c.data, d));
            }
            _ => {}
        }
    }
    for c in &now.columns {
        if stored.column(&c.name).is_none() {
            out.push(format!("{}: not in the stored row", c.name));
        }
    }
    out
}

/// Exit code 0 when the new row equals the stored one bit for bit apart from
/// `wall_seconds`, 1 when it differs.
pub fn reproduce(args: ReproduceArgs) -> anyhow::Result<ExitCode> {
    let dir = &args.dir;
    let stored = stored_study(dir)?;
    if !stored.hash_matches() {
        eprintln!(
            "note: this iksph computes another design hash from the stored study than {} \
             holds (the schema's defaults changed since): the run may differ",
            stored.from.display()
        );
    }
    let specs = crate::study::expand(&stored.loaded).map_err(|e| anyhow::anyhow!("{e}"))?;
    let i = args.run_index;
    let Some(spec) = specs.iter().find(|s| s.run_index == i) else {
        bail!("run {i} is not in the design of {}: it has runs 0 to {}", dir.display(), specs.len() - 1);
    };
    let (old, old_path) = stored_row(dir, i)?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(args.threads).build()?;
    eprintln!(
        "reproducing run {i} (case {}, replicate {}, seed {})",
        spec.case_id,
        spec.replicate,
        seed_hex(spec.seed)
    );
    let out = dir.join("reproduce").join(i.to_string());
    let series = super::vtk_series(&out, args.vtk, args.vtk_every);
    let exec = |s: &crate::study::RunSpec, watch: crate::stability::Watch| {
        super::execute_with_series(&s.study, s.seed, watch, series.as_ref())
    };
    let (outcome, wall) = execute_caught(spec, &pool, &exec, &|_| {});
    let rec = row::record(&RowSchema::of(&specs), spec, outcome.as_ref(), wall)?;

    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let meta = row::metadata(&stored.loaded);
    let row_path = out.join("run.parquet");
    write_parquet(&row_path, &rec.row, &meta)?;
    let mut wrote = vec!["run.parquet".to_string()];
    if let Some(h) = rec.history.as_ref().filter(|h| !h.columns.is_empty()) {
        write_parquet(&out.join("history.parquet"), h, &meta)?;
        wrote.push("history.parquet".into());
    }
    if let Ok(result) = &outcome {
        let particles = crate::run::tables::particles(&result.solver)?;
        write_parquet(&out.join("particles.parquet"), &particles, &meta)?;
        write_json_atomic(&out.join("summary.json"), &result.summary(&spec.study))?;
        wrote.extend(["particles.parquet".to_string(), "summary.json".into()]);
        wrote.extend(super::write_pictures(&out, &spec.study, result));
        if series.is_some() {
            wrote.extend(super::write_vtk(&out, result, series));
        }
    }
    println!("run {i}: {}; wrote {}/{{{}}}", rec.status, out.display(), wrote.join(", "));
    // Compare what the files hold, so both rows went through the same writer.
    let (now, _) = read_parquet(&row_path)?;
    let skip = ["wall_seconds"];
    let diffs = differences(&old.without_columns(&skip), &now.without_columns(&skip));
    if diffs.is_empty() {
        println!(
            "identical: the row equals the stored one in {} bit for bit (apart from wall_seconds)",
            old_path.display()
        );
        Ok(ExitCode::SUCCESS)
    } else {
        println!("DIFFERENT from the stored row in {}:", old_path.display());
        for d in diffs {
            println!("  {d}");
        }
        Ok(ExitCode::from(1))
    }
}
