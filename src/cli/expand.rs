//! `iksph expand STUDY.yaml`: the runs of a design, without running them.

use crate::analysis::export::{Format, emit};
use crate::runner::{RowSchema, row};
use crate::study::{self, RunSpec};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, Args)]
pub struct ExpandArgs {
    /// The study file (YAML).
    pub study: PathBuf,
    /// Override a key of the study, as for `run`: --set design.replicates=2
    #[arg(long = "set", value_name = "DOTTED.KEY=VALUE")]
    pub set: Vec<String>,
    /// How to print the runs.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write to this file instead of stdout (needed for parquet).
    #[arg(long, short)]
    pub output: Option<PathBuf>,
    /// Only the runs of shard I/N (run_index % N == I), as `run --shard` would run.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
}

/// Prints one row per run: run_index, case_id, replicate, sample, seed, seed_u64
/// and the design parameters, after validating every run exactly as `run` does.
/// A summary line follows the table, on its own line on stderr, so that stdout stays
/// machine-readable.
pub fn expand(args: ExpandArgs) -> anyhow::Result<ExitCode> {
    let Some((loaded, specs)) = super::load_and_expand(&args.study, &args.set) else {
        return Ok(ExitCode::from(2));
    };
    let shard = match &args.shard {
        Some(s) => crate::runner::Shard::parse(s)?,
        None => crate::runner::Shard::ALL,
    };
    let chosen: Vec<&RunSpec> = specs.iter().filter(|s| shard.contains(s.run_index)).collect();
    let table = row::expand_table(&RowSchema::of(&specs), &chosen)?;
    let cases = specs.iter().map(|s| s.case_id + 1).max().unwrap_or(0);
    let samples = specs.iter().filter_map(|s| s.sample).max().map_or(1, |s| s + 1);
    let replicates = specs.iter().map(|s| s.replicate + 1).max().unwrap_or(0);
    emit(&table, args.format, args.output.as_deref(), &row::metadata(&loaded))?;
    let hash = study::design_hash(&loaded);
    eprintln!(
        "{}: {} runs = {cases} case(s) × {samples} sample(s) × {replicates} replicate(s){}; \
         design hash {}",
        loaded.study.name,
        specs.len(),
        match shard.is_all() {
            true => String::new(),
            false => format!("; shard {shard} has {}", chosen.len()),
        },
        crate::runner::plan::short(&hash)
    );
    Ok(ExitCode::SUCCESS)
}
