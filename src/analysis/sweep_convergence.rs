//! Whether a sweep has enough runs, and what drives its answer: the running mean (and
//! P(failure)) per case against the number of runs, and the rank correlation of the
//! quantity with every numeric input (README, "Pictures of a sweep").

use super::charts::{self, Area, Bar, Mark, entry, marks, padded, picture};
use super::plots::{FONT, PALETTE};
use super::stats::{Running, running_mean, running_proportion, spearman, spearman_ci};
use super::sweep_data::SweepRuns;
use super::sweep_pictures::{Quantity, with_unit};
use plotters::prelude::*;
use std::path::Path;

/// Longest case label in a legend.
const LABEL_CHARS: usize = 32;

fn cut(s: &str, n: usize) -> String {
    match s.chars().count() > n {
        true => s.chars().take(n - 1).collect::<String>() + "…",
        false => s.to_string(),
    }
}

/// One panel: a line and its interval band per case.
fn running_panel(
    area: &Area,
    series: &[Vec<Running>],
    y_desc: &str,
    y_range: Option<(f64, f64)>,
) -> anyhow::Result<()> {
    let n_max = series.iter().flat_map(|s| s.iter().map(|r| r.k)).max().unwrap_or(1) as f64;
    // Both quantities (SF, crack counts) are ≥ 0: the t-interval of two or three runs
    // can reach below 0, but the axis need not.
    let (y0, y1) = y_range.unwrap_or_else(|| {
        let (lo, hi) = padded(
            series.iter().flat_map(|s| s.iter().flat_map(|r| r.interval.map_or([r.value, r.value], |i| [i.0, i.1]))),
        );
        (lo.max(-0.02 * hi.abs()), hi)
    });
    // Cases side by side around each run count, so equal values (P(failure) = 0 in
    // several cases, say) do not hide each other's lines.
    let dodge = |c: usize| 0.08 * (c as f64 - 0.5 * (series.len() as f64 - 1.0)) / (series.len() as f64).max(1.0);
    let mut chart = ChartBuilder::on(area)
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(65)
        .build_cartesian_2d(0.5..n_max + 0.5, y0..y1)
        .map_err(charts::err)?;
    chart
        .configure_mesh()
        .x_desc("runs of the case so far (in run_index order)")
        .y_desc(y_desc)
        .x_labels((n_max as usize + 1).min(12))
        .x_label_formatter(&charts::integer_label)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(charts::err)?;
    for (c, s) in series.iter().enumerate() {
        let color = PALETTE[c % PALETTE.len()];
        let with: Vec<&Running> = s.iter().filter(|r| r.interval.is_some()).collect();
        if with.len() >= 2 {
            let x = |r: &Running| r.k as f64 + dodge(c);
            let mut band: Vec<(f64, f64)> = with.iter().map(|r| (x(r), r.interval.unwrap().1.min(y1))).collect();
            band.extend(with.iter().rev().map(|r| (x(r), r.interval.unwrap().0.max(y0))));
            marks(&mut chart, &band, Mark::Box, color)?;
        }
        let line: Vec<(f64, f64)> = s.iter().map(|r| (r.k as f64 + dodge(c), r.value)).collect();
        marks(&mut chart, &line, Mark::Line, color)?;
        marks(&mut chart, &line, Mark::Dot, color)?;
    }
    Ok(())
}

/// Running mean of the quantity (ok runs) and, for the SF, running P(failure), per case.
pub fn convergence(path: &Path, data: &SweepRuns, q: Quantity) -> anyhow::Result<()> {
    let means: Vec<Vec<Running>> =
        data.cases.iter().map(|c| running_mean(&data.of(c).map(|r| q.ok_value(r)).collect::<Vec<_>>())).collect();
    let pf: Option<Vec<Vec<Running>>> = q.threshold().map(|t| {
        data.cases.iter().map(|c| running_proportion(&data.of(c).map(|r| r.below(t)).collect::<Vec<_>>())).collect()
    });
    let mut legend: Vec<_> = data
        .cases
        .iter()
        .enumerate()
        .map(|(k, c)| entry(cut(&c.label(), LABEL_CHARS), Mark::Line, PALETTE[k % PALETTE.len()]))
        .collect();
    legend.push(entry("shaded: 95% interval", Mark::Box, PALETTE[5]));
    let title = match q.threshold() {
        Some(t) => format!("Convergence of mean SF and P(SF < {t}) with the number of runs"),
        None => format!("Convergence of mean {} with the number of runs", q.short()),
    };
    let height = if pf.is_some() { 860 } else { 500 };
    picture(path, (1100, height), &title, &legend, |area| {
        let mean_desc = format!("mean {} of the ok runs", q.short());
        match &pf {
            Some(pf) => {
                let (top, bottom) = area.split_vertically(area.dim_in_pixel().1 / 2);
                running_panel(&top, &means, &mean_desc, None)?;
                running_panel(&bottom, pf, "P(failure) of the answered runs", Some((0.0, 1.0)))
            }
            None => running_panel(area, &means, &mean_desc, None),
        }
    })
}

/// Spearman's ρ of the quantity with every numeric input over the runs that have it.
/// Returns a note instead of a picture when there is nothing to correlate.
pub fn sensitivity(path: &Path, data: &SweepRuns, q: Quantity) -> anyhow::Result<Option<String>> {
    let value = |k: usize| -> Option<f64> {
        let r = &data.runs[k];
        match q {
            Quantity::SafetyFactor { .. } => r.sf_rank_value(),
            Quantity::Cracks => q.ok_value(r),
        }
    };
    let mut bars = Vec::new();
    let mut constant = Vec::new();
    let mut n_used = 0;
    for (name, input) in &data.inputs {
        let pairs: Vec<(f64, f64)> =
            (0..data.runs.len()).filter_map(|k| Some((input[k]?, value(k)?))).filter(|p| p.0.is_finite()).collect();
        let (x, y): (Vec<f64>, Vec<f64>) = pairs.iter().copied().unzip();
        match spearman(&x, &y) {
            Some(rho) => {
                n_used = n_used.max(x.len());
                bars.push(Bar { name: with_unit(name), value: rho, interval: spearman_ci(rho, x.len()) });
            }
            None => constant.push(name.clone()),
        }
    }
    if bars.is_empty() {
        return Ok(Some(format!(
            "{}: no input varies together with {} over at least 3 runs: no sensitivity chart",
            path.display(),
            q.short()
        )));
    }
    bars.sort_by(|a, b| b.value.abs().total_cmp(&a.value.abs()));
    let mut title = format!("Spearman rank correlation with {} ({} runs)", q.short(), n_used);
    if !constant.is_empty() {
        title += &format!("; constant, left out: {}", constant.join(", "));
    }
    let mut legend = vec![
        entry("ρ > 0: larger input, larger value", Mark::Box, RGBColor(31, 119, 180)),
        entry("ρ < 0", Mark::Box, RGBColor(214, 39, 40)),
        entry("whiskers: 95% interval", Mark::Line, BLACK),
    ];
    if matches!(q, Quantity::SafetyFactor { .. }) {
        legend.push(entry("unstable_at_start ranks lowest", Mark::Down, PALETTE[1]));
    }
    let height = 200 + 48 * bars.len() as u32;
    let x_desc = format!("Spearman ρ with {} (rank correlation, −1 to 1)", q.short());
    picture(path, (1100, height.max(360)), &title, &legend, |area| charts::bars(area, &bars, &x_desc))?;
    Ok(None)
}
