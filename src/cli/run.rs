//! `iksph run STUDY.yaml`: one run (a study without `design`), or a sweep of every run
//! of its design through [`crate::runner`].

use crate::output::{atomic, parquet_io, provenance};
use crate::runner::progress::RunWatch;
use crate::runner::{self, ProgressMode, Shard, SweepOptions};
use crate::solver::RunStatus;
use crate::study::{self, LoadedStudy, RunSpec};
use anyhow::Context;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Debug, Args)]
pub struct RunArgs {
    /// The study file (YAML).
    pub study: PathBuf,
    /// Output folder (default: outputs/<study name>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores). Results are bit-identical for any number.
    /// A sweep runs one run per thread while it has more runs than threads.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Override a key of the study, validated like the file: --set material.density=2500
    #[arg(long = "set", value_name = "DOTTED.KEY=VALUE")]
    pub set: Vec<String>,
    /// Sweeps: run only the runs with run_index % N == I. Default: from
    /// SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT when set, else the whole design.
    /// Shards write into one folder; the last to finish merges it.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Sweeps: stop at the first run that errors, diverges or does not converge
    /// (runs in progress finish and are kept). Default: record it and go on.
    #[arg(long)]
    pub fail_fast: bool,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
    /// Single runs: also write the final state for ParaView into OUT/vtk/ (particles.vtp
    /// with the columns of particles.parquet, fissures.vtp, run.pvd) and, for a
    /// stability search, every level's end state as a series (levels/, levels.pvd).
    /// For a run of a sweep: `iksph reproduce DIR RUN --vtk`.
    #[arg(long)]
    pub vtk: bool,
    /// Single runs without a stability search (a plate, a specimen, a slope run on
    /// dynamically): also the state every STEPS steps, taken at the history rows
    /// (run.output_every), as a time series on the simulated time (vtk/steps/,
    /// vtk/steps.pvd); implies --vtk.
    #[arg(long, value_name = "STEPS", value_parser = clap::value_parser!(u64).range(1..))]
    pub vtk_every: Option<u64>,
}

pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    // Every run is validated before anything runs.
    let Some((loaded, specs)) = super::load_and_expand(&args.study, &args.set) else {
        return Ok(ExitCode::from(2));
    };
    if !args.quiet {
        for note in super::run_notes::all(&specs) {
            eprintln!("{note}");
        }
    }
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("outputs").join(&loaded.study.name));
    std::fs::create_dir_all(&out).with_context(|| format!("creating the output folder {}", out.display()))?;
    if loaded.study.design.is_some() {
        if args.vtk || args.vtk_every.is_some() {
            eprintln!(
                "note: --vtk applies to single runs; for a run of this sweep: iksph reproduce DIR RUN_INDEX --vtk"
            );
        }
        sweep(&args, &loaded, &specs, out)
    } else {
        single(&args, &loaded, &specs[0], out)
    }
}

/// A study without design: summary.json, particles.parquet, history.parquet.
fn single(args: &RunArgs, loaded: &LoadedStudy, spec: &RunSpec, out: PathBuf) -> anyhow::Result<ExitCode> {
    if args.shard.is_some() || args.fail_fast {
        eprintln!("note: --shard and --fail-fast apply to designs; this study is a single run");
    }
    let pool = super::thread_pool(args.threads)?;
    let watch = RunWatch::start(ProgressMode::auto(args.quiet));
    let series = super::vtk_series(&out, args.vtk, args.vtk_every);
    let result =
        pool.install(|| super::execute_with_series(&spec.study, spec.seed, &|p| watch.update(p), series.as_ref()));
    watch.finish();
    let result = result?;
    let meta = provenance::study_provenance(&loaded.source, &study::design_hash(loaded), &loaded.overrides);
    let summary = result.summary(&spec.study);
    parquet_io::write_parquet(&out.join("particles.parquet"), &crate::run::tables::particles(&result.solver)?, &meta)?;
    parquet_io::write_parquet(&out.join("history.parquet"), &crate::run::tables::run_history(&result)?, &meta)?;
    atomic::write_json_atomic(&out.join("summary.json"), &summary)?;
    let mut pictures = super::write_pictures(&out, &spec.study, &result);
    if series.is_some() {
        pictures.extend(super::write_vtk(&out, &result, series));
    }
    if !args.quiet {
        println!("{}", serde_json::to_string_pretty(&summary)?);
        let mut wrote = vec!["summary.json".to_string(), "particles.parquet".into(), "history.parquet".into()];
        wrote.extend(pictures);
        println!("wrote {}/{{{}}}", out.display(), wrote.join(", "));
    }
    Ok(if matches!(result.status(), RunStatus::Ok | RunStatus::NoFailure) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The shard from `--shard`, else from the SLURM array variables, else everything.
pub fn shard_of(arg: Option<&str>) -> anyhow::Result<Shard> {
    match arg {
        Some(s) => Shard::parse(s),
        None => Ok(Shard::from_slurm(|k| std::env::var(k).ok())?.unwrap_or(Shard::ALL)),
    }
}

/// Ctrl-C: the first press stops starting runs, the second quits at once (files are
/// written atomically, so nothing half-written is left either way).
fn stop_flag() -> anyhow::Result<&'static AtomicBool> {
    static STOP: AtomicBool = AtomicBool::new(false);
    ctrlc::set_handler(|| {
        if STOP.swap(true, Ordering::SeqCst) {
            eprintln!("\nquit; finished runs are kept: rerun the same command to resume");
            std::process::exit(130);
        }
    })
    .context("cannot install the Ctrl-C handler")?;
    Ok(&STOP)
}

/// Exit codes: 0 every run of the shard has its row (whatever its status), 1 stopped
/// by `--fail-fast`, 130 interrupted; study errors are 2.
fn sweep(args: &RunArgs, loaded: &LoadedStudy, specs: &[RunSpec], out: PathBuf) -> anyhow::Result<ExitCode> {
    let opts = SweepOptions {
        out: out.clone(),
        threads: args.threads,
        shard: shard_of(args.shard.as_deref())?,
        fail_fast: args.fail_fast,
        progress: ProgressMode::auto(args.quiet),
    };
    let mut report = runner::run_sweep(loaded, specs, &opts, stop_flag()?)?;
    report.failed.sort_by_key(|f| f.0);
    let say = |s: String| {
        if !args.quiet {
            println!("{s}");
        }
    };
    say(format!("ran {} run(s), {} failed; {} already done", report.ran, report.failed.len(), report.skipped));
    for (i, status, msg) in report.failed.iter().take(10) {
        say(format!("  run {i}: {status}: {}", msg.as_deref().unwrap_or("")));
    }
    if report.failed.len() > 10 {
        say(format!("  … and {} more: iksph status {}", report.failed.len() - 10, out.display()));
    }
    if let Some(m) = &report.merged {
        say(format!(
            "wrote {} ({} runs){}; next: iksph summarize {}",
            m.runs_path.display(),
            m.runs.len(),
            m.histories_path.as_ref().map(|p| format!(" and {}", p.display())).unwrap_or_default(),
            out.display()
        ));
    } else if !report.interrupted && report.fail_fast_stop.is_none() {
        let dir = out.display();
        say(format!(
            "shard {} done; the other shards' runs are not all in {dir} yet (iksph status \
             {dir}); the last shard to finish merges, or run: iksph merge {dir}",
            opts.shard
        ));
    }
    if report.interrupted {
        eprintln!("interrupted: finished runs are kept; rerun the same command to resume");
        return Ok(ExitCode::from(130));
    }
    if let Some(i) = report.fail_fast_stop {
        eprintln!("--fail-fast: stopped after run {i} failed; rerun without --fail-fast to go on");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}
