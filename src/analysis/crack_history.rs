//! Crack counts against the load factor, one curve per case: the paper's Figs. 9–11
//! (tensile and shear cracks against the gravity factor for A1–A4, B1–B4, C1–C4),
//! drawn from a sweep's `histories.parquet` as `cracks_by_factor.png`.
//!
//! What a curve is. A run's stability search visits levels out of order (bisection),
//! but its stable levels lie on one loading path: each starts from the last stable
//! state, so their crack counts do not fall as the factor rises. A run's count at a
//! factor F is that of its last stable level at or below F, defined up to its last
//! stable factor (its SF). A case's curve is the mean over the replicates still
//! standing at F, with the 95% t interval of that mean as a band, drawn while at least
//! half of the case's runs stand (beyond that the mean is of the strongest few, a
//! survivor bias). Each run's first failed level (the bracket's upper end, whose
//! counts `runs.parquet` reports as the cracks at failure) is a dot at its factor: the
//! jump at failure that the paper's curves end in.

use super::charts::{self, LegendEntry, Mark, entry, marks, padded, picture};
use super::plots::{FONT, PALETTE};
use super::stats::mean_ci;
use super::sweep_data::SweepRuns;
use anyhow::{Context, Result};
use plotters::prelude::*;
use polars::prelude::{DataFrame, DataType};
use std::collections::BTreeMap;
use std::path::Path;

/// Tensile and shear crack counts at one level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Counts {
    pub factor: f64,
    pub tensile: f64,
    pub shear: f64,
}

/// One run's levels as the curves need them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunPath {
    /// The stable levels, by factor.
    pub stable: Vec<Counts>,
    /// The failed level with the lowest factor, if any.
    pub failed: Option<Counts>,
}

impl RunPath {
    /// The count on the stable path at `factor` (`None` beyond the run's last stable
    /// factor, or below its first).
    pub fn at(&self, factor: f64, mode: Mode) -> Option<f64> {
        let last = self.stable.iter().rev().find(|c| c.factor <= factor + 1e-12)?;
        (factor <= self.stable.last()?.factor + 1e-12).then(|| mode.of(last))
    }
}

/// Which count a panel shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Tensile,
    Shear,
}

impl Mode {
    fn of(self, c: &Counts) -> f64 {
        match self {
            Mode::Tensile => c.tensile,
            Mode::Shear => c.shear,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Mode::Tensile => "tensile cracks",
            Mode::Shear => "shear cracks",
        }
    }
}

/// The runs' paths from a histories table (columns `run_index`, `factor`, `stable`,
/// `cracks_tensile`, `cracks_shear`).
pub fn paths(df: &DataFrame) -> Result<BTreeMap<u64, RunPath>> {
    let col = |name: &str| df.column(name).with_context(|| format!("histories table has no `{name}`"));
    let u = |name: &str| -> Result<Vec<u64>> {
        Ok(col(name)?.cast(&DataType::UInt64)?.u64()?.iter().map(|v| v.unwrap_or(0)).collect())
    };
    let f = |name: &str| -> Result<Vec<f64>> {
        Ok(col(name)?.cast(&DataType::Float64)?.f64()?.iter().map(|v| v.unwrap_or(f64::NAN)).collect())
    };
    let (run, factor, tensile, shear) = (u("run_index")?, f("factor")?, f("cracks_tensile")?, f("cracks_shear")?);
    let stable: Vec<bool> = col("stable")?.bool()?.iter().map(|v| v.unwrap_or(false)).collect();
    let mut out: BTreeMap<u64, RunPath> = BTreeMap::new();
    for i in 0..df.height() {
        let c = Counts { factor: factor[i], tensile: tensile[i], shear: shear[i] };
        let path = out.entry(run[i]).or_default();
        if stable[i] {
            path.stable.push(c);
        } else if path.failed.is_none_or(|f| c.factor < f.factor) {
            path.failed = Some(c);
        }
    }
    for p in out.values_mut() {
        p.stable.sort_by(|a, b| a.factor.total_cmp(&b.factor));
    }
    Ok(out)
}

/// One point of a case's curve: factor, mean count, its 95% interval.
pub type CurvePoint = (f64, f64, Option<(f64, f64)>);

/// A case's mean curve while at least half its runs stand.
pub fn curve(runs: &[&RunPath], mode: Mode) -> Vec<CurvePoint> {
    let mut factors: Vec<f64> = runs.iter().flat_map(|r| r.stable.iter().map(|c| c.factor)).collect();
    factors.sort_by(f64::total_cmp);
    factors.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let mut out = Vec::new();
    for f in factors {
        let standing: Vec<f64> = runs.iter().filter_map(|r| r.at(f, mode)).collect();
        if 2 * standing.len() < runs.len() {
            break;
        }
        if let Some((m, ci)) = mean_ci(&standing) {
            out.push((f, m, ci));
        }
    }
    out
}

/// Draws `cracks_by_factor.png`: tensile (left) and shear (right) cracks against the
/// factor, a curve and band per case, every run's first failed level as a dot.
/// `false` (nothing drawn) when no run has a failed level or a stable level with
/// cracks.
pub fn picture_by_factor(path: &Path, data: &SweepRuns, paths: &BTreeMap<u64, RunPath>, source: &str) -> Result<bool> {
    let case_paths: Vec<(String, Vec<&RunPath>)> = data
        .cases
        .iter()
        .map(|c| (short_label(c), data.of(c).filter_map(|r| paths.get(&r.run_index)).collect()))
        .collect();
    let any = paths.values().any(|p| p.failed.is_some() || p.stable.iter().any(|c| c.tensile + c.shear > 0.0));
    if !any {
        return Ok(false);
    }
    let legend: Vec<LegendEntry> = case_paths
        .iter()
        .enumerate()
        .map(|(k, (label, runs))| entry(format!("{label} ({} runs)", runs.len()), Mark::Line, color(k)))
        .chain([
            entry("band: 95% interval of the mean", Mark::Box, PALETTE[5]),
            entry("dot: a run's first failed level", Mark::Dot, PALETTE[5]),
        ])
        .collect();
    let title = format!("Cracks against the load factor, mean of the runs still standing ({source})");
    picture(path, (1400, 620), &title, &legend, |area| {
        let (left, right) = area.split_horizontally(area.dim_in_pixel().0 / 2);
        for (panel, mode) in [(&left, Mode::Tensile), (&right, Mode::Shear)] {
            panel_chart(panel, &case_paths, mode)?;
        }
        Ok(())
    })?;
    Ok(true)
}

/// The case's label with long keys cut to their last parts (`fissures.length.normal.mean`
/// → `length.normal.mean`), so that it fits the legend column.
fn short_label(case: &super::sweep_data::Case) -> String {
    if case.values.is_empty() {
        return case.label();
    }
    let short = |key: &str| {
        let mut parts: Vec<&str> = key.split('.').collect();
        while parts.len() > 2 && parts.join(".").len() > 18 {
            parts.remove(0);
        }
        parts.join(".")
    };
    case.values.iter().map(|(k, v)| format!("{} = {v}", short(k))).collect::<Vec<_>>().join(", ")
}

fn color(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

fn panel_chart(area: &charts::Area, cases: &[(String, Vec<&RunPath>)], mode: Mode) -> Result<()> {
    let curves: Vec<_> = cases.iter().map(|(_, runs)| curve(runs, mode)).collect();
    let failed: Vec<Vec<(f64, f64)>> = cases
        .iter()
        .map(|(_, runs)| runs.iter().filter_map(|r| r.failed.map(|c| (c.factor, mode.of(&c)))).collect())
        .collect();
    let xs = curves.iter().flatten().map(|p| p.0).chain(failed.iter().flatten().map(|p| p.0));
    let (x0, x1) = padded(xs);
    let ys = curves
        .iter()
        .flatten()
        .flat_map(|p| [p.1, p.2.map_or(p.1, |c| c.1), p.2.map_or(p.1, |c| c.0)])
        .chain(failed.iter().flatten().map(|p| p.1))
        .chain([0.0]);
    let (_, y1) = padded(ys);
    let mut chart = ChartBuilder::on(area)
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .caption(mode.name(), (FONT, 16))
        .build_cartesian_2d(x0..x1, 0.0..y1)
        .map_err(charts::err)?;
    chart
        .configure_mesh()
        .x_desc("load factor (gravity factor F, or strength reduction factor)")
        .y_desc(mode.name())
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(charts::err)?;
    for (k, (curve, dots)) in curves.iter().zip(&failed).enumerate() {
        let band: Vec<(f64, f64)> = curve
            .iter()
            .filter_map(|p| p.2.map(|c| (p.0, c.1)))
            .chain(curve.iter().rev().filter_map(|p| p.2.map(|c| (p.0, c.0.max(0.0)))))
            .collect();
        if band.len() >= 4 {
            marks(&mut chart, &band, Mark::Box, color(k))?;
        }
        let line: Vec<(f64, f64)> = curve.iter().map(|p| (p.0, p.1)).collect();
        marks(&mut chart, &line, Mark::Line, color(k))?;
        marks(&mut chart, dots, Mark::Dot, color(k))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use polars::prelude::*;

    fn c(factor: f64, tensile: f64, shear: f64) -> Counts {
        Counts { factor, tensile, shear }
    }

    #[test]
    fn a_path_from_bisection_levels_in_visit_order() {
        // Levels 1.0, 1.5 stable; 2.0 fails; 1.75 stable; 1.875 fails (the bracket).
        let df = df!(
            "run_index" => [3u64, 3, 3, 3, 3],
            "factor" => [1.0, 1.5, 2.0, 1.75, 1.875],
            "stable" => [true, true, false, true, false],
            "cracks_tensile" => [0u64, 4, 90, 6, 50],
            "cracks_shear" => [1u64, 2, 70, 3, 40],
        )
        .unwrap();
        let p = &paths(&df).unwrap()[&3];
        assert_eq!(p.stable, vec![c(1.0, 0.0, 1.0), c(1.5, 4.0, 2.0), c(1.75, 6.0, 3.0)]);
        assert_eq!(p.failed, Some(c(1.875, 50.0, 40.0)));
        assert_eq!(p.at(0.5, Mode::Tensile), None);
        assert_eq!(p.at(1.6, Mode::Tensile), Some(4.0));
        assert_eq!(p.at(1.75, Mode::Shear), Some(3.0));
        assert_eq!(p.at(1.8, Mode::Shear), None, "beyond the last stable factor the run has failed");
    }

    #[test]
    fn the_curve_averages_the_standing_runs_and_stops_below_half() {
        let a = RunPath { stable: vec![c(1.0, 0.0, 0.0), c(2.0, 10.0, 0.0), c(3.0, 20.0, 0.0)], failed: None };
        let b = RunPath { stable: vec![c(1.0, 2.0, 0.0), c(2.0, 30.0, 0.0)], failed: None };
        let d = RunPath { stable: vec![c(1.0, 4.0, 0.0)], failed: None };
        let runs = [&a, &b, &d];
        let k = curve(&runs, Mode::Tensile);
        // F = 1: mean of 0, 2, 4; F = 2: two of three stand (10, 30); F = 3: one of
        // three, below half: the curve ends.
        assert_eq!(k.len(), 2);
        assert_eq!((k[0].0, k[0].1), (1.0, 2.0));
        let (lo, hi) = k[0].2.unwrap();
        // t(0.975, 2) · s/√3 with s = 2: 4.302653 · 2/√3 = 4.968.
        assert!((hi - 2.0 - 4.968_2).abs() < 1e-3 && (2.0 - lo - 4.968_2).abs() < 1e-3);
        assert_eq!((k[1].0, k[1].1), (2.0, 20.0));
    }

    #[test]
    fn the_picture_is_drawn_for_cracked_runs_and_refused_without_cracks() {
        let runs = df!(
            "run_index" => [0u64, 1],
            "case_id" => [0u64, 1],
            "status" => ["ok", "ok"],
            "sf" => [1.5, 1.75],
            "sf_high" => [1.75, 2.0],
            "cracks_total" => [30.0, 40.0],
        )
        .unwrap();
        let data = SweepRuns::from_frame(&runs, &[], &[]).unwrap();
        let histories = |t: [u64; 4]| {
            df!(
                "run_index" => [0u64, 0, 1, 1],
                "factor" => [1.5, 1.75, 1.75, 2.0],
                "stable" => [true, false, true, false],
                "cracks_tensile" => t,
                "cracks_shear" => [0u64, 0, 0, 0],
            )
            .unwrap()
        };
        let dir = std::env::temp_dir().join(format!("iksph-crack-history-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let png = dir.join("cracks_by_factor.png");
        let cracked = paths(&histories([0, 30, 2, 40])).unwrap();
        assert!(picture_by_factor(&png, &data, &cracked, "test").unwrap());
        let bytes = std::fs::read(&png).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        // Failed levels always draw (their dot is the answer at failure); a sweep in
        // which nothing failed and nothing cracked has no picture.
        let mut intact = paths(&histories([0, 0, 0, 0])).unwrap();
        intact.values_mut().for_each(|p| p.failed = None);
        assert!(!picture_by_factor(&dir.join("none.png"), &data, &intact, "test").unwrap());
        assert!(!dir.join("none.png").exists());
        std::fs::remove_dir_all(&dir).ok();
    }
}
