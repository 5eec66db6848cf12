//! `iksph summarize DIR`: per-case SF statistics, probability of failure and
//! reliability index of a sweep (see [`crate::analysis::summary`]).

use crate::analysis::export::{Format, emit, from_polars, to_text};
use crate::analysis::summary::{read_runs, summarize as summary};
use crate::analysis::sweep_data::SweepRuns;
use crate::output::merge::{HISTORIES_FILE, RUNS_DIR, RUNS_FILE, merge_dir};
use crate::output::parquet_io::{read_parquet, read_parquet_metadata};
use crate::output::provenance::{KEY_STUDY_YAML, get, overrides_of};
use crate::output::table::{Column, Table};
use anyhow::{Context, bail};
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
    /// Print every column of the summary table (by default the table shows the key
    /// statistics and fits 100 columns; csv, json and parquet always hold them all).
    #[arg(long)]
    pub wide: bool,
    /// Also draw the sweep's pictures (PNG): SF by case, SF histogram and CDF per case,
    /// convergence with the number of runs, Spearman sensitivity, and the same for crack
    /// counts when runs crack; tensile and shear cracks against the load factor per case
    /// (cracks_by_factor.png, from histories.parquet). Written into --plot-dir.
    #[arg(long)]
    pub plot: bool,
    /// Where --plot and --accuracy write their pictures (default: DIR/pictures, or
    /// `pictures` beside a runs file).
    #[arg(long, value_name = "DIR")]
    pub plot_dir: Option<PathBuf>,
    /// What accuracy costs: for a sweep over one numerical setting (the design's grid
    /// key, or the first --by column: scene.spacing, numerics.cfl, a tolerance), the
    /// answer, its relative error and the mean wall time per level, the observed order
    /// of convergence, and accuracy.png (error against wall time, log–log).
    #[arg(long)]
    pub accuracy: bool,
    /// With --accuracy: the exact answer to measure errors against (an analytic or
    /// published value); default: the finest level's answer.
    #[arg(long, requires = "accuracy", allow_negative_numbers = true)]
    pub reference: Option<f64>,
    /// With --accuracy: the answer compared (sf, period, peak_stress; default: the
    /// first of these with values).
    #[arg(long, requires = "accuracy", value_name = "COLUMN")]
    pub quantity: Option<String>,
    /// Each case against a baseline case, replicate by replicate (common random
    /// numbers: replicate r of every case has the same seed): the mean paired
    /// difference of the SF and the crack counts with its 95% t interval, and how many
    /// pairs fell, tied and rose. Prints this table instead of the summary.
    #[arg(long, conflicts_with = "accuracy")]
    pub paired: bool,
    /// With --paired: the case_id to compare against (default: the first case).
    #[arg(long, requires = "paired", value_name = "CASE_ID")]
    pub baseline: Option<u64>,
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

/// The study stored in the file's metadata.
fn stored_study(meta: &[(String, String)]) -> Option<crate::study::Study> {
    get(meta, KEY_STUDY_YAML).and_then(|yaml| {
        let sets = overrides_of(meta).unwrap_or_default();
        Some(crate::study::load_study_str(yaml, "stored study", &sets).ok()?.study)
    })
}

/// The design of the study stored in the file's metadata.
fn stored_design(meta: &[(String, String)]) -> Option<crate::study::Design> {
    stored_study(meta)?.design
}

/// The design's grid and zip keys (constant within a case, so they only label it) and
/// its sampled keys, those that are columns of the table.
fn design_keys(meta: &[(String, String)], columns: &[String]) -> (Vec<String>, Vec<String>) {
    let Some(d) = stored_design(meta) else { return (Vec::new(), Vec::new()) };
    let present = |k: &&String| columns.contains(k);
    let case = d.grid.keys().chain(d.zip.keys()).filter(present).cloned().collect();
    let sampled = d.sample.iter().flat_map(|s| s.params.keys()).filter(present).cloned().collect();
    (case, sampled)
}

/// Columns of the default (narrow) table after the group keys, most important first;
/// columns are dropped from the end of this list until the table fits.
const NARROW: [&str; 12] =
    ["n", "sf_mean", "sf_sd", "pf", "pf_low", "pf_high", "beta", "sf_q05", "sf_q95", "n_sf", "failed", "sf_median"];

/// The width the default table must fit.
const TERMINAL_COLUMNS: usize = 100;

/// The key statistics of `full` (group keys first), within [`TERMINAL_COLUMNS`]: long
/// key names are shortened to their last part (named in the returned notes) and
/// statistics dropped from the end of [`NARROW`] until the text fits.
fn narrow(full: &Table, by: &[String]) -> (Table, Vec<String>) {
    let mut notes = Vec::new();
    let short = |k: &str| -> String {
        let parts: Vec<&str> = k.split('.').collect();
        if k.len() <= 14 || parts.len() < 2 { k.to_string() } else { parts[parts.len() - 2..].join(".") }
    };
    let keys: Vec<Column> = full
        .columns
        .iter()
        .filter(|c| by.contains(&c.name))
        .map(|c| {
            let name = short(&c.name);
            if name != c.name {
                notes.push(format!("{name} = {}", c.name));
            }
            Column { name, data: c.data.clone() }
        })
        .collect();
    let mut stats: Vec<&str> = NARROW.iter().copied().filter(|n| full.column(n).is_some()).collect();
    loop {
        let columns = keys
            .iter()
            .cloned()
            .chain(stats.iter().filter_map(|n| full.columns.iter().find(|c| c.name == *n)).cloned());
        let t = Table { columns: columns.collect() };
        let width = to_text(&t).lines().map(|l| l.chars().count()).max().unwrap_or(0);
        if width <= TERMINAL_COLUMNS || stats.len() <= 3 {
            return (t, notes);
        }
        stats.pop();
    }
}

/// Where the pictures go: --plot-dir, else DIR/pictures, else `pictures` beside a
/// runs file.
fn picture_dir(args: &SummarizeArgs, file: &Path) -> PathBuf {
    match (&args.plot_dir, args.path.is_dir()) {
        (Some(d), _) => d.clone(),
        (None, true) => args.path.join("pictures"),
        (None, false) => file.parent().unwrap_or(Path::new(".")).join("pictures"),
    }
}

/// `--accuracy`: the levels of the swept setting as a table, and accuracy.png.
fn accuracy(
    args: &SummarizeArgs,
    runs: &polars::prelude::DataFrame,
    meta: &[(String, String)],
    case_keys: &[String],
    file: &Path,
) -> anyhow::Result<ExitCode> {
    use crate::analysis::accuracy::{of_frame, picture};
    use crate::output::table::ColumnData;
    let key = match (args.by.first(), case_keys) {
        (Some(k), _) => k.clone(),
        (None, [k]) => k.clone(),
        (None, []) => bail!("--accuracy: the study's design has no grid key; name the setting with --by COLUMN"),
        (None, keys) => bail!("--accuracy: the design varies {}; name the setting with --by COLUMN", keys.join(", ")),
    };
    let a = of_frame(runs, &key, args.quantity.as_deref(), args.reference)?;
    let levels = &a.levels;
    let signed = |answer: Option<f64>| answer.map(|v| 100.0 * (v - a.reference) / a.reference.abs());
    let f =
        |g: fn(&crate::analysis::accuracy::Level) -> Option<f64>| ColumnData::OptF64(levels.iter().map(g).collect());
    let table = Table::from_columns([
        (key.as_str(), ColumnData::F64(levels.iter().map(|l| l.setting).collect())),
        ("runs", ColumnData::U64(levels.iter().map(|l| l.runs as u64).collect())),
        ("ok", ColumnData::U64(levels.iter().map(|l| l.answered as u64).collect())),
        (a.quantity.as_str(), f(|l| l.answer)),
        // Signed here (above or below the reference); the picture and the order use |error|.
        ("error_pct", ColumnData::OptF64(levels.iter().map(|l| l.error.and(signed(l.answer))).collect())),
        ("wall_seconds", ColumnData::F64(levels.iter().map(|l| l.wall_seconds).collect())),
        ("order", f(|l| l.order)),
    ])?;
    let mut meta = meta.to_vec();
    meta.retain(|(k, _)| !k.starts_with("iksph.summary."));
    meta.push(("iksph.summary.accuracy_key".into(), key.clone()));
    meta.push(("iksph.summary.reference".into(), format!("{} ({})", a.reference, a.reference_from)));
    meta.push(("iksph.summary.of".into(), file.display().to_string()));
    emit(&table, args.format, args.output.as_deref(), &meta)?;
    eprintln!(
        "reference {} = {} ({}); error_pct = 100 ({} - reference) / |reference|",
        a.quantity, a.reference, a.reference_from, a.quantity
    );
    let dir = picture_dir(args, file);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join("accuracy.png");
    let name = stored_study(&meta).map_or_else(|| "sweep".to_string(), |s| s.name);
    let title = format!("What accuracy costs: {name}, {} by {key}", a.quantity);
    match picture(&path, &title, &[(name, a)]) {
        Ok(()) => eprintln!("wrote {}", path.display()),
        Err(e) => eprintln!("note: no accuracy picture: {e}"),
    }
    Ok(ExitCode::SUCCESS)
}

/// `--paired`: every case against the baseline, pair by pair.
fn paired(
    args: &SummarizeArgs,
    runs: &polars::prelude::DataFrame,
    meta: &[(String, String)],
    case_keys: &[String],
    sampled: &[String],
) -> anyhow::Result<ExitCode> {
    let data = SweepRuns::from_frame(runs, case_keys, sampled)?;
    let baseline = args.baseline.or(data.cases.first().map(|c| c.case_id)).unwrap_or(0);
    let rows = crate::analysis::paired::paired(&data, baseline).map_err(anyhow::Error::msg)?;
    let table = crate::analysis::paired::to_table(&rows)?;
    let mut meta = meta.to_vec();
    meta.retain(|(k, _)| !k.starts_with("iksph.summary."));
    meta.push(("iksph.summary.paired_baseline".into(), baseline.to_string()));
    emit(&table, args.format, args.output.as_deref(), &meta)?;
    if let Some(base) = data.cases.iter().find(|c| c.case_id == baseline) {
        eprintln!(
            "each case minus case {baseline} ({}), pair by pair (same sample and replicate, both `ok`); \
             ci: 95% t interval of the mean difference; relative: to the baseline's mean over the pairs",
            base.label()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// `cracks_by_factor.png` from the histories table beside the runs table: the picture,
/// or a note saying why there is none.
fn crack_history(file: &Path, dir: &Path, data: &SweepRuns, source: &str) -> anyhow::Result<Result<PathBuf, String>> {
    use crate::analysis::crack_history::{paths, picture_by_factor};
    let histories = file.with_file_name(HISTORIES_FILE);
    if !histories.exists() {
        return Ok(Err(format!("no {} beside the runs table: no crack history picture", histories.display())));
    }
    let paths = paths(&read_runs(&histories)?).with_context(|| histories.display().to_string())?;
    let path = dir.join("cracks_by_factor.png");
    Ok(match picture_by_factor(&path, data, &paths, source)? {
        true => Ok(path),
        false => Err("no level has cracks and none failed: no crack history picture".to_string()),
    })
}

pub fn summarize(args: SummarizeArgs) -> anyhow::Result<ExitCode> {
    if !args.threshold.is_finite() {
        bail!("--threshold {} must be a finite number", args.threshold);
    }
    let file = runs_file(&args.path)?;
    let runs = read_runs(&file)?;
    let mut meta = read_parquet_metadata(&file).unwrap_or_default();
    let columns: Vec<String> = runs.get_column_names().iter().map(|s| s.to_string()).collect();
    let (case_keys, sampled) = design_keys(&meta, &columns);
    if args.plot_dir.is_some() && !(args.plot || args.accuracy) {
        bail!("--plot-dir needs --plot or --accuracy");
    }
    if args.accuracy {
        return accuracy(&args, &runs, &meta, &case_keys, &file);
    }
    if args.paired {
        return paired(&args, &runs, &meta, &case_keys, &sampled);
    }
    let by = match args.by.is_empty() {
        true => std::iter::once("case_id".to_string()).chain(case_keys.iter().cloned()).collect(),
        false => args.by.clone(),
    };
    if args.plot {
        let dir = picture_dir(&args, &file);
        let data = SweepRuns::from_frame(&runs, &case_keys, &sampled)?;
        let source = args.path.display().to_string();
        let (mut written, mut notes) =
            crate::analysis::sweep_pictures::write_all(&dir, &data, args.threshold, &source)?;
        match crack_history(&file, &dir, &data, &source)? {
            Ok(p) => written.push(p),
            Err(note) => notes.push(note),
        }
        eprintln!("wrote {} pictures into {}", written.len(), dir.display());
        for n in notes {
            eprintln!("note: {n}");
        }
    }
    let df = summary(runs, &by, args.threshold)?;
    let table = from_polars(&df)?;
    meta.retain(|(k, _)| !k.starts_with("iksph.summary."));
    meta.push(("iksph.summary.threshold".into(), args.threshold.to_string()));
    meta.push(("iksph.summary.by".into(), serde_json::to_string(&by)?));
    meta.push(("iksph.summary.of".into(), file.display().to_string()));
    if args.format == Format::Table && !args.wide {
        let (shown, notes) = narrow(&table, &by);
        emit(&shown, args.format, args.output.as_deref(), &meta)?;
        let mut hint = format!(
            "{} of {} columns shown; --wide for all, --format csv|json|parquet for files",
            shown.columns.len(),
            table.columns.len()
        );
        if !notes.is_empty() {
            hint += &format!(" ({})", notes.join(", "));
        }
        eprintln!("{hint}");
        return Ok(ExitCode::SUCCESS);
    }
    emit(&table, args.format, args.output.as_deref(), &meta)?;
    Ok(ExitCode::SUCCESS)
}
