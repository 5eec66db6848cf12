//! `iksph slurm`: the scripts it writes, run by bash as SLURM would run them, give
//! the same tables as one local process; its errors are clear. The comparison is
//! also what `tests/slurm/run.sh` uses after a real SLURM ran the scripts
//! (`cluster_folder_equals_local_folder`, ignored unless that script runs it).

use crate::common::{command, iksph, s, scratch, text, without_slurm};
use iksph::output::parquet_io::read_parquet;
use std::path::{Path, PathBuf};
use std::process::Command;

/// 2 cases × 3 replicates = 6 runs of a tiny elastic column with two random fissures
/// and a gravity-increase search capped at 2 (status `no_failure`, sf = 2), ~0.1 s each.
const STUDY: &str = "\
name: slurm-test
seed: 5
scene: {kind: column, width: 0.4, height: 0.8, spacing: 0.1}
material: {model: elastic, density: 2000.0, youngs_modulus: 1.0e8, poisson_ratio: 0.3}
gravity: 9.81
fissures: {count: 2, length: {uniform: {min: 0.1, max: 0.3}}, dip: {uniform: {min: 0.0, max: 90.0}}, friction_angle: 30, cohesion: 0}
analysis: {method: gravity_increase, max_factor: 2.0}
numerics: {equilibrium_tolerance: 1.0e-3}
run: {max_steps: 400, output_every: 50}
design:
  grid: {material.density: [2000.0, 2600.0]}
  replicates: 3
";

/// The columns that hold wall-clock time, which no rerun reproduces.
const TIMING: &[&str] = &["wall_seconds"];

/// `runs.parquet` and `histories.parquet` of two sweep folders agree bit for bit,
/// metadata included, apart from the timing columns. Returns the number of runs.
fn assert_same_sweep(want: &Path, got: &Path) -> usize {
    let mut runs = 0;
    for file in ["runs.parquet", "histories.parquet"] {
        let (a, meta_a) = read_parquet(&want.join(file)).unwrap_or_else(|e| panic!("{}: {e:#}", want.display()));
        let (b, meta_b) = read_parquet(&got.join(file)).unwrap_or_else(|e| panic!("{}: {e:#}", got.display()));
        assert_eq!(a.names(), b.names(), "{file}: columns differ");
        for t in TIMING {
            assert!(file != "runs.parquet" || a.column(t).is_some(), "{file} has no {t} column");
        }
        let (a, b) = (a.without_columns(TIMING), b.without_columns(TIMING));
        assert!(a.bit_eq(&b), "{file} differs apart from {TIMING:?}:\n{a:?}\n{b:?}");
        assert_eq!(meta_a, meta_b, "{file}: metadata differ");
        if file == "runs.parquet" {
            runs = a.n_rows();
        }
    }
    runs
}

#[test]
fn array_tasks_run_by_bash_give_the_table_of_one_local_process() {
    let dir = scratch("slurm/bash-array");
    let study = dir.join("study.yaml");
    std::fs::write(&study, STUDY).unwrap();
    let (local, out) = (dir.join("local"), dir.join("cluster"));
    let set = ["--set", "fissures.count=3"];
    let o = iksph(&[&["run", s(&study), "--out", s(&local), "--threads", "1", "--quiet"], &set[..]].concat());
    assert!(o.status.success(), "{}", text(&o));

    let o = iksph(&[&["slurm", s(&study), "--tasks", "3", "--out", s(&out), "--time", "5"], &set[..]].concat());
    assert!(o.status.success(), "{}", text(&o));
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(said.contains("3 tasks, 2 runs each") && said.contains("sbatch --dependency=afterok:"), "{said}");
    let script = |name: &str| out.join("slurm").join(name);
    for task in ["2", "0", "1"] {
        let o = without_slurm(Command::new("bash"))
            .arg(script("array.sbatch"))
            .env("SLURM_ARRAY_TASK_ID", task)
            .env("SLURM_CPUS_PER_TASK", "1")
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(o.status.success(), "task {task}: {}", text(&o));
        assert!(String::from_utf8_lossy(&o.stdout).contains("ran 2 run(s)"), "{}", text(&o));
    }
    // The last task merged; the merge job writes the same tables again.
    std::fs::remove_file(out.join("runs.parquet")).unwrap();
    let o = without_slurm(Command::new("bash")).arg(script("merge.sbatch")).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("missing       0"), "{}", text(&o));
    assert_eq!(assert_same_sweep(&local, &out), 6);

    // Writing the scripts again over a finished folder says so and changes nothing.
    let before = std::fs::read(script("array.sbatch")).unwrap();
    let o = iksph(&[&["slurm", s(&study), "--tasks", "3", "--out", s(&out), "--time", "5"], &set[..]].concat());
    assert!(String::from_utf8_lossy(&o.stdout).contains("6 of 6 runs are already in"), "{}", text(&o));
    assert_eq!(std::fs::read(script("array.sbatch")).unwrap(), before);
}

#[test]
fn bad_requests_are_refused_with_the_reason() {
    let dir = scratch("slurm/errors");
    let study = dir.join("study.yaml");
    std::fs::write(&study, STUDY).unwrap();
    let single = dir.join("single.yaml");
    std::fs::write(&single, STUDY.split("design:").next().unwrap()).unwrap();
    let out = dir.join("out");
    let empty_path = dir.join("no-bin");
    std::fs::create_dir_all(&empty_path).unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--tasks", "0"], "--tasks 0: allowed 1 ≤ N ≤ 6"),
        (&["--tasks", "7"], "the design has 6 runs"),
        (&["--tasks", "2", "--time", "1:75:00"], "minutes and seconds must be below 60"),
        (&["--tasks", "2", "--time", "2h"], "expected MM, MM:SS, HH:MM:SS"),
        (&["--tasks", "2", "--partition", "a b"], "expected a partition name"),
        (&["--tasks", "2", "--sbatch", "mem=2G"], "expected one sbatch option"),
        (&["--tasks", "2", "--set", "material.poisson_ratio=0.5"], "material.poisson_ratio"),
    ];
    for (extra, want) in cases {
        let o = iksph(&[&["slurm", s(&study), "--out", s(&out)], *extra].concat());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", text(&o));
        assert!(err.contains(want) && !err.contains("panicked"), "{extra:?}: want {want:?}\n{}", text(&o));
    }
    let o = iksph(&["slurm", s(&single), "--tasks", "1", "--out", s(&out)]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("has no `design`"), "{}", text(&o));

    // Without sbatch the scripts are still written, and the error says what to do.
    let o = command(&[])
        .args(["slurm", s(&study), "--tasks", "2", "--out", s(&out), "--submit"])
        .env("PATH", &empty_path)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("sbatch not found on PATH"), "{}", text(&o));
    assert!(out.join("slurm/array.sbatch").exists() && out.join("slurm/merge.sbatch").exists());

    // A folder that holds another design is refused before anything is submitted.
    let other = dir.join("other.yaml");
    std::fs::write(&other, STUDY.replace("seed: 5", "seed: 6")).unwrap();
    let o = iksph(&["run", s(&other), "--out", s(&out), "--threads", "1", "--quiet", "--shard", "0/6"]);
    assert!(o.status.success(), "{}", text(&o));
    let o = iksph(&["slurm", s(&study), "--tasks", "2", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("holds runs of another design"), "{}", text(&o));
}

/// Run by tests/slurm/run.sh after a real SLURM ran a sweep: the folder it merged
/// (IKSPH_SLURM_CLUSTER) equals a local single-process run (IKSPH_SLURM_LOCAL).
#[test]
#[ignore = "needs the folders tests/slurm/run.sh makes"]
fn cluster_folder_equals_local_folder() {
    let var = |k: &str| std::env::var(k).unwrap_or_else(|_| panic!("{k} is not set: run tests/slurm/run.sh"));
    let (local, cluster) = (PathBuf::from(var("IKSPH_SLURM_LOCAL")), PathBuf::from(var("IKSPH_SLURM_CLUSTER")));
    let n = assert_same_sweep(&local, &cluster);
    println!("{}: {n} runs equal {} apart from {TIMING:?}", cluster.display(), local.display());
}
