//! `iksph slurm STUDY.yaml --tasks N`: a sweep as a SLURM job array.
//!
//! Writes two batch scripts into `DIR/slurm/`: `array.sbatch`, an array of N tasks
//! where task I runs `iksph run --shard I/N` into DIR, and `merge.sbatch`, which runs
//! `iksph merge DIR` once every task ended ok (`afterok`). `--submit` hands both to
//! `sbatch`. The scripts name the binary, the study and DIR by absolute path and
//! repeat the `--set` overrides, so they run the same sweep from any directory.
//! Resubmitting resumes: a task skips the runs whose parts DIR already holds.

use crate::output::atomic;
use crate::output::merge::scan_done_runs;
use crate::runner::check_folder;
use crate::study::design_hash;
use anyhow::{Context, Result, bail};
use clap::Args;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// The study file (YAML); it must have a `design`.
    pub study: PathBuf,
    /// Array tasks: task I runs the runs with run_index % N == I. At least 1, at
    /// most the number of runs.
    #[arg(long, value_name = "N")]
    pub tasks: u64,
    /// SLURM partition of both jobs (default: the cluster's default partition).
    #[arg(long, value_name = "P")]
    pub partition: Option<String>,
    /// Time limit of each task, in SLURM's formats: MM, MM:SS, HH:MM:SS, D-HH,
    /// D-HH:MM, D-HH:MM:SS, or UNLIMITED (default: the partition's). A task that hits
    /// it keeps the runs it finished; resubmit to run the rest.
    #[arg(long, value_name = "T")]
    pub time: Option<String>,
    /// CPUs of each task; `iksph run --threads` gets them (one run per CPU while
    /// the task has more runs than CPUs).
    #[arg(long, value_name = "C", default_value_t = 1)]
    pub cpus_per_task: u32,
    /// Sweep folder, shared by every task (default: outputs/<study name>/). It must
    /// be on a file system that the compute nodes see.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a key of the study (validated now, passed on to every task).
    #[arg(long = "set", value_name = "DOTTED.KEY=VALUE")]
    pub set: Vec<String>,
    /// An extra #SBATCH option for both jobs, e.g. --sbatch=--account=geo
    /// --sbatch=--mem-per-cpu=2G (repeatable).
    #[arg(long = "sbatch", value_name = "OPTION", allow_hyphen_values = true)]
    pub sbatch: Vec<String>,
    /// Submit both jobs with sbatch and print their job ids.
    #[arg(long)]
    pub submit: bool,
}

/// Everything the two scripts say.
#[derive(Debug, Clone, PartialEq)]
pub struct Scripts {
    pub name: String,
    pub binary: String,
    pub study: String,
    pub out: String,
    pub tasks: u64,
    pub runs: u64,
    pub partition: Option<String>,
    pub time: Option<String>,
    pub cpus_per_task: u32,
    pub set: Vec<String>,
    pub sbatch: Vec<String>,
}

/// The merge job's time limit: short, since it only reads and writes tables.
const MERGE_SECONDS: u64 = 30 * 60;

pub fn slurm(args: SlurmArgs) -> Result<ExitCode> {
    let Some((loaded, specs)) = super::load_and_expand(&args.study, &args.set) else {
        return Ok(ExitCode::from(2));
    };
    if loaded.study.design.is_none() {
        bail!("{}: has no `design`: a single run needs no cluster; use `iksph run`", args.study.display());
    }
    let runs = specs.len() as u64;
    if args.tasks < 1 || args.tasks > runs {
        bail!("--tasks {}: allowed 1 ≤ N ≤ {runs} (the design has {runs} runs)", args.tasks);
    }
    if args.cpus_per_task < 1 {
        bail!("--cpus-per-task 0: allowed C ≥ 1");
    }
    if let Some(t) = &args.time {
        time_seconds(t)?;
    }
    if let Some(p) = &args.partition
        && (p.is_empty() || !p.chars().all(|c| c.is_ascii_alphanumeric() || "_-.,".contains(c)))
    {
        bail!("--partition {p:?}: expected a partition name (letters, digits, _ - .), or a comma-separated list");
    }
    for o in &args.sbatch {
        if !o.starts_with('-') || o.contains('\n') {
            bail!("--sbatch {o:?}: expected one sbatch option such as --sbatch=--account=geo");
        }
    }
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("outputs").join(&loaded.study.name));
    let logs = out.join("slurm").join("logs");
    std::fs::create_dir_all(&logs).with_context(|| format!("creating {}", logs.display()))?;
    let out = absolute(&out)?;
    check_folder(&out, &design_hash(&loaded))?;
    let exe = std::env::current_exe().context("cannot tell where the iksph binary is")?;
    let scripts = Scripts {
        name: loaded.study.name.clone(),
        binary: text(&absolute(&exe)?)?,
        study: text(&absolute(&args.study)?)?,
        out: text(&out)?,
        tasks: args.tasks,
        runs,
        partition: args.partition.clone(),
        time: args.time.clone(),
        cpus_per_task: args.cpus_per_task,
        set: args.set.clone(),
        sbatch: args.sbatch.clone(),
    };
    if scripts.out.chars().any(|c| c.is_whitespace() || "\"'\\%".contains(c)) {
        bail!(
            "{}: #SBATCH --output cannot name a folder with spaces, quotes, \\ or %; choose another --out",
            out.display()
        );
    }
    let (array, merge) = (out.join("slurm").join("array.sbatch"), out.join("slurm").join("merge.sbatch"));
    for (path, body) in [(&array, scripts.array_script()), (&merge, scripts.merge_script())] {
        atomic::write_atomic(path, |f| Ok(f.write_all(body.as_bytes())?))?;
    }
    let done = scan_done_runs(&out)?.done.iter().filter(|d| d.run_index < runs).count();
    println!(
        "wrote {} ({} tasks, {}) and {}",
        array.display(),
        args.tasks,
        per_task(runs, args.tasks),
        merge.display()
    );
    if done > 0 {
        println!("{done} of {runs} runs are already in {}: the tasks skip them", out.display());
    }
    if !args.submit {
        println!(
            "submit: sbatch {}\n        sbatch --dependency=afterok:<array job id> {}\n(or add --submit)",
            array.display(),
            merge.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    let array_id = sbatch(&[], &array)?;
    let merge_id = sbatch(&[format!("--dependency=afterok:{array_id}")], &merge).with_context(|| {
        format!(
            "array job {array_id} is submitted, the merge job is not: submit it with `sbatch \
             --dependency=afterok:{array_id} {}`, or run `iksph merge {}` when the tasks are done",
            merge.display(),
            out.display()
        )
    })?;
    println!("array job {array_id}: tasks 0-{}, logs {}/{array_id}_<task>.out", args.tasks - 1, logs_text(&out));
    println!("merge job {merge_id}: iksph merge after every task ended ok (afterok:{array_id})");
    println!("watch: squeue -j {array_id},{merge_id}; iksph status {}", out.display());
    Ok(ExitCode::SUCCESS)
}

impl Scripts {
    fn directives(&self, job_name: &str, time: Option<&str>, output: &str) -> String {
        let mut s = format!("#SBATCH --job-name={job_name}\n");
        if let Some(p) = &self.partition {
            s += &format!("#SBATCH --partition={p}\n");
        }
        if let Some(t) = time {
            s += &format!("#SBATCH --time={t}\n");
        }
        for o in &self.sbatch {
            s += &format!("#SBATCH {o}\n");
        }
        s + &format!("#SBATCH --output={}/{output}\n", logs_text(Path::new(&self.out)))
    }

    /// `array.sbatch`: task I runs shard I/N of the design into the sweep folder.
    pub fn array_script(&self) -> String {
        let (n, out) = (self.tasks, &self.out);
        let mut cmd = format!("exec {} run {} --out {}", quote(&self.binary), quote(&self.study), quote(out));
        cmd += &format!(
            " \\\n  --shard \"${{SLURM_ARRAY_TASK_ID}}/{n}\" --threads \"${{SLURM_CPUS_PER_TASK:-{}}}\"",
            self.cpus_per_task
        );
        for s in &self.set {
            cmd += &format!(" \\\n  --set {}", quote(s));
        }
        format!(
            "#!/bin/bash\n\
             # Sweep `{name}` as a SLURM job array, written by `iksph slurm` (iksph {version}).\n\
             # {runs} runs in {n} tasks: task I runs the runs with run_index % {n} == I ({per}),\n\
             # all into {out}.\n\
             # Submit: sbatch THIS_FILE, then sbatch --dependency=afterok:<array job id> merge.sbatch\n\
             # (`iksph slurm ... --submit` does both). Resume after a time limit or a cancel:\n\
             # submit both again; each task skips the runs already in the folder.\n\
             #SBATCH --array=0-{last}\n\
             #SBATCH --cpus-per-task={cpus}\n\
             {directives}\
             set -euo pipefail\n\
             : \"${{SLURM_ARRAY_TASK_ID:?submit this script with sbatch: it is a job array}}\"\n\
             {cmd}\n",
            name = self.name,
            version = env!("CARGO_PKG_VERSION"),
            runs = self.runs,
            per = per_task(self.runs, n),
            last = n - 1,
            cpus = self.cpus_per_task,
            directives = self.directives(&format!("iksph-{}", self.name), self.time.as_deref(), "%A_%a.out"),
        )
    }

    /// `merge.sbatch`: compacts the folder once every task ended ok.
    pub fn merge_script(&self) -> String {
        let merge_time = match self.time.as_deref().map(time_seconds) {
            Some(Ok(Some(t))) if t < MERGE_SECONDS => self.time.clone().unwrap_or_default(),
            _ => format!("{:02}:{:02}:00", MERGE_SECONDS / 3600, MERGE_SECONDS / 60 % 60),
        };
        format!(
            "#!/bin/bash\n\
             # Merges the sweep `{name}` in {out} into runs.parquet and histories.parquet,\n\
             # written by `iksph slurm`. Submit after the array:\n\
             #   sbatch --dependency=afterok:<array job id> THIS_FILE\n\
             # If a task fails, times out or is cancelled, SLURM cancels this job\n\
             # (reason DependencyNeverSatisfied) rather than leaving it pending.\n\
             #SBATCH --cpus-per-task=1\n\
             #SBATCH --kill-on-invalid-dep=yes\n\
             {directives}\
             set -euo pipefail\n\
             {bin} merge {q_out}\n\
             {bin} status {q_out}\n",
            name = self.name,
            out = self.out,
            directives = self.directives(&format!("iksph-{}-merge", self.name), Some(&merge_time), "merge_%j.out"),
            bin = quote(&self.binary),
            q_out = quote(&self.out),
        )
    }
}

/// `2 runs each` or `2 or 3 runs each`.
fn per_task(runs: u64, tasks: u64) -> String {
    let (lo, hi) = (runs / tasks, runs.div_ceil(tasks));
    let n = if lo == hi { lo.to_string() } else { format!("{lo} or {hi}") };
    format!("{n} run{} each", if hi == 1 { "" } else { "s" })
}

fn logs_text(out: &Path) -> String {
    out.join("slurm").join("logs").display().to_string()
}

/// The seconds of a SLURM time limit; `None` for UNLIMITED.
pub fn time_seconds(t: &str) -> Result<Option<u64>> {
    let bad = |why: &str| {
        anyhow::anyhow!(
            "--time {t}: {why}; expected MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS \
             (e.g. 30, 2:00:00, 1-12), or UNLIMITED"
        )
    };
    if t.eq_ignore_ascii_case("unlimited") || t.eq_ignore_ascii_case("infinite") {
        return Ok(None);
    }
    let num = |s: &str| -> Result<u64> {
        if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
            return Err(bad("not a time"));
        }
        if s.len() > 6 {
            return Err(bad("too large"));
        }
        Ok(s.parse().expect("at most six digits"))
    };
    let (days, rest) = match t.split_once('-') {
        Some((d, rest)) => (Some(num(d)?), rest),
        None => (None, t),
    };
    let f: Vec<u64> = rest.split(':').map(num).collect::<Result<_>>()?;
    let (h, m, s) = match (days, f.as_slice()) {
        (None, [m]) => (0, *m, 0),
        (None, [m, s]) => (0, *m, *s),
        (_, [h, m, s]) => (*h, *m, *s),
        (Some(_), [h]) => (*h, 0, 0),
        (Some(_), [h, m]) => (*h, *m, 0),
        _ => return Err(bad("too many fields")),
    };
    // A leading minutes field (MM, MM:SS) may exceed 59; one after hours may not.
    let minutes_after_hours = f.len() == 3 || (days.is_some() && f.len() == 2);
    if s >= 60 || (minutes_after_hours && m >= 60) {
        return Err(bad("minutes and seconds must be below 60"));
    }
    if days.is_some() && h >= 24 {
        return Err(bad("hours must be below 24 after a day count"));
    }
    let total = days.unwrap_or(0) * 86_400 + h * 3600 + m * 60 + s;
    if total == 0 {
        return Err(bad("a zero time limit means no limit in SLURM; write UNLIMITED if you mean it"));
    }
    Ok(Some(total))
}

/// A word for bash: as it is when it holds only safe characters, else single-quoted.
pub fn quote(s: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "_-./=:,+@%".contains(c);
    if !s.is_empty() && s.chars().all(safe) { s.to_string() } else { format!("'{}'", s.replace('\'', r"'\''")) }
}

fn absolute(p: &Path) -> Result<PathBuf> {
    let p = std::path::absolute(p).with_context(|| format!("{}: cannot make the path absolute", p.display()))?;
    Ok(p.canonicalize().unwrap_or(p))
}

fn text(p: &Path) -> Result<String> {
    p.to_str().map(str::to_owned).with_context(|| format!("{}: the path is not UTF-8", p.display()))
}

/// Submits `script` with `sbatch --parsable`, returning the job id.
fn sbatch(extra: &[String], script: &Path) -> Result<String> {
    let out = match Command::new("sbatch").arg("--parsable").args(extra).arg(script).output() {
        Ok(o) => o,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => bail!(
            "sbatch not found on PATH: submit from a SLURM login node, or submit the \
             scripts there by hand (sbatch {})",
            script.display()
        ),
        Err(e) => return Err(e).context("cannot start sbatch"),
    };
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        bail!("sbatch {} failed ({}): {}", script.display(), out.status, String::from_utf8_lossy(&out.stderr).trim());
    }
    // --parsable prints "jobid" or "jobid;cluster".
    let id = stdout.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        bail!("sbatch {}: expected a job id, got {:?}", script.display(), stdout.trim());
    }
    Ok(id)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scripts() -> Scripts {
        Scripts {
            name: "cut".into(),
            binary: "/opt/iksph/bin/iksph".into(),
            study: "/home/a b/cut.yaml".into(),
            out: "/scratch/me/cut".into(),
            tasks: 3,
            runs: 8,
            partition: Some("short".into()),
            time: Some("0-02:30".into()),
            cpus_per_task: 4,
            set: vec!["material.cohesion=2.0e5".into(), "design.replicates=it's 4".into()],
            sbatch: vec!["--account=geo".into()],
        }
    }

    #[test]
    fn the_array_script_runs_shard_i_of_n_with_absolute_paths_and_overrides() {
        let s = scripts().array_script();
        assert!(s.starts_with("#!/bin/bash\n"), "{s}");
        for line in [
            "#SBATCH --array=0-2\n",
            "#SBATCH --cpus-per-task=4\n",
            "#SBATCH --job-name=iksph-cut\n",
            "#SBATCH --partition=short\n",
            "#SBATCH --time=0-02:30\n",
            "#SBATCH --account=geo\n",
            "#SBATCH --output=/scratch/me/cut/slurm/logs/%A_%a.out\n",
            "exec /opt/iksph/bin/iksph run '/home/a b/cut.yaml' --out /scratch/me/cut \\\n",
            "  --shard \"${SLURM_ARRAY_TASK_ID}/3\" --threads \"${SLURM_CPUS_PER_TASK:-4}\"",
            "  --set material.cohesion=2.0e5 \\\n  --set 'design.replicates=it'\\''s 4'\n",
        ] {
            assert!(s.contains(line), "missing {line:?} in\n{s}");
        }
        assert!(s.contains("8 runs in 3 tasks") && s.contains("(2 or 3 runs each)"), "{s}");
        // sbatch reads #SBATCH lines only before the first command.
        let first_command = s.find("set -euo").unwrap();
        assert!(s.rfind("#SBATCH").unwrap() < first_command);
    }

    #[test]
    fn the_array_script_is_valid_bash_that_refuses_to_run_outside_an_array() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("array.sbatch");
        std::fs::write(&path, scripts().array_script()).unwrap();
        let syntax = Command::new("bash").arg("-n").arg(&path).status().unwrap();
        assert!(syntax.success());
        let o = Command::new("bash").arg(&path).env_remove("SLURM_ARRAY_TASK_ID").output().unwrap();
        assert!(!o.status.success());
        assert!(String::from_utf8_lossy(&o.stderr).contains("submit this script with sbatch"));
    }

    #[test]
    fn the_merge_script_merges_the_folder_and_dies_with_a_failed_task() {
        let s = scripts().merge_script();
        for line in [
            "#SBATCH --job-name=iksph-cut-merge\n",
            "#SBATCH --kill-on-invalid-dep=yes\n",
            "#SBATCH --time=00:30:00\n",
            "#SBATCH --partition=short\n",
            "#SBATCH --output=/scratch/me/cut/slurm/logs/merge_%j.out\n",
            "/opt/iksph/bin/iksph merge /scratch/me/cut\n",
            "/opt/iksph/bin/iksph status /scratch/me/cut\n",
        ] {
            assert!(s.contains(line), "missing {line:?} in\n{s}");
        }
        let short = Scripts { time: Some("10".into()), partition: None, sbatch: vec![], ..scripts() };
        let s = short.merge_script();
        assert!(s.contains("#SBATCH --time=10\n") && !s.contains("--partition"), "{s}");
        assert!(!s.contains("#SBATCH --time=00:30:00"));
    }

    #[test]
    fn time_limits_in_slurm_formats() {
        for (t, secs) in [
            ("30", 1800),
            ("90:30", 5430),
            ("2:00:00", 7200),
            ("1-12", 129_600),
            ("1-0:30", 88_200),
            ("2-01:02:03", 176_523),
        ] {
            assert_eq!(time_seconds(t).unwrap(), Some(secs), "{t}");
        }
        assert_eq!(time_seconds("UNLIMITED").unwrap(), None);
        for (t, why) in [
            ("", "not a time"),
            ("1h", "not a time"),
            ("-3", "not a time"),
            ("1:2:3:4", "too many fields"),
            ("1:60:00", "below 60"),
            ("10:75", "below 60"),
            ("1-24", "below 24"),
            ("0", "zero"),
            ("9999999", "too large"),
        ] {
            let e = time_seconds(t).unwrap_err().to_string();
            assert!(e.contains(why) && e.contains("HH:MM:SS") && e.contains(&format!("--time {t}:")), "{t}: {e}");
        }
    }

    #[test]
    fn words_are_quoted_for_bash() {
        assert_eq!(quote("/a/b-c_d.yaml"), "/a/b-c_d.yaml");
        assert_eq!(quote("k=v"), "k=v");
        assert_eq!(quote("a b"), "'a b'");
        assert_eq!(quote("$HOME"), "'$HOME'");
        assert_eq!(quote("it's"), r"'it'\''s'");
        assert_eq!(quote(""), "''");
        assert_eq!(per_task(8, 3), "2 or 3 runs each");
        assert_eq!(per_task(3, 3), "1 run each");
    }
}
