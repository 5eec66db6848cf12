//! The workers of a sweep.
//!
//! `threads` are split between runs: with at least as many pending runs as threads,
//! every worker runs one run at a time on a 1-thread rayon pool (small runs scale
//! best that way: no synchronisation inside a run); with fewer runs, each worker's
//! pool gets `threads / workers` threads, so a single large run uses them all. The
//! solver's results do not depend on its thread count, so neither does any row.
//!
//! Workers are plain scoped threads that take the next run index from a shared
//! counter, each with its own rayon pool, rather than tasks of one outer rayon pool:
//! a rayon worker blocked in another pool's `install` may steal unrelated outer tasks
//! and nest runs on its stack. A worker checks the stop flags before taking a run,
//! so Ctrl-C and `--fail-fast` let running runs finish and write their files, and
//! start no new ones.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};

use super::plan::{Shard, plan};
use super::progress::{Progress, ProgressMode, Throttle};
use super::row::{self, Failure, RowSchema, RunRecord, failure_status};
use crate::output::merge::{HISTORIES_DIR, MergeReport, RUNS_DIR, history_part_path, merge_dir, run_part_path};
use crate::output::parquet_io::write_parquet;
use crate::run::RunResult;
use crate::solver::RunStatus;
use crate::stability::{SearchProgress, Watch};
use crate::study::{LoadedStudy, RunSpec, design_hash};

/// What a worker tells the collector: a run's progress, or its finished record.
enum Message {
    Running(u64, SearchProgress),
    Done(Result<RunRecord>),
}

/// The shortest interval between two progress messages of one run (a finished level
/// is always sent).
const PROGRESS_EVERY: Duration = Duration::from_millis(500);

#[derive(Debug, Clone)]
pub struct SweepOptions {
    pub out: PathBuf,
    /// Worker threads in all; 0: every core available to the process.
    pub threads: usize,
    pub shard: Shard,
    /// Stop at the first run whose status is a failure (see [`failure_status`]).
    pub fail_fast: bool,
    pub progress: ProgressMode,
}

/// What a sweep did.
#[derive(Debug, Clone, Default)]
pub struct SweepReport {
    /// Runs in the whole design.
    pub total: usize,
    pub in_shard: usize,
    /// Runs of the shard that the folder already held.
    pub skipped: usize,
    /// Runs finished by this invocation.
    pub ran: usize,
    /// (run index, status, message) of this invocation's failed runs.
    pub failed: Vec<(u64, String, Option<String>)>,
    /// Stopped by the stop flag (Ctrl-C) before every pending run had started.
    pub interrupted: bool,
    /// The run that stopped a `--fail-fast` sweep.
    pub fail_fast_stop: Option<u64>,
    /// Every run of the design (all shards) has its part in the folder.
    pub complete: bool,
    /// `runs.parquet` and `histories.parquet`, written when the sweep is complete.
    pub merged: Option<MergeReport>,
    pub workers: usize,
    pub threads_per_run: usize,
}

/// Runs the pending runs of `opts.shard` with [`crate::run::execute`].
pub fn run_sweep(
    loaded: &LoadedStudy,
    specs: &[RunSpec],
    opts: &SweepOptions,
    stop: &AtomicBool,
) -> Result<SweepReport> {
    run_sweep_with(loaded, specs, opts, stop, |s, watch| crate::run::execute_watched(&s.study, s.seed, watch))
}

/// [`run_sweep`] with another executor (tests inject failures with it); the executor
/// gets the run and where to send its progress.
pub fn run_sweep_with<F>(
    loaded: &LoadedStudy,
    specs: &[RunSpec],
    opts: &SweepOptions,
    stop: &AtomicBool,
    exec: F,
) -> Result<SweepReport>
where
    F: Fn(&RunSpec, Watch) -> Result<RunResult> + Sync,
{
    let out = &opts.out;
    for sub in [RUNS_DIR, HISTORIES_DIR] {
        let d = out.join(sub);
        std::fs::create_dir_all(&d).with_context(|| format!("cannot create the output folder {}", d.display()))?;
    }
    let plan = plan(out, specs, &design_hash(loaded), opts.shard)?;
    let threads = match opts.threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    };
    let workers = threads.min(plan.pending.len()).max(1);
    let per_run = (threads / workers).max(1);
    let schema = RowSchema::of(specs);
    let meta = row::metadata(loaded);
    let mut report = SweepReport {
        total: specs.len(),
        in_shard: plan.in_shard,
        skipped: plan.done_in_shard,
        workers,
        threads_per_run: per_run,
        ..SweepReport::default()
    };

    let shard = match opts.shard.is_all() {
        true => String::new(),
        false => format!(", shard {} has {}", opts.shard, plan.in_shard),
    };
    let header = format!(
        "{}: {} runs{shard}; {} already done, {} to run on {workers} worker(s) × {per_run} thread(s) → {}",
        loaded.study.name,
        specs.len(),
        plan.done_in_shard,
        plan.pending.len(),
        out.display()
    );
    let mut progress = Progress::start(opts.progress, &header, plan.pending.len() as u64);
    for s in &plan.skipped {
        progress.line(&format!("{}: unreadable, runs again ({})", s.path.display(), s.reason));
    }

    let halt = AtomicBool::new(false);
    let next = AtomicUsize::new(0);
    let mut fatal: Option<anyhow::Error> = None;
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel::<Message>();
        for w in 0..workers {
            let tx = tx.clone();
            let (halt, next, exec, schema, meta) = (&halt, &next, &exec, &schema, &meta);
            let pending = &plan.pending;
            let fail_fast = opts.fail_fast;
            scope.spawn(move || {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(per_run)
                    .thread_name(move |i| format!("iksph-worker{w}-{i}"))
                    .build();
                let pool = match pool {
                    Ok(p) => p,
                    Err(e) => {
                        let _ = tx.send(Message::Done(Err(anyhow::anyhow!("cannot start threads: {e}"))));
                        return;
                    }
                };
                while !stop.load(Ordering::SeqCst) && !halt.load(Ordering::SeqCst) {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    let Some(spec) = pending.get(k) else { break };
                    let throttle = Throttle::new(PROGRESS_EVERY);
                    let watch = |p: &SearchProgress| {
                        if throttle.due(p.level_done) {
                            let _ = tx.send(Message::Running(spec.run_index, *p));
                        }
                    };
                    let rec = run_one(spec, &pool, exec, &watch, (schema, meta), out);
                    // Halt here, not only in the collector, so this worker does not
                    // take another run before the collector has seen the failure.
                    let failed = rec.as_ref().map_or(true, |r| failure_status(&r.status));
                    if failed && (fail_fast || rec.is_err()) {
                        halt.store(true, Ordering::SeqCst);
                    }
                    if tx.send(Message::Done(rec)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut told = false;
        loop {
            match rx.recv_timeout(Duration::from_millis(200)) {
                Ok(Message::Running(run, p)) => progress.running(run, p),
                Ok(Message::Done(Ok(rec))) => {
                    report.ran += 1;
                    progress.record(&rec);
                    if failure_status(&rec.status) {
                        report.failed.push((rec.run_index, rec.status.clone(), rec.message));
                        if opts.fail_fast && report.fail_fast_stop.is_none() {
                            report.fail_fast_stop = Some(rec.run_index);
                            halt.store(true, Ordering::SeqCst);
                            progress.line("--fail-fast: stopping; runs in progress finish first");
                        }
                    }
                }
                Ok(Message::Done(Err(e))) => {
                    halt.store(true, Ordering::SeqCst);
                    fatal.get_or_insert(e);
                }
                Err(mpsc::RecvTimeoutError::Timeout) => progress.tick(),
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
            if stop.load(Ordering::SeqCst) && !told {
                told = true;
                progress.line(
                    "interrupted: runs in progress finish and are kept, no new ones start \
                     (Ctrl-C again quits at once); rerun the same command to resume",
                );
            }
        }
    });
    progress.finish();
    if let Some(e) = fatal {
        return Err(e);
    }
    report.interrupted = stop.load(Ordering::SeqCst) && report.ran < plan.pending.len();
    report.complete = all_parts_present(out, specs.len() as u64)?;
    if report.complete {
        report.merged = Some(merge_dir(out)?);
    }
    Ok(report)
}

/// Runs one spec on `pool`, catching errors and panics, and writes its parts.
fn run_one<F>(
    spec: &RunSpec,
    pool: &rayon::ThreadPool,
    exec: &F,
    watch: Watch,
    (schema, meta): (&RowSchema, &[(String, String)]),
    out: &Path,
) -> Result<RunRecord>
where
    F: Fn(&RunSpec, Watch) -> Result<RunResult> + Sync,
{
    let (outcome, wall) = execute_caught(spec, pool, exec, watch);
    let rec = row::record(schema, spec, outcome.as_ref(), wall)?;
    write_parts(out, &rec, meta)?;
    Ok(rec)
}

/// Runs one spec on `pool`: its result, or the error or panic as a [`Failure`], and
/// the wall seconds it took; `watch` hears its progress.
pub fn execute_caught<F>(
    spec: &RunSpec,
    pool: &rayon::ThreadPool,
    exec: &F,
    watch: Watch,
) -> (Result<RunResult, Failure>, f64)
where
    F: Fn(&RunSpec, Watch) -> Result<RunResult> + Sync,
{
    let started = Instant::now();
    let caught = catch_unwind(AssertUnwindSafe(|| pool.install(|| exec(spec, watch))));
    let wall = started.elapsed().as_secs_f64();
    let outcome = match caught {
        Ok(Ok(result)) => Ok(result),
        Ok(Err(e)) => Err(Failure { status: RunStatus::Error, message: format!("{e:#}") }),
        Err(payload) => Err(Failure {
            status: RunStatus::Panic,
            message: format!(
                "iksph panicked: {} (a bug: please report it with `iksph reproduce`)",
                panic_message(payload.as_ref())
            ),
        }),
    };
    (outcome, wall)
}

/// Writes the history first and the run part last: the run part marks the run done.
pub fn write_parts(out: &Path, rec: &RunRecord, meta: &[(String, String)]) -> Result<()> {
    let hist = history_part_path(out, rec.run_index);
    match &rec.history {
        Some(h) if !h.columns.is_empty() => write_parquet(&hist, h, meta)?,
        // No history (an error): drop one left by an earlier attempt at this run.
        _ => match std::fs::remove_file(&hist) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(e).with_context(|| format!("cannot remove {}", hist.display()));
            }
            _ => {}
        },
    }
    write_parquet(&run_part_path(out, rec.run_index), &rec.row, meta)
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".into()
    }
}

/// Whether `runs/` has a part named for every run index below `n` (names only:
/// merge parses them, and reports the ones that do not parse).
fn all_parts_present(out: &Path, n: u64) -> Result<bool> {
    let dir = out.join(RUNS_DIR);
    let mut seen = vec![false; n as usize];
    for entry in std::fs::read_dir(&dir).with_context(|| format!("cannot list {}", dir.display()))? {
        let name = entry?.file_name();
        let name = name.to_string_lossy();
        if let Some(i) = name.strip_suffix(".parquet").and_then(|s| s.parse::<u64>().ok())
            && i < n
        {
            seen[i as usize] = true;
        }
    }
    Ok(seen.iter().all(|&s| s))
}
