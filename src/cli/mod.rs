//! Subcommands, one file each.

pub mod bench;
pub mod expand;
pub mod merge;
pub mod reproduce;
pub mod run;
pub mod run_notes;
pub mod slurm;
pub mod status;
pub mod summarize;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// iksph — how likely a fissured rock slope is to fail, and why.
///
/// Runs IKSPH studies (SPH with a fracture mark ξ, random fissures, Weibull
/// heterogeneity, the gravity increase method) from YAML files and writes Parquet tables.
#[derive(Debug, Parser)]
#[command(name = "iksph", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a study: one run, or every run of its design, in parallel.
    ///
    /// A study without `design` writes summary.json, particles.parquet and
    /// history.parquet. A design writes runs/<run_index>.parquet and
    /// histories/<run_index>.parquet as each run finishes, then runs.parquet and
    /// histories.parquet. Rerunning the same command resumes (finished runs are
    /// skipped); a folder holding another design is refused. Failed runs are rows
    /// with their status and message. Exit code 0: every run of the shard has its
    /// row; 1: stopped by --fail-fast; 130: interrupted (Ctrl-C); 2: a study error.
    Run(run::RunArgs),
    /// Show the runs of a design (run_index, case, replicate, seed, parameters)
    /// without running them; every run is validated as `run` would.
    Expand(expand::ExpandArgs),
    /// List the done, failed and missing runs of a sweep folder.
    Status(status::StatusArgs),
    /// Compact a sweep folder's runs/ and histories/ parts into runs.parquet and
    /// histories.parquet (after sharded runs, or an interrupted sweep).
    Merge(merge::MergeArgs),
    /// Run one run of a sweep again from the study, overrides and seed stored in the
    /// folder; write its full snapshots into DIR/reproduce/<RUN_INDEX>/ and report
    /// whether its row equals the stored one bit for bit (apart from wall_seconds).
    ///
    /// Exit code 0 when it does, 1 when it differs.
    Reproduce(reproduce::ReproduceArgs),
    /// Per-case statistics of a sweep: n, mean, sd, min, q05, median, q95 and max
    /// of SF; P(sf < threshold) with a 95% Wilson interval; the reliability index
    /// β = (mean − threshold)/sd; mean crack counts; failed and diverged counts.
    ///
    /// SF statistics use the runs with status ok; no_failure (SF ≥ max_factor) and
    /// unstable_at_start (SF < start) runs are counted and enter P(sf < threshold).
    /// See README "Running sweeps" for every column.
    Summarize(summarize::SummarizeArgs),
    /// Measure speed: pair interactions per second, time per particle-step.
    Bench(bench::BenchArgs),
    /// Write (and with --submit, submit) a sweep as a SLURM job array: N tasks that
    /// each run `iksph run --shard I/N` into one folder, and a merge job that starts
    /// when every task ended ok (afterok).
    ///
    /// Scripts: DIR/slurm/array.sbatch and DIR/slurm/merge.sbatch; task logs in
    /// DIR/slurm/logs/. To resume after a task hit its time limit or was cancelled,
    /// run the same command again: each task skips the runs already in DIR.
    Slurm(slurm::SlurmArgs),
}

pub fn dispatch(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Run(args) => run::run(args),
        Command::Expand(args) => expand::expand(args),
        Command::Status(args) => status::status(args),
        Command::Merge(args) => merge::merge(args),
        Command::Reproduce(args) => reproduce::reproduce(args),
        Command::Summarize(args) => summarize::summarize(args),
        Command::Bench(args) => bench::bench(args),
        Command::Slurm(args) => slurm::slurm(args),
    }
}

/// Loads a study and expands its design, printing the study error (file:line, key,
/// range) to stderr on failure; `None` means "exit 2".
pub fn load_and_expand(
    path: &std::path::Path,
    set: &[String],
) -> Option<(crate::study::LoadedStudy, Vec<crate::study::RunSpec>)> {
    let loaded = crate::study::load_study(path, set).map_err(|e| eprintln!("{e}")).ok()?;
    let specs = crate::study::expand(&loaded).map_err(|e| eprintln!("{e}")).ok()?;
    Some((loaded, specs))
}

/// The worker pool of a single run or a bench (0 threads: every core). Run the work
/// with `pool.install`, not beside it: a parallel loop called from outside the pool
/// hands every pass to a pool thread and waits for it (two futex calls per pass; with
/// one thread that was a third of a small run's time), while inside a one-thread pool
/// the loops run inline.
pub fn thread_pool(threads: usize) -> anyhow::Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("iksph-{i}"))
        .build()
        .map_err(|e| anyhow::anyhow!("could not start {threads} threads: {e}"))
}

/// Writes a single run's pictures (analysis::run_pictures); a picture that cannot be
/// drawn is a warning, never a lost run.
pub fn write_pictures(
    out: &std::path::Path,
    study: &crate::study::schema::Study,
    result: &crate::run::RunResult,
) -> Vec<String> {
    match crate::analysis::run_pictures::write(out, study, result) {
        Ok(names) => names,
        Err(e) => {
            eprintln!("warning: pictures not written: {e:#}");
            Vec::new()
        }
    }
}

/// The ParaView series of `--vtk` and `--vtk-every STEPS` (which implies `--vtk`) in
/// `out/vtk/`: a stability search writes every level's end state as it goes, a dynamic
/// run its state every STEPS steps.
pub fn vtk_series(out: &std::path::Path, vtk: bool, every: Option<u64>) -> Option<crate::run::vtk::Series> {
    let dir = out.join("vtk");
    match every {
        Some(steps) => Some(crate::run::vtk::Series::every(&dir, steps)),
        None => vtk.then(|| crate::run::vtk::Series::new(&dir)),
    }
}

/// Runs one study, writing every level of a stability search, or a dynamic run's state
/// every N steps, into `series` as it goes (`iksph run --vtk [--vtk-every N]`, `iksph
/// reproduce --vtk`); without a series, `execute_watched`.
pub fn execute_with_series(
    study: &crate::study::Study,
    seed: u64,
    watch: crate::stability::Watch,
    series: Option<&crate::run::vtk::Series>,
) -> anyhow::Result<crate::run::RunResult> {
    let Some(series) = series else {
        return crate::run::execute_watched(study, seed, watch);
    };
    let level = |s: &crate::solver::Solver, l: &crate::stability::Level| series.level(s, l);
    let row = |s: &crate::solver::Solver| series.row(s);
    crate::run::execute_observed(study, seed, watch, crate::run::Observers { level: Some(&level), row: Some(&row) })
}

/// Writes a single run's final state for ParaView into `out/vtk/` (run::vtk), and the
/// levels' `series` (written during the run) its `.pvd`; a file that cannot be written
/// is a warning, never a lost run.
pub fn write_vtk(
    out: &std::path::Path,
    result: &crate::run::RunResult,
    series: Option<crate::run::vtk::Series>,
) -> Vec<String> {
    let written = crate::run::vtk::write(&out.join("vtk"), &result.solver).and_then(|mut names| {
        names.extend(series.map(|s| s.finish(&result.solver)).transpose()?.unwrap_or_default());
        Ok(names)
    });
    match written {
        Ok(names) => names.into_iter().map(|n| format!("vtk/{n}")).collect(),
        Err(e) => {
            eprintln!("warning: VTK files not written: {e:#}");
            Vec::new()
        }
    }
}
