//! The README's queries on runs.parquet count failures as `summarize` does: the polars
//! query of "Reading runs.parquet elsewhere", written here with polars' Rust API
//! expression for expression, against a small runs table written as iksph writes it.

use iksph::analysis::{read_runs, summarize};
use iksph::output::parquet_io::write_parquet;
use iksph::output::table::{ColumnData, Table};
use polars::prelude::*;

/// Two cases. Case 0: ok 1.5, ok 0.8, unstable at the start factor 1.0 (sf null),
/// no_failure at 8, diverged. Case 1: two unstable at 1.0, ok 2.0.
fn runs_table() -> Table {
    let status =
        ["ok", "ok", "unstable_at_start", "no_failure", "diverged", "unstable_at_start", "unstable_at_start", "ok"];
    let n = status.len();
    let sf = vec![Some(1.5), Some(0.8), None, Some(8.0), None, None, None, Some(2.0)];
    let sf_high = vec![Some(1.6), Some(0.9), Some(1.0), None, None, Some(1.0), Some(1.0), Some(2.1)];
    let cracks = ColumnData::OptI64(vec![Some(0); n]);
    Table::from_columns([
        ("run_index", ColumnData::U64((0..n as u64).collect())),
        ("case_id", ColumnData::U64(vec![0, 0, 0, 0, 0, 1, 1, 1])),
        ("status", ColumnData::Str(status.iter().map(|s| s.to_string()).collect())),
        ("sf", ColumnData::OptF64(sf)),
        ("sf_high", ColumnData::OptF64(sf_high)),
        ("cracks_tensile", cracks.clone()),
        ("cracks_shear", cracks.clone()),
        ("cracks_total", cracks.clone()),
        ("fissure_particles", cracks),
    ])
    .unwrap()
}

#[test]
fn the_readme_polars_query_counts_failures_as_summarize_does() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("runs.parquet");
    write_parquet(&path, &runs_table(), &[]).unwrap();
    let runs = read_runs(&path).unwrap();

    // README: answered = ok | no_failure | unstable_at_start; below = (ok | no_failure)
    // & sf < t, or unstable_at_start & sf_high ≤ t; pf = n_below / n_answered.
    let t = 1.0;
    let st = || col("status");
    let answered = st().eq(lit("ok")).or(st().eq(lit("no_failure"))).or(st().eq(lit("unstable_at_start")));
    let below = (st().eq(lit("ok")).or(st().eq(lit("no_failure"))))
        .and(col("sf").lt(lit(t)))
        .or(st().eq(lit("unstable_at_start")).and(col("sf_high").lt_eq(lit(t))));
    let query = runs
        .clone()
        .lazy()
        .group_by([col("case_id")])
        .agg([
            answered.cast(DataType::UInt32).sum().alias("n_answered"),
            below.fill_null(lit(false)).cast(DataType::UInt32).sum().alias("n_below"),
            col("sf").filter(st().eq(lit("ok"))).mean().alias("sf_mean"),
        ])
        .with_column((col("n_below").cast(DataType::Float64) / col("n_answered").cast(DataType::Float64)).alias("pf"))
        .sort(["case_id"], SortMultipleOptions::default())
        .collect()
        .unwrap();
    let summary = summarize(runs.clone(), &["case_id".to_string()], t).unwrap();
    let u = |df: &DataFrame, c: &str| -> Vec<u64> {
        df.column(c).unwrap().cast(&DataType::UInt64).unwrap().u64().unwrap().iter().map(|x| x.unwrap()).collect()
    };
    let f = |df: &DataFrame, c: &str| -> Vec<f64> {
        df.column(c).unwrap().f64().unwrap().iter().map(|x| x.unwrap()).collect()
    };
    assert_eq!(u(&query, "n_answered"), vec![4, 3]);
    assert_eq!(u(&query, "n_below"), vec![2, 2]);
    assert_eq!(u(&query, "n_answered"), u(&summary, "n_answered"));
    assert_eq!(u(&query, "n_below"), u(&summary, "n_below"));
    assert_eq!(f(&query, "pf"), f(&summary, "pf"));
    assert_eq!(f(&query, "sf_mean"), f(&summary, "sf_mean"));

    // The old README query (`sf < 1.0` over the ok runs) misses the unstable runs,
    // whose sf is null: 1 and 0 instead of 2 and 2.
    let naive = runs
        .lazy()
        .filter(st().eq(lit("ok")))
        .group_by([col("case_id")])
        .agg([col("sf").lt(lit(1.0)).cast(DataType::UInt32).sum().alias("below")])
        .sort(["case_id"], SortMultipleOptions::default())
        .collect()
        .unwrap();
    assert_eq!(u(&naive, "below"), vec![1, 0]);
}
