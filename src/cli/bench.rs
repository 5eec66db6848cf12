//! `iksph bench`: speed of the SPH core on the oscillating plate, optionally side by
//! side with PySPH on the same spacing, time step and number of steps.

use clap::Args;
use serde_json::{Value, json};
use std::process::{Command, ExitCode};

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Approximate number of plate particles.
    #[arg(long, default_value_t = 20_000)]
    pub particles: usize,
    /// Steps to time (after one warm-up step).
    #[arg(long, default_value_t = 200)]
    pub steps: u64,
    /// Worker threads (0: all cores).
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// Also run PySPH's oscillating plate (bench/pysph_plate.py; needs `pip install
    /// pysph`) on the same spacing, time step and steps, and print the speed ratio.
    #[arg(long)]
    pub pysph: bool,
    /// Also time the compression specimen (same particle count) as elastic, brittle,
    /// and brittle with Weibull heterogeneity and fissures: the per-step cost of the
    /// fracture model against the elastic one.
    #[arg(long)]
    pub specimen: bool,
    /// Time the paper's rock slope (condition A2, replicate 0) at this spacing (m)
    /// instead of the plate: set-up and cost per step of its first gravity level, with
    /// the nonlocal strength (exact and over blocks) and with the local criterion, on
    /// one thread and, with `--threads` other than 1, on that many too. The paper's 140,824 particles on the
    /// shipped section are a spacing of about 1.07 m; the shipped sweeps use 6 m.
    #[arg(long, value_name = "SPACING")]
    pub slope: Option<f64>,
    /// With `--slope`: relax the slope to its elastic geostatic state first (timed and
    /// reported: at 1.07 m 7,720 steps, 13 minutes on 2 threads), then time the first
    /// judged level's steps from that state with the failure bound of the nonlocal
    /// average and without it (from rest nothing is stressed, so the bound would skip
    /// everyone).
    #[arg(long, requires = "slope")]
    pub relaxed: bool,
    /// With `--relaxed`: time the steps from the relaxed state scaled to this gravity
    /// factor (as a level's scaled start does, `stability::start`); repeat it for
    /// several, each from the same relaxed state. Near the SF (condition A fails near 3)
    /// the stresses are highest and the failure bound lets the most averages through:
    /// where a search spends its steps. Default: 1.
    #[arg(long = "factor", requires = "relaxed", value_name = "F")]
    pub factors: Vec<f64>,
}

pub fn bench(args: BenchArgs) -> anyhow::Result<ExitCode> {
    if let Some(spacing) = args.slope {
        let factors = if args.factors.is_empty() { vec![1.0] } else { args.factors };
        return bench_slope(spacing, args.steps, args.threads, args.relaxed, &factors);
    }
    let pool = super::thread_pool(args.threads)?;
    let ours = pool.install(|| crate::run::bench::plate(args.particles, args.steps))?;
    let mut report = json!({ "iksph": ours });
    if args.pysph {
        let peer = run_pysph(&ours, args.steps, args.threads)?;
        let ratio = peer["seconds_per_step"].as_f64().unwrap_or(f64::NAN)
            / ours["seconds_per_step"].as_f64().unwrap_or(f64::NAN);
        // The same ratio on CPU time (robust when other processes share the core).
        let cpu_ratio = match (peer["cpu_seconds"].as_f64(), ours["cpu_seconds"].as_f64()) {
            (Some(theirs), Some(mine)) if mine > 0.0 => Some(theirs / mine),
            _ => None,
        };
        report["pysph"] = peer;
        report["speedup_per_step"] = json!(ratio);
        report["speedup_per_step_cpu"] = json!(cpu_ratio);
    }
    if args.specimen {
        report["specimen"] = pool.install(|| crate::run::bench::specimen(args.particles, args.steps))?;
    }
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(ExitCode::SUCCESS)
}

/// The slope on one thread and on `threads`, in one run, with the speed-up.
fn bench_slope(spacing: f64, steps: u64, threads: usize, relaxed: bool, factors: &[f64]) -> anyhow::Result<ExitCode> {
    anyhow::ensure!(
        spacing.is_finite() && (0.5..=50.0).contains(&spacing),
        "--slope: the spacing must be between 0.5 and 50 m (got {spacing})"
    );
    for &factor in factors {
        anyhow::ensure!(
            factor.is_finite() && (0.1..=10.0).contains(&factor),
            "--factor: the gravity factor must be between 0.1 and 10 (got {factor})"
        );
    }
    if relaxed {
        let (one, many) = (super::thread_pool(1)?, super::thread_pool(threads)?);
        let report = crate::run::bench::slope_relaxed(spacing, steps, factors, &one, &many)?;
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(ExitCode::SUCCESS);
    }
    let one = super::thread_pool(1)?.install(|| crate::run::bench::slope(spacing, steps))?;
    let mut report = json!({ "slope_1_thread": one });
    let pool = super::thread_pool(threads)?;
    if pool.current_num_threads() != 1 {
        let many = pool.install(|| crate::run::bench::slope(spacing, steps))?;
        let speedup = |k: &str| {
            report["slope_1_thread"][k]["seconds_per_step"].as_f64().unwrap_or(f64::NAN)
                / many[k]["seconds_per_step"].as_f64().unwrap_or(f64::NAN)
        };
        let s = json!({
            "nonlocal_exact": speedup("nonlocal_exact"),
            "nonlocal_blocks": speedup("nonlocal_blocks"),
            "local": speedup("local"),
        });
        report[format!("slope_{}_threads", pool.current_num_threads())] = many;
        report["thread_speedup"] = s;
    }
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(ExitCode::SUCCESS)
}

fn run_pysph(ours: &Value, steps: u64, threads: usize) -> anyhow::Result<Value> {
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("bench/pysph_plate.py");
    let mut cmd = Command::new("python3");
    cmd.arg(&script)
        .arg("--dx")
        .arg(ours["spacing"].to_string())
        .arg("--dt")
        .arg(ours["dt"].to_string())
        .arg("--steps")
        .arg(steps.to_string());
    if threads != 1 {
        cmd.arg("--openmp").arg("--threads").arg(rayon::current_num_threads().to_string());
    }
    let out = cmd.output().map_err(|e| anyhow::anyhow!("could not start python3 for PySPH: {e}"))?;
    anyhow::ensure!(out.status.success(), "PySPH benchmark failed:\n{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text
        .lines()
        .rev()
        .find(|l| l.trim_start().starts_with('{'))
        .ok_or_else(|| anyhow::anyhow!("no JSON from PySPH:\n{text}"))?;
    Ok(serde_json::from_str(line)?)
}
