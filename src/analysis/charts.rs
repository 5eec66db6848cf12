//! Building blocks of the sweep pictures (plotters): a picture with its title and a
//! legend column beside the plot (so the legend never covers data), point marks by
//! status, interval whiskers, category tick labels, and the horizontal bar chart of
//! the sensitivity picture.

use super::plots::{FONT, atomically, register_font};
use anyhow::anyhow;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
pub type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A plotters error as an anyhow error.
pub fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing: {e}")
}

/// How a point (or a legend entry) is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    Dot,
    /// Up-pointing triangle: a value bounded from below (`no_failure`: SF ≥ it).
    Up,
    /// Down-pointing triangle: a value bounded from above (`unstable_at_start`).
    Down,
    /// A run without a value.
    Cross,
    /// A mean with its interval (black, with whiskers).
    Mean,
    Line,
    Dashed,
    /// A filled box (histogram bars, interval bands).
    Box,
}

#[derive(Debug, Clone)]
pub struct LegendEntry {
    pub label: String,
    pub mark: Mark,
    pub color: RGBColor,
}

pub fn entry(label: impl Into<String>, mark: Mark, color: RGBColor) -> LegendEntry {
    LegendEntry { label: label.into(), mark, color }
}

/// Width of the legend column, pixels.
pub const LEGEND_WIDTH: u32 = 270;

/// Draws a picture of `size` to `path` (atomically): white, the title on top, the
/// legend in a column on the right, and `draw` on the rest.
pub fn picture(
    path: &Path,
    size: (u32, u32),
    title: &str,
    legend: &[LegendEntry],
    draw: impl FnOnce(&Area) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    atomically(path, |tmp| {
        register_font();
        let root = BitMapBackend::new(tmp, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let body = root.titled(title, (FONT, 19)).map_err(err)?;
        let (plot, side) = if legend.is_empty() {
            (body.clone(), None)
        } else {
            let (p, s) = body.split_horizontally(size.0.saturating_sub(LEGEND_WIDTH));
            (p, Some(s))
        };
        draw(&plot)?;
        if let Some(side) = side {
            draw_legend(&side, legend)?;
        }
        root.present().map_err(err)?;
        Ok(())
    })
}

fn draw_legend(area: &Area, entries: &[LegendEntry]) -> anyhow::Result<()> {
    let style = TextStyle::from((FONT, 14)).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, e) in entries.iter().enumerate() {
        let y = 40 + 26 * k as i32;
        draw_mark_px(area, (18, y), e.mark, e.color)?;
        area.draw(&Text::new(e.label.clone(), (36, y), style.clone())).map_err(err)?;
    }
    Ok(())
}

/// One mark at pixel `at` of `area` (legend swatches).
fn draw_mark_px(area: &Area, at: (i32, i32), mark: Mark, color: RGBColor) -> anyhow::Result<()> {
    let (x, y) = at;
    match mark {
        Mark::Dot => area.draw(&Circle::new(at, 5, color.filled())),
        Mark::Up => area.draw(&Polygon::new(vec![(x - 6, y + 5), (x + 6, y + 5), (x, y - 6)], color.filled())),
        Mark::Down => area.draw(&Polygon::new(vec![(x - 6, y - 5), (x + 6, y - 5), (x, y + 6)], color.filled())),
        Mark::Cross => area.draw(&Cross::new(at, 5, color.stroke_width(2))),
        Mark::Mean => {
            area.draw(&PathElement::new(vec![(x, y - 8), (x, y + 8)], BLACK.stroke_width(2))).map_err(err)?;
            area.draw(&Rectangle::new([(x - 5, y - 2), (x + 5, y + 2)], BLACK.filled()))
        }
        Mark::Line => area.draw(&PathElement::new(vec![(x - 12, y), (x + 12, y)], color.stroke_width(2))),
        Mark::Dashed => area
            .draw(&PathElement::new(vec![(x - 12, y), (x - 3, y)], color.stroke_width(2)))
            .and_then(|()| area.draw(&PathElement::new(vec![(x + 3, y), (x + 12, y)], color.stroke_width(2)))),
        Mark::Box => area.draw(&Rectangle::new([(x - 10, y - 6), (x + 10, y + 6)], color.mix(0.6).filled())),
    }
    .map_err(err)
}

/// Marks at data points of `chart`.
pub fn marks(chart: &mut Chart, points: &[(f64, f64)], mark: Mark, color: RGBColor) -> anyhow::Result<()> {
    let p = points.iter().copied();
    match mark {
        Mark::Dot => chart.draw_series(p.map(|c| Circle::new(c, 4, color.mix(0.8).filled()))).map(|_| ()),
        Mark::Up => chart.draw_series(p.map(|c| TriangleMarker::new(c, 6, color.filled()))).map(|_| ()),
        Mark::Down => chart
            .draw_series(p.map(|c| EmptyElement::at(c) + Polygon::new(vec![(-6, -5), (6, -5), (0, 6)], color.filled())))
            .map(|_| ()),
        Mark::Cross => chart.draw_series(p.map(|c| Cross::new(c, 5, color.stroke_width(2)))).map(|_| ()),
        Mark::Mean => chart
            .draw_series(p.map(|c| EmptyElement::at(c) + Rectangle::new([(-7, -2), (7, 2)], BLACK.filled())))
            .map(|_| ()),
        Mark::Line => chart.draw_series(LineSeries::new(p, color.stroke_width(2))).map(|_| ()),
        Mark::Dashed => chart
            .draw_series(std::iter::once(plotters::element::DashedPathElement::new(p, 8, 5, color.stroke_width(2))))
            .map(|_| ()),
        Mark::Box => {
            chart.draw_series(std::iter::once(Polygon::new(points.to_vec(), color.mix(0.15).filled()))).map(|_| ())
        }
    }
    .map_err(err)
}

/// A vertical interval [lo, hi] at x, with end ticks of `tick` data units.
pub fn whisker(chart: &mut Chart, x: f64, (lo, hi): (f64, f64), tick: f64) -> anyhow::Result<()> {
    let style = BLACK.stroke_width(2);
    let lines = [vec![(x, lo), (x, hi)], vec![(x - tick, lo), (x + tick, lo)], vec![(x - tick, hi), (x + tick, hi)]];
    chart.draw_series(lines.into_iter().map(|l| PathElement::new(l, style))).map_err(err)?;
    Ok(())
}

/// The range of the finite values, padded by 5% (a single value: ±5% of it, or ±1).
pub fn padded(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) * 0.1 };
    (lo - 0.06 * span, hi + 0.06 * span)
}

/// A tick label formatter for an axis of whole numbers: labels only at integers (so a
/// tick between two never shows a repeated or fractional count).
pub fn integer_label(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-9 { format!("{}", v.round()) } else { String::new() }
}

/// Category names under the x axis of `chart`, centred at x = 0, 1, … (the chart's
/// own x labels must be off). Long names are cut to `max_chars`.
pub fn category_labels(
    root: &Area,
    chart: &Chart,
    names: &[String],
    y_bottom: f64,
    max_chars: usize,
) -> anyhow::Result<()> {
    let style = TextStyle::from((FONT, 14)).pos(Pos::new(HPos::Center, VPos::Top));
    for (k, name) in names.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(k as f64, y_bottom));
        let (ox, oy) = root.get_base_pixel();
        let text: String = match name.chars().count() > max_chars {
            true => name.chars().take(max_chars - 1).collect::<String>() + "…",
            false => name.clone(),
        };
        root.draw(&Text::new(text, (px - ox, py - oy + 6), style.clone())).map_err(err)?;
    }
    Ok(())
}

/// One bar of the sensitivity chart: name, ρ, its interval.
#[derive(Debug, Clone, PartialEq)]
pub struct Bar {
    pub name: String,
    pub value: f64,
    pub interval: Option<(f64, f64)>,
}

/// Horizontal bars of values in [−1, 1] (top to bottom in the given order), each with
/// its interval; left of the axis, each bar's name and value (there, a value never
/// collides with a whisker or the axis labels, as it did written beside its bar).
pub fn bars(area: &Area, bars: &[Bar], x_desc: &str) -> anyhow::Result<()> {
    let label = |b: &Bar| format!("{}   {:+.2}", b.name, b.value);
    let longest = bars.iter().map(|b| label(b).chars().count()).max().unwrap_or(4) as u32;
    let n = bars.len() as f64;
    let mut chart = ChartBuilder::on(area)
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(20 + 8 * longest)
        .build_cartesian_2d(-1.0..1.0, -0.6..n - 0.4)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(0)
        .x_labels(11)
        .x_desc(x_desc)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    // Row k from the top: y = n − 1 − k.
    let y = |k: usize| n - 1.0 - k as f64;
    for (k, b) in bars.iter().enumerate() {
        let color = if b.value >= 0.0 { RGBColor(31, 119, 180) } else { RGBColor(214, 39, 40) };
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(0.0, y(k) - 0.3), (b.value, y(k) + 0.3)],
                color.mix(0.75).filled(),
            )))
            .map_err(err)?;
        if let Some((lo, hi)) = b.interval {
            let s = BLACK.stroke_width(1);
            let l = [
                vec![(lo, y(k)), (hi, y(k))],
                vec![(lo, y(k) - 0.12), (lo, y(k) + 0.12)],
                vec![(hi, y(k) - 0.12), (hi, y(k) + 0.12)],
            ];
            chart.draw_series(l.into_iter().map(|l| PathElement::new(l, s))).map_err(err)?;
        }
    }
    chart
        .draw_series(std::iter::once(PathElement::new(vec![(0.0, -0.6), (0.0, n - 0.4)], BLACK.stroke_width(1))))
        .map_err(err)?;
    let (ox, oy) = area.get_base_pixel();
    let style = TextStyle::from((FONT, 14)).pos(Pos::new(HPos::Right, VPos::Center));
    for (k, b) in bars.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(-1.0, y(k)));
        area.draw(&Text::new(label(b), (px - ox - 8, py - oy), style.clone())).map_err(err)?;
    }
    Ok(())
}
