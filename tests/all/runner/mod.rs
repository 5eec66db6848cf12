//! The study runner end to end, mostly through the `iksph` binary: expand, resume
//! after SIGKILL and Ctrl-C, shards, thread counts, failed runs, refused designs,
//! reproduce, summarize, and polars reading the tables back.
//!
//! The study is a tiny elastic column with two random fissures and a gravity-increase
//! search capped at 2 (an elastic body cannot fail: status `no_failure`, sf = 2): about
//! 0.1 s a run, slow enough to interrupt part way, fast enough for the whole file to
//! take seconds.

mod sweeps;
mod tables;

use crate::common::{command, iksph, s, scratch, text};
use iksph::output::parquet_io::{read_parquet, write_parquet};
use iksph::output::table::{ColumnData, Table};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// 2 cases × 2 samples × 2 replicates = 8 runs.
const STUDY: &str = "\
name: runner-test
seed: 11
scene: {kind: column, width: 0.4, height: 0.8, spacing: 0.1}
material: {model: elastic, density: 2000.0, youngs_modulus: 1.0e8, poisson_ratio: 0.3}
gravity: 9.81
fissures: {count: 2, length: {uniform: {min: 0.1, max: 0.3}}, dip: {uniform: {min: 0.0, max: 90.0}}, friction_angle: 30, cohesion: 0}
analysis: {method: gravity_increase, max_factor: 2.0}
numerics: {equilibrium_tolerance: 1.0e-3}
run: {max_steps: 400, output_every: 50}
design:
  grid: {material.density: [2000.0, 2600.0]}
  sample:
    method: latin_hypercube
    n: 2
    params: {material.youngs_modulus: {uniform: {min: 0.8e8, max: 1.2e8}}}
  replicates: 2
";
const N_RUNS: usize = 8;

/// The same study with 32 runs, for the tests that interrupt a sweep part way: they
/// stop it once 1 or 2 runs are done, and with 30 more to go no machine finishes the
/// sweep between that check and the signal (with 8, a fast one could).
fn long_study() -> String {
    STUDY.replace("  replicates: 2\n", "  replicates: 8\n")
}
const N_LONG: usize = 32;

fn write_study(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("study.yaml");
    std::fs::write(&p, text).unwrap();
    p
}

fn ok(args: &[&str]) -> Output {
    let o = iksph(args);
    assert!(o.status.success(), "iksph {args:?} failed\n{}", text(&o));
    o
}

/// A table without its wall-clock columns.
fn table(path: &Path) -> Table {
    read_parquet(path).unwrap().0.without_columns(&["wall_seconds"])
}

fn parts(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("runs")).map_or(0, |d| {
        d.filter(|e| {
            let n = e.as_ref().unwrap().file_name();
            let n = n.to_string_lossy();
            n.ends_with(".parquet") && !n.starts_with('.')
        })
        .count()
    })
}

/// An uninterrupted sweep of `text` in `dir`.
fn uninterrupted(name: &str, text: &str) -> PathBuf {
    let dir = scratch(name);
    let study = write_study(&dir, text);
    let out = dir.join("out");
    ok(&["run", s(&study), "--out", s(&out), "--threads", "1", "--quiet"]);
    out
}

/// The uninterrupted sweep every other one is compared with, run once.
fn reference() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| uninterrupted("runner/reference", STUDY))
}

/// The same for `long_study`.
fn long_reference() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| uninterrupted("runner/reference-long", &long_study()))
}

fn assert_same_runs(dir: &Path) {
    assert_same_as(reference(), dir, N_RUNS);
}

fn assert_same_as(reference: &Path, dir: &Path, n: usize) {
    let (want, got) = (table(&reference.join("runs.parquet")), table(&dir.join("runs.parquet")));
    assert_eq!(want.n_rows(), n);
    assert!(want.bit_eq(&got), "runs.parquet differs:\n{want:?}\n{got:?}");
    let (want, got) = (table(&reference.join("histories.parquet")), table(&dir.join("histories.parquet")));
    assert!(want.bit_eq(&got), "histories.parquet differs");
}

/// Waits until `dir/runs` has at least `n` parts (or the child ends).
fn wait_for_parts(child: &mut std::process::Child, dir: &Path, n: usize) {
    let deadline = Instant::now() + Duration::from_secs(60);
    while parts(dir) < n && child.try_wait().unwrap().is_none() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(2));
    }
}
