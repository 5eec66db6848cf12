//! Helpers shared by the integration tests.
#![allow(dead_code)] // each test module uses a different part

use iksph::output::parquet_io::read_parquet;
use iksph::output::table::{ColumnData, Table};
use iksph::run::{RunResult, execute};
use iksph::study::{expand, load_study};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub const BIN: &str = env!("CARGO_BIN_EXE_iksph");

/// Loads a shipped study with overrides, checks it is one run, and runs it.
pub fn run_study(path: &str, overrides: &[&str]) -> RunResult {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sets: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let loaded = load_study(&root.join(path), &sets).unwrap_or_else(|e| panic!("{e}"));
    let specs = expand(&loaded).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(specs.len(), 1);
    execute(&specs[0].study, specs[0].seed).expect("run")
}

pub fn figure(r: &RunResult, name: &str) -> f64 {
    r.figures.get(name).and_then(|v| v.as_f64()).unwrap_or_else(|| panic!("figure {name} missing: {:?}", r.figures))
}

/// Runs `f` on a rayon pool of `threads` workers.
pub fn with_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(f)
}

/// A fresh, empty folder `name` (it may hold a `/`) under the target's scratch space;
/// the process id keeps two test processes on one target folder apart.
pub fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("iksph-{}", std::process::id())).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `c` without the variables of an enclosing SLURM job (they would shard a sweep).
pub fn without_slurm(mut c: Command) -> Command {
    for k in ["SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN", "SLURM_CPUS_PER_TASK"] {
        c.env_remove(k);
    }
    c
}

/// `iksph ARGS`, outside any SLURM job.
pub fn command(args: &[&str]) -> Command {
    let mut c = without_slurm(Command::new(BIN));
    c.args(args);
    c
}

/// `iksph run STUDY` (a path under the crate) on two threads into `dir` with `--set`
/// overrides, outside any SLURM job: its runs table and its levels (histories) table.
pub fn sweep(study: &str, dir: &Path, overrides: &[&str]) -> (Table, Table) {
    let study = Path::new(env!("CARGO_MANIFEST_DIR")).join(study);
    let mut c = command(&["run", s(&study), "--quiet", "--threads", "2", "--out", s(dir)]);
    for o in overrides {
        c.args(["--set", o]);
    }
    let out = c.output().unwrap();
    assert!(out.status.success(), "{}", text(&out));
    let runs = read_parquet(&dir.join("runs.parquet")).unwrap().0;
    let levels = read_parquet(&dir.join("histories.parquet")).unwrap().0;
    (runs, levels)
}

/// Every level converged, ran away, needed no relaxation (`elastic`) or, in a study that
/// sets `analysis.creep_window`, was judged at the end of that window of simulated time:
/// no verdict from a relaxation that ran out of steps (`max_steps`, which would make the
/// verdict depend on the spacing).
pub fn assert_levels_converge_or_run_away(levels: &Table) {
    let Some(ColumnData::Str(reasons)) = levels.column("stop_reason") else { panic!("stop_reason column") };
    let judged = ["converged", "runaway", "elastic", "creep_window"];
    assert!(reasons.iter().all(|r| judged.contains(&r.as_str())), "no level runs out of steps: {reasons:?}");
}

pub fn iksph(args: &[&str]) -> Output {
    command(args).output().unwrap()
}

/// A finished command's status and output, for an assertion message.
pub fn text(o: &Output) -> String {
    format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}
