//! Pictures of a whole sweep (`iksph summarize --plot`).

use super::plots::{self, Labels, PALETTE, Series};
use polars::prelude::DataFrame;
use std::collections::BTreeMap;
use std::path::Path;

/// The SF of every `ok` run against its `case_id` (replicates side by side), each
/// case's mean, and the failure threshold.
pub fn safety_factors(path: &Path, runs: &DataFrame, threshold: f64, source: &str) -> anyhow::Result<()> {
    let col = |name: &str| runs.column(name).map_err(|e| anyhow::anyhow!("{source}: {name}: {e}"));
    let bad = |name: &str, e: polars::error::PolarsError| anyhow::anyhow!("{source}: column {name}: {e}");
    let case = col("case_id")?.u64().map_err(|e| bad("case_id", e))?;
    let sf = col("sf")?.f64().map_err(|e| bad("sf", e))?;
    let status = col("status")?.str().map_err(|e| bad("status", e))?;
    let mut by_case: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
    for ((c, s), st) in case.iter().zip(sf.iter()).zip(status.iter()) {
        if let (Some(c), Some(s), Some("ok")) = (c, s, st) {
            by_case.entry(c).or_default().push(s);
        }
    }
    anyhow::ensure!(!by_case.is_empty(), "{source}: no run ended `ok`, so there is no safety factor to draw");
    let mut runs_pts = Vec::new();
    let mut means = Vec::new();
    for (&c, values) in &by_case {
        let n = values.len() as f64;
        for (k, &v) in values.iter().enumerate() {
            // Spread the replicates a little so that equal values stay visible.
            let jitter = if n > 1.0 { 0.3 * (k as f64 / (n - 1.0) - 0.5) } else { 0.0 };
            runs_pts.push((c as f64 + jitter, v));
        }
        means.push((c as f64, values.iter().sum::<f64>() / n));
    }
    let (first, last) = (*by_case.keys().next().unwrap() as f64, *by_case.keys().last().unwrap() as f64);
    let series = [
        Series { label: "run (ok)".into(), points: runs_pts, color: PALETTE[0], markers: true, line: false },
        Series { label: "case mean".into(), points: means, color: PALETTE[1], markers: true, line: true },
        Series {
            label: format!("threshold {threshold}"),
            points: vec![(first - 0.5, threshold), (last + 0.5, threshold)],
            color: PALETTE[5],
            markers: false,
            line: true,
        },
    ];
    let title = format!("Safety factor by case ({source})");
    plots::line_chart(path, Labels { title: &title, x: "case_id", y: "safety factor" }, &series)
}
