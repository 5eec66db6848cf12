//! Pictures of a whole sweep (`iksph summarize DIR --plot`), per quantity (the safety
//! factor, and the crack count where runs crack):
//!
//! * `<q>_by_case.png`: every run a point against its case's design value (or case
//!   label), marked by status, the case mean with its 95% t interval, the threshold;
//! * `<q>_distribution_case<N>.png`: histogram and empirical CDF per case, with the
//!   threshold and P(failure) as `summarize` counts it;
//! * `<q>_convergence.png` ([`super::sweep_convergence`]): running mean (and
//!   P(failure)) with intervals against the number of runs;
//! * `<q>_sensitivity.png` ([`super::sweep_convergence`]): Spearman rank correlation
//!   with every numeric input.

use super::charts::{self, LegendEntry, Mark, entry, marks, padded, picture, whisker};
use super::plots::{FONT, PALETTE};
use super::stats::{histogram, mean_ci};
use super::summary::{Z95, wilson};
use super::sweep_data::{Case, RunPoint, SweepRuns};
use crate::solver::RunStatus;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// What a chart shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Quantity {
    /// The safety factor, with the failure threshold.
    SafetyFactor { threshold: f64 },
    /// Cracked particles (tensile + shear) in the failure state.
    Cracks,
}

impl Quantity {
    pub fn file_stem(self) -> &'static str {
        match self {
            Quantity::SafetyFactor { .. } => "sf",
            Quantity::Cracks => "cracks",
        }
    }

    pub fn axis(self) -> &'static str {
        match self {
            Quantity::SafetyFactor { .. } => "safety factor SF (last stable factor, –)",
            Quantity::Cracks => "cracked particles at failure (count)",
        }
    }

    pub fn short(self) -> &'static str {
        match self {
            Quantity::SafetyFactor { .. } => "SF",
            Quantity::Cracks => "cracks",
        }
    }

    pub fn threshold(self) -> Option<f64> {
        match self {
            Quantity::SafetyFactor { threshold } => Some(threshold),
            Quantity::Cracks => None,
        }
    }

    /// The value of `run` the chart draws and how; `None` value: the run has none.
    pub fn point(self, run: &RunPoint) -> (Option<f64>, Mark, RGBColor) {
        let value = match self {
            Quantity::SafetyFactor { .. } => match run.status {
                RunStatus::UnstableAtStart => run.sf_high,
                RunStatus::Ok | RunStatus::NoFailure => run.sf,
                _ => None,
            },
            Quantity::Cracks => run.cracks_total,
        };
        let (mark, color) = status_style(run.status);
        (value, if value.is_none() { Mark::Cross } else { mark }, color)
    }

    /// The values a mean, histogram or rank correlation uses: `ok` runs only.
    pub fn ok_value(self, run: &RunPoint) -> Option<f64> {
        (run.status == RunStatus::Ok).then(|| self.point(run).0).flatten()
    }
}

/// Mark and colour of a status.
pub fn status_style(status: RunStatus) -> (Mark, RGBColor) {
    match status {
        RunStatus::Ok => (Mark::Dot, PALETTE[0]),
        RunStatus::NoFailure => (Mark::Up, PALETTE[2]),
        RunStatus::UnstableAtStart => (Mark::Down, PALETTE[1]),
        RunStatus::Diverged => (Mark::Cross, PALETTE[3]),
        RunStatus::NotConverged => (Mark::Cross, PALETTE[4]),
        RunStatus::Error | RunStatus::Panic => (Mark::Cross, PALETTE[5]),
    }
}

/// What a status's mark means, for the legend.
fn status_label(status: RunStatus, q: Quantity) -> String {
    match (status, q) {
        (RunStatus::NoFailure, Quantity::SafetyFactor { .. }) => "no_failure (SF ≥ value)".into(),
        (RunStatus::UnstableAtStart, Quantity::SafetyFactor { .. }) => "unstable_at_start (SF < value)".into(),
        (s, _) => s.to_string(),
    }
}

/// The unit of a design key, from its last words (for axis labels).
pub fn unit_of(key: &str) -> &'static str {
    let has = |w: &str| key.split('.').any(|p| p == w);
    if key == "fissure_length_mean" {
        "m"
    } else if key == "fissure_dip_mean" || has("dip") || has("angle") || key.ends_with("_angle") {
        "°"
    } else if has("length")
        || has("spacing")
        || has("height")
        || has("crest")
        || has("toe")
        || has("base")
        || key.ends_with("correlation_length")
    {
        "m"
    } else if key.ends_with("cohesion") || key.ends_with("tensile_strength") || key.ends_with("youngs_modulus") {
        "Pa"
    } else if key.ends_with("density") && !key.starts_with("fissures") {
        "kg/m³"
    } else if key == "gravity" {
        "m/s²"
    } else if key.starts_with("fissures.density") {
        "1/m²"
    } else {
        ""
    }
}

/// A key with its unit in brackets, as an axis title.
pub fn with_unit(key: &str) -> String {
    match unit_of(key) {
        "" => key.to_string(),
        u => format!("{key} ({u})"),
    }
}

/// The x position of each case: the design value on a numeric axis, else 0, 1, ….
fn case_x(data: &SweepRuns) -> Vec<f64> {
    match &data.x_key {
        Some(_) => data.cases.iter().map(|c| c.x.unwrap_or(0.0)).collect(),
        None => (0..data.cases.len()).map(|k| k as f64).collect(),
    }
}

/// One status's legend label, mark, colour and points (x, value).
type StatusGroup = (String, Mark, RGBColor, Vec<(f64, Option<f64>)>);

/// Every run against its case, marked by status, with the case mean and its interval.
pub fn by_case(path: &Path, data: &SweepRuns, q: Quantity, source: &str) -> anyhow::Result<()> {
    let xs = case_x(data);
    let mut gaps: Vec<f64> = xs.windows(2).map(|w| (w[1] - w[0]).abs()).filter(|g| *g > 0.0).collect();
    gaps.sort_by(f64::total_cmp);
    let gap = gaps.first().copied().unwrap_or(1.0);
    let mut groups: Vec<StatusGroup> = Vec::new();
    let mut means = Vec::new();
    for (case, &x) in data.cases.iter().zip(&xs) {
        let runs: Vec<&RunPoint> = data.of(case).collect();
        let n = runs.len();
        for (k, run) in runs.iter().enumerate() {
            let dx = if n > 1 { 0.3 * gap * (k as f64 / (n - 1) as f64 - 0.5) } else { 0.0 };
            let (value, mark, color) = q.point(run);
            let label = status_label(run.status, q);
            match groups.iter_mut().find(|g| g.0 == label) {
                Some(g) => g.3.push((x + dx, value)),
                None => groups.push((label, mark, color, vec![(x + dx, value)])),
            }
        }
        let ok: Vec<f64> = runs.iter().filter_map(|r| q.ok_value(r)).collect();
        if let Some((m, ci)) = mean_ci(&ok) {
            means.push((x, m, ci));
        }
    }
    let values = groups.iter().flat_map(|g| g.3.iter().filter_map(|p| p.1));
    let bounds = means.iter().flat_map(|m| m.2.map_or([m.1, m.1], |c| [c.0, c.1]));
    let (y0, y1) = padded(values.chain(bounds).chain(q.threshold()));
    let (x0, x1) = match &data.x_key {
        Some(_) => padded(xs.iter().copied().chain([xs[0] - 0.5 * gap, xs[xs.len() - 1] + 0.5 * gap])),
        None => (-0.6, xs.len() as f64 - 0.4),
    };
    let mut legend: Vec<LegendEntry> =
        groups.iter().map(|g| entry(format!("{} ({})", g.0, g.3.len()), g.1, g.2)).collect();
    if groups.iter().any(|g| g.3.iter().any(|p| p.1.is_none())) {
        legend.push(entry("(runs without a value: at the bottom)", Mark::Cross, PALETTE[5]));
    }
    legend.push(entry("case mean, 95% interval", Mark::Mean, BLACK));
    if let Some(t) = q.threshold() {
        legend.push(entry(format!("threshold {t}"), Mark::Dashed, PALETTE[5]));
    }
    let names: Vec<String> =
        data.cases.iter().map(|c| c.values.iter().map(|v| v.1.clone()).collect::<Vec<_>>().join(", ")).collect();
    let x_desc = match &data.x_key {
        Some(k) => with_unit(k),
        None if data.cases.iter().all(|c| c.values.is_empty()) => "case".to_string(),
        None => data.cases[0].values.iter().map(|v| with_unit(&v.0)).collect::<Vec<_>>().join(", "),
    };
    let title = format!("{} of every run by case ({} runs, {source})", q.short(), data.runs.len());
    picture(path, (1100, 620), &title, &legend, |area| {
        let mut chart = ChartBuilder::on(area)
            .margin(15)
            .x_label_area_size(55)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(charts::err)?;
        let categorical = data.x_key.is_none();
        chart
            .configure_mesh()
            .x_desc(x_desc.as_str())
            .y_desc(q.axis())
            .x_labels(if categorical { 0 } else { 10 })
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(charts::err)?;
        if categorical {
            let names = if names.iter().all(|n| n.is_empty()) {
                data.cases.iter().map(|c| c.label()).collect()
            } else {
                names.clone()
            };
            charts::category_labels(area, &chart, &names, y0, 24)?;
        }
        if let Some(t) = q.threshold() {
            marks(&mut chart, &[(x0, t), (x1, t)], Mark::Dashed, PALETTE[5])?;
        }
        let floor = y0 + 0.02 * (y1 - y0);
        for (_, mark, color, pts) in &groups {
            let pts: Vec<(f64, f64)> = pts.iter().map(|&(x, v)| (x, v.unwrap_or(floor))).collect();
            marks(&mut chart, &pts, *mark, *color)?;
        }
        for &(x, m, ci) in &means {
            if let Some(ci) = ci {
                whisker(&mut chart, x + 0.12 * gap, ci, 0.03 * gap)?;
            }
            marks(&mut chart, &[(x + 0.12 * gap, m)], Mark::Mean, BLACK)?;
        }
        Ok(())
    })
}

/// The values of a case's distribution chart: `ok` values, and for the SF the
/// answered runs with bounds (placed at their bound in the CDF).
struct CaseValues {
    ok: Vec<f64>,
    /// (value, status) of every run the CDF counts.
    cdf: Vec<(f64, RunStatus)>,
    without: usize,
}

fn case_values(data: &SweepRuns, case: &Case, q: Quantity) -> CaseValues {
    let mut v = CaseValues { ok: Vec::new(), cdf: Vec::new(), without: 0 };
    for run in data.of(case) {
        let counted = match q {
            Quantity::SafetyFactor { .. } => run.answered(),
            Quantity::Cracks => run.status == RunStatus::Ok,
        };
        match (q.point(run).0, counted) {
            (Some(x), true) => {
                v.cdf.push((x, run.status));
                if run.status == RunStatus::Ok {
                    v.ok.push(x);
                }
            }
            _ => v.without += 1,
        }
    }
    v.cdf.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// Histogram (left) and empirical CDF (right) of one case.
pub fn distribution(path: &Path, data: &SweepRuns, case: &Case, q: Quantity) -> anyhow::Result<()> {
    let v = case_values(data, case, q);
    let n = v.cdf.len();
    let mut title = format!("{} distribution, {}: {} runs", q.short(), case.label(), data.of(case).count());
    if let Some(t) = q.threshold() {
        let below = data.of(case).filter_map(|r| r.below(t)).filter(|b| *b).count() as u64;
        let answered = data.of(case).filter(|r| r.answered()).count() as u64;
        if let Some((lo, hi)) = wilson(below, answered, Z95) {
            let pf = below as f64 / answered as f64;
            title += &format!(", P(SF < {t}) = {pf:.2} [{lo:.2}, {hi:.2}]");
        }
    }
    let mut legend = vec![entry(format!("ok ({})", v.ok.len()), Mark::Box, PALETTE[0])];
    for status in [RunStatus::UnstableAtStart, RunStatus::NoFailure] {
        let k = v.cdf.iter().filter(|c| c.1 == status).count();
        if k > 0 {
            let (mark, color) = status_style(status);
            legend.push(entry(format!("{status} ({k}), at its bound"), mark, color));
        }
    }
    if v.without > 0 {
        legend.push(entry(format!("not counted ({}): no value", v.without), Mark::Cross, PALETTE[5]));
    }
    legend.push(entry("empirical CDF", Mark::Line, PALETTE[4]));
    if let Some(t) = q.threshold() {
        legend.push(entry(format!("threshold {t}"), Mark::Dashed, PALETTE[5]));
    }
    let bins = histogram(&v.ok);
    let (x0, x1) =
        padded(v.cdf.iter().map(|c| c.0).chain(bins.iter().flat_map(|b| [b.0, b.0 + b.1])).chain(q.threshold()));
    picture(path, (1200, 520), &title, &legend, |area| {
        let (left, right) = area.split_horizontally(area.dim_in_pixel().0 / 2);
        let top = bins.iter().map(|b| b.2).max().unwrap_or(1) as f64;
        let mut h = ChartBuilder::on(&left)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(55)
            .build_cartesian_2d(x0..x1, 0.0..top * 1.1 + 0.5)
            .map_err(charts::err)?;
        h.configure_mesh()
            .x_desc(q.axis())
            .y_desc("runs (ok)")
            .y_label_formatter(&charts::integer_label)
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 15))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(charts::err)?;
        h.draw_series(
            bins.iter().map(|&(a, w, c)| Rectangle::new([(a, 0.0), (a + w, c as f64)], PALETTE[0].mix(0.6).filled())),
        )
        .map_err(charts::err)?;
        let mut c = ChartBuilder::on(&right)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(55)
            .build_cartesian_2d(x0..x1, 0.0..1.02)
            .map_err(charts::err)?;
        c.configure_mesh()
            .x_desc(q.axis())
            .y_desc("fraction of runs ≤ value")
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 15))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(charts::err)?;
        let mut step = vec![(x0, 0.0)];
        for (k, (x, _)) in v.cdf.iter().enumerate() {
            step.push((*x, k as f64 / n as f64));
            step.push((*x, (k + 1) as f64 / n as f64));
        }
        step.push((x1, if n > 0 { 1.0 } else { 0.0 }));
        marks(&mut c, &step, Mark::Line, PALETTE[4])?;
        for status in [RunStatus::Ok, RunStatus::UnstableAtStart, RunStatus::NoFailure] {
            let (mark, color) = status_style(status);
            let pts: Vec<(f64, f64)> = v
                .cdf
                .iter()
                .enumerate()
                .filter(|(_, c)| c.1 == status)
                .map(|(k, c)| (c.0, (k + 1) as f64 / n as f64))
                .collect();
            marks(&mut c, &pts, mark, color)?;
        }
        if let Some(t) = q.threshold() {
            marks(&mut h, &[(t, 0.0), (t, top * 1.1 + 0.5)], Mark::Dashed, PALETTE[5])?;
            marks(&mut c, &[(t, 0.0), (t, 1.02)], Mark::Dashed, PALETTE[5])?;
        }
        Ok(())
    })
}

/// Writes every picture of a sweep into `dir`; returns the files written and notes on
/// pictures left out.
pub fn write_all(
    dir: &Path,
    data: &SweepRuns,
    threshold: f64,
    source: &str,
) -> anyhow::Result<(Vec<PathBuf>, Vec<String>)> {
    std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("cannot create {}: {e}", dir.display()))?;
    let mut written = Vec::new();
    let mut notes = Vec::new();
    let mut quantities = vec![Quantity::SafetyFactor { threshold }];
    if data.has_cracks() {
        quantities.push(Quantity::Cracks);
    } else {
        notes.push("no ok run has cracks: no crack charts".to_string());
    }
    for q in quantities {
        let stem = q.file_stem();
        let p = dir.join(format!("{stem}_by_case.png"));
        by_case(&p, data, q, source)?;
        written.push(p);
        for case in &data.cases {
            let p = dir.join(format!("{stem}_distribution_case{}.png", case.case_id));
            distribution(&p, data, case, q)?;
            written.push(p);
        }
        let p = dir.join(format!("{stem}_convergence.png"));
        super::sweep_convergence::convergence(&p, data, q)?;
        written.push(p);
        let p = dir.join(format!("{stem}_sensitivity.png"));
        match super::sweep_convergence::sensitivity(&p, data, q)? {
            None => written.push(p),
            Some(note) => notes.push(note),
        }
    }
    Ok((written, notes))
}
