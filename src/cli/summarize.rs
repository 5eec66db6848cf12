//! `iksph summarize DIR`: per-case SF statistics, probability of failure and
//! reliability index of a sweep (see [`crate::analysis::summary`]).

use crate::analysis::export::{Format, emit, from_polars};
use crate::analysis::summary::{read_runs, summarize as summary};
use crate::output::merge::{RUNS_DIR, RUNS_FILE, merge_dir};
use crate::output::parquet_io::{read_parquet, read_parquet_metadata};
use crate::output::provenance::{KEY_STUDY_YAML, get, overrides_of};
use anyhow::bail;
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Debug, Args)]
pub struct SummarizeArgs {
    /// A sweep folder (its runs.parquet is read, merged first if missing), or a
    /// runs.parquet file.
    pub path: PathBuf,
    /// Group by these columns (repeatable, or several after one --by), e.g.
    /// --by fissures.dip. Default: case_id and the design's grid and zip keys.
    #[arg(long, num_args = 1.., value_name = "COLUMN")]
    pub by: Vec<String>,
    /// A run fails when its SF is below this: P(sf < threshold) and β use it.
    #[arg(long, default_value_t = 1.0)]
    pub threshold: f64,
    /// How to print the summary.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write to this file instead of stdout (needed for parquet).
    #[arg(long, short)]
    pub output: Option<PathBuf>,
    /// Also draw the safety factor of every `ok` run against its case, with each case's
    /// mean and the threshold, as a PNG.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
}

/// The runs table of `path`, merging a folder that has parts but no runs.parquet,
/// and warning when runs.parquet lags behind its parts.
fn runs_file(path: &Path) -> anyhow::Result<PathBuf> {
    if !path.is_dir() {
        return Ok(path.to_path_buf());
    }
    let file = path.join(RUNS_FILE);
    let parts = std::fs::read_dir(path.join(RUNS_DIR))
        .map(|d| {
            d.filter_map(Result::ok)
                .filter(|e| {
                    let n = e.file_name().to_string_lossy().into_owned();
                    n.ends_with(".parquet") && !n.starts_with('.')
                })
                .count()
        })
        .unwrap_or(0);
    if !file.exists() {
        if parts == 0 {
            bail!("{}: no {RUNS_FILE} and no parts in {RUNS_DIR}/: not a sweep folder", path.display());
        }
        eprintln!("{}: no {RUNS_FILE} yet; merging its {parts} parts first", path.display());
        merge_dir(path)?;
    } else if let Ok((t, _)) = read_parquet(&file)
        && t.n_rows() < parts
    {
        eprintln!(
            "warning: {} has {} rows but {RUNS_DIR}/ has {parts} parts: run `iksph merge {}` \
             to include the newer runs",
            file.display(),
            t.n_rows(),
            path.display()
        );
    }
    Ok(file)
}

/// `case_id` and the design's grid and zip keys (constant within a case, so they
/// only label it), from the study stored in the file's metadata.
fn default_by(meta: &[(String, String)], columns: &[String]) -> Vec<String> {
    let mut by = vec!["case_id".to_string()];
    let design = get(meta, KEY_STUDY_YAML).and_then(|yaml| {
        let sets = overrides_of(meta).unwrap_or_default();
        crate::study::load_study_str(yaml, "stored study", &sets).ok()?.study.design
    });
    if let Some(d) = design {
        by.extend(d.grid.keys().chain(d.zip.keys()).filter(|k| columns.contains(k)).cloned());
    }
    by
}

pub fn summarize(args: SummarizeArgs) -> anyhow::Result<ExitCode> {
    if !args.threshold.is_finite() {
        bail!("--threshold {} must be a finite number", args.threshold);
    }
    let file = runs_file(&args.path)?;
    let runs = read_runs(&file)?;
    let mut meta = read_parquet_metadata(&file).unwrap_or_default();
    let columns: Vec<String> = runs.get_column_names().iter().map(|s| s.to_string()).collect();
    let by = match args.by.is_empty() {
        true => default_by(&meta, &columns),
        false => args.by.clone(),
    };
    if let Some(png) = &args.plot {
        crate::analysis::sweep_pictures::safety_factors(png, &runs, args.threshold, &file.display().to_string())?;
        eprintln!("wrote {}", png.display());
    }
    let df = summary(runs, &by, args.threshold)?;
    let table = from_polars(&df)?;
    meta.retain(|(k, _)| !k.starts_with("iksph.summary."));
    meta.push(("iksph.summary.threshold".into(), args.threshold.to_string()));
    meta.push(("iksph.summary.by".into(), serde_json::to_string(&by)?));
    meta.push(("iksph.summary.of".into(), file.display().to_string()));
    emit(&table, args.format, args.output.as_deref(), &meta)?;
    Ok(ExitCode::SUCCESS)
}
