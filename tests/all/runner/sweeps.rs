//! Sweeps: expand, resume after SIGKILL and Ctrl-C, shards, threads, failed runs.

use super::*;

#[test]
fn expand_lists_every_run_with_common_random_numbers() {
    let dir = scratch("runner/expand");
    let study = write_study(&dir, STUDY);
    let o = ok(&["expand", s(&study), "--format", "csv"]);
    let csv = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), N_RUNS + 1, "{csv}");
    assert_eq!(lines[0], "run_index,case_id,replicate,sample,seed,seed_u64,material.density,material.youngs_modulus");
    let rows: Vec<Vec<&str>> = lines[1..].iter().map(|l| l.split(',').collect()).collect();
    // Replicate r of sample k has the same seed and parameters in every case.
    for r in &rows[..4] {
        let twin = &rows[r[0].parse::<usize>().unwrap() + 4];
        assert_eq!((r[1], twin[1]), ("0", "1"));
        assert_eq!((r[2], r[3], r[4], r[7]), (twin[2], twin[3], twin[4], twin[7]));
    }
    let seeds: std::collections::BTreeSet<&str> = rows.iter().map(|r| r[4]).collect();
    assert_eq!(seeds.len(), 4, "one seed per (sample, replicate)");
    assert!(iksph(&["expand", s(&study), "--format", "parquet"]).status.code() != Some(0));
    let pq = dir.join("runs.parquet");
    ok(&["expand", s(&study), "--format", "parquet", "--output", s(&pq), "--shard", "1/3"]);
    let t = read_parquet(&pq).unwrap().0;
    assert_eq!(t.column("run_index"), Some(&ColumnData::U64(vec![1, 4, 7])));
}

#[test]
fn a_sweep_killed_part_way_resumes_to_the_same_table() {
    let dir = scratch("runner/killed");
    let study = write_study(&dir, &long_study());
    let out = dir.join("out");
    let args = ["run", s(&study), "--out", s(&out), "--threads", "1", "--quiet"];
    let mut child = command(&args).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    wait_for_parts(&mut child, &out, 2);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let done = parts(&out);
    assert!((2..N_LONG).contains(&done), "{done} parts when killed");
    assert!(!out.join("runs.parquet").exists());
    let o = ok(&["run", s(&study), "--out", s(&out), "--threads", "1"]);
    let log = String::from_utf8_lossy(&o.stderr);
    assert!(log.contains(&format!("{done} already done")), "{log}");
    assert_same_as(long_reference(), &out, N_LONG);
}

#[test]
fn ctrl_c_stops_cleanly_and_keeps_finished_runs() {
    let dir = scratch("runner/ctrl_c");
    let study = write_study(&dir, &long_study());
    let out = dir.join("out");
    let args = ["run", s(&study), "--out", s(&out), "--threads", "1"];
    let mut child = command(&args).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
    wait_for_parts(&mut child, &out, 1);
    let pid = child.id().to_string();
    assert!(Command::new("kill").args(["-INT", &pid]).status().unwrap().success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("interrupted"));
    let done = parts(&out);
    assert!((1..N_LONG).contains(&done), "{done}");
    let stray =
        std::fs::read_dir(out.join("runs")).unwrap().any(|e| e.unwrap().file_name().to_string_lossy().starts_with('.'));
    assert!(!stray, "no temporary files are left");
    ok(&["run", s(&study), "--out", s(&out), "--threads", "1", "--quiet"]);
    assert_same_as(long_reference(), &out, N_LONG);
}

#[test]
fn three_shards_merge_to_the_unsharded_table() {
    let dir = scratch("runner/shards");
    let study = write_study(&dir, STUDY);
    let out = dir.join("out");
    for shard in ["0/3", "1/3", "2/3"] {
        assert!(!out.join("runs.parquet").exists(), "no shard merges before the last");
        ok(&["run", s(&study), "--out", s(&out), "--threads", "1", "--shard", shard, "--quiet"]);
    }
    assert_same_runs(&out); // merged by the last shard
    std::fs::remove_file(out.join("runs.parquet")).unwrap();
    ok(&["merge", s(&out)]);
    assert_same_runs(&out);
    let o = ok(&["status", s(&out)]);
    let st = String::from_utf8_lossy(&o.stdout);
    assert!(st.contains("8 runs") && st.contains("no_failure 8") && st.contains("up to date"), "{st}");
}

#[test]
fn shards_default_from_slurm_array_variables() {
    let dir = scratch("runner/slurm");
    let study = write_study(&dir, STUDY);
    let out = dir.join("out");
    let o = command(&["run", s(&study), "--out", s(&out), "--threads", "1", "--quiet"])
        .env("SLURM_ARRAY_TASK_ID", "2")
        .env("SLURM_ARRAY_TASK_COUNT", "3")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let mut done: Vec<String> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    done.sort();
    assert_eq!(done, ["2.parquet", "5.parquet"]);
}

#[test]
fn two_threads_give_the_same_table_as_one() {
    let dir = scratch("runner/threads");
    let study = write_study(&dir, STUDY);
    let out = dir.join("out");
    ok(&["run", s(&study), "--out", s(&out), "--threads", "2", "--quiet"]);
    assert_same_runs(&out);
}

/// Run 0 asks for 3.2e7 fissures (above the generator's limit): `execute` errors.
const ERRORING: &str = "\
name: runner-errors
seed: 5
scene: {kind: column, width: 0.4, height: 0.8, spacing: 0.1}
material: {model: elastic, density: 2000.0, youngs_modulus: 1.0e8, poisson_ratio: 0.3}
gravity: 9.81
fissures: {density: 1.0, length: 0.2, dip: 30.0, friction_angle: 30, cohesion: 0}
run: {max_steps: 50, output_every: 10}
design:
  grid: {fissures.density: [1.0e8, 1.0]}
";

#[test]
fn a_run_that_errors_is_a_row_and_another_design_is_refused() {
    let dir = scratch("runner/errors");
    let study = write_study(&dir, ERRORING);
    let out = dir.join("out");
    let o = ok(&["run", s(&study), "--out", s(&out), "--threads", "1"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("run 0: error"), "{}", text(&o));
    let t = read_parquet(&out.join("runs.parquet")).unwrap().0;
    let status = t.column("status").unwrap();
    assert_eq!(status, &ColumnData::Str(vec!["error".into(), "not_converged".into()]));
    let Some(ColumnData::OptStr(err)) = t.column("error") else { panic!() };
    assert!(err[0].as_deref().unwrap().contains("exceeds"), "{err:?}");
    assert_eq!(t.column("sf"), Some(&ColumnData::OptF64(vec![None, None])));
    assert_eq!(t.column("steps"), Some(&ColumnData::OptI64(vec![None, Some(50)])));
    assert!(!out.join("histories/0.parquet").exists() && out.join("histories/1.parquet").exists());

    // Same study again: nothing to do. Another design into the same folder: refused.
    let o = ok(&["run", s(&study), "--out", s(&out)]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("2 already done, 0 to run"));
    let o = iksph(&["run", s(&study), "--out", s(&out), "--set", "fissures.length=0.3"]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("another design") && e.contains("--out"), "{e}");

    // --fail-fast stops at run 0 and does not start run 1.
    let ff = dir.join("fail_fast");
    let o = iksph(&["run", s(&study), "--out", s(&ff), "--threads", "1", "--fail-fast", "--quiet"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(ff.join("runs/0.parquet").exists() && !ff.join("runs/1.parquet").exists());
    assert!(!ff.join("runs.parquet").exists());
}

#[test]
fn a_panicking_run_is_a_row() {
    use iksph::runner::{ProgressMode, Shard, SweepOptions, run_sweep_with};
    let dir = scratch("runner/panic");
    let loaded = iksph::study::load_study_str(STUDY, "runner-test.yaml", &[]).unwrap();
    let specs = iksph::study::expand(&loaded).unwrap();
    let opts = SweepOptions {
        out: dir.join("out"),
        threads: 2,
        shard: Shard::ALL,
        fail_fast: false,
        progress: ProgressMode::Quiet,
    };
    let stop = std::sync::atomic::AtomicBool::new(false);
    let report = run_sweep_with(&loaded, &specs, &opts, &stop, |spec, _watch| match spec.run_index {
        1 => panic!("injected failure"),
        3 => anyhow::bail!("injected error"),
        _ => iksph::run::execute(&spec.study, spec.seed),
    })
    .unwrap();
    assert!(report.complete && report.merged.is_some());
    let mut failed = report.failed.clone();
    failed.sort_by_key(|f| f.0);
    assert_eq!(failed.iter().map(|f| (f.0, f.1.as_str())).collect::<Vec<_>>(), [(1, "panic"), (3, "error")]);
    assert!(failed[0].2.as_deref().unwrap().contains("injected failure"));
    let t = read_parquet(&opts.out.join("runs.parquet")).unwrap().0;
    let Some(ColumnData::Str(status)) = t.column("status") else { panic!() };
    assert_eq!(status.iter().filter(|s| *s == "no_failure").count(), N_RUNS - 2);
}

/// A single run (no design) shows its search in the log while it runs: every level
/// with its factor and steps, and the bracket (issue 10 §3: not just "0/1 runs").
#[test]
fn a_single_run_logs_its_levels() {
    let dir = scratch("runner/single-progress");
    let single = STUDY.split("design:").next().unwrap();
    let study = write_study(&dir, single);
    let out = command(&["run", study.to_str().unwrap(), "--out", dir.join("out").to_str().unwrap(), "--threads", "1"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(log.contains("geostatic, F = 1.000:"), "{log}");
    let levels: Vec<&str> = log.lines().filter(|l| l.contains("] level ")).collect();
    assert!(levels.len() >= 2, "{log}");
    assert!(levels[0].contains("level 1, F = 1.000:") && levels[0].contains("done; SF ≥ 1"), "{log}");
    assert!(levels.iter().all(|l| l.contains(" steps")), "{log}");
}
