//! Per-case statistics of a sweep's `runs.parquet`, with polars.
//!
//! Which runs count where (statuses: see [`crate::runner::row`]):
//!
//! * **SF statistics** (`n_sf`, `sf_mean`, `sf_sd` (n − 1), `sf_min`, `sf_q05`,
//!   `sf_median`, `sf_q95`, `sf_max`; quantiles interpolate linearly, like numpy's
//!   default and R's type 7) use the runs with status `ok`, whose `sf` is the last
//!   stable factor. Runs whose SF is only bounded are counted, not averaged:
//!   `no_failure` (SF ≥ `analysis.max_factor`) and `unstable_at_start` (SF <
//!   `analysis.start`).
//! * **Probability of failure** `pf = n_below / n_answered` over the runs that
//!   answered (`ok`, `no_failure`, `unstable_at_start`); a run is below when its
//!   `sf` < threshold, or it was unstable at a start factor ≤ threshold. `pf_low`,
//!   `pf_high`: the 95% Wilson score interval ([`wilson`]).
//! * **Reliability index** `beta = (sf_mean − threshold) / sf_sd`.
//! * **Crack counts**: means over the `ok` runs (counted in the first failed state),
//!   and, when the table has them (slope runs since 2026-12-22), the means of
//!   `crack_depth_median` and `crack_depth_p90` (how deep the cracks reach).
//! * **Counts**: `n` (all rows), `no_failure`, `unstable_at_start`, `failed` (status
//!   `error`, `panic`, `diverged` or `not_converged`: no answer) and `diverged`.

use std::path::Path;

use crate::solver::RunStatus;
use anyhow::{Result, bail};
use polars::prelude::*;

/// z of a two-sided 95% interval: Φ⁻¹(0.975).
pub const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval of a binomial proportion k/n at `z`:
/// (p̂ + z²/2n ± z·√(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n). Unlike p̂ ± z·√(p̂(1−p̂)/n)
/// it stays inside [0, 1] and is not empty at k = 0 or k = n, which matters for the
/// small replicate counts of a slope sweep. `None` when n = 0.
pub fn wilson(k: u64, n: u64, z: f64) -> Option<(f64, f64)> {
    if n == 0 {
        return None;
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    // At k = 0 (k = n) the bound is exactly 0 (1); the formula leaves rounding there
    // (2.8e-17 for 0 of 7), which a table would print.
    let low = if k == 0.0 { 0.0 } else { (centre - half).max(0.0) };
    let high = if k == n { 1.0 } else { (centre + half).min(1.0) };
    Some((low, high))
}

/// Reads a Parquet file with polars.
pub fn read_runs(path: &Path) -> Result<DataFrame> {
    let file = std::fs::File::open(path).map_err(|e| anyhow::anyhow!("cannot open {}: {e}", path.display()))?;
    let df = ParquetReader::new(file).finish();
    anyhow::Context::with_context(df, || format!("{}: not a readable Parquet file", path.display()))
}

/// Columns a runs table must have for a summary.
const NEEDED: [&str; 8] =
    ["status", "sf", "sf_high", "cracks_tensile", "cracks_shear", "cracks_total", "fissure_particles", "run_index"];

/// Columns averaged over the `ok` runs when the table has them (older tables do not).
const OPTIONAL_MEANS: [&str; 2] = ["crack_depth_median", "crack_depth_p90"];

/// The summary table: one row per distinct value of `by`, sorted by it.
pub fn summarize(runs: DataFrame, by: &[String], threshold: f64) -> Result<DataFrame> {
    let names: Vec<String> = runs.get_column_names().iter().map(|s| s.to_string()).collect();
    for key in by.iter().map(String::as_str).chain(NEEDED) {
        if !names.iter().any(|n| n == key) {
            bail!("runs table has no column `{key}`; its columns are: {}", names.join(", "));
        }
    }
    let st = |s: RunStatus| col("status").eq(lit(s.as_str()));
    let ok = st(RunStatus::Ok);
    let bounded = st(RunStatus::NoFailure).or(st(RunStatus::UnstableAtStart));
    let answered = ok.clone().or(bounded);
    let below = ok
        .clone()
        .or(st(RunStatus::NoFailure))
        .and(col("sf").lt(lit(threshold)))
        .or(st(RunStatus::UnstableAtStart).and(col("sf_high").lt_eq(lit(threshold))))
        .fill_null(lit(false));
    // The one list of failures (`RunStatus::is_failure`), as the progress line counts.
    let failed = RunStatus::ALL.into_iter().filter(|s| s.is_failure()).map(st).reduce(Expr::or).expect("failures");
    let count = |e: Expr, name: &str| e.cast(DataType::UInt32).sum().alias(name);
    let sf = col("sf").filter(ok.clone());
    let q = |p: f64, name: &str| sf.clone().quantile(lit(p), QuantileMethod::Linear).alias(name);
    let mean_ok = |c: &str| col(c).cast(DataType::Float64).filter(ok.clone()).mean().alias(format!("{c}_mean"));
    let mut aggs = vec![
        len().alias("n"),
        sf.clone().count().alias("n_sf"),
        sf.clone().mean().alias("sf_mean"),
        sf.clone().std(1).alias("sf_sd"),
        sf.clone().min().alias("sf_min"),
        q(0.05, "sf_q05"),
        sf.clone().median().alias("sf_median"),
        q(0.95, "sf_q95"),
        sf.clone().max().alias("sf_max"),
        count(answered, "n_answered"),
        count(below, "n_below"),
        mean_ok("cracks_tensile"),
        mean_ok("cracks_shear"),
        mean_ok("cracks_total"),
        mean_ok("fissure_particles"),
        count(st(RunStatus::NoFailure), "no_failure"),
        count(st(RunStatus::UnstableAtStart), "unstable_at_start"),
        count(failed, "failed"),
        count(st(RunStatus::Diverged), "diverged"),
    ];
    aggs.extend(OPTIONAL_MEANS.iter().filter(|c| names.iter().any(|n| n == *c)).map(|c| mean_ok(c)));
    let keys: Vec<Expr> = by.iter().map(|k| col(k.as_str())).collect();
    let sort_by: Vec<PlSmallStr> = by.iter().map(|k| k.as_str().into()).collect();
    let mut df = runs.lazy().group_by(keys).agg(aggs).sort(sort_by, SortMultipleOptions::default()).collect()?;
    add_reliability(&mut df, threshold)?;
    order(df, by)
}

/// Appends pf, its Wilson interval and β, computed row by row in plain Rust so that
/// the formulas are the ones documented (and tested) here.
fn add_reliability(df: &mut DataFrame, threshold: f64) -> Result<()> {
    let u = |name: &str| -> Result<Vec<u64>> {
        let c = df.column(name)?.cast(&DataType::UInt64)?;
        Ok(c.u64()?.iter().map(|x| x.unwrap_or(0)).collect())
    };
    let f = |name: &str| -> Result<Vec<Option<f64>>> { Ok(df.column(name)?.f64()?.iter().collect()) };
    let (k, n) = (u("n_below")?, u("n_answered")?);
    let (mean, sd) = (f("sf_mean")?, f("sf_sd")?);
    let ci: Vec<Option<(f64, f64)>> = k.iter().zip(&n).map(|(&k, &n)| wilson(k, n, Z95)).collect();
    let pf: Vec<Option<f64>> = k.iter().zip(&n).map(|(&k, &n)| (n > 0).then(|| k as f64 / n as f64)).collect();
    let beta: Vec<Option<f64>> = mean
        .iter()
        .zip(&sd)
        .map(|(m, s)| match (m, s) {
            (Some(m), Some(s)) if *s > 0.0 => Some((m - threshold) / s),
            _ => None,
        })
        .collect();
    df.with_column(Column::new("pf".into(), pf))?;
    df.with_column(Column::new("pf_low".into(), ci.iter().map(|c| c.map(|c| c.0)).collect::<Vec<_>>()))?;
    df.with_column(Column::new("pf_high".into(), ci.iter().map(|c| c.map(|c| c.1)).collect::<Vec<_>>()))?;
    df.with_column(Column::new("beta".into(), beta))?;
    Ok(())
}

/// The documented column order: keys, SF statistics, reliability, cracks, counts.
fn order(df: DataFrame, by: &[String]) -> Result<DataFrame> {
    let rest = [
        "n",
        "n_sf",
        "sf_mean",
        "sf_sd",
        "sf_min",
        "sf_q05",
        "sf_median",
        "sf_q95",
        "sf_max",
        "n_answered",
        "n_below",
        "pf",
        "pf_low",
        "pf_high",
        "beta",
        "cracks_tensile_mean",
        "cracks_shear_mean",
        "cracks_total_mean",
        "fissure_particles_mean",
        "crack_depth_median_mean",
        "crack_depth_p90_mean",
        "no_failure",
        "unstable_at_start",
        "failed",
        "diverged",
    ];
    let present = |c: &&str| df.get_column_names().iter().any(|n| n.as_str() == *c);
    let cols: Vec<&str> = by.iter().map(String::as_str).chain(rest.into_iter().filter(present)).collect();
    Ok(df.select(cols)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn runs(depth: bool) -> DataFrame {
        let mut df = df!(
            "case_id" => [0u64, 0, 0, 1],
            "run_index" => [0u64, 1, 2, 3],
            "status" => ["ok", "ok", "diverged", "ok"],
            "sf" => [Some(2.0), Some(3.0), None, Some(1.5)],
            "sf_high" => [Some(2.1), Some(3.1), None, Some(1.6)],
            "cracks_tensile" => [Some(10i64), Some(20), None, Some(5)],
            "cracks_shear" => [Some(1i64), Some(2), None, Some(3)],
            "cracks_total" => [Some(11i64), Some(22), None, Some(8)],
            "fissure_particles" => [Some(0i64), Some(0), None, Some(0)],
        )
        .unwrap();
        if depth {
            df.with_column(Column::new("crack_depth_median".into(), [Some(4.0), Some(8.0), Some(100.0), None]))
                .unwrap();
            df.with_column(Column::new("crack_depth_p90".into(), [Some(6.0), Some(12.0), None, None])).unwrap();
        }
        df
    }

    /// The crack depths are averaged over the `ok` runs when the table has them, and
    /// a table without them (written before 2026-12-22) still summarizes.
    #[test]
    fn crack_depths_are_averaged_over_ok_runs_when_present() {
        let by = ["case_id".to_string()];
        let s = summarize(runs(true), &by, 1.0).unwrap();
        let f = |c: &str| s.column(c).unwrap().f64().unwrap().iter().collect::<Vec<_>>();
        assert_eq!(f("crack_depth_median_mean"), [Some(6.0), None]);
        assert_eq!(f("crack_depth_p90_mean"), [Some(9.0), None]);
        assert_eq!(f("cracks_total_mean"), [Some(16.5), Some(8.0)]);
        let old = summarize(runs(false), &by, 1.0).unwrap();
        assert!(old.column("crack_depth_median_mean").is_err());
        assert_eq!(old.width() + 2, s.width());
    }

    #[test]
    fn wilson_bounds_are_exact_at_none_and_all() {
        for n in 1..=40 {
            assert_eq!(wilson(0, n, Z95).unwrap().0, 0.0, "0 of {n}");
            assert_eq!(wilson(n, n, Z95).unwrap().1, 1.0, "{n} of {n}");
        }
        // 0 of 7: the upper bound z²/(n + z²) (Wilson at p̂ = 0).
        let z2 = Z95 * Z95;
        assert!((wilson(0, 7, Z95).unwrap().1 - z2 / (7.0 + z2)).abs() < 1e-15);
    }
}
