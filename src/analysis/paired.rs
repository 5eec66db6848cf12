//! Paired differences between the cases of a sweep (`iksph summarize DIR --paired`).
//!
//! Replicate r (of design sample k) of every case runs from the same seed (common
//! random numbers, README "Seeds and common random numbers"): the same fissure centres,
//! the same normal variates behind their lengths and dips, the same Weibull field. A
//! case's effect against a baseline case is then measured pair by pair,
//! d_r = X(case, r) − X(baseline, r), whose scatter leaves out the replicate-to-
//! replicate variation the two cases share. Per case and quantity: the number of
//! pairs, the mean difference with its 95% Student t interval ([`mean_ci`] of the
//! d_r), the difference relative to the baseline's mean over the same pairs, and how
//! many pairs fell, tied and rose.
//!
//! A pair counts only when both runs are `ok`: a `no_failure` SF is a bound and an
//! `unstable_at_start` run has none. Runs without a partner, or whose partner is not
//! `ok`, are counted as `unpaired`.

use super::stats::mean_ci;
use super::sweep_data::{Case, RunPoint, SweepRuns};
use crate::output::table::{ColumnData, Table};
use crate::solver::RunStatus;
use std::collections::BTreeMap;

/// The quantities compared, as the runs table names them.
pub const QUANTITIES: [&str; 5] = ["sf", "cracks_total", "cracks_tensile", "cracks_shear", "crack_depth_median"];

/// One case's paired difference from the baseline in one quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Paired {
    pub case_id: u64,
    pub label: String,
    pub quantity: &'static str,
    pub pairs: usize,
    /// Means over the pairs of the baseline's and the case's values.
    pub baseline_mean: Option<f64>,
    pub case_mean: Option<f64>,
    /// Mean of d = case − baseline, and its 95% t interval (`None` under two pairs).
    pub difference: Option<f64>,
    pub ci: Option<(f64, f64)>,
    pub lower: usize,
    pub equal: usize,
    pub higher: usize,
    pub unpaired: usize,
}

impl Paired {
    /// The mean difference relative to the baseline's mean over the same pairs.
    pub fn relative(&self) -> Option<f64> {
        let (d, b) = (self.difference?, self.baseline_mean?);
        (b != 0.0).then(|| d / b)
    }
}

fn value(run: &RunPoint, quantity: &str) -> Option<f64> {
    if run.status != RunStatus::Ok {
        return None;
    }
    match quantity {
        "sf" => run.sf,
        "cracks_total" => run.cracks_total,
        "cracks_tensile" => run.cracks_tensile,
        "cracks_shear" => run.cracks_shear,
        "crack_depth_median" => run.crack_depth,
        _ => None,
    }
}

/// Every case other than `baseline` against it, in case order, for each of
/// [`QUANTITIES`] that the table has. The error says why no pairing is possible.
pub fn paired(data: &SweepRuns, baseline: u64) -> Result<Vec<Paired>, String> {
    let Some(base) = data.cases.iter().find(|c| c.case_id == baseline) else {
        let ids: Vec<String> = data.cases.iter().map(|c| c.case_id.to_string()).collect();
        return Err(format!("--baseline {baseline} is not a case of this sweep (cases: {})", ids.join(", ")));
    };
    if data.cases.len() < 2 {
        return Err("the sweep has one case: there is nothing to pair it with".into());
    }
    if data.runs.iter().any(|r| r.draw.is_none()) {
        return Err("the runs table has no `replicate` column: runs cannot be paired".into());
    }
    let base_runs = by_draw(data, base);
    let present: Vec<&'static str> =
        QUANTITIES.into_iter().filter(|q| data.runs.iter().any(|r| value(r, q).is_some())).collect();
    let mut out = Vec::new();
    for case in data.cases.iter().filter(|c| c.case_id != baseline) {
        let runs = by_draw(data, case);
        for &q in &present {
            let mut pairs = Vec::new();
            for (draw, run) in &runs {
                if let (Some(x), Some(b)) = (value(run, q), base_runs.get(draw).and_then(|b| value(b, q))) {
                    pairs.push((b, x));
                }
            }
            let d: Vec<f64> = pairs.iter().map(|(b, x)| x - b).collect();
            let stats = mean_ci(&d);
            let mean_of = |v: Vec<f64>| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
            out.push(Paired {
                case_id: case.case_id,
                label: case.label(),
                quantity: q,
                pairs: d.len(),
                baseline_mean: mean_of(pairs.iter().map(|p| p.0).collect()),
                case_mean: mean_of(pairs.iter().map(|p| p.1).collect()),
                difference: stats.map(|s| s.0),
                ci: stats.and_then(|s| s.1),
                lower: d.iter().filter(|&&x| x < 0.0).count(),
                equal: d.iter().filter(|&&x| x == 0.0).count(),
                higher: d.iter().filter(|&&x| x > 0.0).count(),
                unpaired: runs.len() + base_runs.len() - 2 * d.len(),
            });
        }
    }
    Ok(out)
}

/// A case's runs by their draw (sample, replicate).
fn by_draw<'a>(data: &'a SweepRuns, case: &'a Case) -> BTreeMap<(Option<i64>, u64), &'a RunPoint> {
    data.of(case).map(|r| (r.draw.unwrap_or_default(), r)).collect()
}

/// The rows as a table (one row per case and quantity).
pub fn to_table(rows: &[Paired]) -> anyhow::Result<Table> {
    let f = |g: &dyn Fn(&Paired) -> Option<f64>| ColumnData::OptF64(rows.iter().map(g).collect());
    let n = |g: &dyn Fn(&Paired) -> usize| ColumnData::U64(rows.iter().map(|r| g(r) as u64).collect());
    Table::from_columns([
        ("case_id", ColumnData::U64(rows.iter().map(|r| r.case_id).collect())),
        ("case", ColumnData::Str(rows.iter().map(|r| r.label.clone()).collect())),
        ("quantity", ColumnData::Str(rows.iter().map(|r| r.quantity.to_string()).collect())),
        ("pairs", n(&|r| r.pairs)),
        ("baseline_mean", f(&|r| r.baseline_mean)),
        ("case_mean", f(&|r| r.case_mean)),
        ("difference", f(&|r| r.difference)),
        ("ci_low", f(&|r| r.ci.map(|c| c.0))),
        ("ci_high", f(&|r| r.ci.map(|c| c.1))),
        ("relative", f(&|r| r.relative())),
        ("lower", n(&|r| r.lower)),
        ("equal", n(&|r| r.equal)),
        ("higher", n(&|r| r.higher)),
        ("unpaired", n(&|r| r.unpaired)),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use polars::prelude::*;

    /// Two cases, three replicates: case 1's SF is case 0's minus 0.1, 0.2 and 0.3,
    /// so the paired mean is −0.2 with the t interval ±t(0.975, 2)·0.1/√3 = ±0.2484,
    /// however much the replicates differ among themselves (0.5 to 3.5 here, which
    /// would swamp an unpaired comparison).
    fn sweep(status_of_last: &str) -> SweepRuns {
        let runs = df!(
            "run_index" => [0u64, 1, 2, 3, 4, 5],
            "case_id" => [0u64, 0, 0, 1, 1, 1],
            "replicate" => [0u64, 1, 2, 0, 1, 2],
            "status" => ["ok", "ok", "ok", "ok", "ok", status_of_last],
            "sf" => [0.5, 2.0, 3.5, 0.4, 1.8, 3.2],
            "cracks_total" => [10.0, 20.0, 30.0, 10.0, 25.0, 40.0],
        )
        .unwrap();
        SweepRuns::from_frame(&runs, &[], &[]).unwrap()
    }

    #[test]
    fn pairs_replicates_and_gives_the_t_interval_of_the_differences() {
        let rows = paired(&sweep("ok"), 0).unwrap();
        assert_eq!(rows.len(), 2);
        let sf = &rows[0];
        assert_eq!((sf.case_id, sf.quantity, sf.pairs, sf.unpaired), (1, "sf", 3, 0));
        assert!((sf.difference.unwrap() + 0.2).abs() < 1e-12);
        let (lo, hi) = sf.ci.unwrap();
        assert!((hi + 0.2 - 0.248_4).abs() < 1e-4 && (-0.2 - lo - 0.248_4).abs() < 1e-4, "{lo} {hi}");
        assert_eq!((sf.lower, sf.equal, sf.higher), (3, 0, 0));
        assert!((sf.relative().unwrap() + 0.1).abs() < 1e-12); // −0.2 against a mean of 2.0
        let cracks = &rows[1];
        assert_eq!((cracks.quantity, cracks.lower, cracks.equal, cracks.higher), ("cracks_total", 0, 1, 2));
        assert!((cracks.difference.unwrap() - 5.0).abs() < 1e-12);
    }

    #[test]
    fn a_run_that_did_not_answer_leaves_its_pair_out() {
        let rows = paired(&sweep("unstable_at_start"), 0).unwrap();
        let sf = &rows[0];
        assert_eq!((sf.pairs, sf.unpaired), (2, 2));
        assert!((sf.difference.unwrap() + 0.15).abs() < 1e-12);
        assert!((sf.baseline_mean.unwrap() - 1.25).abs() < 1e-12);
    }

    #[test]
    fn pairing_against_the_other_case_turns_the_sign() {
        let rows = paired(&sweep("ok"), 1).unwrap();
        assert_eq!(rows[0].case_id, 0);
        assert!((rows[0].difference.unwrap() - 0.2).abs() < 1e-12);
        assert_eq!(rows[0].higher, 3);
    }

    #[test]
    fn says_why_runs_cannot_be_paired() {
        let e = paired(&sweep("ok"), 7).unwrap_err();
        assert_eq!(e, "--baseline 7 is not a case of this sweep (cases: 0, 1)");
        let runs = df!("run_index" => [0u64, 1], "case_id" => [0u64, 1], "status" => ["ok", "ok"], "sf" => [1.0, 2.0])
            .unwrap();
        let e = paired(&SweepRuns::from_frame(&runs, &[], &[]).unwrap(), 0).unwrap_err();
        assert!(e.contains("no `replicate` column"), "{e}");
    }
}
